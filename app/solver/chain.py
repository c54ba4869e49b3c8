"""Flat arrays for kinematics, built from the document's Connection/Link objects (THESIS §4).

A connection's tree of links becomes a tree of scalar degrees of freedom (DOFs): a rotation
link with 1-3 free axes is that many stacked hinges about the x, y, z axes of the link's own
frame (``rig.link_frame``: the parent element's frame turned by the link's axis orientation,
so any hinge direction can be chosen) at the link's pivot ("a ball joint is three stacked
hinges", Parent 2008); a translation
link is one slider along the child bone; a lock link adds no DOF (the child moves rigidly with
its parent).

Everything is stored *rest-relative* in puppet (world) coordinates: a DOF's axis is the world
direction of its parent-frame axis in the rest pose, and a DOF frame k carries a rotation R_k
(relative to rest) and the current position P_k of its pivot. An element attached to frame k
maps a rest point x to ``R_k (x - pivot_rest_k) + P_k``. Frame -1 is the connection's base
(the root element), given by a base transform.

DOFs are in topological order (parents before children), so forward kinematics is one O(n)
pass and a CCD sweep from an effector back to the base is O(n).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from app.model.rig import Link, LinkType, Rig, link_frame

KIND_ROTATION = 0
KIND_TRANSLATION = 1
AXIS_PLANES = ("YZ", "XZ", "XY")  # rotation about local x moves points in the YZ plane, ...


@dataclass
class ChainArrays:
    """One connection (or a synthetic chain) as arrays. n = number of DOFs, J = joints
    (links with at least one DOF), E = elements."""

    parent: np.ndarray        # (n,) int64, parent DOF (-1 = base)
    offset: np.ndarray        # (n, 3) rest pivot minus the parent's rest pivot
    pivot_rest: np.ndarray    # (n, 3)
    axis: np.ndarray          # (n, 3) unit world axis at rest
    kind: np.ndarray          # (n,) int64, KIND_ROTATION / KIND_TRANSLATION
    lo: np.ndarray            # (n,) joint limits (radians or length units)
    hi: np.ndarray
    eps: np.ndarray           # (n,) joint weight eps_i of eq. 5.21
    max_step: np.ndarray      # (n,) bound on one update of the DOF
    joint: np.ndarray         # (n,) joint index of each DOF
    joint_first: np.ndarray   # (J,) first DOF of each joint
    joint_count: np.ndarray   # (J,) number of DOFs of each joint
    joint_link: np.ndarray    # (J,) link id (-1 for synthetic chains)
    cone_axis: np.ndarray     # (J, 3) world rest cone axis (unit)
    cone_cos: np.ndarray      # (J,) cos of the cone half angle; -2 = no cone
    twist_lo: np.ndarray      # (J,) twist limits about the child's rest direction
    twist_hi: np.ndarray
    rest_dir: np.ndarray      # (J, 3) child bone's rest direction (unit)
    joint_reversed: np.ndarray  # (J,) 1 when the DOFs store the inverse relative rotation
    base_origin: np.ndarray   # (3,) base frame's rest pivot
    element_ids: np.ndarray   # (E,) element ids, tree order (base element first)
    element_frame: np.ndarray  # (E,) DOF frame each element follows (-1 = base)
    element_tail: np.ndarray  # (E, 3) rest nodes of each element (boxes: centre twice)
    element_end: np.ndarray
    reversed: bool = False
    # solver scratch kept with the chain (workspaces, effector packs): built on first use
    scratch: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def n(self) -> int:
        return int(self.parent.shape[0])

    @cached_property
    def kernel_args(self) -> tuple:
        """The chain's arrays in the order every kinematics kernel takes them."""
        return (self.parent, self.offset, self.pivot_rest, self.axis, self.kind, self.lo,
                self.hi, self.eps, self.max_step, self.joint, self.joint_first,
                self.joint_count, self.cone_axis, self.cone_cos, self.twist_lo, self.twist_hi,
                self.rest_dir, self.joint_reversed, self.base_origin)

    @cached_property
    def reach_radius(self) -> float:
        """The radius of the reach sphere about the base pivot: over every element node, the
        pivot-to-pivot path from the base to the node's frame plus the node's distance from
        that frame's pivot (a box counts with its centre, which its goals drive)."""
        path = np.zeros(self.n)
        for k in range(self.n):
            up = 0.0 if self.parent[k] < 0 else path[self.parent[k]]
            path[k] = up + float(np.linalg.norm(self.offset[k]))
        reach = 0.0
        for i, f in enumerate(self.element_frame):
            org = self.frame_pivot_rest(int(f))
            along = 0.0 if f < 0 else path[f]
            far = max(np.linalg.norm(self.element_tail[i] - org),
                      np.linalg.norm(self.element_end[i] - org))
            reach = max(reach, along + float(far))
        return reach

    def frame_pivot_rest(self, frame: int) -> np.ndarray:
        return self.base_origin if frame < 0 else self.pivot_rest[frame]

    def path_to_base(self, frame: int, stop: int = -1) -> np.ndarray:
        """DOFs from ``frame`` back toward the base (effector side first), excluding ``stop``
        and its ancestors: the order of one CCD sweep (fig. 5.14)."""
        path = []
        k = frame
        while k >= 0 and k != stop:
            path.append(k)
            k = int(self.parent[k])
        return np.asarray(path, dtype=np.int64)

    def element_index(self, element_id: int) -> int:
        hits = np.flatnonzero(self.element_ids == element_id)
        if hits.size == 0:
            raise KeyError(f"element {element_id} is not part of this chain")
        return int(hits[0])

    def reach(self) -> float:
        """The radius of the reach sphere about the base pivot (``reach_radius``, computed
        once per chain)."""
        return self.reach_radius


def _nodes(rig: Rig, element_id: int) -> tuple[np.ndarray, np.ndarray]:
    if element_id in rig.bones:
        bone = rig.bones[element_id]
        return bone.tail.astype(np.float64), bone.end.astype(np.float64)
    box = rig.boxes[element_id]
    return box.center.astype(np.float64), box.center.astype(np.float64)


def _link_dofs(rig: Rig, link: Link, reverse: bool
               ) -> list[tuple[np.ndarray, int, float, float]]:
    """(world axis, kind, lo, hi) per DOF of one link, in stacking order. Axes are the
    link's own frame's axes (``link_frame``: its document parent's frame turned by the
    link's axis orientation, even when the chain is driven reversed)."""
    if link.kind is LinkType.LOCK:
        return []
    frame = link_frame(rig, link)
    if link.kind is LinkType.TRANSLATION:
        # a slider moves the child along its own bone (telescoping)
        tail, end = _nodes(rig, link.child)
        d = end - tail
        d = frame[:, 2] if np.linalg.norm(d) < 1e-12 else d / np.linalg.norm(d)
        lo, hi = link.translation_range
        if reverse:
            return [(d, KIND_TRANSLATION, -hi, lo * -1.0)]
        return [(d, KIND_TRANSLATION, lo, hi)]
    dofs = []
    for i in range(3):
        lo, hi = link.ranges[AXIS_PLANES[i]]
        if link.axes[i] and hi > lo:
            dofs.append((frame[:, i].copy(), KIND_ROTATION, lo, hi))
    if reverse:  # R_child = R_parent Rx Ry Rz  =>  R_parent = R_child Rz^-1 Ry^-1 Rx^-1
        dofs = [(a, k, -hi, -lo) for a, k, lo, hi in reversed(dofs)]
    return dofs


def build_chain(rig: Rig, connection_id: int, reverse: bool = False) -> ChainArrays:
    """Arrays of one connection. ``reverse`` drives a serial chain from its other end: the
    last leaf becomes the base and every link's relative rotation is stored inverted (the
    pivot and axes stay the same world entities)."""
    conn = rig.connections[connection_id]
    links = [rig.links[i] for i in conn.links]
    root = conn.root
    # undirected adjacency so the tree can be walked from either end
    adjacency: dict[int, list[tuple[Link, int, bool]]] = {}
    for link in links:
        adjacency.setdefault(link.parent, []).append((link, link.child, False))
        adjacency.setdefault(link.child, []).append((link, link.parent, True))
    if reverse:
        leaves = [e for e in rig.connection_ends(connection_id)[1:]]
        if len(leaves) != 1:
            raise ValueError(f"connection {connection_id} is a tree; only serial chains can "
                             "be driven from the other end")
        root = leaves[0]

    parent, offset, pivot_rest, axis, kind = [], [], [], [], []
    lo, hi, eps, max_step, joint = [], [], [], [], []
    j_first, j_count, j_link, cone_axis, cone_cos = [], [], [], [], []
    twist_lo, twist_hi, rest_dir, j_rev = [], [], [], []
    base_origin = _nodes(rig, root)[0] if not reverse else _nodes(rig, root)[1]
    element_ids, element_frame = [root], [-1]
    tails, ends = [_nodes(rig, root)[0]], [_nodes(rig, root)[1]]
    frame_of = {root: -1}
    queue, seen = [root], {root}
    while queue:
        el = queue.pop(0)
        for link, other, backwards in sorted(adjacency.get(el, []), key=lambda t: t[0].id):
            if other in seen:
                continue
            seen.add(other)
            queue.append(other)
            pframe = frame_of[el]
            origin = base_origin if pframe < 0 else pivot_rest[pframe]
            pivot = np.asarray(link.pivot, dtype=np.float64)
            dofs = _link_dofs(rig, link, backwards)
            if dofs:
                j = len(j_first)
                j_first.append(len(parent))
                j_count.append(len(dofs))
                j_link.append(link.id)
                pf = link_frame(rig, link)
                if link.cone_axis is not None and link.cone_half_angle < math.pi:
                    c = pf @ np.asarray(link.cone_axis, dtype=np.float64)
                    cone_axis.append(c / np.linalg.norm(c))
                    cone_cos.append(math.cos(link.cone_half_angle))
                else:
                    cone_axis.append(np.array([0.0, 0.0, 1.0]))
                    cone_cos.append(-2.0)
                twist_lo.append(link.twist_range[0])
                twist_hi.append(link.twist_range[1])
                ct, ce = _nodes(rig, link.child)
                d = ce - ct
                rest_dir.append(d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-12
                                else pf[:, 2].copy())
                j_rev.append(1 if backwards else 0)
                for m, (a, kd, l0, h0) in enumerate(dofs):
                    k = len(parent)
                    parent.append(pframe if m == 0 else k - 1)
                    offset.append(pivot - origin if m == 0 else np.zeros(3))
                    pivot_rest.append(pivot)
                    axis.append(a / np.linalg.norm(a))
                    kind.append(kd)
                    lo.append(l0)
                    hi.append(h0)
                    eps.append(float(link.stiffness))
                    max_step.append(float(link.max_step))
                    joint.append(j)
                    origin = pivot
                frame_of[other] = len(parent) - 1
            else:
                frame_of[other] = pframe
            element_ids.append(other)
            element_frame.append(frame_of[other])
            t, e = _nodes(rig, other)
            tails.append(t)
            ends.append(e)
    return _pack(parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint,
                 j_first, j_count, j_link, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir,
                 j_rev, base_origin, element_ids, element_frame, tails, ends, reverse)


def _pack(parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, j_first,
          j_count, j_link, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, j_rev,
          base_origin, element_ids, element_frame, tails, ends, reverse) -> ChainArrays:
    f = lambda v, shape=(0,): (np.asarray(v, dtype=np.float64).reshape(-1, *shape[1:])  # noqa: E731
                               if len(v) else np.zeros(shape))
    i = lambda v: np.asarray(v, dtype=np.int64).reshape(-1)  # noqa: E731
    return ChainArrays(
        parent=i(parent), offset=f(offset, (0, 3)), pivot_rest=f(pivot_rest, (0, 3)),
        axis=f(axis, (0, 3)), kind=i(kind), lo=f(lo), hi=f(hi), eps=f(eps),
        max_step=f(max_step), joint=i(joint), joint_first=i(j_first), joint_count=i(j_count),
        joint_link=i(j_link), cone_axis=f(cone_axis, (0, 3)), cone_cos=f(cone_cos),
        twist_lo=f(twist_lo), twist_hi=f(twist_hi), rest_dir=f(rest_dir, (0, 3)),
        joint_reversed=i(j_rev), base_origin=np.asarray(base_origin, dtype=np.float64),
        element_ids=i(element_ids), element_frame=i(element_frame),
        element_tail=f(tails, (0, 3)), element_end=f(ends, (0, 3)), reversed=reverse)


def synthetic_chain(lengths: np.ndarray, axes: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                    eps: np.ndarray | None = None, max_step: float = math.pi,
                    kinds: np.ndarray | None = None) -> ChainArrays:
    """A serial chain of hinges along +x (benchmarks, tests): joint i sits at the sum of the
    first i lengths and rotates about ``axes[i]``; the effector is the tip at the total
    length. One DOF per joint; element i is the segment after joint i (element 0 = base)."""
    n = len(lengths)
    x = np.concatenate([[0.0], np.cumsum(lengths)])
    pivots = np.column_stack([x[:n], np.zeros(n), np.zeros(n)])
    offset = np.diff(np.vstack([np.zeros(3), pivots]), axis=0)
    ax = np.asarray(axes, dtype=np.float64)
    ax = ax / np.linalg.norm(ax, axis=1, keepdims=True)
    kind = np.zeros(n, dtype=np.int64) if kinds is None else np.asarray(kinds, dtype=np.int64)
    e = np.ones(n) if eps is None else np.asarray(eps, dtype=np.float64)
    tails = np.vstack([[-1e-3, 0.0, 0.0], pivots])
    ends = np.vstack([[0.0, 0.0, 0.0], pivots[1:], [[x[n], 0.0, 0.0]]])
    dirs = np.tile([1.0, 0.0, 0.0], (n, 1))
    return _pack(np.arange(n) - 1, offset, pivots, ax, kind, np.asarray(lo, float),
                 np.asarray(hi, float), e, np.full(n, max_step), np.arange(n),
                 np.arange(n), np.ones(n), -np.ones(n), np.tile([0.0, 0.0, 1.0], (n, 1)),
                 np.full(n, -2.0), np.full(n, -math.pi), np.full(n, math.pi), dirs,
                 np.zeros(n), np.zeros(3), np.arange(n + 1), np.arange(n + 1) - 1, tails, ends,
                 False)
