"""The mouth-puppet assistant (issue 12): two mouth corners picked in the front view give a
rig that performs — on a mesh the project does not ship (Suzanne) and on the bare frog mesh,
which must open its mouth about as far as the hand-made bundled frog."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import trimesh
from conftest import PUPPETS

from app.cli import main
from app.control.hand_in_puppet import LATERAL_AXIS
from app.control.performance import ClockedSimulatedGlove, Performance, perform
from app.model.edits import EditHistory
from app.model.io.documents import puppet_from_mesh
from app.model.io.puppet_xml import load_puppet, save_puppet
from app.model.puppet import Puppet
from app.solver.binding import smooth_vertex_weights
from app.solver.mouth_assistant import KNUCKLE_AXIS, MouthAssistantError, propose_mouth

SUZANNE_CORNERS = ((-2.74, 0.435), (-2.25, 0.435))  # front-view x, y of the mouth corners
FROG_CORNERS = ((0.52, 0.95), (-0.52, 0.95))


def front_pick(puppet: Puppet, x: float, y: float, view: float = 1.0) -> np.ndarray:
    """What a click in the front view gives (``view`` -1: the back view, x and y as the
    front view's): the nearest hull point along the view ray."""
    mesh = trimesh.Trimesh(puppet.hull.vertices, puppet.hull.faces, process=False)
    hits, _, _ = mesh.ray.intersects_location([[x, y, 100.0 * view]], [[0.0, 0.0, -view]])
    assert len(hits), f"the view ray at ({x}, {y}) misses the hull"
    return hits[np.argmax(hits[:, 2] * view)]


def rig_with_assistant(puppet: Puppet, corners, view: float = 1.0) -> EditHistory:
    left, right = (front_pick(puppet, *c, view=view) for c in corners)
    history = EditHistory(puppet)
    history.push(propose_mouth(puppet, left, right).edit(puppet))
    return history


def perform_json(path, script: str, capsys) -> dict:
    assert main(["perform", str(path), "--script", script, "--seconds", "4", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_the_assistant_hinges_about_the_hands_knuckle_line():
    assert np.allclose(KNUCKLE_AXIS, LATERAL_AXIS)


@pytest.fixture
def bare_frog() -> Puppet:
    """The bundled frog's mesh opened as a new puppet: hull and inner layer, no rig."""
    return puppet_from_mesh(PUPPETS / "frog.obj")


def test_one_undo_step_adds_two_glove_driven_jaws_that_split_at_the_mouth(bare_frog):
    puppet = bare_frog
    before = (dict(puppet.rig.bones), puppet.hand, list(puppet.fingers))
    left, right = (front_pick(puppet, *c) for c in FROG_CORNERS)
    proposal = propose_mouth(puppet, left, right)
    assert not puppet.rig.bones  # proposing changes nothing
    history = EditHistory(puppet)
    history.push(proposal.edit(puppet))
    rig = puppet.rig
    assert len(rig.bones) == 6 and len(rig.links) == 4 and len(rig.connections) == 2
    assert all(c.extern_control for c in rig.connections.values())
    assert not rig.validate()
    # the bound points: disjoint, upper ones above the mouth, lower ones below it
    upper = np.concatenate([rig.bones[e].bound_points
                            for e in rig.connection_elements(proposal.upper_connection.id)])
    lower = np.concatenate([rig.bones[e].bound_points
                            for e in rig.connection_elements(proposal.lower_connection.id)])
    assert len(np.intersect1d(upper, lower)) == 0
    heights = puppet.inner_layer.points[:, 1]
    assert heights[upper].min() > 0.9 and heights[lower].max() < 1.0
    assert len(upper) > 100 and len(lower) > 50
    # pressing Cut again binds the same points: the regions alone say where the jaws are
    from app.solver.cut import cut_bones

    kept = {b.id: b.bound_points.copy() for b in rig.bones.values()}
    cut_bones(rig, puppet.inner_layer.points)
    for bone in rig.bones.values():
        assert np.array_equal(bone.bound_points, kept[bone.id]), bone.name
    # four fingers on the upper lip, the thumb on the lower, fingertips on their lips
    upper_id, lower_id = proposal.upper_connection.id, proposal.lower_connection.id
    assert [f.related_conn for f in puppet.fingers] == [lower_id] + [upper_id] * 4
    assert all(f.active for f in puppet.fingers)
    tips = puppet.hand.fingertips
    assert tips[0, 1] < 0.95 < tips[1:, 1].min()
    assert np.all(tips[1:-1, 0] > tips[2:, 0])  # index..pinky from the puppet's left
    # magnets: the upper jaw opens up (negative about +X), the lower down
    wide = math.radians(20.0)
    assert all(rig.bones[e].magnet.lower < -wide for e in rig.connection_elements(upper_id))
    assert all(rig.bones[e].magnet.upper > wide for e in rig.connection_elements(lower_id))
    # one undo step takes it all back, redo brings it again
    assert history.undo()
    assert not puppet.rig.bones and not puppet.rig.connections
    assert puppet.hand == before[1] and puppet.fingers == before[2]
    assert history.redo() and len(puppet.rig.bones) == 6


def test_picks_that_are_no_mouth_say_so(bare_frog):
    p = front_pick(bare_frog, 0.0, 0.95)
    with pytest.raises(MouthAssistantError, match="same point"):
        propose_mouth(bare_frog, p, p)
    top = front_pick(bare_frog, 0.0, 1.2)
    with pytest.raises(MouthAssistantError):
        propose_mouth(bare_frog, top + [0.3, 0.3, 0], top + [-0.3, 0.3, 0])


def test_jaws_kept_apart_take_no_weight_from_each_other():
    # a strip of two triangles' rows: vertices 0-2 belong to element 1, 3-5 to element 2
    verts = np.array([[x, y, 0.0] for y in (0.0, 0.1) for x in (0.0, 0.1, 0.2)])
    faces = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]])
    bound = {1: np.array([0]), 2: np.array([1])}
    v2i = np.array([0, 0, 0, 1, 1, 1])
    blended = smooth_vertex_weights(bound, verts, faces, v2i, falloff=1.0).dense()
    apart = smooth_vertex_weights(bound, verts, faces, v2i, falloff=1.0,
                                  apart=[([1], [2])]).dense()
    assert blended[0, 1] > 0.3  # without: half of the other jaw's motion at the seam
    assert np.allclose(apart[:3, 1], 0.0) and np.allclose(apart[3:, 0], 0.0)
    assert np.allclose(apart.sum(axis=1), 1.0)


@pytest.mark.shared
def test_suzanne_rigged_by_the_assistant_talks(shared_meshes, tmp_path, capsys):
    puppet = puppet_from_mesh(shared_meshes / "suzanne.obj")
    rig_with_assistant(puppet, SUZANNE_CORNERS)
    saved = tmp_path / "suzanne.xml"
    save_puppet(puppet, saved)
    assert load_puppet(saved).same_content(puppet)
    talk = perform_json(saved, "talk", capsys)
    assert talk["mouth_open_max_deg"] >= 25.0
    assert talk["mouth_open_corr"] >= 0.9
    # open-close starts with the hand shut, as the mouth is modelled: the whole hand opens it
    open_close = perform_json(saved, "open-close", capsys)
    assert open_close["mouth_open_max_deg"] >= 25.0
    assert open_close["mouth_open_corr"] >= 0.9
    # no lower-lip triangle through an upper-lip one (the exact test), under either script
    assert talk["lip_crossings"] == 0 and open_close["lip_crossings"] == 0


def test_the_frog_rigged_by_the_assistant_opens_like_the_bundled_frog(bare_frog):
    puppet = bare_frog
    rig_with_assistant(puppet, FROG_CORNERS)
    bundled = load_puppet(PUPPETS / "frog.xml")
    widest = []
    for p in (puppet, bundled):
        report = perform(p, ClockedSimulatedGlove("talk"), 4.0, performance=Performance(p))
        assert report.mouth_open_corr >= 0.9
        widest.append(report.mouth_open_max_deg)
    assert abs(widest[0] - widest[1]) <= 0.1 * widest[1], widest


def test_a_new_puppets_inner_layer_density_scales_with_its_hull():
    from app.model.puppet import default_inner_parameters

    assert default_inner_parameters(60_000).target_count > 400
    assert default_inner_parameters(500).target_count < 500
    counts = [default_inner_parameters(n).target_count for n in (100, 1_000, 10_000, 100_000)]
    assert counts == sorted(counts) and len(set(counts)) == 4


@pytest.mark.shared
def test_suzanne_opened_as_a_new_puppet_gets_fewer_inner_points_than_vertices(shared_meshes):
    puppet = puppet_from_mesh(shared_meshes / "suzanne.obj")
    assert len(puppet.inner_layer.points) < len(puppet.hull.vertices) // 2
    assert puppet.inner_layer.parameters.target_count < 400
