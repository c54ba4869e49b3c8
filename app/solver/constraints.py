"""Joint constraints (THESIS §4, ch. 7), numpy reference versions of what the kernels do.

- per-DOF angle ranges (the three plane bands) and the maximum change per step: the CCD step
  of a DOF is the maximiser of Welman's g *within* [lo − q, hi − q] ∩ [−max_step, max_step]
  (not the free maximiser clamped afterwards — that is what locks chains at their limits);
- cone (swing) and twist limits of a joint, projected after its DOFs moved and before the
  next joint moves;
- translation links slide within their range, lock links have no DOF at all.
"""

from __future__ import annotations

import math

import numpy as np

from app.solver.chain import ChainArrays
from app.solver.fk import axis_angle_matrix


def welman_g(theta: float | np.ndarray, k1: float, k2: float, k3: float):
    """Welman's objective (eq. 5.15)."""
    return k1 * (1.0 - np.cos(theta)) + k2 * np.cos(theta) + k3 * np.sin(theta)


def three_candidate_angle(k1: float, k2: float, k3: float) -> float:
    """The thesis's rule (eq. 5.17, fig. 5.14): θ_c = atan((k3)/(k2 − k1)) and θ_c ± π,
    keep the candidate with the largest g."""
    base = math.pi / 2 if k2 - k1 == 0.0 else math.atan(k3 / (k2 - k1))
    candidates = [base, base - math.pi, base + math.pi]
    return max(candidates, key=lambda t: float(welman_g(t, k1, k2, k3)))


def best_angle_reference(k1: float, k2: float, k3: float, a: float, b: float) -> float:
    """Maximiser of g on [a, b] by brute force plus the exact free maximiser: the reference
    for the kernel's closed form."""
    free = math.atan2(k3, k2 - k1)
    grid = list(np.linspace(a, b, 2001)) + [a, b]
    grid += [free + 2 * math.pi * m for m in (-2, -1, 0, 1, 2) if a <= free + 2 * math.pi * m <= b]
    return float(max(grid, key=lambda t: float(welman_g(t, k1, k2, k3))))


def step_interval(lo: float, hi: float, q: float, max_step: float) -> tuple[float, float]:
    """Allowed change of one DOF in one step."""
    return max(lo - q, -max_step), min(hi - q, max_step)


def joint_rotation(chain: ChainArrays, j: int, q: np.ndarray) -> np.ndarray:
    """Relative rotation of joint j's child w.r.t. its parent, in document direction."""
    R = np.eye(3)
    first, count = int(chain.joint_first[j]), int(chain.joint_count[j])
    for d in range(first, first + count):
        R = R @ axis_angle_matrix(chain.axis[d], q[d])
    return R.T if chain.joint_reversed[j] else R


def swing_twist(R: np.ndarray, direction: np.ndarray) -> tuple[float, float]:
    """(swing angle, twist angle) of R about the unit ``direction``: R = swing · twist."""
    turned = R @ direction
    swing = math.acos(float(np.clip(turned @ direction, -1.0, 1.0)))
    w = math.sqrt(max(0.0, 1.0 + np.trace(R))) / 2.0
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if w > 1e-6:
        v = v / (4.0 * w)
    else:  # half-turn: recover |v| from the diagonal
        v = np.sqrt(np.maximum(0.0, (np.diag(R) + 1.0) / 2.0)) * np.sign(v + 1e-300)
    twist = 2.0 * math.atan2(float(v @ direction), w)
    if twist > math.pi:
        twist -= 2 * math.pi
    return swing, twist


def joint_admissible(chain: ChainArrays, j: int, q: np.ndarray) -> bool:
    R = joint_rotation(chain, j, q)
    if chain.cone_cos[j] > -1.5:
        turned = R @ chain.rest_dir[j]
        if turned @ chain.cone_axis[j] < chain.cone_cos[j] - 1e-12:
            return False
    if chain.twist_lo[j] > -math.pi or chain.twist_hi[j] < math.pi:
        _, twist = swing_twist(R, chain.rest_dir[j])
        if not chain.twist_lo[j] - 1e-12 <= twist <= chain.twist_hi[j] + 1e-12:
            return False
    return True


def _bisect_toward_rest(chain: ChainArrays, j: int, q: np.ndarray, target: np.ndarray
                        ) -> np.ndarray:
    """Fallback: bisection along the segment from the admissible point nearest rest (0
    clamped into the angle ranges) to ``target`` (the joint's DOF values)."""
    first, count = int(chain.joint_first[j]), int(chain.joint_count[j])
    sl = slice(first, first + count)
    q = np.array(q, dtype=np.float64)
    q0 = np.clip(0.0, chain.lo[sl], chain.hi[sl])
    s_lo, s_hi = 0.0, 1.0
    for _ in range(40):
        s = 0.5 * (s_lo + s_hi)
        q[sl] = q0 + s * (target - q0)
        if joint_admissible(chain, j, q):
            s_lo = s
        else:
            s_hi = s
    q[sl] = q0 + s_lo * (target - q0)
    return q


def swing_twist_clamp(R: np.ndarray, rest_dir: np.ndarray, cone_axis: np.ndarray,
                      cone_cos: float, twist_lo: float, twist_hi: float) -> np.ndarray:
    """Closest admissible rotation to R by a swing-twist split about the bone's rest
    direction d: R = S · Rot(d, τ). The twist τ is clamped to its range; if the turned
    direction t = R d leaves the cone (axis c, half angle acos(cone_cos)) it is moved along
    the great circle through c and t onto the rim — the same swing direction, the nearest
    admissible direction — and S becomes the shortest rotation taking d there."""
    d = np.asarray(rest_dir, dtype=np.float64)
    tau = twist_angle(R, d)
    t = R @ d
    if cone_cos > -1.5 and float(t @ cone_axis) < cone_cos:
        perp = t - float(t @ cone_axis) * cone_axis
        if np.linalg.norm(perp) < 1e-12:  # straight against the axis: any rim point
            perp = np.cross(cone_axis, _any_perpendicular(cone_axis))
        perp = perp / np.linalg.norm(perp)
        t = cone_cos * cone_axis + math.sqrt(max(0.0, 1.0 - cone_cos * cone_cos)) * perp
    axis = np.cross(d, t)
    sin_a, cos_a = float(np.linalg.norm(axis)), float(np.clip(d @ t, -1.0, 1.0))
    if sin_a < 1e-12:
        S = np.eye(3) if cos_a > 0 else axis_angle_matrix(_any_perpendicular(d), math.pi)
    else:
        S = axis_angle_matrix(axis / sin_a, math.atan2(sin_a, cos_a))
    return S @ axis_angle_matrix(d, float(np.clip(tau, twist_lo, twist_hi)))


def _any_perpendicular(a: np.ndarray) -> np.ndarray:
    e = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    p = np.cross(a, e)
    return p / np.linalg.norm(p)


def euler_values(chain: ChainArrays, j: int, R: np.ndarray, q: np.ndarray) -> np.ndarray:
    """DOF values of a 3-DOF joint (stacked hinges about its parent's x, y, z) whose
    document-direction rotation is R: R = Rx(a) Ry(b) Rz(c) in the axes' frame. Of the two
    Euler solutions the one inside (or least outside) the ranges, then nearest q, wins."""
    f = int(chain.joint_first[j])
    rev = bool(chain.joint_reversed[j])
    B = chain.axis[f:f + 3][::-1].T if rev else chain.axis[f:f + 3].T  # document order
    L = B.T @ R @ B
    b = math.asin(float(np.clip(L[0, 2], -1.0, 1.0)))
    a, c = math.atan2(-L[1, 2], L[2, 2]), math.atan2(-L[0, 1], L[0, 0])
    sols = [np.array([a, b, c]),
            np.array([a + math.pi, math.pi - b, c + math.pi])]
    lo, hi = chain.lo[f:f + 3], chain.hi[f:f + 3]
    best, key = None, None
    for sol in sols:
        sol = (sol + math.pi) % (2 * math.pi) - math.pi
        stored = -sol[::-1] if rev else sol
        k = (float(np.sum(np.maximum(0.0, lo - stored) + np.maximum(0.0, stored - hi))),
             float(np.sum(np.abs(stored - q[f:f + 3]))))
        if key is None or k < key:
            best, key = stored, k
    return np.clip(best, lo, hi)


def project_joint_reference(chain: ChainArrays, j: int, q: np.ndarray) -> np.ndarray:
    """Reference projection onto the cone/twist limits (the kernel mirrors it): a 3-DOF
    ball joint gets the swing-twist clamp (``swing_twist_clamp``) turned back into its three
    angles; joints with fewer DOFs (whose reachable rotations are a subset the clamp could
    leave), and any clamp result that the per-axis ranges push back outside, fall back to
    bisection toward the admissible point nearest rest."""
    q = np.array(q, dtype=np.float64)
    if joint_admissible(chain, j, q):
        return q
    first, count = int(chain.joint_first[j]), int(chain.joint_count[j])
    target = q[first:first + count].copy()
    if count == 3:
        R = swing_twist_clamp(joint_rotation(chain, j, q), chain.rest_dir[j],
                              chain.cone_axis[j], float(chain.cone_cos[j]),
                              float(chain.twist_lo[j]), float(chain.twist_hi[j]))
        target = euler_values(chain, j, R, q)
        q[first:first + 3] = target
        if joint_admissible(chain, j, q):
            return q
    return _bisect_toward_rest(chain, j, q, target)


def limits_respected(chain: ChainArrays, q: np.ndarray, slack: float = 1e-9) -> bool:
    """Every DOF in range and every joint inside its cone/twist limits."""
    if np.any(q < chain.lo - slack) or np.any(q > chain.hi + slack):
        return False
    for j in range(len(chain.joint_first)):
        R = joint_rotation(chain, j, q)
        if chain.cone_cos[j] > -1.5 and (R @ chain.rest_dir[j]) @ chain.cone_axis[j] < (
                chain.cone_cos[j] - 1e-7):
            return False
        if chain.twist_lo[j] > -math.pi or chain.twist_hi[j] < math.pi:
            _, twist = swing_twist(R, chain.rest_dir[j])
            if not chain.twist_lo[j] - 1e-7 <= twist <= chain.twist_hi[j] + 1e-7:
                return False
    return True


LIMIT_ACTIVE = 1e-9  # as ccd_kernels.LIMIT_ACTIVE


def limit_rows_reference(chain: ChainArrays, j: int, q: np.ndarray, step: np.ndarray
                         ) -> list[np.ndarray]:
    """Gradients (over joint j's own DOFs, central differences) of the cone and twist limits
    that are active at q and that ``step`` would push out — the DLS step's active set
    (mirrors ``ccd_kernels._limit_rows``): the cone's first, then the twist's."""
    twist_limited = chain.twist_lo[j] > -math.pi or chain.twist_hi[j] < math.pi
    if chain.cone_cos[j] < -1.5 and not twist_limited:
        return []
    first, count = int(chain.joint_first[j]), int(chain.joint_count[j])

    def cone_twist(values: np.ndarray) -> tuple[float, float]:
        R, d = joint_rotation(chain, j, values), chain.rest_dir[j]
        return float((R @ d) @ chain.cone_axis[j]), twist_angle(R, d)

    dot0, tw0 = cone_twist(q)
    on_rim = chain.cone_cos[j] > -1.5 and dot0 - chain.cone_cos[j] < LIMIT_ACTIVE
    at_lo = twist_limited and tw0 - chain.twist_lo[j] < LIMIT_ACTIVE
    at_hi = twist_limited and chain.twist_hi[j] - tw0 < LIMIT_ACTIVE
    if not (on_rim or at_lo or at_hi):
        return []
    h = 1e-6
    g_cone, g_twist = np.zeros(count), np.zeros(count)
    for i in range(count):
        up, down = np.array(q, dtype=np.float64), np.array(q, dtype=np.float64)
        up[first + i] += h
        down[first + i] -= h
        (d1, t1), (d2, t2) = cone_twist(up), cone_twist(down)
        g_cone[i] = (d1 - d2) / (2 * h)
        g_twist[i] = (math.remainder(t1 - t2, 2 * math.pi)) / (2 * h)
    s = step[first:first + count]
    rows = []
    if on_rim and g_cone @ s < 0.0:
        rows.append(g_cone)
    if (at_lo and g_twist @ s < 0.0) or (at_hi and g_twist @ s > 0.0):
        rows.append(g_twist)
    return rows


def twist_angle(R: np.ndarray, d: np.ndarray) -> float:
    """Twist of R about the unit d (swing-twist split) from its quaternion (w, v):
    2 atan2(v · d, w), wrapped into (-π, π] — as the kernels' ``_twist_angle``."""
    w = 0.5 * math.sqrt(max(0.0, 1.0 + np.trace(R)))
    v = 0.5 * np.array([math.copysign(math.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])),
                                      R[2, 1] - R[1, 2]),
                        math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])),
                                      R[0, 2] - R[2, 0]),
                        math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])),
                                      R[1, 0] - R[0, 1])])
    tw = 2.0 * math.atan2(float(v @ d), w)
    return tw - 2 * math.pi if tw > math.pi else tw


def tangent_columns_reference(J: np.ndarray, first: int, rows: list[np.ndarray]) -> None:
    """In place: joint columns J[:, first:first+c] projected onto the null space of the
    (Gram–Schmidt orthonormalised) limit rows."""
    basis: list[np.ndarray] = []
    for r in rows:
        v = np.array(r, dtype=np.float64)
        for b in basis:
            v = v - (v @ b) * b
        nrm = float(np.linalg.norm(v))
        basis.append(v / nrm if nrm > 1e-12 else np.zeros_like(v))
    c = len(rows[0])
    for b in basis:
        block = J[:, first:first + c]
        J[:, first:first + c] = block - np.outer(block @ b, b)
