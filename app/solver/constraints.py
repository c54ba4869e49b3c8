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


def project_joint_reference(chain: ChainArrays, j: int, q: np.ndarray) -> np.ndarray:
    """Reference projection: bisection along the segment from the admissible point nearest
    rest to ``q`` (same rule as the kernel, written with numpy)."""
    q = np.array(q, dtype=np.float64)
    if joint_admissible(chain, j, q):
        return q
    first, count = int(chain.joint_first[j]), int(chain.joint_count[j])
    sl = slice(first, first + count)
    q0 = np.clip(0.0, chain.lo[sl], chain.hi[sl])
    target = q[sl].copy()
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
