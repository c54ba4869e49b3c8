"""Puppets of any size (issue 13, item 6): the skin of a big hull is simulated on a **proxy**
of bounded size and the full-resolution hull is carried by embedding it, so a frame's cost
stops growing with the simulation's size: only a linear skinning + embedding pass over the
full hull remains.

Bind time (:func:`build_proxy`, called by ``build_pipeline`` for hulls above
``PROXY_THRESHOLD`` vertices):

* **Decimation by connected vertex clustering.** The hull's vertices are grouped by a voxel
  grid; a cluster is a set of mesh-connected vertices of one cell that also share their lip
  label (upper / lower side of every mouth, from ``connection_vertex_mask``). So the two lips
  of a closed mouth, the two faces of a thin shell and separate shells (an eye) never merge
  although they touch in space: only vertices joined by an edge inside the cell do. Cells are
  ``LIP_REFINE`` times finer within a few edge rings of the lips, where the collision and the
  mouth's bending need resolution. The cell size is bisected until there are at most
  ``PROXY_TARGET`` clusters. Each cluster is represented by **one of its own hull vertices**
  (the member nearest the cluster's centroid), so the proxy vertex has a real vertex's rest
  position, weights (hence the very same skinned target, rigid shells and bound sets
  included), counterweight offset and lip side; the proxy's faces are the hull's faces
  mapped to their clusters (degenerate ones dropped, duplicates once).
* The proxy gets its own :class:`~app.solver.pipeline.SkinPipeline` with the **same**
  ``SkinParameters``, spring layers, FFD joints and lip collision: the full hull's
  separating surface (the one a direct skin would get), its nodes hanging on the proxy
  vertices of their anchors' clusters, and of its queries those that are proxy vertices,
  with the sides and margins the full hull gave them (a surface built on the proxy's
  coarse lips put lip vertices on the wrong side and pinned cheek vertices a direct skin
  leaves free: see :func:`_restricted`). Running a proxy frame is an ordinary
  ``run_frame`` on a ~3k-vertex skin, NaN recovery included.
* **Embedding weights:** every full-hull vertex v takes its ``EMBED_NEIGHBOURS`` nearest proxy
  vertices (rest positions) with compactly supported Shepard weights
  ``(1 - d_k / d_{K+1})^2`` (d_{K+1}: distance to the next one), which are continuous in v: a
  neighbour enters or leaves the set with weight 0, so the carried hull shows no facets or
  seams. A neighbour on another shell is never used, and one whose normal faces away (the
  other lip of a closed mouth, the far side of a thin part) fades out smoothly with the
  normals' angle; weights are normalised.

Per frame (:meth:`HullProxy.run`): the proxy's frame (pose → proxy targets → sub-steps with
lip collision → recovery), then in one numba pass over the full hull

    hull_v = LBS_target_v + sum_k w_vk (proxy_k - proxy_target_k)

i.e. each vertex follows its own skinned (inner-layer) target, eq. 6.1 hand rotations and FFD
included, plus the smooth interpolation of the proxy's dynamic displacement (lag, wobble,
lip collision). At rest the displacement is 0, so the rest pose is exact. The skinning is
fused into the embedding when there are no hand rotations or FFD joints (the full targets
are not needed separately); otherwise the full targets are computed as for a direct skin
and embedded. The pass streams its weights in compact types (uint8 / int16 indices, float32
weights, renormalised in float64). The kernels run without the GIL and allocate nothing
but the returned array (the frame's vertices are the caller's to keep).

**Lips of the full hull.** The proxy's lips are kept apart by the separating surface, but
interpolated displacements do not keep the finer lips in between apart (the 92k frog
pressing its jaw shut crossed 455 lip triangle pairs that way). So after the embedding
each of the surface's queries on the full hull is projected once onto its side of it,
carried by the full targets of the vertices its nodes hang on (a few thousand, skinned on
their own in the fused path): 0 crossings, as with a direct skin.

Hulls at or below the threshold (the frog, 5.6k vertices) are simulated directly, so their
look stays exactly what it was; ``build_pipeline(..., proxy=True)`` forces the proxy (the
tests bound its deviation from the direct skin).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from scipy import sparse
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from app.model.skin_parameters import SkinParameters
from app.solver import skin_kernels as K
from app.solver import skin_reference as R
from app.solver.binding import VertexWeights
from app.solver.collision import build_lip_collision, grow_mask
from app.solver.pipeline import (
    FFDJoint,
    HandRotation,
    SkinPipeline,
    inner_targets,
    pose_matrices,
    run_frame,
)
from app.solver.skin import (
    CollisionSet,
    RigidPieces,
    SpringLayer,
    build_puppet_skin,
    hull_edges,
    rigid_pieces,
)

PROXY_THRESHOLD = 8000  # hulls with more vertices than this simulate on a proxy
PROXY_TARGET = 3000  # at most this many proxy vertices
EMBED_NEIGHBOURS = 8  # proxy vertices carrying each full-hull vertex
LIP_REFINE = 0.5  # cells near the lips are this fraction of the size elsewhere
LIP_RINGS = 3  # edge rings around the lip sides that get the finer cells
NORMAL_FADE = (-0.2, 0.5)  # a neighbour's weight fades in as the normals' cosine goes so


# ------------------------------------------------------------------------------- kernels


@njit(cache=True, nogil=True)
def _displacements(pos: np.ndarray, hull: np.ndarray, anchor_target: np.ndarray,
                   disp: np.ndarray) -> None:
    """disp[k] = proxy hull vertex k minus its skinned target ((m, 3): one vertex's three
    values share a cache line for the gathers that follow)."""
    for k in range(hull.shape[0]):
        p = hull[k]
        disp[k, 0] = pos[0, p] - anchor_target[0, k]
        disp[k, 1] = pos[1, p] - anchor_target[1, k]
        disp[k, 2] = pos[2, p] - anchor_target[2, k]


@njit(cache=True, nogil=True, fastmath=K.CONTRACT, inline="always")
def _carry(x: float, y: float, z: float, v: int, idx: np.ndarray, w: np.ndarray,
           disp: np.ndarray, out: np.ndarray) -> None:
    """out[v] = (x, y, z) + hull vertex v's blend of its proxy vertices' displacements."""
    for j in range(idx.shape[1]):
        wj = np.float64(w[v, j])
        k = idx[v, j]
        x += wj * disp[k, 0]
        y += wj * disp[k, 1]
        z += wj * disp[k, 2]
    out[v, 0] = x
    out[v, 1] = y
    out[v, 2] = z


@njit(cache=True, nogil=True, fastmath=K.CONTRACT)
def embed_kernel(targets: np.ndarray, pos: np.ndarray, hull: np.ndarray,
                 anchor_target: np.ndarray, idx: np.ndarray, w: np.ndarray,
                 disp: np.ndarray, out: np.ndarray) -> None:
    """out[v] = targets[:, v] + sum_j w[v, j] * (pos[:, hull[k]] - anchor_target[:, k]),
    k = idx[v, j]: the full hull carried by the proxy's displacement from its targets."""
    _displacements(pos, hull, anchor_target, disp)
    n = idx.shape[0]
    for v in range(n):
        _carry(targets[0, v], targets[1, v], targets[2, v], v, idx, w, disp, out)


@njit(cache=True, nogil=True, fastmath=K.CONTRACT, inline="always")
def _blend_row(mats: np.ndarray, t: int, r: int, wk: float, a0: float, a1: float, a2: float,
               a3: float) -> tuple[float, float, float, float]:
    """Row r of a vertex's blended transform plus wk times element t's."""
    return (a0 + wk * mats[t, r, 0], a1 + wk * mats[t, r, 1], a2 + wk * mats[t, r, 2],
            a3 + wk * mats[t, r, 3])


@njit(cache=True, nogil=True, fastmath=K.CONTRACT)
def skin_embed_kernel(rest: np.ndarray, cols: np.ndarray, cw: np.ndarray, mats: np.ndarray,
                      pos: np.ndarray, hull: np.ndarray, anchor_target: np.ndarray,
                      idx: np.ndarray, w: np.ndarray, disp: np.ndarray,
                      out: np.ndarray) -> None:
    """:func:`embed_kernel` with the targets skinned on the fly (linear blend skinning of
    the rest columns, as ``lbs_kernel``): one pass over the full hull. Each vertex blends its
    elements' 3x4 transforms first and applies the blend once (12 fused multiply-adds an
    influence and no branch, where transforming the point by every element costs 21 operations
    and a test for the padding zeros; same result to rounding). The pass is bound by memory
    traffic too, so the weights may come in compact types (small integer indices, float32
    weights); the skinning weights are renormalised in float64, so the rest pose stays exact
    whatever their rounding."""
    _displacements(pos, hull, anchor_target, disp)
    n = idx.shape[0]
    b = cols.shape[1]
    for v in range(n):
        total = 0.0
        a00 = a01 = a02 = a03 = a10 = a11 = a12 = a13 = a20 = a21 = a22 = a23 = 0.0
        for k in range(b):  # rows are padded with zero weights up to the most influences
            wk = np.float64(cw[v, k])
            t = cols[v, k]
            total += wk
            a00, a01, a02, a03 = _blend_row(mats, t, 0, wk, a00, a01, a02, a03)
            a10, a11, a12, a13 = _blend_row(mats, t, 1, wk, a10, a11, a12, a13)
            a20, a21, a22, a23 = _blend_row(mats, t, 2, wk, a20, a21, a22, a23)
        scale = 1.0 / total if total > 0.0 else 0.0
        px = rest[0, v]
        py = rest[1, v]
        pz = rest[2, v]
        _carry((a00 * px + a01 * py + a02 * pz + a03) * scale,
               (a10 * px + a11 * py + a12 * pz + a13) * scale,
               (a20 * px + a21 * py + a22 * pz + a23) * scale, v, idx, w, disp, out)


@njit(cache=True, nogil=True, fastmath=K.CONTRACT)
def lip_project_kernel(out: np.ndarray, anchor_targets: np.ndarray, node_idx: np.ndarray,
                       node_w: np.ndarray, node_off: np.ndarray, tris: np.ndarray,
                       q_tri: np.ndarray, q_bary: np.ndarray, queries: np.ndarray,
                       sign: np.ndarray, margins: np.ndarray, nodes: np.ndarray,
                       normals: np.ndarray) -> None:
    """The lip collision's half-space projection (``separate_kernel``, THESIS §6.2.2) on the
    carried full hull ``out`` (n, 3): query q stays margins[q] on its side of the
    separating surface's tangent plane at its foot point. The surface is carried by
    ``anchor_targets`` (``surface_feet_kernel`` makes its nodes and node normals into the
    scratch ``nodes`` / ``normals`` (3, G)); each query's foot point and normal are
    interpolated and used at once, in one pass (no (3, Q) arrays written and read back)."""
    K.surface_feet_kernel(anchor_targets, node_idx, node_w, node_off, tris, q_tri[:0],
                          q_bary[:0], nodes, normals, nodes[:, :0], normals[:, :0])
    for q in range(queries.shape[0]):
        t0 = tris[q_tri[q], 0]
        t1 = tris[q_tri[q], 1]
        t2 = tris[q_tri[q], 2]
        b0 = q_bary[q, 0]
        b1 = q_bary[q, 1]
        b2 = q_bary[q, 2]
        fx = nodes[0, t0] * b0 + nodes[0, t1] * b1 + nodes[0, t2] * b2
        fy = nodes[1, t0] * b0 + nodes[1, t1] * b1 + nodes[1, t2] * b2
        fz = nodes[2, t0] * b0 + nodes[2, t1] * b1 + nodes[2, t2] * b2
        nx = normals[0, t0] * b0 + normals[0, t1] * b1 + normals[0, t2] * b2
        ny = normals[1, t0] * b0 + normals[1, t1] * b1 + normals[1, t2] * b2
        nz = normals[2, t0] * b0 + normals[2, t1] * b1 + normals[2, t2] * b2
        scale = sign[q] / max(math.sqrt(nx * nx + ny * ny + nz * nz), 1e-300)
        nx *= scale
        ny *= scale
        nz *= scale
        v = queries[q]
        d = (out[v, 0] - fx) * nx + (out[v, 1] - fy) * ny + (out[v, 2] - fz) * nz
        if d >= margins[q]:
            continue
        push = margins[q] - d
        out[v, 0] += push * nx
        out[v, 1] += push * ny
        out[v, 2] += push * nz


# ------------------------------------------------------------------------------ bind time


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals (0 for a vertex no face uses)."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    n = np.zeros_like(v)
    for k in range(3):
        np.add.at(n, f[:, k], fn)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def _clusters(vertices: np.ndarray, edges: np.ndarray, label: np.ndarray, fine: np.ndarray,
              cell: float) -> tuple[int, np.ndarray]:
    """Connected vertex clusters: vertices of one grid cell (``cell`` wide, ``LIP_REFINE``
    of it where ``fine``) with the same label, joined by hull edges inside the cell."""
    lo = vertices.min(axis=0)
    coarse = np.floor((vertices - lo) / cell).astype(np.int64)
    small = np.floor((vertices - lo) / (cell * LIP_REFINE)).astype(np.int64)
    g = np.where(fine[:, None], small, coarse)
    key = np.column_stack([g, label, fine.astype(np.int64)])
    same = np.all(key[edges[:, 0]] == key[edges[:, 1]], axis=1)
    e = edges[same]
    n = len(vertices)
    graph = sparse.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)


def decimate(vertices: np.ndarray, faces: np.ndarray, label: np.ndarray, fine: np.ndarray,
             target: int = PROXY_TARGET) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Connected vertex clustering down to at most ``target`` clusters (see the module
    docstring). Returns the representative hull vertex of each cluster (m,), the proxy's
    faces in proxy numbering (F', 3) and each hull vertex's cluster (n,). Deterministic."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    edges = hull_edges(f)
    size = float(np.linalg.norm(np.ptp(v, axis=0)))
    lo_cell, hi_cell = 0.0, size  # bisect the cell size: count(hi_cell) <= target
    count, cluster = _clusters(v, edges, label, fine, hi_cell)
    for _ in range(24):
        mid = 0.5 * (lo_cell + hi_cell)
        c, lab = _clusters(v, edges, label, fine, mid)
        if c <= target:
            hi_cell, count, cluster = mid, c, lab
        else:
            lo_cell = mid
        if hi_cell - lo_cell < 1e-3 * hi_cell:
            break
    sizes = np.bincount(cluster, minlength=count).astype(np.float64)
    centre = np.column_stack([np.bincount(cluster, weights=v[:, c], minlength=count)
                              for c in range(3)]) / sizes[:, None]
    d = np.linalg.norm(v - centre[cluster], axis=1)
    order = np.lexsort((np.arange(len(v)), d, cluster))
    first = order[np.r_[True, cluster[order][1:] != cluster[order][:-1]]]
    reps = np.sort(first)  # proxy vertex k is hull vertex reps[k], in hull order
    renumber = np.empty(count, dtype=np.int64)
    renumber[cluster[reps]] = np.arange(count)
    mapped = renumber[cluster[f]]
    ok = ((mapped[:, 0] != mapped[:, 1]) & (mapped[:, 1] != mapped[:, 2])
          & (mapped[:, 2] != mapped[:, 0]))
    mapped = mapped[ok]
    _, once = np.unique(np.sort(mapped, axis=1), axis=0, return_index=True)
    return reps, mapped[np.sort(once)], renumber[cluster]


def embedding_weights(vertices: np.ndarray, normals: np.ndarray, component: np.ndarray,
                      reps: np.ndarray, k: int = EMBED_NEIGHBOURS
                      ) -> tuple[np.ndarray, np.ndarray]:
    """(n, k) proxy vertex indices and weights carrying each hull vertex (module docstring:
    compact Shepard weights, same shell only, faded by the normals' angle)."""
    v = np.asarray(vertices, dtype=np.float64)
    k = int(min(k, len(reps)))
    tree = cKDTree(v[reps])
    d, idx = tree.query(v, k=min(k + 1, len(reps)))
    d, idx = d.reshape(len(v), -1), idx.reshape(len(v), -1)
    if d.shape[1] > k:
        reach = np.maximum(d[:, k], 1e-12)
        d, idx = d[:, :k], idx[:, :k]
    else:  # fewer proxy vertices than k + 1: the farthest one still gets a little
        reach = 1.5 * np.maximum(d[:, -1], 1e-12)
    w = (1.0 - np.clip(d / reach[:, None], 0.0, 1.0)) ** 2
    cos = np.einsum("vc,vjc->vj", normals, normals[reps[idx]])
    lo, hi = NORMAL_FADE
    t = np.clip((cos - lo) / (hi - lo), 0.0, 1.0)
    w = w * t * t * (3.0 - 2.0 * t)
    w = np.where(component[reps[idx]] == component[:, None], w, 0.0)
    total = w.sum(axis=1)
    lost = total < 1e-9
    if lost.any():
        # nothing compatible around (a sharp spike): the nearest proxy vertex of the same
        # shell, or the nearest at all
        same = component[reps[idx[lost]]] == component[lost, None]
        j = np.where(same.any(axis=1), np.argmax(same, axis=1), 0)
        w[lost] = 0.0
        w[np.flatnonzero(lost), j] = 1.0
        total = w.sum(axis=1)
    return np.ascontiguousarray(idx, dtype=np.int64), np.ascontiguousarray(w / total[:, None])


def _index_type(count: int) -> type:
    """The smallest integer type that indexes ``count`` items."""
    for kind in (np.uint8, np.int16, np.int32):
        if count <= np.iinfo(kind).max:
            return kind
    return np.int64


def lip_labels(sides: Sequence[tuple[np.ndarray, np.ndarray]], n: int) -> np.ndarray:
    """(n,) int: which lip side of which mouth each vertex is on (0: none)."""
    label = np.zeros(n, dtype=np.int64)
    for a, b in sides:
        side = np.where(np.asarray(a, bool), 1, np.where(np.asarray(b, bool), 2, 0))
        label = label * 3 + side
    return label


@dataclass(eq=False)
class HullProxy:
    """The proxy skin of a big hull and how the full hull hangs on it (module docstring).
    ``pipe`` is the proxy's own pipeline; ``vertices[k]`` the hull vertex proxy vertex k
    stands on; ``idx`` / ``w`` (n, K) the embedding."""

    pipe: SkinPipeline  # over the proxy's vertices
    vertices: np.ndarray  # (m,) int64
    idx: np.ndarray  # (n, K) int64 proxy vertices
    w: np.ndarray  # (n, K) float64, rows sum to 1
    last: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # last frame's hull
    # the full hull's own lip collision, applied to the carried hull once a frame: its
    # surface nodes hang on the targets of the hull vertices ``lip_anchors`` (node_idx
    # renumbered into that list)
    lip: CollisionSet = field(default_factory=CollisionSet)
    lip_anchors: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    # the full hull's rigid pieces (app.solver.skin): put in place rigidly after the carry
    pieces: RigidPieces = field(default_factory=RigidPieces)

    def __post_init__(self) -> None:
        self._disp = np.zeros((len(self.vertices), 3))
        self._lip_targets = np.zeros((3, len(self.lip_anchors)))
        self._nodes = np.zeros((3, len(self.lip.node_idx)))  # the surface's, per frame
        self._normals = np.zeros((3, len(self.lip.node_idx)))

    def bind_skinning(self, full: SkinPipeline) -> None:
        """The lip anchors' rows of the full hull's weights (skinned on their own when the
        fused kernel makes no full targets)."""
        a = self.lip_anchors
        self._lip_rest = np.ascontiguousarray(full._rest_columns[:, a])
        self._lip_cols = np.ascontiguousarray(full.weights.columns[a])
        self._lip_w = np.ascontiguousarray(full.weights.weights[a])
        # the full-hull pass streams these every frame: compact copies (the smallest
        # integer type that holds the indices) cut its traffic to about half
        self._cols = np.ascontiguousarray(full.weights.columns,
                                          dtype=_index_type(len(full.weights.element_ids) + 1))
        self._cw = np.ascontiguousarray(full.weights.weights, dtype=np.float32)
        self._idx = np.ascontiguousarray(self.idx, dtype=_index_type(len(self.vertices)))
        self._w = np.ascontiguousarray(self.w, dtype=np.float32)

    @property
    def vertex_count(self) -> int:
        return len(self.vertices)

    def run(self, full: SkinPipeline, element_ids: np.ndarray, transforms: np.ndarray,
            hand_rotations: Sequence[HandRotation] = ()) -> np.ndarray:
        """One frame of the full pipeline ``full`` (a SkinPipeline whose ``proxy`` this is):
        the proxy's frame, then the full hull skinned and carried by it. Returns (n, 3)."""
        inner = self.pipe
        inner.params = full.params  # the dock's changes reach the proxy's simulation too
        mine = [HandRotation(r.shares[self.vertices], r.pivot, r.axis, r.angle)
                for r in hand_rotations]
        run_frame(inner, element_ids, transforms, mine)
        full.recoveries, full.recovered = inner.recoveries, inner.recovered
        system = inner.skin.system
        out = np.empty((len(self.idx), 3))
        targets = None
        if not hand_rotations and not full.ffd_joints and full.backend == "numba":
            mats = pose_matrices(full, element_ids, transforms)
            skin_embed_kernel(full._rest_columns, self._cols, self._cw, mats, system.pos,
                              inner.skin.hull, system.anchor_target, self._idx, self._w,
                              self._disp, out)
            if not self.lip.empty:
                K.lbs_kernel(self._lip_rest, self._lip_cols, self._lip_w, mats,
                             self._lip_targets)
        else:
            targets = inner_targets(full, element_ids, transforms, hand_rotations)
            if full.backend == "numba":
                embed_kernel(np.ascontiguousarray(targets), system.pos, inner.skin.hull,
                             system.anchor_target, self._idx, self._w, self._disp, out)
            else:
                out = R.embed(targets, system.pos, inner.skin.hull, system.anchor_target,
                              self.idx, self.w)
            self._lip_targets[:] = targets[:, self.lip_anchors]
        if not self.lip.empty:
            lip = self.lip
            if full.backend == "numba":
                lip_project_kernel(out, self._lip_targets, lip.node_idx, lip.node_w,
                                   lip.node_off, lip.tris, lip.q_tri, lip.q_bary, lip.queries,
                                   lip.sign, lip.margins, self._nodes, self._normals)
            else:
                R.lip_project(out, self._lip_targets, lip.node_idx, lip.node_w, lip.node_off,
                              lip.tris, lip.q_tri, lip.q_bary, lip.queries, lip.sign,
                              lip.margins, self._nodes, self._normals)
        if len(self.pieces):  # neither carry nor lips bend a rigid piece
            v = self.pieces.vertices
            at = (targets[:, v] if targets is not None else
                  R.lbs(full._rest_columns[:, v], full.weights.columns[v],
                        full.weights.weights[v], mats))
            out[v] = self.pieces.moved(at).T
        self.last = out
        return out


def build_proxy(verts: np.ndarray, faces: np.ndarray, sides, make_pipe,
                target: int = PROXY_TARGET) -> HullProxy:
    """The proxy of a hull (module docstring). ``sides``: the hull's lip sides (mask pairs);
    ``make_pipe(reps, proxy_faces, proxy_of)`` builds the proxy's own pipeline on the hull
    vertices ``reps`` (the caller knows the weights, parameters and layers; ``proxy_of``
    (n,) is the proxy vertex whose cluster each hull vertex is in)."""
    v = np.asarray(verts, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    n = len(v)
    label = lip_labels(sides, n)
    lips = np.zeros(n, dtype=bool)
    for a, b in sides:
        lips |= np.asarray(a, bool) | np.asarray(b, bool)
    fine = grow_mask(lips, f, LIP_RINGS) if lips.any() else lips
    reps, pfaces, proxy_of = decimate(v, f, label, fine, target)
    edges = hull_edges(f)
    graph = sparse.coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    _, component = connected_components(graph, directed=False)
    idx, w = embedding_weights(v, vertex_normals(v, f), component, reps)
    return HullProxy(pipe=make_pipe(reps, pfaces, proxy_of), vertices=reps, idx=idx, w=w,
                     last=v.copy())


def build_proxied_pipeline(params: SkinParameters, weights: VertexWeights, verts: np.ndarray,
                           faces: np.ndarray, outer_offsets: np.ndarray,
                           sides: list[tuple[np.ndarray, np.ndarray]],
                           layers: Sequence[SpringLayer], ffd_joints: Sequence[FFDJoint],
                           backend: str, collision: bool,
                           target: int = PROXY_TARGET) -> SkinPipeline:
    """``build_pipeline``'s result for a big hull: the full hull's pipeline (its weights,
    rest vertices, faces and lip sides, for the frame's inner targets, hand rotations and
    the metrics) whose skin is a proxy's (``pipe.proxy``; ``pipe.skin`` and
    ``pipe.collision`` are the proxy's, so resetting or reading the skin state works as
    for a direct skin)."""
    offsets = np.asarray(outer_offsets, dtype=np.float64)
    # the full hull's lip collision, built as for a direct skin, hull vertex v standing for
    # particle v: the proxy's collision is its restriction to the proxy vertices, and the
    # carried hull's finer lips are projected once a frame onto their side of it
    lip = (build_lip_collision(_VertexParticles(len(verts)), verts, faces, sides)
           if collision and sides else CollisionSet())

    def make_pipe(reps: np.ndarray, pfaces: np.ndarray, proxy_of: np.ndarray) -> SkinPipeline:
        pverts = np.ascontiguousarray(verts[reps])
        pweights = VertexWeights(element_ids=weights.element_ids,
                                 columns=np.ascontiguousarray(weights.columns[reps]),
                                 weights=np.ascontiguousarray(weights.weights[reps]))
        skin = build_puppet_skin(pverts, pfaces, offsets[reps], params, layers)
        psides = [(a[reps], b[reps]) for a, b in sides]
        coll = _restricted(lip, skin.hull, reps, proxy_of, verts)
        return SkinPipeline(params=params, weights=pweights, rest_vertices=pverts,
                            faces=pfaces, inner_rest=np.ascontiguousarray(pverts.T),
                            skin=skin, collision=coll, lip_sides=psides,
                            ffd_joints=list(ffd_joints), backend=backend)

    proxy = build_proxy(verts, faces, sides, make_pipe, target)
    if params.rigid_pieces:
        proxy.pieces = RigidPieces.of(verts, rigid_pieces(faces, len(verts)))
    if not lip.empty:
        anchors, local = np.unique(lip.node_idx, return_inverse=True)
        proxy.lip = dataclasses.replace(
            lip, node_idx=np.ascontiguousarray(local.reshape(lip.node_idx.shape)))
        proxy.lip_anchors = anchors
        proxy.__post_init__()
    inner = proxy.pipe
    full = SkinPipeline(params=params, weights=weights, rest_vertices=verts, faces=faces,
                        inner_rest=np.ascontiguousarray(verts.T), skin=inner.skin,
                        collision=inner.collision, lip_sides=sides,
                        ffd_joints=list(ffd_joints), backend=backend, proxy=proxy)
    proxy.bind_skinning(full)
    return full


def _restricted(lip: CollisionSet, hull: np.ndarray, reps: np.ndarray, proxy_of: np.ndarray,
                verts: np.ndarray) -> CollisionSet:
    """The proxy's lip collision: the full hull's separating surface ``lip`` (its nodes
    hanging on the proxy vertices whose clusters hold their anchors, offset so the rest
    surface is the very same) and, of its queries, the proxy vertices, with the sides and
    margins the full hull gave them. A surface of the proxy's own (built from its coarse
    lip faces, its queries grown by its coarse edge rings) put the tip of the 89k frog's
    upper lip under it and pinned cheek vertices beyond the mouth corners that a direct
    skin leaves free: as the surface tilted with the opening jaw it dragged them along
    (0.066 on the 89k frog, 0.035 on the 23k one), bumps the carried hull took over."""
    if lip.empty:
        return CollisionSet()
    rep_of = np.full(len(verts), -1, dtype=np.int64)
    rep_of[reps] = np.arange(len(reps))
    mine = np.flatnonzero(rep_of[lip.queries] >= 0)
    node_idx = proxy_of[lip.node_idx]
    rest = lip.nodes(np.ascontiguousarray(verts.T))
    carried = np.einsum("gk,gkc->cg", lip.node_w, verts[reps[node_idx]])
    return dataclasses.replace(
        lip, queries=np.ascontiguousarray(hull[rep_of[lip.queries[mine]]]),
        sign=np.ascontiguousarray(lip.sign[mine]),
        margins=np.ascontiguousarray(lip.margins[mine]),
        q_tri=np.ascontiguousarray(lip.q_tri[mine]),
        q_bary=np.ascontiguousarray(lip.q_bary[mine]),
        node_idx=np.ascontiguousarray(node_idx),
        node_off=np.ascontiguousarray(rest - carried))


class _VertexParticles:
    """Stands for a skin whose hull particle of vertex v is v (``build_lip_collision`` only
    reads ``hull``): the carried hull's positions are indexed by vertex."""

    def __init__(self, n: int) -> None:
        self.hull = np.arange(n, dtype=np.int64)
