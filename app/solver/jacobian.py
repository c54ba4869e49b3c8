"""Jacobian inverse kinematics (THESIS ch. 4): the comparison solver and benchmark baseline.

- geometric Jacobian, columns a_j × (E − P_j) for hinges (eq. 4.7), a_j for sliders, plus
  the orientation rows a_j (0 for sliders) when m = 6;
- pseudo-inverse for the regular (J⁻¹ by LU, eq. 4.9), over-determined ((JᵀJ)⁻¹Jᵀ, eq. 4.10)
  and under-determined (Jᵀ(JJᵀ)⁻¹, eq. 4.11) cases, or by SVD;
- damped least squares with target clamping (Buss & Kim 2005), honouring the joint limits
  (numba kernel ``ccd_kernels.dls_solve``; numpy reference ``dls_step_reference``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from app.solver import ccd_kernels as K
from app.solver.ccd import Effector, Workspace, effector_pose, pack_effectors
from app.solver.chain import KIND_TRANSLATION, ChainArrays
from app.solver.fk import base_frame, frames_reference


def geometric_jacobian(chain: ChainArrays, q: np.ndarray, eff: Effector,
                       base: np.ndarray | None = None, orientation: bool = False) -> np.ndarray:
    """(3 or 6, n) Jacobian of the effector position (and orientation) w.r.t. all DOFs;
    DOFs not between the effector and the base get zero columns."""
    R, P = frames_reference(chain, q, base)
    R0, p0 = base_frame(chain, base)
    E, _ = effector_pose(chain, R, P, R0, p0, eff)
    J = np.zeros((6 if orientation else 3, chain.n))
    for k in chain.path_to_base(eff.frame, eff.stop):
        a = (R0 if chain.parent[k] < 0 else R[chain.parent[k]]) @ chain.axis[k]
        if chain.kind[k] == KIND_TRANSLATION:
            J[:3, k] = a
        else:
            J[:3, k] = np.cross(a, E - P[k])   # eq. 4.7
            if orientation:
                J[3:, k] = a
    return J


def pseudo_inverse(J: np.ndarray, method: str = "auto") -> np.ndarray:
    """J⁺ by the thesis's three cases (``auto``: LU for square and full rank, normal
    equations otherwise) or by SVD (``svd``), which also copes with singular poses."""
    m, n = J.shape
    if method == "svd":
        return np.linalg.pinv(J)
    if m == n:                                         # eq. 4.9
        lu = scipy.linalg.lu_factor(J)
        return scipy.linalg.lu_solve(lu, np.eye(m))
    if m > n:                                          # eq. 4.10
        return np.linalg.solve(J.T @ J, J.T)
    return J.T @ np.linalg.solve(J @ J.T, np.eye(m))   # eq. 4.11


def pinv_step(chain: ChainArrays, q: np.ndarray, eff: Effector, base: np.ndarray | None = None,
              method: str = "svd") -> np.ndarray:
    """One Newton step Θ ← Θ + J⁺ e on the position, clamped to the joint limits."""
    R, P = frames_reference(chain, q, base)
    R0, p0 = base_frame(chain, base)
    E, _ = effector_pose(chain, R, P, R0, p0, eff)
    J = geometric_jacobian(chain, q, eff, base)
    return np.clip(q + pseudo_inverse(J, method) @ (eff.goal - E), chain.lo, chain.hi)


def dls_step_reference(chain: ChainArrays, q: np.ndarray, effectors: list[Effector],
                       damping: float, clamp: float = 1e300,
                       base: np.ndarray | None = None) -> np.ndarray:
    """Numpy DLS step mirroring the kernel: stacked position rows, clamped error, columns of
    DOFs pinned at a limit and pushed outward removed once, step and result clamped."""
    R, P = frames_reference(chain, q, base)
    R0, p0 = base_frame(chain, base)
    J = np.vstack([geometric_jacobian(chain, q, e, base) for e in effectors])
    err = []
    for eff in effectors:
        E, _ = effector_pose(chain, R, P, R0, p0, eff)
        d = eff.goal - E
        nrm = np.linalg.norm(d)
        err.append(d * clamp / nrm if nrm > clamp else d)
    e = np.concatenate(err)
    for _ in range(2):
        A = J @ J.T + damping**2 * np.eye(J.shape[0])
        dq = J.T @ np.linalg.solve(A, e)
        pinned = ((q >= chain.hi) & (dq > 0)) | ((q <= chain.lo) & (dq < 0))
        if not pinned.any():
            break
        J = J.copy()
        J[:, pinned] = 0.0
    dq = np.clip(dq, -chain.max_step, chain.max_step)
    return np.clip(q + dq, chain.lo, chain.hi)


@dataclass
class DLSResult:
    q: np.ndarray
    iterations: int
    error: float


def solve_dls(chain: ChainArrays, q: np.ndarray, effectors: list[Effector], tol: float,
              damping: float, clamp: float, max_iters: int = 200,
              base: np.ndarray | None = None, workspace: Workspace | None = None) -> DLSResult:
    """Iterate DLS until the summed squared position error is below tol²."""
    n, m = chain.n, len(effectors)
    ws = workspace if workspace is not None and workspace.fits(n, m, 1) else Workspace(n, m, 1)
    pk = pack_effectors(chain, effectors)
    R0, p0 = base_frame(chain, base)
    out = np.array(q, dtype=np.float64)
    it, err = K.dls_solve(chain.parent, chain.offset, chain.pivot_rest, chain.axis, chain.kind,
                          chain.lo, chain.hi, chain.max_step, chain.base_origin, R0, p0, out,
                          pk.frame, pk.point, pk.axes, pk.goal, pk.goal_axes,
                          np.zeros(m), tol * tol, max_iters, damping, clamp, ws.R, ws.P, ws.M,
                          ws.E, ws.Ue, ws.J, ws.A, ws.rhs, ws.y, ws.active, ws.ones)
    return DLSResult(out, int(it), float(err))
