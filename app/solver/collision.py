"""Lip collision (THESIS §6.2.2): upper and lower lip never pass through each other.

Each side of a mouth is the set of hull vertices its connection holds (weight ≥ 0.5).
Between the two sides lies a **separating surface**: the rest pose's mid-surface of the mouth
(midpoints of facing points of the two lips, fitted over the region where they face each
other), triangulated over a coarse grid. Each of its nodes is a fixed blend of the inner mass
points of both lips (half from each side by default), so the surface is carried along with the
blended rig motion of both jaws: bones, hand-in-puppet rotations and FFD alike. Every sub-step
each lip vertex over the surface's footprint is projected back to its own side (plus a small
margin) — a half-space projection, so any depth of push is undone, the cost is O(mouth
vertices) with no search, and the two sides can never cross where the surface is. Vertices
that touch the surface at rest (the hinge at the back of the mouth) are left out, and
near-touching ones get a margin of at most half their rest gap, so the rest pose needs no
correction. The magnets, not the collision, stop the jaws early.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
from scipy.spatial import Delaunay, cKDTree

from app.model.hand import FingerObject
from app.model.rig import Rig
from app.solver.skin import CollisionSet, PuppetSkin
from app.solver.skin_reference import closest_on_triangles

RADIUS_EDGES = 2.5  # max_penetration's search radius in mean edge lengths (kept for callers)
MARGIN_EDGES = 0.25  # wanted clearance from the surface, in median hull edge lengths
SAMPLE_EDGES = 2.0  # lip faces are sampled this many median edge lengths apart
MAX_SUBDIVISION = 24  # per triangle and edge: a sliver spanning the mouth gets this many
REACH_FRACTION = 0.15  # facing points at most this fraction of the mouth's size apart
FACING_COS = 0.5  # both normals within 60° of the line joining the two points
GRID_CELLS = 24  # the surface's nodes: one per cell of this grid over the footprint
UPPER_SHARE = 0.5  # how much of the surface's motion comes from side a (the rest from b)
RING_GROWTH = 3  # vertices this many edge rings around a lip are kept on their side too
KEEP_FRACTION = 0.5  # a lip vertex keeps at least this fraction of its rest distance to it


def lip_pairs_from_rig(rig: Rig, fingers: Sequence[FingerObject] = ()
                       ) -> list[tuple[int, int]]:
    """Connections that collide with each other: every pair of hand-driven connections, i.e.
    the jaws of a mouth (the frog: upper lip 1, lower lip 2). A connection is hand-driven
    when an active finger object (``fingers``, FINGER01..05) drives one of its links, or
    when it is marked EXTERNCONTROL — the lips collide whether or not the flag was set."""
    driven = {c.id for c in rig.connections.values() if c.extern_control}
    driven |= {f.related_conn for f in fingers
               if f.active and f.related_link >= 0 and f.related_conn in rig.connections}
    return list(itertools.combinations(sorted(driven), 2))


def side_triangles(faces: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Faces whose three vertices all belong to the side."""
    f = np.asarray(faces, dtype=np.int64)
    return f[np.all(mask[f], axis=1)]


def lip_triangles(faces: np.ndarray, mask: np.ndarray, other: np.ndarray) -> np.ndarray:
    """A lip's whole surface: faces touching its side and not the other side. Unlike
    :func:`side_triangles` this keeps the mouth's inner faces, which a slit cut into a mesh
    often spans from the lip's rim to hinge vertices that belong to neither side."""
    f = np.asarray(faces, dtype=np.int64)
    return f[mask[f].any(axis=1) & ~other[f].any(axis=1)]


def _pseudo_normals(vertices: np.ndarray, tris: np.ndarray):
    """Unit face normals (T, 3), edge pseudo-normals (dict sorted vertex pair → (3,), the sum
    of the adjacent faces' normals) and angle-weighted vertex pseudo-normals (dict vertex →
    (3,)) of a triangle set (Bærentzen & Aanæs 2005): with them the sign of p - closest point
    tells inside from outside correctly also when the closest point is on an edge or corner.
    Also the set's open edges and their vertices (a lip's rim, where no sign is meaningful)."""
    a, b, c = (vertices[tris[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    face /= np.maximum(np.linalg.norm(face, axis=1, keepdims=True), 1e-300)
    edge: dict[tuple[int, int], np.ndarray] = {}
    vert: dict[int, np.ndarray] = {}
    uses: dict[tuple[int, int], int] = {}
    corners = (a, b, c)
    for t, tri in enumerate(tris.tolist()):
        for k in range(3):
            i, j = tri[k], tri[(k + 1) % 3]
            key = (min(i, j), max(i, j))
            edge[key] = edge.get(key, 0.0) + face[t]
            uses[key] = uses.get(key, 0) + 1
            e1 = corners[(k + 1) % 3][t] - corners[k][t]
            e2 = corners[(k + 2) % 3][t] - corners[k][t]
            cosang = e1 @ e2 / max(np.linalg.norm(e1) * np.linalg.norm(e2), 1e-300)
            vert[tri[k]] = vert.get(tri[k], 0.0) + np.arccos(np.clip(cosang, -1, 1)) * face[t]
    rim = {i for key, count in uses.items() if count == 1 for i in key}
    open_edges = {key for key, count in uses.items() if count == 1}
    return face, edge, vert, open_edges, rim


def signed_clearance(vertices: np.ndarray, queries: np.ndarray, tris: np.ndarray,
                     radius: float) -> np.ndarray:
    """For each query vertex: the distance to the nearest triangle of ``tris`` when one lies
    within ``radius`` (else +inf), negative when the vertex is behind that surface. The sign
    comes from the pseudo-normal of the closest feature (face, edge or corner). A lip is an
    open patch of the hull: when the closest point lies on the patch's open rim the vertex is
    beside the lip, not through it, and counts as clear (positive)."""
    out = np.full(len(queries), np.inf)
    if len(tris) == 0:
        return out
    verts = np.asarray(vertices, dtype=np.float64)
    tris = np.asarray(tris, dtype=np.int64)
    a, b, c = (np.ascontiguousarray(verts[tris[:, k]].T) for k in range(3))
    lo = np.minimum(np.minimum(a, b), c) - radius
    hi = np.maximum(np.maximum(a, b), c) + radius
    face = edge = vert = open_edges = rim = None
    eps = 1e-9
    for q, v in enumerate(np.asarray(queries, dtype=np.int64)):
        p = verts[v]
        cand = np.flatnonzero(np.all((p[:, None] >= lo) & (p[:, None] <= hi), axis=0))
        if cand.size == 0:
            continue
        closest, u, bv, bw = closest_on_triangles(p, a[:, cand], b[:, cand], c[:, cand])
        d = ((p[:, None] - closest) ** 2).sum(0)
        if d.min() >= radius * radius:
            continue
        k = int(np.argmin(d))
        if face is None:
            face, edge, vert, open_edges, rim = _pseudo_normals(verts, tris)
        t = int(cand[k])
        bary = np.array([u[k], bv[k], bw[k]])
        on = np.flatnonzero(bary > eps)
        tri = tris[t]
        dist = float(np.sqrt(d[k]))
        if len(on) == 3:
            normal = face[t]
        elif len(on) == 2:
            i, j = int(tri[on[0]]), int(tri[on[1]])
            if (min(i, j), max(i, j)) in open_edges:
                out[q] = dist
                continue
            normal = edge[(min(i, j), max(i, j))]
        else:
            if int(tri[on[0]]) in rim:
                out[q] = dist
                continue
            normal = vert[int(tri[on[0]])]
        out[q] = dist if (p - closest[:, k]) @ normal >= 0 else -dist
    return out


def _near_pairs(a, b, c, p0, p1) -> tuple[np.ndarray, np.ndarray]:
    """(triangle, edge) pairs whose bounding spheres overlap. Edges much longer than usual
    (a mouth's slivers) are matched by brute force so they do not inflate everyone's reach."""
    centre = (a + b + c) / 3.0
    r_tri = np.max(np.linalg.norm(np.stack([a, b, c]) - centre, axis=2), axis=0)
    mid = 0.5 * (p0 + p1)
    r_edge = 0.5 * np.linalg.norm(p1 - p0, axis=1)
    big = r_edge > 4.0 * np.median(r_edge)
    small = np.flatnonzero(~big)
    reach = float(r_edge[small].max(initial=0.0))
    found = cKDTree(mid[small]).query_ball_point(centre, r_tri + reach)
    t = [np.repeat(np.arange(len(centre)), [len(x) for x in found])]
    k = [small[np.fromiter((j for x in found for j in x), dtype=np.int64, count=len(t[0]))]]
    for j in np.flatnonzero(big):
        near = np.flatnonzero(np.linalg.norm(centre - mid[j], axis=1) <= r_tri + r_edge[j])
        t.append(near)
        k.append(np.full(len(near), j))
    return np.concatenate(t), np.concatenate(k)


def crossing_edges(vertices: np.ndarray, faces: np.ndarray, mask_a: np.ndarray,
                   mask_b: np.ndarray) -> int:
    """How many edges of one side pierce a triangle of the other (both directions), leaving
    out pairs that share a vertex: an exact test that two lips' surfaces intersect."""
    verts = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    total = 0
    for mine, other in ((mask_a, mask_b), (mask_b, mask_a)):
        tris = lip_triangles(f, other, mine)
        e = np.vstack([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        e = np.unique(np.sort(e, axis=1), axis=0)
        e = e[np.all(mine[e], axis=1)]
        if len(tris) == 0 or len(e) == 0:
            continue
        a, b, c = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
        p0, p1 = verts[e[:, 0]], verts[e[:, 1]]
        t, k = _near_pairs(a, b, c, p0, p1)
        shared = (e[k][:, :, None] == tris[t][:, None, :]).any(axis=(1, 2))
        t, k = t[~shared], k[~shared]
        n = np.cross(b[t] - a[t], c[t] - a[t])
        s0 = np.einsum("ij,ij->i", p0[k] - a[t], n)
        s1 = np.einsum("ij,ij->i", p1[k] - a[t], n)
        hit = (s0 * s1) < 0
        t, k, s0, s1, n = t[hit], k[hit], s0[hit], s1[hit], n[hit]
        x = p0[k] + (p1[k] - p0[k]) * (s0 / (s0 - s1))[:, None]
        ok = np.ones(len(x), bool)
        for u0, u1 in ((a[t], b[t]), (b[t], c[t]), (c[t], a[t])):
            ok &= np.einsum("ij,ij->i", np.cross(u1 - u0, x - u0), n) >= 0
        total += int(ok.sum())
    return total


def _median_edge(vertices: np.ndarray, faces: np.ndarray) -> float:
    f = np.asarray(faces, dtype=np.int64)
    e = np.linalg.norm(vertices[f] - vertices[np.roll(f, 1, axis=1)], axis=2)
    return float(np.median(e))


def _face_samples(verts: np.ndarray, tris: np.ndarray, spacing: float):
    """Deterministic points on triangles: each triangle's corners and the centroids of its
    m x m subdivision, m from its longest edge (slivers that span the mouth get many).
    Returns points (P, 3), their triangle's unit normal (P, 3), corner vertices (P, 3) and
    barycentrics (P, 3)."""
    a, b, c = (verts[tris[:, k]] for k in range(3))
    normal = np.cross(b - a, c - a)
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    longest = np.max(np.linalg.norm(np.stack([b - a, c - b, a - c]), axis=2), axis=0)
    sub = np.clip(np.ceil(longest / spacing), 1, MAX_SUBDIVISION).astype(np.int64)
    owner, bary = [], []
    for m in np.unique(sub):
        i, j = np.meshgrid(np.arange(m), np.arange(m), indexing="ij")
        keep = i + j < m
        up = np.column_stack([(i[keep] + 1 / 3) / m, (j[keep] + 1 / 3) / m])
        keep2 = i + j < m - 1
        down = np.column_stack([(i[keep2] + 2 / 3) / m, (j[keep2] + 2 / 3) / m])
        vw = np.vstack([up, down, [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]])
        uvw = np.column_stack([1.0 - vw.sum(axis=1), vw])
        for t in np.flatnonzero(sub == m):
            owner.append(np.full(len(uvw), t))
            bary.append(uvw)
    owner, bary = np.concatenate(owner), np.vstack(bary)
    corners = tris[owner]
    points = np.einsum("pk,pkc->pc", bary, verts[corners])
    return points, normal[owner], corners, bary


def _facing_midpoints(verts, tris_a, tris_b, spacing, reach):
    """Midpoints of facing point pairs of the two sides (each side's samples against the
    other's nearest), with the vertices and weights that carry each midpoint."""
    sa, na, ca, ba = _face_samples(verts, tris_a, spacing)
    sb, nb, cb, bb = _face_samples(verts, tris_b, spacing)
    mids, idx, w = [], [], []
    for a_first, (p, n, c, b, q, nq, cq, bq) in enumerate(((sb, nb, cb, bb, sa, na, ca, ba),
                                                          (sa, na, ca, ba, sb, nb, cb, bb))):
        dist, k = cKDTree(q).query(p, distance_upper_bound=reach)
        ok = np.isfinite(dist) & (dist > 1e-12)
        k = np.where(ok, k, 0)
        u = (q[k] - p) / np.maximum(dist, 1e-12)[:, None]
        ok &= (np.einsum("ij,ij->i", u, n) >= FACING_COS)
        ok &= (np.einsum("ij,ij->i", -u, nq[k]) >= FACING_COS)
        mids.append(0.5 * (p[ok] + q[k[ok]]))
        pair_idx, pair_w = (c[ok], cq[k[ok]]), (b[ok], bq[k[ok]])
        if not a_first:  # columns 0..2 always carry side a's point, 3..5 side b's
            pair_idx, pair_w = pair_idx[::-1], pair_w[::-1]
        idx.append(np.hstack(pair_idx))
        w.append(np.hstack(pair_w))
    return np.vstack(mids), np.vstack(idx), np.vstack(w)


def _mouth_surface(verts, tris_a, tris_b, mask_a, spacing, reach, share):
    """Nodes (G, 3), their carrying vertices / weights (G, 6), and 2D triangles (T, 3) of
    the separating surface of one mouth, plus its plane (centre, normal towards a, tangent
    axes); None when the sides never face each other."""
    mids, idx, w = _facing_midpoints(verts, tris_a, tris_b, spacing, reach)
    if len(mids) < 3:
        return None
    centre = mids.mean(axis=0)
    _, _, vt = np.linalg.svd(mids - centre, full_matrices=False)
    normal = vt[2]
    toward_a = verts[np.flatnonzero(mask_a)].mean(axis=0) - centre
    if normal @ toward_a < 0:
        normal = -normal
    e1 = vt[0]
    e2 = np.cross(normal, e1)
    uv = np.column_stack([(mids - centre) @ e1, (mids - centre) @ e2])
    # one node per grid cell: the midpoint nearest the cell's centre (deterministic)
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    size = np.maximum((hi - lo) / GRID_CELLS, 1e-12)
    cell = np.minimum(((uv - lo) / size).astype(np.int64), GRID_CELLS - 1)
    key = cell[:, 0] * GRID_CELLS + cell[:, 1]
    off = np.linalg.norm(uv - (lo + (cell + 0.5) * size), axis=1)
    order = np.lexsort((np.arange(len(key)), off, key))
    first = order[np.r_[True, key[order][1:] != key[order][:-1]]]
    first.sort()
    if len(first) < 3:
        return None
    # each midpoint is half its a-point and half its b-point; carried ``share`` by a
    weights = w[first] * np.repeat([share, 1.0 - share], 3)
    tri = Delaunay(uv[first])
    simplices = tri.simplices.astype(np.int64)
    p = uv[first]
    d1, d2 = p[simplices[:, 1]] - p[simplices[:, 0]], p[simplices[:, 2]] - p[simplices[:, 0]]
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    simplices[cross < 0] = simplices[cross < 0][:, [0, 2, 1]]  # normals towards side a
    return dict(nodes=mids[first], idx=idx[first], w=weights, tri=tri, simplices=simplices,
                uv=p, centre=centre, e1=e1, e2=e2, normal=normal, spacing=float(size.max()))


def _locate(surface, points):
    """Triangle and clamped barycentrics of each point's projection on the surface's plane,
    and whether it lies over the footprint (within a grid cell of it)."""
    uv = np.column_stack([(points - surface["centre"]) @ surface["e1"],
                          (points - surface["centre"]) @ surface["e2"]])
    tri = surface["tri"]
    simplex = tri.find_simplex(uv)
    inside = simplex >= 0
    simplex = np.where(inside, simplex, 0)
    # outside the convex hull: the nearest node's best incident triangle, clamped
    near_d, near = cKDTree(surface["uv"]).query(uv)
    incident = tri.vertex_to_simplex[near]
    simplex = np.where(inside, simplex, incident)
    over = inside | (near_d <= surface["spacing"])
    t = tri.transform[simplex]  # (P, 3, 2): Qhull's affine map to barycentrics
    b2 = np.einsum("pij,pj->pi", t[:, :2], uv - t[:, 2])
    bary_qhull = np.column_stack([b2, 1.0 - b2.sum(axis=1)])
    bary_qhull = np.clip(bary_qhull, 0.0, None)
    bary_qhull /= bary_qhull.sum(axis=1, keepdims=True)
    # reorder to our (possibly flipped) simplex corner order
    ours = surface["simplices"][simplex]
    theirs = tri.simplices[simplex]
    bary = np.zeros_like(bary_qhull)
    for k in range(3):
        bary[:, k] = (bary_qhull * (theirs == ours[:, k:k + 1])).sum(axis=1)
    return simplex, bary, over


def grow_mask(mask: np.ndarray, faces: np.ndarray, rings: int) -> np.ndarray:
    """The mask grown by ``rings`` rings of faces."""
    out = np.asarray(mask, bool).copy()
    for _ in range(rings):
        touched = out[faces].any(axis=1)
        out[faces[touched].ravel()] = True
    return out


def build_lip_collision(skin: PuppetSkin, rest_vertices: np.ndarray, faces: np.ndarray,
                        sides: list[tuple[np.ndarray, np.ndarray]],
                        margin: float | None = None, share: float = UPPER_SHARE,
                        radius: float | None = None,
                        keep_fraction: float = KEEP_FRACTION) -> CollisionSet:
    """Separating surfaces for mouths given as pairs of vertex masks (side a, side b).

    ``share`` is how much of the surface's motion side a carries (0.5: it lies halfway, both
    lips give way equally; 1: it moves with side a, only b gives way); ``margin`` is the
    clearance each side keeps from it, ``keep_fraction`` the share of its rest distance each
    vertex keeps; ``radius`` (how far apart facing lip points may be) defaults to a fraction
    of the mouth's size."""
    verts = np.asarray(rest_vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    edge = _median_edge(verts, f)
    margin = MARGIN_EDGES * edge if margin is None else float(margin)
    spacing = SAMPLE_EDGES * edge
    parts = dict(queries=[], sign=[], margins=[], idx=[], w=[], off=[], tris=[], q_tri=[],
                 q_bary=[])
    nodes_so_far = tris_so_far = 0
    for mask_a, mask_b in sides:
        mask_a, mask_b = np.asarray(mask_a, bool), np.asarray(mask_b, bool)
        # every face touching a side may be a lip face: a mouth cut into a mesh often leaves
        # slivers from the lip's rim to the hinge, whose far corners belong to neither side
        tris_a, tris_b = f[mask_a[f].any(axis=1)], f[mask_b[f].any(axis=1)]
        if len(tris_a) == 0 or len(tris_b) == 0:
            continue
        both = verts[mask_a | mask_b]
        reach = (REACH_FRACTION * float(np.linalg.norm(np.ptp(both, axis=0)))
                 if radius is None else float(radius))
        surface = _mouth_surface(verts, tris_a, tris_b, mask_a, spacing, reach, share)
        if surface is None:
            continue
        nodes = surface["nodes"]
        idx, w = surface["idx"], surface["w"]
        carried = np.einsum("gk,gkc->gc", w, verts[idx])  # the rest anchors' blend
        # every vertex of either lip or within a few edge rings of one (the blend band at
        # the rim is held by neither side at >= 0.5) keeps the side of the surface it has at
        # rest
        cand = np.flatnonzero(grow_mask(mask_a | mask_b, f, RING_GROWTH))
        simplex, bary, over = _locate(surface, verts[cand])
        corners = surface["simplices"][simplex]
        foot = np.einsum("pk,pkc->pc", bary, nodes[corners])
        # rest normals as the kernel will see them: area-weighted node normals, interpolated
        probe = CollisionSet(queries=cand, sign=np.ones(len(cand)), margins=np.zeros(len(cand)),
                             node_idx=idx, node_w=w, node_off=(nodes - carried).T,
                             tris=surface["simplices"], q_tri=simplex, q_bary=bary)
        _, n = probe.feet(np.ascontiguousarray(verts.T))
        signed = np.einsum("pc,cp->p", verts[cand] - foot, n)
        sign = np.where(signed >= 0.0, 1.0, -1.0)
        gap = np.abs(signed)
        # touching at rest: the hinge, not a lip face; farther than facing lips can be
        # (the crown of the head above the mouth): no lip there to pass through, and the
        # kept share of its rest distance would only crumple it as the surface tilts
        keep = over & (gap > 1e-9) & (gap <= reach)
        parts["queries"].append(cand[keep])
        parts["sign"].append(sign[keep])
        # a vertex keeps a share of its rest distance: a lip pressed on the surface
        # compresses in layers (deeper vertices stay deeper) instead of flattening into a
        # fold whose flipped faces would look like a pass-through
        parts["margins"].append(np.maximum(np.minimum(margin, 0.5 * gap[keep]),
                                           keep_fraction * gap[keep]))
        parts["idx"].append(idx)
        parts["w"].append(w)
        parts["off"].append(nodes - carried)
        parts["tris"].append(surface["simplices"] + nodes_so_far)
        parts["q_tri"].append(simplex[keep] + tris_so_far)
        parts["q_bary"].append(bary[keep])
        nodes_so_far += len(nodes)
        tris_so_far += len(surface["simplices"])
    if not parts["queries"]:
        return CollisionSet()
    cat = {k: np.concatenate(v) for k, v in parts.items()}
    return CollisionSet(
        queries=np.ascontiguousarray(skin.hull[cat["queries"]], dtype=np.int64),
        sign=np.ascontiguousarray(cat["sign"]),
        margins=np.ascontiguousarray(cat["margins"]),
        node_idx=np.ascontiguousarray(cat["idx"], dtype=np.int64),
        node_w=np.ascontiguousarray(cat["w"]),
        node_off=np.ascontiguousarray(cat["off"].T),
        tris=np.ascontiguousarray(cat["tris"], dtype=np.int64),
        q_tri=np.ascontiguousarray(cat["q_tri"], dtype=np.int64),
        q_bary=np.ascontiguousarray(cat["q_bary"]),
    )


def max_penetration(vertices: np.ndarray, rest_vertices: np.ndarray, faces: np.ndarray,
                    mask_a: np.ndarray, mask_b: np.ndarray, radius: float) -> float:
    """Deepest pass-through of one lip's vertices behind the other lip's surface, over both
    directions (0 when they never cross); vertices touching the other side at rest (the
    hinge) are not lip faces and are skipped. The other lip is its whole surface
    (:func:`lip_triangles`), its mouth faces included, with pseudo-normal signs."""
    verts = np.asarray(vertices, dtype=np.float64)
    worst = 0.0
    for mine, other in ((mask_a, mask_b), (mask_b, mask_a)):
        tris = lip_triangles(faces, other, mine)
        vs = np.flatnonzero(mine)
        vs = vs[signed_clearance(np.asarray(rest_vertices, np.float64), vs, tris, radius) > 1e-9]
        gap = signed_clearance(verts, vs, tris, radius)
        if np.isfinite(gap).any():
            worst = max(worst, float(-gap[np.isfinite(gap)].min()))
    return worst
