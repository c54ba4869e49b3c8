"""GLB export of a baked take (glTF 2.0 binary, written with pygltflib).

What is in the file:

- **hull** — the puppet's hull at rest (positions, normals, vertex colours when painted) with
  one morph target per frame holding that frame's simulated skin (position and normal deltas
  from rest). A weights animation switches frame f's target to 1 at time f / fps (LINEAR, so
  players between two frames blend the two skins). ``mesh.extras.targetNames`` names them
  ``frame_0000`` …
- **rig** — every bone and box as a joint node (hierarchy from the connections' links), a
  glTF skin with inverse bind matrices, and translation + rotation channels per joint on the
  same clock. The skin is bound to a small proxy mesh (one octahedron per bone, rigidly on its
  joint) so that tools show the skeleton moving; the hull is *not* skinned, because its
  morph targets already hold the whole deformation (skinning it too would move it twice).

Size stays linear in the take's length: the weights track (frames × frames values, all zero but
the diagonal) is a sparse accessor over a zero base, a target whose vertices all stay put is one
shared bufferless (all-zero) accessor, and a target is sparse whenever its moving vertices'
indices + values take fewer bytes than the dense array. Nothing is quantised: every position,
normal and weight stays float32.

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

SPARSE_TOLERANCE = 1e-5  # of the hull's size: deltas below it are stored as exact zeros
GENERATOR = "Puppet Studio"


@dataclass
class _Blob:
    """One binary buffer with 4-byte aligned buffer views."""

    data: bytearray = field(default_factory=bytearray)
    views: list[G.BufferView] = field(default_factory=list)

    def add(self, array: np.ndarray, target: int | None = None) -> int:
        raw = np.ascontiguousarray(array).tobytes()
        self.data += b"\0" * (-len(self.data) % 4)
        self.views.append(G.BufferView(buffer=0, byteOffset=len(self.data), byteLength=len(raw),
                                       target=target))
        self.data += raw
        return len(self.views) - 1


_TYPES = {1: "SCALAR", 3: "VEC3", 4: "VEC4", 16: "MAT4"}
_COMPONENTS = {np.dtype(np.float32): G.FLOAT, np.dtype(np.uint32): G.UNSIGNED_INT,
               np.dtype(np.uint16): G.UNSIGNED_SHORT, np.dtype(np.uint8): G.UNSIGNED_BYTE}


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
        acc = G.Accessor(bufferView=self.blob.add(flat, target), componentType=_COMPONENTS[a.dtype],
                         count=len(a), type=_TYPES[width], normalized=normalized or None)
        if bounds:
            acc.min = [float(v) for v in flat.min(axis=0)]
            acc.max = [float(v) for v in flat.max(axis=0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def sparse_accessor(self, count: int, indices: np.ndarray, values: np.ndarray,
                        bounds: bool = False) -> int:
        """A float accessor of ``count`` elements that are zero except ``values`` at the
        strictly increasing ``indices`` (glTF 2.0 §3.6.2.3): no base bufferView, so only the
        non-zero elements cost bytes."""
        v = np.ascontiguousarray(values, dtype=np.float32)
        width = 1 if v.ndim == 1 else int(np.prod(v.shape[1:]))
        idx = np.asarray(indices).astype(_index_dtype(count))
        acc = G.Accessor(componentType=G.FLOAT, count=count, type=_TYPES[width], byteOffset=None,
                         sparse=G.Sparse(count=len(idx),
                                         indices=G.AccessorSparseIndices(
                                             bufferView=self.blob.add(idx),
                                             componentType=_COMPONENTS[idx.dtype]),
                                         values=G.AccessorSparseValues(
                                             bufferView=self.blob.add(v.reshape(len(v), width)))))
        if bounds:
            # the zeros of the base are elements too, so they count towards min / max
            flat = v.reshape(len(v), width)
            zero = np.zeros(width, np.float32) if len(idx) < count else flat[0]
            acc.min = [float(x) for x in np.minimum(flat.min(axis=0), zero)]
            acc.max = [float(x) for x in np.maximum(flat.max(axis=0), zero)]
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

    def delta_accessor(self, delta: np.ndarray, tolerance: float) -> int:
        """A VEC3 float delta (a morph target): deltas within ``tolerance`` become exact zeros,
        and the moving vertices are written sparse when that takes fewer bytes than dense."""
        d = np.ascontiguousarray(delta, dtype=np.float32)
        moving = np.flatnonzero(np.abs(d).max(axis=1) > tolerance)
        if len(moving) == 0:
            return self.zero_accessor(len(d))
        if _sparse_bytes(len(moving), len(d), 3) < _dense_bytes(len(d), 3):
            return self.sparse_accessor(len(d), moving, d[moving], bounds=True)
        d_kept = np.zeros_like(d)
        d_kept[moving] = d[moving]
        # morph target POSITION accessors must carry min / max
        return self.accessor(d_kept, G.ARRAY_BUFFER, bounds=True)


def _index_dtype(count: int) -> np.dtype:
    """The smallest sparse index type glTF allows for indices below ``count``."""
    for dtype in (np.uint8, np.uint16, np.uint32):
        if count - 1 <= np.iinfo(dtype).max:
            return np.dtype(dtype)
    raise ValueError(f"{count} elements are too many for a glTF sparse accessor")


def _dense_bytes(count: int, width: int) -> int:
    return 4 * width * count


def _sparse_bytes(moving: int, count: int, width: int) -> int:
    """Bytes of a sparse float accessor: its indices (padded to 4) and values."""
    index_bytes = moving * _index_dtype(count).itemsize
    return index_bytes + (-index_bytes % 4) + 4 * width * moving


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
def export_glb(path: str | Path, puppet: Puppet, bake: Bake, progress: Progress | None = None,
               normals: bool = True) -> Path:
    """Write ``bake`` of ``puppet`` to ``path`` (.glb). ``progress(done, total)`` is called per
    frame; returning True cancels (raises Cancelled, nothing is written)."""
    w = _Writer()
    frames = bake.frame_count
    rest = np.asarray(bake.rest_vertices, dtype=np.float64)
    faces = np.asarray(bake.faces, dtype=np.uint32)
    size = float(np.linalg.norm(rest.max(axis=0) - rest.min(axis=0))) or 1.0
    rest_normals = vertex_normals(rest, faces)

    attrs = G.Attributes(POSITION=w.accessor(rest.astype(np.float32), G.ARRAY_BUFFER, True),
                         NORMAL=w.accessor(rest_normals.astype(np.float32), G.ARRAY_BUFFER)
                         if normals else None)
    hull = puppet.hull
    if hull is not None and hull.colors is not None and len(hull.colors) == len(rest):
        # RGBA: 4-byte vertices keep the attribute aligned (RGB bytes would not be)
        rgba = np.full((len(rest), 4), 255, dtype=np.uint8)
        rgba[:, :3] = np.asarray(hull.colors, dtype=np.uint8)
        attrs.COLOR_0 = w.accessor(rgba, G.ARRAY_BUFFER, normalized=True)
    indices = w.accessor(faces.reshape(-1), G.ELEMENT_ARRAY_BUFFER, bounds=True)
    targets = []
    total = frames * 2
    for f in range(frames):
        verts = bake.vertices[f].astype(np.float64)
        target = G.Attributes(POSITION=w.delta_accessor(verts - rest, SPARSE_TOLERANCE * size))
        if normals:
            target.NORMAL = w.delta_accessor(vertex_normals(verts, faces) - rest_normals, 1e-4)
        targets.append(target)
        check_cancel(progress, f + 1, total)
    base = [1.0, 1.0, 1.0, 1.0] if attrs.COLOR_0 is not None else [0.8, 0.68, 0.55, 1.0]
    material = G.Material(name="clay", doubleSided=True,
                          pbrMetallicRoughness=G.PbrMetallicRoughness(
                              baseColorFactor=base, metallicFactor=0.0, roughnessFactor=0.8))
    first = [0.0] * frames
    first[0] = 1.0
    meshes = [G.Mesh(name="hull", primitives=[G.Primitive(attributes=attrs, indices=indices,
                                                          material=0, targets=targets)],
                     weights=first, extras={"targetNames": [f"frame_{f:04d}"
                                                            for f in range(frames)]})]
    # node 0 carries the whole-puppet motion; the hull and the rig hang below it
    nodes = [G.Node(name=bake.name, children=[1]), G.Node(name="hull", mesh=0)]
    scene_nodes = [0]

    # one input accessor for every channel: frame f at f / fps
    times = w.accessor(bake.times().astype(np.float32), bounds=True)
    samplers = [G.AnimationSampler(input=times, output=_weights_track(w, frames),
                                   interpolation="LINEAR")]
    channels = [G.AnimationChannel(sampler=0, target=G.AnimationChannelTarget(node=1,
                                                                              path="weights"))]
    _animate_trs(w, bake.model, 0, nodes, samplers, channels)
    skins: list[G.Skin] = []
    ids = [int(e) for e in bake.element_ids]
    if ids:
        _add_rig(w, puppet.rig, bake, ids, nodes, meshes, skins, samplers, channels, scene_nodes)
    check_cancel(progress, frames + frames // 2, total)

    gltf = G.GLTF2(asset=G.Asset(version="2.0", generator=GENERATOR),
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


def _weights_track(w: _Writer, frames: int) -> int:
    """The morph weights output: keyframe f holds weight 1 on target f and 0 on the others,
    i.e. the identity matrix flattened (frames × frames). Only its diagonal is non-zero, so it is
    written sparse — O(frames) bytes where a dense track grows with the square of the take."""
    diagonal = np.arange(frames, dtype=np.int64) * (frames + 1)  # row f, column f
    return w.sparse_accessor(frames * frames, diagonal, np.ones(frames, np.float32))


def _add_rig(w: _Writer, rig: Rig, bake: Bake, ids: list[int], nodes: list[G.Node],
             meshes: list[G.Mesh], skins: list[G.Skin], samplers: list[G.AnimationSampler],
             channels: list[G.AnimationChannel], scene_nodes: list[int]) -> None:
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
        _animate_trs(w, local[:, e], first_joint + e, nodes, samplers, channels)
    # inverse bind matrices: glTF stores column-major, so write each transpose's rows
    joints = [root, *range(first_joint, first_joint + len(ids))]
    ibm = np.concatenate([np.eye(4)[None], np.linalg.inv(rest)]).transpose(0, 2, 1)
    skins.append(G.Skin(name="rig", joints=joints, skeleton=root,
                        inverseBindMatrices=w.accessor(ibm.astype(np.float32).reshape(-1, 16))))
    _add_proxy(w, rig, ids, rest, nodes, meshes, scene_nodes)


def _animate_trs(w: _Writer, mats: np.ndarray, node: int, nodes: list[G.Node],
                 samplers: list[G.AnimationSampler], channels: list[G.AnimationChannel]) -> None:
    """Translation and rotation channels of one node from (F, 4, 4) rigid local transforms
    (on the shared clock of sampler 0); the node's static TRS is frame 0."""
    translation = mats[:, :3, 3].astype(np.float32)
    rotation = _continuous_quats(mats[:, :3, :3]).astype(np.float32)
    if nodes[node].translation is None:
        nodes[node].translation = [float(v) for v in translation[0]]
        nodes[node].rotation = [float(v) for v in rotation[0]]
    for path, values in (("translation", translation), ("rotation", rotation)):
        samplers.append(G.AnimationSampler(input=samplers[0].input, output=w.accessor(values),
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
