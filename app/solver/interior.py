"""Interior effectors (THESIS §5.1.2, eqs. 5.22-5.24, figs. 5.10, 5.16, 5.17): drag any node
of a serial chain, not just its tip.

1. Range test: the goal must be reachable from both chain ends,
   |P_start→G| ≤ Σ_{j≤i} L_j (5.22) and |P_end→G| ≤ Σ_{j≥i} L_j (5.23); valid = both (5.24).
2. Otherwise walk the segment effector → G and keep the last valid point G' (fig. 5.10). The
   valid region is the intersection of two balls (convex) and contains the effector, so the
   walk is done exactly by bisection.
3. The left half (start → effector) is solved by CCD toward G'; with the end fixed, the right
   half (the DOFs beyond the node) is solved from the end toward the effector so the end node
   stays where it was (its direction may turn); if the right half cannot close the gap, the
   substitute goal moves halfway to where the right half could meet it (E_lr', fig. 5.17)
   and both halves are solved again.
   Joint values always describe one connected chain, so the chain can never break; with a
   free end the part beyond the node follows rigidly (figs. 5.12/5.13).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.solver.ccd import Effector, solve_ccd
from app.solver.chain import ChainArrays
from app.solver.fk import element_nodes


def in_valid_region(goal: np.ndarray, start: np.ndarray, end: np.ndarray, left: float,
                    right: float) -> bool:
    """eqs. 5.22-5.24."""
    return bool(np.linalg.norm(goal - start) <= left + 1e-12
                and np.linalg.norm(goal - end) <= right + 1e-12)


def substitute_goal(effector: np.ndarray, goal: np.ndarray, start: np.ndarray, end: np.ndarray,
                    left: float, right: float) -> np.ndarray:
    """The point G' on effector → goal nearest the goal inside the valid region (fig. 5.10)."""
    if in_valid_region(goal, start, end, left, right):
        return np.array(goal, dtype=np.float64)
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if in_valid_region(effector + mid * (goal - effector), start, end, left, right):
            lo = mid
        else:
            hi = mid
    return effector + lo * (goal - effector)


@dataclass
class InteriorResult:
    q: np.ndarray
    goal_used: np.ndarray   # G' (or E_lr') the node was driven to
    node_error: float       # |node − G'|
    end_drift: float        # how far a fixed end moved (0 when free)


def solve_interior(chain: ChainArrays, q: np.ndarray, element_index: int, goal: np.ndarray,
                   tol: float, end_fixed: bool = True, base: np.ndarray | None = None,
                   rounds: int = 4) -> InteriorResult:
    """Drive the node at the *end* of element ``element_index`` (a serial chain's interior
    node, or its tip) to ``goal``."""
    q = np.array(q, dtype=np.float64)
    tails, ends = element_nodes(chain, q, base)
    rest_len = np.linalg.norm(chain.element_end - chain.element_tail, axis=1)
    # the base element only contributes from the base pivot (its tail is behind the pivot)
    start = tails[1] if len(tails) > 1 else tails[0]
    left = float(np.sum(rest_len[1:element_index + 1]))
    right = float(np.sum(rest_len[element_index + 1:]))
    last = len(chain.element_ids) - 1
    node_frame = int(chain.element_frame[element_index])
    node_point = chain.element_end[element_index]
    held_end = ends[last].copy()
    fixed = end_fixed and element_index < last
    if not fixed:
        right = np.inf
    target = substitute_goal(ends[element_index], np.asarray(goal, dtype=np.float64), start,
                             held_end, left, right)
    last_frame = int(chain.element_frame[last])
    for _ in range(rounds):
        left_eff = Effector(frame=node_frame, point=node_point, goal=target)
        q = solve_ccd(chain, q, [left_eff], tol, base=base, perturbations=2).q
        if not fixed:
            break
        right_effs = [Effector(frame=last_frame, point=chain.element_end[last], goal=held_end,
                               stop=node_frame)]
        q = solve_ccd(chain, q, right_effs, tol, base=base, perturbations=2).q
        tails, ends = element_nodes(chain, q, base)
        gap = held_end - ends[last]
        if np.linalg.norm(gap) <= tol or _ == rounds - 1:
            break
        # E_lr': move the node halfway toward where the right half could meet it
        target = substitute_goal(ends[element_index], ends[element_index] + 0.5 * gap,
                                 start, held_end, left, right)
    tails, ends = element_nodes(chain, q, base)
    drift = float(np.linalg.norm(ends[last] - held_end)) if fixed else 0.0
    return InteriorResult(q, target, float(np.linalg.norm(ends[element_index] - target)), drift)
