"""Issue 13, "stable by construction": the explicit solvers cut each of the artist's timesteps
into as many pieces as their stability bound needs, so every value the Skin Simulation dock
accepts gives a finite skin; and a frame that still comes out non-finite puts the last good
state back instead of showing NaN."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.model.io.puppet_xml import load_puppet
from app.model.ranges import range_of
from app.model.skin_parameters import ConstraintMethod, SkinParameters, SkinSolver
from app.solver import skin as skin_module
from app.solver.pipeline import build_pipeline, run_frame
from app.solver.skin import EXPLICIT_STEPS_PER_FRAME, SpringSystem, explicit_pieces, step_frame

EGG = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "egg.xml"
STIFFEST = range_of(SkinParameters, "spring_constant").high
LONGEST_STEP = range_of(SkinParameters, "timestep").high


def _rot_x(pivot: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    t = np.eye(4)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    t[:3, 3] = pivot - t[:3, :3] @ pivot
    return t


def _bend(pipe, frames: int) -> np.ndarray:
    """Each element swings on its own (the rig bends, as a talking mouth does)."""
    ids = pipe.weights.element_ids
    centre = pipe.rest_vertices.mean(axis=0)
    verts = pipe.hull_vertices()
    for f in range(frames):
        T = np.stack([_rot_x(centre, 0.4 * np.sin(0.6 * f + e)) for e in range(len(ids))])
        verts = run_frame(pipe, ids, T)
    return verts


def _one_spring(k_mass_ratio: float) -> SpringSystem:
    """A unit mass on a spring from a fixed point: it rings at omega = sqrt(k / m)."""
    return SpringSystem.build(np.array([[0.0, 0.0, 0.0], [0.0, -1.0, 0.0]]),
                              np.array([0.0, k_mass_ratio]), np.array([[0, 1]]), 0.0,
                              anchors=np.array([0]))


@pytest.mark.parametrize("solver", [SkinSolver.EULER, SkinSolver.VERLET])
@pytest.mark.parametrize("method", list(ConstraintMethod))
@pytest.mark.parametrize("damping", [range_of(SkinParameters, "spring_velocity_damping").low,
                                     range_of(SkinParameters, "spring_velocity_damping").high])
def test_the_stiffest_longest_step_the_dock_allows_stays_finite(solver, method, damping):
    params = SkinParameters(solver=solver, spring_constant=STIFFEST, timestep=LONGEST_STEP,
                            spring_velocity_damping=damping, constraint_method=method,
                            substeps=4)
    pipe = build_pipeline(load_puppet(EGG), params, collision=False)
    size = float(np.linalg.norm(np.ptp(pipe.rest_vertices, axis=0)))
    verts = _bend(pipe, 6)
    assert explicit_pieces(pipe.skin.system, params) > 1
    assert np.isfinite(verts).all()
    assert pipe.recoveries == 0  # stable by itself, not rescued
    assert np.abs(verts - pipe.rest_vertices).max() < size


def test_the_pieces_keep_each_step_inside_the_stability_limit():
    system = _one_spring(400.0)  # omega = 20 per time unit: a thesis step of 0.2 is 4 / omega
    params = SkinParameters(solver=SkinSolver.EULER, spring_constant=1.0, timestep=0.2,
                            spring_velocity_damping=0.0, use_constraints=False, substeps=1)
    pieces = explicit_pieces(system, params)
    omega = 20.0
    # the bound is a safe one (Gershgorin, 0.9 margin) but not a wasteful one
    assert 2.0 / omega / (params.timestep / pieces) >= 1.0
    assert params.timestep / pieces > 0.2 * (2.0 / omega)


@pytest.mark.parametrize("solver", [SkinSolver.EULER, SkinSolver.VERLET])
def test_cutting_the_step_is_what_keeps_a_stiff_spring_from_blowing_up(solver, monkeypatch):
    params = SkinParameters(solver=solver, spring_constant=1.0, timestep=0.2,
                            spring_velocity_damping=0.0, use_constraints=False, substeps=1)

    def ring(frames: int) -> float:
        system = _one_spring(400.0)
        system.pos[1, 1] = -1.1  # pulled 0.1 down, let go
        system.prev[:, :] = system.pos
        for _ in range(frames):
            step_frame(system, None, params, backend="numpy")
        return float(abs(system.pos[1, 1] + 1.0))

    assert ring(200) < 0.2  # rings about its rest length with the amplitude it was given
    monkeypatch.setattr(skin_module, "explicit_pieces", lambda system, params: 1)
    with np.errstate(all="ignore"):  # uncut, it overflows: that is the point
        assert not ring(200) < 10.0  # the thesis step uncut: 4 / omega, far past 2 / omega


def test_verlet_keeps_its_speed_when_the_step_is_cut_finer():
    system = SpringSystem.build(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]),
                                np.array([1.0, 1.0]), np.zeros((0, 2), np.int64), 0.0,
                                anchors=np.zeros(0, np.int64))
    coarse = SkinParameters(solver=SkinSolver.VERLET, spring_constant=0.0, timestep=0.1,
                            spring_velocity_damping=0.0, use_constraints=False, substeps=1)
    system.prev[0, :] = system.pos[0, :] - 0.05  # moving +x at 0.5 per time unit
    step_frame(system, None, coarse, backend="numpy")
    before = system.pos[0, 0]
    system.explicit_h[0] = 0.1
    fine = SkinParameters(**{**vars(coarse), "timestep": 0.01})  # the artist shortens it
    step_frame(system, None, fine, backend="numpy")
    # a frame is EXPLICIT_STEPS_PER_FRAME of the new, shorter timesteps at the same speed
    assert system.pos[0, 0] - before == pytest.approx(0.5 * 0.01 * EXPLICIT_STEPS_PER_FRAME,
                                                      rel=1e-9)


def test_a_frame_that_blows_up_puts_the_last_good_state_back(monkeypatch):
    params = SkinParameters(solver=SkinSolver.EULER, spring_constant=STIFFEST, timestep=1.0,
                            spring_velocity_damping=0.2, use_constraints=False, substeps=4)
    pipe = build_pipeline(load_puppet(EGG), params, collision=False)
    good = _bend(pipe, 2)
    monkeypatch.setattr(skin_module, "explicit_pieces", lambda system, params: 1)
    after = _bend(pipe, 3)
    assert pipe.recoveries >= 1 and pipe.recovered
    assert np.isfinite(after).all()
    assert np.abs(after - good).max() < np.linalg.norm(np.ptp(good, axis=0))
    monkeypatch.undo()
    _bend(pipe, 2)  # cut finer again, the skin goes on from the good state
    assert not pipe.recovered
    assert np.isfinite(pipe.hull_vertices()).all()
