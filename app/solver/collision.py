"""Lip collision (THESIS §6.2.2): upper and lower lip never pass through each other.

Each side of a mouth is the set of hull vertices its connection holds (weight ≥ 0.5) and the
triangles among them. Every sub-step, each vertex of one side is kept at least a small margin
in front of the other side's surface (point–triangle proximity with a spatial hash, see
``skin_kernels.collide_kernel``); vertex and triangle share the correction by inverse mass.
Vertices that already touch the other side at rest (where the jaws join at the back of the
mouth) are left out, and near-touching ones get a margin of at most half their rest gap, so
the rest pose needs no correction. The magnets, not the collision, stop the jaws early.
"""

from __future__ import annotations

import itertools

import numpy as np

from app.model.rig import Rig
from app.solver.skin import CollisionSet, PuppetSkin
from app.solver.skin_reference import closest_on_triangles

RADIUS_EDGES = 2.5  # search radius in mean edge lengths of the lip triangles
MARGIN_EDGES = 0.25  # wanted clearance in mean edge lengths


def lip_pairs_from_rig(rig: Rig) -> list[tuple[int, int]]:
    """Connections that collide with each other: every pair of hand-driven (extern control)
    connections, i.e. the jaws of a mouth (the frog: upper lip 1, lower lip 2)."""
    driven = sorted(c.id for c in rig.connections.values() if c.extern_control)
    return list(itertools.combinations(driven, 2))


def side_triangles(faces: np.ndarray, mask: np.ndarray) -> np.ndarray:
    f = np.asarray(faces, dtype=np.int64)
    return f[np.all(mask[f], axis=1)]


def _mean_edge(vertices: np.ndarray, tris: np.ndarray) -> float:
    if len(tris) == 0:
        return 0.0
    e = np.linalg.norm(vertices[tris] - vertices[np.roll(tris, 1, axis=1)], axis=2)
    return float(e.mean())


def signed_clearance(vertices: np.ndarray, queries: np.ndarray, tris: np.ndarray,
                     radius: float) -> np.ndarray:
    """For each query vertex: signed distance in front of the nearest triangle (along its
    outward normal) when one lies within ``radius``, else +inf. Negative = passed through."""
    out = np.full(len(queries), np.inf)
    if len(tris) == 0:
        return out
    a, b, c = (np.ascontiguousarray(vertices[tris[:, k]].T) for k in range(3))
    normal = np.cross((b - a).T, (c - a).T)
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    for q, v in enumerate(queries):
        p = vertices[v]
        near = np.all((p[:, None] >= np.minimum(np.minimum(a, b), c) - radius)
                      & (p[:, None] <= np.maximum(np.maximum(a, b), c) + radius), axis=0)
        cand = np.flatnonzero(near)
        if cand.size == 0:
            continue
        closest, _, _, _ = closest_on_triangles(p, a[:, cand], b[:, cand], c[:, cand])
        d = ((p[:, None] - closest) ** 2).sum(0)
        ok = d < radius * radius
        if not ok.any():
            continue
        k = np.flatnonzero(ok)[np.argmin(d[ok])]
        out[q] = float((p - closest[:, k]) @ normal[cand[k]])
    return out


def build_lip_collision(skin: PuppetSkin, rest_vertices: np.ndarray, faces: np.ndarray,
                        sides: list[tuple[np.ndarray, np.ndarray]],
                        radius: float | None = None,
                        margin: float | None = None) -> CollisionSet:
    """Collision set for mouths given as pairs of vertex masks (side a, side b)."""
    verts = np.asarray(rest_vertices, dtype=np.float64)
    queries, qcode, margins, tris, tcode = [], [], [], [], []
    all_tris = [side_triangles(faces, m) for pair in sides for m in pair]
    edge = _mean_edge(verts, np.vstack(all_tris)) if all_tris else 0.0
    radius = RADIUS_EDGES * edge if radius is None else float(radius)
    margin = MARGIN_EDGES * edge if margin is None else float(margin)
    for p, (mask_a, mask_b) in enumerate(sides):
        side_tris = [side_triangles(faces, mask_a), side_triangles(faces, mask_b)]
        for s, mask in enumerate((mask_a, mask_b)):
            vs = np.flatnonzero(mask)
            other = side_tris[1 - s]
            rest_gap = signed_clearance(verts, vs, other, radius)
            keep = rest_gap > 1e-9  # touching at rest: part of the hinge, not a lip face
            queries.append(vs[keep])
            margins.append(np.minimum(margin, 0.5 * rest_gap[keep]))
            qcode.append(np.full(int(keep.sum()), 2 * p + s))
            tris.append(side_tris[s])
            tcode.append(np.full(len(side_tris[s]), 2 * p + s))
    if not queries:
        return CollisionSet()
    hull = skin.hull
    return CollisionSet(
        queries=np.ascontiguousarray(hull[np.concatenate(queries)]),
        qcode=np.ascontiguousarray(np.concatenate(qcode), dtype=np.int64),
        margins=np.ascontiguousarray(np.concatenate(margins), dtype=np.float64),
        tris=np.ascontiguousarray(hull[np.vstack(tris)], dtype=np.int64).reshape(-1, 3),
        tcode=np.ascontiguousarray(np.concatenate(tcode), dtype=np.int64),
        radius=radius,
    )


def max_penetration(vertices: np.ndarray, rest_vertices: np.ndarray, faces: np.ndarray,
                    mask_a: np.ndarray, mask_b: np.ndarray, radius: float) -> float:
    """Deepest pass-through of one lip's vertices behind the other lip's surface, over both
    directions (0 when they never cross); vertices touching the other side at rest (the
    hinge) are not lip faces and are skipped."""
    verts = np.asarray(vertices, dtype=np.float64)
    worst = 0.0
    for mine, other in ((mask_a, mask_b), (mask_b, mask_a)):
        tris = side_triangles(faces, other)
        vs = np.flatnonzero(mine)
        vs = vs[signed_clearance(np.asarray(rest_vertices, np.float64), vs, tris, radius) > 1e-9]
        gap = signed_clearance(verts, vs, tris, radius)
        if np.isfinite(gap).any():
            worst = max(worst, float(-gap[np.isfinite(gap)].min()))
    return worst
