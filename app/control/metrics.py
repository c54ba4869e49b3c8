"""What the audience would see, measured per frame: the mouth's opening angle (from the hull
vertices), the glove's thumb–finger aperture, and whether the lips pass through each other.

The lip test is a fast, vectorised cousin of ``app.solver.collision.max_penetration``: for
every vertex of one lip the nearest triangles of the other lip (k nearest centroids of the
current pose) are searched and the signed distance in front of the nearest one is taken;
vertices that already touch the other lip at rest (the hinge at the back of the mouth) are
left out, as there.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from app.devices.frame import GloveFrame
from app.solver.collision import lip_triangles, side_triangles
from app.solver.triangle_intersection import count_crossings

K_NEAREST = 8
RADIUS_EDGES = 2.5  # search radius in mean edge lengths (as the collision uses)
TOLERANCE_EDGES = 0.1  # deeper than this behind the other lip counts as crossing


def aperture(frame: GloveFrame) -> float:
    """The glove's thumb–finger aperture 0 (fist) .. 1 (hand wide open): the mean of the
    thumb's and the four fingers' straightness, from the device-normalised bends."""
    b = frame.bend_norm
    return 0.5 * ((1.0 - b[0]) + (4.0 - sum(b[1:])) / 4.0)


def correlation(a: Sequence[float], b: Sequence[float]) -> float:
    """Pearson correlation of the pairs where both are finite; 0 when either series is
    constant or too short."""
    x, y = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if len(x) == len(y):
        keep = np.isfinite(x) & np.isfinite(y)
        x, y = x[keep], y[keep]
    if len(x) < 3 or len(x) != len(y) or x.std() < 1e-12 or y.std() < 1e-12:
        return 0.0
    return float(np.corrcoef(x, y)[0, 1])


def closest_points(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Closest point on triangles (a, b, c) to points p, row by row, all (m, 3) (Ericson's
    Voronoi-region method, vectorised)."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    bp = p - b
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    cp = p - c
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    denom = np.where(np.abs(va + vb + vc) < 1e-300, 1e-300, va + vb + vc)
    v, w = vb / denom, vc / denom
    out = a + ab * v[:, None] + ac * w[:, None]  # inside the face
    with np.errstate(divide="ignore", invalid="ignore"):
        # edges (checked before vertices, which win where both apply)
        m = (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        out = np.where(m[:, None], b + (c - b) * t[:, None], out)
        m = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        t = d2 / (d2 - d6)
        out = np.where(m[:, None], a + ac * t[:, None], out)
        m = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        t = d1 / (d1 - d3)
        out = np.where(m[:, None], a + ab * t[:, None], out)
    out = np.where(((d6 >= 0) & (d5 <= d6))[:, None], c, out)
    out = np.where(((d3 >= 0) & (d4 <= d3))[:, None], b, out)
    out = np.where(((d1 <= 0) & (d2 <= 0))[:, None], a, out)
    return out


def signed_gaps(vertices: np.ndarray, queries: np.ndarray, tris: np.ndarray, radius: float,
                k: int = K_NEAREST) -> np.ndarray:
    """Signed distance of each query vertex in front of the nearest triangle (outward normal)
    within ``radius``; +inf where none is that close. Non-finite vertices (a skin that blew
    up) take no part: such a query gets +inf, such a triangle is never the nearest."""
    out = np.full(len(queries), np.inf)
    if len(tris) == 0 or len(queries) == 0:
        return out
    finite = np.isfinite(vertices).all(axis=1)
    if not finite.all():
        tris = tris[finite[tris].all(axis=1)]
        keep = np.flatnonzero(finite[queries])
        if len(tris) and len(keep):
            out[keep] = _finite_gaps(vertices, queries[keep], tris, radius, k)
        return out
    return _finite_gaps(vertices, queries, tris, radius, k)


def _finite_gaps(vertices: np.ndarray, queries: np.ndarray, tris: np.ndarray, radius: float,
                 k: int) -> np.ndarray:
    """:func:`signed_gaps` where every query vertex and triangle corner is finite."""
    out = np.full(len(queries), np.inf)
    a, b, c = (vertices[tris[:, j]] for j in range(3))
    centroid = (a + b + c) / 3.0
    tree = cKDTree(centroid)
    # no centroid within radius + the largest centroid-to-corner span: no triangle that close
    span = float(np.sqrt(np.max([((x - centroid) ** 2).sum(1).max() for x in (a, b, c)])))
    near, _ = tree.query(vertices[queries], k=1, distance_upper_bound=radius + span)
    sel = np.flatnonzero(np.isfinite(near))
    if sel.size == 0:
        return out
    k = min(k, len(tris))
    p = vertices[queries[sel]]
    _, idx = tree.query(p, k=k)
    idx = idx.reshape(len(sel), k)
    found = np.full(len(sel), np.inf)
    best_d = np.full(len(sel), np.inf)
    for j in range(k):
        t = idx[:, j]
        q = closest_points(p, a[t], b[t], c[t])
        d = np.linalg.norm(p - q, axis=1)
        n = np.cross(b[t] - a[t], c[t] - a[t])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
        s = np.einsum("ij,ij->i", p - q, n)
        better = (d < best_d) & (d < radius)
        best_d = np.where(better, d, best_d)
        found = np.where(better, s, found)
    out[sel] = found
    return out


@dataclass(eq=False)
class _Direction:
    queries: np.ndarray
    tris: np.ndarray


class LipCrossingTest:
    """Per frame: the deepest pass-through of one lip behind the other (0 = none)."""

    def __init__(self, rest_vertices: np.ndarray, faces: np.ndarray,
                 sides: Sequence[tuple[np.ndarray, np.ndarray]],
                 radius: float | None = None, tolerance: float | None = None) -> None:
        rest = np.asarray(rest_vertices, dtype=np.float64)
        faces = np.asarray(faces, dtype=np.int64)
        all_tris = [side_triangles(faces, m) for pair in sides for m in pair]
        tris = np.vstack(all_tris) if all_tris else np.zeros((0, 3), np.int64)
        edge = (float(np.linalg.norm(rest[tris] - rest[np.roll(tris, 1, axis=1)], axis=2)
                      .mean()) if len(tris) else 0.0)
        self.radius = RADIUS_EDGES * edge if radius is None else float(radius)
        self.tolerance = TOLERANCE_EDGES * edge if tolerance is None else float(tolerance)
        self.directions: list[_Direction] = []
        for mask_a, mask_b in sides:
            for mine, other in ((mask_a, mask_b), (mask_b, mask_a)):
                t = side_triangles(faces, other)
                q = np.flatnonzero(mine)
                q = q[signed_gaps(rest, q, t, self.radius) > 1e-9]  # skip the hinge
                self.directions.append(_Direction(q, t))

    def penetration(self, vertices: np.ndarray) -> float:
        worst = 0.0
        for d in self.directions:
            gap = signed_gaps(vertices, d.queries, d.tris, self.radius)
            finite = gap[np.isfinite(gap)]
            if finite.size:
                worst = max(worst, float(-finite.min()))
        return worst

    def crosses(self, vertices: np.ndarray) -> bool:
        return self.penetration(vertices) > self.tolerance


class LipIntersections:
    """Exact (issue 13): per frame, how many triangles of one lip pass through a triangle of
    the other (triangle–triangle crossings, see ``app.solver.triangle_intersection``), summed
    over the puppet's lip pairs; ``rest`` is the count in the rest pose (0 for a clean mesh).
    Each lip is its whole surface (``lip_triangles``), inner mouth faces included."""

    def __init__(self, rest_vertices: np.ndarray, faces: np.ndarray,
                 sides: Sequence[tuple[np.ndarray, np.ndarray]]) -> None:
        faces = np.asarray(faces, dtype=np.int64)
        self.pairs = [(lip_triangles(faces, a, b), lip_triangles(faces, b, a))
                      for a, b in sides]
        self.rest = self.count(np.asarray(rest_vertices, dtype=np.float64))

    def count(self, vertices: np.ndarray) -> int:
        """Crossing pairs now; a frame with non-finite vertices counts none (it is never
        shown: the skin puts its last good state back)."""
        if not np.isfinite(vertices).all():
            return 0
        return sum(count_crossings(vertices, upper, lower) for upper, lower in self.pairs)


class MouthGauge:
    """The mouth's opening angle as the audience sees it: the angle, about the hinge axis at
    the hand's rotation point, between the centroids of the two lips' front vertices (those
    near the fingertips that drive them), relative to rest; positive = open."""

    def __init__(self, rest_vertices: np.ndarray, pivot: np.ndarray, axis: np.ndarray,
                 upper: np.ndarray, lower: np.ndarray, sign: float = 1.0) -> None:
        """``upper``/``lower``: (n,) bool vertex masks of the two lips' fronts; ``sign``
        flips the result so opening is positive."""
        self.pivot = np.asarray(pivot, dtype=np.float64)
        self.axis = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
        self.upper, self.lower = np.flatnonzero(upper), np.flatnonzero(lower)
        self.sign = sign
        self.rest = 0.0
        self.rest = self.angle(rest_vertices)

    def _polar(self, point: np.ndarray) -> float:
        v = point - self.pivot
        v = v - self.axis * (v @ self.axis)
        ref = np.cross(self.axis, [1.0, 0.0, 0.0])
        if np.linalg.norm(ref) < 1e-6:
            ref = np.cross(self.axis, [0.0, 1.0, 0.0])
        ref /= np.linalg.norm(ref)
        return float(np.arctan2(np.cross(ref, v) @ self.axis, ref @ v))

    def angle(self, vertices: np.ndarray) -> float:
        if len(self.upper) == 0 or len(self.lower) == 0:
            return 0.0
        v = np.asarray(vertices, dtype=np.float64)
        up = self._polar(v[self.upper].mean(axis=0))
        lo = self._polar(v[self.lower].mean(axis=0))
        d = (lo - up + np.pi) % (2 * np.pi) - np.pi
        return self.sign * d - self.rest
