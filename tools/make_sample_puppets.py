"""Generate the bundled sample puppets in ``resources/puppets/`` procedurally.

Every puppet is a watertight trimesh built from primitives and manifold booleans, an inner
layer built by the studio's own ``build_inner_layer``, and a rig whose bones are already cut
(bound points = inner-layer points inside each bone's influence superquadric, eq. 3.1).

    .venv/bin/python tools/make_sample_puppets.py            # all puppets
    .venv/bin/python tools/make_sample_puppets.py frog egg   # some of them

The output is deterministic: no randomness, vertices rounded to a fixed grid, every float
written at a fixed precision, inner points in a canonical order, so running the script twice
writes identical bytes. Another CPU's arithmetic differs in the last bits (SIMD and FMA paths in
numpy, BLAS and the single-precision ray engine), so the committed files are checked against a
fresh generation by structure, with floats within ``TOLERANCE`` (``stale_differences``;
``--check`` runs it from the command line):

    .venv/bin/python tools/make_sample_puppets.py --check    # exit 1 when a sample is stale

Puppets: ``frog`` (the flagship hand puppet: wide mouth slit, upper/lower lip chains, hand
model with four fingers on the upper lip and the thumb on the lower lip), ``teddy`` (arms and
ears as chains), and the thesis's small CCD demos of figs. 5.19-5.23: ``sheet`` ("Blech"),
``sharkfin``, ``lamp`` and ``egg``.
"""

from __future__ import annotations

import math
import re
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a plain script from the repository
    sys.path.insert(0, str(ROOT))

from app.model.geometry import vec3  # noqa: E402
from app.model.hand import FingerObject, HandModel, default_finger_objects  # noqa: E402
from app.model.inner_layer import build_inner_layer  # noqa: E402
from app.model.io.mesh_io import hull_from_arrays, save_mesh  # noqa: E402
from app.model.puppet import InnerLayer, InnerLayerParameters, Puppet  # noqa: E402
from app.model.rig import (  # noqa: E402
    Bone,
    Connection,
    Link,
    LinkType,
    Magnet,
    Rig,
    Superquadric,
    bone_frame,
)
from app.model.skin_parameters import SKIN_PRESETS, SkinParameters  # noqa: E402
from app.solver.cut import cut_bones  # noqa: E402

OUT_DIR = ROOT / "resources" / "puppets"
VERTEX_DECIMALS = 5  # hull vertices are rounded to this many decimals (a 1e-5 grid)
# Every float in the written files is rounded to this many decimals: a last-bit difference in
# another CPU's arithmetic then changes no digit (except for a value that lies right on a
# rounding boundary, which moves one unit: far inside TOLERANCE).
DECIMALS = 9
# A committed sample is stale when a float differs from a fresh generation's by more than this
# (a moved node, a changed radius), or anything else differs at all (structure, counts, ids,
# bindings). 1e-6 of a unit is 1 µm on a puppet 1-2 units tall and 1,000 rounding units.
TOLERANCE = 1e-6
LOCKED = (0.0, 0.0)  # a plane range shrunk to zero removes that DOF (THESIS §4)


# --------------------------------------------------------------------------- geometry


def _transform(mesh: trimesh.Trimesh, matrix: np.ndarray) -> trimesh.Trimesh:
    mesh = mesh.copy()
    mesh.apply_transform(matrix)
    return mesh


def ellipsoid(center: Sequence[float], radii: Sequence[float], subdivisions: int = 3
              ) -> trimesh.Trimesh:
    mesh = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    matrix = np.diag([*radii, 1.0])
    matrix[:3, 3] = center
    return _transform(mesh, matrix)


def _align_z(direction: np.ndarray) -> np.ndarray:
    """4x4 rotation taking +Z onto ``direction`` (unit)."""
    z = np.array([0.0, 0.0, 1.0])
    d = direction / np.linalg.norm(direction)
    axis = np.cross(z, d)
    s, c = float(np.linalg.norm(axis)), float(np.dot(z, d))
    if s < 1e-12:
        return np.eye(4) if c > 0 else trimesh.transformations.rotation_matrix(math.pi, [1, 0, 0])
    return trimesh.transformations.rotation_matrix(math.atan2(s, c), axis / s)


def capsule_between(a: Sequence[float], b: Sequence[float], radius: float,
                    count: tuple[int, int] = (24, 24)) -> trimesh.Trimesh:
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    mesh = trimesh.creation.capsule(height=float(np.linalg.norm(b - a)), radius=radius,
                                    count=list(count))
    # trimesh's capsule is centred on the origin along Z
    matrix = _align_z(b - a)
    matrix[:3, 3] = (a + b) / 2
    return _transform(mesh, matrix)


def revolve_y(profile: Sequence[tuple[float, float]], sections: int = 48,
              center: Sequence[float] = (0.0, 0.0, 0.0), axis: Sequence[float] = (0, 1, 0)
              ) -> trimesh.Trimesh:
    """Solid of revolution of a (radius, height) profile that starts and ends on the axis,
    revolved about ``axis`` (default +Y) through ``center``."""
    mesh = trimesh.creation.revolve(np.asarray(profile, dtype=np.float64), sections=sections)
    matrix = _align_z(np.asarray(axis, dtype=np.float64))
    matrix[:3, 3] = center
    return _transform(mesh, matrix)


def loft(rings: Sequence[np.ndarray]) -> trimesh.Trimesh:
    """Closed tube through rings of equal vertex count (each (k, 3), same winding), capped at
    both ends by a fan around the ring centroid."""
    rings = [np.asarray(ring, dtype=np.float64) for ring in rings]
    k = len(rings[0])
    vertices = [*rings, rings[0].mean(axis=0)[None], rings[-1].mean(axis=0)[None]]
    verts = np.concatenate(vertices)
    faces = []
    for i in range(len(rings) - 1):
        for j in range(k):
            a, b = i * k + j, i * k + (j + 1) % k
            c, d = a + k, b + k
            faces += [[a, b, d], [a, d, c]]
    first, last = len(rings) * k, len(rings) * k + 1
    top = (len(rings) - 1) * k
    for j in range(k):
        faces.append([first, (j + 1) % k, j])
        faces.append([last, top + j, top + (j + 1) % k])
    mesh = trimesh.Trimesh(verts, np.asarray(faces), process=True)
    mesh.fix_normals()
    return mesh


def union(parts: Sequence[trimesh.Trimesh]) -> trimesh.Trimesh:
    return trimesh.boolean.union(list(parts), engine="manifold")


def difference(base: trimesh.Trimesh, cutters: Sequence[trimesh.Trimesh]) -> trimesh.Trimesh:
    return trimesh.boolean.difference([base, *cutters], engine="manifold")


def smooth(mesh: trimesh.Trimesh, iterations: int = 8) -> trimesh.Trimesh:
    """Taubin smoothing rounds the creases where primitives meet without shrinking."""
    mesh = mesh.copy()
    trimesh.smoothing.filter_taubin(mesh, lamb=0.5, nu=-0.53, iterations=iterations)
    return mesh


def mouth_slit(half_width: float, y: float, front_z: float, back_z: float,
               gape: float, spacing: float = 0.03) -> trimesh.Trimesh:
    """A thin wedge cut in from the front: ``gape`` high at the front centre, closing to a
    hairline toward the back (``back_z``) and toward the mouth corners (+-half_width), so
    seen from the front the mouth is a wide lens and the jaws stay joined at the back.

    Its half height at (u = x / half_width, s = (z - back_z) / (front_z - back_z)) is
    hair + (gape / 2 - hair) * s * (1 - u^2), tessellated on a grid of about ``spacing``: the
    boolean keeps the cutter's triangles as the lips' inner faces, so the lips get a regular
    grid that can bend with the rig (a plain convex wedge gave lips made of a few huge
    sliver triangles, 1.08 long and hair thin, which fold instead of bending; issue 13)."""
    hair = 0.006
    nu = max(2, math.ceil(2.0 * half_width / spacing))
    ns = max(1, math.ceil((front_z - back_z) / spacing))
    us = np.linspace(-1.0, 1.0, nu + 1)
    ss = np.linspace(0.0, 1.0, ns + 1)
    uu, sv = np.meshgrid(us, ss)  # (ns + 1, nu + 1): row i = depth s, column j = across u
    half = hair + (gape / 2 - hair) * sv * (1.0 - uu**2)
    x, z = half_width * uu, back_z + (front_z - back_z) * sv
    top = np.stack([x, y + half, z], axis=-1).reshape(-1, 3)
    bottom = np.stack([x, y - half, z], axis=-1).reshape(-1, 3)
    count = (ns + 1) * (nu + 1)

    def at(i: int, j: int, lower: bool = False) -> int:
        return i * (nu + 1) + j + (count if lower else 0)

    faces = []

    def quad(a: int, b: int, c: int, d: int) -> None:
        faces.extend([[a, b, c], [a, c, d]])

    for i in range(ns):
        for j in range(nu):
            quad(at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j))
            quad(at(i, j, True), at(i + 1, j, True), at(i + 1, j + 1, True), at(i, j + 1, True))
    for i in range(ns):  # the hairline walls at the two mouth corners
        for j, flip in ((0, False), (nu, True)):
            a, b = at(i, j), at(i + 1, j)
            c, d = at(i + 1, j, True), at(i, j, True)
            quad(*((a, d, c, b) if flip else (a, b, c, d)))
    for j in range(nu):  # the back wall (the hinge's hairline) and the front (in the air)
        for i, flip in ((0, False), (ns, True)):
            a, b = at(i, j), at(i, j + 1)
            c, d = at(i, j + 1, True), at(i, j, True)
            quad(*((a, d, c, b) if flip else (a, b, c, d)))
    mesh = trimesh.Trimesh(np.vstack([top, bottom]), np.asarray(faces), process=True)
    mesh.fix_normals()
    if not (mesh.is_watertight and mesh.volume > 0):
        raise RuntimeError("the mouth slit cutter is not a clean solid")
    return mesh


def pupil_dome(eye_center: Sequence[float], eye_radius: float, look: Sequence[float],
               radius: float) -> trimesh.Trimesh:
    """A low dome standing out of an eye bulb toward ``look`` (smoothed into the eye with
    the rest of the head): its rim catches the light, so the pupil reads even in a
    single-colour shaded view, and it has no sharp edge to fold."""
    look = np.asarray(look, dtype=np.float64) / np.linalg.norm(look)
    dome = ellipsoid((0.0, 0.0, 0.0), (radius, radius, 0.05), subdivisions=2)
    matrix = _align_z(look)
    matrix[:3, 3] = np.asarray(eye_center) + look * (eye_radius - 0.01)
    return _transform(dome, matrix)


def finish(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Round to the grid, drop what rounding made degenerate, check it is a clean solid."""
    # decimal rounding (not k * 1e-5, whose products print as 0.30000000000000004)
    mesh = trimesh.Trimesh(np.round(mesh.vertices, VERTEX_DECIMALS), mesh.faces, process=True)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.remove_unreferenced_vertices()
    mesh.fix_normals()
    if not (mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0):
        raise RuntimeError("generated mesh is not a clean solid")
    return mesh


def _triangle_quality(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """1 for an equilateral triangle, 0 for a degenerate one (4 sqrt(3) area / sum of
    squared edges)."""
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    area2 = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    e2 = ((b - a) ** 2).sum(1) + ((c - b) ** 2).sum(1) + ((a - c) ** 2).sum(1)
    return 2.0 * math.sqrt(3.0) * area2 / np.maximum(e2, 1e-300)


def collapse_short_edges(mesh: trimesh.Trimesh, min_length: float,
                         min_quality: float = 0.05,
                         sides: np.ndarray | None = None) -> trimesh.Trimesh:
    """Every edge shorter than ``min_length`` collapsed to its midpoint where that keeps the
    surface a clean manifold: the two vertices' common neighbours are just the two opposite
    corners (the link condition), no surrounding face turns by more than 60° and none gets
    worse than ``min_quality`` (or than it was). A boolean leaves slivers where the cutter
    meets the body (the frog's lip rims and mouth corners: edges of 1e-5 and triangles of
    no area), and a sliver flips through its neighbours at the slightest non-rigid motion
    (issue 13: the frog's last crossing triangle pairs under talk were there).
    ``sides`` (one label per vertex, 0 for none) keeps apart what must stay apart: an edge
    between two different non-zero labels (the upper and the lower lip where a slit's rim
    meets the body) is never collapsed, so no collapse welds the lips together."""
    v = np.array(mesh.vertices, dtype=np.float64)
    f = np.array(mesh.faces, dtype=np.int64)
    alive = np.ones(len(f), dtype=bool)
    while True:
        faces_of: list[list[int]] = [[] for _ in range(len(v))]
        for t in np.flatnonzero(alive).tolist():
            for x in f[t].tolist():
                faces_of[x].append(t)
        live = f[alive]
        edges = np.unique(np.sort(np.vstack([live[:, [0, 1]], live[:, [1, 2]],
                                             live[:, [2, 0]]]), axis=1), axis=0)
        length = np.linalg.norm(v[edges[:, 0]] - v[edges[:, 1]], axis=1)
        touched = np.zeros(len(v), dtype=bool)
        done = 0
        for k in np.argsort(length, kind="stable").tolist():
            if length[k] >= min_length:
                break
            u, w = (int(x) for x in edges[k])
            if touched[u] or touched[w]:
                continue  # one collapse per neighbourhood and pass: the faces_of stay true
            if sides is not None and sides[u] != sides[w] and sides[u] and sides[w]:
                continue
            shared = [t for t in faces_of[u] if w in f[t]]
            if len(shared) != 2:
                continue
            opposite = {int(x) for t in shared for x in f[t]} - {u, w}
            around_u = {int(x) for t in faces_of[u] for x in f[t]} - {u}
            around_w = {int(x) for t in faces_of[w] for x in f[t]} - {w}
            if around_u & around_w != opposite:
                continue
            ring = sorted((set(faces_of[u]) | set(faces_of[w])) - set(shared))
            old = f[ring]
            new = np.where(old == w, u, old)
            moved = v.copy()
            moved[u] = 0.5 * (v[u] + v[w])
            before = np.cross(v[old[:, 1]] - v[old[:, 0]], v[old[:, 2]] - v[old[:, 0]])
            after = np.cross(moved[new[:, 1]] - moved[new[:, 0]],
                             moved[new[:, 2]] - moved[new[:, 0]])
            cos = np.einsum("ij,ij->i", before, after) / np.maximum(
                np.linalg.norm(before, axis=1) * np.linalg.norm(after, axis=1), 1e-300)
            if (cos < 0.5).any():
                continue
            q_new, q_old = _triangle_quality(moved, new), _triangle_quality(v, old)
            if ((q_new < min_quality) & (q_new < q_old)).any():
                continue
            v[u] = moved[u]
            f[ring] = new
            alive[shared] = False
            touched[list(around_u | around_w | {u, w})] = True
            done += 1
        if done == 0:
            break
    out = trimesh.Trimesh(v, f[alive], process=True)
    out.remove_unreferenced_vertices()
    return out


# --------------------------------------------------------------------------- rig helpers


def influence(tail: np.ndarray, end: np.ndarray, across: Sequence[float], r_across: float,
              r_other: float, r_along: float | None = None, e: float = 1.0, n: float = 1.0
              ) -> Superquadric:
    """A superquadric for the bone tail→end: ``r_across`` along the local axis (x or y) that
    is closest to the world direction ``across``, ``r_other`` along the other one, ``r_along``
    (default: a little over half the bone) along the bone."""
    frame = bone_frame(tail, end)
    across = np.asarray(across, dtype=np.float64)
    x_is_across = abs(frame[:, 0] @ across) >= abs(frame[:, 1] @ across)
    rx, ry = (r_across, r_other) if x_is_across else (r_other, r_across)
    length = float(np.linalg.norm(end - tail))
    rz = 0.55 * length if r_along is None else r_along
    return Superquadric(radii=vec3(rx, ry, rz), e=e, n=n)


def local_axis(tail: np.ndarray, end: np.ndarray, world_axis: Sequence[float]) -> int:
    """Index (0 = x, 1 = y, 2 = z) of the bone-frame axis closest to a world axis: links
    name their free axes in their parent bone's frame."""
    frame = bone_frame(tail, end)
    return int(np.argmax(np.abs(frame.T @ np.asarray(world_axis, dtype=np.float64))))


AXIS_PLANE = ("YZ", "XZ", "XY")  # rotation about local x moves points in the YZ plane, ...


def rotation_link(rig: Rig, link_id: int, parent: int, child: int,
                  limits: dict[Sequence[float], tuple[float, float]], stiffness: float = 1.0,
                  max_step_deg: float = 15.0) -> Link:
    """A rotation link at the joint between parent and child whose free axes are given as
    world axes with angle ranges in degrees; every other plane is locked."""
    p = rig.bones[parent]
    axes = [False, False, False]
    ranges = {plane: LOCKED for plane in AXIS_PLANE}
    for world_axis, (lo, hi) in limits.items():
        i = local_axis(p.tail, p.end, world_axis)
        axes[i] = True
        ranges[AXIS_PLANE[i]] = (math.radians(lo), math.radians(hi))
    link = Link(id=link_id, parent=parent, child=child, pivot=rig.bones[child].tail.copy(),
                kind=LinkType.ROTATION, axes=tuple(axes), ranges=ranges, stiffness=stiffness,
                max_step=math.radians(max_step_deg))
    rig.links[link_id] = link
    rig.bones[child].related_link = link_id
    return link


def chain_bones(rig: Rig, first_id: int, nodes: Sequence[Sequence[float]], names: Sequence[str],
                radii: Callable[[int, np.ndarray, np.ndarray], Superquadric]) -> list[int]:
    """Bones through consecutive nodes (end node of one = tail node of the next)."""
    ids = []
    for i in range(len(nodes) - 1):
        tail, end = np.asarray(nodes[i], dtype=np.float64), np.asarray(nodes[i + 1], np.float64)
        bone = Bone(id=first_id + i, tail=tail, end=end, name=names[i],
                    influence=radii(i, tail, end))
        rig.bones[bone.id] = bone
        ids.append(bone.id)
    return ids


@dataclass
class Design:
    """A puppet before its inner layer exists: the solid, its rig (not cut yet) and the
    hand model / finger objects when it is a hand puppet."""

    mesh: trimesh.Trimesh
    rig: Rig
    inner: InnerLayerParameters = field(default_factory=InnerLayerParameters)
    hand: HandModel = field(default_factory=HandModel)
    fingers: list[FingerObject] = field(default_factory=default_finger_objects)
    paint: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None  # (v, n) → rgb bytes
    skin: SkinParameters = field(default_factory=SkinParameters)


# --------------------------------------------------------------------------- paint

Rgb = tuple[int, int, int]


def paint_base(count: int, color: Rgb) -> np.ndarray:
    return np.tile(np.array(color, dtype=np.uint8), (count, 1))


def near(vertices: np.ndarray, center: Sequence[float], radius: float) -> np.ndarray:
    return np.linalg.norm(vertices - np.asarray(center), axis=1) < radius


FROG_EYES = [(s * 0.28, 1.22, 0.10) for s in (-1, 1)]
FROG_LOOK = [np.array([s * 0.15, 0.25, 1.0]) / np.linalg.norm([0.15, 0.25, 1.0]) for s in (-1, 1)]


def paint_frog(vertices: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Green frog, pale belly, yellow eyes with black pupils, a dark red mouth inside."""
    colors = paint_base(len(vertices), (78, 158, 58))
    x, y, z = vertices.T
    throat = (y < MOUTH_Y - 0.04) & (y > 0.70) & (normals[:, 2] > 0.2) & (np.abs(x) < 0.45)
    colors[throat] = (196, 214, 110)
    for center, look in zip(FROG_EYES, FROG_LOOK, strict=True):
        offset = vertices - np.asarray(center)
        along = offset @ look
        across = np.linalg.norm(offset - np.outer(along, look), axis=1)
        eye = near(vertices, center, 0.215) & (y > 1.1) & (along > 0.0)
        colors[eye] = (236, 222, 120)
        colors[(across < 0.085) & (along > 0.10) & (along < 0.25)] = (22, 24, 20)
    mouth = (np.abs(y - MOUTH_Y) < 0.062) & (np.abs(x) < 0.55) & (z < 0.69)
    mouth &= np.abs(normals[:, 1]) > 0.5
    colors[mouth] = (150, 38, 52)
    return colors


def paint_teddy(vertices: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Brown fur, a lighter belly, snout and ear insides, black button eyes and nose."""
    colors = paint_base(len(vertices), (146, 96, 52))
    x, y, z = vertices.T
    belly = ((x / 0.21) ** 2 + ((y - 0.52) / 0.25) ** 2 < 1.0) & (z > 0.12)
    snout = near(vertices, (0.0, 1.10, 0.25), 0.15) & (z > 0.22)
    ear_inside = np.zeros(len(vertices), dtype=bool)
    for center in TEDDY_EAR.values():
        ear_inside |= near(vertices, center, 0.09) & (normals[:, 2] > 0.4)
    colors[belly | snout | ear_inside] = (214, 172, 118)
    features = near(vertices, (0.0, 1.14, 0.335), 0.058)
    for s in (-1, 1):
        features |= near(vertices, (s * 0.11, 1.25, 0.235), 0.048)
    colors[features] = (28, 22, 20)
    return colors


def paint_plain(color: Rgb) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    def paint(vertices: np.ndarray, normals: np.ndarray) -> np.ndarray:
        return paint_base(len(vertices), color)

    return paint


def paint_sharkfin(vertices: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Blue-grey shark with a paler flank low on the back."""
    colors = paint_base(len(vertices), (92, 112, 134))
    colors[(vertices[:, 1] < 0.07) & (np.abs(vertices[:, 2]) > 0.2)] = (168, 178, 190)
    return colors


def paint_lamp(vertices: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Graphite base and arms, a red shade and a warm bulb."""
    colors = paint_base(len(vertices), (70, 74, 84))
    head_joint, mouth = LAMP_NODES[2], LAMP_NODES[3]
    axis = (mouth - head_joint) / np.linalg.norm(mouth - head_joint)
    along = (vertices - head_joint) @ axis
    colors[(along > 0.06) & near(vertices, head_joint, 0.45)] = (196, 52, 40)
    colors[near(vertices, head_joint + axis * 0.18, 0.075)] = (250, 236, 170)
    return colors


# --------------------------------------------------------------------------- frog

STIFF_FOAM = next(p for p in SKIN_PRESETS if p.name == "Stiff foam")
FROG_MIN_EDGE = 0.004  # shorter edges of the frog's boolean cut are collapsed
MOUTH_Y = 0.95  # height of the mouth slit at the front of the frog's head


def rod_between(a: Sequence[float], b: Sequence[float], radius: float,
                subdivisions: int = 2) -> trimesh.Trimesh:
    """A rounded rod from a to b: a stretched icosphere, so its triangles are about even
    (a capsule's cylinder is one ring of triangles as long as the rod: slivers)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    half = 0.5 * float(np.linalg.norm(b - a)) + radius
    mesh = ellipsoid((0.0, 0.0, 0.0), (radius, radius, half), subdivisions=subdivisions)
    matrix = _align_z(b - a)
    matrix[:3, 3] = (a + b) / 2
    return _transform(mesh, matrix)


def frog_mesh() -> trimesh.Trimesh:
    """Wide flat head on a sleeve, two eye bulbs with pupils, little front legs, and a mouth
    slit cut in from the front across most of the head's width, so upper and lower jaw are
    separate lobes joined only at the back (where a real puppet's hinge is).

    Made to bend without folding (issue 13): every part is an evenly meshed ellipsoid or
    solid of revolution, the pupils are low domes smoothed into the eyes (a flat disc's sharp
    rim and the sliver seam where it met the eye crossed the eye under the skin's motion),
    every crease where parts meet is smoothed, and the slit's cutter is a fine grid (the
    lips' inner faces are its triangles)."""
    head = ellipsoid((0.0, 0.97, 0.04), (0.62, 0.30, 0.50), subdivisions=4)
    jowl = ellipsoid((0.0, 0.84, 0.02), (0.50, 0.17, 0.42), subdivisions=3)
    eyes = [ellipsoid(center, (0.17, 0.17, 0.16), subdivisions=3) for center in FROG_EYES]
    pupils = [pupil_dome(center, 0.16, look, 0.085)
              for center, look in zip(FROG_EYES, FROG_LOOK, strict=True)]
    sleeve = revolve_y([(0.0, 0.0), (0.29, 0.0), (0.31, 0.03), (0.31, 0.08), (0.28, 0.25),
                        (0.28, 0.45), (0.31, 0.62), (0.36, 0.76), (0.0, 0.80)], sections=40,
                       center=(0.0, 0.0, -0.04))
    legs = []
    for s in (-1, 1):
        legs.append(rod_between((s * 0.19, 0.55, 0.16), (s * 0.25, 0.30, 0.29), 0.06))
        legs.append(ellipsoid((s * 0.26, 0.27, 0.34), (0.10, 0.04, 0.09), subdivisions=2))
    body = smooth(union([head, jowl, *eyes, *pupils, sleeve, *legs]), iterations=10)
    slit = mouth_slit(0.54, MOUTH_Y, front_z=0.70, back_z=-0.14, gape=0.12, spacing=0.04)
    # no smoothing after the cut: it would pull the lip rims into the thin slit and close it;
    # but the cut's slivers go (edges under a tenth of the grid's spacing; the hairline
    # walls of the slit, 0.012 high, stay)
    cut = difference(body, [slit])
    lips = np.where(cut.vertices[:, 1] > MOUTH_Y, 1, -1) * (np.abs(cut.vertices[:, 0]) < 0.6)
    return finish(collapse_short_edges(cut, FROG_MIN_EDGE, sides=lips))


# --------------------------------------------------------------------------- teddy

TEDDY_ARM = {  # per side (+1 = the teddy's left, +X): shoulder, elbow, paw
    s: (np.array([s * 0.27, 0.80, 0.02]), np.array([s * 0.45, 0.62, 0.08]),
        np.array([s * 0.55, 0.42, 0.14]))
    for s in (-1, 1)
}
TEDDY_EAR = {s: np.array([s * 0.25, 1.42, -0.02]) for s in (-1, 1)}


def teddy_mesh() -> trimesh.Trimesh:
    body = ellipsoid((0.0, 0.55, 0.0), (0.32, 0.38, 0.27), subdivisions=3)
    belly = ellipsoid((0.0, 0.52, 0.12), (0.22, 0.26, 0.17), subdivisions=2)
    head = ellipsoid((0.0, 1.18, 0.02), (0.29, 0.27, 0.26), subdivisions=3)
    snout = ellipsoid((0.0, 1.10, 0.25), (0.13, 0.10, 0.09), subdivisions=2)
    ears = [ellipsoid(c, (0.11, 0.11, 0.06), subdivisions=2) for c in TEDDY_EAR.values()]
    arms = []
    for shoulder, elbow, paw in TEDDY_ARM.values():
        arms += [capsule_between(shoulder, elbow, 0.095, count=(16, 16)),
                 capsule_between(elbow, paw, 0.09, count=(16, 16))]
    legs = []
    for s in (-1, 1):
        legs.append(capsule_between((s * 0.16, 0.30, 0.0), (s * 0.19, 0.10, 0.04), 0.12,
                                    count=(16, 16)))
        legs.append(ellipsoid((s * 0.20, 0.07, 0.10), (0.12, 0.07, 0.16), subdivisions=2))
    bear = smooth(union([body, belly, head, snout, *ears, *arms, *legs]), iterations=8)
    eyes = [ellipsoid((s * 0.11, 1.25, 0.235), (0.04, 0.04, 0.03), subdivisions=2)
            for s in (-1, 1)]
    nose = ellipsoid((0.0, 1.14, 0.335), (0.05, 0.035, 0.03), subdivisions=2)
    return finish(union([bear, *eyes, nose]))


# --------------------------------------------------------------------------- sheet (fig. 5.19)

SHEET_SIZE = (1.6, 1.0, 0.05)  # width (x), height (y), thickness (z)
SHEET_Y = 0.7


def sheet_mesh() -> trimesh.Trimesh:
    """A thin upright sheet of metal ("Blech"), finely gridded so it can bend smoothly."""
    w, h, t = SHEET_SIZE
    ring = []  # the rectangle's outline in the YZ plane, walked once round
    for y in np.linspace(-h / 2, h / 2, 21)[:-1]:
        ring.append((y, t / 2))
    for y in np.linspace(h / 2, -h / 2, 21)[:-1]:
        ring.append((y, -t / 2))
    xs = np.linspace(-w / 2, w / 2, 33)
    rings = [np.array([(x, SHEET_Y + y, z) for y, z in ring]) for x in xs]
    return finish(loft(rings))


# --------------------------------------------------------------------------- sharkfin (5.20/21)

FIN_BASE_Y = 0.16  # the fin grows out of the back at this height


def fin_section(t: float) -> tuple[float, float, float]:
    """Leading edge x, trailing edge x and thickness of the fin at height fraction t: the
    leading edge sweeps back in a convex curve, the trailing edge is hollowed out, so the
    tip points backward (+X) like a shark's dorsal fin."""
    lead = -0.55 + 0.95 * t**1.6
    trail = 0.50 - 0.32 * math.sin(math.pi * t) * (1 - t) ** 0.2 - 0.1 * t
    thickness = 0.16 * (1 - t) ** 0.8 + 0.012
    return lead, trail, thickness


def fin_centre(t: float) -> np.ndarray:
    lead, trail, _ = fin_section(t)
    return np.array([(lead + 0.6 * trail) / 1.6, FIN_BASE_Y + 1.05 * t, 0.0])


def sharkfin_mesh() -> trimesh.Trimesh:
    rings = []
    k = 24
    for t in np.linspace(0.0, 1.0, 28)[:-1]:
        lead, trail, thick = fin_section(float(t))
        chord = trail - lead
        ring = []
        for j in range(k):  # a lens-shaped airfoil, thickest a third behind the leading edge
            u = 0.5 - 0.5 * math.cos(2 * math.pi * j / k)  # 0 → 1 → 0 along the chord
            side = 1.0 if j < k / 2 else -1.0
            half = thick / 2 * (math.sin(math.pi * u**0.7)) * side
            ring.append((lead + chord * u, FIN_BASE_Y + 1.05 * t, half))
        rings.append(np.array(ring))
    lead, trail, _ = fin_section(1.0)
    tip = np.array([[lead, FIN_BASE_Y + 1.05, 0.0]])
    rings[0][:, 1] = FIN_BASE_Y - 0.1  # sink the root into the back
    fin = loft([*rings, np.repeat(tip, k, axis=0) + np.linspace(-1e-3, 1e-3, k)[:, None]])
    back = ellipsoid((0.1, 0.0, 0.0), (1.15, 0.21, 0.36), subdivisions=4)
    floor = trimesh.creation.box(extents=(3.0, 1.0, 3.0))
    floor.apply_translation((0.0, -0.5, 0.0))
    back = difference(back, [floor])  # only the top of the shark's back shows
    return finish(smooth(union([back, fin]), iterations=4))


# --------------------------------------------------------------------------- lamp (fig. 5.22)

LAMP_NODES = np.array([  # base pivot, elbow, head joint, shade mouth: the lamp's chain
    [-0.25, 0.10, 0.0],
    [-0.05, 0.72, 0.0],
    [0.42, 1.08, 0.0],
    [0.62, 0.86, 0.0],
])


def lamp_mesh() -> trimesh.Trimesh:
    """A desk lamp in profile (XY plane): round base, lower and upper arm, a conical shade
    with a bulb, ball joints at the base, elbow and head."""
    base_pivot, elbow, head_joint, mouth = LAMP_NODES
    base = revolve_y([(0.0, 0.0), (0.30, 0.0), (0.31, 0.02), (0.29, 0.05), (0.12, 0.07),
                      (0.06, 0.10), (0.0, 0.12)], sections=48, center=(-0.25, 0.0, 0.0))
    joints = [ellipsoid(p, (0.055, 0.055, 0.055), subdivisions=2)
              for p in (base_pivot, elbow, head_joint)]
    arms = [capsule_between(base_pivot, elbow, 0.032, count=(12, 12)),
            capsule_between(elbow, head_joint, 0.032, count=(12, 12))]
    axis = (mouth - head_joint) / np.linalg.norm(mouth - head_joint)
    start = head_joint + axis * 0.02
    shade_outer = revolve_y([(0.0, 0.0), (0.07, 0.0), (0.10, 0.10), (0.17, 0.22),
                             (0.20, 0.30), (0.0, 0.30)], sections=40, center=start, axis=axis)
    shade_inner = revolve_y([(0.0, 0.08), (0.06, 0.08), (0.09, 0.12), (0.16, 0.23),
                             (0.185, 0.32), (0.0, 0.32)], sections=40, center=start, axis=axis)
    bulb = ellipsoid(start + axis * 0.16, (0.07, 0.07, 0.07), subdivisions=2)
    shade = difference(shade_outer, [shade_inner])
    return finish(union([base, *joints, *arms, shade, bulb]))


# --------------------------------------------------------------------------- egg (fig. 5.23)

EGG_HEIGHT, EGG_RADIUS = 1.3, 0.45


def egg_mesh() -> trimesh.Trimesh:
    """An egg standing on its blunt end: a solid of revolution whose radius profile is
    fuller toward the bottom than the top."""
    profile = []
    for theta in np.linspace(0.0, math.pi, 33):
        y = EGG_HEIGHT / 2 * (1 - math.cos(theta))
        r = EGG_RADIUS * math.sin(theta) * (1 + 0.16 * math.cos(theta))
        profile.append((abs(r) if 0 < theta < math.pi else 0.0, y))
    return finish(revolve_y(profile, sections=40))


# --------------------------------------------------------------------------- rigs

UPPER_LIP_Y, LOWER_LIP_Y, LIP_Z = 1.12, 0.80, 0.15
FROG_WRIST = vec3(0.0, 0.62, -0.10)  # inside the sleeve, behind and below the mouth


def _nearest_link(rig: Rig, conn: Connection, bone_id: int, tip: np.ndarray) -> int:
    """The link of ``conn`` touching ``bone_id`` whose pivot is nearest the fingertip
    (ties: the lower id), so a finger object names the joint it pushes on."""
    touching = [rig.links[i] for i in sorted(conn.links)
                if bone_id in (rig.links[i].parent, rig.links[i].child)]
    return min(touching, key=lambda link: float(np.linalg.norm(link.pivot - tip))).id


def _lip(rig: Rig, first_id: int, xs: Sequence[float], y: float, r_height: float,
         r_depth: float, name: str, magnet: Magnet, link_id: int, conn_id: int) -> Connection:
    """Three bones across a jaw (left, middle, right), hung as a tree from the middle bone,
    each with a boxy superquadric filling its third of the jaw."""
    left, mid_l, mid_r, right = (vec3(x, y, LIP_Z) for x in xs)
    specs = [("left", mid_l, left), ("middle", mid_l, mid_r), ("right", mid_r, right)]
    for i, (side, tail, end) in enumerate(specs):
        rig.bones[first_id + i] = Bone(
            id=first_id + i, tail=tail, end=end, name=f"{name} {side}",
            influence=influence(tail, end, (0, 1, 0), r_height, r_depth,
                                r_along=0.62 * float(np.linalg.norm(end - tail)), e=0.5, n=0.6),
            magnet=Magnet(lower=magnet.lower, upper=magnet.upper, strength=magnet.strength,
                          reach=magnet.reach),
        )
    middle = first_id + 1
    # the lip curls at its two joints: about the forward axis (corners up/down) a lot,
    # about the vertical axis (corners forward/back) a little.
    limits = {(0, 0, 1): (-25.0, 25.0), (0, 1, 0): (-10.0, 10.0)}
    rotation_link(rig, link_id, middle, first_id, limits, stiffness=0.6)
    rotation_link(rig, link_id + 1, middle, first_id + 2, limits, stiffness=0.6)
    conn = Connection(id=conn_id, links=[link_id, link_id + 1], root=middle, name=name,
                      extern_control=True, conn_matrix_id=conn_id - 1)
    rig.connections[conn_id] = conn
    return conn


def frog_design() -> Design:
    """Hand in the puppet (THESIS §6.2.2): four fingers lift the upper lip, the thumb pushes
    the lower lip down. Magnet angles are rotations about the hand's lateral axis (world +X,
    right-handed, relative to rest): the upper lip opens upward (negative), the lower lip
    downward (positive); the small opposite margin lets latex lips press together. The
    ranges (34° up, 25.5° down) open the mouth about 46° under the ``talk`` script, as far as
    the mouth assistant's rig of the same mesh does."""
    rig = Rig()
    upper = _lip(rig, 0, (0.48, 0.16, -0.16, -0.48), UPPER_LIP_Y, r_height=0.17, r_depth=0.42,
                 name="upper lip", link_id=1, conn_id=1,
                 magnet=Magnet(lower=-math.radians(34.0), upper=math.radians(3.0),
                               strength=0.5, reach=math.radians(10.0)))
    lower = _lip(rig, 3, (0.40, 0.12, -0.12, -0.40), LOWER_LIP_Y, r_height=0.12, r_depth=0.40,
                 name="lower lip", link_id=3, conn_id=2,
                 magnet=Magnet(lower=-math.radians(3.0), upper=math.radians(25.5),
                               strength=0.5, reach=math.radians(8.0)))
    # fingertips: thumb under the lower lip's middle; index..pinky across the upper lip from
    # the puppet's left (+X, the thumb side of a right hand palm-down inside) to its right
    tips = np.array([
        [0.0, LOWER_LIP_Y, LIP_Z],
        [0.34, UPPER_LIP_Y, LIP_Z],
        [0.11, UPPER_LIP_Y, LIP_Z],
        [-0.11, UPPER_LIP_Y, LIP_Z],
        [-0.34, UPPER_LIP_Y, LIP_Z],
    ])
    tip_bones = (4, 0, 1, 1, 2)
    curves = []
    for tip in tips:  # rise from the wrist through the neck, then reach forward to the tip
        knuckle = FROG_WRIST + np.array([0.6 * tip[0], 0.55 * (tip[1] - FROG_WRIST[1]), 0.08])
        curves.append(np.array([FROG_WRIST, knuckle,
                                0.5 * (knuckle + tip) + np.array([0.0, 0.03, 0.0]), tip]))
    hand = HandModel(rotation_point=FROG_WRIST.copy(), fingertips=tips, curves=curves)
    fingers = []
    for finger, (tip, bone_id) in enumerate(zip(tips, tip_bones, strict=True)):
        conn = lower if finger == 0 else upper
        fingers.append(FingerObject(finger=finger, related_link=_nearest_link(rig, conn, bone_id,
                                                                                  tip),
                                    related_conn=conn.id, active=True))
    # Stiff foam: a foam puppet's skin stays on its rig; with the softer default the hull lags
    # the talking jaws, the edge springs buckle at the creases (eyes, legs, mouth corners)
    # and the exact fold count under talk rose from the rig's 4 to 38 (issue 13)
    skin = STIFF_FOAM.applied(SkinParameters())
    return Design(frog_mesh(), rig, InnerLayerParameters(target_count=500, inset=0.7),
                  hand=hand, fingers=fingers, paint=paint_frog, skin=skin)


def _anchored_chain(rig: Rig, first_id: int, nodes: Sequence[np.ndarray], names: Sequence[str],
                    radii: Sequence[tuple[float, float, float | None]], across: Sequence[float],
                    limits: Sequence[dict], stiffness: Sequence[float], first_link: int,
                    conn_id: int, name: str, e: float = 1.0, n: float = 1.0) -> Connection:
    """A chain of bones through ``nodes`` whose first bone is the fixed anchor, with one
    rotation link per joint; ``radii[i]`` = (across, other, along or None)."""
    def sq(i: int, tail: np.ndarray, end: np.ndarray) -> Superquadric:
        r_across, r_other, r_along = radii[i]
        return influence(tail, end, across, r_across, r_other, r_along, e=e, n=n)

    ids = chain_bones(rig, first_id, nodes, names, sq)
    links = []
    for j in range(len(ids) - 1):
        link = rotation_link(rig, first_link + j, ids[j], ids[j + 1], limits[j],
                             stiffness=stiffness[j])
        links.append(link.id)
    rig.links[links[-1]].end_effector = True
    conn = Connection(id=conn_id, links=links, root=ids[0], name=name, fixed_ends=[ids[0]])
    rig.connections[conn_id] = conn
    return conn


def teddy_design() -> Design:
    rig = Rig()
    element, link, conn = 0, 1, 1
    for s, side in ((1, "left"), (-1, "right")):
        shoulder, elbow, paw = TEDDY_ARM[s]
        anchor = np.array([s * 0.10, shoulder[1], 0.0])
        bend = np.cross(elbow - shoulder, (0.0, 0.0, 1.0))  # elbow bends the paw forward
        _anchored_chain(
            rig, element, [anchor, shoulder, elbow, paw + 0.04 * (paw - elbow)],
            [f"{side} shoulder", f"{side} upper arm", f"{side} forearm"],
            radii=[(0.12, 0.12, None), (0.13, 0.13, None), (0.13, 0.13, None)],
            across=(0, 0, 1),
            limits=[{(1, 0, 0): (-80.0, 60.0), (0, 0, 1): (-40.0, 80.0), (0, 1, 0): (-30.0, 30.0)},
                    {tuple(bend): (0.0, 150.0)}],  # shoulder: ball joint; elbow: 1-DOF hinge
            stiffness=[0.6, 0.9], first_link=link, conn_id=conn, name=f"{side} arm")
        element, link, conn = element + 3, link + 2, conn + 1
    for s, side in ((1, "left"), (-1, "right")):
        ear = TEDDY_EAR[s]
        base = np.array([s * 0.12, 1.28, ear[2]])
        root = base + 0.55 * (ear - base)
        _anchored_chain(
            rig, element, [base, root, ear + 0.9 * (ear - root)],
            [f"{side} ear base", f"{side} ear"],
            radii=[(0.09, 0.09, None), (0.09, 0.14, 0.7 * float(np.linalg.norm(ear - root)))],
            across=(0, 0, 1),
            limits=[{(1, 0, 0): (-30.0, 30.0), (0, 0, 1): (-25.0, 25.0)}],
            stiffness=[0.7], first_link=link, conn_id=conn, name=f"{side} ear")
        element, link, conn = element + 2, link + 1, conn + 1
    return Design(teddy_mesh(), rig, InnerLayerParameters(target_count=450, inset=0.7),
                  paint=paint_teddy)


def sheet_design() -> Design:
    rig = Rig()
    w, h, t = SHEET_SIZE
    nodes = [vec3(x, SHEET_Y, 0.0) for x in np.linspace(-w / 2, w / 2, 5)]
    hinge = {(0, 1, 0): (-45.0, 45.0)}  # the sheet bends about the vertical only
    _anchored_chain(rig, 0, nodes, [f"sheet {i + 1}" for i in range(4)],
                    radii=[(h / 2 + 0.06, 0.1, 0.56 * w / 4)] * 4, across=(0, 1, 0),
                    limits=[hinge] * 3, stiffness=[0.9, 0.7, 0.5], first_link=1, conn_id=1,
                    name="sheet", e=0.3, n=0.3)
    return Design(sheet_mesh(), rig, InnerLayerParameters(target_count=300, inset=0.7),
                  paint=paint_plain((158, 168, 182)))


def sharkfin_design() -> Design:
    rig = Rig()
    ts = (0.0, 0.3, 0.6, 0.92)
    nodes = [fin_centre(t) for t in ts]
    radii = []
    for t0, t1 in zip(ts[:-1], ts[1:], strict=True):
        lead, trail, _ = fin_section(0.5 * (t0 + t1))
        radii.append((0.55 * (trail - lead) + 0.05, 0.12, None))
    sway = {(1, 0, 0): (-35.0, 35.0), (0, 0, 1): (-20.0, 20.0)}
    _anchored_chain(rig, 0, nodes, ["fin root", "fin middle", "fin tip"], radii=radii,
                    across=(1, 0, 0), limits=[sway, sway], stiffness=[0.8, 0.6], first_link=1,
                    conn_id=1, name="fin", e=0.7)
    return Design(sharkfin_mesh(), rig, InnerLayerParameters(target_count=300, inset=0.7),
                  paint=paint_sharkfin)


def lamp_design() -> Design:
    rig = Rig()
    base_pivot, elbow, head_joint, mouth = LAMP_NODES
    nodes = [base_pivot - vec3(0.0, 0.10, 0.0), base_pivot, elbow, head_joint,
             mouth + 0.1 * (mouth - head_joint)]
    limits = [
        {(0, 1, 0): (-170.0, 170.0), (0, 0, 1): (-50.0, 50.0)},  # base: swivel + tilt
        {(0, 0, 1): (-80.0, 80.0)},  # elbow hinge
        {(0, 0, 1): (-70.0, 70.0)},  # head hinge
    ]
    _anchored_chain(rig, 0, nodes, ["base", "lower arm", "upper arm", "head"],
                    radii=[(0.33, 0.33, 0.09), (0.08, 0.08, None), (0.08, 0.08, None),
                           (0.24, 0.24, None)],
                    across=(0, 0, 1), limits=limits, stiffness=[0.5, 0.8, 1.0], first_link=1,
                    conn_id=1, name="lamp arm")
    return Design(lamp_mesh(), rig, InnerLayerParameters(target_count=300, inset=0.7),
                  paint=paint_lamp)


def egg_design() -> Design:
    rig = Rig()
    nodes = [vec3(0.0, y, 0.0) for y in (0.05, 0.45, 0.85, 1.25)]
    wobble = {(1, 0, 0): (-25.0, 25.0), (0, 0, 1): (-25.0, 25.0)}
    _anchored_chain(rig, 0, nodes, ["egg bottom", "egg middle", "egg top"],
                    radii=[(0.52, 0.52, None)] * 3, across=(1, 0, 0), limits=[wobble] * 2,
                    stiffness=[0.5, 0.7], first_link=1, conn_id=1, name="egg", e=1.0, n=0.8)
    return Design(egg_mesh(), rig, InnerLayerParameters(target_count=250, inset=0.7),
                  paint=paint_plain((238, 224, 196)))


DESIGNS: dict[str, Callable[[], Design]] = {
    "frog": frog_design,
    "teddy": teddy_design,
    "sheet": sheet_design,
    "sharkfin": sharkfin_design,
    "lamp": lamp_design,
    "egg": egg_design,
}


# --------------------------------------------------------------------------- build + write


def _canonical_order(inner: InnerLayer) -> InnerLayer:
    """The inner points sorted by their rounded coordinates (x, then y, then z). k-means
    numbers its clusters in the order its seeds were found, and a near-tie in the seeding can
    fall differently on another CPU; sorted, the same points get the same indices (and the
    bindings the same numbers) on every machine."""
    keys = np.round(inner.points, 6)
    order = np.lexsort((keys[:, 2], keys[:, 1], keys[:, 0]))
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return InnerLayer(points=inner.points[order], vertex_to_inner=rank[inner.vertex_to_inner],
                      outer_offsets=inner.outer_offsets, parameters=inner.parameters)


def build_puppet(name: str) -> Puppet:
    """The puppet ``name``: hull, inner layer (canonical order, rounded), rig, hand model; not
    cut yet (``write_puppet`` cuts it on the values the file holds) and not yet saved."""
    design = DESIGNS[name]()
    mesh_name = f"{name}.obj"
    hull = hull_from_arrays(mesh_name, design.mesh.vertices, design.mesh.faces)
    if design.paint is not None:
        hull.colors = design.paint(hull.vertices, hull.normals)
    inner = _canonical_order(build_inner_layer(hull, design.inner))
    return Puppet(hull=hull, inner_layer=inner, rig=design.rig, hand=design.hand,
                  fingers=design.fingers, name=name, mesh_path=mesh_name, skin=design.skin)


_FLOAT = re.compile(rb"(?<![\w.+-])[-+]?(?:\d+\.\d*(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)(?![\w.])")


def fixed_precision(value: float) -> float:
    """``value`` at ``DECIMALS`` decimals. A value within arithmetic noise of such a decimal
    (0.30000000000000004) goes to it; any other is cut toward zero, so a value on a bound the
    reader checks (a cone half-angle of π, a quaternion component of 1) stays within it."""
    nearest = round(value, DECIMALS)
    if abs(nearest) - abs(value) > 1e-12:
        nearest = round(nearest - math.copysign(10.0 ** -DECIMALS, value), DECIMALS)
    return nearest + 0.0  # no -0.0


def at_fixed_precision(text: bytes) -> bytes:
    """``text`` with every float at ``fixed_precision``, written as the shortest text that
    reads back to it (-1.7e-18 becomes 0.0); integers (ids, indices, counts) are left alone."""
    def fixed(match: re.Match[bytes]) -> bytes:
        return repr(fixed_precision(float(match.group()))).encode("ascii")

    return _FLOAT.sub(fixed, text)


def write_puppet(name: str, out_dir: Path = OUT_DIR) -> tuple[Path, Path]:
    """Build ``name``, write ``NAME.obj`` and ``NAME.xml`` into ``out_dir`` (atomically, and
    without the ``.bak`` an interactive save keeps: these are generated files), then read
    them back to prove the files hold exactly what was written.

    The bones are cut on the puppet as read back from the rounded file, so a binding is decided
    on exactly the numbers a user's studio will see."""
    from app.model.io.atomic import atomic_write_bytes
    from app.model.io.puppet_xml import load_puppet, puppet_to_bytes

    out_dir.mkdir(parents=True, exist_ok=True)
    built = build_puppet(name)
    mesh_path, xml_path = out_dir / built.mesh_path, out_dir / f"{name}.xml"
    with tempfile.TemporaryDirectory() as scratch:
        raw = Path(scratch) / mesh_path.name
        save_mesh(built.hull, raw)
        atomic_write_bytes(mesh_path, at_fixed_precision(raw.read_bytes()), keep_backup=False)
    atomic_write_bytes(xml_path, at_fixed_precision(puppet_to_bytes(built, out_dir)),
                       keep_backup=False)
    puppet = load_puppet(xml_path)
    cut_bones(puppet.rig, puppet.inner_layer.points)
    data = at_fixed_precision(puppet_to_bytes(puppet, out_dir))
    atomic_write_bytes(xml_path, data, keep_backup=False)
    if puppet_to_bytes(load_puppet(xml_path), out_dir) != data:
        raise RuntimeError(f"{xml_path} does not read back as the puppet that was written")
    return mesh_path, xml_path


# --------------------------------------------------------------------------- staleness check


def _tokens(text: str) -> list[str]:
    return text.split()


def _is_float(token: str) -> bool:
    return _FLOAT.fullmatch(token.encode("ascii", "replace")) is not None


def _compare_tokens(where: str, fresh: list[str], committed: list[str], tolerance: float,
                    out: list[str]) -> None:
    if len(fresh) != len(committed):
        out.append(f"{where}: {len(committed)} values, a fresh generation has {len(fresh)}")
        return
    for i, (a, b) in enumerate(zip(fresh, committed, strict=True)):
        if _is_float(a) and _is_float(b):
            if not abs(float(a) - float(b)) <= tolerance:
                out.append(f"{where}, value {i + 1}: {b} (fresh: {a})")
        elif a != b:
            out.append(f"{where}, value {i + 1}: {b!r} (fresh: {a!r})")


def _xml_differences(fresh: Path, committed: Path, tolerance: float) -> list[str]:
    from lxml import etree

    out: list[str] = []
    parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_comments=True)
    a, b = etree.parse(str(fresh), parser).getroot(), etree.parse(str(committed), parser).getroot()
    fresh_elements, committed_elements = list(a.iter()), list(b.iter())
    if [e.tag for e in fresh_elements] != [e.tag for e in committed_elements]:
        return [f"{committed.name}: the element structure differs from a fresh generation"]
    tree = b.getroottree()
    for x, y in zip(fresh_elements, committed_elements, strict=True):
        where = f"{committed.name} {tree.getpath(y)}"
        if sorted(x.attrib) != sorted(y.attrib):
            out.append(f"{where}: attributes {sorted(y.attrib)} (fresh: {sorted(x.attrib)})")
            continue
        for key in x.attrib:
            _compare_tokens(f"{where}@{key}", _tokens(x.attrib[key]), _tokens(y.attrib[key]),
                            tolerance, out)
        _compare_tokens(where, _tokens(x.text or ""), _tokens(y.text or ""), tolerance, out)
    return out


def _text_differences(fresh: Path, committed: Path, tolerance: float) -> list[str]:
    out: list[str] = []
    a = fresh.read_text(encoding="utf-8").splitlines()
    b = committed.read_text(encoding="utf-8").splitlines()
    if len(a) != len(b):
        return [f"{committed.name}: {len(b)} lines, a fresh generation has {len(a)}"]
    for number, (x, y) in enumerate(zip(a, b, strict=True), start=1):
        _compare_tokens(f"{committed.name} line {number}", _tokens(x), _tokens(y), tolerance,
                        out)
    return out


def stale_differences(fresh: Path, committed: Path, tolerance: float = TOLERANCE) -> list[str]:
    """What in ``committed`` differs from the ``fresh`` generation of the same file: element
    structure, attribute names, every integer and word exactly, every float within
    ``tolerance`` (another CPU's last bits are no difference; a moved node or a changed
    binding is). Empty when the committed file is up to date."""
    if not committed.is_file():
        return [f"{committed} is missing"]
    if fresh.suffix.lower() == ".xml":
        return _xml_differences(fresh, committed, tolerance)
    return _text_differences(fresh, committed, tolerance)


def check(names: Sequence[str], out_dir: Path = OUT_DIR) -> list[str]:
    """Differences between the files in ``out_dir`` and a fresh generation of ``names``."""
    problems: list[str] = []
    with tempfile.TemporaryDirectory() as scratch:
        for name in names:
            for fresh in write_puppet(name, Path(scratch)):
                problems += stale_differences(fresh, out_dir / fresh.name)
    return problems


def main(argv: Sequence[str] | None = None) -> int:
    args = list(argv if argv is not None else sys.argv[1:])
    checking = "--check" in args
    names = [a for a in args if a != "--check"] or list(DESIGNS)
    unknown = [n for n in names if n not in DESIGNS]
    if unknown:
        print(f"unknown puppet(s): {', '.join(unknown)}; choose from {', '.join(DESIGNS)}",
              file=sys.stderr)
        return 2
    if checking:
        problems = check(names)
        for line in problems[:20]:
            print(line, file=sys.stderr)
        if problems:
            print(f"{len(problems)} differences: the samples are stale; run "
                  f".venv/bin/python tools/make_sample_puppets.py", file=sys.stderr)
            return 1
        print(f"{len(names)} sample puppet(s) up to date")
        return 0
    for name in names:
        for path in write_puppet(name):
            print(path.relative_to(ROOT) if path.is_relative_to(ROOT) else path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
