"""The one small interface between the document and the kinematic solvers:
pose in, goals in → new joint state and positions out.

    state = rest_state(rig)                          # every connection at rest
    state, positions = solve(rig, state, [Goal(element_id=5, position=p)])
    ids, T = element_transforms(rig, state)          # for the skin / binding

Contract (relied on by the skin simulation):

``element_transforms(rig, state) -> (ids, T)`` — ``ids`` is an (E,) int64 array of every
bone and box id of the rig (sorted), ``T`` an (E, 4, 4) array of rigid transforms *relative to
the rest pose*: a rest-pose point x of element ids[e] is at ``T[e, :3, :3] @ x + T[e, :3, 3]``
in the current pose. ``rest_state(rig)`` gives identity for every element; elements in no
connection always get identity.

``JointState`` holds, per connection, the 4x4 rest-relative transform of its root element and
the DOF values of each link (forward order: the link's free x, y, z rotations — or its one
slide — as the rig defines them); it is plain data and can be copied freely.

Goals on a connection are dispatched as: one goal on the tip → end-effector CCD (from the
other end when only the tip end is fixed: the chain is driven reversed); one goal on an
interior node → the interior-effector solver (the end fixed or free per
``Connection.fixed_ends``); several goals → all effectors together.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from app.model.rig import Rig
from app.solver.ccd import Effector, solve_ccd
from app.solver.chain import ChainArrays, build_chain
from app.solver.fk import element_matrices, element_nodes
from app.solver.interior import solve_interior
from app.solver.multi_effector import solve_multi


@dataclass
class ConnectionState:
    base: np.ndarray = field(default_factory=lambda: np.eye(4))
    values: dict[int, np.ndarray] = field(default_factory=dict)


@dataclass
class JointState:
    connections: dict[int, ConnectionState] = field(default_factory=dict)

    def copy(self) -> JointState:
        return copy.deepcopy(self)


@dataclass
class Goal:
    """Drive the ``node`` ("end" or "tail") of an element to ``position``."""

    element_id: int
    position: np.ndarray
    node: str = "end"


def rest_state(rig: Rig) -> JointState:
    state = JointState()
    for cid in rig.connections:
        chain = build_chain(rig, cid)
        state.connections[cid] = ConnectionState(values=_values_from_q(chain, np.zeros(chain.n)))
    return state


def _values_from_q(chain: ChainArrays, q: np.ndarray) -> dict[int, np.ndarray]:
    """Per-link DOF values in forward order (reversed chains store inverted rotations)."""
    out = {}
    for j, link in enumerate(chain.joint_link):
        f, c = int(chain.joint_first[j]), int(chain.joint_count[j])
        v = np.array(q[f:f + c], dtype=np.float64)
        out[int(link)] = -v[::-1] if chain.joint_reversed[j] else v
    return out


def _q_from_values(chain: ChainArrays, values: dict[int, np.ndarray]) -> np.ndarray:
    q = np.zeros(chain.n)
    for j, link in enumerate(chain.joint_link):
        f, c = int(chain.joint_first[j]), int(chain.joint_count[j])
        v = np.asarray(values.get(int(link), np.zeros(c)), dtype=np.float64)
        q[f:f + c] = -v[::-1] if chain.joint_reversed[j] else v
    return q


def connection_q(rig: Rig, state: JointState, cid: int) -> tuple[ChainArrays, np.ndarray]:
    chain = build_chain(rig, cid)
    return chain, _q_from_values(chain, state.connections[cid].values)


def element_transforms(rig: Rig, state: JointState) -> tuple[np.ndarray, np.ndarray]:
    """See the module docstring (contract for the skin simulation)."""
    ids = np.array(sorted([*rig.bones, *rig.boxes]), dtype=np.int64)
    T = np.tile(np.eye(4), (len(ids), 1, 1))
    index = {int(e): i for i, e in enumerate(ids)}
    for cid, cstate in state.connections.items():
        if cid not in rig.connections or not rig.connections[cid].links:
            continue
        chain, q = connection_q(rig, state, cid)
        mats = element_matrices(chain, q, cstate.base)
        for e, M in zip(chain.element_ids, mats, strict=True):
            T[index[int(e)]] = M
    return ids, T


def element_positions(rig: Rig, state: JointState) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Current (tail, end) node of every element in a connection."""
    out = {}
    for cid, cstate in state.connections.items():
        chain, q = connection_q(rig, state, cid)
        tails, ends = element_nodes(chain, q, cstate.base)
        for i, e in enumerate(chain.element_ids):
            out[int(e)] = (tails[i], ends[i])
    return out


def _connection_of(rig: Rig, element_id: int) -> int:
    for cid in sorted(rig.connections):
        if element_id in rig.connection_elements(cid):
            return cid
    raise KeyError(f"element {element_id} is in no connection")


def _reach(chain: ChainArrays) -> float:
    return float(np.sum(np.linalg.norm(chain.element_end - chain.element_tail, axis=1)))


def solve(rig: Rig, state: JointState, goals: list[Goal], tol: float | None = None
          ) -> tuple[JointState, dict[int, tuple[np.ndarray, np.ndarray]]]:
    """New joint state and element node positions after driving the goals."""
    new = state.copy()
    by_conn: dict[int, list[Goal]] = {}
    for goal in goals:
        by_conn.setdefault(_connection_of(rig, goal.element_id), []).append(goal)
    for cid, cgoals in by_conn.items():
        _solve_connection(rig, new, cid, cgoals, tol)
    return new, element_positions(rig, new)


def _solve_connection(rig: Rig, state: JointState, cid: int, goals: list[Goal],
                      tol: float | None) -> None:
    conn = rig.connections[cid]
    cstate = state.connections[cid]
    chain = build_chain(rig, cid)
    q = _q_from_values(chain, cstate.values)
    tol = 1e-3 * _reach(chain) if tol is None else tol
    ends = rig.connection_ends(cid)
    leaves = ends[1:]
    if len(goals) > 1:
        res = solve_multi(chain, q, {g.element_id: g.position for g in goals}, tol,
                          base=cstate.base)
        cstate.values = _values_from_q(chain, res.q)
        return
    goal = goals[0]
    i = chain.element_index(goal.element_id)
    serial = len(leaves) == 1
    tip = serial and goal.element_id == leaves[0] and goal.node == "end"
    if (serial and goal.element_id == conn.root and leaves[0] in conn.fixed_ends
            and conn.root not in conn.fixed_ends):
        _solve_reversed(rig, state, cid, goal, tol)
        return
    if tip or not serial:
        point = chain.element_end[i] if goal.node == "end" else chain.element_tail[i]
        eff = Effector(frame=int(chain.element_frame[i]), point=point,
                       goal=np.asarray(goal.position, dtype=np.float64))
        tails, _ = element_nodes(chain, q, cstate.base)
        # kicks only when the goal is within reach: a held unreachable goal stays still
        inside = np.linalg.norm(goal.position - tails[min(1, len(tails) - 1)]) < _reach(chain)
        res = solve_ccd(chain, q, [eff], tol, base=cstate.base,
                        perturbations=4 if inside else 0)
        cstate.values = _values_from_q(chain, res.q)
        return
    index = i if goal.node == "end" else i - 1
    res_i = solve_interior(chain, q, index, np.asarray(goal.position, dtype=np.float64), tol,
                           end_fixed=leaves[0] in conn.fixed_ends, base=cstate.base)
    cstate.values = _values_from_q(chain, res_i.q)


def _solve_reversed(rig: Rig, state: JointState, cid: int, goal: Goal, tol: float) -> None:
    """Drive a serial chain from its other end: the fixed leaf is the base, the document's
    (free) root carries the effector (THESIS §5: reverse chains)."""
    cstate = state.connections[cid]
    fwd = build_chain(rig, cid)
    mats = element_matrices(fwd, _q_from_values(fwd, cstate.values), cstate.base)
    rev = build_chain(rig, cid, reverse=True)
    rev_base = mats[fwd.element_index(int(rev.element_ids[0]))]
    q = _q_from_values(rev, cstate.values)
    root_i = rev.element_index(rig.connections[cid].root)
    point = rev.element_tail[root_i] if goal.node == "tail" else rev.element_end[root_i]
    eff = Effector(frame=int(rev.element_frame[root_i]), point=point,
                   goal=np.asarray(goal.position, dtype=np.float64))
    res = solve_ccd(rev, q, [eff], tol, base=rev_base, perturbations=0)
    cstate.values = _values_from_q(rev, res.q)
    cstate.base = element_matrices(rev, res.q, rev_base)[root_i]
