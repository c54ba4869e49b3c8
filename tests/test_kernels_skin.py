"""numba kernels of the skin agree with their numpy references to 1e-9."""

from __future__ import annotations

import numpy as np
import pytest

from app.model.skin_parameters import ConstraintMethod, SkinParameters, SkinSolver
from app.solver import skin_kernels as K
from app.solver import skin_reference as R
from app.solver.skin import CollisionSet, build_puppet_skin, step_frame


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
def test_frame_kernels_match_reference(solver, method):
    verts, faces = _grid()
    params = SkinParameters(solver=solver, constraint_method=method, substeps=6,
                            apply_gravity=True, gravity=0.05, compliance=1e-4)
    skin = build_puppet_skin(verts, faces, np.tile([0, 0, 0.05], (len(verts), 1)), params)
    twin = skin.system.copy()
    rng = np.random.default_rng(1)
    for _ in range(3):
        targets = skin.system.anchor_target + rng.normal(0, 0.05, skin.system.anchor_target.shape)
        step_frame(skin.system, targets, params, backend="numba")
        step_frame(twin, targets, params, backend="numpy")
    assert np.abs(skin.system.pos - twin.pos).max() < 1e-9
    assert np.abs(skin.system.vel - twin.vel).max() < 1e-9
    assert np.abs(skin.system.pos - skin.system.prev).max() > 1e-4  # it really moved


def test_collision_kernel_matches_brute_force_reference():
    rng = np.random.default_rng(2)
    verts, faces = _grid(10)
    n = len(verts)
    pos = np.zeros((3, 2 * n))
    pos[:, :n] = verts.T
    pos[:, n:] = (verts + [0, 0, 0.02]).T + rng.normal(0, 0.03, (3, n))
    inv = np.ones(2 * n)
    coll = CollisionSet(queries=np.arange(n, 2 * n), qcode=np.ones(n, np.int64),
                        margins=np.full(n, 0.01), tris=faces, tcode=np.zeros(len(faces), np.int64),
                        radius=0.08)
    a, b = pos.copy(), pos.copy()
    K.collide_kernel(a, inv, *coll.kernel_args())
    R.collide(b, inv, *coll.reference_args())
    assert np.abs(a - b).max() < 1e-9
    assert np.abs(a - pos).max() > 1e-3  # some points were pushed out
