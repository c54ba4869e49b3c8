"""The bundled sample puppets (resources/puppets/, made by tools/make_sample_puppets.py): each
opens rigged and cut, the frog's mouth really opens, and the committed files are what the
generator makes: the same structure, ids and bindings, every float within the generator's
tolerance (another CPU's last bits are no difference, a stale sample is)."""

from __future__ import annotations

import importlib.util
import math
import re
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
import trimesh
from conftest import PUPPETS, REPO
from lxml import etree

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


@pytest.fixture(scope="module")
def fresh(generator, tmp_path_factory) -> dict[str, tuple[Path, Path]]:
    out = tmp_path_factory.mktemp("fresh")
    return {name: generator.write_puppet(name, out) for name in SAMPLES}


@pytest.mark.parametrize("name", SAMPLES)
def test_committed_files_are_a_fresh_generation(generator, fresh, name):
    for made in fresh[name]:
        problems = generator.stale_differences(made, PUPPETS / made.name)
        assert not problems, (
            f"{made.name} is stale ({len(problems)} differences, first: {problems[0]}): "
            "run .venv/bin/python tools/make_sample_puppets.py"
        )


_NUMBER = re.compile(r"(?<![\w.+-])[-+]?\d+\.\d*(?:[eE][-+]?\d+)?(?![\w.])")


def _nudged(text: str, ulps: int, seed: int) -> tuple[str, int]:
    """``text`` with every float moved by 1..``ulps`` units in the last place (either way),
    as another CPU's arithmetic might leave it; and how many floats were moved."""
    rng = np.random.default_rng(seed)
    count = 0

    def nudge(match: re.Match[str]) -> str:
        nonlocal count
        count += 1
        value = float(match.group())
        toward = np.inf if rng.random() < 0.5 else -np.inf
        for _ in range(int(rng.integers(1, ulps + 1))):
            value = float(np.nextafter(value, toward))
        return repr(value)

    head, declaration, body = text.rpartition("?>")  # <?xml version="1.0"?> is no float
    return head + declaration + _NUMBER.sub(nudge, body), count


@pytest.mark.parametrize("name", SAMPLES)
def test_the_staleness_check_ignores_a_few_ulps_in_every_float(generator, fresh, tmp_path,
                                                                name):
    for made in fresh[name]:
        text = made.read_text(encoding="utf-8")
        nudged, count = _nudged(text, ulps=4, seed=len(name))
        assert count > 1000 and nudged != text
        other_cpu = tmp_path / made.name
        other_cpu.write_text(nudged, encoding="utf-8")
        assert generator.stale_differences(made, other_cpu) == []
        assert generator.stale_differences(other_cpu, PUPPETS / made.name) == []


def _edited(path: Path, tmp_path: Path, old: str, new: str) -> Path:
    text = path.read_text(encoding="utf-8")
    assert text.count(old) >= 1, old
    stale = tmp_path / path.name
    stale.write_text(text.replace(old, new, 1), encoding="utf-8")
    return stale


def test_the_staleness_check_catches_a_moved_node(generator, fresh, tmp_path):
    _, xml = fresh["sheet"]
    stale = _edited(xml, tmp_path, '<ENDNODE X="0.4" Y="0.7"', '<ENDNODE X="0.4001" Y="0.7"')
    problems = generator.stale_differences(xml, stale)
    assert len(problems) == 1 and "ENDNODE@X" in problems[0]


def test_the_staleness_check_catches_a_changed_binding(generator, fresh, tmp_path):
    _, xml = fresh["sheet"]
    binding = etree.parse(str(xml)).find(".//SKELETONBONE/BINDING").text.split()
    start = f'<BINDING COUNT="{len(binding)}">\n        '
    stale = _edited(xml, tmp_path, f"{start}{binding[0]} ", f"{start}{int(binding[0]) + 1} ")
    problems = generator.stale_differences(xml, stale)
    assert problems and "BINDING" in problems[0]


def test_the_staleness_check_catches_a_moved_inner_point_and_hull_vertex(generator, fresh,
                                                                         tmp_path):
    obj, xml = fresh["egg"]
    points = etree.parse(str(xml)).find(".//INNERLAYER/POINTS").text.split()
    moved = repr(float(points[4]) + 1e-4)
    stale = _edited(xml, tmp_path, f" {points[4]} ", f" {moved} ")
    assert any("POINTS" in p for p in generator.stale_differences(xml, stale))
    vertex = obj.read_text().splitlines()[1]  # "v x y z r g b"
    x = vertex.split()[1]
    stale_obj = _edited(obj, tmp_path, vertex, vertex.replace(x, repr(float(x) + 1e-3), 1))
    assert generator.stale_differences(obj, stale_obj) == [
        f"egg.obj line 2, value 2: {repr(float(x) + 1e-3)} (fresh: {x})"]


def test_the_staleness_check_catches_a_changed_structure(generator, fresh, tmp_path):
    obj, xml = fresh["lamp"]
    stale = _edited(xml, tmp_path, "<FIXEDEND", "<!-- --><FIXEDEND")
    assert generator.stale_differences(xml, stale) == []  # a comment is no content
    stale = _edited(xml, tmp_path, 'CUTMARK="1"', 'CUTMARK="0"')
    assert any("CUTMARK" in p for p in generator.stale_differences(xml, stale))
    lines = obj.read_text().splitlines()
    (tmp_path / "short.obj").write_text("\n".join(lines[:-1]) + "\n")
    assert "lines" in generator.stale_differences(obj, tmp_path / "short.obj")[0]


def test_the_check_command_says_the_samples_are_up_to_date(generator, capsys):
    assert generator.main(["--check", "egg"]) == 0
    assert "up to date" in capsys.readouterr().out


def test_written_floats_have_at_most_the_fixed_decimals(fresh, generator):
    for made in fresh["frog"]:
        for token in _NUMBER.findall(made.read_text()):
            digits = token.split("e")[0].partition(".")[2]
            assert "e" in token.lower() or len(digits) <= generator.DECIMALS, token


def test_fixed_precision_keeps_values_within_the_bounds_the_reader_checks(generator):
    assert generator.fixed_precision(math.pi) <= math.pi
    assert generator.fixed_precision(-math.pi) >= -math.pi
    assert generator.fixed_precision(0.30000000000000004) == 0.3
    assert generator.fixed_precision(0.29999999999999993) == 0.3
    assert repr(generator.fixed_precision(-1.7e-18)) == "0.0"


@pytest.mark.parametrize("name", SAMPLES)
def test_committed_xml_round_trips_byte_identically(loaded, name):
    assert puppet_to_bytes(loaded[name], PUPPETS) == (PUPPETS / f"{name}.xml").read_bytes()


def test_generator_rejects_an_unknown_name(generator, capsys):
    assert generator.main(["dragon"]) == 2
    assert "dragon" in capsys.readouterr().err


def test_the_frog_is_painted_like_a_frog() -> None:
    from app.model.io.mesh_io import load_mesh

    hull = load_mesh(PUPPETS / "frog.obj")
    colors = hull.colors.astype(int)
    r, g, b = colors.T
    green = (g > r + 25) & (g > b + 25)
    # by surface area, as it is seen: the lips' fine grid puts many small vertices in the mouth
    mesh = trimesh.Trimesh(hull.vertices, hull.faces, process=False)
    area = np.zeros(len(colors))
    np.add.at(area, mesh.faces.ravel(), np.repeat(mesh.area_faces / 3.0, 3))
    assert area[green].sum() / area.sum() > 0.6
    assert ((r > g + 60) & (r > b + 40)).sum() > 50  # the mouth inside
    assert (colors.max(axis=1) < 40).sum() > 20  # the pupils


def _jiggled(function, rng: np.random.Generator, ulps: int):
    """``function`` whose float results are moved by up to ``ulps`` units in the last place,
    as another CPU's SIMD sums, FMA or ray engine might leave them."""
    def wrapped(*args, **kwargs):
        values = np.array(function(*args, **kwargs), dtype=np.float64)
        steps = rng.integers(-ulps, ulps + 1, size=values.shape)
        for k in range(1, ulps + 1):
            values = np.where(steps >= k, np.nextafter(values, np.inf), values)
            values = np.where(steps <= -k, np.nextafter(values, -np.inf), values)
        return values

    return wrapped


@pytest.mark.parametrize("name", ["sheet", "frog", "teddy"])
def test_a_generation_with_last_bit_noise_in_the_inner_layer_is_no_stale_sample(
        generator, tmp_path, monkeypatch, name):
    """The sheet (a box: exact ties everywhere), the frog and the teddy (mirror images) made
    with the normals, thicknesses and medial radii a few ulps off still match the committed
    files: ties fall the same way, so no inner point, index or binding changes."""
    from app.model import inner_layer

    rng = np.random.default_rng(7)
    for step in ("_unit_normals", "_fill_from_neighbours", "_shrink_balls"):
        monkeypatch.setattr(inner_layer, step, _jiggled(getattr(inner_layer, step), rng, 8))
    for made in generator.write_puppet(name, tmp_path):
        assert generator.stale_differences(made, PUPPETS / made.name) == []


def test_the_frogs_lips_are_a_fine_mesh_that_does_not_cross_itself_at_rest(frog):
    """Issue 13: the mouth slit was cut by a plain wedge whose lips were a few sliver
    triangles over 1 unit long, too coarse to bend; the lips are now the cutter's grid."""
    from app.solver.triangle_intersection import count_crossings

    v, f = frog.hull.vertices, frog.hull.faces
    assert count_crossings(v, f) == 0
    centre = v[f].mean(axis=1)
    mouth = (np.abs(centre[:, 1] - 0.95) < 0.08) & (np.abs(centre[:, 0]) < 0.5)
    longest = np.linalg.norm(v[f] - v[np.roll(f, 1, axis=1)], axis=2).max(axis=1)
    assert mouth.sum() > 1000
    assert longest[mouth].max() < 0.12
