"""Jacobian inverse kinematics (THESIS ch. 4): the comparison solver and benchmark baseline.

- geometric Jacobian, columns a_j × (E − P_j) for hinges (eq. 4.7), a_j for sliders, plus
  the orientation rows a_j (0 for sliders) when m = 6;
- pseudo-inverse for the regular (J⁻¹ by LU, eq. 4.9), over-determined ((JᵀJ)⁻¹Jᵀ, eq. 4.10)
  and under-determined (Jᵀ(JJᵀ)⁻¹, eq. 4.11) cases, or by SVD;
- damped least squares with target clamping (Buss & Kim 2005), with orientation rows for
  effectors that have an orientation goal (numba kernel ``ccd_kernels.dls_solve``; numpy
  reference ``dls_step_reference``).

Both honour every joint limit the CCD honours: a step is clamped to the ranges, then each
joint is projected onto its cone and twist limits (``constraints.project_joint_reference``,
the kernel's ``project_joint``), so no solver can leave the admissible poses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from app.solver import ccd_kernels as K
from app.solver.ccd import (
    IDENTITY4,
    Effector,
    Workspace,
    angle_tolerance,
    cached_pack,
    cached_workspace,
    effector_pose,
)
from app.solver.chain import KIND_TRANSLATION, ChainArrays
from app.solver.constraints import (
    limit_rows_reference,
    project_joint_reference,
    tangent_columns_reference,
)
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


def project_limits_reference(chain: ChainArrays, q: np.ndarray) -> np.ndarray:
    """q clamped to the ranges and every joint projected onto its cone and twist limits."""
    q = np.clip(np.asarray(q, dtype=np.float64), chain.lo, chain.hi)
    for j in range(len(chain.joint_first)):
        q = project_joint_reference(chain, j, q)
    return q


def pinv_step(chain: ChainArrays, q: np.ndarray, eff: Effector, base: np.ndarray | None = None,
              method: str = "svd") -> np.ndarray:
    """One Newton step Θ ← Θ + J⁺ e on the position, kept within every joint limit."""
    R, P = frames_reference(chain, q, base)
    R0, p0 = base_frame(chain, base)
    E, _ = effector_pose(chain, R, P, R0, p0, eff)
    J = geometric_jacobian(chain, q, eff, base)
    return project_limits_reference(chain, q + pseudo_inverse(J, method) @ (eff.goal - E))


def orientation_error(U: np.ndarray, goal_axes: np.ndarray) -> np.ndarray:
    """½ Σ_j u_je × u_jg: the small rotation (axis · sin θ) taking the effector's axes onto
    the goal's."""
    return 0.5 * np.cross(U.T, goal_axes.T).sum(axis=0)


def _clamped(v: np.ndarray, clamp: float) -> np.ndarray:
    nrm = float(np.linalg.norm(v))
    return v * clamp / nrm if nrm > clamp else v


def dls_step_reference(chain: ChainArrays, q: np.ndarray, effectors: list[Effector],
                       damping: float, clamp: float = 1e300,
                       base: np.ndarray | None = None) -> np.ndarray:
    """Numpy DLS step mirroring the kernel: stacked position rows (and √w_o-scaled
    orientation rows), clamped errors, columns of DOFs pinned at a range end and pushed
    outward removed once, step and result clamped, then the cone/twist projection."""
    R, P = frames_reference(chain, q, base)
    R0, p0 = base_frame(chain, base)
    rows, err = [], []
    for eff in effectors:
        E, U = effector_pose(chain, R, P, R0, p0, eff)
        J6 = geometric_jacobian(chain, q, eff, base, orientation=True)
        rows.append(J6[:3])
        err.append(_clamped(eff.goal - E, clamp))
        if eff.w_o > 0:
            s = math.sqrt(eff.w_o)
            rows.append(s * J6[3:])
            err.append(_clamped(s * orientation_error(U, eff.goal_axes), clamp))
    J0, e = np.vstack(rows), np.concatenate(err)

    def solve(J: np.ndarray) -> np.ndarray:
        return J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(J.shape[0]), e)

    dq = solve(J0)
    pinned = ((q >= chain.hi) & (dq > 0)) | ((q <= chain.lo) & (dq < 0))
    limits = {j: limit_rows_reference(chain, j, q, dq) for j in range(len(chain.joint_first))}
    limits = {j: r for j, r in limits.items() if r}
    if pinned.any() or limits:  # the active set: slide along what the step runs into
        J = J0.copy()
        J[:, pinned] = 0.0
        for j, r in limits.items():
            tangent_columns_reference(J, int(chain.joint_first[j]), r)
        dq = solve(J)
        dq[pinned] = 0.0
    dq = np.clip(dq, -chain.max_step, chain.max_step)
    return project_limits_reference(chain, q + dq)


def _step_inputs(chain: ChainArrays, effectors: list[Effector], base: np.ndarray | None):
    """What one kernel step needs besides q: a workspace whose mask frees the effectors'
    paths, the packed effectors, and the base frame."""
    ws = Workspace(chain.n, len(effectors), 1)
    pk = cached_pack(chain, effectors)
    R0, p0 = base_frame(chain, base)
    ws.mask[:] = 0
    ws.mask[pk.paths] = 1
    return ws, pk, R0, p0


def dls_step(chain: ChainArrays, q: np.ndarray, effectors: list[Effector], damping: float,
             clamp: float = 1e300, base: np.ndarray | None = None) -> np.ndarray:
    """One kernel DLS step (``ccd_kernels.dls_step``) on all DOFs of the effectors' paths."""
    ws, pk, R0, p0 = _step_inputs(chain, effectors, base)
    c = chain
    out = np.array(q, dtype=np.float64)
    K.dls_step(c.parent, c.offset, c.pivot_rest, c.axis, c.kind, c.lo, c.hi, c.max_step,
               c.joint_first, c.joint_count, c.cone_axis, c.cone_cos, c.twist_lo, c.twist_hi,
               c.rest_dir, c.joint_reversed, c.base_origin, R0, p0, out, pk.frame, pk.point,
               pk.axes, pk.goal, pk.goal_axes, pk.w_o, damping, clamp, ws.R, ws.P, ws.M, ws.T,
               ws.Rj, ws.E, ws.Ue, ws.J, ws.A, ws.rhs, ws.y, ws.active, ws.mask, ws.qtmp,
               ws.step, ws.cons, ws.ncons)
    return out


def newton_step_reference(chain: ChainArrays, q: np.ndarray, effectors: list[Effector],
                          mu: float, base: np.ndarray | None = None) -> np.ndarray | None:
    """Numpy damped Newton step on f = ½ Σ ||G − E||² mirroring ``ccd_kernels.newton_step``:
    the Hessian Σ (JᵀJ − Σ_c e_c ∇²E_c) with ∇²E_c by central differences of the
    geometric Jacobian (slow and obviously right), the same active set as
    ``dls_step_reference`` (pinned DOFs dropped, joints on a limit moved along its tangent by
    the projector P: (P H P + μI) Δq = P Jᵀe), then the same clamps and projection. None
    when H + μI is not positive definite."""
    R, P = frames_reference(chain, q, base)
    R0, p0 = base_frame(chain, base)
    n = chain.n
    moving = np.zeros(n, dtype=bool)
    for eff in effectors:
        moving[chain.path_to_base(eff.frame)] = True
    H, g = np.zeros((n, n)), np.zeros(n)
    h = 1e-6
    for eff in effectors:
        E, _ = effector_pose(chain, R, P, R0, p0, eff)
        J = geometric_jacobian(chain, q, eff, base)
        e = eff.goal - E
        g += J.T @ e
        H += J.T @ J
        for i in range(n):
            up, down = np.array(q, dtype=np.float64), np.array(q, dtype=np.float64)
            up[i] += h
            down[i] -= h
            dJ = (geometric_jacobian(chain, up, eff, base)
                  - geometric_jacobian(chain, down, eff, base)) / (2 * h)
            H[i] -= e @ dJ
    H = 0.5 * (H + H.T)

    def solve(free: np.ndarray, limits: dict[int, list[np.ndarray]]) -> np.ndarray | None:
        Pm = np.diag(free.astype(np.float64))
        for j, rows in limits.items():
            f = int(chain.joint_first[j])
            c = len(rows[0])
            block = np.eye(c)
            tangent_columns_reference(block, 0, rows)  # I projected off the rows
            Pm[f:f + c, f:f + c] = block * free[f:f + c]
        A = Pm @ H @ Pm + mu * np.eye(n)
        try:
            np.linalg.cholesky(A)
        except np.linalg.LinAlgError:
            return None
        return np.linalg.solve(A, Pm @ g)

    dq = solve(moving, {})
    if dq is None:
        return None
    pinned = moving & (((q >= chain.hi) & (dq > 0)) | ((q <= chain.lo) & (dq < 0)))
    limits = {j: limit_rows_reference(chain, j, q, dq) for j in range(len(chain.joint_first))}
    limits = {j: r for j, r in limits.items() if r}
    if pinned.any() or limits:
        dq = solve(moving & ~pinned, limits)
        if dq is None:
            return None
    dq = np.clip(dq, -chain.max_step, chain.max_step)
    return project_limits_reference(chain, q + dq)


def newton_step(chain: ChainArrays, q: np.ndarray, effectors: list[Effector], mu: float,
                base: np.ndarray | None = None) -> np.ndarray | None:
    """One kernel Newton step (``ccd_kernels.newton_step``) on all DOFs of the effectors'
    paths; None when the damped Hessian is not positive definite."""
    ws, pk, R0, p0 = _step_inputs(chain, effectors, base)
    c = chain
    out = np.array(q, dtype=np.float64)
    ok = K.newton_step(c.parent, c.offset, c.pivot_rest, c.axis, c.kind, c.lo, c.hi,
                       c.max_step, c.joint_first, c.joint_count, c.cone_axis, c.cone_cos,
                       c.twist_lo, c.twist_hi, c.rest_dir, c.joint_reversed, c.base_origin, R0,
                       p0, out, pk.frame, pk.point, pk.axes, pk.goal, mu, ws.R, ws.P, ws.M,
                       ws.T, ws.Rj, ws.E, ws.Ue, ws.active, ws.mask, ws.qtmp, ws.step, ws.cons,
                       ws.ncons, ws.H)
    return out if ok > 0.0 else None


@dataclass
class DLSResult:
    q: np.ndarray
    iterations: int
    error: float


def solve_dls(chain: ChainArrays, q: np.ndarray, effectors: list[Effector], tol: float,
              damping: float, clamp: float, max_iters: int = 200,
              base: np.ndarray | None = None, workspace: Workspace | None = None,
              angle_tol: float = 1e-3) -> DLSResult:
    """Iterate DLS until the position error is below tol (and every oriented effector within
    ``angle_tol`` radians of its goal frame); every step keeps all joint limits; the best
    pose met is returned."""
    m = len(effectors)
    ws = workspace if workspace is not None and workspace.fits(chain.n, m, 1) \
        else cached_workspace(chain, m, 1, 0)
    pk = cached_pack(chain, effectors)
    c = chain
    out = np.array(q, dtype=np.float64)
    it, err = K.dls_solve(c.parent, c.offset, c.pivot_rest, c.axis, c.kind, c.lo, c.hi,
                          c.max_step, c.joint_first, c.joint_count, c.cone_axis, c.cone_cos,
                          c.twist_lo, c.twist_hi, c.rest_dir, c.joint_reversed, c.base_origin,
                          IDENTITY4 if base is None else np.ascontiguousarray(base, float),
                          out, pk.frame, pk.point, pk.axes, pk.goal, pk.goal_axes, pk.w_o,
                          pk.paths, tol * tol, angle_tolerance(angle_tol), max_iters, damping,
                          clamp, *ws.dls_args)
    return DLSResult(out, int(it), float(err))
