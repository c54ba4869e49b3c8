"""GLB export of a baked take (glTF 2.0 binary, written with pygltflib), kept lean.

What is in the file:

- **hull** — the puppet's hull at rest (positions, normals, vertex colours when painted) and a
  **morph basis**: K targets whose weighted sum is every frame's simulated skin (position and
  normal deltas from rest). A weights animation gives frame f's K weights at time f / fps
  (LINEAR, so players between two frames blend the two skins). ``mesh.extras.targetNames``
  names them ``basis_00`` …; ``mesh.extras.morphTolerance`` is the bound below.
- **rig** — every bone and box as a joint node (hierarchy from the connections' links), a
  glTF skin with inverse bind matrices, and translation + rotation channels per joint on the
  same clock. The skin is bound to a small proxy mesh (one octahedron per bone, rigidly on its
  joint) so that tools show the skeleton moving; the hull is *not* skinned, because its
  morph targets already hold the whole deformation (skinning it too would move it twice).

Why it is small (``bench export``: MB per minute of take):

- The basis is a truncated SVD of the (frames × 3n) matrix of position deltas: the fewest
  targets for which the worst vertex of any frame, decoded, stays within ``tolerance`` × the
  hull's size (the diagonal of its box). A puppet's skin moves in few independent ways, so K
  stays far below the frame count and the file grows by only K floats per frame.
- KHR_mesh_quantization: positions are normalized int16 in the hull's box, dequantized by the
  hull node's uniform scale and translation (uniform, so normals need no correction);
  normals and normal deltas are normalized int8; position deltas normalized int16 in the
  same quantized space. Each target's weight column carries its scale, so every target uses
  its integers' whole range.
- Sparse targets: vertices that stay within a quarter of the tolerance for the whole take are
  left out of every target (an accessor.sparse holds only the vertices that move).

The file is written atomically: a failed or cancelled export leaves no file behind.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pygltflib as G
from scipy.spatial.transform import Rotation

from app.model.geometry import quat_to_matrix
from app.model.io.atomic import atomic_write_bytes
from app.model.io.mesh_io import vertex_normals
from app.model.part_names import element_names
from app.model.puppet import Puppet
from app.model.rig import Rig, bone_frame
from app.takes.bake import Bake, Progress, check_cancel

MORPH_TOLERANCE = 1e-3  # of the hull's size: the worst decoded vertex of any frame, at most
QUANTIZATION = "KHR_mesh_quantization"
GENERATOR = "Puppet Studio"
_FIT_SHARE = 0.9  # of the tolerance for the basis fit; the rest covers the int16 rounding
_STILL_SHARE = 0.25  # a vertex moving less than this share of the tolerance is left out
_EXACT_FRAMES = 600  # up to this many frames the SVD is exact (Gram matrix), above randomized
I16, I8 = 32767, 127


@dataclass
class _Blob:
    """One binary buffer with 4-byte aligned buffer views."""

    data: bytearray = field(default_factory=bytearray)
    views: list[G.BufferView] = field(default_factory=list)

    def add(self, array: np.ndarray, target: int | None = None, stride: int | None = None) -> int:
        raw = np.ascontiguousarray(array).tobytes()
        self.data += b"\0" * (-len(self.data) % 4)
        self.views.append(G.BufferView(buffer=0, byteOffset=len(self.data), byteLength=len(raw),
                                       target=target, byteStride=stride))
        self.data += raw
        return len(self.views) - 1


_TYPES = {1: "SCALAR", 3: "VEC3", 4: "VEC4", 16: "MAT4"}
_COMPONENTS = {np.dtype(np.float32): G.FLOAT, np.dtype(np.uint32): G.UNSIGNED_INT,
               np.dtype(np.uint16): G.UNSIGNED_SHORT, np.dtype(np.uint8): G.UNSIGNED_BYTE,
               np.dtype(np.int16): G.SHORT, np.dtype(np.int8): G.BYTE}


def _bounds(flat: np.ndarray) -> tuple[list[float], list[float]]:
    """min / max per component, in the stored (integer, for quantized data) values — the
    spec: ``normalized`` has no effect on them."""
    return [float(v) for v in flat.min(axis=0)], [float(v) for v in flat.max(axis=0)]


class _Writer:
    def __init__(self) -> None:
        self.blob = _Blob()
        self.accessors: list[G.Accessor] = []
        self._zeros: dict[int, int] = {}  # vertex count → its shared all-zero accessor

    def accessor(self, array: np.ndarray, target: int | None = None, bounds: bool = False,
                 normalized: bool = False) -> int:
        a = np.asarray(array)
        width = 1 if a.ndim == 1 else int(np.prod(a.shape[1:]))
        flat = a.reshape(len(a), width)
        stored, stride = flat, None
        if target == G.ARRAY_BUFFER and (width * a.itemsize) % 4:
            # a vertex attribute's elements start on 4-byte boundaries: pad each (an int16
            # VEC3 takes 8 bytes, an int8 VEC3 4) and say so with byteStride
            element = width * a.itemsize
            pad = (-element % 4) // a.itemsize
            stored = np.concatenate([flat, np.zeros((len(flat), pad), flat.dtype)], axis=1)
            stride = element + pad * a.itemsize
        acc = G.Accessor(bufferView=self.blob.add(stored, target, stride),
                         componentType=_COMPONENTS[a.dtype], count=len(a), type=_TYPES[width],
                         normalized=normalized or None)
        if bounds:
            acc.min, acc.max = _bounds(flat)
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def sparse_accessor(self, count: int, indices: np.ndarray, values: np.ndarray,
                        bounds: bool = False, normalized: bool = False) -> int:
        """An accessor of ``count`` elements that are zero except ``values`` at the strictly
        increasing ``indices`` (glTF 2.0 §3.6.2.3): no base bufferView, so only the non-zero
        elements cost bytes. ``values`` keeps its dtype (float32, or int8 / int16 quantized)."""
        v = np.ascontiguousarray(values)
        if v.dtype == np.float64:
            v = v.astype(np.float32)
        width = 1 if v.ndim == 1 else int(np.prod(v.shape[1:]))
        flat = v.reshape(len(v), width)
        idx = np.asarray(indices).astype(_index_dtype(count))
        acc = G.Accessor(componentType=_COMPONENTS[v.dtype], count=count, type=_TYPES[width],
                         byteOffset=None, normalized=normalized or None,
                         sparse=G.Sparse(count=len(idx),
                                         indices=G.AccessorSparseIndices(
                                             bufferView=self.blob.add(idx),
                                             componentType=_COMPONENTS[idx.dtype]),
                                         values=G.AccessorSparseValues(
                                             bufferView=self.blob.add(flat))))
        if bounds:
            # the zeros of the base are elements too, so they count towards min / max
            lo, hi = _bounds(flat)
            if len(idx) < count:
                lo, hi = [min(x, 0.0) for x in lo], [max(x, 0.0) for x in hi]
            acc.min, acc.max = lo, hi
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def zero_accessor(self, count: int) -> int:
        """An all-zero VEC3 float accessor with no data at all (a bufferless accessor is zeros
        by the spec); shared by every target that does not move, since sparse.count must be
        at least 1."""
        if count not in self._zeros:
            self.accessors.append(G.Accessor(componentType=G.FLOAT, count=count, type="VEC3",
                                             byteOffset=None, min=[0.0] * 3, max=[0.0] * 3))
            self._zeros[count] = len(self.accessors) - 1
        return self._zeros[count]

    def quantized_target(self, values: np.ndarray) -> int:
        """A morph target attribute from (n, 3) int8 / int16 normalized values: only the
        vertices with a non-zero value, sparse, when that takes fewer bytes than dense (an
        all-zero one is the shared bufferless accessor)."""
        moving = np.flatnonzero(np.any(values != 0, axis=1))
        if len(moving) == 0:
            return self.zero_accessor(len(values))
        element = 3 * values.itemsize
        dense = len(values) * (element + (-element % 4))
        index_bytes = len(moving) * _index_dtype(len(values)).itemsize
        sparse = index_bytes + (-index_bytes % 4) + len(moving) * element
        if sparse < dense:
            return self.sparse_accessor(len(values), moving, values[moving], bounds=True,
                                        normalized=True)
        # morph target POSITION accessors must carry min / max
        return self.accessor(values, G.ARRAY_BUFFER, bounds=True, normalized=True)


def _index_dtype(count: int) -> np.dtype:
    """The smallest sparse index type glTF allows for indices below ``count``."""
    for dtype in (np.uint8, np.uint16, np.uint32):
        if count - 1 <= np.iinfo(dtype).max:
            return np.dtype(dtype)
    raise ValueError(f"{count} elements are too many for a glTF sparse accessor")


# -- morph basis ----------------------------------------------------------------------------------
def _worst_error(deltas: np.ndarray, weights: np.ndarray, basis: np.ndarray,
                 chunk: int = 64) -> float:
    """Largest vertex distance between ``deltas`` (F, 3n) and ``weights @ basis``, in
    chunks of frames so that no second (F, 3n) array is made."""
    worst = 0.0
    for s in range(0, len(deltas), chunk):
        r = deltas[s:s + chunk] - weights[s:s + chunk] @ basis
        worst = max(worst, float(np.sqrt((r.reshape(len(r), -1, 3) ** 2).sum(axis=2).max())))
    return worst


def _svd(deltas: np.ndarray, rank: int) -> tuple[np.ndarray, np.ndarray]:
    """(U·S (F, r), Vt (r, 3n)) of the leading ``rank`` singular triplets: exact (every
    triplet, from the F × F Gram matrix) for short takes, a randomized range finder with two
    power iterations (Halko, Martinsson & Tropp 2011) for long ones."""
    frames = len(deltas)
    if frames <= _EXACT_FRAMES or rank >= min(deltas.shape):
        d = deltas.astype(np.float64)
        values, vectors = np.linalg.eigh(d @ d.T)
        order = np.argsort(values)[::-1]
        s = np.sqrt(np.maximum(values[order], 0.0))
        keep = s > s[0] * 1e-9 if s[0] > 0 else np.zeros(len(s), bool)
        u = vectors[:, order][:, keep]
        vt = (u.T @ d) / s[keep][:, None]
        return u * s[keep], vt
    rng = np.random.default_rng(16)  # fixed: the same take always gives the same file
    y = deltas @ rng.standard_normal((deltas.shape[1], rank + 8)).astype(np.float32)
    for _ in range(2):
        q, _ = np.linalg.qr(y)
        y = deltas @ (deltas.T @ q)
    q, _ = np.linalg.qr(y.astype(np.float64))
    u_b, s, vt = np.linalg.svd(q.T @ deltas.astype(np.float64), full_matrices=False)
    return (q @ u_b[:, :rank]) * s[:rank], vt[:rank]


def morph_basis(deltas: np.ndarray, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """(weights (F, K), basis (K, n, 3)) with ``weights @ basis`` within ``tolerance`` of
    ``deltas`` (F, n, 3) at every vertex of every frame, for the smallest K found.

    Vertices that never move more than a quarter of the tolerance are zero in every basis
    vector (so sparse targets leave them out). K is searched by bisection on the leading
    singular vectors; the rank doubles while the tolerance is not met."""
    frames, n = deltas.shape[:2]
    flat = np.ascontiguousarray(deltas, dtype=np.float32).reshape(frames, 3 * n)
    reach = np.sqrt((flat.reshape(frames, n, 3) ** 2).sum(axis=2)).max(axis=0)
    still = reach <= _STILL_SHARE * tolerance
    fit = flat.copy()
    fit.reshape(frames, n, 3)[:, still] = 0.0
    if not fit.any():
        return np.zeros((frames, 0)), np.zeros((0, n, 3))
    limit = min(frames, 3 * n)
    rank = limit if frames <= _EXACT_FRAMES else min(limit, 64)
    while True:
        w, vt = _svd(fit, rank)
        lo, hi = 1, len(vt)
        if _worst_error(flat, w, vt) > tolerance:
            lo = hi + 1  # even every vector found is not enough
        while lo < hi:
            mid = (lo + hi) // 2
            if _worst_error(flat, w[:, :mid], vt[:mid]) <= tolerance:
                hi = mid
            else:
                lo = mid + 1
        if lo <= len(vt) or rank >= limit:
            k = min(lo, len(vt))
            return w[:, :k], vt[:k].reshape(k, n, 3)
        rank = min(limit, 2 * rank)


# -- rig ------------------------------------------------------------------------------------------
def element_rest_frames(rig: Rig, ids: Sequence[int]) -> np.ndarray:
    """(E, 4, 4) world rest frame of each element: a bone's tail with z along the bone, a box's
    centre and orientation. The joint node of element e sits at T_e(t) @ rest_frame_e."""
    out = np.tile(np.eye(4), (len(ids), 1, 1))
    for i, eid in enumerate(ids):
        if eid in rig.bones:
            bone = rig.bones[eid]
            out[i, :3, :3] = bone_frame(np.asarray(bone.tail), np.asarray(bone.end))
            out[i, :3, 3] = bone.tail
        else:
            box = rig.boxes[eid]
            out[i, :3, :3] = quat_to_matrix(box.orientation)
            out[i, :3, 3] = box.center
    return out


def element_parents(rig: Rig, ids: Sequence[int]) -> dict[int, int]:
    """Element id → parent element id (-1 = a root), from the connections' links in id order;
    an element two connections share keeps its first parent, and no cycle is ever made."""
    known = set(int(i) for i in ids)
    parent: dict[int, int] = {}
    for cid in sorted(rig.connections):
        for link_id in rig.connections[cid].links:
            link = rig.links.get(link_id)
            if link is None or link.child in parent or link.child not in known:
                continue
            if link.parent not in known or link.parent == link.child:
                continue
            p = link.parent
            while p in parent and p != link.child:  # walk up: refuse to close a loop
                p = parent[p]
            if p != link.child:
                parent[link.child] = link.parent
    return {int(e): parent.get(int(e), -1) for e in ids}


def joint_locals(bake: Bake, rest: np.ndarray, parents: Sequence[int]) -> np.ndarray:
    """(F, E, 4, 4) local transforms: inv(world of parent) @ world of joint (parent index -1 =
    the rig root at identity)."""
    world = np.einsum("feij,ejk->feik", bake.transforms, rest)
    local = world.copy()
    for e, p in enumerate(parents):
        if p >= 0:
            local[:, e] = np.linalg.inv(world[:, p]) @ world[:, e]
    return local


def _continuous_quats(mats: np.ndarray) -> np.ndarray:
    """(F, 4) xyzw quaternions with no sign flips between frames (LINEAR interpolation would
    otherwise swing the long way round)."""
    q = Rotation.from_matrix(mats).as_quat()
    for f in range(1, len(q)):
        if np.dot(q[f], q[f - 1]) < 0.0:
            q[f] = -q[f]
    return q


def _octahedron(tail: np.ndarray, end: np.ndarray, width: float) -> tuple[np.ndarray, np.ndarray]:
    frame = bone_frame(tail, end)
    x, y = frame[:, 0] * width, frame[:, 1] * width
    mid = tail + 0.2 * (end - tail)
    verts = np.array([tail, mid + x, mid + y, mid - x, mid - y, end])
    faces = np.array([[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 1, 4],
                      [5, 1, 2], [5, 2, 3], [5, 3, 4], [5, 4, 1]])
    return verts, faces


# -- export ---------------------------------------------------------------------------------------
@dataclass
class QuantizedHull:
    """The hull as written: int16 positions in its box (``position = scale · q / 32767 +
    offset``), int8 normals, and the morph basis in the same quantized units — each position
    target int16, or int8 when its share of the motion is small enough — with weights (F, K)
    whose columns carry each target's scale."""

    positions: np.ndarray  # (n, 3) int16
    normals: np.ndarray  # (n, 3) int8
    scale: float
    offset: np.ndarray  # (3,)
    weights: np.ndarray  # (F, K) float32
    position_targets: list[np.ndarray]  # K × (n, 3) int16 or int8
    normal_targets: list[np.ndarray] | None  # K × (n, 3) int8


def _top(values: np.ndarray) -> int:
    return I8 if values.dtype == np.int8 else I16


def _quantize(values: np.ndarray, dtype: type) -> np.ndarray:
    top = I8 if dtype is np.int8 else I16
    return np.clip(np.rint(values * top), -top, top).astype(dtype)


def decoded_frames(q: QuantizedHull, frames: slice = slice(None)) -> np.ndarray:
    """(F, n, 3) hull positions a glTF player shows at the frames (the reference decoder the
    tests hold the file to)."""
    weights = q.weights[frames].astype(np.float64)
    out = np.repeat((q.positions / I16).reshape(1, -1), len(weights), axis=0)
    if q.position_targets:
        targets = np.stack([t.reshape(-1) / _top(t) for t in q.position_targets])
        out += weights @ targets
    return out.reshape(len(weights), -1, 3) * q.scale + q.offset


def decoded_error(q: QuantizedHull, vertices: np.ndarray, chunk: int = 64) -> float:
    """The largest distance between a decoded vertex and ``vertices`` (F, n, 3), any frame."""
    worst = 0.0
    for s in range(0, len(vertices), chunk):
        d = decoded_frames(q, slice(s, s + chunk)) - vertices[s:s + chunk]
        worst = max(worst, float(np.sqrt((d ** 2).sum(axis=2).max())))
    return worst


def quantize_hull(bake: Bake, tolerance: float = MORPH_TOLERANCE, normals: bool = True,
                  progress: Progress | None = None) -> QuantizedHull:
    """The morph basis of ``bake``'s hull, quantized (see the module docstring);
    ``tolerance`` is a share of the hull's size (the diagonal of its rest box)."""
    rest = np.asarray(bake.rest_vertices, dtype=np.float64)
    faces = np.asarray(bake.faces, dtype=np.int64)
    lo, hi = rest.min(axis=0), rest.max(axis=0)
    size = float(np.linalg.norm(hi - lo)) or 1.0
    offset = 0.5 * (lo + hi)
    scale = float(0.5 * (hi - lo).max()) or 1.0
    rest_normals = vertex_normals(rest, faces)
    deltas = np.asarray(bake.vertices, dtype=np.float32) - rest.astype(np.float32)
    total = bake.frame_count + 3  # the fit, one per frame's normals, narrowing, writing
    weights, basis = morph_basis(deltas, _FIT_SHARE * tolerance * size)
    k = basis.shape[0]
    check_cancel(progress, 1, total)
    p_basis = basis / scale  # in the quantized units of the positions
    n_basis = None
    if normals and k:
        # least-squares normal targets for the same weights (normal equations, K × K)
        rhs = np.zeros((k, 3 * len(rest)))
        for f in range(bake.frame_count):
            nd = vertex_normals(np.asarray(bake.vertices[f], np.float64), faces) - rest_normals
            rhs += np.outer(weights[f], nd.reshape(-1))
            check_cancel(progress, 1 + f, total)
        n_basis = np.linalg.solve(weights.T @ weights, rhs).reshape(k, len(rest), 3)
    # each target uses its integers' whole range; its weight column takes the scale
    reach = np.abs(p_basis).reshape(k, -1).max(axis=1) if k else np.zeros(0)
    if n_basis is not None:
        reach = np.maximum(reach, np.abs(n_basis).reshape(k, -1).max(axis=1))
    reach = np.where(reach > 0, reach, 1.0)
    p_unit = p_basis / reach[:, None, None]
    q = QuantizedHull(
        positions=_quantize((rest - offset) / scale, np.int16),
        normals=_quantize(rest_normals, np.int8), scale=scale, offset=offset,
        weights=(weights * reach).astype(np.float32),
        position_targets=[_quantize(t, np.int16) for t in p_unit],
        normal_targets=None if n_basis is None else
        [_quantize(t / r, np.int8) for t, r in zip(n_basis, reach, strict=True)])
    if k:
        _narrow_targets(q, p_unit, np.asarray(bake.vertices), tolerance * size)
    check_cancel(progress, total - 1, total)
    return q


def _narrow_targets(q: QuantizedHull, p_unit: np.ndarray, vertices: np.ndarray,
                    limit: float) -> None:
    """Write the targets that move the hull least as int8 (half the bytes of int16), as many
    as keep every decoded vertex within ``limit`` (bisection on how many, smallest first)."""
    amplitude = np.abs(q.weights).max(axis=0) * np.abs(p_unit).reshape(len(p_unit), -1).max(axis=1)
    order = np.argsort(amplitude, kind="stable")
    wide = list(q.position_targets)
    narrow = [_quantize(t, np.int8) for t in p_unit]

    def use(m: int) -> None:
        q.position_targets = list(wide)
        for t in order[:m]:
            q.position_targets[t] = narrow[t]

    lo, hi = 0, len(order)
    while lo < hi:
        mid = (lo + hi + 1) // 2
        use(mid)
        if decoded_error(q, vertices) <= limit:
            lo = mid
        else:
            hi = mid - 1
    use(lo)


def export_glb(path: str | Path, puppet: Puppet, bake: Bake, progress: Progress | None = None,
               normals: bool = True, tolerance: float = MORPH_TOLERANCE) -> Path:
    """Write ``bake`` of ``puppet`` to ``path`` (.glb). ``progress(done, total)`` is called
    along the way; returning True cancels (raises Cancelled, nothing is written)."""
    w = _Writer()
    frames = bake.frame_count
    faces = np.asarray(bake.faces)
    n = len(bake.rest_vertices)
    total = frames + 3
    q = quantize_hull(bake, tolerance, normals, progress)
    attrs = G.Attributes(POSITION=w.accessor(q.positions, G.ARRAY_BUFFER, True, True),
                         NORMAL=w.accessor(q.normals, G.ARRAY_BUFFER, normalized=True)
                         if normals else None)
    hull = puppet.hull
    if hull is not None and hull.colors is not None and len(hull.colors) == n:
        # RGBA: 4-byte vertices keep the attribute aligned (RGB bytes would not be)
        rgba = np.full((n, 4), 255, dtype=np.uint8)
        rgba[:, :3] = np.asarray(hull.colors, dtype=np.uint8)
        attrs.COLOR_0 = w.accessor(rgba, G.ARRAY_BUFFER, normalized=True)
    index_type = np.uint16 if n <= 65535 else np.uint32
    indices = w.accessor(faces.reshape(-1).astype(index_type), G.ELEMENT_ARRAY_BUFFER,
                         bounds=True)
    targets = []
    for k in range(len(q.position_targets)):
        target = G.Attributes(POSITION=w.quantized_target(q.position_targets[k]))
        if q.normal_targets is not None:
            target.NORMAL = w.quantized_target(q.normal_targets[k])
        targets.append(target)
    base = [1.0, 1.0, 1.0, 1.0] if attrs.COLOR_0 is not None else [0.8, 0.68, 0.55, 1.0]
    material = G.Material(name="clay", doubleSided=True,
                          pbrMetallicRoughness=G.PbrMetallicRoughness(
                              baseColorFactor=base, metallicFactor=0.0, roughnessFactor=0.8))
    k = len(targets)
    meshes = [G.Mesh(name="hull", primitives=[G.Primitive(attributes=attrs, indices=indices,
                                                          material=0, targets=targets or None)],
                     weights=[float(v) for v in q.weights[0]] if k else None,
                     extras={"targetNames": [f"basis_{i:02d}" for i in range(k)],
                             "morphTolerance": tolerance})]
    # node 0 carries the whole-puppet motion; the hull and the rig hang below it. The hull
    # node's uniform scale and translation dequantize its positions (KHR_mesh_quantization)
    nodes = [G.Node(name=bake.name, children=[1]),
             G.Node(name="hull", mesh=0, scale=[q.scale] * 3,
                    translation=[float(v) for v in q.offset])]
    scene_nodes = [0]

    # one input accessor for every channel: frame f at f / fps
    times = w.accessor(bake.times().astype(np.float32), bounds=True)
    samplers: list[G.AnimationSampler] = []
    channels: list[G.AnimationChannel] = []
    if k:
        samplers.append(G.AnimationSampler(input=times, output=w.accessor(q.weights.reshape(-1)),
                                           interpolation="LINEAR"))
        channels.append(G.AnimationChannel(sampler=0, target=G.AnimationChannelTarget(
            node=1, path="weights")))
    _animate_trs(w, bake.model, 0, nodes, samplers, channels, times)
    skins: list[G.Skin] = []
    ids = [int(e) for e in bake.element_ids]
    if ids:
        _add_rig(w, puppet.rig, bake, ids, nodes, meshes, skins, samplers, channels, scene_nodes,
                 times)

    gltf = G.GLTF2(asset=G.Asset(version="2.0", generator=GENERATOR),
                   extensionsUsed=[QUANTIZATION], extensionsRequired=[QUANTIZATION],
                   scene=0, scenes=[G.Scene(name=bake.name, nodes=scene_nodes)], nodes=nodes,
                   meshes=meshes, materials=[material], skins=skins,
                   animations=[G.Animation(name="take", samplers=samplers, channels=channels,
                                           extras={"fps": bake.fps, "frames": frames})],
                   accessors=w.accessors, bufferViews=w.blob.views,
                   buffers=[G.Buffer(byteLength=len(w.blob.data))])
    gltf.set_binary_blob(bytes(w.blob.data))
    data = b"".join(gltf.save_to_bytes())
    check_cancel(progress, total, total)
    return atomic_write_bytes(path, data, keep_backup=False)


def _add_rig(w: _Writer, rig: Rig, bake: Bake, ids: list[int], nodes: list[G.Node],
             meshes: list[G.Mesh], skins: list[G.Skin], samplers: list[G.AnimationSampler],
             channels: list[G.AnimationChannel], scene_nodes: list[int], times: int) -> None:
    rest = element_rest_frames(rig, ids)
    parent_of = element_parents(rig, ids)
    index = {e: i for i, e in enumerate(ids)}
    parents = [index[parent_of[e]] if parent_of[e] >= 0 else -1 for e in ids]
    local = joint_locals(bake, rest, parents)
    rest_local = joint_locals(Bake(bake.fps, bake.element_ids, np.tile(np.eye(4), (1, len(ids),
                                   1, 1)), bake.vertices[:1], bake.faces, bake.rest_vertices),
                              rest, parents)[0]
    root = len(nodes)
    first_joint = root + 1
    nodes.append(G.Node(name="rig", children=[first_joint + e for e, p in enumerate(parents)
                                              if p < 0]))
    nodes[0].children.append(root)
    names = element_names(rig, ids)
    for e, name in enumerate(names):
        quat = _continuous_quats(rest_local[e:e + 1, :3, :3])[0]
        nodes.append(G.Node(name=name, translation=[float(v) for v in rest_local[e, :3, 3]],
                            rotation=[float(v) for v in quat],
                            children=[first_joint + c for c, p in enumerate(parents) if p == e]))
        _animate_trs(w, local[:, e], first_joint + e, nodes, samplers, channels, times)
    # inverse bind matrices: glTF stores column-major, so write each transpose's rows
    joints = [root, *range(first_joint, first_joint + len(ids))]
    ibm = np.concatenate([np.eye(4)[None], np.linalg.inv(rest)]).transpose(0, 2, 1)
    skins.append(G.Skin(name="rig", joints=joints, skeleton=root,
                        inverseBindMatrices=w.accessor(ibm.astype(np.float32).reshape(-1, 16))))
    _add_proxy(w, rig, ids, rest, nodes, meshes, scene_nodes)


def _animate_trs(w: _Writer, mats: np.ndarray, node: int, nodes: list[G.Node],
                 samplers: list[G.AnimationSampler], channels: list[G.AnimationChannel],
                 times: int) -> None:
    """Translation and rotation channels of one node from (F, 4, 4) rigid local transforms
    (on the shared clock ``times``); the node's static TRS is frame 0."""
    translation = mats[:, :3, 3].astype(np.float32)
    rotation = _continuous_quats(mats[:, :3, :3]).astype(np.float32)
    if nodes[node].translation is None:
        nodes[node].translation = [float(v) for v in translation[0]]
        nodes[node].rotation = [float(v) for v in rotation[0]]
    for path, values in (("translation", translation), ("rotation", rotation)):
        samplers.append(G.AnimationSampler(input=times, output=w.accessor(values),
                                           interpolation="LINEAR"))
        channels.append(G.AnimationChannel(sampler=len(samplers) - 1,
                                           target=G.AnimationChannelTarget(node=node, path=path)))


def _add_proxy(w: _Writer, rig: Rig, ids: list[int], rest: np.ndarray, nodes: list[G.Node],
               meshes: list[G.Mesh], scene_nodes: list[int]) -> None:
    """One octahedron per element, weight 1 on its own joint (joint 0 is the rig root)."""
    verts, faces, joints = [], [], []
    for e, eid in enumerate(ids):
        if eid in rig.bones:
            bone = rig.bones[eid]
            tail, end = np.asarray(bone.tail, float), np.asarray(bone.end, float)
        else:
            box = rig.boxes[eid]
            axis = rest[e, :3, :3] @ np.array([0.0, 0.0, float(box.half_extents[2])])
            tail, end = box.center - axis, box.center + axis
        length = float(np.linalg.norm(end - tail)) or 1e-3
        v, f = _octahedron(tail, end if length > 1e-9 else tail + [0, 0, 1e-3], 0.1 * length)
        faces.append(f + sum(len(x) for x in verts))
        verts.append(v)
        joints.append(np.full(len(v), e + 1))
    v = np.concatenate(verts).astype(np.float32)
    joint_array = np.zeros((len(v), 4), dtype=np.uint16)
    joint_array[:, 0] = np.concatenate(joints)
    weight_array = np.zeros((len(v), 4), dtype=np.float32)
    weight_array[:, 0] = 1.0
    attrs = G.Attributes(POSITION=w.accessor(v, G.ARRAY_BUFFER, bounds=True),
                         JOINTS_0=w.accessor(joint_array, G.ARRAY_BUFFER),
                         WEIGHTS_0=w.accessor(weight_array, G.ARRAY_BUFFER))
    indices = w.accessor(np.concatenate(faces).astype(np.uint32).reshape(-1),
                         G.ELEMENT_ARRAY_BUFFER, bounds=True)
    meshes.append(G.Mesh(name="rig proxy", primitives=[G.Primitive(attributes=attrs,
                                                                    indices=indices)]))
    nodes.append(G.Node(name="rig proxy", mesh=len(meshes) - 1, skin=0))
    scene_nodes.append(len(nodes) - 1)
