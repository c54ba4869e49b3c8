"""Picking by ray casting (no Qt): a ray from a pixel through the camera's matrices, and the
nearest bone node, bone, effector torus, gizmo handle or hull point along it.

A ray carries its own tolerance cone: the distance, at each depth, to the ray through the
neighbouring pixels, so "within 6 pixels" means the same on screen in perspective and
orthographic views and at any zoom."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.widgets.scene.layout import SceneLayout

PICK_PIXELS = 7.0

# what wins when several things lie under the cursor: small handles before big shapes
PRIORITY = {"influence": 0, "range": 0, "cone_axis": 0, "cone_rim": 0, "magnet": 0,
            "rotation_point": 0, "fingertip": 0, "link_axis": 0, "effector_turn": 0,
            "box_face": 0, "box_turn": 0, "effector": 1, "node": 2, "pivot": 3, "bone": 4,
            "box": 5}


@dataclass
class Ray:
    origin: np.ndarray
    direction: np.ndarray  # unit
    radius0: float = 0.0  # pick tolerance at t = 0 (world units)
    slope: float = 0.0  # its growth per unit of t

    def at(self, t: float) -> np.ndarray:
        return self.origin + t * self.direction

    def tolerance(self, t: float | np.ndarray) -> float | np.ndarray:
        return self.radius0 + self.slope * np.maximum(t, 0.0)


@dataclass
class Hit:
    kind: str  # a handle kind, "effector", "node", "bone", "box" or "hull"
    key: tuple  # node: (bone, 0 tail / 1 end); bone/box/effector: (id,); handle: its key
    t: float  # distance along the ray
    point: np.ndarray  # the picked thing's position (the grabbed point)
    miss: float = 0.0  # how far the ray passes from where it is grabbed (world units)


def _unproject(inverse: np.ndarray, ndc: np.ndarray) -> np.ndarray:
    p = inverse @ np.append(ndc, 1.0)
    return p[:3] / p[3]


def _line(inverse: np.ndarray, x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
    near = _unproject(inverse, np.array([x, y, -1.0]))
    far = _unproject(inverse, np.array([x, y, 1.0]))
    return near, far


def ray_from_pixel(view: np.ndarray, projection: np.ndarray, x: float, y: float,
                   width: float, height: float, pixels: float = PICK_PIXELS) -> Ray:
    """The ray through widget pixel (x, y) (origin top-left), starting on the near plane,
    with a tolerance of ``pixels`` on screen."""
    inverse = np.linalg.inv(np.asarray(projection) @ np.asarray(view))
    to_ndc = np.array([2.0 / max(width, 1.0), 2.0 / max(height, 1.0)])
    ndc = np.array([x * to_ndc[0] - 1.0, 1.0 - y * to_ndc[1]])
    near, far = _line(inverse, *ndc)
    near2, far2 = _line(inverse, ndc[0] + pixels * to_ndc[0], ndc[1])
    length = float(np.linalg.norm(far - near))
    direction = (far - near) / length
    r0 = float(np.linalg.norm(near2 - near))
    r1 = float(np.linalg.norm(far2 - far))
    return Ray(near, direction, r0, (r1 - r0) / length)


def point_hits(ray: Ray, points: np.ndarray, extra: float | np.ndarray = 0.0
               ) -> tuple[np.ndarray, np.ndarray]:
    """(t, miss distance minus tolerance) of each point; a point is hit when the second is
    <= 0. ``extra`` widens the target (a sphere's radius)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    rel = p - ray.origin
    t = rel @ ray.direction
    miss = np.linalg.norm(rel - t[:, None] * ray.direction, axis=1)
    return t, miss - ray.tolerance(t) - extra


def nearest_point(ray: Ray, points: np.ndarray, extra: float | np.ndarray = 0.0
                  ) -> tuple[int, float] | None:
    """Index and t of the nearest point (along the ray) within tolerance, or None."""
    if len(points) == 0:
        return None
    t, slack = point_hits(ray, points, extra)
    ok = np.flatnonzero((slack <= 0.0) & (t > 0.0))
    if ok.size == 0:
        return None
    best = ok[np.argmin(t[ok])]
    return int(best), float(t[best])


def segment_hit(ray: Ray, a: np.ndarray, b: np.ndarray) -> tuple[float, np.ndarray] | None:
    """t and point of the segment ab's closest approach to the ray, when within tolerance."""
    u, v = ray.direction, np.asarray(b, np.float64) - np.asarray(a, np.float64)
    w = ray.origin - a
    vv, uv = v @ v, u @ v
    denom = vv - uv * uv  # u is unit
    if vv < 1e-18 or denom < 1e-12:  # a point, or parallel: take the segment's start
        s = 0.0
    else:
        s = float(np.clip(((v @ w) - uv * (u @ w)) / denom, 0.0, 1.0))
    point = a + s * v
    t = float((point - ray.origin) @ u)
    miss = float(np.linalg.norm(point - ray.at(t)))
    if t <= 0.0 or miss > ray.tolerance(t):
        return None
    return t, point


def ray_triangles(ray: Ray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Sorted t of every crossing of the ray with the triangles (Möller–Trumbore, vectorised)."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    if len(f) == 0:
        return np.zeros(0)
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    e1, e2 = b - a, c - a
    p = np.cross(ray.direction, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-14
    inv = np.zeros_like(det)
    inv[ok] = 1.0 / det[ok]
    s = ray.origin - a
    uu = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    vv = (q @ ray.direction) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (uu >= 0.0) & (vv >= 0.0) & (uu + vv <= 1.0) & (t > 0.0)
    return np.sort(t[hit])


def hull_span(ray: Ray, vertices: np.ndarray, faces: np.ndarray
              ) -> tuple[float, float] | None:
    """(entry, exit) t of the first part of the hull the ray passes through: the first
    crossing and the one after it (a ray through the lip leaves it before it would reach the
    back of the head), or None when the ray misses the hull. A ray that only grazes one
    triangle enters and leaves at the same t."""
    ts = ray_triangles(ray, vertices, faces)
    if ts.size == 0:
        return None
    # a ray through an edge or a vertex crosses every triangle there at the same t: one
    # crossing, not an entry and an exit
    eps = 1e-9 * max(1.0, float(np.ptp(np.asarray(vertices), axis=0).max(initial=0.0)))
    ts = ts[np.concatenate([[True], np.diff(ts) > eps])]
    return float(ts[0]), float(ts[1] if ts.size > 1 else ts[0])


def hull_depth(ray: Ray, vertices: np.ndarray, faces: np.ndarray) -> float | None:
    """t halfway between where the ray enters and leaves the hull (:func:`hull_span`): a point
    inside the puppet under the cursor (where new bones and boxes belong), or None when the
    ray misses it."""
    span = hull_span(ray, vertices, faces)
    return None if span is None else 0.5 * (span[0] + span[1])


def box_span(ray: Ray, centre: np.ndarray, rot: np.ndarray, half: np.ndarray
             ) -> tuple[float, float] | None:
    """(entry, exit) t of the ray through a box (slab test in the box's frame), or None."""
    o = rot.T @ (ray.origin - centre)
    d = rot.T @ ray.direction
    lo, hi = -np.inf, np.inf
    for i in range(3):
        if abs(d[i]) < 1e-12:
            if abs(o[i]) > half[i]:
                return None
            continue
        a, b = (-half[i] - o[i]) / d[i], (half[i] - o[i]) / d[i]
        lo, hi = max(lo, min(a, b)), min(hi, max(a, b))
    if lo > hi or hi < 0.0:
        return None
    return float(max(lo, 0.0)), float(hi)


def plane_t(ray: Ray, point: np.ndarray, normal: np.ndarray) -> float | None:
    """t where the ray meets the plane through ``point`` with ``normal``."""
    denom = float(ray.direction @ normal)
    if abs(denom) < 1e-12:
        return None
    return float((np.asarray(point) - ray.origin) @ normal / denom)


def closest_on_line(ray: Ray, point: np.ndarray, direction: np.ndarray) -> float:
    """Parameter s of the point point + s·direction closest to the ray (dragging a handle along
    its axis)."""
    d = np.asarray(direction, np.float64)
    d = d / max(np.linalg.norm(d), 1e-12)
    w = np.asarray(point, np.float64) - ray.origin
    b = float(ray.direction @ d)
    denom = 1.0 - b * b
    if denom < 1e-9:
        return 0.0
    return float((b * (ray.direction @ w) - d @ w) / denom)


def pick(layout: SceneLayout, ray: Ray, kinds: set[str] | None = None,
         node_radius: float = 0.0, exclude: set[int] = frozenset(),
         handle_radius: float | None = None) -> Hit | None:
    """The thing under the ray: among everything within tolerance, the highest
    :data:`PRIORITY` class, then the nearest. ``kinds`` limits what may be picked; nodes and
    bones of the ``exclude`` elements are passed over (the second node of a Shift-link lies
    on the first bone's node). ``handle_radius`` widens the gizmo handles (default: as the
    nodes)."""
    hits: list[Hit] = []

    def allowed(kind: str) -> bool:
        return kinds is None or kind in kinds

    for handle in layout.handles:
        if not allowed(handle.kind):
            continue
        found = nearest_point(ray, handle.position[None, :],
                              node_radius if handle_radius is None else handle_radius)
        if found is not None:
            hits.append(Hit(handle.kind, handle.key, found[1], handle.position,
                            _miss(ray, handle.position, found[1])))
    if allowed("effector") and layout.effectors:
        found_eff = [(e, nearest_point(ray, e.position[None, :], 0.05 * layout.scale))
                     for e in layout.effectors]
        for eff, found in found_eff:
            if found is not None:
                hits.append(Hit("effector", (eff.element_id,), found[1], eff.position,
                                _miss(ray, eff.position, found[1])))
    if allowed("node"):
        # a node is grabbed at its grip: where several nodes meet at a joint each bone's grip
        # sits a little way along its own bone, so every one of them can be chosen
        for bone_id, (tail, end) in layout.nodes.items():
            if bone_id in exclude:
                continue
            for which, p in ((0, tail), (1, end)):
                grip = layout.node_grips.get((bone_id, which), p)
                found = nearest_point(ray, grip[None, :], node_radius)
                if found is not None:
                    hits.append(Hit("node", (bone_id, which), found[1], p,
                                    _miss(ray, grip, found[1])))
    if allowed("bone"):
        for bone_id, (tail, end) in layout.nodes.items():
            seg = segment_hit(ray, tail, end)
            if seg is not None:
                hits.append(Hit("bone", (bone_id,), seg[0], seg[1]))
    if allowed("box"):
        for box_id, (centre, rot, half) in layout.boxes.items():
            t = _box_t(ray, centre, rot, half)
            if t is not None:
                hits.append(Hit("box", (box_id,), t, ray.at(t)))
    if not hits:
        return None
    # the small things (handles, effectors, nodes) lie close together — an influence handle
    # along the bone sits just past its end node: the one nearest the cursor on screen wins,
    # the class only breaks a tie; they all go before joints, bones and boxes
    small = [h for h in hits if PRIORITY.get(h.kind, 9) <= PRIORITY["node"]]
    if small:
        unit = float(ray.tolerance(min(h.t for h in small))) * 0.05 or 1e-12
        return min(small, key=lambda h: (round(h.miss / unit), PRIORITY.get(h.kind, 9), h.t))
    return min(hits, key=lambda h: (PRIORITY.get(h.kind, 9), h.t))


def _miss(ray: Ray, point: np.ndarray, t: float) -> float:
    return float(np.linalg.norm(np.asarray(point, dtype=np.float64) - ray.at(t)))


def _box_t(ray: Ray, centre: np.ndarray, rot: np.ndarray, half: np.ndarray) -> float | None:
    """Where the ray enters the box (0 when it starts inside), or None."""
    span = box_span(ray, centre, rot, half)
    return None if span is None else span[0]
