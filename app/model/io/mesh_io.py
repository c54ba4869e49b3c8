"""Mesh files (THESIS §2 "Mesh files"): load any triangulated model into a :class:`Hull`
through trimesh, and save a hull as OBJ or PLY.

Loading never lets a trimesh/numpy exception reach the user: every failure becomes a
:class:`PuppetFileError` naming the file and the problem. Saving is atomic, so a crash or a
full disk never leaves a half-written mesh behind.
"""

from __future__ import annotations

import io
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import trimesh

from app.model.errors import PuppetFileError, shown
from app.model.geometry import COORDINATE_LIMIT
from app.model.io.files import read_regular_file
from app.model.io.mesh_checks import (
    as_utf8_text,
    check_obj,
    check_off,
    check_ply,
    check_stl,
    explain,
)
from app.model.mesh_edges import cross, first_rows, float_rows_as_keys, is_winding_consistent
from app.model.puppet import Hull

Progress = Callable[[float, str], None]

MESH_SUFFIXES: tuple[str, ...] = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")
SAVE_SUFFIXES: tuple[str, ...] = (".obj", ".ply")
MAX_MESH_BYTES = 512 * 1024 * 1024
# Smaller than this a model's triangle areas underflow (1e-300 squared is 0): every face
# looks degenerate and the normals are undefined.
MIN_MODEL_SIZE = 1e-6

# Formats that are (or may be) plain text. We decode them ourselves because trimesh's own
# fallback for non-UTF-8 text needs an optional package; a Latin-1 comment in an OBJ must not
# make a good file unreadable.
_TEXT_SUFFIXES = (".obj", ".off")
_TEXT_CHECKS = {".obj": check_obj, ".off": check_off, ".ply": check_ply}


def _supported() -> str:
    return ", ".join(MESH_SUFFIXES)


# --------------------------------------------------------------------------------------------
# loading


def load_mesh(path: str | Path, unit_normalize: bool = False,
              progress: Progress | None = None) -> Hull:
    """Load a triangulated mesh file as a hull.

    Vertices at the same position are merged (texture seams split them in OBJ/glTF files, STL
    stores every triangle on its own), in order of first appearance, so a file without seams
    keeps its vertex order. Degenerate and duplicate triangles and unreferenced vertices are
    dropped. A glTF scene is flattened into one mesh with its node transforms applied.

    ``unit_normalize`` moves the bounding-box centre to the origin and scales uniformly so the
    largest bounding-box extent is 1 (the model then fits the unit cube [-0.5, 0.5]^3).
    ``progress(fraction, text)`` hears of each step (a dense mesh takes seconds); it may
    raise to cancel.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    report = progress or (lambda _fraction, _text: None)
    report(0.0, f"Reading {path.name}")
    data = _read_bytes(path, suffix)
    report(0.1, f"Reading {path.name}")
    vertices, faces, colors = _parse(path, suffix, data)
    return hull_from_arrays(path, vertices, faces, unit_normalize, colors, progress)


def hull_from_arrays(
    path: str | Path,
    vertices: np.ndarray,
    faces: np.ndarray,
    unit_normalize: bool = False,
    colors: np.ndarray | None = None,
    progress: Progress | None = None,
) -> Hull:
    """Clean raw vertex/face arrays (and optional (n, 3) uint8 vertex colours) into a hull
    (``path`` only names the source in errors)."""
    report = progress or (lambda _fraction, _text: None)
    report(0.5, "Cleaning the mesh")
    vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if colors is not None:
        colors = np.asarray(colors, dtype=np.uint8).reshape(-1, 3)
        if len(colors) != len(vertices):
            raise PuppetFileError(path, "the vertex colours do not match the vertices in number")
    if len(faces) == 0 or len(vertices) == 0:
        raise PuppetFileError(path, "the file contains no triangles, so there is no mesh in it")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise PuppetFileError(path, "a triangle refers to a vertex that does not exist")
    if not np.all(np.isfinite(vertices)):
        raise PuppetFileError(
            path, "some vertex coordinates are not finite numbers (NaN or infinity)"
        )
    _check_scale(path, vertices)
    vertices, faces, kept = _merge_by_position(vertices, faces)
    colors = None if colors is None else colors[kept]
    report(0.6, "Cleaning the mesh")
    faces = _drop_bad_faces(vertices, faces)
    if len(faces) == 0:
        raise PuppetFileError(
            path, "every triangle in the file is degenerate (zero area), so there is no surface"
        )
    vertices, faces, used = _drop_unreferenced(vertices, faces)
    colors = None if colors is None else colors[used]
    report(0.75, "Orienting the mesh")
    faces = _orient_outward(vertices, faces)
    if unit_normalize:
        vertices = _unit_normalized(vertices)
    report(0.85, "Computing normals")
    normals = vertex_normals(vertices, faces)
    report(1.0, "Mesh ready")
    return Hull(vertices=vertices, faces=faces, normals=normals, colors=colors)


def _read_bytes(path: Path, suffix: str) -> bytes:
    if suffix not in MESH_SUFFIXES:
        what = f"'{shown(suffix)}'" if suffix else "a file without a suffix"
        raise PuppetFileError(
            path, f"{what} is not a mesh format the studio reads; use one of {_supported()}"
        )
    data = read_regular_file(path, MAX_MESH_BYTES, "a mesh file")
    if not data:
        raise PuppetFileError(path, "the file is empty: it contains no triangles")
    return data


def _is_binary_stl(data: bytes) -> bool:
    # A binary STL is an 80-byte header, a uint32 triangle count and 50 bytes per triangle.
    if len(data) < 84:
        return False
    count = int.from_bytes(data[80:84], "little")
    return len(data) == 84 + 50 * count


def _parse(
    path: Path, suffix: str, data: bytes
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    if suffix == ".stl":
        check_stl(path, data)
    if suffix in _TEXT_SUFFIXES or (suffix == ".stl" and not _is_binary_stl(data)):
        data = as_utf8_text(path, data)
    _TEXT_CHECKS.get(suffix, lambda _path, _data: None)(path, data)
    kind = suffix.lstrip(".").upper()
    try:
        # Trimesh reports trouble in optional parts (a missing texture image, an unknown
        # material key) as warnings; they do not affect the geometry we take.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            loaded = trimesh.load(
                io.BytesIO(data),
                file_type=suffix.lstrip("."),
                resolver=trimesh.resolvers.FilePathResolver(str(path)),
                process=False,
                maintain_order=True,
            )
            vertices, faces, colors = _flatten(loaded)
    except Exception as error:  # any parser failure at all means "damaged file"
        raise explain(path, kind, error) from error
    return vertices, faces, colors


# The colour an uncoloured part of a partly coloured scene gets: the studio's neutral clay.
UNCOLORED = (204, 173, 140)


def _vertex_colors(mesh: trimesh.Trimesh) -> np.ndarray | None:
    """(n, 3) uint8 vertex colours when the file gives any: per-vertex or per-face colours, or
    a texture image sampled at the vertices' UVs. None when the file has no colour at all (a
    texture whose image is missing counts as none)."""
    visual = mesh.visual
    if visual.kind == "texture":
        material = getattr(visual, "material", None)
        image = getattr(material, "image", None) or getattr(material, "baseColorTexture", None)
        # UVs without a material make trimesh invent a 2x2 placeholder image: not a colour.
        if image is None or image.size[0] * image.size[1] <= 4:
            return None
        visual = visual.to_color()
    if visual.kind not in ("vertex", "face"):
        return None
    return np.asarray(visual.vertex_colors, dtype=np.uint8)[:, :3].copy()


def _flatten(loaded: object) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """One (vertices, faces, colours) triple from whatever trimesh returned: a mesh, or a scene
    whose triangle meshes are moved to their node transforms and concatenated."""
    if isinstance(loaded, trimesh.Trimesh):
        return np.asarray(loaded.vertices), np.asarray(loaded.faces), _vertex_colors(loaded)
    parts_v: list[np.ndarray] = []
    parts_f: list[np.ndarray] = []
    parts_c: list[np.ndarray | None] = []
    offset = 0
    if isinstance(loaded, trimesh.Scene):
        for node in loaded.graph.nodes_geometry:
            transform, geometry_name = loaded.graph[node]
            geometry = loaded.geometry.get(geometry_name)
            if not isinstance(geometry, trimesh.Trimesh) or len(geometry.faces) == 0:
                continue  # point clouds and curves have no surface to skin
            vertices = trimesh.transform_points(np.asarray(geometry.vertices), transform)
            faces = np.asarray(geometry.faces, dtype=np.int64)
            if np.linalg.det(np.asarray(transform)[:3, :3]) < 0:
                faces = faces[:, ::-1]  # a mirroring node would turn the mesh inside out
            parts_v.append(vertices)
            parts_f.append(faces + offset)
            parts_c.append(_vertex_colors(geometry))
            offset += len(vertices)
    if not parts_f:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), None
    colors = None
    if any(c is not None for c in parts_c):
        colors = np.concatenate([
            np.tile(np.array(UNCOLORED, dtype=np.uint8), (len(v), 1)) if c is None else c
            for v, c in zip(parts_v, parts_c, strict=True)
        ])
    return np.concatenate(parts_v), np.concatenate(parts_f), colors


def _check_scale(path: str | Path, vertices: np.ndarray) -> None:
    """Coordinates the geometry can be computed with: squared distances and cross products of
    a model scaled by 1e300 overflow (numpy warns, normals turn NaN), one scaled by 1e-300
    underflows to a point."""
    reach = float(np.abs(vertices).max())
    if reach > COORDINATE_LIMIT:
        raise PuppetFileError(path, f"its coordinates reach {reach:.3g}; the studio works with "
                                    f"coordinates within ±{COORDINATE_LIMIT:.0e} (scale the "
                                    "model down, or move it nearer the origin)")
    size = float(np.ptp(vertices, axis=0).max())
    if size < MIN_MODEL_SIZE:
        raise PuppetFileError(path, f"the model is only {size:.3g} across; the studio needs at "
                                    f"least {MIN_MODEL_SIZE:g} (scale the model up)")


def _merge_by_position(
    vertices: np.ndarray, faces: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Merge vertices with bit-identical positions, keeping first-appearance order (so files
    without duplicates keep their numbering; UV seams and STL triangle soups become one
    connected surface). Also returns which input vertex each kept vertex is (its colour)."""
    vertices = vertices + 0.0  # -0.0 and 0.0 are the same place
    first, inverse = first_rows(float_rows_as_keys(vertices))
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return vertices[first[order]], rank[inverse][faces], first[order]


def _drop_bad_faces(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Drop triangles with a repeated corner, (numerically) zero area, or the same three
    corners as an earlier triangle; the first of each duplicate set is kept."""
    repeated = (
        (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 0] == faces[:, 2])
    )
    faces = faces[~repeated]
    tri = vertices[faces]
    doubled_area = np.linalg.norm(cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    diagonal = float(np.linalg.norm(np.ptp(vertices, axis=0)))
    faces = faces[doubled_area > 1e-14 * max(diagonal, 1e-300) ** 2]
    if len(faces) == 0:
        return faces
    first, _ = first_rows(np.sort(faces, axis=1))
    return faces[np.sort(first)]


def _drop_unreferenced(
    vertices: np.ndarray, faces: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    used = np.zeros(len(vertices), dtype=bool)
    used[faces.reshape(-1)] = True
    new_index = np.cumsum(used) - 1
    return vertices[used], new_index[faces].astype(np.int64), used


def _orient_outward(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Turn a consistently wound mesh whose triangles face inward the right way out: the inner
    layer is built along -normal, so inward normals would put it outside the puppet."""
    if not is_winding_consistent(faces):
        return faces
    # Signed volume about the bounding-box centre: exact for closed meshes and a good vote
    # for meshes with small holes (suzanne).
    centre = 0.5 * (vertices.min(axis=0) + vertices.max(axis=0))
    tri = vertices[faces] - centre
    signed = float(np.einsum("ij,ij->i", tri[:, 0], cross(tri[:, 1], tri[:, 2])).sum())
    return faces[:, ::-1].copy() if signed < 0 else faces


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Unit vertex normals, each face normal weighted by the face's angle at the vertex
    (Thürmer & Wüthrich 1998): unlike area weighting this does not depend on how a surface
    happens to be split into triangles, which matters because the inner layer is built along
    -normal. A vertex whose face normals cancel out gets the direction away from the
    bounding-box centre, so every normal is unit length."""
    tri = vertices[faces]
    doubled = cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    face_normals = doubled / np.maximum(np.linalg.norm(doubled, axis=1), 1e-300)[:, None]
    weighted = []
    for corner in range(3):
        a = tri[:, (corner + 1) % 3] - tri[:, corner]
        b = tri[:, (corner + 2) % 3] - tri[:, corner]
        angle = np.arctan2(np.linalg.norm(cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))
        weighted.append(face_normals * angle[:, None])
    # one bincount per axis over corner 0, 1, 2 of every face in turn: the same additions in
    # the same order as adding corner by corner (bit for bit), without np.add.at's slowness
    corners = faces.T.reshape(-1)
    weights = np.concatenate(weighted)
    normals = np.column_stack([np.bincount(corners, weights[:, k], minlength=len(vertices))
                               for k in range(3)])
    length = np.linalg.norm(normals, axis=1)
    bad = length <= 1e-12
    if np.any(bad):
        centre = 0.5 * (vertices.min(axis=0) + vertices.max(axis=0))
        away = vertices[bad] - centre
        away[np.linalg.norm(away, axis=1) <= 1e-300] = (0.0, 0.0, 1.0)
        normals[bad] = away
        length = np.linalg.norm(normals, axis=1)
    return normals / length[:, None]


def _unit_normalized(vertices: np.ndarray) -> np.ndarray:
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    largest = float((high - low).max())
    scale = 1.0 / largest if largest > 0 else 1.0
    return (vertices - 0.5 * (low + high)) * scale


# --------------------------------------------------------------------------------------------
# saving


def save_mesh(hull: Hull, path: str | Path) -> None:
    """Write the hull as OBJ (text, shortest round-trip float repr, 1-based faces) or PLY
    (binary little-endian float64/int32). The file is written next to the target and moved
    into place, so the target is either the old file or the complete new one."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in SAVE_SUFFIXES:
        raise PuppetFileError(
            path, f"meshes can be saved as {', '.join(SAVE_SUFFIXES)}, not as '{suffix}'"
        )
    vertices = np.asarray(hull.vertices, dtype=np.float64)
    faces = np.asarray(hull.faces, dtype=np.int64)
    colors = None if hull.colors is None else np.asarray(hull.colors, dtype=np.uint8)
    writer = _obj_bytes if suffix == ".obj" else _ply_bytes
    _write_atomically(path, writer(vertices, faces, colors))


def _obj_bytes(vertices: np.ndarray, faces: np.ndarray, colors: np.ndarray | None) -> bytes:
    # repr() is the shortest text that parses back to the identical float64. Colours go in the
    # common "v x y z r g b" extension as c/255, which readers round back to the same byte.
    lines = ["# Puppet Studio hull"]
    if colors is None:
        lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices.tolist()]
    else:
        rgb = (colors / 255.0).tolist()
        lines += [f"v {x!r} {y!r} {z!r} {r!r} {g!r} {b!r}"
                  for (x, y, z), (r, g, b) in zip(vertices.tolist(), rgb, strict=True)]
    lines += [f"f {a} {b} {c}" for a, b, c in (faces + 1).tolist()]
    return ("\n".join(lines) + "\n").encode("ascii")


def _ply_bytes(vertices: np.ndarray, faces: np.ndarray, colors: np.ndarray | None) -> bytes:
    color_header = "" if colors is None else (
        "property uchar red\nproperty uchar green\nproperty uchar blue\n")
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment Puppet Studio hull\n"
        f"element vertex {len(vertices)}\n"
        "property double x\nproperty double y\nproperty double z\n"
        f"{color_header}"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    ).encode("ascii")
    fields = [("xyz", "<f8", (3,))] + ([] if colors is None else [("rgb", "u1", (3,))])
    vertex_records = np.zeros(len(vertices), dtype=fields)
    vertex_records["xyz"] = vertices
    if colors is not None:
        vertex_records["rgb"] = colors
    face_records = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    face_records["n"] = 3
    face_records["v"] = faces
    return header + vertex_records.tobytes() + face_records.tobytes()


def _write_atomically(path: Path, payload: bytes) -> None:
    # The same atomic writer as puppet files (temp + fsync + rename); no .bak for meshes:
    # the puppet's own .bak is the user's safety net, a mesh is rewritten only on export.
    from app.model.io.atomic import atomic_write_bytes

    try:
        atomic_write_bytes(path, payload, keep_backup=False)
    except OSError as error:
        raise PuppetFileError(
            path, f"the mesh could not be saved ({error.strerror or error})"
        ) from error
