"""Rigging by hand in the editing views, through real mouse events on shown views (THESIS §8,
issue 12): bones at the mesh's depth, nodes dragged afterwards in any view (a joint moves
whole), branches chosen node by node, boxes moved, resized, turned and linked, the hand's
rotation point and fingertips placed by dragging, the handles of Kinematic Animation dragged
in that mode, and F in every mode. Each gesture is one undo step."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PUPPETS
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from scene_support import ALT, LEFT, NONE, SHIFT, close_session, drag, needs_gl, px, show_view

from app.model.geometry import quat_to_matrix
from app.model.io.documents import puppet_from_mesh
from app.widgets.scene import picking
from app.widgets.scene.editor_viewport import scene_hub
from app.widgets.session import EditMode, StudioSession

pytestmark = pytest.mark.gl

@pytest.fixture(autouse=True)
def _gl(qapp) -> None:
    needs_gl()


@pytest.fixture
def session():
    """The frog's mesh with an empty rig (as a new user opens a mesh)."""
    session = StudioSession()
    session.set_puppet(puppet_from_mesh(PUPPETS / "frog.obj"))
    yield session
    close_session(session)


@pytest.fixture
def front(qtbot, session):
    return show_view(qtbot, session, "front")


@pytest.fixture
def side(qtbot, session):
    return show_view(qtbot, session, "side")


def span_at(session, x: float, y: float) -> tuple[float, float]:
    """(front z, back z) of the hull under a front-view pixel at world (x, y)."""
    hull = session.puppet.hull
    ray = picking.Ray(np.array([x, y, 10.0]), np.array([0.0, 0.0, -1.0]))
    entry, leave = picking.hull_span(ray, hull.vertices, hull.faces)
    return 10.0 - entry, 10.0 - leave


def draw_bone(view, session, a, b, during=None) -> int:
    before = set(session.puppet.rig.bones)
    view.start_new_bone()
    drag(view, px(view, a), px(view, b), during=during)
    (new,) = set(session.puppet.rig.bones) - before
    return new


def test_a_bone_goes_in_at_the_meshs_depth_and_shows_it(front, session):
    rig, stack = session.puppet.rig, session.undo_stack
    hub = scene_hub(session)
    messages = []
    hub.status_message.connect(messages.append)
    seen = {}

    def look() -> None:  # while the end is still being dragged
        seen["probes"] = list(hub.preview_depth)

    bone = rig.bones[draw_bone(front, session, [0.1, 0.6, 0.6], [0.35, 0.8, 0.6], look)]
    assert stack.count() == 1
    for node in (bone.tail, bone.end):
        near, far = span_at(session, node[0], node[1])
        assert far < node[2] < near
        assert node[2] == pytest.approx(0.5 * (near + far), abs=0.01)
    # depth feedback: both nodes' entry and exit along the view ray, and the numbers
    probes = seen["probes"]
    assert len(probes) == 2 and all(p.entry is not None for p in probes)
    assert probes[0].entry[2] > probes[0].point[2] > probes[0].exit[2]
    assert any("deep of" in m for m in messages), messages
    assert not hub.preview_depth  # gone with the gesture


def test_depth_mode_inner_puts_the_node_on_the_inner_layer(front, session):
    QTest.keyClick(front, Qt.Key.Key_D)
    assert scene_hub(session).tools.depth_mode == "inner"
    bone = session.puppet.rig.bones[draw_bone(front, session, [0.0, 0.5, 0.5],
                                              [0.0, 0.9, 0.5])]
    pts = session.puppet.inner_layer.points
    # the tail lies at the depth of inner points under the cursor
    near = pts[np.hypot(pts[:, 0] - bone.tail[0], pts[:, 1] - bone.tail[1]) < 0.06]
    assert len(near)
    assert near[:, 2].min() - 1e-6 <= bone.tail[2] <= near[:, 2].max() + 1e-6
    QTest.keyClick(front, Qt.Key.Key_D)
    assert scene_hub(session).tools.depth_mode == "middle"


def test_nodes_drag_in_the_front_and_side_views_and_a_joint_moves_whole(front, side,
                                                                         session):
    rig, stack = session.puppet.rig, session.undo_stack
    a = draw_bone(front, session, [-0.3, 0.7, 0.5], [0.0, 0.7, 0.5])
    b = draw_bone(front, session, rig.bones[a].end, [0.3, 0.8, 0.5])  # snapped on a's end
    assert np.array_equal(rig.bones[b].tail, rig.bones[a].end)
    joint = np.array(rig.bones[a].end)
    steps = stack.count()
    grips = scene_hub(session).layout().node_grips
    drag(front, px(front, grips[(b, 0)]), px(front, grips[(b, 0)] + [0.0, 0.15, 0.0]))
    assert stack.count() == steps + 1
    # the whole joint went up: both bones' nodes, still one point
    assert rig.bones[a].end[1] == pytest.approx(joint[1] + 0.15, abs=0.01)
    assert np.allclose(rig.bones[a].end, rig.bones[b].tail)
    assert rig.bones[a].end[2] == pytest.approx(joint[2])  # the front view keeps depth
    # the side view moves the free end in depth
    end_before = np.array(rig.bones[b].end)
    side.frame_all()
    drag(side, px(side, rig.bones[b].end), px(side, end_before + [0.0, 0.0, -0.2]))
    assert stack.count() == steps + 2
    assert rig.bones[b].end[2] == pytest.approx(end_before[2] - 0.2, abs=0.01)
    assert rig.bones[b].end[0] == pytest.approx(end_before[0])
    # Alt takes one node out of its joint
    grips = scene_hub(session).layout().node_grips
    drag(front, px(front, grips[(a, 1)]), px(front, grips[(a, 1)] + [0.0, -0.1, 0.0]),
         modifier=ALT)
    assert not np.allclose(rig.bones[a].end, rig.bones[b].tail)
    for _ in range(3):
        stack.undo()
    assert np.allclose(rig.bones[a].end, joint) and np.allclose(rig.bones[b].tail, joint)
    assert np.allclose(rig.bones[b].end, end_before)  # the joint drag left b's end alone


def test_children_on_one_node_make_a_three_way_branch_and_linking_moves_nothing(front,
                                                                                session):
    rig, stack = session.puppet.rig, session.undo_stack
    parent = draw_bone(front, session, [0.0, 0.4, 0.5], [0.0, 0.75, 0.5])
    left = draw_bone(front, session, rig.bones[parent].end, [-0.3, 0.95, 0.5])
    right = draw_bone(front, session, rig.bones[parent].end, [0.3, 0.95, 0.5])
    nodes = {b: (np.array(rig.bones[b].tail), np.array(rig.bones[b].end))
             for b in (parent, left, right)}
    steps = stack.count()
    for child in (left, right):
        grips = scene_hub(session).layout().node_grips
        QTest.mouseClick(front, LEFT, SHIFT, px(front, grips[(parent, 1)]))
        QTest.mouseClick(front, LEFT, SHIFT, px(front, grips[(child, 0)]))
    assert stack.count() == steps + 2
    assert len(rig.connections) == 1
    (conn,) = rig.connections.values()
    assert conn.root == parent and len(conn.links) == 2
    assert {(rig.links[i].parent, rig.links[i].child) for i in conn.links} == {
        (parent, left), (parent, right)}
    assert all(np.allclose(rig.links[i].pivot, nodes[parent][1]) for i in conn.links)
    assert rig.validate() == []
    for b, (tail, end) in nodes.items():  # nothing jumped
        assert np.array_equal(rig.bones[b].tail, tail) and np.array_equal(rig.bones[b].end, end)
    stack.undo()
    stack.undo()
    assert not rig.links and not rig.connections


def test_linking_apart_nodes_leaves_both_bones_where_they_are(front, session):
    rig = session.puppet.rig
    a = draw_bone(front, session, [-0.35, 0.6, 0.5], [-0.1, 0.6, 0.5])
    b = draw_bone(front, session, [0.1, 0.6, 0.5], [0.35, 0.6, 0.5])
    tail_b = np.array(rig.bones[b].tail)
    QTest.mouseClick(front, LEFT, SHIFT, px(front, rig.bones[a].end))
    QTest.mouseClick(front, LEFT, SHIFT, px(front, rig.bones[b].tail))
    (link,) = rig.links.values()
    assert (link.parent, link.child) == (a, b)
    assert np.array_equal(rig.bones[b].tail, tail_b)  # no jump onto the first bone


def test_boxes_are_drawn_moved_resized_turned_and_linked(front, session):
    rig, stack = session.puppet.rig, session.undo_stack
    hub = scene_hub(session)
    front.start_new_box()
    drag(front, px(front, [-0.4, 0.3, 0.5]), px(front, [-0.05, 0.6, 0.5]))
    (box_id,) = rig.boxes
    box = rig.boxes[box_id]
    assert session.selected_element == box_id and stack.count() == 1
    centre = np.array(box.center)
    # move: drag the box's body
    drag(front, px(front, centre + [0.05, -0.05, 0.0]), px(front, centre + [0.15, 0.0, 0.0]))
    assert stack.count() == 2
    assert np.allclose(box.center, centre + [0.1, 0.05, 0.0], atol=0.01)
    # resize: the +x face handle moves out, the -x face stays
    face = next(h for h in hub.layout().handles_of("box_face") if h.key == (box_id, 1))
    low_x = box.center[0] - box.half_extents[0]
    drag(front, px(front, face.position), px(front, face.position + [0.1, 0.0, 0.0]))
    assert stack.count() == 3
    assert box.center[0] - box.half_extents[0] == pytest.approx(low_x, abs=1e-6)
    assert box.center[0] + box.half_extents[0] == pytest.approx(face.position[0] + 0.1,
                                                                abs=0.01)
    # turn about z (the front view's axis) by a quarter turn
    turn = next(h for h in hub.layout().handles_of("box_turn") if h.key == (box_id, 2))
    c = turn.data["center"]
    r = turn.position - c
    target = c + np.array([-r[1], r[0], r[2]])  # the handle turned 90° about +z
    drag(front, px(front, turn.position), px(front, target), steps=12)
    assert stack.count() == 4
    rot = quat_to_matrix(box.orientation)
    assert rot[:, 0] @ np.array([0.0, 1.0, 0.0]) == pytest.approx(1.0, abs=0.05)
    # a second box, linked to the first by Shift+clicking both
    front.start_new_box()
    drag(front, px(front, [0.05, 0.9, 0.5]), px(front, [0.3, 1.1, 0.5]))
    second = session.selected_element
    assert second != box_id
    QTest.mouseClick(front, LEFT, SHIFT, px(front, box.center))
    QTest.mouseClick(front, LEFT, SHIFT, px(front, rig.boxes[second].center))
    assert stack.count() == 6
    (link,) = rig.links.values()
    assert (link.parent, link.child) == (box_id, second)
    assert rig.boxes[second].related_link == link.id and rig.validate() == []
    for _ in range(6):
        stack.undo()
    assert not rig.boxes and not rig.links and not rig.connections
    for _ in range(6):
        stack.redo()
    assert len(rig.boxes) == 2 and len(rig.links) == 1
    assert rig.boxes[box_id].orientation == pytest.approx(box.orientation)


def test_the_rotation_point_and_five_fingertips_are_placed_by_dragging(front, side,
                                                                      session):
    hand, stack = session.puppet.hand, session.undo_stack
    hub = scene_hub(session)
    hand.fingertips = np.zeros((5, 3))  # a mesh opened fresh: nothing placed yet
    hand.rotation_point = np.zeros(3)
    hub.notify({"rig"})
    grips = {h.key[0]: h.position for h in hub.layout().handles_of("fingertip")}
    assert len({tuple(np.round(p, 6)) for p in grips.values()}) == 5  # fanned out
    # (each at its own height, so the side view shows them apart)
    targets = [np.array([x, 0.7 + 0.05 * i, 0.0])
               for i, x in enumerate((-0.3, -0.15, 0.0, 0.15, 0.3))]
    for finger in range(5):
        grip = next(h.position for h in hub.layout().handles_of("fingertip")
                    if h.key == (finger,))
        drag(front, px(front, grip), px(front, targets[finger]))
        assert stack.count() == finger + 1
        tip = hand.fingertips[finger]
        assert tip[:2] == pytest.approx(targets[finger][:2], abs=0.01)
        near, far = span_at(session, tip[0], tip[1])
        assert far < tip[2] < near  # placed at the mesh's depth under the cursor
    # the side view moves a placed tip in depth only
    before = np.array(hand.fingertips[4])
    side.frame_all()
    drag(side, px(side, before), px(side, before + [0.0, 0.0, -0.05]))
    assert hand.fingertips[4][2] == pytest.approx(before[2] - 0.05, abs=0.01)
    assert hand.fingertips[4][:2] == pytest.approx(before[:2])
    # the rotation point, never placed (outside the mesh): grabbed in the hull's middle, it
    # goes in at the mesh's depth under the cursor
    hand.rotation_point = np.array([0.0, 2.0, -3.0])
    hub.notify({"rig"})
    (grip,) = hub.layout().handles_of("rotation_point")
    assert np.allclose(grip.position, session.puppet.hull.bounds.mean(axis=0))
    drag(front, px(front, grip.position), px(front, [0.1, 0.5, 0.0]))
    near, far = span_at(session, 0.1, 0.5)
    assert hand.rotation_point[:2] == pytest.approx([0.1, 0.5], abs=0.01)
    assert hand.rotation_point[2] == pytest.approx(0.5 * (near + far), abs=0.01)
    assert stack.count() == 7
    for _ in range(7):
        stack.undo()
    assert np.allclose(hand.fingertips, 0.0)


def _small_chain(front, session) -> tuple[int, int]:
    rig = session.puppet.rig
    a = draw_bone(front, session, [0.0, 0.5, 0.5], [0.0, 0.8, 0.5])
    b = draw_bone(front, session, rig.bones[a].end, [0.0, 1.1, 0.5])
    grips = scene_hub(session).layout().node_grips
    QTest.mouseClick(front, LEFT, SHIFT, px(front, grips[(a, 1)]))
    QTest.mouseClick(front, LEFT, SHIFT, px(front, grips[(b, 0)]))
    assert len(rig.links) == 1
    return a, b


def test_kinematic_mode_drags_its_handles_and_f_recentres(front, session):
    rig, stack = session.puppet.rig, session.undo_stack
    a, b = _small_chain(front, session)
    session.select_element(b)
    session.set_mode(EditMode.KINEMATIC)
    hub = scene_hub(session)
    # an across-the-bone handle that moves on screen (not along the view)
    handle = next(h for h in hub.layout().handles_of("influence")
                  if h.key[1] < 4 and abs(h.data["direction"][2]) < 0.5)
    axis = handle.data["axis"]
    radii = np.array(rig.bones[b].influence.radii)
    camera = front.camera.target.copy()
    steps = stack.count()
    drag(front, px(front, handle.position),
         px(front, handle.position + 0.08 * handle.data["direction"]))
    assert stack.count() == steps + 1  # the handle moved, the view did not pan
    assert rig.bones[b].influence.radii[axis] == pytest.approx(radii[axis] + 0.08, abs=0.01)
    assert np.allclose(front.camera.target, camera)
    # F frames the editing view in this mode too: pan away, press F, back where it was
    framed = front.pixel_of(np.array(rig.bones[a].tail))
    front.camera.pan(0.3, 0.2)
    assert front.pixel_of(np.array(rig.bones[a].tail)) != pytest.approx(framed, abs=5)
    QTest.keyClick(front, Qt.Key.Key_F)
    assert front.pixel_of(np.array(rig.bones[a].tail)) == pytest.approx(framed, abs=2)


def test_kinematic_mode_drags_an_interior_node_not_marked_endeffector(front, session):
    rig, stack = session.puppet.rig, session.undo_stack
    a, b = _small_chain(front, session)
    c = draw_bone(front, session, rig.bones[b].end, [0.25, 1.2, 0.5])
    grips = scene_hub(session).layout().node_grips
    QTest.mouseClick(front, LEFT, SHIFT, px(front, grips[(b, 1)]))
    QTest.mouseClick(front, LEFT, SHIFT, px(front, grips[(c, 0)]))
    assert not any(link.end_effector for link in rig.links.values())
    session.set_mode(EditMode.KINEMATIC)
    hub = scene_hub(session)
    node = hub.layout().nodes[b][1]  # the interior node between b and c
    grip = hub.layout().node_grips[(b, 1)]
    steps = stack.count()
    drag(front, px(front, grip), px(front, grip + [0.12, 0.0, 0.0]))
    assert stack.count() == steps + 1
    moved = hub.layout().nodes[b][1]
    assert moved[0] > node[0] + 0.03  # the chain followed the dragged interior node
    stack.undo()
    assert session.pose is None or np.allclose(hub.layout().nodes[b][1], node, atol=1e-6)


def test_a_click_on_a_node_only_selects(front, session):
    rig, stack = session.puppet.rig, session.undo_stack
    a = draw_bone(front, session, [0.0, 0.5, 0.5], [0.0, 0.8, 0.5])
    session.select_element(None)
    steps, tail = stack.count(), np.array(rig.bones[a].tail)
    QTest.mouseClick(front, LEFT, NONE, px(front, tail))
    assert session.selected_element == a and stack.count() == steps
    assert np.array_equal(rig.bones[a].tail, tail)
    assert math.isfinite(float(rig.bones[a].length))
