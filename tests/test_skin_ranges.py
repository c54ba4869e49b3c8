"""Dock ranges are what the solvers can take (issue 13): at every value the Skin Simulation
dock accepts (its ranges are the model's declared ones, ends included), for each of its
solvers, the skin stays finite without being rescued and the hull stays within 5 % of the
puppet's size of the rig's target while the rig moves."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.model.io.puppet_xml import load_puppet
from app.model.ranges import declared_ranges
from app.model.skin_parameters import ConstraintMethod, SkinParameters, SkinSolver
from app.solver.pipeline import build_pipeline, run_frame

FROG = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"
JAW = np.array([3, 4, 5])  # the frog's lower jaw, hinged at PIVOT
PIVOT = np.array([0.0, 0.95, -0.14])
RANGES = declared_ranges(SkinParameters)


def _value(name: str) -> st.SearchStrategy:
    """Every value of the field's range, its two ends drawn often."""
    r = RANGES[name]
    low = r.low if not r.low_open else r.low + 1e-3 * (r.high - r.low)
    high = r.high if not r.high_open else r.high - 1e-3 * (r.high - r.low)
    if isinstance(getattr(SkinParameters(), name), int):
        inner = st.integers(int(np.ceil(low)), int(high))
        return st.one_of(st.sampled_from([int(np.ceil(low)), int(high)]), inner)
    return st.one_of(st.sampled_from([low, high]), st.floats(low, high))


def _params(solver: SkinSolver) -> st.SearchStrategy:
    fields = {name: _value(name) for name in RANGES}
    return st.builds(SkinParameters, solver=st.just(solver), use_constraints=st.booleans(),
                     constraint_method=st.sampled_from(list(ConstraintMethod)),
                     apply_gravity=st.booleans(), **fields)


def _rot_x(pivot: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    t = np.eye(4)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    t[:3, 3] = pivot - t[:3, :3] @ pivot
    return t


def _worst_offset(params: SkinParameters, frames: int = 30) -> tuple[float, int]:
    """Largest hull-to-target distance while the frog talks (the jaw swings 0.3 rad, about
    1.2 rad/s at 120 frames a second: a brisk talk), in puppet sizes, and the number of
    recoveries."""
    pipe = build_pipeline(load_puppet(FROG), params, collision=False)
    assert not params.problems()
    size = float(np.linalg.norm(np.ptp(pipe.rest_vertices, axis=0)))
    worst = 0.0
    for f in range(frames):
        t = np.repeat(_rot_x(PIVOT, 0.3 * np.sin(0.15 * f))[None], 3, axis=0)
        verts = run_frame(pipe, JAW, t)
        assert np.isfinite(verts).all()
        goal = pipe.skin.system.anchor_target.T
        worst = max(worst, float(np.linalg.norm(verts - goal, axis=1).max()) / size)
    return worst, pipe.recoveries


def _check(params: SkinParameters) -> None:
    worst, recoveries = _worst_offset(params)
    assert recoveries == 0, params  # stable by itself, not rescued
    assert worst <= 0.05, (worst, params)


SETTINGS = settings(max_examples=10, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(_params(SkinSolver.XPBD))
def test_xpbd_takes_every_value_the_dock_accepts(params):
    _check(params)


@SETTINGS
@given(_params(SkinSolver.EULER))
def test_euler_takes_every_value_the_dock_accepts(params):
    _check(params)


@SETTINGS
@given(_params(SkinSolver.VERLET))
def test_verlet_takes_every_value_the_dock_accepts(params):
    _check(params)


def test_ffd_at_joints_from_the_parameters_bends_the_skin_finitely():
    """"FFD at joints" in the dock gives every bone-to-bone joint a lattice; the frame stays
    finite and close to the rig."""
    import dataclasses

    from app.model.io.puppet_xml import load_puppet as load

    teddy = load(FROG.parent / "teddy.xml")
    params = dataclasses.replace(teddy.skin, use_ffd=True)
    pipe = build_pipeline(teddy, params, collision=False)
    plain = build_pipeline(teddy, dataclasses.replace(params, use_ffd=False), collision=False)
    assert pipe.ffd_joints and not plain.ffd_joints
    ids = pipe.weights.element_ids
    centre = pipe.rest_vertices.mean(axis=0)
    size = float(np.linalg.norm(np.ptp(pipe.rest_vertices, axis=0)))
    t = np.stack([_rot_x(centre, 0.1 * (e % 3)) for e in range(len(ids))])
    for _ in range(3):
        verts = run_frame(pipe, ids, t)
        other = run_frame(plain, ids, t)
    assert np.isfinite(verts).all()
    assert 0 < np.abs(verts - other).max() < 0.05 * size  # FFD changes the bend, a little
