"""The editing gestures of THESIS §8, as the thesis's users work: draw a bone or a box, Shift +
click two nodes to link them, drag the six influence handles, the Link Range fans and cones,
the magnets and the rotation point, drag an effector for live CCD (kinematic mode) or a joint
for Rotate Link (animation mode), click to select, Delete, Esc.

Every gesture previews live by setting values directly (and asking the views to repaint) and
leaves exactly one undo step on release: a ``Change(target, name, before, after)`` or a
``CompoundEdit``. No Qt widgets here (only ``QCoreApplication.translate`` for the status
hints): the viewport
hands in rays and pixel positions."""

from __future__ import annotations

import copy
import logging
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from PySide6.QtCore import QCoreApplication

from app.model.edits import AddItem, Change, CompoundEdit, Edit, RemoveItem
from app.model.events import Topic
from app.model.rig import (
    Bone,
    Box,
    Connection,
    Link,
    Superquadric,
    aimed_axis_orientation,
    shortest_turn,
)
from app.solver import kinematics
from app.solver.chain import AXIS_PLANES
from app.widgets.scene import picking
from app.widgets.scene.layout import SceneLayout, current_state
from app.widgets.scene.picking import Hit, Ray
from app.widgets.scene.render_items import (
    ALL_CHANGES,
    HAND,
    INFLUENCE,
    MAGNETS,
    PENDING,
    PREVIEW,
    RANGES,
    angle_in_plane,
)
from app.widgets.session import EditMode, StructureMode

if TYPE_CHECKING:
    from app.widgets.session import StudioSession

log = logging.getLogger(__name__)

ROTATE_LINK_RADIANS_PER_PIXEL = 0.01
MIN_DRAG_PIXELS = 3.0
# handles a plain click passes through to the bone or box underneath
CLICK_THROUGH_KINDS = frozenset({"influence", "range", "cone_axis", "cone_rim", "magnet",
                                 "rotation_point", "link_axis"})
# what one drag step changes (the views rebuild only the items that depend on it); the
# effector and Rotate Link set the session's pose, which announces itself as a pose change
MOVE_CHANGES: dict[str, frozenset[str]] = {
    "new_bone": frozenset({PREVIEW}),
    "new_box": frozenset({PREVIEW}),
    "influence": frozenset({INFLUENCE}),
    "range": frozenset({RANGES}),
    "cone_axis": frozenset({RANGES}),
    "cone_rim": frozenset({RANGES}),
    "link_axis": frozenset({RANGES}),
    "magnet": frozenset({MAGNETS}),
    "rotation_point": frozenset({HAND}),
    "effector": frozenset(),
    "effector_turn": frozenset(),
    "rotate_link": frozenset(),
}


@dataclass
class ViewInfo:
    """What a gesture needs of the view it happens in."""

    forward: np.ndarray  # the camera's viewing direction (unit)
    orthographic: bool


@dataclass
class Drag:
    """A gesture in progress: ``kind`` plus whatever it needs to preview, commit or cancel."""

    kind: str
    hit: Hit | None
    start_pixel: tuple[float, float]
    view: ViewInfo
    data: dict[str, Any] = field(default_factory=dict)
    moved: bool = False


def default_influence(length: float) -> Superquadric:
    """A region that covers the bone's extent and a little across it, so a fresh bone binds
    something without reaching past its ends (the THESIS §3 warning)."""
    half = max(length / 2.0, 1e-6)
    return Superquadric(radii=np.array([0.45 * half, 0.45 * half, 1.05 * half]))


class EditorTools:
    """The gesture state machine of one session, shared by all its viewports (a tool armed
    with "New" in a dock works in whichever view the user draws in)."""

    def __init__(self, session: StudioSession, hub) -> None:
        self.session = session
        self.hub = hub  # SceneHub: layout, hull, preview state, repaint requests
        self.armed: str | None = None  # "bone" | "box" | "rotation_point"
        self.sticky = False
        self.drag: Drag | None = None
        self.pending_node: tuple[int, int] | None = None  # first Shift-clicked node
        self.message = ""  # the last thing worth telling the user (status bar)

    # --- arming tools (the docks' buttons) ---------------------------------------------------
    def start_new_bone(self, sticky: bool = False) -> None:
        """The next press-drag-release in a view draws a bone (THESIS §8 "New")."""
        self._arm("bone", sticky)

    def start_new_box(self, sticky: bool = False) -> None:
        self._arm("box", sticky)

    def start_place_rotation_point(self) -> None:
        """The next click places the hand model's rotation point inside the hull."""
        self._arm("rotation_point", False)

    def disarm(self) -> None:
        self.armed = None
        self.hub.request_repaint({PREVIEW})

    def _arm(self, tool: str, sticky: bool) -> None:
        self.cancel()
        self.armed, self.sticky = tool, sticky
        self.hub.request_repaint()

    # --- helpers ------------------------------------------------------------------------------
    @property
    def puppet(self):
        return self.session.puppet

    @property
    def rig(self):
        return self.session.puppet.rig

    def _layout(self) -> SceneLayout:
        return self.hub.layout()

    def _depth_point(self, ray: Ray, layout: SceneLayout) -> np.ndarray:
        """Where a new thing goes under the cursor: halfway through the hull along the ray, or
        on the plane through the hull's (rig's) middle facing the view."""
        hull = self.hub.hull_vertices()
        faces = self.puppet.hull.faces if self.puppet.hull is not None else None
        if hull is not None and faces is not None:
            t = picking.hull_depth(ray, hull, faces)
            if t is not None:
                return ray.at(t)
        centre = self.hub.scene_center()
        t = picking.plane_t(ray, centre, ray.direction)
        return ray.at(t if t is not None else 0.0)

    @staticmethod
    def _on_plane(ray: Ray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
        t = picking.plane_t(ray, point, normal)
        return ray.at(t) if t is not None else np.asarray(point, dtype=np.float64)

    # --- the mouse ---------------------------------------------------------------------------
    def press(self, ray: Ray, pixel: tuple[float, float], view: ViewInfo,
              shift: bool = False) -> bool:
        """A left press; True when a gesture took it (the view must not orbit / pan)."""
        if self.drag is not None:
            return True
        layout = self._layout()
        mode = self.session.mode
        if self.armed is not None:
            return self._press_armed(ray, pixel, view, layout)
        if shift and mode is EditMode.EDIT:
            radius = 0.013 * layout.scale
            hit = None
            if self.pending_node is not None:
                hit = picking.pick(layout, ray, kinds={"node"}, node_radius=radius,
                                   exclude={self.pending_node[0]})
            if hit is None:
                hit = picking.pick(layout, ray, kinds={"node"}, node_radius=radius)
            if hit is not None:
                self._shift_click(hit)
                return True
            return False
        hit = None
        if mode is EditMode.ANIMATION and self.session.layers.get("bones", True):
            # Rotate Link grabs joints, which sit on bone nodes: joints first
            hit = picking.pick(layout, ray, kinds={"pivot"}, node_radius=0.017 * layout.scale)
        if hit is None:
            hit = self._pick_for_mode(layout, ray, mode)
        if hit is None:
            return False
        return self._start_drag(hit, ray, pixel, view, layout)

    def _pick_for_mode(self, layout: SceneLayout, ray: Ray, mode: EditMode) -> Hit | None:
        layers = self.session.layers
        kinds = {"node", "bone", "box", "pivot"}
        if mode is EditMode.KINEMATIC and layers.get("bones", True):
            kinds |= {"effector", "effector_turn"}
        if mode is EditMode.EDIT:
            if layers.get("influence", True):
                kinds.add("influence")
            if layers.get("ranges", True):
                kinds |= {"range", "cone_axis", "cone_rim", "link_axis"}
            if layers.get("magnets", True):
                kinds.add("magnet")
            if layers.get("hand", True):
                kinds.add("rotation_point")
        if not layers.get("bones", True):
            kinds -= {"node", "bone", "pivot"}
        if not layers.get("boxes", True):
            kinds.discard("box")
        return picking.pick(layout, ray, kinds=kinds, node_radius=0.013 * layout.scale)

    def _press_armed(self, ray: Ray, pixel, view: ViewInfo, layout: SceneLayout) -> bool:
        tool = self.armed
        if tool == "bone":
            snap = picking.pick(layout, ray, kinds={"node"}, node_radius=0.013 * layout.scale)
            tail = np.array(snap.point) if snap is not None else self._depth_point(ray, layout)
            self.drag = Drag("new_bone", snap, pixel, view, {"tail": tail, "end": tail.copy()})
            self.hub.preview_bone = (tail, tail.copy())
        elif tool == "box":
            corner = self._depth_point(ray, layout)
            hull = self.hub.hull_vertices()
            depth = None
            if hull is not None and self.puppet.hull is not None:
                ts = picking.ray_triangles(ray, hull, self.puppet.hull.faces)
                if ts.size >= 2:
                    depth = 0.5 * float(ts[-1] - ts[0]) * 0.8
            self.drag = Drag("new_box", None, pixel, view, {"corner": corner, "depth": depth})
            self.hub.preview_box = (corner, np.zeros(3))
        elif tool == "rotation_point":
            hand = self.puppet.hand
            before = np.array(hand.rotation_point)
            hand.rotation_point = self._depth_point(ray, layout)
            self.drag = Drag("rotation_point", None, pixel, view,
                             {"before": before, "point": np.array(hand.rotation_point)})
        else:
            return False
        self.hub.request_repaint({HAND} if tool == "rotation_point" else {PREVIEW})
        return True

    def _start_drag(self, hit: Hit, ray: Ray, pixel, view: ViewInfo,
                    layout: SceneLayout) -> bool:
        rig = self.rig
        kind = hit.kind
        drag = Drag(kind, hit, pixel, view)
        if kind in ("node", "bone", "box"):
            self.session.select_element(hit.key[0])
            drag.kind = "select"
        elif kind == "pivot":
            self.session.select_link(hit.key[0])
            if self.session.mode is EditMode.ANIMATION:
                drag.kind = "rotate_link"
                drag.data["before"] = self.session.pose
                drag.data["state"] = current_state(rig, self.session.pose)
            else:
                drag.kind = "select"
        elif kind in ("effector", "effector_turn"):
            eid = hit.key[0]
            self.session.select_element(eid)
            self._start_effector_drag(drag, eid, np.array(hit.point))
        elif kind == "influence":
            bone = rig.bones[hit.key[0]]
            drag.data.update(target=bone.influence, name="radii",
                             before=np.array(bone.influence.radii))
        elif kind == "range":
            link = rig.links[hit.key[0]]
            drag.data.update(target=link, name="ranges", before=dict(link.ranges))
        elif kind == "cone_axis":
            link = rig.links[hit.key[0]]
            drag.data.update(target=link, name="cone_axis", before=np.array(link.cone_axis))
        elif kind == "cone_rim":
            link = rig.links[hit.key[0]]
            drag.data.update(target=link, name="cone_half_angle", before=link.cone_half_angle)
        elif kind == "link_axis":
            link = rig.links[hit.key[0]]
            drag.data.update(target=link, name="axis_orientation",
                             before=np.array(link.axis_orientation))
        elif kind == "magnet":
            element = rig.element(hit.key[0])
            name = "lower" if hit.key[1] == 0 else "upper"
            drag.data.update(target=element.magnet, name=name,
                             before=getattr(element.magnet, name))
        elif kind == "rotation_point":
            drag.data.update(before=np.array(self.puppet.hand.rotation_point),
                             point=np.array(self.puppet.hand.rotation_point))
        else:
            return False
        drag.data["handle"] = next((h for h in layout.handles
                                    if h.kind == kind and h.key == hit.key), None)
        self.drag = drag
        return True

    def move(self, ray: Ray, pixel: tuple[float, float]) -> bool:
        drag = self.drag
        if drag is None:
            return False
        dx, dy = pixel[0] - drag.start_pixel[0], pixel[1] - drag.start_pixel[1]
        if math.hypot(dx, dy) >= MIN_DRAG_PIXELS:
            drag.moved = True
        handler = getattr(self, f"_move_{drag.kind}", None)
        if handler is not None and drag.moved:
            handler(drag, ray, (dx, dy))
            self.hub.request_repaint(MOVE_CHANGES.get(drag.kind, ALL_CHANGES))
        return True

    def release(self, ray: Ray, pixel: tuple[float, float]) -> bool:
        drag = self.drag
        if drag is None:
            return False
        self.move(ray, pixel)
        self.drag = None
        if not drag.moved and drag.hit is not None and drag.kind in CLICK_THROUGH_KINDS:
            self._select_under(ray)
        handler = getattr(self, f"_commit_{drag.kind}", None)
        try:
            if handler is not None:
                handler(drag)
        finally:
            self.hub.preview_bone = None
            self.hub.preview_box = None
            if drag.kind in ("new_bone", "new_box", "rotation_point") and not self.sticky:
                self.armed = None
            self.hub.request_repaint()
        return True

    def _select_under(self, ray: Ray) -> None:
        """A click (no drag) on a gizmo handle selects the bone or box under it: handles sit
        on the rig (a full range fan's edges lie on the parent bone's middle) and would
        otherwise make the part under them unselectable."""
        kinds = {"node", "bone", "box"} if self.session.layers.get("bones", True) else {"box"}
        if not self.session.layers.get("boxes", True):
            kinds.discard("box")
        hit = picking.pick(self._layout(), ray, kinds=kinds,
                           node_radius=0.013 * self._layout().scale)
        if hit is not None:
            self.session.select_element(hit.key[0])

    def cancel(self) -> bool:
        """Esc: the drag ends and everything it previewed goes back."""
        drag, self.drag = self.drag, None
        self.pending_node = None
        self.hub.preview_bone = None
        self.hub.preview_box = None
        if drag is None:
            if self.armed is not None:
                self.armed = None
                self.hub.request_repaint()
                return True
            self.hub.request_repaint()
            return False
        if "target" in drag.data:
            setattr(drag.data["target"], drag.data["name"], copy.deepcopy(drag.data["before"]))
        elif drag.kind == "rotation_point":
            self.puppet.hand.rotation_point = drag.data["before"]
        elif drag.kind in ("effector", "effector_turn", "rotate_link"):
            self.session.pose = drag.data["before"]
        self.hub.request_repaint()  # whatever the drag previewed goes back
        return True

    def click_empty(self) -> None:
        """A click on nothing clears the selection."""
        self.pending_node = None
        self.session.select_element(None)
        self.session.select_link(None)

    # --- per-gesture previews ----------------------------------------------------------------
    def _move_new_bone(self, drag: Drag, ray: Ray, delta) -> None:
        end = self._on_plane(ray, drag.data["tail"], drag.view.forward)
        drag.data["end"] = end
        self.hub.preview_bone = (drag.data["tail"], end)

    def _move_new_box(self, drag: Drag, ray: Ray, delta) -> None:
        corner = drag.data["corner"]
        other = self._on_plane(ray, corner, drag.view.forward)
        half = np.abs(other - corner) / 2.0
        axis = int(np.argmax(np.abs(drag.view.forward)))
        in_plane = [half[i] for i in range(3) if i != axis]
        depth = drag.data["depth"] or max(min(in_plane), 1e-3)
        half[axis] = depth
        drag.data["center"], drag.data["half"] = (corner + other) / 2.0, half
        self.hub.preview_box = (drag.data["center"], half)

    def _move_influence(self, drag: Drag, ray: Ray, delta) -> None:
        handle = drag.data["handle"]
        s = picking.closest_on_line(ray, handle.data["center"], handle.data["direction"])
        radii = np.array(drag.data["target"].radii, dtype=np.float64)
        radii[handle.data["axis"]] = max(s, 1e-3 * self._layout().scale)
        drag.data["target"].radii = radii
        drag.data["after"] = radii

    def _move_range(self, drag: Drag, ray: Ray, delta) -> None:
        handle = drag.data["handle"]
        pivot, axis = handle.data["pivot"], handle.data["axis"]
        point = self._on_plane(ray, pivot, axis)
        angle = angle_in_plane(point, pivot, axis, handle.data["reference"])
        _, plane, side = drag.hit.key
        lo, hi = drag.data["before"][plane]
        if side == 0:
            lo = min(angle, hi)
        else:
            hi = max(angle, lo)
        ranges = dict(drag.data["target"].ranges)
        ranges[plane] = (float(lo), float(hi))
        drag.data["target"].ranges = ranges
        drag.data["after"] = ranges

    def _move_cone_axis(self, drag: Drag, ray: Ray, delta) -> None:
        handle = drag.data["handle"]
        pivot, frame = handle.data["pivot"], handle.data["frame"]
        point = self._on_plane(ray, handle.position, drag.view.forward)
        direction = point - pivot
        if np.linalg.norm(direction) < 1e-9:
            return
        local = frame.T @ (direction / np.linalg.norm(direction))
        drag.data["target"].cone_axis = local
        drag.data["after"] = local

    def _move_cone_rim(self, drag: Drag, ray: Ray, delta) -> None:
        handle = drag.data["handle"]
        pivot, axis = handle.data["pivot"], handle.data["axis"]
        point = self._on_plane(ray, handle.position, drag.view.forward)
        v = point - pivot
        if np.linalg.norm(v) < 1e-9:
            return
        angle = math.acos(float(np.clip(v @ axis / np.linalg.norm(v), -1.0, 1.0)))
        angle = min(max(angle, math.radians(1.0)), math.pi)
        drag.data["target"].cone_half_angle = angle
        drag.data["after"] = angle

    def _move_magnet(self, drag: Drag, ray: Ray, delta) -> None:
        handle = drag.data["handle"]
        centre, axis, rest = handle.data["center"], handle.data["axis"], handle.data["rest"]
        reference = rest - centre
        reference = reference - (reference @ axis) * axis
        if np.linalg.norm(reference) < 1e-9:
            return
        reference /= np.linalg.norm(reference)
        point = self._on_plane(ray, centre, axis)
        angle = angle_in_plane(point, centre, axis, reference)
        magnet = drag.data["target"]
        if drag.data["name"] == "lower":
            angle = min(angle, magnet.upper)
        else:
            angle = max(angle, magnet.lower)
        setattr(magnet, drag.data["name"], float(angle))
        drag.data["after"] = float(angle)

    def _move_rotation_point(self, drag: Drag, ray: Ray, delta) -> None:
        point = self._on_plane(ray, drag.data["point"], drag.view.forward)
        self.puppet.hand.rotation_point = point
        drag.data["point"] = point

    def _start_effector_drag(self, drag: Drag, eid: int, grabbed: np.ndarray) -> None:
        """What a drag of an effector (or of its turn handle) keeps: the pose to undo to, one
        Kinematics for the whole gesture (each move then continues from the last preview
        pose with the solver's caches and live restarts), the element's node and
        orientation when grabbed (a link flagged Keep direction holds that orientation)."""
        rig = self.rig
        state = current_state(rig, self.session.pose)
        kin = kinematics.Kinematics(rig)
        ids, T = kin.element_transforms(state)
        row = int(np.flatnonzero(ids == eid)[0]) if eid in ids else None
        turned = T[row, :3, :3].copy() if row is not None else np.eye(3)
        node = kin.element_positions(state).get(eid, (grabbed, grabbed))[1]
        keep = any(link.keep_direction and link.child == eid for link in rig.links.values())
        drag.data.update(before=self.session.pose, state=state, kin=kin, plane=grabbed,
                         node=np.array(node), turned=turned, keep=keep)

    def _solve_drag(self, drag: Drag, goal: kinematics.Goal) -> None:
        try:
            state, _ = drag.data["kin"].solve(drag.data["state"], [goal])
        except (KeyError, ValueError, IndexError) as error:
            self.message = QCoreApplication.translate(
                "EditorTools", "The chain cannot follow: {0}").format(str(error))
            log.warning("live CCD failed: %s", error)
            return
        drag.data["state"] = state
        self.session.pose = state

    def _move_effector(self, drag: Drag, ray: Ray, delta) -> None:
        """Live CCD: the goal is the cursor on the plane through the grabbed effector facing
        the view; the chain is solved from the last preview pose so it follows smoothly. With
        Keep direction the end keeps the orientation it had when grabbed."""
        goal = self._on_plane(ray, drag.data["plane"], drag.view.forward)
        turned = drag.data["turned"] if drag.data["keep"] else None
        self._solve_drag(drag, kinematics.Goal(drag.hit.key[0], goal, orientation=turned))

    def _move_effector_turn(self, drag: Drag, ray: Ray, delta) -> None:
        """The effector's orientation handle: the end turns to point at the cursor (on the
        plane through the handle facing the view) while its node stays where it was — an
        orientation goal with the position (eqs. 5.6, 5.18-5.20)."""
        handle = drag.data["handle"]
        node = drag.data["node"]
        point = self._on_plane(ray, handle.position, drag.view.forward)
        direction = point - node
        if np.linalg.norm(direction) < 1e-9:
            return
        turn = shortest_turn(handle.data["direction"], direction / np.linalg.norm(direction))
        self._solve_drag(drag, kinematics.Goal(drag.hit.key[0], node,
                                               orientation=turn @ drag.data["turned"]))

    def _move_link_axis(self, drag: Drag, ray: Ray, delta) -> None:
        """The axis gizmo: the grabbed axis of the link's frame points at the cursor (on the
        plane through the handle facing the view); the other two turn with it."""
        handle = drag.data["handle"]
        point = self._on_plane(ray, handle.position, drag.view.forward)
        direction = point - handle.data["pivot"]
        if np.linalg.norm(direction) < 1e-9:
            return
        # the view may be posed: the same direction in the rest frame the link is stored in
        rest = handle.data["rest_frame"] @ (handle.data["frame"].T @ direction)
        link = drag.data["target"]
        link.axis_orientation = aimed_axis_orientation(self.rig, link, handle.data["axis"],
                                                       rest)
        drag.data["after"] = np.array(link.axis_orientation)

    def _move_rotate_link(self, drag: Drag, ray: Ray, delta) -> None:
        """Rotate Link (FK): horizontal mouse motion turns the link's first free axis, vertical
        its second, each clamped to its range."""
        link = self.rig.links[drag.hit.key[0]]
        cid = next((c for c, conn in self.rig.connections.items() if link.id in conn.links),
                   None)
        base_state = current_state(self.rig, drag.data["before"])
        if cid is None or link.id not in base_state.connections[cid].values:
            return
        values = np.array(base_state.connections[cid].values[link.id], dtype=np.float64)
        free = [i for i in range(3) if link.axes[i] and
                link.ranges[AXIS_PLANES[i]][1] > link.ranges[AXIS_PLANES[i]][0]]
        for slot, amount in enumerate((delta[0], -delta[1])):
            if slot >= len(values) or slot >= len(free):
                break
            lo, hi = link.ranges[AXIS_PLANES[free[slot]]]
            values[slot] = float(np.clip(values[slot] + amount * ROTATE_LINK_RADIANS_PER_PIXEL,
                                         lo, hi))
        base_state.connections[cid].values[link.id] = values
        drag.data["state"] = base_state
        self.session.pose = base_state

    # --- commits: one undo step each ---------------------------------------------------------
    def _commit_new_bone(self, drag: Drag) -> None:
        tail, end = drag.data["tail"], drag.data["end"]
        length = float(np.linalg.norm(end - tail))
        if not drag.moved or length < 1e-3 * self._layout().scale:
            self.message = QCoreApplication.translate(
                "EditorTools", "Drag from the tail to the end to draw a bone")
            return
        bone = Bone(id=self.rig.next_element_id(), tail=np.array(tail), end=np.array(end),
                    name=f"bone {self.rig.next_element_id()}",
                    influence=default_influence(length))
        self.session.push(AddItem("bones", bone, text="New bone"))
        self.session.select_element(bone.id)

    def _commit_new_box(self, drag: Drag) -> None:
        if not drag.moved or "center" not in drag.data:
            return
        half = drag.data["half"]
        if float(np.min(half)) <= 1e-4 * self._layout().scale:
            self.message = QCoreApplication.translate(
                "EditorTools", "Drag across the part to span a box")
            return
        box = Box(id=self.rig.next_element_id(), center=np.array(drag.data["center"]),
                  half_extents=np.array(half), name=f"box {self.rig.next_element_id()}")
        self.session.push(AddItem("boxes", box, text="New box"))
        self.session.select_element(box.id)

    def _commit_change(self, drag: Drag, text: str) -> None:
        if "after" not in drag.data:
            return
        self.session.push(Change(drag.data["target"], drag.data["name"], drag.data["before"],
                                 drag.data["after"], text=text))

    def _commit_influence(self, drag: Drag) -> None:
        self._commit_change(drag, "Resize influence region")

    def _commit_range(self, drag: Drag) -> None:
        self._commit_change(drag, "Change link range")

    def _commit_cone_axis(self, drag: Drag) -> None:
        self._commit_change(drag, "Orient link cone")

    def _commit_cone_rim(self, drag: Drag) -> None:
        self._commit_change(drag, "Open link cone")

    def _commit_magnet(self, drag: Drag) -> None:
        self._commit_change(drag, "Move magnet")

    def _commit_rotation_point(self, drag: Drag) -> None:
        before, after = drag.data["before"], np.array(self.puppet.hand.rotation_point)
        if np.array_equal(before, after):
            return
        self.session.push(Change(self.puppet.hand, "rotation_point", before, after,
                                 topic=Topic.HAND, text="Place rotation point"))

    def _commit_pose(self, drag: Drag, text: str) -> None:
        if not drag.moved:
            return
        self.session.push(Change(self.session, "pose", drag.data["before"],
                                 self.session.pose, topic=Topic.POSE, text=text))

    def _commit_effector(self, drag: Drag) -> None:
        self._commit_pose(drag, "Move effector")

    def _commit_effector_turn(self, drag: Drag) -> None:
        self._commit_pose(drag, "Turn effector")

    def _commit_link_axis(self, drag: Drag) -> None:
        self._commit_change(drag, "Turn link axes")

    def _commit_rotate_link(self, drag: Drag) -> None:
        self._commit_pose(drag, "Rotate link")

    # --- Shift + click: link two bones --------------------------------------------------------
    def _shift_click(self, hit: Hit) -> None:
        bone_id, which = hit.key
        first = self.pending_node
        if first is None or first[0] == bone_id:
            self.pending_node = (bone_id, which)
            self.message = QCoreApplication.translate(
                "EditorTools", "Shift+click a node of the second bone to link them")
            self.hub.request_repaint({PENDING})
            return
        self.pending_node = None
        edit = self.link_edit(first, (bone_id, which))
        if edit is None:
            self.hub.request_repaint({PENDING})
            return
        self.session.push(edit)
        cid = next((c for c, conn in self.rig.connections.items()
                    if edit.extra_link_id in conn.links), None)  # type: ignore[attr-defined]
        if cid is not None:
            self.session.set_active_connection(cid)
        self.hub.request_repaint()

    def link_edit(self, first: tuple[int, int], second: tuple[int, int]) -> Edit | None:
        """The one undo step that links bone ``first[0]`` (parent) to ``second[0]`` (child) at
        the first bone's clicked node: the child's node snaps onto it, the link joins the
        active connection when the parent is in it (else the parent's connection, else a new
        connection rooted at the parent)."""
        rig = self.rig
        parent, child = first[0], second[0]
        if parent not in rig.bones or child not in rig.bones:
            return None
        pivot = np.array(rig.bones[parent].tail if first[1] == 0 else rig.bones[parent].end)
        cid = self._connection_for(parent)
        if cid is not None and child in rig.connection_elements(cid):
            self.message = QCoreApplication.translate(
                "EditorTools", "These bones are already in the same chain")
            return None
        link = Link(id=rig.next_link_id(), parent=parent, child=child, pivot=pivot)
        edits: list[Edit] = []
        child_bone = rig.bones[child]
        node = "tail" if second[1] == 0 else "end"
        if not np.array_equal(getattr(child_bone, node), pivot):
            edits.append(Change(child_bone, node, np.array(getattr(child_bone, node)),
                                pivot.copy()))
        edits.append(AddItem("links", link))
        if cid is None:
            conn = Connection(id=rig.next_connection_id(), links=[link.id], root=parent,
                              name=f"chain {rig.next_connection_id()}")
            edits.append(AddItem("connections", conn))
        else:
            conn_obj = rig.connections[cid]
            edits.append(Change(conn_obj, "links", list(conn_obj.links),
                                [*conn_obj.links, link.id]))
        edits.append(Change(child_bone, "related_link", child_bone.related_link, link.id))
        edit = CompoundEdit(edits, text="Link bones")
        edit.extra_link_id = link.id  # type: ignore[attr-defined]
        return edit

    def _connection_for(self, element_id: int) -> int | None:
        rig = self.rig
        active = self.session.active_connection
        candidates = ([active] if active in rig.connections else []) + sorted(rig.connections)
        for cid in candidates:
            conn = rig.connections[cid]
            inside = conn.root == element_id or element_id in rig.connection_elements(cid)
            if inside and (conn.links or conn.root == element_id):
                return cid
        return None

    # --- Delete ------------------------------------------------------------------------------
    def delete_selected(self) -> bool:
        """Remove the selected element (with its links, and connections left empty) or the
        selected link, as one undo step."""
        rig = self.rig
        element = self.session.selected_element
        link_id = self.session.selected_link
        edits: list[Edit] = []
        if element is not None and rig.has_element(element):
            doomed = {i for i, link in rig.links.items() if element in (link.parent, link.child)}
            edits += self._unlink(doomed, removed_element=element)
            table = "bones" if element in rig.bones else "boxes"
            edits.append(RemoveItem(table, element))
            text = "Delete bone" if table == "bones" else "Delete box"
        elif link_id is not None and link_id in rig.links:
            edits += self._unlink({link_id})
            text = "Delete link"
        else:
            return False
        self.session.push(CompoundEdit(edits, text=text))
        self.session.select_element(None)
        self.session.select_link(None)
        return True

    def _unlink(self, doomed: set[int], removed_element: int | None = None) -> list[Edit]:
        rig = self.rig
        edits: list[Edit] = []
        for cid, conn in sorted(rig.connections.items()):
            kept = [i for i in conn.links if i not in doomed]
            if len(kept) == len(conn.links) and conn.root != removed_element:
                continue
            if not kept or conn.root == removed_element:
                edits.append(RemoveItem("connections", cid))
            else:
                edits.append(Change(conn, "links", list(conn.links), kept))
        for element in [*rig.bones.values(), *rig.boxes.values()]:
            if element.related_link in doomed and element.id != removed_element:
                edits.append(Change(element, "related_link", element.related_link, -1))
        edits += [RemoveItem("links", i) for i in sorted(doomed)]
        return edits

    @property
    def structure_mode(self) -> StructureMode:
        return self.session.structure_mode
