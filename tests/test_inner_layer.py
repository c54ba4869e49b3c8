"""The inner layer (THESIS §2): points inside the hull near its medial surface, clustered,
deterministic, robust on open meshes, refused on flat ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from app.model import inner_layer
from app.model.errors import MeshVolumeError, OperationCancelled
from app.model.inner_layer import build_inner_layer
from app.model.io.mesh_io import hull_from_arrays, load_mesh
from app.model.mesh_edges import first_rows, is_watertight, is_winding_consistent
from app.model.puppet import Hull, InnerLayer, InnerLayerParameters


def _hull(mesh: trimesh.Trimesh) -> Hull:
    return hull_from_arrays("test mesh", mesh.vertices, mesh.faces)


@pytest.fixture(scope="module")
def sphere() -> trimesh.Trimesh:
    return trimesh.creation.icosphere(subdivisions=3, radius=1.0)  # 642 vertices


@pytest.fixture(scope="module")
def capsule() -> trimesh.Trimesh:
    # Axis = z, hemisphere centres at z = ±3. trimesh's capsule has vertices only on the caps;
    # splitting its long edges puts vertices (still on the surface) along the cylinder too.
    coarse = trimesh.creation.capsule(height=6.0, radius=1.0, count=[24, 24])
    return coarse.subdivide_to_size(max_edge=0.5)


def _assert_well_formed(layer: InnerLayer, hull: Hull) -> None:
    n = len(hull.vertices)
    assert layer.vertex_to_inner.shape == (n,) and layer.outer_offsets.shape == (n, 3)
    assert np.all(np.isfinite(layer.points)) and np.all(np.isfinite(layer.outer_offsets))
    sizes = np.bincount(layer.vertex_to_inner, minlength=len(layer.points))
    assert len(sizes) == len(layer.points) and sizes.min() >= 1
    low, high = hull.bounds
    assert np.all(layer.points >= low - 1e-9) and np.all(layer.points <= high + 1e-9)
    # Counterweights sit outside: along the outward normal, never zero length.
    assert np.all(np.einsum("ij,ij->i", layer.outer_offsets, hull.normals) > 0)


def test_sphere_with_full_inset_collapses_to_its_centre(sphere: trimesh.Trimesh) -> None:
    hull = _hull(sphere)
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=80, inset=1.0))
    _assert_well_formed(layer, hull)
    assert np.linalg.norm(layer.points, axis=1).max() < 0.15
    assert np.all(sphere.contains(layer.points))


def test_inset_scales_the_distance_from_the_hull(sphere: trimesh.Trimesh) -> None:
    hull = _hull(sphere)
    distances = {}
    for inset in (0.0, 0.5, 1.0):
        layer = build_inner_layer(hull, InnerLayerParameters(target_count=80, inset=inset))
        distances[inset] = np.linalg.norm(layer.points, axis=1).mean()
    assert distances[0.0] > 0.95  # patch centroids just below the surface
    assert distances[0.5] == pytest.approx(0.5, abs=0.05)
    assert distances[1.0] < 0.1


def test_capsule_points_lie_on_its_axis(capsule: trimesh.Trimesh) -> None:
    hull = _hull(capsule)
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=60, inset=1.0))
    _assert_well_formed(layer, hull)
    off_axis = np.linalg.norm(layer.points[:, :2], axis=1)
    assert off_axis.max() < 0.1  # relative to radius 1
    # The medial axis runs between the hemisphere centres at z = ±3: the layer covers all of
    # it, and the cap vertices do not collapse into the middle of the capsule.
    assert layer.points[:, 2].min() < -2.5 and layer.points[:, 2].max() > 2.5
    assert np.all(np.abs(layer.points[:, 2]) < 3.3)
    assert np.all(capsule.contains(layer.points))
    # A pole vertex's medial point is its hemisphere's centre, not the capsule's middle where
    # its inward ray's midpoint lies.
    pole = int(np.argmax(hull.vertices[:, 2]))
    assert layer.points[layer.vertex_to_inner[pole], 2] > 2.5


def test_half_inset_capsule_points_sit_halfway_to_the_axis(capsule: trimesh.Trimesh) -> None:
    hull = _hull(capsule)
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=60, inset=0.5))
    middle = np.abs(layer.points[:, 2]) < 2.0  # away from the caps
    assert np.median(np.linalg.norm(layer.points[middle, :2], axis=1)) == pytest.approx(
        0.5, abs=0.08
    )


def test_count_is_near_the_target_and_clusters_have_members(sphere: trimesh.Trimesh) -> None:
    hull = _hull(sphere)
    for target in (20, 100, 250):
        layer = build_inner_layer(hull, InnerLayerParameters(target_count=target, inset=0.7))
        assert 0.7 * target <= len(layer.points) <= 1.3 * target
        sizes = np.bincount(layer.vertex_to_inner)
        assert sizes.min() >= 1
        assert np.median(sizes) >= 2


def test_clusters_are_spatially_compact(sphere: trimesh.Trimesh) -> None:
    hull = _hull(sphere)
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=40, inset=0.3))
    # 40 patches on a unit sphere are about 0.6 across; no member should be far off its point.
    spread = np.linalg.norm(hull.vertices - layer.points[layer.vertex_to_inner], axis=1)
    assert spread.max() < 0.9


def test_more_target_than_vertices_gives_one_point_per_vertex() -> None:
    hull = _hull(trimesh.creation.icosphere(subdivisions=1))  # 42 vertices
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=500, inset=0.5))
    assert len(layer.points) == 42


def test_build_is_deterministic(capsule: trimesh.Trimesh) -> None:
    hull = _hull(capsule)
    parameters = InnerLayerParameters(target_count=50, inset=0.7)
    assert build_inner_layer(hull, parameters) == build_inner_layer(hull, parameters)


def test_inside_out_hull_still_gets_its_layer_inside(sphere: trimesh.Trimesh) -> None:
    inverted = Hull(sphere.vertices.copy(), sphere.faces[:, ::-1].copy(), -sphere.vertex_normals)
    layer = build_inner_layer(inverted, InnerLayerParameters(target_count=40, inset=0.8))
    assert np.linalg.norm(layer.points, axis=1).max() < 0.5
    outward = np.einsum("ij,ij->i", layer.outer_offsets, sphere.vertices)
    assert np.all(outward > 0)


def test_sphere_with_a_hole_falls_back_without_nan(sphere: trimesh.Trimesh) -> None:
    # Cut away the cap around +z: rays from the bottom run out through the hole and miss.
    keep = sphere.triangles_center[:, 2] < 0.6
    holed = trimesh.Trimesh(sphere.vertices, sphere.faces[keep], process=False)
    hull = _hull(holed)
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=50, inset=1.0))
    _assert_well_formed(layer, hull)
    assert np.linalg.norm(layer.points, axis=1).max() < 0.4


def test_outer_offset_follows_local_thickness() -> None:
    plate = trimesh.creation.box(extents=[10.0, 10.0, 0.4]).subdivide().subdivide().subdivide()
    hull = _hull(plate)
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=60, inset=0.7))
    faces_up = np.abs(hull.normals[:, 2]) > 0.99
    lengths = np.linalg.norm(layer.outer_offsets[faces_up], axis=1)
    assert np.median(lengths) == pytest.approx(0.25 * 0.4, rel=0.2)
    # The plate's inner points lie in its mid plane, not on its faces.
    assert np.abs(layer.points[:, 2]).max() < 0.2


def _flat_grid() -> trimesh.Trimesh:
    xs, ys = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 6))
    vertices = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(36)])
    faces = []
    for row in range(5):
        for col in range(5):
            a = row * 6 + col
            faces += [[a, a + 1, a + 7], [a, a + 7, a + 6]]
    return trimesh.Trimesh(vertices, np.array(faces), process=False)


def test_flat_meshes_are_refused() -> None:
    quad = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 3]])
    for mesh in (quad, _flat_grid()):
        with pytest.raises(MeshVolumeError, match="flat: it has no volume"):
            build_inner_layer(_hull(mesh))
    squashed = trimesh.creation.icosphere(subdivisions=2)
    squashed.vertices[:, 2] *= 1e-7
    with pytest.raises(MeshVolumeError, match="flat"):
        build_inner_layer(_hull(squashed))


def test_bad_parameters_are_refused(sphere: trimesh.Trimesh) -> None:
    with pytest.raises(ValueError, match="inset"):
        build_inner_layer(_hull(sphere), InnerLayerParameters(target_count=10, inset=1.5))
    with pytest.raises(ValueError, match="target count must be between 1 and 10000"):
        build_inner_layer(_hull(sphere), InnerLayerParameters(target_count=0, inset=0.5))


def test_progress_is_monotone_and_ends_at_one(sphere: trimesh.Trimesh) -> None:
    calls: list[tuple[float, str]] = []
    build_inner_layer(
        _hull(sphere), InnerLayerParameters(100, 0.7), lambda f, m: calls.append((f, m))
    )
    fractions = [fraction for fraction, _ in calls]
    assert len(calls) >= 5
    assert fractions == sorted(fractions) and fractions[0] >= 0.0
    assert fractions[-1] == 1.0
    assert all(isinstance(message, str) and message for _, message in calls)


@pytest.mark.shared
def test_open_suzanne(shared_meshes: Path) -> None:
    hull = load_mesh(shared_meshes / "suzanne.obj")
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=150, inset=0.7))
    _assert_well_formed(layer, hull)
    assert 0.7 * 150 <= len(layer.points) <= 1.3 * 150


@pytest.mark.shared
def test_watertight_cheburashka(shared_meshes: Path) -> None:
    hull = load_mesh(shared_meshes / "cheburashka.obj")
    layer = build_inner_layer(hull)
    _assert_well_formed(layer, hull)
    assert 280 <= len(layer.points) <= 520
    mesh = trimesh.Trimesh(hull.vertices, hull.faces, process=False)
    assert np.all(mesh.contains(layer.points))
    assert np.median(np.bincount(layer.vertex_to_inner)) >= 8  # 6669 vertices / ~400 points


# -- dense meshes: a bounded subset is measured ----------------------------------------------


@pytest.fixture
def small_subset(monkeypatch: pytest.MonkeyPatch) -> int:
    """The dense-mesh path on meshes the test can afford: measure at most 500 vertices."""
    monkeypatch.setattr(inner_layer, "MAX_BALL_VERTICES", 500)
    return 500


def test_a_dense_sphere_measured_on_a_subset_matches_the_exact_layer(small_subset: int) -> None:
    fine = trimesh.creation.icosphere(subdivisions=4)  # 2562 vertices: five times the subset
    hull = _hull(fine)
    for inset in (0.5, 1.0):
        layer = build_inner_layer(hull, InnerLayerParameters(target_count=80, inset=inset))
        _assert_well_formed(layer, hull)
        assert 0.7 * 80 <= len(layer.points) <= 1.3 * 80
        # the medial point of every vertex is the centre: points at (1 - inset) of the radius
        assert np.linalg.norm(layer.points, axis=1).mean() == pytest.approx(1 - inset, abs=0.06)
        assert np.all(fine.contains(layer.points))


def test_a_dense_capsule_keeps_its_medial_axis(small_subset: int,
                                                capsule: trimesh.Trimesh) -> None:
    dense = capsule.subdivide()
    assert len(dense.vertices) > 3 * small_subset
    hull = _hull(dense)
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=60, inset=1.0))
    _assert_well_formed(layer, hull)
    assert np.linalg.norm(layer.points[:, :2], axis=1).max() < 0.15
    pole = int(np.argmax(hull.vertices[:, 2]))
    assert layer.points[layer.vertex_to_inner[pole], 2] > 2.4  # its cap's centre, not z = 0


def test_a_measurement_never_crosses_a_gap_to_another_part(small_subset: int) -> None:
    """Two spheres 1 % of their size apart (lips closed over a mouth slit): a vertex takes
    its radius and inner point from its own part, never from the subset across the gap."""
    upper = trimesh.creation.icosphere(subdivisions=4)
    lower = upper.copy()
    lower.apply_translation([0.0, 0.0, -2.02])
    both = trimesh.util.concatenate([upper, lower])
    hull = _hull(both)
    layer = build_inner_layer(hull, InnerLayerParameters(target_count=60, inset=0.7))
    side = hull.vertices[:, 2] > -1.01
    for point in range(len(layer.points)):
        members = side[layer.vertex_to_inner == point]
        assert members.all() or not members.any()


def test_a_dense_build_can_be_cancelled_while_it_measures(small_subset: int) -> None:
    hull = _hull(trimesh.creation.icosphere(subdivisions=4))
    seen: list[str] = []

    def cancel_at_the_balls(fraction: float, message: str) -> None:
        seen.append(message)
        if message == "Fitting medial balls":
            raise OperationCancelled("test")

    with pytest.raises(OperationCancelled):
        build_inner_layer(hull, progress=cancel_at_the_balls)
    assert "Choosing where to measure the dense mesh" in seen
    assert "Grouping hull vertices into inner points" not in seen


def test_the_subset_is_spread_evenly_and_bounded() -> None:
    mesh = trimesh.creation.icosphere(subdivisions=5)  # 10242 vertices
    chosen = inner_layer._spread_subset(np.asarray(mesh.vertices), float(mesh.area), 1000)
    assert 600 <= len(chosen) <= 1150 and np.all(np.diff(chosen) > 0)
    # every vertex of the sphere has a chosen vertex close by (no bald patch)
    from scipy.spatial import cKDTree
    gap, _ = cKDTree(mesh.vertices[chosen]).query(mesh.vertices)
    assert gap.max() < 4 * np.sqrt(mesh.area / 1000)


# -- the mesh bookkeeping agrees with trimesh's -----------------------------------------------


def _meshes_to_judge() -> list[trimesh.Trimesh]:
    closed = trimesh.creation.icosphere(subdivisions=2)
    flipped = closed.copy()
    flipped.faces[7] = flipped.faces[7][::-1]
    holed = closed.copy()
    holed.faces = holed.faces[5:]
    tripled = closed.copy()  # one edge shared by three triangles
    tripled.faces = np.vstack([tripled.faces, [[0, 1, 100]]])
    return [closed, flipped, holed, tripled, trimesh.creation.box(),
            trimesh.creation.capsule(count=[8, 8])]


@pytest.mark.parametrize("which", range(6))
def test_watertight_and_winding_are_judged_as_trimesh_does(which: int) -> None:
    mesh = _meshes_to_judge()[which]
    faces = np.asarray(mesh.faces)
    judged = trimesh.Trimesh(mesh.vertices, faces, process=False)
    assert is_watertight(faces) == judged.is_watertight
    assert is_winding_consistent(faces) == judged.is_winding_consistent


def test_first_rows_is_numpy_unique_of_rows() -> None:
    rng = np.random.default_rng(4)
    for rows in (rng.integers(0, 5, (400, 3)), rng.integers(-3, 3, (300, 2)),
                 rng.integers(0, 2**40, (200, 3)) // 2**30):
        _, first, inverse = np.unique(rows, axis=0, return_index=True, return_inverse=True)
        mine_first, mine_inverse = first_rows(rows)
        assert np.array_equal(mine_first, first)
        assert np.array_equal(mine_inverse, inverse.reshape(-1))
