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
slide — as the rig defines them); it is plain data and can be copied freely (``copy()``).
``solve`` returns a new state; connections the goals do not touch keep their value arrays
(which the solver never writes to), solved connections get new read-only ones.

A ``Goal`` drives an element's node to a position and, optionally, the element to an
orientation (its rest-relative rotation, as ``element_transforms`` gives it) with weight
``orientation_weight`` against the position (eqs. 5.4-5.6, 5.18-5.20; 1 = the thesis's
w_o = 1 at the chain's own scale: the orientation term is multiplied by reach²). A link
flagged ``keep_direction`` makes a fixed end of its chain keep its direction while an
interior node is dragged.

Goals on a connection are dispatched as: one goal on the tip → end-effector CCD (from the
other end when only the tip end is fixed: the chain is driven reversed); one goal on an
interior node → the interior-effector solver (the end fixed or free per
``Connection.fixed_ends``; a chain whose start is free and whose end is fixed is solved from
its end; a link flagged ``end_effector`` next to an end makes that end follow rigidly, figs.
5.12/5.13); several goals → all effectors together, in one kernel call per frame. A goal that
is the same as the last frame's, from the pose that frame left, is a held goal: no restarts,
so the pose stays still.

Per frame, use one ``Kinematics(rig)`` (built once per rig revision: it caches every
connection's arrays, reach, effector packs and scratch memory, so a tip or multi-effector
solve is one kernel call plus a few dictionary operations) and call its ``solve`` /
``element_transforms``. The module-level functions are thin wrappers that build a fresh
``Kinematics`` each call — always right, but they redo the array building every time.
"""

from __future__ import annotations

import copy
from collections.abc import Iterator, Mapping, MutableMapping
from dataclasses import dataclass, field

import numpy as np

from app.model.geometry import quat_to_matrix
from app.model.rig import Rig
from app.solver import ccd_kernels as K
from app.solver.ccd import (
    Effector,
    PackedEffectors,
    Workspace,
    angle_tolerance,
    pack_effectors,
    solve_ccd,
)
from app.solver.chain import ChainArrays, build_chain
from app.solver.fk import base_frame, element_matrices, frames
from app.solver.interior import chain_for_interior, solve_interior

MAX_SWEEPS = 200        # per descent
POLISH_ITERS = 3
RESTARTS = 32           # keep-best restarts of a new goal (ccd_kernels.ccd_solve)
LIVE_RESTARTS = 4       # ... of a goal that moved on a little from the last solve's pose
LIVE_STEP = 0.05        # "a little": this share of the chain's reach
ANGLE_TOL = 1e-3        # radians: an orientation goal is met within this angle
REACH_TOL = 1e-3        # default position tolerance, × the chain's reach


class LinkValues(MutableMapping):
    """Per-link DOF values of one connection — link id → array, used like a dict — stored as
    the one flat DOF vector the solver works on: each link's values are a read-only view of
    it, made when asked for, so a solve neither splits its result into per-link arrays nor
    gathers them back. Assigning or deleting an entry turns the mapping into a plain dict of
    its own (the vector is forgotten)."""

    __slots__ = ("flat", "layout", "_own")

    def __init__(self, flat: np.ndarray, layout: _Connection) -> None:
        self.flat: np.ndarray | None = flat      # read-only
        self.layout = layout
        self._own: dict[int, np.ndarray] | None = None

    def _items(self) -> dict[int, np.ndarray]:
        if self._own is None:
            self._own = {link: self.flat[s] for link, s in self.layout.index.items()}
            self.flat = None
        return self._own

    def __getitem__(self, link: int) -> np.ndarray:
        if self._own is not None:
            return self._own[link]
        return self.flat[self.layout.index[link]]

    def __contains__(self, link: object) -> bool:
        return link in (self._own if self._own is not None else self.layout.index)

    def __iter__(self) -> Iterator[int]:
        return iter(self._own if self._own is not None else self.layout.index)

    def __len__(self) -> int:
        return len(self._own if self._own is not None else self.layout.index)

    def __setitem__(self, link: int, value: np.ndarray) -> None:
        self._items()[link] = value

    def __delitem__(self, link: int) -> None:
        del self._items()[link]

    def copy(self) -> LinkValues | dict[int, np.ndarray]:
        return LinkValues(self.flat, self.layout) if self._own is None else dict(self._own)

    def __deepcopy__(self, memo: dict) -> LinkValues | dict[int, np.ndarray]:
        if self._own is not None:
            return copy.deepcopy(self._own, memo)
        return LinkValues(self.flat, self.layout)  # the vector is read-only: share it

    def __repr__(self) -> str:
        return f"LinkValues({dict(self.items())!r})"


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
    """Drive the ``node`` ("end" or "tail") of an element to ``position`` and, if
    ``orientation`` is given (a 3x3 rotation or a quaternion w, x, y, z), turn the element to
    that rest-relative orientation with weight ``orientation_weight`` against the position
    (w_o of eq. 5.4 at the chain's scale; 0 = position only). The orientation is honoured
    wherever one kernel call solves the goals (a chain's tip, trees, several goals). A single
    goal on an interior node of a serial chain is not: the interior-node solver (THESIS
    §5.1.2, ``interior.solve_interior``) splits the chain at the node into two position-only
    CCD problems — the range test and the substitute goal of eqs. 5.22-5.24 and fig. 5.17
    are defined for a point, and with the end fixed the half beyond the node must keep that
    end where it is, so the node's element has no free DOFs of its own to turn to an
    orientation without moving the node. There the orientation is ignored; a fixed end keeps
    its direction through ``keep_direction`` instead. (Give the node's goal together with
    another goal — several goals go to one kernel call — to have it oriented.)"""

    element_id: int
    position: np.ndarray
    node: str = "end"
    orientation: np.ndarray | None = None
    orientation_weight: float = 1.0

    def rotation(self) -> np.ndarray | None:
        """The orientation goal as a 3x3 rotation (None: position only)."""
        if self.orientation is None or self.orientation_weight <= 0.0:
            return None
        o = np.asarray(self.orientation, dtype=np.float64)
        return quat_to_matrix(o) if o.shape == (4,) else o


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


class _Connection:
    """What one connection's solves reuse: its forward chain, the element rows, the DOF
    layout of its link values, the default tolerance, the effector packs and scratch."""

    def __init__(self, rig: Rig, cid: int, index: dict[int, int]) -> None:
        chain = build_chain(rig, cid)
        self.cid = cid
        self.chain = chain
        self.rows = np.array([index[int(e)] for e in chain.element_ids], dtype=np.int64)
        self.element_row = {int(e): i for i, e in enumerate(chain.element_ids)}
        # link id → its DOFs' slice of q (in document order on a forward chain)
        self.index = {int(link): slice(int(f), int(f) + int(c)) for link, f, c in zip(
            chain.joint_link, chain.joint_first, chain.joint_count, strict=True)}
        # forward chains store every link's values in document order: q is their concatenation
        self.plain = not bool(np.any(chain.joint_reversed))
        self.reach = max(chain.reach_radius, 1e-12)
        self.tol = REACH_TOL * self.reach
        self.damping = 1e-3 * self.reach
        self.workspaces: dict[int, Workspace] = {}
        self.plans: dict[tuple, tuple[PackedEffectors, bool]] = {}
        self.last: tuple[bytes, bytes, np.ndarray] | None = None  # the last solve's goals, pose
        doc = rig.connections[cid]
        self.root = doc.root
        self.leaves = rig.connection_ends(cid)[1:]
        self.serial = len(self.leaves) == 1
        self.end_fixed = self.serial and self.leaves[0] in doc.fixed_ends
        self.start_fixed = doc.root in doc.fixed_ends

    def workspace(self, m: int) -> Workspace:
        ws = self.workspaces.get(m)
        if ws is None:
            ws = self.workspaces[m] = Workspace(self.chain.n, m, MAX_SWEEPS, RESTARTS)
        return ws

    def q(self, values: Mapping[int, np.ndarray]) -> np.ndarray:
        """A writable copy of the connection's DOF vector from its link values."""
        if type(values) is LinkValues and values.layout is self and values.flat is not None:
            return values.flat.copy()
        return _q_from_values(self.chain, values)

    def values(self, q: np.ndarray) -> Mapping[int, np.ndarray]:
        """Link values of q, sharing q (made read-only) when the layout allows."""
        if not self.plain:
            return _values_from_q(self.chain, q)
        q.setflags(write=False)
        return LinkValues(q, self)

    def plan(self, goals: list[Goal]) -> tuple[PackedEffectors, bool]:
        """The reusable pack for goals on these element nodes, filled with their targets, and
        whether one kernel call solves them (``Kinematics._direct``): both are worked out
        once per set of goal nodes."""
        shape = (goals[0].element_id, goals[0].node) if len(goals) == 1 else \
            tuple((g.element_id, g.node) for g in goals)
        plan = self.plans.get(shape)
        if plan is None:
            plan = self.plans[shape] = (
                pack_effectors(self.chain, [self.effector(g) for g in goals]),
                Kinematics._direct(self, goals))
        pack = plan[0]
        for i, g in enumerate(goals):
            pack.goal[i] = g.position
            rotation = g.rotation()
            if rotation is None:
                pack.w_o[i] = 0.0
            else:
                pack.goal_axes[i] = rotation
                # eq. 5.4: w_o at the chain's scale, so position and orientation weigh alike
                pack.w_o[i] = g.orientation_weight * self.reach * self.reach
        return plan

    def effector(self, goal: Goal) -> Effector:
        chain = self.chain
        i = chain.element_index(goal.element_id)
        point = chain.element_end[i] if goal.node == "end" else chain.element_tail[i]
        return Effector(frame=int(chain.element_frame[i]), point=point,
                        goal=np.asarray(goal.position, dtype=np.float64))

    def restarts(self, pack: PackedEffectors, q: np.ndarray) -> tuple[int, bytes]:
        """(restarts, goal key) for this solve. A held goal — exactly the numbers of the last
        solve, from the pose it left — gets none, so a goal stuck against the limits gives a
        still pose; a goal that moved on a little from there (a live drag, a glove) gets a
        few, the pose it continues from being the best the last solve found; any other solve
        gets the full ``RESTARTS``. (An unoriented effector's goal axes stay as they were, so
        they never make goals differ.)"""
        key = pack.goal.tobytes() + pack.goal_axes.tobytes() + pack.w_o.tobytes()
        last = self.last
        if last is None or last[1] != q.tobytes() or last[2].shape != pack.goal.shape:
            return RESTARTS, key
        if last[0] == key:
            return 0, key
        moved = float(np.max(np.abs(pack.goal - last[2])))
        return (LIVE_RESTARTS if moved < LIVE_STEP * self.reach else RESTARTS), key

    def run(self, q: np.ndarray, pack: PackedEffectors, base: np.ndarray, tol: float,
            restarts: int) -> float:
        """One kernel call: q becomes the solved pose; returns the error."""
        ws = self.workspace(len(pack.frame))
        _, err = K.ccd_solve(*self.chain.kernel_args, base, q, *pack.args, tol * tol,
                             OTOL, MAX_SWEEPS, POLISH_ITERS, self.damping, restarts, 0,
                             self.reach, *ws.solve_args)
        return err


OTOL = angle_tolerance(ANGLE_TOL)


class ElementPositions(Mapping):
    """element id → (tail, end) node at a pose, worked out when read: one FK pass per
    connection on first access, then the element's two nodes (a solve need not pay for nodes
    nobody reads, a live session reads only its effectors')."""

    def __init__(self, kin: Kinematics, state: JointState) -> None:
        self._kin = kin
        self._state = state
        self._done: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._frames: dict[int, tuple | None] = {}
        self._complete = False

    def _pose(self, cid: int) -> tuple | None:
        """(chain, R, P, R0, p0) of a connection at the state's pose (None: not posed)."""
        if cid not in self._frames:
            cstate = self._state.connections.get(cid)
            conn = self._kin.connections.get(cid)
            if cstate is None or conn is None:
                self._frames[cid] = None
            else:
                R, P = frames(conn.chain, conn.q(cstate.values), cstate.base)
                self._frames[cid] = (conn.chain, R, P, *base_frame(conn.chain, cstate.base))
        return self._frames[cid]

    def _node_pair(self, cid: int, element_id: int) -> tuple[np.ndarray, np.ndarray] | None:
        pose = self._pose(cid)
        if pose is None:
            return None
        chain, R, P, R0, p0 = pose
        i = self._kin.connections[cid].element_row[element_id]
        f = int(chain.element_frame[i])
        Rf, Pf, org = (R0, p0, chain.base_origin) if f < 0 else (R[f], P[f],
                                                                 chain.pivot_rest[f])
        return Rf @ (chain.element_tail[i] - org) + Pf, Rf @ (chain.element_end[i] - org) + Pf

    def _all(self) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        if not self._complete:
            self._complete = True
            for cid in self._state.connections:
                conn = self._kin.connections.get(cid)
                for e in ([] if conn is None else conn.chain.element_ids.tolist()):
                    if e not in self._done:
                        pair = self._node_pair(cid, e)
                        if pair is not None:
                            self._done[e] = pair
        return self._done

    def __getitem__(self, element_id: int) -> tuple[np.ndarray, np.ndarray]:
        if element_id not in self._done:
            cid = self._kin.owner.get(int(element_id))
            pair = None if cid is None or cid not in self._state.connections else \
                self._node_pair(cid, int(element_id))
            if pair is None:
                raise KeyError(element_id)
            self._done[element_id] = pair
        return self._done[element_id]

    def __iter__(self) -> Iterator[int]:
        return iter(self._all())

    def __len__(self) -> int:
        return len(self._all())


class Kinematics:
    """Everything per rig that does not change from frame to frame: each connection's
    arrays (forward, and reversed on first use), element rows, reach, effector packs and
    solver scratch. Build it again when the rig is edited (new revision); per frame call
    ``solve`` and ``element_transforms``.

    ``keep_end_direction``: a fixed end keeps the direction of its element as well as its
    node while an interior node is dragged (per chain also when the end's link is flagged
    ``keep_direction``)."""

    def __init__(self, rig: Rig, keep_end_direction: bool = False) -> None:
        self.rig = rig
        self.keep_end_direction = keep_end_direction
        self.ids = np.array(sorted([*rig.bones, *rig.boxes]), dtype=np.int64)
        self.index = {int(e): i for i, e in enumerate(self.ids)}
        self.connections: dict[int, _Connection] = {}
        self.owner: dict[int, int] = {}
        self._reversed: dict[int, ChainArrays] = {}
        for cid in sorted(rig.connections):
            conn = _Connection(rig, cid, self.index)
            self.connections[cid] = conn
            for e in conn.chain.element_ids:
                self.owner.setdefault(int(e), cid)
        self.chains = {cid: c.chain for cid, c in self.connections.items()}
        self.rows = {cid: c.rows for cid, c in self.connections.items()}

    def reversed_chain(self, cid: int) -> ChainArrays:
        if cid not in self._reversed:
            self._reversed[cid] = build_chain(self.rig, cid, reverse=True)
        return self._reversed[cid]

    def rest_state(self) -> JointState:
        state = JointState()
        for cid, conn in self.connections.items():
            state.connections[cid] = ConnectionState(values=conn.values(np.zeros(conn.chain.n)))
        return state

    def connection_q(self, state: JointState, cid: int) -> np.ndarray:
        return self.connections[cid].q(state.connections[cid].values)

    def reach(self, cid: int) -> float:
        """Radius of the connection's reach sphere about its base pivot."""
        return self.connections[cid].reach

    def element_transforms(self, state: JointState) -> tuple[np.ndarray, np.ndarray]:
        """See the module docstring (contract for the skin simulation)."""
        T = np.tile(np.eye(4), (len(self.ids), 1, 1))
        for cid, cstate in state.connections.items():
            if cid not in self.connections or not self.rig.connections[cid].links:
                continue
            conn = self.connections[cid]
            T[conn.rows] = _element_matrices_fast(conn.chain, conn.q(cstate.values),
                                                  cstate.base)
        return self.ids.copy(), T

    def element_positions(self, state: JointState
                          ) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """Current (tail, end) node of every element in a connection."""
        return dict(ElementPositions(self, state))

    def solve(self, state: JointState, goals: list[Goal], tol: float | None = None
              ) -> tuple[JointState, Mapping[int, tuple[np.ndarray, np.ndarray]]]:
        """New joint state and element node positions (worked out when read) after driving
        the goals."""
        by_conn: dict[int, list[Goal]] = {}
        for goal in goals:
            cid = self.owner.get(goal.element_id)
            if cid is None:
                raise KeyError(f"element {goal.element_id} is in no connection")
            if cid in by_conn:
                by_conn[cid].append(goal)
            else:
                by_conn[cid] = [goal]
        new = JointState({cid: cstate if cid in by_conn else ConnectionState(
            cstate.base, cstate.values.copy()) for cid, cstate in state.connections.items()})
        for cid, cgoals in by_conn.items():
            new.connections[cid] = self._solve_connection(state.connections[cid], cid,
                                                          cgoals, tol)
        return new, ElementPositions(self, new)

    # -- per connection --------------------------------------------------------------------

    def _solve_connection(self, cstate: ConnectionState, cid: int, goals: list[Goal],
                          tol: float | None) -> ConnectionState:
        conn = self.connections[cid]
        q = conn.q(cstate.values)
        pack, direct = conn.plan(goals)
        restarts, key = conn.restarts(pack, q)
        held = restarts == 0
        tol = conn.tol if tol is None else tol
        base = np.ascontiguousarray(cstate.base, dtype=np.float64)
        if direct:
            conn.run(q, pack, base, tol, restarts)
            out = ConnectionState(base, conn.values(q))
        else:
            out = ConnectionState(base.copy(), cstate.values)
            if self._from_end(conn, goals[0]):
                self._solve_from_end(out, cid, goals[0], tol, held)
            else:
                out.values = conn.values(self._solve_interior(conn, q, goals[0], base, tol,
                                                              held))
            q = conn.q(out.values)
        conn.last = (key, q.tobytes(), pack.goal.copy())
        return out

    @staticmethod
    def _direct(conn: _Connection, goals: list[Goal]) -> bool:
        """One kernel call serves: several goals, a goal on a tree, on the tip of a serial
        chain, or on the root's tail — unless the chain must be driven from its end."""
        if len(goals) > 1 or not conn.serial:
            return True
        goal = goals[0]
        if Kinematics._from_end(conn, goal):
            return False
        tip = goal.element_id == conn.leaves[0] and goal.node == "end"
        return tip or (goal.element_id == conn.root and goal.node == "tail")

    @staticmethod
    def _from_end(conn: _Connection, goal: Goal) -> bool:
        """A serial chain whose end is fixed and whose start is free is driven from its end,
        whichever node the goal is on (the fixed end's own node stays)."""
        return conn.end_fixed and not conn.start_fixed

    def _solve_interior(self, conn: _Connection, q: np.ndarray, goal: Goal, base: np.ndarray,
                        tol: float, held: bool) -> np.ndarray:
        chain = conn.chain
        end = conn.leaves[0]
        i = chain.element_index(goal.element_id)
        index = i if goal.node == "end" else i - 1
        return solve_interior(chain, q, index, np.asarray(goal.position, float), tol,
                              end_fixed=conn.end_fixed, base=base,
                              keep_end_direction=self._keeps_direction(end),
                              near_end_rigid=self._end_link_rigid(end),
                              restarts=0 if held else 2).q

    def _keeps_direction(self, end_element: int) -> bool:
        return self.keep_end_direction or any(
            link.keep_direction and link.child == end_element
            for link in self.rig.links.values())

    def _end_link_rigid(self, end_element: int) -> bool:
        """figs. 5.12/5.13: a link flagged ``end_effector`` at the end makes the node next to
        it act as an end effector (the end element follows rigidly)."""
        return any(link.end_effector and end_element in (link.parent, link.child)
                   for link in self.rig.links.values())

    def _solve_from_end(self, cstate: ConnectionState, cid: int, goal: Goal, tol: float,
                        held: bool) -> None:
        """A serial chain whose end is fixed and whose start (the document root) is free is
        driven from its end: the fixed leaf becomes the base (THESIS §5: reverse chains). A
        goal on the root's far node is an end-effector goal; any other node is an interior
        effector whose free side (toward the root) follows rigidly."""
        fwd = self.connections[cid].chain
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
            q = solve_ccd(rev, q, [eff], tol, base=rev_base, restarts=0).q
        else:
            # the goal's document node as a node index of the reversed chain
            i = walk.element_index(goal.element_id)
            index = i if goal.node == "tail" else i - 1
            if index < 1:  # the fixed end's own node: it stays
                return
            q = solve_interior(walk, q, index, goal_p, tol, end_fixed=False, base=rev_base,
                               restarts=0 if held else 2).q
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
          ) -> tuple[JointState, Mapping[int, tuple[np.ndarray, np.ndarray]]]:
    """New joint state and element node positions after driving the goals (uncached)."""
    return Kinematics(rig).solve(state, goals, tol)
