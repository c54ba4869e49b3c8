"""One render item per layer of Options → Puppet Visualization (THESIS §8). An item turns the
scene (document + layout at the current pose) into a few CPU-side batches; the viewport
uploads and draws them. No Qt or GL here, so every item's geometry is testable on its own,
and an item that fails is logged and skipped by the viewport without taking the view down.

Keeping drags responsive: each item names the kinds of change it depends on
(:attr:`RenderItem.depends_on`) and the viewport rebuilds only the items a change touches.
Geometry that moves rigidly with one element (bones, tori, fans, bound points, the influence
region) is built in that element's rest frame and tagged with :attr:`Batch.element`; the
viewport draws it with the element's current transform as model matrix, so a pose change
re-uploads nothing but the few gizmos that do not move rigidly (the magnets)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from app.model.puppet import Puppet
from app.model.rig import PLANES
from app.solver.binding import region_beyond_bone
from app.widgets.scene import shapes
from app.widgets.scene.layout import AXIS_OF_PLANE, SceneLayout, fan_reference, link_geometry

BONE_RED = (0.92, 0.10, 0.08)
ACTIVE_BLUE = (0.12, 0.32, 1.00)
SELECTED = (1.00, 0.85, 0.20)
EFFECTOR = (1.00, 0.55, 0.05)
HANDLE = (0.95, 0.95, 0.95)
MAGNET_GREEN = (0.10, 0.85, 0.20)
FINGERTIP_RED = (0.95, 0.08, 0.08)
ROTATION_POINT = (1.00, 0.80, 0.10)
CURVE = (0.75, 0.85, 1.00)
INNER_POINT = (0.85, 0.85, 0.80)
WIRE = (0.10, 0.10, 0.12)
BOX_EDGE = (0.95, 0.70, 0.20)
WARNING = (1.00, 0.45, 0.00)
PLANE_COLORS = {"XY": (0.90, 0.30, 0.75), "XZ": (0.25, 0.90, 0.50), "YZ": (0.95, 0.85, 0.20)}
CONE = (0.20, 0.85, 0.95)
AXIS_COLORS = ((0.95, 0.20, 0.20), (0.20, 0.90, 0.25), (0.25, 0.45, 1.00))  # x, y, z
TURN_HANDLE = (0.85, 0.40, 1.00)
DEPTH_ENTRY = (0.20, 0.95, 0.35)  # where the view ray enters the mesh under a new node
DEPTH_EXIT = (0.95, 0.25, 0.85)  # ... and where it leaves it
NODE_RADIUS = 0.02  # a bone node's sphere (× scene scale): big enough to grab

# the kinds of scene change (what a SceneHub emits, what a RenderItem depends on)
RIG = "rig"  # the document: topology, binding, any committed edit
POSE = "pose"  # the rig's joint state (element transforms)
SELECTION = "selection"  # selected element or link
ACTIVE_CONNECTION = "active_connection"
PREVIEW = "preview"  # a bone or box being drawn
PENDING = "pending"  # the first node of a Shift-link
HULL = "hull"  # the hull's vertex positions
INFLUENCE = "influence"  # an influence region being resized
RANGES = "ranges"  # a link range or cone being dragged
MAGNETS = "magnets"  # a magnet stopper being dragged
HAND = "hand"  # the hand model (rotation point) being dragged
LAYERS = "layers"  # a layer shown or hidden (the viewport skips hidden items itself)
ALL_CHANGES = frozenset({RIG, POSE, SELECTION, ACTIVE_CONNECTION, PREVIEW, PENDING, HULL,
                         INFLUENCE, RANGES, MAGNETS, HAND, LAYERS})


@dataclass
class Batch:
    """One draw call. ``kind``: "lit" (shaded triangles with normals), "triangles" (flat,
    may be translucent), "lines" or "points"."""

    kind: str
    positions: np.ndarray
    colors: np.ndarray
    normals: np.ndarray | None = None
    indices: np.ndarray | None = None
    alpha: float = 1.0
    point_size: float = 5.0
    # positions are in this element's rest frame; drawn with its current transform
    element: int | None = None

    @property
    def translucent(self) -> bool:
        return self.alpha < 1.0


@dataclass
class SceneContext:
    """What the items draw from."""

    puppet: Puppet
    layout: SceneLayout
    hull_vertices: np.ndarray | None = None  # the hull as currently shown (posed / simulated)
    preview_bone: tuple[np.ndarray, np.ndarray] | None = None  # a bone being drawn
    preview_box: tuple[np.ndarray, np.ndarray] | None = None  # centre, half extents
    pending_node: tuple[int, int] | None = None  # first node of a Shift-link
    selected_link: int | None = None
    preview_depth: list = field(default_factory=list)  # DepthProbes of the nodes placed
    extra: dict = field(default_factory=dict)

    def transform(self, element_id: int | None) -> np.ndarray:
        """The rest-relative 4×4 an element's rigid batches are drawn with."""
        if element_id is None:
            return np.eye(4)
        return self.layout.transforms.get(element_id, np.eye(4))

    def to_rest(self, element_id: int, point: np.ndarray) -> np.ndarray:
        """A posed point of the layout back in ``element_id``'s rest frame (rigid inverse)."""
        m = self.transform(element_id)
        return m[:3, :3].T @ (np.asarray(point, dtype=np.float64) - m[:3, 3])

    def direction_to_rest(self, element_id: int, direction: np.ndarray) -> np.ndarray:
        return self.transform(element_id)[:3, :3].T @ np.asarray(direction, dtype=np.float64)


def _colors(color, count: int) -> np.ndarray:
    return np.tile(np.asarray(color, dtype=np.float32), (count, 1))


def lit(meshes: list[tuple[shapes.Mesh, tuple]], element: int | None = None) -> Batch | None:
    """One shaded batch from (mesh, colour) pairs."""
    if not meshes:
        return None
    pos, nrm, faces = shapes.merge([m for m, _ in meshes])
    cols = np.concatenate([_colors(c, len(m[0])) for m, c in meshes])
    return Batch("lit", pos, cols, normals=nrm, indices=faces, element=element)


def lines(segments: list[tuple[np.ndarray, tuple]], alpha: float = 1.0,
          element: int | None = None) -> Batch | None:
    """One line batch from (segment endpoints (2k, 3), colour) pairs."""
    segments = [(s, c) for s, c in segments if len(s)]
    if not segments:
        return None
    pos = np.concatenate([s for s, _ in segments])
    cols = np.concatenate([_colors(c, len(s)) for s, c in segments])
    return Batch("lines", pos, cols, alpha=alpha, element=element)


def _grouped(pairs: list[tuple[int | None, object]]) -> dict[int | None, list]:
    """(element, thing) pairs → element → things, in first-seen order."""
    out: dict[int | None, list] = {}
    for element, thing in pairs:
        out.setdefault(element, []).append(thing)
    return out


class RenderItem:
    """Base: ``layer`` names the session layer toggle that shows it; ``depends_on`` the kinds
    of change after which it must be rebuilt (everything, unless an item knows better)."""

    layer = ""
    name = "item"
    depends_on: frozenset[str] = ALL_CHANGES

    def batches(self, ctx: SceneContext) -> list[Batch]:
        raise NotImplementedError


class WireframeItem(RenderItem):
    layer = "wireframe"
    name = "wireframe"
    depends_on = frozenset({RIG, HULL})

    def __init__(self) -> None:
        self._edges: np.ndarray | None = None
        self._faces_id: int | None = None

    def batches(self, ctx: SceneContext) -> list[Batch]:
        hull = ctx.puppet.hull
        if hull is None or ctx.hull_vertices is None:
            return []
        if self._faces_id != id(hull.faces):
            self._edges = shapes.mesh_edges(hull.faces)
            self._faces_id = id(hull.faces)
        v = ctx.hull_vertices
        return [Batch("lines", v, _colors(WIRE, len(v)), indices=self._edges, alpha=0.6)]


def posed_inner_points(ctx: SceneContext) -> np.ndarray | None:
    """Inner-layer points moved with the element each is bound to."""
    layer = ctx.puppet.inner_layer
    if layer is None:
        return None
    pts = np.array(layer.points, dtype=np.float64)
    if not ctx.layout.transforms:
        return pts
    rig = ctx.puppet.rig
    for element in [*rig.bones.values(), *rig.boxes.values()]:
        m = ctx.layout.transforms.get(element.id)
        idx = np.asarray(element.bound_points, dtype=np.int64)
        idx = idx[(idx >= 0) & (idx < len(pts))]
        if m is not None and idx.size:
            pts[idx] = layer.points[idx] @ m[:3, :3].T + m[:3, 3]
    return pts


def point_owners(puppet: Puppet) -> np.ndarray:
    """Per inner-layer point the id of the element that moves it (-1: none), the same choice
    :func:`posed_inner_points` makes (the last element binding it)."""
    layer = puppet.inner_layer
    count = 0 if layer is None else len(layer.points)
    owners = np.full(count, -1, dtype=np.int64)
    rig = puppet.rig
    for element in [*rig.bones.values(), *rig.boxes.values()]:
        idx = np.asarray(element.bound_points, dtype=np.int64)
        owners[idx[(idx >= 0) & (idx < count)]] = element.id
    return owners


def rigid_points(points: np.ndarray, colors: np.ndarray, owners: np.ndarray,
                 point_size: float) -> list[Batch]:
    """Rest-frame points as one batch per owning element (drawn with its transform)."""
    out = []
    for owner in np.unique(owners):
        mask = owners == owner
        out.append(Batch("points", points[mask], colors[mask], point_size=point_size,
                         element=None if owner < 0 else int(owner)))
    return out


class InnerPointsItem(RenderItem):
    layer = "inner_points"
    name = "inner points"
    depends_on = frozenset({RIG})  # rigid with the elements: the pose needs no rebuild

    def batches(self, ctx: SceneContext) -> list[Batch]:
        layer = ctx.puppet.inner_layer
        if layer is None or not len(layer.points):
            return []
        pts = np.asarray(layer.points, dtype=np.float64)
        return rigid_points(pts, _colors(INNER_POINT, len(pts)), point_owners(ctx.puppet), 4.0)


CUT_PLAN = (0.20, 1.00, 0.45)  # Show Cut: a point Cut will bind
CUT_CONTESTED = (1.00, 0.55, 0.10)  # ... one that lies in two regions (goes to the deepest)


class CutPlanItem(RenderItem):
    """Show Cut: exactly the points Cut will bind — to the selected element, or to every
    element when none is selected (what the Cut button then does) — larger and bright, the
    ones lying in two regions orange (:func:`app.solver.cut_report.plan_cut`)."""

    layer = "inner_points"
    name = "cut plan"
    depends_on = frozenset({RIG, SELECTION, INFLUENCE})

    def batches(self, ctx: SceneContext) -> list[Batch]:
        from app.solver.cut_report import plan_cut

        layer = ctx.puppet.inner_layer
        rig = ctx.puppet.rig
        if layer is None or not len(layer.points) or not (rig.bones or rig.boxes):
            return []
        selected = ctx.layout.selected_element
        chosen = [selected] if selected is not None and rig.has_element(selected) else None
        plan = plan_cut(rig, layer.points, chosen)
        idx = plan.points
        if not idx.size:
            return []
        pts = np.asarray(layer.points, dtype=np.float64)[idx]
        colors = _colors(CUT_PLAN, len(idx))
        colors[np.isin(idx, plan.contested)] = CUT_CONTESTED
        return rigid_points(pts, colors, point_owners(ctx.puppet)[idx], 8.0)


class BoundPointsItem(RenderItem):
    """Bound points coloured by their element (a stable palette by element id)."""

    layer = "bound_points"
    name = "bound points"
    depends_on = frozenset({RIG})  # rigid with the elements: the pose needs no rebuild

    def batches(self, ctx: SceneContext) -> list[Batch]:
        layer = ctx.puppet.inner_layer
        if layer is None:
            return []
        pts = np.asarray(layer.points, dtype=np.float64)
        owners = point_owners(ctx.puppet)
        rig = ctx.puppet.rig
        chosen, colors, moved_by = [], [], []
        for element in sorted([*rig.bones.values(), *rig.boxes.values()], key=lambda e: e.id):
            idx = np.asarray(element.bound_points, dtype=np.int64)
            idx = idx[(idx >= 0) & (idx < len(pts))]
            if idx.size:
                chosen.append(pts[idx])
                colors.append(_colors(shapes.palette_color(element.id), idx.size))
                moved_by.append(owners[idx])
        if not chosen:
            return []
        return rigid_points(np.concatenate(chosen), np.concatenate(colors),
                            np.concatenate(moved_by), 6.0)


def bone_color(ctx: SceneContext, bone_id: int) -> tuple:
    if bone_id == ctx.layout.selected_element:
        return SELECTED
    if bone_id in ctx.layout.active_elements:
        return ACTIVE_BLUE
    return BONE_RED


def stiffness_color(stiffness: float) -> tuple:
    """The joint's colour follows its stiffness (Link Options): free joints white, stiff ones
    deep violet."""
    s = min(max(stiffness, 0.0), 1.0)
    return (0.35 + 0.65 * s, 0.15 + 0.85 * s, 0.55 + 0.45 * s)


class BonesItem(RenderItem):
    """Bones red, the active chain blue, the selected bone highlighted; nodes as spheres,
    joints (link pivots) coloured by stiffness; the bone being drawn."""

    layer = "bones"
    name = "bones"
    depends_on = frozenset({RIG, SELECTION, ACTIVE_CONNECTION, PREVIEW, PENDING})

    def batches(self, ctx: SceneContext) -> list[Batch]:
        s = ctx.layout.scale
        rig = ctx.puppet.rig
        meshes: list[tuple[int | None, tuple]] = []  # (element, (mesh, colour)), rest frames
        for bone_id in ctx.layout.nodes:
            bone = rig.bones[bone_id]
            tail, end = np.asarray(bone.tail, float), np.asarray(bone.end, float)
            color = bone_color(ctx, bone_id)
            meshes.append((bone_id, (shapes.cylinder(tail, end, 0.011 * s), color)))
            for which, p in ((0, tail), (1, end)):
                big = ctx.pending_node == (bone_id, which)
                # drawn where it is grabbed: at a joint a little way along its own bone
                grip = ctx.layout.node_grips.get((bone_id, which))
                at = p if grip is None else ctx.to_rest(bone_id, grip)
                radius = (1.4 if big else 1.0) * NODE_RADIUS * s
                meshes.append((bone_id, (shapes.sphere(at, radius), HANDLE if big else color)))
        for handle in ctx.layout.handles_of("pivot"):
            link = rig.links.get(handle.key[0])
            if link is None:
                continue
            color = SELECTED if handle.key[0] == ctx.selected_link else \
                stiffness_color(link.stiffness)
            pivot = ctx.to_rest(link.parent, handle.position)  # moves with the parent
            meshes.append((link.parent, (shapes.sphere(pivot, 0.017 * s), color)))
        if ctx.preview_bone is not None:  # drawn in world space, not yet part of the rig
            tail, end = ctx.preview_bone
            meshes.append((None, (shapes.cylinder(tail, end, 0.011 * s), SELECTED)))
            meshes.append((None, (shapes.sphere(tail, 0.013 * s), SELECTED)))
            meshes.append((None, (shapes.sphere(end, 0.013 * s), SELECTED)))
        depth_lines = []
        for probe in ctx.preview_depth:  # depth feedback: the ray's way through the mesh
            if probe.entry is None:
                continue
            meshes.append((None, (shapes.sphere(probe.entry, 0.008 * s, 6, 8), DEPTH_ENTRY)))
            meshes.append((None, (shapes.sphere(probe.exit, 0.008 * s, 6, 8), DEPTH_EXIT)))
            depth_lines.append((np.array([probe.entry, probe.point]), DEPTH_ENTRY))
            depth_lines.append((np.array([probe.point, probe.exit]), DEPTH_EXIT))
        out = [lit(group, element) for element, group in _grouped(meshes).items()]
        out.append(lines(depth_lines))
        return [b for b in out if b is not None]


class EffectorsItem(RenderItem):
    """Effectors and end effectors as tori around their bone; the active one blue."""

    layer = "bones"
    name = "effectors"
    depends_on = frozenset({RIG, SELECTION})  # rigid with their bone

    def batches(self, ctx: SceneContext) -> list[Batch]:
        s = ctx.layout.scale
        out = []
        for e in ctx.layout.effectors:
            eid = e.element_id
            torus = shapes.torus(ctx.to_rest(eid, e.position), ctx.direction_to_rest(eid, e.axis),
                                 0.035 * s, 0.009 * s)
            out.append(lit([(torus, ACTIVE_BLUE if e.active else EFFECTOR)], eid))
        for h in ctx.layout.handles_of("effector_turn"):  # the end's orientation handle
            eid = h.key[0]
            node, tip = ctx.to_rest(eid, h.data["node"]), ctx.to_rest(eid, h.position)
            out.append(lines([(np.array([node, tip]), TURN_HANDLE)], element=eid))
            out.append(lit([(shapes.sphere(tip, 0.012 * s, 6, 8), TURN_HANDLE)], eid))
        return [b for b in out if b is not None]


class InfluenceItem(RenderItem):
    """The selected bone's influence superquadric (eq. 3.1) translucent and as a wire, its six
    handles, and the points that lie beyond the bone's ends in orange (THESIS §3 warning)."""

    layer = "influence"
    name = "influence"
    depends_on = frozenset({RIG, SELECTION, INFLUENCE})  # rigid with the selected bone

    def batches(self, ctx: SceneContext) -> list[Batch]:
        rig = ctx.puppet.rig
        bone_id = ctx.layout.selected_element
        if bone_id not in rig.bones:
            return []
        bone = rig.bones[bone_id]
        centre = (np.asarray(bone.tail, float) + np.asarray(bone.end, float)) / 2.0
        region = bone.influence
        pos, nrm, faces = shapes.superquadric_surface(centre, bone.frame(),
                                                      np.asarray(region.radii), region.e,
                                                      region.n)
        color = shapes.palette_color(bone_id)
        out = [Batch("triangles", pos, _colors(color, len(pos)), indices=faces, alpha=0.28,
                     element=bone_id),
               Batch("lines", pos, _colors(color, len(pos)),
                     indices=shapes.mesh_edges(faces), alpha=0.55, element=bone_id)]
        s = ctx.layout.scale
        handles = [(shapes.cube(ctx.to_rest(bone_id, h.position), 0.012 * s), HANDLE)
                   for h in ctx.layout.handles_of("influence")]
        batch = lit(handles, bone_id)
        if batch is not None:
            out.append(batch)
        layer = ctx.puppet.inner_layer
        if layer is not None:
            warning = region_beyond_bone(bone, layer.points)
            if warning is not None and warning.points.size:
                idx = np.asarray(warning.points)
                pts = np.asarray(layer.points, dtype=np.float64)[idx]
                out += rigid_points(pts, _colors(WARNING, len(pts)),
                                    point_owners(ctx.puppet)[idx], 8.0)
        return out


class BoxesItem(RenderItem):
    layer = "boxes"
    name = "boxes"
    depends_on = frozenset({RIG, SELECTION, ACTIVE_CONNECTION, PREVIEW})  # rigid per box

    _EDGES = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7),
              (0, 4), (1, 5), (2, 6), (3, 7)]

    def batches(self, ctx: SceneContext) -> list[Batch]:
        segments: list[tuple[int | None, tuple]] = []
        boxes = {box_id: (ctx.to_rest(box_id, centre),
                          ctx.transform(box_id)[:3, :3].T @ rot, half)
                 for box_id, (centre, rot, half) in ctx.layout.boxes.items()}
        if ctx.preview_box is not None:
            boxes[-1] = (ctx.preview_box[0], np.eye(3), ctx.preview_box[1])
        for box_id, (centre, rot, half) in boxes.items():
            corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1)
                                for sz in (-1, 1)], dtype=np.float64) * half
            world = corners @ rot.T + centre
            seg = np.array([[world[a], world[b]] for a, b in self._EDGES]).reshape(-1, 3)
            if box_id == ctx.layout.selected_element or box_id == -1:
                color = SELECTED
            elif box_id in ctx.layout.active_elements:
                color = ACTIVE_BLUE
            else:
                color = BOX_EDGE
            segments.append((None if box_id == -1 else box_id, (seg, color)))
        out = [lines(group, element=element) for element, group in _grouped(segments).items()]
        out += self._gizmo(ctx)
        return [b for b in out if b is not None]

    @staticmethod
    def _gizmo(ctx: SceneContext) -> list[Batch | None]:
        """The selected box's gizmo (edit mode): a cube on each face to resize it, a ring per
        axis with a ball to turn it (x red, y green, z blue)."""
        s = ctx.layout.scale
        cubes = [(shapes.cube(h.position, 0.012 * s), HANDLE)
                 for h in ctx.layout.handles_of("box_face")]
        balls, rings = [], []
        for h in ctx.layout.handles_of("box_turn"):
            color = AXIS_COLORS[h.key[1]]
            balls.append((shapes.sphere(h.position, 0.012 * s, 6, 8), color))
            centre, axis, ref = h.data["center"], h.data["axis"], h.data["reference"]
            angles = np.linspace(0.0, 2.0 * math.pi, 49)
            ring = centre + shapes.rotate_vector(h.data["radius"] * ref, axis, angles)
            rings.append((shapes.polyline_segments(ring), color))
        return [lit(cubes + balls), lines(rings, alpha=0.8)]


class RangesItem(RenderItem):
    """Joint ranges of the active chain: three fan-shaped bands per joint (XY, XZ, YZ) with a
    handle at each end, or the cone (fig. 7.2) with an axis and a rim handle."""

    layer = "ranges"
    name = "joint ranges"
    depends_on = frozenset({RIG, ACTIVE_CONNECTION, RANGES})  # rigid with the parent

    def batches(self, ctx: SceneContext) -> list[Batch]:
        link_ids = sorted({h.key[0] for h in ctx.layout.handles
                           if h.kind in ("range", "cone_axis")})
        rest = replace(ctx.layout, transforms={})  # each fan in its parent's rest frame
        out = []
        for link_id in link_ids:
            out += self._link_batches(ctx, rest, link_id)
        return out

    def _link_batches(self, ctx: SceneContext, rest: SceneLayout, link_id: int) -> list[Batch]:
        rig = ctx.puppet.rig
        link = rig.links[link_id]
        tris, rims, handles = [], [], []
        pivot, frame, direction, radius = link_geometry(rest, rig, link_id)
        if link.cone_axis is not None:
            axis = frame @ np.asarray(link.cone_axis, dtype=np.float64)
            axis /= max(np.linalg.norm(axis), 1e-12)
            cone_tris, rim = shapes.cone(pivot, axis, link.cone_half_angle, radius)
            tris.append((cone_tris, CONE))
            rims.append((shapes.polyline_segments(rim), CONE))
            rims.append((np.array([pivot, pivot + radius * axis]), CONE))
        else:
            for plane in PLANES:
                axis = frame[:, AXIS_OF_PLANE[plane]]
                ref = fan_reference(direction, axis, frame)
                lo, hi = link.ranges[plane]
                fan_tris, rim = shapes.fan(pivot, axis, ref, lo, hi, radius)
                tris.append((fan_tris, PLANE_COLORS[plane]))
                rims.append((np.concatenate([[pivot, rim[0]], shapes.polyline_segments(rim),
                                             [rim[-1], pivot]]), PLANE_COLORS[plane]))
        s = ctx.layout.scale
        for h in ctx.layout.handles:
            if not h.key or h.key[0] != link_id:
                continue
            at = ctx.to_rest(link.parent, h.position)
            if h.kind == "range":
                handles.append((shapes.sphere(at, 0.009 * s, 6, 8), PLANE_COLORS[h.key[1]]))
            elif h.kind in ("cone_axis", "cone_rim"):
                handles.append((shapes.sphere(at, 0.011 * s, 6, 8), CONE))
        out = []
        if tris:
            pos = np.concatenate([t for t, _ in tris])
            cols = np.concatenate([_colors(c, len(t)) for t, c in tris])
            out.append(Batch("triangles", pos, cols, alpha=0.45, element=link.parent))
        for batch in (lines(rims, alpha=0.9, element=link.parent),
                      lit(handles, link.parent)):
            if batch is not None:
                out.append(batch)
        return out


class LinkAxesItem(RenderItem):
    """The axis gizmo of the link being edited: the x, y, z axes of its own frame (red,
    green, blue; the free ones bright, the locked ones dim), a handle at each tip to aim
    it. Rigid with the link's parent."""

    layer = "ranges"
    name = "link axes"
    depends_on = frozenset({RIG, SELECTION, RANGES})

    def batches(self, ctx: SceneContext) -> list[Batch]:
        rig = ctx.puppet.rig
        s = ctx.layout.scale
        arms, tips = [], []
        parent = None
        for h in ctx.layout.handles_of("link_axis"):
            link = rig.links.get(h.key[0])
            if link is None:
                continue
            parent = link.parent
            color = AXIS_COLORS[h.key[1]] if h.data["free"] else tuple(
                0.35 * c for c in AXIS_COLORS[h.key[1]])
            pivot, tip = ctx.to_rest(parent, h.data["pivot"]), ctx.to_rest(parent, h.position)
            arms.append((np.array([pivot, tip]), color))
            tips.append((shapes.sphere(tip, 0.011 * s, 6, 8), color))
        if parent is None:
            return []
        return [b for b in (lines(arms, element=parent), lit(tips, parent)) if b is not None]


class MagnetsItem(RenderItem):
    """The two motion stoppers of every hand-driven element as green cubes, joined by the arc
    the element may swing through (fig. 6.12)."""

    layer = "magnets"
    name = "magnets"
    # the stoppers turn the posed element centre about the rotation point: not rigid with
    # any element, so rebuilt with the pose (a handful of cubes and arcs)
    depends_on = frozenset({RIG, POSE, MAGNETS, HAND})

    def batches(self, ctx: SceneContext) -> list[Batch]:
        s = ctx.layout.scale
        handles = ctx.layout.handles_of("magnet")
        meshes = [(shapes.cube(h.position, 0.014 * s), MAGNET_GREEN) for h in handles]
        arcs = []
        rig = ctx.puppet.rig
        for h in handles:
            if h.key[1] != 0:
                continue
            magnet = rig.element(h.key[0]).magnet
            centre, axis, rest = h.data["center"], h.data["axis"], h.data["rest"]
            angles = np.linspace(magnet.lower, magnet.upper, 12)
            arc = centre + shapes.rotate_vector(rest - centre, axis, angles)
            arcs.append((shapes.polyline_segments(arc), MAGNET_GREEN))
        out = [b for b in (lit(meshes), lines(arcs, alpha=0.8)) if b is not None]
        return out


class HandItem(RenderItem):
    """The hand model (THESIS §6.2.2): rotation point, finger curves, red fingertip spheres."""

    layer = "hand"
    name = "hand model"
    depends_on = frozenset({RIG, HAND})  # the hand model does not follow the rig pose

    def batches(self, ctx: SceneContext) -> list[Batch]:
        hand = ctx.puppet.hand
        s = ctx.layout.scale
        rp = np.asarray(hand.rotation_point, dtype=np.float64)
        grip = next(iter(ctx.layout.handles_of("rotation_point")), None)
        if grip is not None and grip.data.get("unplaced"):
            rp = grip.position  # not placed yet: shown (and grabbed) in the hull's middle
        meshes = [(shapes.sphere(rp, 0.02 * s), ROTATION_POINT)]
        curves = []
        grips = {h.key[0]: h for h in ctx.layout.handles_of("fingertip")}
        for i, tip in enumerate(np.asarray(hand.fingertips, dtype=np.float64)):
            grip = grips.get(i)
            if grip is not None and grip.data.get("unplaced"):
                # not placed yet: a smaller, paler ball fanned out above the wrist to grab
                meshes.append((shapes.sphere(grip.position, 0.014 * s),
                               tuple(0.5 + 0.5 * c for c in FINGERTIP_RED)))
                continue
            meshes.append((shapes.sphere(tip, 0.018 * s), FINGERTIP_RED))
            control = hand.curves[i] if i < len(hand.curves) else np.zeros((0, 3))
            pts = np.asarray(control) if len(control) >= 2 else np.array([rp, tip])
            curves.append((shapes.polyline_segments(shapes.catmull_rom(pts)), CURVE))
        return [b for b in (lit(meshes), lines(curves)) if b is not None]


def default_items() -> list[RenderItem]:
    """Back to front: wire and points first, gizmos last."""
    return [WireframeItem(), InnerPointsItem(), CutPlanItem(), BoundPointsItem(), BoxesItem(),
            BonesItem(),
            EffectorsItem(), InfluenceItem(), RangesItem(), LinkAxesItem(), MagnetsItem(),
            HandItem()]


def angle_in_plane(point: np.ndarray, pivot: np.ndarray, axis: np.ndarray,
                   reference: np.ndarray) -> float:
    """Signed angle of ``point`` about ``axis`` from ``reference`` (dragging a fan edge)."""
    v = np.asarray(point) - pivot
    v = v - (v @ axis) * axis
    if np.linalg.norm(v) < 1e-12:
        return 0.0
    return math.atan2(float(np.cross(reference, v) @ axis), float(reference @ v))
