"""Lip collision: driving the frog's lower lip up into the upper lip never makes them cross."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.model.io.puppet_xml import load_puppet
from app.solver.collision import (
    crossing_edges,
    lip_pairs_from_rig,
    lip_triangles,
)
from app.solver.pipeline import build_pipeline, run_frame
from app.solver.triangle_intersection import count_crossings

FROG = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"


def _close_jaw(angle):
    """Lower jaw (bones 3-5) about the hinge at the back of the mouth; negative = up."""
    pivot = np.array([0.0, 0.95, -0.14])
    c, s = np.cos(angle), np.sin(angle)
    t = np.eye(4)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    t[:3, 3] = pivot - t[:3, :3] @ pivot
    return np.repeat(t[None], 3, axis=0)


def _drive(collision):
    """Close the lower jaw 25° past closed; the most lip-through-lip triangle pairs seen
    (the exact triangle-triangle test between the two lips' whole surfaces)."""
    pipe = build_pipeline(load_puppet(FROG), collision=collision)
    (upper, lower), = pipe.lip_sides
    lip_a = lip_triangles(pipe.faces, upper, lower)
    lip_b = lip_triangles(pipe.faces, lower, upper)
    worst = 0
    for f in range(24):  # up to 25° past closed, well into the upper jaw
        verts = run_frame(pipe, np.array([3, 4, 5]), _close_jaw(-np.radians(25) * min(1, f / 12)))
        if f % 6 == 5:
            worst = max(worst, count_crossings(verts, lip_a, lip_b))
    return worst, pipe


def test_frog_has_one_mouth():
    assert lip_pairs_from_rig(load_puppet(FROG).rig) == [(1, 2)]


def test_lower_lip_driven_into_upper_lip_never_crosses_it():
    # exact pairs, not max_penetration: 25° past closed the lower jaw's front bulges out in
    # front of the upper lip's, and the pseudo-normal clearance then reads the upper front
    # face as "behind" the lower jaw (0.085) although no lip triangle passes through the other
    worst, pipe = _drive(collision=True)
    without, _ = _drive(collision=False)
    assert without > 100  # the drive really pushes the lips through each other
    assert worst == 0


def _push(pipe, degrees, frames=30):
    """Rotate the lower lip up ``degrees`` past closed (over 10 frames), hold; the most edges
    of one lip piercing the other seen on the way, and the last hull."""
    (upper, lower), = pipe.lip_sides
    most = 0
    for f in range(frames):
        verts = run_frame(pipe, np.array([3, 4, 5]),
                          _close_jaw(-np.radians(degrees) * min(1, f / 10)))
        if f % 10 == 9:
            most = max(most, crossing_edges(verts, pipe.faces, upper, lower))
    return most, verts


@pytest.mark.parametrize("degrees", [10, 20, 40])
def test_any_push_of_the_lower_lip_into_the_upper_never_crosses_or_explodes(degrees):
    puppet = load_puppet(FROG)
    pipe = build_pipeline(puppet)
    crossings, verts = _push(pipe, degrees)
    assert crossings == 0
    assert np.isfinite(verts).all()
    assert np.abs(verts - pipe.rest_vertices).max() < 0.5  # pressed together, not blown up
    without, _ = _push(build_pipeline(puppet, collision=False), degrees)
    assert without > 0  # the push really drives the surfaces through each other
