"""Cyclic coordinate descent (THESIS §5) driven through ``ccd_kernels``, plus the plain numpy
reference of one sweep that the kernel is tested against.

Per sweep, from the effector back to the base, each DOF i maximises Welman's objective
g(θ) = k1(1 − cos θ) + k2 cos θ + k3 sin θ (eqs. 5.15-5.20) within its allowed interval and
moves by ε_i θ (eq. 5.21); the pose is updated before the next DOF moves; a joint's cone and
twist limits are applied before the next joint moves. The error-test loop (fig. 5.15) repeats
sweeps while the error is above tolerance and still falling; a Levenberg–Marquardt polish
helps where CCD is slow, and keep-best restarts (the rest pose, screened random poses, basin
hops) give a goal beyond reach the best pose they find (``ccd_kernels.ccd_solve``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from app.solver import ccd_kernels as K
from app.solver.chain import KIND_TRANSLATION, ChainArrays
from app.solver.constraints import project_joint_reference, step_interval
from app.solver.fk import axis_angle_matrix, base_frame, frames_reference


@dataclass
class Effector:
    """One effector: a rest point on DOF frame ``frame`` (-1 = base) that should reach
    ``goal``; optional orientation goal (eq. 5.6): rest axes ``axes`` (3x3 columns) should turn
    into ``goal_axes`` with weight ``w_o``. The CCD path runs from ``frame`` toward the base
    and stops before DOF ``stop`` (-1 = go all the way)."""

    frame: int
    point: np.ndarray
    goal: np.ndarray
    axes: np.ndarray = field(default_factory=lambda: np.eye(3))
    goal_axes: np.ndarray = field(default_factory=lambda: np.eye(3))
    w_o: float = 0.0
    stop: int = -1


@dataclass
class SolveResult:
    q: np.ndarray
    sweeps: int
    error: float          # accepted e = e_p + e_o
    history: np.ndarray   # accepted error after each sweep (non-increasing)

    @property
    def position_error(self) -> float:
        return math.sqrt(max(self.error, 0.0))


IDENTITY4 = np.eye(4)
IDENTITY4.setflags(write=False)


def history_length(max_sweeps: int, restarts: int) -> int:
    """Sweeps one solve may take: whole descents from the start, from rest, from the pooled
    restarts, the basin hops and the limit flips, and a short screening descent per restart,
    hop and flip (``ccd_kernels.ccd_solve``); the history buffer must hold them all."""
    most = K.NEAR_FACTOR * restarts
    flips = K.FLIPS if restarts > 0 else 0  # each screened, and perhaps run down in full
    return (max(1, max_sweeps) * (2 + K.POOL + min(most, K.HOPS) + flips)
            + (most + 1 + min(most, K.HOPS) + flips) * K.SCREEN_SWEEPS)


class Workspace:
    """All scratch memory the kernels use, allocated once per chain size, effector count and
    sweep budget so the iteration loops (and the calls around them) allocate nothing."""

    def __init__(self, n: int, m: int, max_sweeps: int, restarts: int = 0) -> None:
        k = max(n, 1)
        self.R = np.zeros((k, 3, 3))
        self.P = np.zeros((k, 3))
        self.M, self.T, self.Rj, self.Rk, self.R0, self.Ue = (np.zeros((3, 3)) for _ in range(6))
        self.qtmp, self.E, self.p0 = np.zeros(3), np.zeros(3), np.zeros(3)
        self.parts = np.zeros(2)
        self.best, self.gbest, self.start, self.trial = (np.zeros(n) for _ in range(4))
        rows = 6 * max(m, 1)  # three position rows per effector, three more if oriented
        self.J = np.zeros((rows, k))
        self.A = np.zeros((rows, rows))
        self.rhs, self.y = np.zeros(rows), np.zeros(rows)
        self.active = np.zeros(k, dtype=np.int64)
        self.mask = np.zeros(k, dtype=np.int64)
        self.history = np.zeros(history_length(max_sweeps, restarts))
        self.step = np.zeros(k)
        joints = k  # at most one joint per DOF
        self.cons = np.zeros((joints, 2, 3))
        self.ncons = np.zeros(joints, dtype=np.int64)
        self.pool, self.pool_e = np.zeros((K.POOL, n)), np.zeros(K.POOL)
        # the Newton polish's system: Hessian, right-hand side, scratch, axes and columns
        self.H = np.zeros((k, k + 8))
        self.n, self.m = n, m
        self.sweep_args = (self.R, self.P, self.M, self.T, self.Rj, self.Rk, self.qtmp, self.E,
                           self.Ue, self.parts)
        self.solve_args = (self.R0, self.p0, self.R, self.P, self.M, self.T, self.Rj, self.Rk,
                           self.qtmp, self.E, self.Ue, self.best, self.gbest, self.start, self.J,
                           self.A, self.rhs, self.y, self.active, self.history, self.mask,
                           self.parts, self.trial, self.pool, self.pool_e, self.step,
                           self.cons, self.ncons, self.H)
        self.dls_args = (self.R0, self.p0, self.R, self.P, self.M, self.T, self.Rj, self.E,
                         self.Ue, self.best, self.J, self.A, self.rhs, self.y, self.active,
                         self.mask, self.qtmp, self.parts, self.step, self.cons, self.ncons)

    def fits(self, n: int, m: int, max_sweeps: int, restarts: int = 0) -> bool:
        return self.n == n and self.m >= m and (
            self.history.shape[0] >= history_length(max_sweeps, restarts))


@dataclass
class PackedEffectors:
    """Effectors as the kernels take them; ``args`` is the argument tuple in kernel order."""

    frame: np.ndarray
    point: np.ndarray
    axes: np.ndarray
    goal: np.ndarray
    goal_axes: np.ndarray
    w_o: np.ndarray
    paths: np.ndarray
    path_start: np.ndarray

    @property
    def args(self) -> tuple:
        return (self.frame, self.point, self.axes, self.goal, self.goal_axes, self.w_o,
                self.paths, self.path_start)

    def fill(self, effectors: list[Effector]) -> PackedEffectors:
        """Copy the effectors' points, axes, goals and weights in (the paths are the ones the
        pack was built for)."""
        for i, e in enumerate(effectors):
            self.point[i] = e.point
            self.axes[i] = e.axes
            self.goal[i] = e.goal
            self.goal_axes[i] = e.goal_axes
            self.w_o[i] = e.w_o
        return self


def pack_effectors(chain: ChainArrays, effectors: list[Effector]) -> PackedEffectors:
    paths = [chain.path_to_base(e.frame, e.stop) for e in effectors]
    start = np.concatenate([[0], np.cumsum([len(p) for p in paths])]).astype(np.int64)
    f64 = lambda v: np.ascontiguousarray(np.asarray(v, dtype=np.float64))  # noqa: E731
    return PackedEffectors(
        frame=np.array([e.frame for e in effectors], dtype=np.int64),
        point=f64([e.point for e in effectors]).reshape(-1, 3),
        axes=f64([e.axes for e in effectors]).reshape(-1, 3, 3),
        goal=f64([e.goal for e in effectors]).reshape(-1, 3),
        goal_axes=f64([e.goal_axes for e in effectors]).reshape(-1, 3, 3),
        w_o=f64([e.w_o for e in effectors]).reshape(-1),
        paths=np.concatenate([*paths, np.zeros(0, dtype=np.int64)]).astype(np.int64),
        path_start=start)


def cached_pack(chain: ChainArrays, effectors: list[Effector]) -> PackedEffectors:
    """The chain's reusable pack for effectors of this shape (frames and path stops), filled
    with these effectors: the paths are walked once per shape, not once per solve."""
    key = ("pack", *((e.frame, e.stop) for e in effectors))
    pack = chain.scratch.get(key)
    if pack is None:
        pack = chain.scratch[key] = pack_effectors(chain, effectors)
        return pack
    return pack.fill(effectors)


def cached_workspace(chain: ChainArrays, m: int, max_sweeps: int, restarts: int) -> Workspace:
    key = ("ws", m, max_sweeps, restarts)
    ws = chain.scratch.get(key)
    if ws is None:
        ws = chain.scratch[key] = Workspace(chain.n, m, max_sweeps, restarts)
    return ws


def angle_tolerance(angle: float) -> float:
    """The kernels' orientation tolerance: 1 − cos of the largest accepted angle."""
    return 1.0 - math.cos(angle)


def solve_ccd(chain: ChainArrays, q: np.ndarray, effectors: list[Effector], tol: float,
              base: np.ndarray | None = None, max_sweeps: int = 200, polish_iters: int = 3,
              polish_damping: float | None = None, restarts: int = 32, seed: int = 0,
              workspace: Workspace | None = None, angle_tol: float = 1e-3) -> SolveResult:
    """CCD with the error test of fig. 5.15, DLS polish on slow progress and keep-best
    restarts (see ``ccd_kernels.ccd_solve``). ``tol`` is a position distance: the position
    part of the error must fall below tol², and every oriented effector (w_o > 0) must come
    within ``angle_tol`` radians of its goal frame. ``restarts=0`` runs the one descent from
    ``q`` (use it for a held goal: the pose then stays still). Scratch memory and effector
    packs are kept with the chain, so repeated solves allocate only their result."""
    m = len(effectors)
    ws = workspace if workspace is not None and workspace.fits(chain.n, m, max_sweeps,
                                                               restarts) \
        else cached_workspace(chain, m, max_sweeps, restarts)
    pk = cached_pack(chain, effectors)
    out = np.array(q, dtype=np.float64)
    damping = polish_damping if polish_damping is not None else 1e-3 * max(chain.reach(), 1e-9)
    sweeps, err = K.ccd_solve(
        *chain.kernel_args, IDENTITY4 if base is None else np.ascontiguousarray(base, float),
        out, *pk.args, tol * tol, angle_tolerance(angle_tol), max_sweeps, polish_iters,
        damping, restarts, seed, chain.reach_radius, *ws.solve_args)
    return SolveResult(out, int(sweeps), float(err), ws.history[:sweeps].copy())


def sweep(chain: ChainArrays, q: np.ndarray, effectors: list[Effector],
          base: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """One kernel sweep (no error test): new q and the error after it."""
    ws = Workspace(chain.n, len(effectors), 1)
    pk = pack_effectors(chain, effectors)
    R0, p0 = base_frame(chain, base)
    out = np.array(q, dtype=np.float64)
    err = K.ccd_sweep(*chain.kernel_args, R0, p0, out, *pk.args, *ws.sweep_args)
    return out, float(err)


def effector_pose(chain: ChainArrays, R: np.ndarray, P: np.ndarray, R0: np.ndarray,
                  p0: np.ndarray, eff: Effector) -> tuple[np.ndarray, np.ndarray]:
    if eff.frame < 0:
        return R0 @ (eff.point - chain.base_origin) + p0, R0 @ eff.axes
    f = eff.frame
    return R[f] @ (eff.point - chain.pivot_rest[f]) + P[f], R[f] @ eff.axes


def error_reference(chain: ChainArrays, q: np.ndarray, effectors: list[Effector],
                    base: np.ndarray | None = None) -> float:
    """e = Σ ||G − E||² + w_o Σ_j (u_jG · u_jE − 1)² (eqs. 5.4-5.7)."""
    R, P = frames_reference(chain, q, base)
    R0, p0 = base_frame(chain, base)
    total = 0.0
    for eff in effectors:
        E, U = effector_pose(chain, R, P, R0, p0, eff)
        total += float(np.sum((eff.goal - E) ** 2))
        if eff.w_o > 0:
            total += eff.w_o * float(np.sum((np.sum(U * eff.goal_axes, axis=0) - 1.0) ** 2))
    return total


def _interval_max(k1: float, k2: float, k3: float, a: float, b: float) -> float:
    """Closed-form interval maximiser, numpy style (mirrors the kernel)."""
    A = k2 - k1
    if A == 0.0 and k3 == 0.0:
        return 0.0
    phi = math.atan2(k3, A)
    if b - a >= 2 * math.pi:
        return phi
    shifted = a + (phi - a) % (2 * math.pi)
    if shifted <= b:
        return shifted
    return a if A * math.cos(a) + k3 * math.sin(a) > A * math.cos(b) + k3 * math.sin(b) else b


def sweep_reference(chain: ChainArrays, q: np.ndarray, effectors: list[Effector],
                    base: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """Reference sweep: full FK with 4x4 matrices after every single DOF update (O(n²)),
    vectors with np.cross / np.dot — slow and obviously right."""
    q = np.array(q, dtype=np.float64)
    R0, p0 = base_frame(chain, base)
    for eff in effectors:
        for k in chain.path_to_base(eff.frame, eff.stop):
            R, P = frames_reference(chain, q, base)
            E, U = effector_pose(chain, R, P, R0, p0, eff)
            Rp = R0 if chain.parent[k] < 0 else R[chain.parent[k]]
            a = Rp @ chain.axis[k]
            lo, hi = step_interval(chain.lo[k], chain.hi[k], q[k], chain.max_step[k])
            if chain.kind[k] == KIND_TRANSLATION:
                q[k] += chain.eps[k] * np.clip(a @ (eff.goal - E), lo, hi)
                continue
            p_ie, p_ig = E - P[k], eff.goal - P[k]
            ne, ng = np.linalg.norm(p_ie), np.linalg.norm(p_ig)
            xi = min(ne, ng) / max(ne, ng) if max(ne, ng) > 0 else 1.0
            wp = 0.5 * (1.0 + xi)
            k1 = wp * (p_ig @ a) * (p_ie @ a) + eff.w_o * float(np.sum(
                (eff.goal_axes.T @ a) * (U.T @ a)))
            k2 = wp * (p_ig @ p_ie) + eff.w_o * float(np.sum(eff.goal_axes * U))
            k3 = a @ (wp * np.cross(p_ie, p_ig) + eff.w_o * np.cross(U.T, eff.goal_axes.T
                                                                      ).sum(axis=0))
            q[k] += chain.eps[k] * _interval_max(k1, k2, k3, lo, hi)
            j = chain.joint[k]
            if k == chain.joint_first[j]:
                q = project_joint_reference(chain, j, q)
    return q, error_reference(chain, q, effectors, base)


__all__ = ["Effector", "SolveResult", "Workspace", "axis_angle_matrix", "error_reference",
           "pack_effectors", "solve_ccd", "sweep", "sweep_reference"]
