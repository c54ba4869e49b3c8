"""Interior effectors (THESIS §5.1.2, eqs. 5.22-5.24, figs. 5.10, 5.16, 5.17): drag any node
of a serial chain, not just its tip.

1. Range test: the goal must be reachable from both chain ends,
   |P_start→G| ≤ Σ_{j≤i} L_j (5.22) and |P_end→G| ≤ Σ_{j≥i} L_j (5.23); valid = both (5.24).
2. Otherwise walk the segment effector → G and keep the last valid point G' (fig. 5.10). The
   valid region is the intersection of two balls (convex) and contains the effector, so the
   walk is done exactly by bisection.
3. The left half (start → effector) is solved by CCD toward G'; with the end fixed, the right
   half (the DOFs beyond the node) is solved from the end toward the effector so the end node
   stays where it was (and, as an option, its direction); if the halves' effector positions
   E_l and E_r differ, the substitute E_lr' interpolated between them (fig. 5.17) becomes the
   goal and both halves are re-posed.
   Joint values always describe one connected chain, so the chain can never break; with a
   free end the part beyond the node follows rigidly (figs. 5.12/5.13), and a node next to
   the end may act as an end effector even when the end is fixed (``near_end_rigid``).
4. A chain whose start is free and whose end is fixed is solved from the end: it is built
   reversed (the fixed end becomes the base) and its nodes renumbered (``chain_for_interior``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from app.solver.ccd import Effector, solve_ccd
from app.solver.chain import ChainArrays
from app.solver.fk import base_frame, element_nodes, frames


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
    goal_used: np.ndarray   # G' (or the last E_lr') the node was driven to
    node_error: float       # |node − goal_used|
    end_drift: float        # how far a fixed end moved (0 when free)
    end_turn: float = 0.0   # how far (radians) a fixed end's direction turned
    rounds: int = 1         # left/right re-posing rounds used
    halves_gap: float = 0.0  # |E_l − E_r| of the last round (0 = the halves met)


def _frame_rotation(chain: ChainArrays, q: np.ndarray, frame: int,
                    base: np.ndarray | None) -> np.ndarray:
    R, _ = frames(chain, q, base)
    R0, _ = base_frame(chain, base)
    return R0 if frame < 0 else R[frame]


def solve_interior(chain: ChainArrays, q: np.ndarray, element_index: int, goal: np.ndarray,
                   tol: float, end_fixed: bool = True, base: np.ndarray | None = None,
                   rounds: int = 6, keep_end_direction: bool = False,
                   near_end_rigid: bool = False, restarts: int = 2) -> InteriorResult:
    """Drive the node at the *end* of element ``element_index`` (a serial chain's interior
    node, or its tip) to ``goal``. The chain's base (its start) stays where ``base`` puts it;
    to drive a chain whose start is free and whose end is fixed, pass the chain built
    reversed (``chain_for_interior``) so the fixed end is the base.

    ``end_fixed``: the far end keeps its node (and, with ``keep_end_direction``, the
    direction of its element). ``near_end_rigid`` is the figs. 5.12/5.13 option for a node
    next to the end (one element between them): the node acts as an end effector and that
    element follows rigidly even if the end is fixed.

    Both halves are solved toward the node: the left half (start → node) by CCD toward the
    target, the right half (the DOFs beyond the node) from the end, so the end returns to its
    held pose. Where the right half would have put the node, E_r, is E_l shifted by the gap
    it could not close; when E_l and E_r differ by more than ``tol`` the substitute
    E_lr' = (E_l + E_r) / 2 (kept inside the valid region) becomes the new target and both
    halves are re-posed. Joint values always describe one connected chain, so the chain can
    never break, whatever the halves do."""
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
    last_frame = int(chain.element_frame[last])
    held_rot = _frame_rotation(chain, q, last_frame, base).copy()
    rigid_tail = near_end_rigid and element_index == last - 1
    fixed = end_fixed and element_index < last and not rigid_tail
    if not fixed:
        right = np.inf
    target = substitute_goal(ends[element_index], np.asarray(goal, dtype=np.float64), start,
                             held_end, left, right)
    reach = max(left + (0.0 if np.isinf(right) else right), 1e-9)
    right_eff = Effector(frame=last_frame, point=chain.element_end[last], goal=held_end,
                         stop=node_frame, axes=np.eye(3), goal_axes=held_rot,
                         w_o=reach * reach if keep_end_direction else 0.0)
    used, gap_lr = 0, 0.0
    for round_no in range(1, rounds + 1):
        used = round_no
        left_eff = Effector(frame=node_frame, point=node_point, goal=target)
        q = solve_ccd(chain, q, [left_eff], tol, base=base, restarts=restarts).q
        if not fixed:
            break
        q = solve_ccd(chain, q, [right_eff], tol, base=base, restarts=restarts).q
        tails, ends = element_nodes(chain, q, base)
        e_l = ends[element_index]
        e_r = e_l + (held_end - ends[last])  # where the right half, pinned, puts the node
        gap_lr = float(np.linalg.norm(e_r - e_l))
        if gap_lr <= tol:
            break
        # E_lr': interpolate between the halves' effector positions (THESIS §5.1.2)
        target = substitute_goal(e_l, 0.5 * (e_l + e_r), start, held_end, left, right)
    tails, ends = element_nodes(chain, q, base)
    drift = float(np.linalg.norm(ends[last] - held_end)) if fixed else 0.0
    turn = 0.0
    if fixed:
        Rn = _frame_rotation(chain, q, last_frame, base)
        d_old = held_rot @ _unit(chain.element_end[last] - chain.element_tail[last])
        d_new = Rn @ _unit(chain.element_end[last] - chain.element_tail[last])
        turn = float(np.arccos(np.clip(d_old @ d_new, -1.0, 1.0)))
    return InteriorResult(q, target, float(np.linalg.norm(ends[element_index] - target)),
                          drift, turn, used, gap_lr)


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-12 else np.array([0.0, 0.0, 1.0])


def chain_for_interior(chain: ChainArrays) -> ChainArrays:
    """A chain built with ``build_chain(..., reverse=True)`` lists its elements from the old
    end to the old start but keeps each element's document tail/end; the interior solver
    walks nodes in chain order, so swap them (the end of element i is then the tail of
    element i + 1 again)."""
    if not chain.reversed:
        return chain
    return dataclasses.replace(chain, element_tail=chain.element_end.copy(),
                               element_end=chain.element_tail.copy())
