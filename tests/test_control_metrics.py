"""The per-frame measurements behind ``perform --json``: they must see what the audience
sees — lips that pass through each other, a mouth that opens."""

from __future__ import annotations

import numpy as np
from conftest import PUPPETS

from app.control.hand_in_puppet import rotation_about
from app.control.metrics import (
    LipCrossingTest,
    LipIntersections,
    aperture,
    closest_points,
    correlation,
)
from app.devices.frame import GloveFrame
from app.model.io.puppet_xml import load_puppet
from app.solver.collision import max_penetration
from app.solver.pipeline import build_pipeline, run_frame


def test_the_lip_test_sees_lips_driven_through_each_other_and_agrees_with_the_solver():
    pipe = build_pipeline(load_puppet(PUPPETS / "frog.xml"), collision=False)
    lips = LipCrossingTest(pipe.rest_vertices, pipe.faces, pipe.lip_sides)
    assert lips.penetration(pipe.rest_vertices) == 0.0  # shut at rest, not crossing
    hinge = np.array([0.0, 0.95, -0.14])
    jaw = rotation_about(hinge, np.array([1.0, 0.0, 0.0]), -np.radians(25))  # lower jaw up
    for _ in range(24):
        verts = run_frame(pipe, np.array([3, 4, 5]), np.repeat(jaw[None], 3, 0))
    depth = lips.penetration(verts)
    assert lips.crosses(verts) and depth > 0.03
    upper, lower = pipe.lip_sides[0]
    reference = max_penetration(verts, pipe.rest_vertices, pipe.faces, upper, lower,
                                radius=lips.radius)
    assert 0.5 * reference < depth < 2.0 * reference  # same finding, its own search


def test_the_exact_lip_count_sees_a_jaw_driven_through_the_other_and_none_at_rest():
    pipe = build_pipeline(load_puppet(PUPPETS / "frog.xml"), collision=False)
    lips = LipIntersections(pipe.rest_vertices, pipe.faces, pipe.lip_sides)
    assert lips.rest == 0  # shut at rest, touching is not crossing
    hinge = np.array([0.0, 0.95, -0.14])
    jaw = rotation_about(hinge, np.array([1.0, 0.0, 0.0]), -np.radians(25))  # lower jaw up
    for _ in range(24):
        verts = run_frame(pipe, np.array([3, 4, 5]), np.repeat(jaw[None], 3, 0))
    assert lips.count(verts) > 10
    opened = rotation_about(hinge, np.array([1.0, 0.0, 0.0]), np.radians(25))  # and open
    for _ in range(24):
        verts = run_frame(pipe, np.array([3, 4, 5]), np.repeat(opened[None], 3, 0))
    assert lips.count(verts) == 0
    assert lips.count(np.full_like(verts, np.nan)) == 0  # a blown-up frame is never counted


def test_closest_points_on_triangles():
    a, b, c = (np.array([[0.0, 0, 0]]), np.array([[1.0, 0, 0]]), np.array([[0.0, 1, 0]]))
    for p, q in [((0.2, 0.2, 1.0), (0.2, 0.2, 0)), ((-1.0, -1, 0), (0, 0, 0)),
                 ((2.0, 0.5, 0), (1, 0, 0)), ((1.0, 1, 0), (0.5, 0.5, 0)),
                 ((0.5, -1, 0), (0.5, 0, 0)), ((-1.0, 0.5, 0), (0, 0.5, 0))]:
        assert np.allclose(closest_points(np.array([p]), a, b, c)[0], q)


def test_aperture_and_correlation():
    fist = GloveFrame(t=0, bend=(1.0,) * 5, bend_norm=(1.0,) * 5)
    open_hand = GloveFrame(t=0, bend=(0.0,) * 5, bend_norm=(0.0,) * 5)
    assert aperture(fist) == 0.0 and aperture(open_hand) == 1.0
    x = np.sin(np.linspace(0, 10, 200))
    assert correlation(x, 2 * x + 1) > 0.999 and correlation(x, -x) < -0.999
    assert correlation(x, np.ones(200)) == 0.0


def test_every_metric_takes_a_blown_up_skin_without_raising():
    """NaN or infinite vertices (a skin whose springs blew up) are measured where finite and
    never raise — it once ended ``perform`` in a scipy traceback."""
    from app.control.metrics import MouthGauge

    pipe = build_pipeline(load_puppet(PUPPETS / "frog.xml"), collision=False)
    lips = LipCrossingTest(pipe.rest_vertices, pipe.faces, pipe.lip_sides)
    broken = np.array(pipe.rest_vertices, dtype=np.float64)
    broken[::7] = np.nan
    broken[3::11] = np.inf
    depth = lips.penetration(broken)
    # what is left is the shut mouth at rest (0 deep) with holes in its lips, which the vertex
    # heuristic reads as shallow dents (0.017 of the frog's 2-unit size), never as NaN
    assert lips.penetration(pipe.rest_vertices) == 0.0
    assert np.isfinite(depth) and 0.0 <= depth < 0.05
    assert lips.penetration(np.full_like(broken, np.nan)) == 0.0
    assert isinstance(lips.crosses(broken), bool)  # the heuristic answers, whatever it reads
    from app.control.metrics import LipIntersections

    exact = LipIntersections(pipe.rest_vertices, pipe.faces, pipe.lip_sides)
    assert exact.rest == 0 and exact.count(broken) == 0  # a blown-up frame is never shown
    upper, lower = (np.zeros(len(broken), bool) for _ in range(2))
    upper[pipe.lip_sides[0][0]] = True
    lower[pipe.lip_sides[0][1]] = True
    gauge = MouthGauge(pipe.rest_vertices, np.zeros(3), np.array([1.0, 0, 0]), upper, lower)
    assert isinstance(gauge.angle(broken), float)
    assert correlation([0.1, np.nan, 0.3, 0.5, 0.2], [1.0, 2.0, np.inf, 4.0, 1.5]) == \
        correlation([0.1, 0.5, 0.2], [1.0, 4.0, 1.5])
