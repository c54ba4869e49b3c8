"""The bundled sample puppets (resources/puppets/, made by tools/make_sample_puppets.py): each
opens rigged and cut, the frog's mouth really opens, and the committed files are exactly what
the generator makes."""

from __future__ import annotations

import importlib.util
import sys
from types import ModuleType

import numpy as np
import pytest
import trimesh
from conftest import PUPPETS, REPO

from app.model.io.puppet_xml import load_puppet, puppet_to_bytes
from app.model.puppet import Puppet
from app.solver.influence import points_in_superquadric

SAMPLES = ("frog", "teddy", "sheet", "sharkfin", "lamp", "egg")


@pytest.fixture(scope="module")
def generator() -> ModuleType:
    path = REPO / "tools" / "make_sample_puppets.py"
    spec = importlib.util.spec_from_file_location("make_sample_puppets", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while decorating
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def loaded() -> dict[str, Puppet]:
    return {name: load_puppet(PUPPETS / f"{name}.xml") for name in SAMPLES}


@pytest.fixture(scope="module")
def frog(loaded: dict[str, Puppet]) -> Puppet:
    return loaded["frog"]


def _solid(puppet: Puppet) -> trimesh.Trimesh:
    return trimesh.Trimesh(puppet.hull.vertices, puppet.hull.faces, process=False)


def _lips(frog: Puppet) -> tuple[np.ndarray, np.ndarray]:
    """Inner points bound to the upper-lip and the lower-lip connection (the ones the index
    finger and the thumb drive)."""
    rig, points = frog.rig, frog.inner_layer.points
    upper = [frog.rig.element(e) for e in rig.connection_elements(frog.fingers[1].related_conn)]
    lower = [frog.rig.element(e) for e in rig.connection_elements(frog.fingers[0].related_conn)]
    up = np.concatenate([b.bound_points for b in upper])
    low = np.concatenate([b.bound_points for b in lower])
    return points[up], points[low]


# ------------------------------------------------------------------ every sample


def test_the_generator_knows_exactly_the_committed_samples(generator, sample_puppets):
    assert sorted(generator.DESIGNS) == sorted(SAMPLES)
    assert sorted(p.stem for p in sample_puppets) == sorted(SAMPLES)


@pytest.mark.parametrize("name", SAMPLES)
def test_sample_opens_rigged_and_cut(loaded, name):
    puppet = loaded[name]
    assert puppet.hull is not None and puppet.inner_layer is not None
    assert puppet.rig.validate() == []
    assert puppet.rig.connections, f"{name} has no connection to animate"
    bound_anywhere: list[np.ndarray] = []
    for conn_id, conn in puppet.rig.connections.items():
        assert conn.links, f"{name}: connection {conn_id} links nothing"
        for element_id in puppet.rig.connection_elements(conn_id):
            element = puppet.rig.element(element_id)
            assert element.cutmark, f"{name}: {element.name} was never cut"
            assert len(element.bound_points) > 0, f"{name}: {element.name} moves no point"
            bound_anywhere.append(element.bound_points)
    everything = np.concatenate(bound_anywhere)
    assert len(np.unique(everything)) == len(everything), f"{name}: a point has two owners"


@pytest.mark.parametrize("name", SAMPLES)
def test_bound_points_lie_inside_their_bones_influence_region(loaded, name):
    """The cut the generator made agrees with eq. 3.1 as the studio evaluates it."""
    puppet = loaded[name]
    points = puppet.inner_layer.points
    for bone in puppet.rig.bones.values():
        sq = bone.influence
        inside = points_in_superquadric(points, bone.midpoint, bone.frame(), sq.radii, sq.e, sq.n)
        assert set(bone.bound_points.tolist()) <= set(inside.tolist()), bone.name


@pytest.mark.parametrize("name", SAMPLES)
def test_sample_hull_is_a_clean_modest_solid_about_one_to_two_units_tall(loaded, name):
    solid = _solid(loaded[name])
    assert solid.is_watertight and solid.volume > 0
    assert 500 <= len(solid.vertices) <= 6000
    height = float(np.ptp(solid.vertices[:, 1]))
    assert 0.9 <= height <= 2.0
    assert solid.bounds[0, 1] >= -0.05  # stands on the ground plane, +Y up


# ------------------------------------------------------------------ the frog


def test_frog_mouth_slit_separates_the_jaws(frog):
    upper, lower = _lips(frog)
    assert upper[:, 1].min() > lower[:, 1].max(), "upper and lower lip points interleave"
    # across the front of the mouth, the height between the jaws is air, while just above
    # and below it is puppet: the slit really cuts the jaws apart there
    gap_y = 0.5 * (upper[:, 1].min() + lower[:, 1].max())
    solid = _solid(frog)
    front_z = np.percentile(np.concatenate([upper[:, 2], lower[:, 2]]), 75)
    xs = np.linspace(-0.3, 0.3, 7)
    in_gap = np.column_stack([xs, np.full_like(xs, gap_y), np.full_like(xs, front_z)])
    assert not solid.contains(in_gap).any()
    assert solid.contains(in_gap + [0.0, 0.08, 0.0]).all()
    assert solid.contains(in_gap - [0.0, 0.08, 0.0]).all()


def test_frog_has_no_point_on_both_lips(frog):
    rig = frog.rig
    upper = {e for e in rig.connection_elements(frog.fingers[1].related_conn)}
    lower = {e for e in rig.connection_elements(frog.fingers[0].related_conn)}
    assert upper.isdisjoint(lower)
    up = np.concatenate([rig.element(e).bound_points for e in upper])
    low = np.concatenate([rig.element(e).bound_points for e in lower])
    assert not set(up.tolist()) & set(low.tolist())


def _on_segment(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
    t = float(np.clip(np.dot(point - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0))
    return float(np.linalg.norm(a + t * (b - a) - point)) < 1e-9


def test_four_fingers_lift_the_upper_lip_and_the_thumb_the_lower(frog):
    rig, fingers, tips = frog.rig, frog.fingers, frog.hand.fingertips
    upper_conn, lower_conn = fingers[1].related_conn, fingers[0].related_conn
    assert upper_conn != lower_conn
    assert all(f.active for f in fingers)
    assert {f.related_conn for f in fingers[1:]} == {upper_conn}
    for finger in fingers:
        conn = rig.connections[finger.related_conn]
        assert conn.extern_control  # driven by the hand, not by CCD goals
        assert finger.related_link in conn.links
        bones = [rig.bones[e] for e in rig.connection_elements(conn.id)]
        assert any(_on_segment(tips[finger.finger], b.tail, b.end) for b in bones), (
            f"fingertip {finger.finger} is not on a bone of connection {conn.id}"
        )
    # the thumb sits below every other fingertip: opening the hand opens the mouth
    assert tips[0, 1] < tips[1:, 1].min()


def test_frog_lip_magnets_open_the_upper_lip_up_and_the_lower_lip_down(frog):
    rig = frog.rig
    for e in rig.connection_elements(frog.fingers[1].related_conn):
        magnet = rig.bones[e].magnet
        assert magnet is not None and magnet.lower < 0 < magnet.upper < -magnet.lower
    for e in rig.connection_elements(frog.fingers[0].related_conn):
        magnet = rig.bones[e].magnet
        assert magnet is not None and magnet.lower < 0 < -magnet.lower < magnet.upper


def test_frog_rotation_point_is_inside_behind_and_below_the_mouth(frog):
    solid = _solid(frog)
    wrist = frog.hand.rotation_point
    assert solid.contains(wrist[None])[0]
    tips = frog.hand.fingertips
    assert wrist[1] < tips[:, 1].min() and wrist[2] < tips[:, 2].min()
    for curve, tip in zip(frog.hand.curves, tips, strict=True):
        assert np.array_equal(curve[0], wrist) and np.array_equal(curve[-1], tip)


def test_frog_has_a_flagship_resolution(frog):
    assert 3000 <= len(frog.hull.vertices) <= 6000


# ------------------------------------------------------------------ determinism


def test_generating_twice_writes_identical_bytes(generator, tmp_path):
    first = generator.write_puppet("egg", tmp_path / "a")
    second = generator.write_puppet("egg", tmp_path / "b")
    for a, b in zip(first, second, strict=True):
        assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("name", SAMPLES)
def test_committed_files_are_a_fresh_generation(generator, tmp_path, name):
    for fresh in generator.write_puppet(name, tmp_path):
        committed = PUPPETS / fresh.name
        assert fresh.read_bytes() == committed.read_bytes(), (
            f"{committed} is stale: run .venv/bin/python tools/make_sample_puppets.py"
        )


@pytest.mark.parametrize("name", SAMPLES)
def test_committed_xml_round_trips_byte_identically(loaded, name):
    assert puppet_to_bytes(loaded[name], PUPPETS) == (PUPPETS / f"{name}.xml").read_bytes()


def test_generator_rejects_an_unknown_name(generator, capsys):
    assert generator.main(["dragon"]) == 2
    assert "dragon" in capsys.readouterr().err


def test_the_frog_is_painted_like_a_frog() -> None:
    from app.model.io.mesh_io import load_mesh

    colors = load_mesh(PUPPETS / "frog.obj").colors.astype(int)
    r, g, b = colors.T
    green = (g > r + 25) & (g > b + 25)
    assert green.mean() > 0.6
    assert ((r > g + 60) & (r > b + 40)).sum() > 50  # the mouth inside
    assert (colors.max(axis=1) < 40).sum() > 20  # the pupils
