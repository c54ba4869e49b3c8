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
from app.model.geometry import quat_from_matrix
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
from app.widgets.scene.layout import SceneLayout, current_state, outside_hull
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
                                 "rotation_point", "link_axis", "fingertip", "box_face",
                                 "box_turn"})
# the handles that edit the document's values (not the pose): draggable in every mode whose
# view draws them (THESIS §8: the handles of the current mode can be dragged in that mode)
HANDLE_LAYERS = {"influence": ("influence",), "ranges": ("range", "cone_axis", "cone_rim",
                                                         "link_axis"),
                 "magnets": ("magnet",), "hand": ("rotation_point", "fingertip")}
NODE_PICK = 0.02  # a node's grab radius (× scene scale) besides the pixel tolerance
HANDLE_PICK = 0.013  # ... a gizmo handle's (they are smaller and sit close to the nodes)
DEPTH_MODES = ("middle", "inner")  # where a new node goes along the view ray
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
    "fingertip": frozenset({HAND}),
    "place_fingertip": frozenset({HAND}),
    "move_node": ALL_CHANGES,
    "move_box": ALL_CHANGES,
    "box_face": ALL_CHANGES,
    "box_turn": ALL_CHANGES,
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
class DepthProbe:
    """Where a new node goes along the view ray, and why: the ray enters the hull at
    ``entry`` and leaves it at ``exit`` (None: it misses the hull and the node lies on the
    plane through the scene's middle); ``point`` is the node, halfway between them or on the
    inner layer between them."""

    point: np.ndarray
    entry: np.ndarray | None = None
    exit: np.ndarray | None = None
    on_inner_layer: bool = False

    @property
    def thickness(self) -> float:
        if self.entry is None or self.exit is None:
            return 0.0
        return float(np.linalg.norm(self.exit - self.entry))

    @property
    def depth(self) -> float:
        """How far behind the entry the node sits."""
        return 0.0 if self.entry is None else float(np.linalg.norm(self.point - self.entry))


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
        # the first Shift-clicked node (bone, 0 tail / 1 end) or box (box, 2)
        self.pending_node: tuple[int, int] | None = None
        self.pending_point: np.ndarray | None = None  # ... and the joint's place there
        self.message = ""  # the last thing worth telling the user (status bar)
        self.depth_mode = "middle"  # DEPTH_MODES: new nodes halfway through or on the layer
        self.fingertip_to_place = 0  # the finger the "place fingertip" tool puts down

    # --- arming tools (the docks' buttons) ---------------------------------------------------
    def start_new_bone(self, sticky: bool = False) -> None:
        """The next press-drag-release in a view draws a bone (THESIS §8 "New")."""
        self._arm("bone", sticky)

    def start_new_box(self, sticky: bool = False) -> None:
        self._arm("box", sticky)

    def start_place_rotation_point(self) -> None:
        """The next click places the hand model's rotation point inside the hull."""
        self._arm("rotation_point", False)

    def start_place_fingertip(self, finger: int) -> None:
        """The next press-drag-release places fingertip ``finger`` (0 thumb .. 4 pinky) at the
        mesh's depth under the cursor."""
        if not 0 <= finger < 5:
            raise ValueError(f"no finger {finger}: fingers are 0 (thumb) to 4 (pinky)")
        self.fingertip_to_place = finger
        self._arm("fingertip", False)

    def toggle_depth_mode(self) -> str:
        """New nodes halfway between where the view ray enters and leaves the mesh, or on the
        inner layer between them; returns the new mode and says it in the status bar."""
        self.depth_mode = DEPTH_MODES[(DEPTH_MODES.index(self.depth_mode) + 1)
                                      % len(DEPTH_MODES)]
        self.message = (QCoreApplication.translate(
            "EditorTools", "New nodes go on the inner layer under the cursor")
            if self.depth_mode == "inner" else QCoreApplication.translate(
            "EditorTools", "New nodes go halfway between where the view ray enters and "
            "leaves the mesh"))
        self.hub.request_repaint(())
        return self.depth_mode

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
        """Where a new thing goes under the cursor (:meth:`depth_probe`)."""
        return self.depth_probe(ray).point

    def depth_probe(self, ray: Ray) -> DepthProbe:
        """Ray-cast the hull along the view ray: the node goes halfway between where the ray
        enters and leaves the first part of the mesh under the cursor (a lip, not the head
        behind it), or — depth mode "inner" — on the inner layer's points between the two;
        off the mesh, on the plane through its middle facing the view."""
        hull = self.hub.hull_vertices()
        faces = self.puppet.hull.faces if self.puppet.hull is not None else None
        span = None
        if hull is not None and faces is not None:
            span = picking.hull_span(ray, hull, faces)
        if span is None:
            centre = self.hub.scene_center()
            t = picking.plane_t(ray, centre, ray.direction)
            return DepthProbe(ray.at(t if t is not None else 0.0))
        entry, leave = span
        t = 0.5 * (entry + leave)
        inner = False
        layer = self.puppet.inner_layer
        if self.depth_mode == "inner" and layer is not None and len(layer.points):
            pts = np.asarray(layer.points, dtype=np.float64)
            ts, slack = picking.point_hits(ray, pts, 0.02 * self._layout().scale)
            near = (slack <= 0.0) & (ts >= entry) & (ts <= leave)
            if near.any():
                t, inner = float(np.median(ts[near])), True
        return DepthProbe(ray.at(t), ray.at(entry), ray.at(leave), inner)

    def _depth_message(self, probes: list[DepthProbe]) -> str:
        """The status bar's depth feedback for the nodes being placed."""
        parts = []
        for name, probe in zip(("tail", "end"), probes, strict=False):
            if probe.entry is None:
                parts.append(QCoreApplication.translate(
                    "EditorTools", "{0} off the mesh, on the middle plane").format(name))
            elif probe.on_inner_layer:
                parts.append(QCoreApplication.translate(
                    "EditorTools", "{0} on the inner layer, {1:.3g} deep of {2:.3g}").format(
                    name, probe.depth, probe.thickness))
            else:
                parts.append(QCoreApplication.translate(
                    "EditorTools", "{0} halfway in, {1:.3g} deep of {2:.3g}").format(
                    name, probe.depth, probe.thickness))
        return "; ".join(parts)

    @staticmethod
    def _on_plane(ray: Ray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
        t = picking.plane_t(ray, point, normal)
        return ray.at(t) if t is not None else np.asarray(point, dtype=np.float64)

    # --- the mouse ---------------------------------------------------------------------------
    def press(self, ray: Ray, pixel: tuple[float, float], view: ViewInfo,
              shift: bool = False, alt: bool = False) -> bool:
        """A left press; True when a gesture took it (the view must not orbit / pan).
        ``alt``: a node drag moves only the grabbed bone's node (it leaves the joint)."""
        if self.drag is not None:
            return True
        layout = self._layout()
        mode = self.session.mode
        if self.armed is not None:
            return self._press_armed(ray, pixel, view, layout)
        if shift and mode is EditMode.EDIT:
            return self._press_shift(ray, layout)
        hit = None
        if mode is EditMode.ANIMATION and self.session.layers.get("bones", True):
            # Rotate Link grabs joints, which sit on bone nodes: joints first
            hit = picking.pick(layout, ray, kinds={"pivot"}, node_radius=0.017 * layout.scale)
        if hit is None:
            hit = self._pick_for_mode(layout, ray, mode)
        if hit is None:
            return False
        return self._start_drag(hit, ray, pixel, view, layout, alt)

    def _press_shift(self, ray: Ray, layout: SceneLayout) -> bool:
        """Shift + click: the first node (or box) of a link, then the second. Each bone's
        node is chosen at its grip, so at a joint where several nodes meet the artist says
        exactly which bone's node is meant (a branch: several children on one node)."""
        radius = NODE_PICK * layout.scale
        kinds = set()
        if self.session.layers.get("bones", True):
            kinds.add("node")
        if self.session.layers.get("boxes", True):
            kinds.add("box")
        if not kinds:
            return False
        hit = None
        if self.pending_node is not None:
            hit = picking.pick(layout, ray, kinds=kinds, node_radius=radius,
                               exclude={self.pending_node[0]})
            if hit is not None and hit.kind == "box" and hit.key[0] == self.pending_node[0]:
                hit = None
        if hit is None:
            hit = picking.pick(layout, ray, kinds=kinds, node_radius=radius)
        if hit is None:
            return False
        if hit.kind == "box":
            centre, rot, half = layout.boxes[hit.key[0]]
            span = picking.box_span(ray, centre, rot, half)
            point = ray.at(0.5 * (span[0] + span[1])) if span is not None else centre
            self._shift_click(Hit("box", (hit.key[0], 2), hit.t, point))
        else:
            self._shift_click(hit)
        return True

    def _pick_for_mode(self, layout: SceneLayout, ray: Ray, mode: EditMode) -> Hit | None:
        layers = self.session.layers
        kinds = {"node", "bone", "box", "pivot"}
        if mode is EditMode.KINEMATIC and layers.get("bones", True):
            kinds |= {"effector", "effector_turn"}
        for layer, handle_kinds in HANDLE_LAYERS.items():
            if layers.get(layer, True):
                kinds |= set(handle_kinds)
        if mode is EditMode.EDIT and layers.get("boxes", True):
            kinds |= {"box_face", "box_turn"}
        if not layers.get("bones", True):
            kinds -= {"node", "bone", "pivot"}
        if not layers.get("boxes", True):
            kinds.discard("box")
        return picking.pick(layout, ray, kinds=kinds, node_radius=NODE_PICK * layout.scale,
                            handle_radius=HANDLE_PICK * layout.scale)

    def _press_armed(self, ray: Ray, pixel, view: ViewInfo, layout: SceneLayout) -> bool:
        tool = self.armed
        if tool == "bone":
            snap = self._snap_node(ray, layout)
            probe = DepthProbe(np.array(snap.point)) if snap is not None else \
                self.depth_probe(ray)
            tail = probe.point
            self.drag = Drag("new_bone", snap, pixel, view,
                             {"tail": tail, "end": tail.copy(), "probes": [probe]})
            self.hub.preview_bone = (tail, tail.copy())
            self.hub.preview_depth = [probe]
            self.message = self._depth_message([probe]) if snap is None else \
                QCoreApplication.translate("EditorTools", "tail on {0}'s node").format(
                    self.rig.bones[snap.key[0]].name or f"bone {snap.key[0]}")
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
                             {"before": before, "point": np.array(hand.rotation_point),
                              "hand_before": copy.deepcopy(hand), "at_depth": True})
        elif tool == "fingertip":
            hand = self.puppet.hand
            finger = self.fingertip_to_place
            before = copy.deepcopy(hand)
            self._set_fingertip(finger, self._depth_point(ray, layout))
            self.drag = Drag("fingertip", None, pixel, view,
                             {"finger": finger, "hand_before": before, "at_depth": True,
                              "point": np.array(hand.fingertips[finger])})
        else:
            return False
        self.hub.request_repaint({HAND} if tool in ("rotation_point", "fingertip")
                                 else {PREVIEW})
        return True

    def _snap_node(self, ray: Ray, layout: SceneLayout, exclude: set[int] = frozenset()
                   ) -> Hit | None:
        """The bone node under the cursor a new bone's node snaps onto, if any."""
        if not self.session.layers.get("bones", True):
            return None
        return picking.pick(layout, ray, kinds={"node"}, node_radius=NODE_PICK * layout.scale,
                            exclude=exclude)

    def _start_drag(self, hit: Hit, ray: Ray, pixel, view: ViewInfo,
                    layout: SceneLayout, alt: bool = False) -> bool:
        rig = self.rig
        kind = hit.kind
        mode = self.session.mode
        drag = Drag(kind, hit, pixel, view)
        if kind == "node":
            bone_id, which = hit.key
            self.session.select_element(bone_id)
            if mode is EditMode.EDIT:
                self._start_node_drag(drag, ray, layout, alt)
            elif mode is EditMode.KINEMATIC and self._in_chain(bone_id):
                # any node of a chain drags as an effector (an interior one too, whether its
                # link is marked Endeffector or not: THESIS §5.1.2)
                drag.kind = "effector"
                self._start_effector_drag(drag, bone_id, np.array(hit.point),
                                          node="tail" if which == 0 else "end")
            else:
                drag.kind = "select"
        elif kind == "box":
            self.session.select_element(hit.key[0])
            if mode is EditMode.EDIT:
                box = rig.boxes[hit.key[0]]
                drag.kind = "move_box"
                drag.data.update(target=box, before=np.array(box.center),
                                 grab=self._on_plane(ray, np.array(box.center), view.forward))
            else:
                drag.kind = "select"
        elif kind == "bone":
            self.session.select_element(hit.key[0])
            drag.kind = "select"
        elif kind == "pivot":
            self.session.select_link(hit.key[0])
            if mode is EditMode.ANIMATION:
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
            hand = self.puppet.hand
            drag.data.update(before=np.array(hand.rotation_point),
                             point=np.array(layout.handles_of("rotation_point")[0].position),
                             hand_before=copy.deepcopy(hand),
                             at_depth=self._outside_hull(hand.rotation_point))
            if not drag.data["at_depth"]:
                drag.data["grab"] = self._on_plane(ray, np.array(hand.rotation_point),
                                                   view.forward)
        elif kind == "fingertip":
            finger = hit.key[0]
            hand = self.puppet.hand
            handle = next((h for h in layout.handles if h.kind == kind and h.key == hit.key),
                          None)
            tip = np.array(hand.fingertips[finger])
            unplaced = bool(handle is not None and handle.data.get("unplaced"))
            drag.data.update(finger=finger, hand_before=copy.deepcopy(hand),
                             point=tip if handle is None else np.array(handle.position),
                             at_depth=unplaced or self._outside_hull(tip))
            if not drag.data["at_depth"]:
                drag.data["grab"] = self._on_plane(ray, tip, view.forward)
        elif kind in ("box_face", "box_turn"):
            box = rig.boxes[hit.key[0]]
            drag.data.update(target=box, center=np.array(box.center),
                             half=np.array(box.half_extents),
                             orientation=np.array(box.orientation))
        else:
            return False
        drag.data["handle"] = next((h for h in layout.handles
                                    if h.kind == kind and h.key == hit.key), None)
        self.drag = drag
        return True

    def _in_chain(self, element_id: int) -> bool:
        rig = self.rig
        return any(conn.links and element_id in rig.connection_elements(cid)
                   for cid, conn in rig.connections.items())

    def _outside_hull(self, point) -> bool:
        """Whether ``point`` lies outside the hull's bounding box (never placed: a drag of it
        puts it at the mesh's depth under the cursor, as a new node goes)."""
        return outside_hull(self.puppet, point)

    def _joint_nodes(self, bone_id: int, which: int, alone: bool
                     ) -> tuple[list[tuple[int, str]], list[int]]:
        """The bone nodes and link pivots that move with node ``which`` of ``bone_id``: every
        node and pivot at the same place (the joint moves whole and the chain stays
        together), or only this node when ``alone``."""
        rig = self.rig
        name = "tail" if which == 0 else "end"
        if alone:
            return [(bone_id, name)], []
        p = np.asarray(getattr(rig.bones[bone_id], name), dtype=np.float64)
        eps = 1e-6 * self._layout().scale
        nodes = [(b.id, n) for b in rig.bones.values() for n in ("tail", "end")
                 if np.linalg.norm(np.asarray(getattr(b, n)) - p) <= eps]
        pivots = [link.id for link in rig.links.values()
                  if np.linalg.norm(np.asarray(link.pivot) - p) <= eps]
        return nodes, pivots

    def _start_node_drag(self, drag: Drag, ray: Ray, layout: SceneLayout, alone: bool) -> None:
        bone_id, which = drag.hit.key
        nodes, pivots = self._joint_nodes(bone_id, which, alone)
        rig = self.rig
        node = np.array(getattr(rig.bones[bone_id], "tail" if which == 0 else "end"))
        drag.kind = "move_node"
        drag.data.update(
            nodes=nodes, pivots=pivots, node=node,
            grab=self._on_plane(ray, node, drag.view.forward),
            before={key: np.array(getattr(rig.bones[key[0]], key[1])) for key in nodes},
            pivots_before={i: np.array(rig.links[i].pivot) for i in pivots})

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
            self.hub.preview_depth = []
            if drag.kind in ("new_bone", "new_box", "rotation_point", "fingertip") and \
                    not self.sticky:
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
                           node_radius=NODE_PICK * self._layout().scale)
        if hit is not None:
            self.session.select_element(hit.key[0])

    def cancel(self) -> bool:
        """Esc: the drag ends and everything it previewed goes back."""
        drag, self.drag = self.drag, None
        self.pending_node = None
        self.pending_point = None
        self.hub.preview_bone = None
        self.hub.preview_box = None
        self.hub.preview_depth = []
        if drag is None:
            if self.armed is not None:
                self.armed = None
                self.hub.request_repaint()
                return True
            self.hub.request_repaint()
            return False
        if drag.kind == "move_node":
            self._restore_nodes(drag)
        elif drag.kind == "move_box":
            drag.data["target"].center = np.array(drag.data["before"])
        elif drag.kind in ("box_face", "box_turn"):
            box = drag.data["target"]
            box.center, box.half_extents = drag.data["center"], drag.data["half"]
            box.orientation = drag.data["orientation"]
        elif "target" in drag.data:
            setattr(drag.data["target"], drag.data["name"], copy.deepcopy(drag.data["before"]))
        elif drag.kind in ("rotation_point", "fingertip"):
            self._restore_hand(drag.data["hand_before"])
        elif drag.kind in ("effector", "effector_turn", "rotate_link"):
            self.session.pose = drag.data["before"]
        self.hub.request_repaint()  # whatever the drag previewed goes back
        return True

    def _restore_nodes(self, drag: Drag) -> None:
        rig = self.rig
        for (bone_id, name), p in drag.data["before"].items():
            setattr(rig.bones[bone_id], name, np.array(p))
        for link_id, p in drag.data["pivots_before"].items():
            rig.links[link_id].pivot = np.array(p)

    def _restore_hand(self, before) -> None:
        hand = self.puppet.hand
        hand.rotation_point = np.array(before.rotation_point)
        hand.fingertips = np.array(before.fingertips)
        hand.curves = [np.array(c) for c in before.curves]

    def click_empty(self) -> None:
        """A click on nothing clears the selection."""
        self.pending_node = None
        self.pending_point = None
        self.session.select_element(None)
        self.session.select_link(None)

    # --- per-gesture previews ----------------------------------------------------------------
    def _move_new_bone(self, drag: Drag, ray: Ray, delta) -> None:
        """The end follows the cursor at the mesh's own depth there (ray-cast like the tail),
        or snaps onto a node under the cursor; off the mesh it stays on the plane through the
        tail facing the view."""
        layout = self._layout()
        snap = self._snap_node(ray, layout)
        if snap is not None and np.linalg.norm(snap.point - drag.data["tail"]) > 1e-9:
            probe = DepthProbe(np.array(snap.point))
        else:
            probe = self.depth_probe(ray)
            if probe.entry is None:
                probe = DepthProbe(self._on_plane(ray, drag.data["tail"], drag.view.forward))
        drag.data["end"] = probe.point
        drag.data["probes"] = [drag.data["probes"][0], probe]
        self.hub.preview_bone = (drag.data["tail"], probe.point)
        self.hub.preview_depth = list(drag.data["probes"])
        self.message = self._depth_message(drag.data["probes"])

    def _move_move_node(self, drag: Drag, ray: Ray, delta) -> None:
        """The grabbed node (with the joint it belongs to) follows the cursor on the plane
        through it facing the view: the front view moves it across and up, the side view in
        depth."""
        shift = self._on_plane(ray, drag.data["node"], drag.view.forward) - drag.data["grab"]
        rig = self.rig
        for (bone_id, name), p in drag.data["before"].items():
            setattr(rig.bones[bone_id], name, p + shift)
        for link_id, p in drag.data["pivots_before"].items():
            rig.links[link_id].pivot = p + shift
        drag.data["shift"] = shift

    def _move_move_box(self, drag: Drag, ray: Ray, delta) -> None:
        box = drag.data["target"]
        shift = self._on_plane(ray, drag.data["before"], drag.view.forward) - drag.data["grab"]
        box.center = drag.data["before"] + shift
        drag.data["after"] = np.array(box.center)

    def _move_box_face(self, drag: Drag, ray: Ray, delta) -> None:
        """A face follows the cursor along its normal; the opposite face stays put."""
        handle = drag.data["handle"]
        box = drag.data["target"]
        axis, direction = handle.data["axis"], handle.data["direction"]
        half0 = float(drag.data["half"][axis])
        s = picking.closest_on_line(ray, drag.data["center"], direction)
        s = max(s, -half0 + 2e-3 * self._layout().scale)  # never through the other face
        half = np.array(drag.data["half"])
        half[axis] = 0.5 * (s + half0)
        box.half_extents = half
        box.center = drag.data["center"] + 0.5 * (s - half0) * direction

    def _move_box_turn(self, drag: Drag, ray: Ray, delta) -> None:
        """The box turns about the handle's axis through its centre, following the cursor."""
        handle = drag.data["handle"]
        centre, axis = handle.data["center"], handle.data["axis"]
        point = self._on_plane(ray, centre, axis)
        angle = angle_in_plane(point, centre, axis, handle.data["reference"])
        turn = _axis_rotation(axis, angle)
        drag.data["target"].orientation = quat_from_matrix(turn @ handle.data["rotation"])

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

    def _hand_target(self, drag: Drag, ray: Ray) -> np.ndarray:
        """Where a dragged hand handle goes: at the mesh's depth under the cursor while it is
        being placed (never placed before, or armed), else on the plane through it facing the
        view (the front view moves it across and up, the side view in depth)."""
        if drag.data.get("at_depth"):
            probe = self.depth_probe(ray)
            if probe.entry is not None:
                return probe.point
        if "grab" in drag.data:
            start = drag.data["point"]
            return start + self._on_plane(ray, start, drag.view.forward) - drag.data["grab"]
        return self._on_plane(ray, drag.data["point"], drag.view.forward)

    def _move_rotation_point(self, drag: Drag, ray: Ray, delta) -> None:
        point = self._hand_target(drag, ray)
        hand = self.puppet.hand
        before = drag.data["hand_before"]
        hand.rotation_point = point
        # the finger curves start at the wrist: their first control points follow it
        hand.curves = [self._moved_curve(c, 0, before.rotation_point, point)
                       for c in before.curves]

    def _move_fingertip(self, drag: Drag, ray: Ray, delta) -> None:
        self._set_fingertip(drag.data["finger"], self._hand_target(drag, ray),
                            drag.data["hand_before"])

    def _set_fingertip(self, finger: int, point: np.ndarray, before=None) -> None:
        """Fingertip ``finger`` to ``point``; its curve's last control point (it ends at the
        tip) goes with it."""
        hand = self.puppet.hand
        before = before if before is not None else copy.deepcopy(hand)
        tips = np.array(before.fingertips, dtype=np.float64)
        tips[finger] = point
        hand.fingertips = tips
        curves = [np.array(c) for c in before.curves]
        if finger < len(curves):
            curves[finger] = self._moved_curve(curves[finger], -1, before.fingertips[finger],
                                               point)
        hand.curves = curves

    @staticmethod
    def _moved_curve(curve, index: int, old: np.ndarray, new: np.ndarray) -> np.ndarray:
        c = np.array(curve, dtype=np.float64)
        if len(c) and np.allclose(c[index], old):
            c[index] = new
        return c

    def _start_effector_drag(self, drag: Drag, eid: int, grabbed: np.ndarray,
                             node: str = "end") -> None:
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
        position = kin.element_positions(state).get(eid, (grabbed, grabbed))[
            0 if node == "tail" else 1]
        keep = any(link.keep_direction and link.child == eid for link in rig.links.values())
        drag.data.update(before=self.session.pose, state=state, kin=kin, plane=grabbed,
                         node=np.array(position), turned=turned, keep=keep, node_name=node)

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
        node = drag.data.get("node_name", "end")
        turned = drag.data["turned"] if drag.data["keep"] and node == "end" else None
        self._solve_drag(drag, kinematics.Goal(drag.hit.key[0], goal, node=node,
                                               orientation=turned))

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

    def _commit_hand(self, drag: Drag, text: str) -> None:
        """The hand model's rotation point, fingertips and curves as one undo step."""
        hand, before = self.puppet.hand, drag.data["hand_before"]
        if before == hand:
            return
        edits: list[Edit] = []
        for name in ("rotation_point", "fingertips", "curves"):
            old, new = getattr(before, name), getattr(hand, name)
            same = (all(np.array_equal(a, b) for a, b in zip(old, new, strict=True))
                    if name == "curves" else np.array_equal(old, new))
            if not same:
                edits.append(Change(hand, name, copy.deepcopy(old), copy.deepcopy(new),
                                    topic=Topic.HAND))
        self.session.push(CompoundEdit(edits, text=text))

    def _commit_rotation_point(self, drag: Drag) -> None:
        self._commit_hand(drag, "Place rotation point")

    def _commit_fingertip(self, drag: Drag) -> None:
        self._commit_hand(drag, "Place fingertip")

    def _commit_move_node(self, drag: Drag) -> None:
        """The whole joint's move as one undo step."""
        if "shift" not in drag.data or not np.any(drag.data["shift"]):
            self._restore_nodes(drag)
            return
        rig = self.rig
        edits: list[Edit] = []
        for (bone_id, name), p in drag.data["before"].items():
            edits.append(Change(rig.bones[bone_id], name, np.array(p),
                                np.array(getattr(rig.bones[bone_id], name))))
        for link_id, p in drag.data["pivots_before"].items():
            edits.append(Change(rig.links[link_id], "pivot", np.array(p),
                                np.array(rig.links[link_id].pivot), topic=Topic.LINK))
        self.session.push(CompoundEdit(edits, text="Move node"))

    def _commit_move_box(self, drag: Drag) -> None:
        if "after" not in drag.data or np.array_equal(drag.data["after"], drag.data["before"]):
            drag.data["target"].center = np.array(drag.data["before"])
            return
        self.session.push(Change(drag.data["target"], "center", drag.data["before"],
                                 drag.data["after"], topic=Topic.BOX, text="Move box"))

    def _commit_box_gizmo(self, drag: Drag, text: str) -> None:
        box = drag.data["target"]
        edits: list[Edit] = []
        for name, before in (("center", drag.data["center"]),
                             ("half_extents", drag.data["half"]),
                             ("orientation", drag.data["orientation"])):
            after = np.array(getattr(box, name))
            if not np.array_equal(after, before):
                edits.append(Change(box, name, np.array(before), after, topic=Topic.BOX))
        if edits:
            self.session.push(CompoundEdit(edits, text=text))

    def _commit_box_face(self, drag: Drag) -> None:
        self._commit_box_gizmo(drag, "Resize box")

    def _commit_box_turn(self, drag: Drag) -> None:
        self._commit_box_gizmo(drag, "Turn box")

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
        """``hit``: a node (bone, 0 / 1) or a box (box, 2) with the joint's place in
        ``hit.point`` (a box's: the middle of the ray's way through it)."""
        element_id = hit.key[0]
        first = self.pending_node
        if first is None or first[0] == element_id:
            self.pending_node = (element_id, hit.key[1])
            self.pending_point = np.array(hit.point, dtype=np.float64)
            self.message = QCoreApplication.translate(
                "EditorTools", "Shift+click a node or box of the second part to link them")
            self.hub.request_repaint({PENDING})
            return
        pivot = self.pending_point
        self.pending_node = self.pending_point = None
        edit = self.link_edit(first, (element_id, hit.key[1]), pivot, np.array(hit.point))
        if edit is None:
            self.hub.request_repaint({PENDING})
            return
        self.session.push(edit)
        cid = next((c for c, conn in self.rig.connections.items()
                    if edit.extra_link_id in conn.links), None)  # type: ignore[attr-defined]
        if cid is not None:
            self.session.set_active_connection(cid)
        self.hub.request_repaint()

    def _node_point(self, key: tuple[int, int]) -> np.ndarray:
        rig = self.rig
        element_id, which = key
        if element_id in rig.bones:
            bone = rig.bones[element_id]
            return np.array(bone.tail if which == 0 else bone.end, dtype=np.float64)
        return np.array(rig.boxes[element_id].center, dtype=np.float64)

    def link_edit(self, first: tuple[int, int], second: tuple[int, int],
                  pivot: np.ndarray | None = None, second_pivot: np.ndarray | None = None
                  ) -> Edit | None:
        """The one undo step that links element ``first[0]`` (parent) to ``second[0]``
        (child) — bones or boxes alike — with the joint at the first clicked node (a box's:
        ``pivot``, the place clicked through it; ``second_pivot`` the second's, used when the
        two swap). Nothing moves: each part stays where the
        artist drew it. The link joins the active connection when the parent is in it (else
        the parent's connection, else a new connection rooted at the parent); when only the
        child is in a chain already the two swap, so the new part hangs from that chain
        (the artist clicked the chain's node second). Several children on one node make a
        branch of that chain."""
        rig = self.rig
        parent, child = first[0], second[0]
        if not (rig.has_element(parent) and rig.has_element(child)) or parent == child:
            return None
        if self._connection_for(parent) is None and self._connection_for(child) is not None:
            parent, child = child, parent
            first, pivot = second, second_pivot
        if first[1] != 2 or pivot is None:  # a bone's joint is exactly its node
            pivot = self._node_point(first)
        cid = self._connection_for(parent)
        if cid is not None and child in rig.connection_elements(cid):
            self.message = QCoreApplication.translate(
                "EditorTools", "These parts are already in the same chain")
            return None
        if any(link.child == child for link in rig.links.values()):
            self.message = QCoreApplication.translate(
                "EditorTools", "That part already hangs from another; a part has one parent")
            return None
        link = Link(id=rig.next_link_id(), parent=parent, child=child,
                    pivot=np.array(pivot, dtype=np.float64))
        edits: list[Edit] = [AddItem("links", link)]
        if cid is None:
            conn = Connection(id=rig.next_connection_id(), links=[link.id], root=parent,
                              name=f"chain {rig.next_connection_id()}")
            edits.append(AddItem("connections", conn))
        else:
            conn_obj = rig.connections[cid]
            edits.append(Change(conn_obj, "links", list(conn_obj.links),
                                [*conn_obj.links, link.id]))
        child_element = rig.element(child)
        edits.append(Change(child_element, "related_link", child_element.related_link,
                            link.id))
        edit = CompoundEdit(edits, text="Link parts")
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


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """The 3×3 rotation by ``angle`` about the unit ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / max(float(np.linalg.norm(a)), 1e-12)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)
