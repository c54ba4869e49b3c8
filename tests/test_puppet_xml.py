"""The puppet file as a user meets it: what is saved comes back exactly, files in the bare
thesis layout open, the mesh is found relative to the puppet, and a save never produces a
file that will not open."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from app.model.errors import PuppetFileError
from app.model.expressions import ExpressionPreset
from app.model.glove_profile import FingerCalibration, GloveProfile
from app.model.hand import FingerObject, HandModel
from app.model.io.mesh_io import load_mesh
from app.model.io.puppet_xml import (
    SCHEMA_PATH,
    load_puppet,
    puppet_from_bytes,
    puppet_to_bytes,
    save_puppet,
    validate_file,
)
from app.model.puppet import InnerLayer, InnerLayerParameters, Puppet
from app.model.rig import Bone, Box, Connection, Link, LinkType, Magnet, Superquadric
from app.model.skin_parameters import ConstraintMethod, SkinLayer, SkinParameters, SkinSolver

OCTAHEDRON_OBJ = """\
# a closed octahedron, six vertices
v 1 0 0
v -1 0 0
v 0 1 0
v 0 -1 0
v 0 0 1
v 0 0 -1
f 1 3 5
f 3 2 5
f 2 4 5
f 4 1 5
f 3 1 6
f 2 3 6
f 4 2 6
f 1 4 6
"""

FLAT_OBJ = """\
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
f 1 2 3
f 1 3 4
"""


def write_octahedron(folder: Path, name: str = "octa.obj") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(OCTAHEDRON_OBJ, encoding="utf-8")
    return path


def rich_puppet(mesh: Path | None) -> Puppet:
    """A puppet with every kind of content set away from its defaults (awkward floats on
    purpose: they must survive exactly)."""
    rng = np.random.default_rng(7)
    puppet = Puppet(name="Frög & <friends>")
    if mesh is not None:
        puppet.hull = load_mesh(mesh)
        puppet.mesh_path = str(mesh.resolve())
        n = len(puppet.hull.vertices)
        puppet.inner_layer = InnerLayer(
            points=rng.normal(size=(4, 3)) * 0.1,
            vertex_to_inner=np.arange(n, dtype=np.int64) % 4,
            outer_offsets=rng.normal(size=(n, 3)) * 0.01,
            parameters=InnerLayerParameters(target_count=4, inset=0.55),
        )
    rig = puppet.rig
    rig.bones[0] = Bone(0, np.array([0.1, 0.2, 0.3]), np.array([0.1 + 0.2, -1e-17, 2.5]),
                        name="upper lip", cutmark=True, related_link=1,
                        influence=Superquadric(np.array([0.3, 0.25, 1 / 3]), e=0.7, n=1.3,
                                               orientation=np.array([0.9, 0.1, -0.2, 0.3])),
                        magnet=Magnet(lower=-0.1, upper=math.radians(50), strength=0.25,
                                      reach=0.2),
                        bound_points=np.array([0, 2], dtype=np.int64))
    rig.bones[1] = Bone(1, np.array([0.3, 0.0, 2.5]), np.array([0.5, 0.1, 3.0]),
                        name="lower lip", bound_points=np.array([1], dtype=np.int64))
    rig.bones[2] = Bone(2, np.array([0.5, 0.1, 3.0]), np.array([0.6, 0.2, 3.5]))
    rig.boxes[5] = Box(5, np.array([1.0, 2.0, 3.0]), np.array([0.5, 0.25, 0.125]), name="jaw",
                       orientation=np.array([0.5, 0.5, 0.5, 0.5]), cutmark=True,
                       magnet=Magnet(), bound_points=np.array([3], dtype=np.int64))
    rig.boxes[6] = Box(6, np.array([-1.0, 0.0, 0.0]), np.array([0.1, 0.1, 0.1]))
    rig.links[1] = Link(1, 0, 1, np.array([0.3, 0.0, 2.5]), kind=LinkType.ROTATION,
                        axes=(True, False, True),
                        ranges={"XY": (-0.5, 0.7), "XZ": (0.0, 0.0), "YZ": (-math.pi, 1.25)},
                        cone_axis=np.array([0.0, 0.6, 0.8]), cone_half_angle=0.4,
                        twist_range=(-0.3, 0.3), stiffness=0.35, end_effector=True,
                        max_step=0.05, link_matrix_id=4, keep_direction=True,
                        axis_orientation=np.array([0.8, -0.36, 0.48, 0.0]))  # unit, exact
    rig.links[2] = Link(2, 1, 2, np.array([0.5, 0.1, 3.0]), kind=LinkType.TRANSLATION,
                        translation_range=(-0.2, 0.45), stiffness=1.0)
    rig.links[3] = Link(3, 5, 6, np.array([0.0, 1.0, 1.5]), kind=LinkType.LOCK,
                        cone_half_angle=1.0)  # a half angle with no cone must survive too
    rig.links[4] = Link(4, 2, 5, np.array([0.0, 0.0, 0.0]))
    rig.boxes[7] = Box(7, np.array([-1.5, 0.0, 0.0]), np.array([0.1, 0.1, 0.1]))
    rig.links[5] = Link(5, 6, 7, np.array([-1.2, 0.0, 0.0]))  # in no connection
    rig.connections[1] = Connection(1, links=[1, 2], root=0, name="mouth",
                                    fixed_ends=[2], extern_control=True, conn_matrix_id=3)
    # shares link 2 with the mouth, and lists its links out of tree order
    rig.connections[2] = Connection(2, links=[3, 2, 4], root=1, name="jaw chain")
    puppet.fingers = [FingerObject(0, 1, 1, True),
                      FingerObject(1, 3, 2, True, gain=-0.5, invert=True, mode="rate"),
                      FingerObject(2), FingerObject(3, 2, 1, False, mode="absolute"),
                      FingerObject(4, -1, 2, gain=1 / 3)]
    puppet.hand = HandModel(
        rotation_point=np.array([0.0, -1.0, 0.5]),
        fingertips=rng.normal(size=(5, 3)),
        curves=[rng.normal(size=(3, 3)), np.zeros((0, 3)), rng.normal(size=(1, 3)),
                np.zeros((0, 3)), rng.normal(size=(2, 3))],
    )
    puppet.glove_profile = GloveProfile(device="5DT Data Glove 5 Ultra", fingers=[
        FingerCalibration(0.1, 0.05, 0.9, False), FingerCalibration(0.2, 0.0, 0.8, True),
        FingerCalibration(), FingerCalibration(0.0, 0.1, 0.7), FingerCalibration(0.3, 0.2, 1.0)])
    puppet.skin = SkinParameters(solver=SkinSolver.VERLET, timestep=0.25,
                                 spring_velocity_damping=0.45, spring_constant=12.5,
                                 bone_spring_length=0.35, use_constraints=False,
                                 constraint_method=ConstraintMethod.CIRCUMSTANCE,
                                 minimum_spring_length=0.3, maximum_spring_length=1.7,
                                 constraint_loops=5, apply_gravity=True, gravity=1.62,
                                 compliance=2.5e-7, substeps=8, simulation_rate_hz=60.0,
                                 extra_layers=(SkinLayer("fat", -0.4, 0.75, 3.5, 0.15),
                                               SkinLayer("Müskel & <deep>", -1.25, 2.0, 1 / 3,
                                                         0.0)))
    puppet.expressions = [ExpressionPreset("Grin", (0.1, 0.9, 0.9, 0.9, 0.1)),
                          ExpressionPreset("Ooh", (1 / 3, 0.0, 1.0, 0.5, 0.25))]
    puppet.unit_normalize = False
    return puppet


@pytest.fixture
def mesh_file(tmp_path: Path) -> Path:
    return write_octahedron(tmp_path / "meshes")


def test_round_trip_is_exact_and_saving_twice_gives_identical_bytes(tmp_path: Path,
                                                                     mesh_file: Path) -> None:
    original = rich_puppet(mesh_file)
    path = tmp_path / "puppets" / "frog.xml"
    path.parent.mkdir()
    save_puppet(original, path)
    first = path.read_bytes()
    assert not Path(f"{path}.bak").exists()  # nothing to keep on the first save

    loaded = load_puppet(path)
    assert loaded.same_content(original)
    assert loaded.path == path and loaded.hull is not None
    # spot checks that cannot pass by accident of an incomplete same_content
    assert loaded.rig.bones[0].end[0] == 0.1 + 0.2
    assert loaded.rig.links[3].kind is LinkType.LOCK and loaded.rig.links[3].cone_axis is None
    assert loaded.rig.links[3].cone_half_angle == 1.0
    assert loaded.rig.connections[2].links == [3, 2, 4]
    assert loaded.rig.bones[1].magnet is None and loaded.rig.boxes[5].magnet == Magnet()
    assert loaded.skin.constraint_method is ConstraintMethod.CIRCUMSTANCE
    assert loaded.skin.extra_layers == original.skin.extra_layers  # order, names, 1/3 exact
    assert loaded.skin.extra_layers[1].name == "Müskel & <deep>"
    assert loaded.name == "Frög & <friends>"
    assert loaded.hand.curves[1].shape == (0, 3) and loaded.hand.curves[4].shape == (2, 3)

    save_puppet(loaded, path)
    assert path.read_bytes() == first
    assert Path(f"{path}.bak").read_bytes() == first

    loaded.rig.bones[2].name = "chin"
    save_puppet(loaded, path)
    assert Path(f"{path}.bak").read_bytes() == first  # the previous version is kept
    assert load_puppet(path).rig.bones[2].name == "chin"


def test_finger_gain_invert_and_mode_round_trip_and_defaults_are_not_written(
        tmp_path: Path, mesh_file: Path) -> None:
    path = tmp_path / "frog.xml"
    save_puppet(rich_puppet(mesh_file), path)
    fingers = load_puppet(path).fingers
    assert (fingers[1].gain, fingers[1].invert, fingers[1].mode) == (-0.5, True, "rate")
    assert fingers[3].mode == "absolute" and fingers[4].gain == 1 / 3  # exact
    assert (fingers[0].gain, fingers[0].invert, fingers[0].mode) == (1.0, False, "relative")
    root = etree.parse(str(path)).getroot()
    thumb = root.find("FINGEROBJECTS/FINGER01")
    assert set(thumb.attrib) == {"RELATEDLINK", "RELATEDCONN", "ACTIVE"}  # thesis layout
    assert root.find("FINGEROBJECTS/FINGER02").get("MODE") == "rate"


def test_saved_file_is_valid_against_the_schema(tmp_path: Path, mesh_file: Path) -> None:
    path = tmp_path / "frog.xml"
    save_puppet(rich_puppet(mesh_file), path)
    schema = etree.XMLSchema(etree.parse(str(SCHEMA_PATH)))
    assert schema.validate(etree.parse(str(path))), schema.error_log


def test_mesh_path_is_written_relative_to_the_puppet_file(tmp_path: Path,
                                                          mesh_file: Path) -> None:
    puppet = rich_puppet(mesh_file)
    path = tmp_path / "puppets" / "frog.xml"
    path.parent.mkdir()
    save_puppet(puppet, path)
    root = etree.parse(str(path)).getroot()
    assert root.find("MESH").get("PATH") == "../meshes/octa.obj"
    assert puppet.mesh_path == "../meshes/octa.obj" and puppet.path == path

    # "Save As" into another folder re-expresses the path; both copies open
    other = tmp_path / "elsewhere" / "deeper" / "frog copy.xml"
    other.parent.mkdir(parents=True)
    save_puppet(load_puppet(path), other)
    assert etree.parse(str(other)).getroot().find("MESH").get("PATH") == \
        "../../meshes/octa.obj"
    assert load_puppet(other).same_content(load_puppet(path)) is False  # mesh_path differs
    assert load_puppet(other).hull == load_puppet(path).hull


def test_long_lists_round_trip_through_split_text(tmp_path: Path) -> None:
    """Lists longer than one chunk are split by index comments (each text node stays small
    for the safe parser); they read back exactly and still validate."""
    rng = np.random.default_rng(3)
    puppet = Puppet(name="big")
    n = 25_000
    puppet.inner_layer = InnerLayer(points=rng.normal(size=(3000, 3)),
                                    vertex_to_inner=rng.integers(0, 3000, n),
                                    outer_offsets=rng.normal(size=(n, 3)))
    puppet.rig.bones[0] = Bone(0, np.zeros(3), np.ones(3),
                               bound_points=np.arange(0, 3000, 2, dtype=np.int64))
    path = tmp_path / "big.xml"
    save_puppet(puppet, path)
    text = path.read_text(encoding="utf-8")
    assert "<!-- 1000 -->" in text and "<!-- 2000 -->" in text
    loaded = load_puppet(path)
    assert loaded.same_content(puppet)
    assert validate_file(path) == []


def test_puppet_without_mesh_loads_as_a_rig_without_hull(tmp_path: Path) -> None:
    puppet = rich_puppet(None)
    for element in [*puppet.rig.bones.values(), *puppet.rig.boxes.values()]:
        element.bound_points = np.zeros(0, dtype=np.int64)
    path = tmp_path / "rig.xml"
    save_puppet(puppet, path)
    assert b"<MESH" not in path.read_bytes()
    loaded = load_puppet(path)
    assert loaded.hull is None and loaded.inner_layer is None
    assert loaded.same_content(puppet)


def test_puppet_bytes_round_trip_without_a_file(mesh_file: Path) -> None:
    puppet = rich_puppet(mesh_file)
    data = puppet_to_bytes(puppet, mesh_file.parent)
    loaded = puppet_from_bytes(data, mesh_file.parent / "frog.xml")
    assert loaded.same_content(rich_puppet(mesh_file)) is False  # mesh_path now relative
    loaded.mesh_path = puppet.mesh_path
    assert loaded.same_content(puppet)
    assert puppet_to_bytes(loaded, mesh_file.parent) == data


def test_inner_layer_is_built_when_the_file_stores_none(tmp_path: Path,
                                                        mesh_file: Path) -> None:
    (tmp_path / "p.xml").write_text(
        '<PUPPETSTUDIO VERSION="1" NAME="p">\n'
        '  <MESH PATH="meshes/octa.obj" UNITNORMALIZE="0"/>\n'
        '  <INNERLAYER TARGETCOUNT="3" INSET="0.5"/>\n'
        '</PUPPETSTUDIO>\n', encoding="utf-8")
    seen: list[float] = []
    loaded = load_puppet(tmp_path / "p.xml", progress=lambda f, _text: seen.append(f))
    assert loaded.inner_layer is not None
    assert len(loaded.inner_layer.vertex_to_inner) == len(loaded.hull.vertices)
    assert loaded.inner_layer.parameters == InnerLayerParameters(3, 0.5)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)


def test_a_flat_mesh_without_stored_layer_names_the_mesh(tmp_path: Path) -> None:
    (tmp_path / "flat.obj").write_text(FLAT_OBJ, encoding="utf-8")
    (tmp_path / "p.xml").write_text(
        '<PUPPETSTUDIO VERSION="1" NAME="p"><MESH PATH="flat.obj"/></PUPPETSTUDIO>',
        encoding="utf-8")
    with pytest.raises(PuppetFileError) as caught:
        load_puppet(tmp_path / "p.xml")
    # the file the user opened, the MESH line, then the mesh and its trouble
    assert (caught.value.path, caught.value.line) == (str(tmp_path / "p.xml"), 1)
    assert "its mesh flat.obj has no volume" in caught.value.message


@pytest.mark.parametrize("target", ["/etc/hostname", "/dev/zero", "."])
def test_a_mesh_path_naming_no_mesh_names_the_puppet_and_its_line(
        tmp_path: Path, target: str) -> None:
    path = tmp_path / "p.xml"
    path.write_text(f'<PUPPETSTUDIO VERSION="1" NAME="p">\n  <MESH PATH="{target}"/>\n'
                    '</PUPPETSTUDIO>', encoding="utf-8")
    problems = validate_file(path)
    assert [(p.path, p.line) for p in problems] == [(str(path), 2)]
    assert f"its mesh {tmp_path / target if not target.startswith('/') else target}" in \
        problems[0].message and "(MESH PATH) cannot be used" in problems[0].message


def test_a_missing_mesh_is_named_with_the_line_of_mesh(tmp_path: Path) -> None:
    (tmp_path / "p.xml").write_text(
        '<PUPPETSTUDIO VERSION="1" NAME="p">\n  <MESH PATH="gone.obj"/>\n</PUPPETSTUDIO>',
        encoding="utf-8")
    with pytest.raises(PuppetFileError) as caught:
        load_puppet(tmp_path / "p.xml")
    assert caught.value.line == 2 and "gone.obj" in caught.value.message
    assert "does not exist" in caught.value.message


def test_stored_inner_layer_of_a_changed_mesh_is_refused(tmp_path: Path,
                                                         mesh_file: Path) -> None:
    path = tmp_path / "frog.xml"
    save_puppet(rich_puppet(mesh_file), path)
    mesh_file.write_text(OCTAHEDRON_OBJ + "v 0 0 2\nf 1 3 7\n", encoding="utf-8")
    with pytest.raises(PuppetFileError) as caught:
        load_puppet(path)
    assert "mesh changed" in caught.value.message and "INNERLAYER" in caught.value.message
    assert caught.value.line == path.read_text().splitlines().index(
        next(l for l in path.read_text().splitlines() if "<INNERLAYER" in l)) + 1


def test_a_hull_with_no_mesh_file_gets_one_written_beside_the_puppet(tmp_path: Path,
                                                                      mesh_file: Path) -> None:
    puppet = rich_puppet(mesh_file)
    puppet.mesh_path = ""
    save_puppet(puppet, tmp_path / "frog.xml")
    assert puppet.mesh_path == "frog.obj" and (tmp_path / "frog.obj").is_file()
    assert load_puppet(tmp_path / "frog.xml").hull == puppet.hull


def test_saving_a_puppet_that_would_not_open_keeps_the_old_file(tmp_path: Path,
                                                                mesh_file: Path) -> None:
    puppet = rich_puppet(mesh_file)
    path = tmp_path / "frog.xml"
    save_puppet(puppet, path)
    before = path.read_bytes()
    puppet.rig.links[2].child = 99
    with pytest.raises(PuppetFileError) as caught:
        save_puppet(puppet, path)
    assert "not saved" in caught.value.message and "99" in caught.value.message
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frog.xml", "meshes"]


def test_save_reports_the_path_to_listeners(tmp_path: Path) -> None:
    puppet = Puppet(name="x")
    saved: list[str] = []
    puppet.events.saved.connect(saved.append)
    save_puppet(puppet, tmp_path / "x.xml")
    assert saved == [str(tmp_path / "x.xml")] and puppet.path == tmp_path / "x.xml"


def test_a_file_from_a_newer_studio_is_refused_by_version(tmp_path: Path) -> None:
    (tmp_path / "p.xml").write_text('<PUPPETSTUDIO VERSION="2" NAME="p"/>', encoding="utf-8")
    with pytest.raises(PuppetFileError, match="newer Puppet Studio"):
        load_puppet(tmp_path / "p.xml")


# ------------------------------------------------------------------ the bare thesis layout

# Fig. 8.11 of the thesis as printed (../shared/seed, "Abbildung 8.11"): the LINK carries only
# its ID and LINKMATRIXID, "..." stands in element content, and the tail node is spelled
# TAINODE. The second bone continues the chain the figure cuts off: it hangs from link 1
# (its RELATEDLINK), which is all a thesis file says about the link's ends.
THESIS_FIGURE = """\
<PUPPET>
  <SKELETONBONES>
    <SKELETONBONE ID="0" CUTMARK="0" RELATEDLINK="-1">
      <TAINODE X="-1.02899" Y="-0.0086162" Z="1.5" />
      <ENDNODE X="-0.259763" Y="0.200261" Z="1.5" />
      <ELLIPSOID A1="1" A2="1" A3="1"> ... </ELLIPSOID>
      <MAGNET> ... </MAGNET>
    </SKELETONBONE>
    <SKELETONBONE ID="1" NAME="Unterkiefer (Kröte)" CUTMARK="1" RELATEDLINK="1">
      <TAILNODE X="-0.259763" Y="0.200261" Z="1.5"/> <ENDNODE X="0.5" Y="-0.25" Z="1.5"/>
      <ELLIPSOID A1="0.5" A2="0.5" A3="0.75"/>
    </SKELETONBONE>
  </SKELETONBONES>
  <CONNECTIONS>
    <CONNECTION ID="1" EXTERNCONTROL="0" CONNMATRIXID="0">
      <LINK ID="1" LINKMATRIXID="-1"> ... </LINK>
    </CONNECTION>
  </CONNECTIONS>
  <FINGEROBJECTS>
    <FINGER01 RELATEDLINK="0" RELATEDCONN="0" ACTIVE="0" />
  </FINGEROBJECTS>
  <HANDOBJECT>
    <ROTATEPOINT X="0" Y="-3" Z="0" />
    <F01 X="0.25" Y="0.5" Z="0" />
  </HANDOBJECT>
</PUPPET>
"""


def check_thesis_puppet(puppet: Puppet) -> None:
    bones = puppet.rig.bones
    assert list(bones[0].tail) == [-1.02899, -0.0086162, 1.5]  # read from the TAINODE
    assert bones[0].magnet == Magnet() and bones[1].influence.radii.tolist() == [0.5, 0.5, 0.75]
    assert bones[1].cutmark and bones[1].related_link == 1
    assert bones[1].name == "Unterkiefer (Kröte)"
    link = puppet.rig.links[1]
    # inferred: the child names the link as its RELATEDLINK; the parent is the chain's start
    assert (link.parent, link.child) == (0, 1)
    assert link.pivot.tolist() == [-0.259763, 0.200261, 1.5]  # no PIVOT: the parent's end
    assert puppet.rig.connections[1].links == [1] and puppet.rig.connections[1].root == 0
    assert (puppet.fingers[0].related_link, puppet.fingers[0].active) == (0, False)
    assert puppet.hand.rotation_point.tolist() == [0.0, -3.0, 0.0]
    assert puppet.hand.fingertips[0].tolist() == [0.25, 0.5, 0.0]
    assert puppet.hull is None and puppet.skin == SkinParameters()  # defaults for the rest


def test_the_thesis_figure_layout_loads(tmp_path: Path) -> None:
    path = tmp_path / "thesis.xml"
    path.write_text(THESIS_FIGURE, encoding="utf-8")
    puppet = load_puppet(path)
    check_thesis_puppet(puppet)
    assert puppet.name == "thesis"
    # saved again, it is a file of ours that loads to the same puppet
    save_puppet(puppet, tmp_path / "ours.xml")
    assert load_puppet(tmp_path / "ours.xml").same_content(puppet)


def test_the_thesis_layout_without_a_single_root_loads(tmp_path: Path) -> None:
    body = "".join(THESIS_FIGURE.splitlines(keepends=True)[1:-1])
    path = tmp_path / "sections.xml"
    path.write_text('<?xml version="1.0" encoding="ISO-8859-1"?>\n' + body, encoding="latin-1")
    check_thesis_puppet(load_puppet(path))


def test_errors_in_a_rootless_thesis_file_give_the_file_line(tmp_path: Path) -> None:
    body = "".join(THESIS_FIGURE.splitlines(keepends=True)[1:-1])
    body = body.replace('CUTMARK="1" RELATEDLINK="1"', 'CUTMARK="1" RELATEDLINK="7"')
    path = tmp_path / "sections.xml"
    path.write_text(body, encoding="utf-8")
    with pytest.raises(PuppetFileError) as caught:
        load_puppet(path)
    lines = body.splitlines()
    assert caught.value.line == lines.index(next(l for l in lines if 'RELATEDLINK="7"' in l)) + 1
    assert "element 1 names related link 7, which does not exist" in caught.value.message
    # and the link it no longer names says what cannot be inferred, on its own line
    messages = {p.line: p.message for p in validate_file(path)}
    link_line = lines.index(next(l for l in lines if '<LINK ID="1"' in l)) + 1
    assert "LINK 1 has no CHILD, and no SKELETONBONE or BOX names it" in messages[link_line]
    assert len(messages) == 2  # nothing that merely follows from the missing child


@pytest.mark.parametrize(("old", "new", "words"), [
    ('CUTMARK="0" RELATEDLINK="-1"', 'CUTMARK="0" RELATEDLINK="1"',
     "LINK 1 has no CHILD, and elements 0, 1 all name it as their RELATEDLINK"),
    # a second chain start whose end node also meets bone 1's tail: either could be its parent
    ('<SKELETONBONES>', '<SKELETONBONES><SKELETONBONE ID="9"><TAILNODE X="5" Y="5" Z="5"/>'
     '<ENDNODE X="-0.259763" Y="0.200261" Z="1.5"/></SKELETONBONE>',
     "LINK 1 has no PARENT, and it cannot be inferred: it is the first link of CONNECTION 1, "
     "which has no ROOT, and more than one element could be its parent"),
    ('<FINGEROBJECTS>', '<LINKS><LINK ID="2"/></LINKS><FINGEROBJECTS>',
     "LINK 2 has no CHILD, and no SKELETONBONE or BOX names it"),
])
def test_a_thesis_link_whose_ends_cannot_be_inferred_says_why(
        tmp_path: Path, old: str, new: str, words: str) -> None:
    path = tmp_path / "thesis.xml"
    path.write_text(THESIS_FIGURE.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(PuppetFileError, match=words):
        load_puppet(path)


def test_a_thesis_chain_takes_each_parent_from_the_link_before(tmp_path: Path) -> None:
    third = ('<SKELETONBONE ID="2" RELATEDLINK="2"><TAILNODE X="0.5" Y="-0.25" Z="1.5"/>'
             '<ENDNODE X="1" Y="-0.5" Z="1.5"/></SKELETONBONE></SKELETONBONES>')
    text = THESIS_FIGURE.replace("</SKELETONBONES>", third).replace(
        '<LINK ID="1" LINKMATRIXID="-1"> ... </LINK>',
        '<LINK ID="1" LINKMATRIXID="-1"> ... </LINK><LINK ID="2"/>')
    path = tmp_path / "chain.xml"
    path.write_text(text, encoding="utf-8")
    rig = load_puppet(path).rig
    assert [(rig.links[i].parent, rig.links[i].child) for i in (1, 2)] == [(0, 1), (1, 2)]
    assert rig.links[2].pivot.tolist() == [0.5, -0.25, 1.5]  # the parent bone's end node


def test_a_root_with_no_puppet_sections_is_not_a_puppet(tmp_path: Path) -> None:
    path = tmp_path / "shopping.xml"
    path.write_text("<LIST><ITEM>milk</ITEM></LIST>", encoding="utf-8")
    with pytest.raises(PuppetFileError, match="is not a puppet file"):
        load_puppet(path)


def test_validate_file_lists_every_problem_and_nothing_for_a_good_file(
        tmp_path: Path, mesh_file: Path) -> None:
    path = tmp_path / "frog.xml"
    save_puppet(rich_puppet(mesh_file), path)
    assert validate_file(path) == []
    text = path.read_text(encoding="utf-8")
    text = text.replace('PARENT="1" CHILD="2"', 'PARENT="1" CHILD="42"')
    text = text.replace('<FINGER02 RELATEDLINK="3"', '<FINGER02 RELATEDLINK="33"')
    path.write_text(text, encoding="utf-8")
    problems = validate_file(path)
    messages = [p.message for p in problems]
    assert any("child element 42" in m for m in messages), messages
    assert any("FINGER02 drives link 33" in m for m in messages), messages
    assert all(p.line for p in problems) and [p.line for p in problems] == \
        sorted(p.line for p in problems)


def test_skin_layers_are_optional_and_missing_layer_values_keep_their_defaults(
        tmp_path: Path, mesh_file: Path) -> None:
    puppet = rich_puppet(mesh_file)
    puppet.skin.extra_layers = ()
    path = tmp_path / "plain.xml"
    save_puppet(puppet, path)
    text = path.read_text(encoding="utf-8")
    assert "<LAYER" not in text and "/>" in text[text.index("<SKINSIMULATION"):]
    assert load_puppet(path).skin.extra_layers == ()  # a file from before layers
    path.write_text(text.replace('USEFFD="0"/>', 'USEFFD="0">'
                                 '<LAYER MASS="2.5"/><LAYER NAME="muscle"/></SKINSIMULATION>'),
                    encoding="utf-8")
    layers = load_puppet(path).skin.extra_layers
    assert layers == (SkinLayer(mass=2.5), SkinLayer(name="muscle"))


def test_link_axes_and_keep_direction_round_trip_and_defaults_are_not_written(
        tmp_path: Path, mesh_file: Path) -> None:
    path = tmp_path / "frog.xml"
    save_puppet(rich_puppet(mesh_file), path)
    links = load_puppet(path).rig.links
    assert np.array_equal(links[1].axis_orientation, [0.8, -0.36, 0.48, 0.0])
    assert links[1].keep_direction and not links[2].keep_direction
    assert np.array_equal(links[2].axis_orientation, [1.0, 0.0, 0.0, 0.0])
    root = etree.parse(str(path)).getroot()
    plain = root.find(".//LINK[@ID='2']")
    assert plain.find("AXISORIENTATION") is None and plain.get("KEEPDIRECTION") is None


def test_an_axis_orientation_of_any_length_is_read_as_the_rotation_it_means(
        tmp_path: Path, mesh_file: Path) -> None:
    path = tmp_path / "frog.xml"
    save_puppet(rich_puppet(mesh_file), path)
    text = path.read_text(encoding="utf-8").replace(
        '<AXISORIENTATION W="0.8" X="-0.36" Y="0.48" Z="0.0"/>',
        '<AXISORIENTATION W="1.6" X="-0.72" Y="0.96" Z="0"/>')
    path.write_text(text, encoding="utf-8")
    assert np.allclose(load_puppet(path).rig.links[1].axis_orientation, [0.8, -0.36, 0.48, 0])
