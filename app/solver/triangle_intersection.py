"""Exact triangle–triangle intersection counts (issue 13: "an exact lip metric").

Two triangles cross when an edge of one passes through the other: the segment's ends lie
strictly on opposite sides of the other triangle's plane, and the segment's line passes
strictly inside its three edges (signs of orientation determinants). Touching, coplanar and
degenerate contacts count as no crossing, so a rest pose whose lips merely meet gives 0.
Pairs of triangles that share a vertex are neighbours on the surface, not a fold, and are
left out, as mesh self-intersection checks usually do.

The broad phase is a uniform grid of cells about two triangles wide: each triangle of the first
set meets only the second set's triangles whose boxes share a cell with its own.
:func:`crossing_pairs` is the numba kernel's caller; :func:`crossing_pairs_reference` the plain
numpy twin the tests compare it with.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _orient(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz):
    """Sign-carrying volume of (a, b, c, d): > 0 when d is above the plane abc."""
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    wx, wy, wz = dx - ax, dy - ay, dz - az
    return (ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx))


@njit(cache=True)
def _segment_crosses(v, p, q, a, b, c):
    """Segment v[p]v[q] passes strictly through triangle v[a]v[b]v[c]."""
    sp = _orient(v[a, 0], v[a, 1], v[a, 2], v[b, 0], v[b, 1], v[b, 2],
                 v[c, 0], v[c, 1], v[c, 2], v[p, 0], v[p, 1], v[p, 2])
    sq = _orient(v[a, 0], v[a, 1], v[a, 2], v[b, 0], v[b, 1], v[b, 2],
                 v[c, 0], v[c, 1], v[c, 2], v[q, 0], v[q, 1], v[q, 2])
    if not ((sp > 0.0 and sq < 0.0) or (sp < 0.0 and sq > 0.0)):
        return False
    s1 = _orient(v[p, 0], v[p, 1], v[p, 2], v[q, 0], v[q, 1], v[q, 2],
                 v[a, 0], v[a, 1], v[a, 2], v[b, 0], v[b, 1], v[b, 2])
    s2 = _orient(v[p, 0], v[p, 1], v[p, 2], v[q, 0], v[q, 1], v[q, 2],
                 v[b, 0], v[b, 1], v[b, 2], v[c, 0], v[c, 1], v[c, 2])
    s3 = _orient(v[p, 0], v[p, 1], v[p, 2], v[q, 0], v[q, 1], v[q, 2],
                 v[c, 0], v[c, 1], v[c, 2], v[a, 0], v[a, 1], v[a, 2])
    return (s1 > 0.0 and s2 > 0.0 and s3 > 0.0) or (s1 < 0.0 and s2 < 0.0 and s3 < 0.0)


@njit(cache=True)
def _triangles_cross(v, t, u):
    for k in range(3):
        if _segment_crosses(v, t[k], t[(k + 1) % 3], u[0], u[1], u[2]):
            return True
        if _segment_crosses(v, u[k], u[(k + 1) % 3], t[0], t[1], t[2]):
            return True
    return False


@njit(cache=True)
def _cell_range(lo, hi, origin, size, dims, t):
    out = np.empty(6, np.int64)
    for c in range(3):
        a = int((lo[t, c] - origin[c]) / size)
        b = int((hi[t, c] - origin[c]) / size)
        out[c] = min(max(a, 0), dims[c] - 1)
        out[3 + c] = min(max(b, 0), dims[c] - 1)
    return out


@njit(cache=True)
def _grid(lo, hi, origin, size, dims):
    """Compressed rows of a uniform grid: cell -> the triangles whose box overlaps it."""
    cells = dims[0] * dims[1] * dims[2]
    count = np.zeros(cells + 1, np.int64)
    for t in range(lo.shape[0]):
        r = _cell_range(lo, hi, origin, size, dims, t)
        for x in range(r[0], r[3] + 1):
            for y in range(r[1], r[4] + 1):
                for z in range(r[2], r[5] + 1):
                    count[(x * dims[1] + y) * dims[2] + z + 1] += 1
    for c in range(cells):
        count[c + 1] += count[c]
    fill = count[:-1].copy()
    members = np.empty(count[cells], np.int64)
    for t in range(lo.shape[0]):
        r = _cell_range(lo, hi, origin, size, dims, t)
        for x in range(r[0], r[3] + 1):
            for y in range(r[1], r[4] + 1):
                for z in range(r[2], r[5] + 1):
                    cell = (x * dims[1] + y) * dims[2] + z
                    members[fill[cell]] = t
                    fill[cell] += 1
    return count, members


@njit(cache=True)
def _crossing_pairs_kernel(v, ta, tb, lo_a, hi_a, lo_b, hi_b, origin, size, dims, same,
                           out, limit):
    """Fill ``out`` (limit, 2) with crossing (a, b) pairs; returns how many there are (it may
    exceed ``limit``: then only the first ``limit`` are written). A pair is tested only in the
    cell holding the low corner of its two boxes' overlap, so once."""
    start, members = _grid(lo_b, hi_b, origin, size, dims)
    found = 0
    low = np.empty(3)
    for i in range(ta.shape[0]):
        r = _cell_range(lo_a, hi_a, origin, size, dims, i)
        for x in range(r[0], r[3] + 1):
            for y in range(r[1], r[4] + 1):
                for z in range(r[2], r[5] + 1):
                    cell = (x * dims[1] + y) * dims[2] + z
                    for s in range(start[cell], start[cell + 1]):
                        j = members[s]
                        if same and j <= i:
                            continue
                        if (hi_b[j, 0] < lo_a[i, 0] or lo_b[j, 0] > hi_a[i, 0]
                                or hi_b[j, 1] < lo_a[i, 1] or lo_b[j, 1] > hi_a[i, 1]
                                or hi_b[j, 2] < lo_a[i, 2] or lo_b[j, 2] > hi_a[i, 2]):
                            continue
                        for c in range(3):
                            low[c] = max(lo_a[i, c], lo_b[j, c])
                        home = True
                        for c, at in ((0, x), (1, y), (2, z)):
                            k = min(max(int((low[c] - origin[c]) / size), 0), dims[c] - 1)
                            if k != at:
                                home = False
                        if not home:
                            continue
                        shared = False
                        for p in range(3):
                            for q in range(3):
                                if ta[i, p] == tb[j, q]:
                                    shared = True
                        if shared:
                            continue
                        if _triangles_cross(v, ta[i], tb[j]):
                            if found < limit:
                                out[found, 0] = i
                                out[found, 1] = j
                            found += 1
    return found


MAX_CELLS = 1 << 21  # the grid's cell count is capped: beyond, cells grow instead


def _boxes(vertices: np.ndarray, tris: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    corners = vertices[tris]  # (T, 3, 3)
    return corners.min(axis=1), corners.max(axis=1)


def _grid_shape(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
    """Origin, cell size (about two typical triangles) and cells per axis."""
    origin = lo.min(axis=0)
    extent = np.maximum(hi.max(axis=0) - origin, 1e-12)
    size = max(2.0 * float(np.median((hi - lo).max(axis=1))), float(extent.max()) * 1e-6)
    while np.prod(np.ceil(extent / size) + 1) > MAX_CELLS:
        size *= 1.5
    dims = (np.floor(extent / size) + 1).astype(np.int64)
    return origin, size, dims


def crossing_pairs(vertices: np.ndarray, tris_a: np.ndarray, tris_b: np.ndarray | None = None,
                   limit: int = 100_000) -> np.ndarray:
    """(K, 2) index pairs (into ``tris_a``, ``tris_b``) of triangles that cross, at most
    ``limit`` of them. ``tris_b`` None: the self-intersections of ``tris_a`` (each pair once,
    i < j). Non-finite vertices are the caller's to refuse (a NaN never crosses)."""
    v = np.ascontiguousarray(vertices, dtype=np.float64)
    ta = np.ascontiguousarray(tris_a, dtype=np.int64).reshape(-1, 3)
    same = tris_b is None
    tb = ta if same else np.ascontiguousarray(tris_b, dtype=np.int64).reshape(-1, 3)
    if len(ta) == 0 or len(tb) == 0:
        return np.zeros((0, 2), np.int64)
    lo_a, hi_a = _boxes(v, ta)
    lo_b, hi_b = (lo_a, hi_a) if same else _boxes(v, tb)
    if not (np.isfinite(lo_a).all() and np.isfinite(lo_b).all()
            and np.isfinite(hi_a).all() and np.isfinite(hi_b).all()):
        raise ValueError("vertices must be finite to count crossings")
    origin, size, dims = _grid_shape(np.vstack([lo_a, lo_b]), np.vstack([hi_a, hi_b]))
    out = np.zeros((min(limit, len(ta) * len(tb)), 2), np.int64)
    found = _crossing_pairs_kernel(v, ta, tb, lo_a, hi_a, lo_b, hi_b, origin, size, dims,
                                   same, out, len(out))
    return out[:min(found, len(out))].copy()


def count_crossings(vertices: np.ndarray, tris_a: np.ndarray,
                    tris_b: np.ndarray | None = None) -> int:
    """How many triangle pairs cross (see :func:`crossing_pairs`)."""
    return len(crossing_pairs(vertices, tris_a, tris_b))


# -- numpy reference -------------------------------------------------------------------------


def _orient_np(a, b, c, d):
    return np.einsum("...i,...i->...", np.cross(b - a, c - a), d - a)


def _segments_cross_np(p, q, a, b, c):
    sp, sq = _orient_np(a, b, c, p), _orient_np(a, b, c, q)
    sides = ((sp > 0) & (sq < 0)) | ((sp < 0) & (sq > 0))
    s1, s2, s3 = _orient_np(p, q, a, b), _orient_np(p, q, b, c), _orient_np(p, q, c, a)
    inside = ((s1 > 0) & (s2 > 0) & (s3 > 0)) | ((s1 < 0) & (s2 < 0) & (s3 < 0))
    return sides & inside


def crossing_pairs_reference(vertices: np.ndarray, tris_a: np.ndarray,
                             tris_b: np.ndarray | None = None) -> np.ndarray:
    """Twin of :func:`crossing_pairs`: every pair tested, no broad phase (small inputs)."""
    v = np.asarray(vertices, dtype=np.float64)
    ta = np.asarray(tris_a, dtype=np.int64).reshape(-1, 3)
    same = tris_b is None
    tb = ta if same else np.asarray(tris_b, dtype=np.int64).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(len(ta)), np.arange(len(tb)), indexing="ij")
    i, j = i.ravel(), j.ravel()
    if same:
        keep = j > i
        i, j = i[keep], j[keep]
    shared = (ta[i][:, :, None] == tb[j][:, None, :]).any(axis=(1, 2))
    i, j = i[~shared], j[~shared]
    t, u = v[ta[i]], v[tb[j]]
    hit = np.zeros(len(i), dtype=bool)
    for k in range(3):
        k2 = (k + 1) % 3
        hit |= _segments_cross_np(t[:, k], t[:, k2], u[:, 0], u[:, 1], u[:, 2])
        hit |= _segments_cross_np(u[:, k], u[:, k2], t[:, 0], t[:, 1], t[:, 2])
    return np.column_stack([i[hit], j[hit]]).astype(np.int64)
