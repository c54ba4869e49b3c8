"""One render item per layer of Options → Puppet Visualization (THESIS §8). An item turns the
scene (document + layout at the current pose) into a few CPU-side batches; the viewport
uploads and draws them. No Qt or GL here, so every item's geometry is testable on its own,
and an item that fails is logged and skipped by the viewport without taking the view down."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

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
    extra: dict = field(default_factory=dict)


def _colors(color, count: int) -> np.ndarray:
    return np.tile(np.asarray(color, dtype=np.float32), (count, 1))


def lit(meshes: list[tuple[shapes.Mesh, tuple]]) -> Batch | None:
    """One shaded batch from (mesh, colour) pairs."""
    if not meshes:
        return None
    pos, nrm, faces = shapes.merge([m for m, _ in meshes])
    cols = np.concatenate([_colors(c, len(m[0])) for m, c in meshes])
    return Batch("lit", pos, cols, normals=nrm, indices=faces)


def lines(segments: list[tuple[np.ndarray, tuple]], alpha: float = 1.0) -> Batch | None:
    """One line batch from (segment endpoints (2k, 3), colour) pairs."""
    segments = [(s, c) for s, c in segments if len(s)]
    if not segments:
        return None
    pos = np.concatenate([s for s, _ in segments])
    cols = np.concatenate([_colors(c, len(s)) for s, c in segments])
    return Batch("lines", pos, cols, alpha=alpha)


class RenderItem:
    """Base: ``layer`` names the session layer toggle that shows it."""

    layer = ""
    name = "item"

    def batches(self, ctx: SceneContext) -> list[Batch]:
        raise NotImplementedError


class WireframeItem(RenderItem):
    layer = "wireframe"
    name = "wireframe"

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


class InnerPointsItem(RenderItem):
    layer = "inner_points"
    name = "inner points"

    def batches(self, ctx: SceneContext) -> list[Batch]:
        pts = posed_inner_points(ctx)
        if pts is None or not len(pts):
            return []
        return [Batch("points", pts, _colors(INNER_POINT, len(pts)), point_size=4.0)]


class BoundPointsItem(RenderItem):
    """Bound points coloured by their element (a stable palette by element id)."""

    layer = "bound_points"
    name = "bound points"

    def batches(self, ctx: SceneContext) -> list[Batch]:
        pts = posed_inner_points(ctx)
        if pts is None:
            return []
        rig = ctx.puppet.rig
        chosen, colors = [], []
        for element in sorted([*rig.bones.values(), *rig.boxes.values()], key=lambda e: e.id):
            idx = np.asarray(element.bound_points, dtype=np.int64)
            idx = idx[(idx >= 0) & (idx < len(pts))]
            if idx.size:
                chosen.append(pts[idx])
                colors.append(_colors(shapes.palette_color(element.id), idx.size))
        if not chosen:
            return []
        return [Batch("points", np.concatenate(chosen), np.concatenate(colors), point_size=6.0)]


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

    def batches(self, ctx: SceneContext) -> list[Batch]:
        s = ctx.layout.scale
        meshes = []
        for bone_id, (tail, end) in ctx.layout.nodes.items():
            color = bone_color(ctx, bone_id)
            meshes.append((shapes.cylinder(tail, end, 0.011 * s), color))
            for which, p in ((0, tail), (1, end)):
                big = ctx.pending_node == (bone_id, which)
                meshes.append((shapes.sphere(p, (0.024 if big else 0.015) * s),
                               HANDLE if big else color))
        rig = ctx.puppet.rig
        for handle in ctx.layout.handles_of("pivot"):
            link = rig.links.get(handle.key[0])
            if link is None:
                continue
            color = SELECTED if handle.key[0] == ctx.selected_link else \
                stiffness_color(link.stiffness)
            meshes.append((shapes.sphere(handle.position, 0.017 * s), color))
        if ctx.preview_bone is not None:
            tail, end = ctx.preview_bone
            meshes.append((shapes.cylinder(tail, end, 0.011 * s), SELECTED))
            meshes.append((shapes.sphere(tail, 0.013 * s), SELECTED))
            meshes.append((shapes.sphere(end, 0.013 * s), SELECTED))
        batch = lit(meshes)
        return [batch] if batch is not None else []


class EffectorsItem(RenderItem):
    """Effectors and end effectors as tori around their bone; the active one blue."""

    layer = "bones"
    name = "effectors"

    def batches(self, ctx: SceneContext) -> list[Batch]:
        s = ctx.layout.scale
        meshes = [(shapes.torus(e.position, e.axis, 0.035 * s, 0.009 * s),
                   ACTIVE_BLUE if e.active else EFFECTOR) for e in ctx.layout.effectors]
        batch = lit(meshes)
        return [batch] if batch is not None else []


class InfluenceItem(RenderItem):
    """The selected bone's influence superquadric (eq. 3.1) translucent and as a wire, its six
    handles, and the points that lie beyond the bone's ends in orange (THESIS §3 warning)."""

    layer = "influence"
    name = "influence"

    def batches(self, ctx: SceneContext) -> list[Batch]:
        rig = ctx.puppet.rig
        bone_id = ctx.layout.selected_element
        if bone_id not in rig.bones:
            return []
        bone = rig.bones[bone_id]
        tail, end = ctx.layout.nodes[bone_id]
        m = ctx.layout.transforms.get(bone_id, np.eye(4))
        frame = m[:3, :3] @ bone.frame()
        region = bone.influence
        pos, nrm, faces = shapes.superquadric_surface((tail + end) / 2.0, frame,
                                                      np.asarray(region.radii), region.e,
                                                      region.n)
        color = shapes.palette_color(bone_id)
        out = [Batch("triangles", pos, _colors(color, len(pos)), indices=faces, alpha=0.28),
               Batch("lines", pos, _colors(color, len(pos)),
                     indices=shapes.mesh_edges(faces), alpha=0.55)]
        s = ctx.layout.scale
        handles = [(shapes.cube(h.position, 0.012 * s), HANDLE)
                   for h in ctx.layout.handles_of("influence")]
        batch = lit(handles)
        if batch is not None:
            out.append(batch)
        if ctx.puppet.inner_layer is not None:
            warning = region_beyond_bone(bone, ctx.puppet.inner_layer.points)
            if warning is not None and warning.points.size:
                pts = posed_inner_points(ctx)[warning.points]
                out.append(Batch("points", pts, _colors(WARNING, len(pts)), point_size=8.0))
        return out


class BoxesItem(RenderItem):
    layer = "boxes"
    name = "boxes"

    _EDGES = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7),
              (0, 4), (1, 5), (2, 6), (3, 7)]

    def batches(self, ctx: SceneContext) -> list[Batch]:
        segments = []
        boxes = dict(ctx.layout.boxes)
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
            segments.append((seg, color))
        batch = lines(segments)
        return [batch] if batch is not None else []


class RangesItem(RenderItem):
    """Joint ranges of the active chain: three fan-shaped bands per joint (XY, XZ, YZ) with a
    handle at each end, or the cone (fig. 7.2) with an axis and a rim handle."""

    layer = "ranges"
    name = "joint ranges"

    def batches(self, ctx: SceneContext) -> list[Batch]:
        rig = ctx.puppet.rig
        link_ids = sorted({h.key[0] for h in ctx.layout.handles
                           if h.kind in ("range", "cone_axis")})
        tris, rims, handles = [], [], []
        s = ctx.layout.scale
        for link_id in link_ids:
            link = rig.links[link_id]
            pivot, frame, direction, radius = link_geometry(ctx.layout, rig, link_id)
            if link.cone_axis is not None:
                axis = frame @ np.asarray(link.cone_axis, dtype=np.float64)
                axis /= max(np.linalg.norm(axis), 1e-12)
                cone_tris, rim = shapes.cone(pivot, axis, link.cone_half_angle, radius)
                tris.append((cone_tris, CONE))
                rims.append((shapes.polyline_segments(rim), CONE))
                rims.append((np.array([pivot, pivot + radius * axis]), CONE))
                continue
            for plane in PLANES:
                axis = frame[:, AXIS_OF_PLANE[plane]]
                ref = fan_reference(direction, axis, frame)
                lo, hi = link.ranges[plane]
                fan_tris, rim = shapes.fan(pivot, axis, ref, lo, hi, radius)
                tris.append((fan_tris, PLANE_COLORS[plane]))
                rims.append((np.concatenate([[pivot, rim[0]], shapes.polyline_segments(rim),
                                             [rim[-1], pivot]]), PLANE_COLORS[plane]))
        for h in ctx.layout.handles:
            if h.kind == "range":
                handles.append((shapes.sphere(h.position, 0.009 * s, 6, 8),
                                PLANE_COLORS[h.key[1]]))
            elif h.kind in ("cone_axis", "cone_rim"):
                handles.append((shapes.sphere(h.position, 0.011 * s, 6, 8), CONE))
        out = []
        if tris:
            pos = np.concatenate([t for t, _ in tris])
            cols = np.concatenate([_colors(c, len(t)) for t, c in tris])
            out.append(Batch("triangles", pos, cols, alpha=0.45))
        for batch in (lines(rims, alpha=0.9), lit(handles)):
            if batch is not None:
                out.append(batch)
        return out


class MagnetsItem(RenderItem):
    """The two motion stoppers of every hand-driven element as green cubes, joined by the arc
    the element may swing through (fig. 6.12)."""

    layer = "magnets"
    name = "magnets"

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

    def batches(self, ctx: SceneContext) -> list[Batch]:
        hand = ctx.puppet.hand
        s = ctx.layout.scale
        rp = np.asarray(hand.rotation_point, dtype=np.float64)
        meshes = [(shapes.sphere(rp, 0.02 * s), ROTATION_POINT)]
        curves = []
        for i, tip in enumerate(np.asarray(hand.fingertips, dtype=np.float64)):
            meshes.append((shapes.sphere(tip, 0.018 * s), FINGERTIP_RED))
            control = hand.curves[i] if i < len(hand.curves) else np.zeros((0, 3))
            pts = np.asarray(control) if len(control) >= 2 else np.array([rp, tip])
            curves.append((shapes.polyline_segments(shapes.catmull_rom(pts)), CURVE))
        return [b for b in (lit(meshes), lines(curves)) if b is not None]


def default_items() -> list[RenderItem]:
    """Back to front: wire and points first, gizmos last."""
    return [WireframeItem(), InnerPointsItem(), BoundPointsItem(), BoxesItem(), BonesItem(),
            EffectorsItem(), InfluenceItem(), RangesItem(), MagnetsItem(), HandItem()]


def angle_in_plane(point: np.ndarray, pivot: np.ndarray, axis: np.ndarray,
                   reference: np.ndarray) -> float:
    """Signed angle of ``point`` about ``axis`` from ``reference`` (dragging a fan edge)."""
    v = np.asarray(point) - pivot
    v = v - (v @ axis) * axis
    if np.linalg.norm(v) < 1e-12:
        return 0.0
    return math.atan2(float(np.cross(reference, v) @ axis), float(reference @ v))
