"""numba kernels of the skin agree with their numpy references: to 1e-9 in float64, XPBD's
float32 sub-steps (the default) to their rounding of a frame's motion."""

from __future__ import annotations

import numpy as np
import pytest

from app.model.skin_parameters import ConstraintMethod, SkinParameters, SkinSolver
from app.solver import skin_kernels as K
from app.solver import skin_reference as R
from app.solver.skin import build_puppet_skin, step_frame


def _grid(n=12):
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    verts = np.column_stack([x.ravel(), y.ravel(), 0.1 * np.sin(3 * x.ravel())])
    idx = np.arange(n * n).reshape(n, n)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[:-1, 1:].ravel(), idx[1:, 1:].ravel()
    faces = np.vstack([np.column_stack([a, b, c]), np.column_stack([b, d, c])])
    return verts, faces


def test_lbs_matches_reference():
    rng = np.random.default_rng(0)
    rest = rng.normal(size=(3, 50))
    idx = rng.integers(0, 4, size=(50, 3))
    w = rng.random((50, 3))
    w /= w.sum(1, keepdims=True)
    mats = rng.normal(size=(4, 3, 4))
    out = np.zeros_like(rest)
    K.lbs_kernel(rest, idx, w, mats, out)
    assert np.abs(out - R.lbs(rest, idx, w, mats)).max() < 1e-9


@pytest.mark.parametrize("solver,method", [(SkinSolver.XPBD, ConstraintMethod.CIRCUMSTANCE),
                                           (SkinSolver.EULER, ConstraintMethod.SPRINGS),
                                           (SkinSolver.EULER, ConstraintMethod.CIRCUMSTANCE),
                                           (SkinSolver.VERLET, ConstraintMethod.SPRINGS)])
@pytest.mark.parametrize("precision", [np.float32, np.float64])
def test_frame_kernels_match_reference(solver, method, precision):
    verts, faces = _grid()
    params = SkinParameters(solver=solver, constraint_method=method, substeps=6,
                            apply_gravity=True, gravity=0.05, compliance=1e-4)
    skin = build_puppet_skin(verts, faces, np.tile([0, 0, 0.05], (len(verts), 1)), params)
    skin.system.set_precision(precision)
    twin = skin.system.copy()
    rng = np.random.default_rng(1)
    for _ in range(3):
        targets = skin.system.anchor_target + rng.normal(0, 0.05, skin.system.anchor_target.shape)
        step_frame(skin.system, targets, params, backend="numba")
        step_frame(twin, targets, params, backend="numpy")
    # float32 touches XPBD only; the anchors jump 0.05 a frame here
    single = precision is np.float32 and solver is SkinSolver.XPBD
    tol_pos, tol_vel = (1e-6, 1e-3) if single else (1e-9, 1e-9)
    assert np.abs(skin.system.pos - twin.pos).max() < tol_pos
    assert np.abs(skin.system.vel - twin.vel).max() < tol_vel
    assert np.abs(skin.system.pos - skin.system.prev).max() > 1e-4  # it really moved


@pytest.mark.parametrize("fix_velocity", [False, True])
def test_separation_kernel_matches_reference(fix_velocity):
    rng = np.random.default_rng(2)
    n = 200
    pos = rng.normal(0, 0.05, (3, n))
    vel = rng.normal(0, 1.0, (3, n))
    inv = np.ones(n)
    inv[::7] = 0.0  # kinematic particles are never pushed
    q = np.arange(0, n, 2)
    sign = np.where(rng.random(len(q)) < 0.5, 1.0, -1.0)
    margins = np.full(len(q), 0.01)
    f0, f1 = rng.normal(0, 0.02, (3, len(q))), rng.normal(0, 0.02, (3, len(q)))
    n0 = np.tile([[0.0], [1.0], [0.0]], len(q)) + rng.normal(0, 0.1, (3, len(q)))
    n1 = n0 + rng.normal(0, 0.1, (3, len(q)))
    args = (q, sign, margins, f0, f1, n0, n1, 0.375, fix_velocity)
    a, va, b, vb = pos.copy(), vel.copy(), pos.copy(), vel.copy()
    K.separate_kernel(a, va, inv, *args)
    R.separate(b, vb, inv, *args)
    assert np.abs(a - b).max() < 1e-9
    assert np.abs(va - vb).max() < 1e-9
    assert np.abs(a - pos).max() > 1e-3  # some points were pushed out
    assert np.array_equal(a[:, ::7], pos[:, ::7])
    if fix_velocity:
        assert np.abs(va - vel).max() > 1e-3


def test_frame_kernels_with_lip_collision_match_reference():
    from pathlib import Path

    from app.model.io.puppet_xml import load_puppet
    from app.solver.pipeline import build_pipeline, run_frame

    frog = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"
    puppet = load_puppet(frog)
    t = np.eye(4)
    c, s = np.cos(-0.3), np.sin(-0.3)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    pivot = np.array([0.0, 0.95, -0.14])
    t[:3, 3] = pivot - t[:3, :3] @ pivot
    for solver, precision, tol in ((SkinSolver.XPBD, np.float32, 1e-7),
                                   (SkinSolver.XPBD, np.float64, 1e-9),
                                   (SkinSolver.EULER, np.float32, 1e-9)):
        params = SkinParameters(solver=solver, substeps=4)
        a = build_pipeline(puppet, params)
        a.skin.system.set_precision(precision)
        b = build_pipeline(puppet, params, backend="numpy")
        for _ in range(2):
            va = run_frame(a, np.array([3, 4, 5]), np.repeat(t[None], 3, 0))
            vb = run_frame(b, np.array([3, 4, 5]), np.repeat(t[None], 3, 0))
        assert np.abs(va - vb).max() < tol, (solver, precision)
        assert np.abs(va - a.rest_vertices).max() > 1e-2  # the jaw opened


def test_separating_surface_feet_kernel_matches_reference():
    from pathlib import Path

    from app.model.io.puppet_xml import load_puppet
    from app.solver.pipeline import build_pipeline

    frog = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"
    pipe = build_pipeline(load_puppet(frog), SkinParameters(substeps=4))
    surface = pipe.collision
    rng = np.random.default_rng(3)
    moved = pipe.skin.system.anchor_target + rng.normal(0, 0.01,
                                                        pipe.skin.system.anchor_target.shape)
    fa, na = surface.feet(moved, "numba")
    fb, nb = surface.feet(moved, "numpy")
    assert fa.shape == (3, len(surface.queries))
    assert np.abs(fa - fb).max() < 1e-9
    assert np.abs(na - nb).max() < 1e-9
    assert np.allclose(np.linalg.norm(na, axis=0), 1.0)


def test_max_offset_matches_numpy_and_sees_nan():
    rng = np.random.default_rng(4)
    pos = rng.normal(0, 3.0, (3, 500))
    centre = rng.normal(0, 1.0, 3)
    assert K.max_offset(pos, centre) == np.abs(pos - centre[:, None]).max()
    pos[1, 250] = np.nan  # a diverged particle must fail the blow-up test's "<="
    assert not K.max_offset(pos, centre) <= 1e300
    assert K.max_offset(np.zeros((3, 0)), centre) == 0.0


@pytest.mark.parametrize("precision,tol", [(np.float32, 1e-6), (np.float64, 1e-9)])
def test_xpbd_length_limits_engage_and_match_reference(precision, tol):
    """Tight limits (0.9..1.1 of rest) under large anchor jumps: many springs take the limit
    path; the kernel's early test (on the length before the step) must not skip one."""
    verts, faces = _grid()
    params = SkinParameters(substeps=3, compliance=1e-2, minimum_spring_length=0.9,
                            maximum_spring_length=1.1)
    skin = build_puppet_skin(verts, faces, np.tile([0, 0, 0.05], (len(verts), 1)), params)
    skin.system.set_precision(precision)
    twin = skin.system.copy()
    free = skin.system.copy()
    loose = SkinParameters(**{**vars(params), "use_constraints": False})
    rng = np.random.default_rng(5)
    for _ in range(3):
        targets = skin.system.anchor_target + rng.normal(0, 0.08, skin.system.anchor_target.shape)
        step_frame(skin.system, targets, params, backend="numba")
        step_frame(twin, targets, params, backend="numpy")
        step_frame(free, targets, loose, backend="numba")
    assert np.abs(skin.system.pos - twin.pos).max() < tol
    assert np.abs(skin.system.pos - free.pos).max() > 1e-4  # the limits changed the result


def test_frame_kernels_run_in_threads_with_the_same_bits():
    """The frame kernels release the GIL (bake and render overlap in threads): two systems
    stepped at once in two threads end exactly where stepping them one after the other
    does."""
    from concurrent.futures import ThreadPoolExecutor

    verts, faces = _grid(20)
    runs = {}
    for solver in (SkinSolver.XPBD, SkinSolver.VERLET):
        params = SkinParameters(solver=solver, substeps=8)
        skin = build_puppet_skin(verts, faces, np.tile([0, 0, 0.05], (len(verts), 1)), params)
        rng = np.random.default_rng(6)
        moves = [skin.system.anchor_target + rng.normal(0, 0.03, skin.system.anchor_target.shape)
                 for _ in range(4)]
        runs[solver] = (skin.system, params, moves)

    def play(system, params, moves):
        for targets in moves:
            step_frame(system, targets, params)
        return system.pos

    alone = [play(s.copy(), p, m) for s, p, m in runs.values()]
    with ThreadPoolExecutor(2) as pool:
        together = list(pool.map(lambda run: play(run[0].copy(), run[1], run[2]), runs.values()))
    for a, b in zip(alone, together, strict=True):
        assert np.array_equal(a, b)
    assert K.xpbd_frame_kernel.targetoptions["nogil"]
    assert K.explicit_frame_kernel.targetoptions["nogil"]
    assert K.lbs_kernel.targetoptions["nogil"]
