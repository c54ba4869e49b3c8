"""Mesh files: loading every supported format, cleaning, errors that name the file, exact and
atomic saving."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import trimesh

from app.model.errors import PuppetFileError
from app.model.io import atomic, mesh_io
from app.model.io.mesh_io import MESH_SUFFIXES, load_mesh, save_mesh
from app.model.puppet import Hull


def _components(hull: Hull) -> int:
    mesh = trimesh.Trimesh(hull.vertices, hull.faces, process=False)
    return len(mesh.split(only_watertight=False))


def _assert_clean(hull: Hull) -> None:
    assert hull.vertices.dtype == np.float64 and hull.vertices.shape[1] == 3
    assert hull.faces.dtype == np.int64 and hull.faces.shape[1] == 3
    assert np.all(np.isfinite(hull.vertices))
    np.testing.assert_allclose(np.linalg.norm(hull.normals, axis=1), 1.0, atol=1e-12)
    assert np.array_equal(np.unique(hull.faces), np.arange(len(hull.vertices)))


# -- the shared third-party meshes ----------------------------------------------------------


@pytest.mark.shared
def test_spot_uv_seams_are_merged_into_one_closed_surface(shared_meshes: Path) -> None:
    hull = load_mesh(shared_meshes / "spot.obj")
    _assert_clean(hull)
    assert len(hull.faces) == 5856
    assert len(hull.vertices) == 2930  # 3225 as trimesh splits them along the UV seams
    assert _components(hull) == 1
    assert trimesh.Trimesh(hull.vertices, hull.faces, process=False).is_watertight


@pytest.mark.shared
def test_suzanne_and_cheburashka_load(shared_meshes: Path) -> None:
    suzanne = load_mesh(shared_meshes / "suzanne.obj")
    _assert_clean(suzanne)
    assert 500 <= len(suzanne.vertices) <= 507 and 960 <= len(suzanne.faces) <= 968
    assert _components(suzanne) >= 3  # head and two eyes stay separate shells
    cheburashka = load_mesh(shared_meshes / "cheburashka.obj")
    _assert_clean(cheburashka)
    assert (len(cheburashka.vertices), len(cheburashka.faces)) == (6669, 13334)
    mesh = trimesh.Trimesh(cheburashka.vertices, cheburashka.faces, process=False)
    assert mesh.is_watertight and mesh.volume > 0  # outward-facing


@pytest.mark.shared
def test_normals_of_a_closed_mesh_point_outward(shared_meshes: Path) -> None:
    hull = load_mesh(shared_meshes / "cheburashka.obj")
    centre = hull.vertices.mean(axis=0)
    outward = np.einsum("ij,ij->i", hull.normals, hull.vertices - centre)
    assert np.mean(outward > 0) > 0.8


# -- every format -----------------------------------------------------------------------------


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".stl", ".off", ".glb"])
def test_each_format_loads_with_the_right_counts(tmp_path: Path, suffix: str) -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)  # 162 vertices, 320 faces
    path = tmp_path / f"sphere{suffix}"
    sphere.export(path)
    hull = load_mesh(path)
    _assert_clean(hull)
    assert (len(hull.vertices), len(hull.faces)) == (162, 320)
    np.testing.assert_allclose(hull.bounds, sphere.bounds, atol=1e-6)


def test_suffix_is_case_insensitive(tmp_path: Path) -> None:
    path = tmp_path / "BOX.OBJ"
    trimesh.creation.box().export(path, file_type="obj")
    assert len(load_mesh(path).faces) == 12


def test_gltf_scene_is_concatenated_with_node_transforms(tmp_path: Path) -> None:
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.box(), transform=np.eye(4))
    shifted = trimesh.transformations.translation_matrix([10.0, 0.0, 0.0])
    scene.add_geometry(trimesh.creation.icosphere(subdivisions=1), transform=shifted)
    path = tmp_path / "scene.glb"
    scene.export(path)
    hull = load_mesh(path)
    assert len(hull.faces) == 12 + 80
    np.testing.assert_allclose(hull.bounds, [[-0.5, -1.0, -1.0], [11.0, 1.0, 1.0]], atol=1e-6)
    assert _components(hull) == 2


def test_unit_normalize_centres_and_scales_largest_extent_to_one(tmp_path: Path) -> None:
    box = trimesh.creation.box(extents=[4.0, 2.0, 1.0])
    box.apply_translation([100.0, -3.0, 7.0])
    path = tmp_path / "box.obj"
    box.export(path)
    hull = load_mesh(path, unit_normalize=True)
    np.testing.assert_allclose(hull.bounds, [[-0.5, -0.25, -0.125], [0.5, 0.25, 0.125]])
    raw = load_mesh(path)
    np.testing.assert_allclose(raw.bounds.mean(axis=0), [100.0, -3.0, 7.0])


def test_degenerate_duplicate_faces_and_loose_vertices_are_dropped(tmp_path: Path) -> None:
    path = tmp_path / "messy.obj"
    path.write_text(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 5 5 5\nv 2 0 0\n"
        "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
        "f 2 3 4\n"  # duplicate
        "f 1 2 6\n"  # zero area: three points on a line
        "f 1 1 2\n"  # repeated corner
    )
    hull = load_mesh(path)
    assert len(hull.faces) == 4
    assert len(hull.vertices) == 4  # v 5 5 5 and v 2 0 0 are no longer used
    np.testing.assert_array_equal(hull.vertices[0], [0.0, 0.0, 0.0])


def test_inside_out_closed_mesh_is_turned_outward(tmp_path: Path) -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    path = tmp_path / "inverted.obj"
    trimesh.Trimesh(sphere.vertices, sphere.faces[:, ::-1], process=False).export(path)
    hull = load_mesh(path)
    assert np.all(np.einsum("ij,ij->i", hull.normals, hull.vertices) > 0)


# -- bad files ---------------------------------------------------------------------------------


def _fails(path: Path) -> PuppetFileError:
    with pytest.raises(PuppetFileError) as caught:
        load_mesh(path)
    assert str(path) in str(caught.value)
    return caught.value


def test_missing_file(tmp_path: Path) -> None:
    assert "does not exist" in str(_fails(tmp_path / "nowhere.obj"))


def test_unknown_suffix_lists_the_supported_ones(tmp_path: Path) -> None:
    path = tmp_path / "points.xyz"
    path.write_text("0 0 0\n")
    message = str(_fails(path))
    assert ".xyz" in message
    assert all(suffix in message for suffix in MESH_SUFFIXES)


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".stl", ".off", ".glb"])
def test_garbage_bytes(tmp_path: Path, suffix: str) -> None:
    path = tmp_path / f"garbage{suffix}"
    path.write_bytes(np.random.default_rng(7).integers(0, 256, 4000, dtype=np.uint8).tobytes())
    _fails(path)


def test_empty_and_triangle_free_obj(tmp_path: Path) -> None:
    empty = tmp_path / "empty.obj"
    empty.write_bytes(b"")
    assert "empty" in str(_fails(empty))
    points_only = tmp_path / "points.obj"
    points_only.write_text("# just points\nv 0 0 0\nv 1 0 0\nv 0 1 0\n")
    assert "no triangles" in str(_fails(points_only))


def test_only_degenerate_triangles(tmp_path: Path) -> None:
    path = tmp_path / "line.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
    assert "degenerate" in str(_fails(path))


def test_non_finite_coordinates(tmp_path: Path) -> None:
    path = tmp_path / "nan.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n")
    assert "finite" in str(_fails(path))


def test_latin1_comment_does_not_break_a_good_obj(tmp_path: Path) -> None:
    path = tmp_path / "latin.obj"
    path.write_bytes(
        "# modelliert von J\xfcrgen\n".encode("latin-1") + b"v 0 0 0\nv 1 0 0\n"
        b"v 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    )
    assert len(load_mesh(path).faces) == 4


def test_oversized_file_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "big.obj"
    trimesh.creation.icosphere(subdivisions=3).export(path)
    monkeypatch.setattr(mesh_io, "MAX_MESH_BYTES", 1024)
    assert "MiB" in str(_fails(path))


def test_folder_with_a_mesh_suffix(tmp_path: Path) -> None:
    folder = tmp_path / "model.obj"
    folder.mkdir()
    assert "folder" in str(_fails(folder))


def _one_line_of_ours(error: PuppetFileError) -> str:
    """What the user reads: one line, none of trimesh's or numpy's internals."""
    text = str(error)
    assert "\n" not in text
    for raw in ("index ", "out of bounds", "reshape", "local variable", "axis 0", "Traceback"):
        assert raw not in text, text
    return text


@pytest.mark.parametrize("kind", ["/dev/zero", "fifo"])
def test_devices_and_pipes_are_named_and_never_read(tmp_path: Path, kind: str) -> None:
    path = tmp_path / "model.obj"
    if kind == "fifo":
        os.mkfifo(path)  # opening it for reading would wait for a writer forever
    else:
        path.symlink_to(kind)
    assert ("is a pipe" if kind == "fifo" else "is a device") in str(_fails(path))


def _icosphere_file(tmp_path: Path, suffix: str, **options) -> Path:
    path = tmp_path / f"ico{suffix}"
    trimesh.creation.icosphere(subdivisions=2).export(path, **options)
    return path


@pytest.mark.parametrize(("suffix", "options", "cut", "words"), [
    (".off", {}, "lines", "its header promises 162 vertices and 320 faces, but only"),
    (".off", {}, "vertices", "but only 38 lines of them follow: it looks cut short"),
    (".ply", {"encoding": "ascii"}, "lines", "its header counts 482 elements, but only"),
    (".ply", {}, "bytes", "this PLY file is shorter than its header says"),
    (".stl", {}, "bytes", "this binary STL promises 320 triangles but holds only"),
    (".glb", {}, "bytes", "this GLB file is shorter than its header says"),
    (".obj", {}, "mid-line", "the face on this line has fewer than three corners"),
])
def test_a_file_cut_short_is_refused_not_loaded_in_part(tmp_path: Path, suffix, options, cut,
                                                        words) -> None:
    path = _icosphere_file(tmp_path, suffix, **options)
    data = path.read_bytes()
    if cut == "lines":
        data = b"\n".join(data.split(b"\n")[:-60])
    elif cut == "vertices":
        data = b"\n".join(data.split(b"\n")[:40])
    elif cut == "bytes":
        data = data[: len(data) - 30]
    else:
        data = data[:-300]
    path.write_bytes(data)
    assert words in _one_line_of_ours(_fails(path))


def test_an_obj_whose_count_comments_no_longer_match_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "counted.obj"
    body = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    path.write_text("# Vertices: 4\n# Faces: 4\n" + body)
    assert len(load_mesh(path).faces) == 4
    path.write_text("# Vertices: 4\n# Faces: 6\n" + body)  # two faces lost on the way
    error = _fails(path)
    assert "its header comment says 6 faces, but the file holds 4" in error.message
    assert error.line == 2


def test_a_face_naming_a_missing_vertex_is_said_in_our_words(tmp_path: Path) -> None:
    path = tmp_path / "badindex.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 693\n")
    assert "a face refers to a vertex the file does not have" in _one_line_of_ours(_fails(path))


@pytest.mark.parametrize("encoding", ["utf-16", "utf-16-le", "utf-16-be", "utf-32", "utf-32-le"])
def test_utf16_and_utf32_text_meshes_load(tmp_path: Path, encoding: str) -> None:
    text = _icosphere_file(tmp_path, ".obj").read_text(encoding="utf-8")
    path = tmp_path / "wide.obj"
    path.write_bytes(text.encode(encoding))
    assert len(load_mesh(path).faces) == 320


@pytest.mark.parametrize(("scale", "words"), [(1e300, "its coordinates reach 1e+300"),
                                               (1e8, "scale the model down"),
                                               (1e-9, "the model is only")])
def test_absurd_scales_are_refused_without_a_numpy_warning(tmp_path: Path, scale: float,
                                                           words: str) -> None:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    path = tmp_path / "scaled.ply"  # binary float64: the scale survives the file
    mesh_io.save_mesh(Hull(sphere.vertices * scale, sphere.faces, sphere.vertex_normals), path)
    assert words in _one_line_of_ours(_fails(path))  # warnings are errors in this suite


# -- saving -------------------------------------------------------------------------------------


def _awkward_hull() -> Hull:
    """Coordinates with full float64 mantissas, so only an exact writer round-trips them."""
    sphere = trimesh.creation.icosphere(subdivisions=2)
    rng = np.random.default_rng(3)
    vertices = sphere.vertices * np.pi + rng.normal(scale=1e-3, size=sphere.vertices.shape)
    return mesh_io.hull_from_arrays("awkward", vertices, sphere.faces)


@pytest.mark.parametrize("suffix", [".obj", ".ply"])
def test_save_round_trip_is_exact(tmp_path: Path, suffix: str) -> None:
    hull = _awkward_hull()
    path = tmp_path / f"hull{suffix}"
    save_mesh(hull, path)
    again = load_mesh(path)
    assert np.array_equal(again.vertices, hull.vertices)
    assert np.array_equal(again.faces, hull.faces)
    np.testing.assert_allclose(again.normals, hull.normals, atol=1e-12)
    assert again == hull


def test_save_replaces_the_target_and_leaves_no_temporary_files(tmp_path: Path) -> None:
    path = tmp_path / "hull.obj"
    path.write_text("old content\n")
    save_mesh(_awkward_hull(), path)
    assert sorted(os.listdir(tmp_path)) == ["hull.obj"]
    assert path.read_text().count("\nf ") == 320


def test_failed_save_keeps_the_old_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "hull.ply"
    path.write_bytes(b"old")

    def broken_replace(source: str, target: str) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "replace", broken_replace)
    with pytest.raises(PuppetFileError) as caught:
        save_mesh(_awkward_hull(), path)
    assert str(path) in str(caught.value) and "No space left" in str(caught.value)
    assert path.read_bytes() == b"old"
    assert sorted(os.listdir(tmp_path)) == ["hull.ply"]


def test_save_errors_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(PuppetFileError, match="hull.stl"):
        save_mesh(_awkward_hull(), tmp_path / "hull.stl")
    with pytest.raises(PuppetFileError, match="missing"):
        save_mesh(_awkward_hull(), tmp_path / "missing" / "hull.obj")


def test_gltf_with_external_buffers(tmp_path: Path) -> None:
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.icosphere(subdivisions=2))
    for name, payload in scene.export(file_type="gltf").items():
        (tmp_path / name).write_bytes(payload)
    hull = load_mesh(tmp_path / "model.gltf")
    assert (len(hull.vertices), len(hull.faces)) == (162, 320)


# --------------------------------------------------------------------------- vertex colours


def _painted_sphere() -> tuple[trimesh.Trimesh, np.ndarray]:
    mesh = trimesh.creation.icosphere(subdivisions=2)
    colors = np.where(mesh.vertices[:, 1:2] > 0, [[40, 160, 60]], [[230, 220, 90]])
    return mesh, colors.astype(np.uint8)


@pytest.mark.parametrize("suffix", [".obj", ".ply"])
def test_vertex_colours_survive_save_and_load(tmp_path: Path, suffix: str) -> None:
    mesh, colors = _painted_sphere()
    hull = mesh_io.hull_from_arrays("painted", mesh.vertices, mesh.faces, colors=colors)
    path = tmp_path / f"painted{suffix}"
    save_mesh(hull, path)
    again = load_mesh(path)
    assert again.colors is not None and np.array_equal(again.colors, colors)
    assert again == hull


def test_glb_vertex_colours_load(tmp_path: Path) -> None:
    mesh, colors = _painted_sphere()
    mesh.visual = trimesh.visual.ColorVisuals(mesh, vertex_colors=colors)
    path = tmp_path / "painted.glb"
    path.write_bytes(trimesh.Scene(mesh).export(file_type="glb"))
    hull = load_mesh(path)
    assert hull.colors is not None
    top = hull.vertices[:, 1] > 0.5
    assert np.all(hull.colors[top] == [40, 160, 60])


@pytest.mark.shared
def test_a_mesh_without_colour_has_none_even_with_uvs(shared_meshes: Path) -> None:
    # spot.obj has UVs but no texture image: trimesh's placeholder is not a colour.
    assert load_mesh(shared_meshes / "spot.obj").colors is None
    assert load_mesh(shared_meshes / "cheburashka.obj").colors is None


def test_loading_reports_progress_and_can_be_cancelled(tmp_path: Path) -> None:
    from app.model.errors import OperationCancelled

    path = _icosphere_file(tmp_path, ".ply")
    calls: list[tuple[float, str]] = []
    load_mesh(path, progress=lambda f, text: calls.append((f, text)))
    fractions = [f for f, _ in calls]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0 and len(calls) >= 5

    def cancel(fraction: float, text: str) -> None:
        if text == "Orienting the mesh":
            raise OperationCancelled(str(path))

    with pytest.raises(OperationCancelled):  # not turned into "damaged file"
        load_mesh(path, progress=cancel)
