"""Where every drawable and grabbable thing of the scene is, for one pose: bone nodes, the
effector tori (and the turn handle of the selected one), the influence handles, the joint
range fans and cones, the axis gizmo of the link being edited, the magnets and the hand
model. Plain numpy (no Qt): the render items draw from it and the picking casts rays at it, so
what the user sees is exactly what the mouse grabs."""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

from app.model.geometry import quat_to_matrix
from app.model.puppet import Puppet
from app.model.rig import PLANES, Rig, link_frame
from app.solver import kinematics

log = logging.getLogger(__name__)

AXIS_OF_PLANE = {"YZ": 0, "XZ": 1, "XY": 2}  # rotation about local x sweeps the YZ plane...
INFLUENCE_AXES = ((0, -1.0), (0, 1.0), (1, -1.0), (1, 1.0), (2, -1.0), (2, 1.0))
AXIS_REACH = 1.35  # the axis gizmo's arms, × the range fans' radius (so they stick out)
JOINT_EPS = 0.01  # nodes closer than this (× scene scale) meet at a joint
GRIP_INSET = 0.045  # ... and are grabbed this far (× scale) along their own bone
GRIP_INSET_MAX = 0.4  # ... at most this fraction of the bone's length
BOX_TURN_REACH = 1.3  # a box's turn handles: this times its largest half extent out
HAND_FAN = 0.07  # fingertips not placed yet fan out this far (× scale) above the wrist


@dataclass
class Handle:
    """A grabbable point. ``kind``: "influence" (key: bone, handle 0..5), "range" (link, plane,
    side 0 = lower / 1 = upper), "cone_axis" / "cone_rim" (link), "link_axis" (link, axis
    0 = x / 1 = y / 2 = z of the link's own frame), "magnet" (element, 0 = lower / 1 = upper
    stopper), "rotation_point", "pivot" (link), "effector_turn" (element: the direction
    handle of the selected effector, posed views only)."""

    kind: str
    key: tuple
    position: np.ndarray
    data: dict = field(default_factory=dict)


@dataclass
class Effector:
    """An effector torus: the end node of a chain's leaf (an end effector) or of a link's child
    marked Endeffector (THESIS §8)."""

    element_id: int
    connection_id: int
    position: np.ndarray
    axis: np.ndarray
    active: bool = False


@dataclass
class SceneLayout:
    scale: float
    nodes: dict[int, tuple[np.ndarray, np.ndarray]]  # bone id → posed (tail, end)
    transforms: dict[int, np.ndarray]  # element id → rest-relative 4×4
    boxes: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]]  # id → centre, R, half extents
    active_elements: set[int]
    selected_element: int | None
    effectors: list[Effector]
    handles: list[Handle]
    state: kinematics.JointState | None
    posed: bool
    # (bone, 0 tail / 1 end) → where that node is drawn and grabbed (its own position, or a
    # little way along its bone where it meets other nodes at a joint)
    node_grips: dict[tuple[int, int], np.ndarray] = field(default_factory=dict)

    def handles_of(self, kind: str) -> list[Handle]:
        return [h for h in self.handles if h.kind == kind]

    def element_center(self, element_id: int) -> np.ndarray | None:
        if element_id in self.nodes:
            tail, end = self.nodes[element_id]
            return (tail + end) / 2.0
        if element_id in self.boxes:
            return self.boxes[element_id][0]
        return None


def current_state(rig: Rig, pose: kinematics.JointState | None) -> kinematics.JointState:
    """``pose`` fitted to the rig as it is now: connections added since get their rest state,
    connections whose links changed (other DOF counts) fall back to rest."""
    rest = kinematics.rest_state(rig)
    if pose is None:
        return rest
    for cid, cstate in pose.connections.items():
        if cid not in rest.connections:
            continue
        target = rest.connections[cid]
        same = set(cstate.values) == set(target.values) and all(
            np.shape(cstate.values[k]) == np.shape(target.values[k]) for k in target.values)
        if same:
            rest.connections[cid] = kinematics.ConnectionState(
                base=np.array(cstate.base), values={k: np.array(v) for k, v in
                                                    cstate.values.items()})
    return rest


def scene_scale(puppet: Puppet) -> float:
    """The size gizmos are drawn at: the hull's bounding diagonal (or the rig's)."""
    if puppet.hull is not None and len(puppet.hull.vertices):
        lo, hi = puppet.hull.bounds
        return max(float(np.linalg.norm(hi - lo)), 1e-6)
    pts = [p for b in puppet.rig.bones.values() for p in (b.tail, b.end)]
    pts += [b.center for b in puppet.rig.boxes.values()]
    if len(pts) < 2:
        return 1.0
    pts_arr = np.asarray(pts)
    return max(float(np.linalg.norm(np.ptp(pts_arr, axis=0))), 1e-3)


def axis_gizmo_link(rig: Rig, selected_link: int | None, selected_element: int | None
                    ) -> int | None:
    """The link whose axes the axis gizmo shows: the selected link, else the link ending at
    the selected element (as Link Options picks the link it edits)."""
    if selected_link is not None and selected_link in rig.links:
        return selected_link
    if selected_element is not None:
        for link in rig.links.values():
            if link.child == selected_element:
                return link.id
    return None


def hand_lateral_axis(puppet: Puppet) -> np.ndarray:
    """The axis fingers bend about: from the little finger's tip to the index finger's (the
    hand's width direction), falling back to world X."""
    tips = np.asarray(puppet.hand.fingertips, dtype=np.float64)
    axis = tips[1] - tips[4] if len(tips) >= 5 else np.zeros(3)
    norm = float(np.linalg.norm(axis))
    return axis / norm if norm > 1e-9 else np.array([1.0, 0.0, 0.0])


def _transform(transforms: dict[int, np.ndarray], element_id: int) -> np.ndarray:
    return transforms.get(element_id, np.eye(4))


def _apply(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    return m[:3, :3] @ np.asarray(p, dtype=np.float64) + m[:3, 3]


def build_layout(puppet: Puppet, pose: kinematics.JointState | None = None,
                 selected_element: int | None = None, active_connection: int | None = None,
                 posed: bool = True, axis_link: int | None = None) -> SceneLayout:
    """Everything the viewports draw and pick, at the current pose (``posed`` False: the rest
    pose the rig is edited in); ``axis_link``: the link whose axis gizmo is shown."""
    rig = puppet.rig
    scale = scene_scale(puppet)
    state: kinematics.JointState | None = None
    transforms: dict[int, np.ndarray] = {}
    if posed and rig.connections:
        try:
            state = current_state(rig, pose)
            ids, mats = kinematics.element_transforms(rig, state)
            transforms = {int(e): m for e, m in zip(ids, mats, strict=True)}
        except (KeyError, ValueError, IndexError) as error:  # a half-built rig: draw at rest
            log.debug("pose unavailable, drawing the rest pose: %s", error)
            state, transforms = None, {}
    nodes = {}
    for bone in rig.bones.values():
        m = _transform(transforms, bone.id)
        nodes[bone.id] = (_apply(m, bone.tail), _apply(m, bone.end))
    boxes = {}
    for box in rig.boxes.values():
        m = _transform(transforms, box.id)
        boxes[box.id] = (_apply(m, box.center), m[:3, :3] @ quat_to_matrix(box.orientation),
                         np.asarray(box.half_extents, dtype=np.float64))
    active = set()
    if active_connection in rig.connections:
        try:
            active = set(rig.connection_elements(active_connection))
        except KeyError:
            active = set()
        if not rig.connections[active_connection].links:
            active = set()
    layout = SceneLayout(scale=scale, nodes=nodes, transforms=transforms, boxes=boxes,
                         active_elements=active, selected_element=selected_element,
                         effectors=[], handles=[], state=state, posed=posed)
    _add_node_grips(layout)
    _add_effectors(layout, rig)
    _add_influence_handles(layout, rig)
    _add_box_handles(layout)
    _add_link_handles(layout, rig, active_connection)
    _add_axis_handles(layout, rig, axis_link)
    _add_magnets(layout, puppet)
    rp = np.asarray(puppet.hand.rotation_point, dtype=np.float64)
    rp_unplaced = outside_hull(puppet, rp)
    # a rotation point never placed (a new mesh has it at the origin, often far from the
    # puppet) is drawn and grabbed at the hull's middle, where a drag puts it at depth
    layout.handles.append(Handle("rotation_point", (),
                                 puppet.hull.bounds.mean(axis=0) if rp_unplaced else rp,
                                 {"point": rp, "unplaced": rp_unplaced}))
    _add_fingertips(layout, puppet)
    return layout


def _add_node_grips(layout: SceneLayout) -> None:
    """Where nodes meet (a joint, or children snapped onto one node for a branch) each bone's
    grip moves a little way along its own bone, so the artist can choose which bone's node to
    drag or link; a lone node is grabbed where it is."""
    keys = [(b, w) for b in layout.nodes for w in (0, 1)]
    if not keys:
        return
    pts = np.array([layout.nodes[b][w] for b, w in keys])
    eps = JOINT_EPS * layout.scale
    d = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
    owner = np.array([b for b, _ in keys])
    for i, (bone_id, which) in enumerate(keys):
        p = pts[i]
        meets = (d[i] <= eps) & (owner != bone_id)
        if not meets.any():
            layout.node_grips[(bone_id, which)] = p
            continue
        other = layout.nodes[bone_id][1 - which]
        along = other - p
        length = float(np.linalg.norm(along))
        if length < 1e-12:
            layout.node_grips[(bone_id, which)] = p
            continue
        inset = min(GRIP_INSET * layout.scale, GRIP_INSET_MAX * length)
        layout.node_grips[(bone_id, which)] = p + inset * along / length


def _add_box_handles(layout: SceneLayout) -> None:
    """The selected box's gizmo in the rest pose it is edited in: a handle on each of its six
    faces (drag to move that face, the opposite one stays) and one turn handle per axis
    (drag it around the axis to turn the box)."""
    box_id = layout.selected_element
    if layout.posed or box_id not in layout.boxes:
        return
    centre, rot, half = layout.boxes[box_id]
    for k in range(6):
        axis, sign = divmod(k, 2)
        direction = (1.0 if sign else -1.0) * rot[:, axis]
        layout.handles.append(Handle("box_face", (box_id, k), centre + half[axis] * direction,
                                     {"center": centre, "direction": direction, "axis": axis,
                                      "half": float(half[axis])}))
    reach = BOX_TURN_REACH * float(np.max(half))
    for axis in range(3):
        j, k = (axis + 1) % 3, (axis + 2) % 3
        reference = (rot[:, j] + rot[:, k]) / math.sqrt(2.0)
        layout.handles.append(Handle("box_turn", (box_id, axis), centre + reach * reference,
                                     {"center": centre, "axis": rot[:, axis].copy(),
                                      "reference": reference, "radius": reach,
                                      "rotation": rot.copy()}))


def outside_hull(puppet: Puppet, point) -> bool:
    """Whether ``point`` lies outside the hull's bounding box (so it was never placed)."""
    hull = puppet.hull
    if hull is None or not len(hull.vertices):
        return False
    lo, hi = hull.bounds
    p = np.asarray(point, dtype=np.float64)
    return bool(np.any(p < lo) or np.any(p > hi))


def hand_unplaced(puppet: Puppet, index: int) -> bool:
    """Whether fingertip ``index`` was never placed: it still sits on the rotation point or on
    another fingertip (a new puppet has all six at the origin), or outside the hull."""
    hand = puppet.hand
    tips = np.asarray(hand.fingertips, dtype=np.float64)
    eps = 1e-9 + 1e-6 * scene_scale(puppet)
    if np.linalg.norm(tips[index] - hand.rotation_point) <= eps or \
            outside_hull(puppet, tips[index]):
        return True
    return any(np.linalg.norm(tips[index] - tips[i]) <= eps
               for i in range(len(tips)) if i != index)


def _add_fingertips(layout: SceneLayout, puppet: Puppet) -> None:
    """A handle per fingertip F01..F05 (THESIS §6.2.2). Tips not placed yet would all lie on
    the rotation point: their handles fan out above it (thumb to pinky, left to right) so
    each can be grabbed and dragged to where that finger's tip belongs."""
    tips = np.asarray(puppet.hand.fingertips, dtype=np.float64)
    rp = layout.handles_of("rotation_point")[0].position  # (its grip, if not placed)
    for i, tip in enumerate(tips):
        grip = tip
        unplaced = hand_unplaced(puppet, i)
        if unplaced:
            angle = math.radians(150.0 - 30.0 * i)
            grip = rp + HAND_FAN * layout.scale * np.array([math.cos(angle), math.sin(angle),
                                                            0.0])
        layout.handles.append(Handle("fingertip", (i,), grip,
                                     {"tip": tip.copy(), "unplaced": unplaced}))


def _add_effectors(layout: SceneLayout, rig: Rig) -> None:
    seen: set[int] = set()
    for cid in sorted(rig.connections):
        conn = rig.connections[cid]
        if not conn.links:
            continue
        try:
            ends = rig.connection_ends(cid)[1:]
        except KeyError:
            continue
        marked = [rig.links[i].child for i in conn.links if i in rig.links
                  and rig.links[i].end_effector]
        for eid in [*ends, *marked]:
            if eid in seen or eid not in layout.nodes:
                continue
            seen.add(eid)
            tail, end = layout.nodes[eid]
            axis = end - tail
            layout.effectors.append(Effector(eid, cid, end, axis,
                                             active=eid == layout.selected_element))
            if layout.posed and eid == layout.selected_element and np.linalg.norm(axis) > 0:
                # the orientation handle: drag it to turn the end, the node held (THESIS
                # eqs. 5.6, 5.18-5.20)
                length = min(0.08 * layout.scale, float(np.linalg.norm(axis)))
                direction = axis / np.linalg.norm(axis)
                layout.handles.append(Handle("effector_turn", (eid,), end + length * direction,
                                             {"node": end, "direction": direction,
                                              "length": length}))


def _add_influence_handles(layout: SceneLayout, rig: Rig) -> None:
    """The six handles (two per axis) of the selected bone's influence region (THESIS §3)."""
    bone = rig.bones.get(layout.selected_element) if layout.selected_element is not None \
        else None
    if bone is None:
        return
    tail, end = layout.nodes[bone.id]
    frame = influence_frame(layout, bone.id, rig)
    mid = (tail + end) / 2.0
    for k, (axis, sign) in enumerate(INFLUENCE_AXES):
        direction = sign * frame[:, axis]
        pos = mid + float(bone.influence.radii[axis]) * direction
        layout.handles.append(Handle("influence", (bone.id, k), pos,
                                     {"center": mid, "direction": direction, "axis": axis}))


def influence_frame(layout: SceneLayout, bone_id: int, rig: Rig) -> np.ndarray:
    bone = rig.bones[bone_id]
    m = _transform(layout.transforms, bone_id)
    return m[:3, :3] @ bone.frame()


def link_geometry(layout: SceneLayout, rig: Rig, link_id: int
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """(posed pivot, posed link frame — the frame its rotation axes, ranges and cone are
    measured in —, child's rest direction posed with the parent, fan radius) of a link."""
    link = rig.links[link_id]
    m = _transform(layout.transforms, link.parent)
    pivot = _apply(m, link.pivot)
    frame = m[:3, :3] @ link_frame(rig, link)
    direction = np.array([0.0, 0.0, 1.0])
    length = 0.1 * layout.scale
    if link.child in rig.bones:
        child = rig.bones[link.child]
        d = child.end - child.tail
        if np.linalg.norm(d) > 1e-12:
            length = float(np.linalg.norm(d))
            direction = m[:3, :3] @ (d / length)
    radius = min(0.6 * length, 0.12 * layout.scale)
    return pivot, frame, direction, radius


def fan_reference(direction: np.ndarray, axis: np.ndarray, frame: np.ndarray) -> np.ndarray:
    """The zero angle of a plane's fan: the child's direction flattened into the plane."""
    ref = direction - (direction @ axis) * axis
    if np.linalg.norm(ref) < 1e-6:  # the child lies along the axis: any in-plane direction
        for col in range(3):
            c = frame[:, col]
            ref = c - (c @ axis) * axis
            if np.linalg.norm(ref) > 1e-6:
                break
    return ref / np.linalg.norm(ref)


def _add_link_handles(layout: SceneLayout, rig: Rig, active_connection: int | None) -> None:
    """Pivots of every link; range-fan and cone handles of the active connection's links."""
    shown = set()
    if active_connection in rig.connections:
        shown = {i for i in rig.connections[active_connection].links if i in rig.links}
    for link_id in sorted(rig.links):
        link = rig.links[link_id]
        if not (rig.has_element(link.parent) and rig.has_element(link.child)):
            continue
        pivot, frame, direction, radius = link_geometry(layout, rig, link_id)
        layout.handles.append(Handle("pivot", (link_id,), pivot))
        if link_id not in shown:
            continue
        if link.cone_axis is not None:
            axis = frame @ np.asarray(link.cone_axis, dtype=np.float64)
            axis /= max(np.linalg.norm(axis), 1e-12)
            half = float(link.cone_half_angle)
            layout.handles.append(Handle("cone_axis", (link_id,), pivot + radius * axis,
                                         {"pivot": pivot, "frame": frame, "radius": radius}))
            perp = fan_reference(frame[:, 0], axis, frame)
            rim_dir = math.cos(half) * axis + math.sin(half) * perp
            layout.handles.append(Handle("cone_rim", (link_id,), pivot + radius * rim_dir,
                                         {"pivot": pivot, "axis": axis, "radius": radius}))
            continue
        for plane in PLANES:
            axis = frame[:, AXIS_OF_PLANE[plane]]
            ref = fan_reference(direction, axis, frame)
            lo, hi = link.ranges[plane]
            for side, angle in ((0, lo), (1, hi)):
                pos = pivot + radius * _rotate(ref, axis, angle)
                layout.handles.append(Handle("range", (link_id, plane, side), pos,
                                             {"pivot": pivot, "axis": axis, "reference": ref,
                                              "radius": radius}))


def _add_axis_handles(layout: SceneLayout, rig: Rig, link_id: int | None) -> None:
    """The axis gizmo of one link: a handle at the tip of each axis of its own frame (drag
    one to aim that axis; the frame turns with it)."""
    if link_id is None or link_id not in rig.links:
        return
    link = rig.links[link_id]
    if not (rig.has_element(link.parent) and rig.has_element(link.child)):
        return
    pivot, frame, _, radius = link_geometry(layout, rig, link_id)
    rest = link_frame(rig, link)
    for i in range(3):
        layout.handles.append(Handle("link_axis", (link_id, i), pivot + AXIS_REACH * radius
                                     * frame[:, i], {"pivot": pivot, "frame": frame,
                                                     "rest_frame": rest, "axis": i,
                                                     "free": bool(link.axes[i])}))


def _rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return v * c + np.cross(axis, v) * s + axis * (axis @ v) * (1.0 - c)


def magnet_geometry(puppet: Puppet, layout: SceneLayout, element_id: int
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(rotation point, bend axis, element centre at rest) of a hand-driven element."""
    centre = layout.element_center(element_id)
    if centre is None:
        return None
    return (np.asarray(puppet.hand.rotation_point, dtype=np.float64), hand_lateral_axis(puppet),
            centre)


def _add_magnets(layout: SceneLayout, puppet: Puppet) -> None:
    """The two stoppers of every element with a magnet (fig. 6.12): the element's centre
    turned about the rotation point to its lower and upper bound."""
    rig = puppet.rig
    for element in [*rig.bones.values(), *rig.boxes.values()]:
        if element.magnet is None:
            continue
        geometry = magnet_geometry(puppet, layout, element.id)
        if geometry is None:
            continue
        rp, axis, centre = geometry
        for which, angle in ((0, element.magnet.lower), (1, element.magnet.upper)):
            pos = rp + _rotate(centre - rp, axis, angle)
            layout.handles.append(Handle("magnet", (element.id, which), pos,
                                         {"center": rp, "axis": axis, "rest": centre}))
