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
``Connection.fixed_ends``; a chain whose start is free and whose end is fixed is solved from
its end; a link flagged ``end_effector`` next to an end makes that end follow rigidly, figs.
5.12/5.13); several goals → all effectors together, in one kernel call per frame.

Per frame, use one ``Kinematics(rig)`` (built once per rig revision: it caches every
connection's arrays and scratch memory) and call its ``solve`` / ``element_transforms``. The
module-level functions are thin wrappers that build a fresh ``Kinematics`` each call — always
right, but they redo the array building every time.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from app.model.rig import Rig
from app.solver.ccd import Effector, solve_ccd
from app.solver.chain import ChainArrays, build_chain
from app.solver.fk import base_frame, element_matrices, element_nodes, frames
from app.solver.interior import chain_for_interior, solve_interior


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


def _reach(chain: ChainArrays) -> float:
    return float(np.sum(np.linalg.norm(chain.element_end - chain.element_tail, axis=1)))


def _element_matrices_fast(chain: ChainArrays, q: np.ndarray, base: np.ndarray
                           ) -> np.ndarray:
    """``fk.element_matrices`` without the per-element Python loop (same numbers)."""
    R, P = frames(chain, q, base)
    R0, p0 = base_frame(chain, base)
    Rall = np.concatenate([R0[None], R])
    Pall = np.concatenate([p0[None], P])
    org = np.concatenate([chain.base_origin[None], chain.pivot_rest])
    f = chain.element_frame + 1
    out = np.zeros((len(f), 4, 4))
    out[:, :3, :3] = Rall[f]
    out[:, :3, 3] = Pall[f] - np.einsum("eij,ej->ei", Rall[f], org[f])
    out[:, 3, 3] = 1.0
    return out


class Kinematics:
    """Everything per rig that does not change from frame to frame: each connection's
    arrays (forward, and reversed on first use), element rows, reach and solver scratch.
    Build it again when the rig is edited (new revision); per frame call ``solve`` and
    ``element_transforms``.

    ``keep_end_direction``: a fixed end keeps the direction of its element as well as its
    node while an interior node is dragged."""

    def __init__(self, rig: Rig, keep_end_direction: bool = False) -> None:
        self.rig = rig
        self.keep_end_direction = keep_end_direction
        self.ids = np.array(sorted([*rig.bones, *rig.boxes]), dtype=np.int64)
        self.index = {int(e): i for i, e in enumerate(self.ids)}
        self.chains: dict[int, ChainArrays] = {}
        self.rows: dict[int, np.ndarray] = {}
        self.owner: dict[int, int] = {}
        self._reversed: dict[int, ChainArrays] = {}
        self._last: dict[int, tuple[np.ndarray, np.ndarray]] = {}  # held-goal detection
        for cid in sorted(rig.connections):
            chain = build_chain(rig, cid)
            self.chains[cid] = chain
            self.rows[cid] = np.array([self.index[int(e)] for e in chain.element_ids],
                                      dtype=np.int64)
            for e in chain.element_ids:
                self.owner.setdefault(int(e), cid)

    def reversed_chain(self, cid: int) -> ChainArrays:
        if cid not in self._reversed:
            self._reversed[cid] = build_chain(self.rig, cid, reverse=True)
        return self._reversed[cid]

    def rest_state(self) -> JointState:
        state = JointState()
        for cid, chain in self.chains.items():
            state.connections[cid] = ConnectionState(
                values=_values_from_q(chain, np.zeros(chain.n)))
        return state

    def connection_q(self, state: JointState, cid: int) -> np.ndarray:
        return _q_from_values(self.chains[cid], state.connections[cid].values)

    def element_transforms(self, state: JointState) -> tuple[np.ndarray, np.ndarray]:
        """See the module docstring (contract for the skin simulation)."""
        T = np.tile(np.eye(4), (len(self.ids), 1, 1))
        for cid, cstate in state.connections.items():
            if cid not in self.chains or not self.rig.connections[cid].links:
                continue
            chain = self.chains[cid]
            T[self.rows[cid]] = _element_matrices_fast(chain, self.connection_q(state, cid),
                                                       cstate.base)
        return self.ids.copy(), T

    def element_positions(self, state: JointState
                          ) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """Current (tail, end) node of every element in a connection."""
        out = {}
        for cid, cstate in state.connections.items():
            if cid not in self.chains:
                continue
            chain = self.chains[cid]
            tails, ends = element_nodes(chain, self.connection_q(state, cid), cstate.base)
            for i, e in enumerate(chain.element_ids):
                out[int(e)] = (tails[i], ends[i])
        return out

    def solve(self, state: JointState, goals: list[Goal], tol: float | None = None
              ) -> tuple[JointState, dict[int, tuple[np.ndarray, np.ndarray]]]:
        """New joint state and element node positions after driving the goals."""
        new = state.copy()
        by_conn: dict[int, list[Goal]] = {}
        for goal in goals:
            if goal.element_id not in self.owner:
                raise KeyError(f"element {goal.element_id} is in no connection")
            by_conn.setdefault(self.owner[goal.element_id], []).append(goal)
        for cid, cgoals in by_conn.items():
            self._solve_connection(new, cid, cgoals, tol)
        return new, self.element_positions(new)

    # -- per connection --------------------------------------------------------------------

    def _held(self, cid: int, goals: list[Goal], q: np.ndarray) -> bool:
        """True when the same goals are held and the pose is the one the last frame left:
        no seeded kicks then, so a goal stuck against the limits gives a still pose."""
        key = np.concatenate([np.asarray(g.position, dtype=np.float64) for g in goals])
        last = self._last.get(cid)
        return (last is not None and last[0].shape == key.shape
                and np.array_equal(last[0], key) and np.array_equal(last[1], q))

    def _remember(self, cid: int, goals: list[Goal], q: np.ndarray) -> None:
        key = np.concatenate([np.asarray(g.position, dtype=np.float64) for g in goals])
        self._last[cid] = (key, np.array(q, dtype=np.float64))

    def _solve_connection(self, state: JointState, cid: int, goals: list[Goal],
                          tol: float | None) -> None:
        rig = self.rig
        conn = rig.connections[cid]
        cstate = state.connections[cid]
        chain = self.chains[cid]
        q = _q_from_values(chain, cstate.values)
        held = self._held(cid, goals, q)
        tol = 1e-3 * _reach(chain) if tol is None else tol
        leaves = rig.connection_ends(cid)[1:]
        serial = len(leaves) == 1
        if len(goals) > 1:  # several effectors of one tree/chain, solved together
            effs = [self._effector(chain, g) for g in goals]
            res = solve_ccd(chain, q, effs, tol, base=cstate.base,
                            perturbations=0 if held else 4)
            q = res.q
        elif (serial and leaves[0] in conn.fixed_ends and conn.root not in conn.fixed_ends
              and (goals[0].element_id == conn.root or self._interior(conn, goals[0]))):
            self._solve_from_end(state, cid, goals[0], tol, held)
            q = _q_from_values(chain, cstate.values)
        else:
            goal = goals[0]
            i = chain.element_index(goal.element_id)
            tip = serial and goal.element_id == leaves[0] and goal.node == "end"
            if tip or not serial or (goal.element_id == conn.root and goal.node == "tail"):
                tails, _ = element_nodes(chain, q, cstate.base)
                # kicks only when the goal is within reach: a held unreachable goal stays
                inside = np.linalg.norm(goal.position - tails[min(1, len(tails) - 1)]) < \
                    _reach(chain)
                res = solve_ccd(chain, q, [self._effector(chain, goal)], tol,
                                base=cstate.base,
                                perturbations=4 if inside and not held else 0)
                q = res.q
            else:
                index = i if goal.node == "end" else i - 1
                q = solve_interior(chain, q, index, np.asarray(goal.position, float), tol,
                                   end_fixed=leaves[0] in conn.fixed_ends, base=cstate.base,
                                   keep_end_direction=self.keep_end_direction,
                                   near_end_rigid=self._end_link_rigid(leaves[0]),
                                   perturbations=0 if held else 2).q
        cstate.values = _values_from_q(chain, q)
        self._remember(cid, goals, q)

    def _interior(self, conn, goal: Goal) -> bool:
        return not (goal.element_id == conn.root and goal.node == "tail")

    def _end_link_rigid(self, end_element: int) -> bool:
        """figs. 5.12/5.13: a link flagged ``end_effector`` at the end makes the node next to
        it act as an end effector (the end element follows rigidly)."""
        return any(link.end_effector and end_element in (link.parent, link.child)
                   for link in self.rig.links.values())

    @staticmethod
    def _effector(chain: ChainArrays, goal: Goal) -> Effector:
        i = chain.element_index(goal.element_id)
        point = chain.element_end[i] if goal.node == "end" else chain.element_tail[i]
        return Effector(frame=int(chain.element_frame[i]), point=point,
                        goal=np.asarray(goal.position, dtype=np.float64))

    def _solve_from_end(self, state: JointState, cid: int, goal: Goal, tol: float,
                        held: bool) -> None:
        """A serial chain whose end is fixed and whose start (the document root) is free is
        driven from its end: the fixed leaf becomes the base (THESIS §5: reverse chains). A
        goal on the root's far node is an end-effector goal; any other node is an interior
        effector whose free side (toward the root) follows rigidly."""
        cstate = state.connections[cid]
        fwd = self.chains[cid]
        mats = _element_matrices_fast(fwd, _q_from_values(fwd, cstate.values), cstate.base)
        rev = self.reversed_chain(cid)
        rev_base = mats[fwd.element_index(int(rev.element_ids[0]))]
        q = _q_from_values(rev, cstate.values)
        root = self.rig.connections[cid].root
        root_i = rev.element_index(root)
        goal_p = np.asarray(goal.position, dtype=np.float64)
        walk = chain_for_interior(rev)  # nodes in chain order: end of i = tail of i + 1
        if goal.element_id == root:  # the root is the reversed chain's tip element
            point = rev.element_tail[root_i] if goal.node == "tail" else rev.element_end[root_i]
            eff = Effector(frame=int(rev.element_frame[root_i]), point=point, goal=goal_p)
            q = solve_ccd(rev, q, [eff], tol, base=rev_base, perturbations=0).q
        else:
            # the goal's document node as a node index of the reversed chain
            i = walk.element_index(goal.element_id)
            index = i if goal.node == "tail" else i - 1
            if index < 1:  # the fixed end's own node: it stays
                return
            q = solve_interior(walk, q, index, goal_p, tol, end_fixed=False, base=rev_base,
                               perturbations=0 if held else 2).q
        cstate.values = _values_from_q(rev, q)
        cstate.base = element_matrices(rev, q, rev_base)[root_i]


def rest_state(rig: Rig) -> JointState:
    return Kinematics(rig).rest_state()


def connection_q(rig: Rig, state: JointState, cid: int) -> tuple[ChainArrays, np.ndarray]:
    chain = build_chain(rig, cid)
    return chain, _q_from_values(chain, state.connections[cid].values)


def element_transforms(rig: Rig, state: JointState) -> tuple[np.ndarray, np.ndarray]:
    """See the module docstring (contract for the skin simulation). Uncached: prefer one
    ``Kinematics(rig)`` per rig revision in a frame loop."""
    return Kinematics(rig).element_transforms(state)


def element_positions(rig: Rig, state: JointState) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Current (tail, end) node of every element in a connection."""
    return Kinematics(rig).element_positions(state)


def solve(rig: Rig, state: JointState, goals: list[Goal], tol: float | None = None
          ) -> tuple[JointState, dict[int, tuple[np.ndarray, np.ndarray]]]:
    """New joint state and element node positions after driving the goals (uncached)."""
    return Kinematics(rig).solve(state, goals, tol)
