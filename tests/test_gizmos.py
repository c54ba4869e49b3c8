"""The editing gestures through real mouse events on a shown view (THESIS §8): each gesture is
one undo step, previews live, and undo puts everything back."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from scene_support import (
    LEFT,
    NONE,
    SHIFT,
    close_session,
    drag,
    frog_session,
    needs_gl,
    px,
    render,
    show_view,
)

from app.widgets.scene import picking
from app.widgets.scene.editor_viewport import scene_hub
from app.widgets.session import EditMode

pytestmark = pytest.mark.gl

@pytest.fixture(autouse=True)
def _gl(qapp) -> None:
    needs_gl()


@pytest.fixture
def session():
    session = frog_session()
    yield session
    close_session(session)


@pytest.fixture
def front(qtbot, session):
    return show_view(qtbot, session, "front")


def test_a_bone_drawn_in_the_front_view_is_one_undo_step(qtbot, session, front):
    rig, stack = session.puppet.rig, session.undo_stack
    bones_before, steps_before = set(rig.bones), stack.count()
    front.start_new_bone()
    drag(front, px(front, [0.0, 0.25, 0.0]), px(front, [0.25, 0.45, 0.0]))
    assert stack.count() == steps_before + 1
    (new_id,) = set(rig.bones) - bones_before
    bone = rig.bones[new_id]
    assert np.allclose(bone.tail[:2], [0.0, 0.25], atol=0.01)
    assert np.allclose(bone.end[:2], [0.25, 0.45], atol=0.01)
    # each node at the mesh's own depth under it: halfway between where the front view's
    # ray enters and leaves the hull there
    hull = session.puppet.hull
    for node in (bone.tail, bone.end):
        ray = picking.Ray(np.array([node[0], node[1], 10.0]), np.array([0.0, 0.0, -1.0]))
        entry, leave = picking.hull_span(ray, hull.vertices, hull.faces)
        assert node[2] == pytest.approx(10.0 - 0.5 * (entry + leave), abs=0.01)
        assert hull.bounds[0][2] < node[2] < hull.bounds[1][2]
    assert session.selected_element == new_id
    stack.undo()
    assert set(rig.bones) == bones_before
    stack.redo()
    assert new_id in rig.bones


def test_escape_cancels_a_bone_being_drawn(qtbot, session, front):
    rig, stack = session.puppet.rig, session.undo_stack
    count = len(rig.bones)
    front.start_new_bone()
    drag(front, px(front, [0.0, 0.25, 0.0]), px(front, [0.25, 0.45, 0.0]),
         during=lambda: qtbot.keyClick(front, Qt.Key.Key_Escape))
    assert len(rig.bones) == count and stack.count() == 0
    assert scene_hub(session).preview_bone is None


def test_shift_clicking_two_nodes_links_the_bones_in_one_step(qtbot, session, front):
    rig, stack = session.puppet.rig, session.undo_stack
    front.start_new_bone()
    drag(front, px(front, [0.3, 0.1, 0.0]), px(front, [0.3, 0.3, 0.0]))
    first = session.selected_element
    front.start_new_bone()
    # starting on the first bone's end node snaps the new tail onto it
    drag(front, px(front, rig.bones[first].end), px(front, [0.35, 0.5, 0.0]))
    second = session.selected_element
    assert np.allclose(rig.bones[second].tail, rig.bones[first].end)
    links, conns, steps = set(rig.links), set(rig.connections), stack.count()

    # the two nodes meet: each is grabbed at its grip, a little way along its own bone
    grips = scene_hub(session).layout().node_grips
    assert np.linalg.norm(grips[(first, 1)] - grips[(second, 0)]) > 0.03
    qtbot.mouseClick(front, LEFT, SHIFT, px(front, grips[(first, 1)]))
    assert stack.count() == steps  # the first click only remembers the node
    qtbot.mouseClick(front, LEFT, SHIFT, px(front, grips[(second, 0)]))
    assert stack.count() == steps + 1
    (link_id,) = set(rig.links) - links
    link = rig.links[link_id]
    assert (link.parent, link.child) == (first, second)
    assert np.allclose(link.pivot, rig.bones[first].end)
    (cid,) = set(rig.connections) - conns
    assert rig.connections[cid].links == [link_id] and rig.connections[cid].root == first
    assert session.active_connection == cid
    stack.undo()
    assert set(rig.links) == links and set(rig.connections) == conns


def test_dragging_an_influence_handle_grows_the_region_in_one_step(qtbot, session, front):
    session.select_element(1)  # upper lip middle, along -x
    bone = session.puppet.rig.bones[1]
    before = np.array(bone.influence.radii)
    handle = next(h for h in scene_hub(session).layout().handles_of("influence")
                  if h.key == (1, 3))  # +y across the bone: screen up in the front view
    start = px(front, handle.position)
    end = px(front, handle.position + 0.1 * handle.data["direction"])
    drag(front, start, end)
    after = np.array(bone.influence.radii)
    assert after[1] == pytest.approx(before[1] + 0.1, abs=0.01)
    assert np.allclose(after[[0, 2]], before[[0, 2]])
    assert session.undo_stack.count() == 1
    session.undo_stack.undo()
    assert np.array_equal(bone.influence.radii, before)


def test_dragging_a_range_fan_edge_changes_that_planes_range(qtbot, session, front):
    link = session.puppet.rig.links[1]
    before = dict(link.ranges)
    handle = next(h for h in scene_hub(session).layout().handles_of("range")
                  if h.key == (1, "YZ", 1))
    pivot = handle.data["pivot"]
    target = pivot + (handle.position - pivot) * 0.5 + [0.0, 0.06, 0.0]
    drag(front, px(front, handle.position), px(front, target))
    assert link.ranges["YZ"] != before["YZ"]
    assert link.ranges["YZ"][0] == before["YZ"][0]  # only the dragged edge moved
    assert link.ranges["XZ"] == before["XZ"]
    assert session.undo_stack.count() == 1
    session.undo_stack.undo()
    assert link.ranges == before


def test_magnets_and_the_rotation_point_drag_as_one_step_each(qtbot, session, front):
    hub = scene_hub(session)
    magnet = session.puppet.rig.bones[4].magnet
    upper = magnet.upper
    handle = next(h for h in hub.layout().handles_of("magnet") if h.key == (4, 1))
    drag(front, px(front, handle.position), px(front, handle.position + [0.0, 0.08, 0]))
    assert magnet.upper != pytest.approx(upper)
    assert session.undo_stack.count() == 1

    session.set_layer("bones", False)
    hand = session.puppet.hand
    rp = np.array(hand.rotation_point)
    drag(front, px(front, rp), px(front, rp + [0.1, -0.1, 0.0]))
    assert np.allclose(hand.rotation_point, rp + [0.1, -0.1, 0.0], atol=0.01)
    assert hand.rotation_point[2] == pytest.approx(rp[2])  # stays at its depth
    assert session.undo_stack.count() == 2
    session.undo_stack.undo()
    session.undo_stack.undo()
    assert np.array_equal(hand.rotation_point, rp) and magnet.upper == upper


def test_kinematic_effector_drag_moves_the_hull_live_and_undo_restores(qtbot, session, front):
    hub = scene_hub(session)
    session.set_mode(EditMode.KINEMATIC)
    session.set_layer("influence", False)
    rest = np.array(session.puppet.hull.vertices)
    before_shot = render(front)
    tip = session.puppet.rig.bones[5].end
    seen = []
    drag(front, px(front, tip), px(front, tip + [0.05, -0.15, 0.0]), steps=10,
         during=lambda: seen.append(np.array(hub.hull_vertices())))
    assert session.pose is not None
    moved = np.linalg.norm(seen[0] - rest, axis=1)
    assert moved.max() > 0.03, "the hull did not follow the chain while dragging"
    assert np.linalg.norm(hub.hull_vertices() - rest, axis=1).max() > 0.03
    after_shot = render(front)
    assert (np.abs(after_shot - before_shot).max(axis=2) > 20).sum() > 200
    assert session.undo_stack.count() == 1
    session.undo_stack.undo()
    assert session.pose is None
    assert np.allclose(hub.hull_vertices(), rest, atol=1e-5)
    session.undo_stack.redo()
    assert np.linalg.norm(hub.hull_vertices() - rest, axis=1).max() > 0.03


def test_rotate_link_in_animation_mode_turns_the_joint(qtbot, session, front):
    session.set_mode(EditMode.ANIMATION)
    hub = scene_hub(session)
    pivot = next(h for h in hub.layout().handles_of("pivot") if h.key == (3,))
    for layer in ("ranges", "magnets", "hand", "influence"):
        session.set_layer(layer, False)
    drag(front, px(front, pivot.position), px(front, pivot.position) + QPoint(0, -30))
    assert session.selected_link == 3
    values = session.pose.connections[2].values[3]
    assert np.abs(values).max() > 0.05
    assert session.undo_stack.count() == 1
    session.undo_stack.undo()
    assert session.pose is None


def test_click_selects_and_delete_removes_with_its_links_in_one_step(qtbot, session, front):
    rig = session.puppet.rig
    session.set_layer("magnets", False)
    session.set_layer("hand", False)
    qtbot.mouseClick(front, LEFT, NONE, px(front, rig.bones[5].midpoint + [0.05, 0, 0]))
    assert session.selected_element == 5
    qtbot.keyClick(front, Qt.Key.Key_Delete)
    assert 5 not in rig.bones and 4 not in rig.links
    assert session.undo_stack.count() == 1
    session.undo_stack.undo()
    assert 5 in rig.bones and 4 in rig.links and rig.connections[2].links == [3, 4]
    qtbot.mouseClick(front, LEFT, NONE, QPoint(5, 5))
    assert session.selected_element is None


def test_frame_keys_aim_the_editing_camera(qtbot, session, front):
    session.select_element(0)
    qtbot.keyClick(front, Qt.Key.Key_F, SHIFT)
    assert front.camera.target[0] == pytest.approx(session.puppet.rig.bones[0].midpoint[0],
                                                   abs=1e-6)
    qtbot.keyClick(front, Qt.Key.Key_F)
    assert np.allclose(front.camera.target, session.puppet.hull.bounds.mean(axis=0))


def test_dragging_an_axis_tip_aims_the_links_axis_in_one_step(qtbot, session, front):
    from app.model.rig import link_frame

    rig = session.puppet.rig
    session.select_link(1)
    link = rig.links[1]
    before = np.array(link.axis_orientation)
    hub = scene_hub(session)
    handle = next(h for h in hub.layout().handles_of("link_axis") if h.key == (1, 0))
    pivot = handle.data["pivot"]
    reach = float(np.linalg.norm(handle.position - pivot))
    target = pivot + reach * np.array([0.0, 1.0, 0.0])  # aim x straight up, in the view plane
    for layer in ("influence", "magnets", "hand"):
        session.set_layer(layer, False)
    drag(front, px(front, handle.position), px(front, target))
    x_axis = link_frame(rig, link)[:, 0]
    # the cursor is read on the plane through the handle facing the (front) view
    expected = np.array([0.0, reach, handle.position[2] - pivot[2]])
    assert x_axis @ (expected / np.linalg.norm(expected)) > 0.999
    assert session.undo_stack.count() == 1
    fans = [h for h in hub.layout().handles_of("range") if h.key[0] == 1]
    assert fans and all(np.allclose(h.data["axis"], link_frame(rig, link)[:, 0]) for h in fans
                        if h.key[1] == "YZ")  # the range fans turned with the frame
    session.undo_stack.undo()
    assert np.array_equal(link.axis_orientation, before)


def test_escape_puts_a_dragged_axis_back(qtbot, session, front):
    session.select_link(1)
    link = session.puppet.rig.links[1]
    before = np.array(link.axis_orientation)
    handle = next(h for h in scene_hub(session).layout().handles_of("link_axis")
                  if h.key == (1, 1))
    drag(front, px(front, handle.position), px(front, handle.position) + QPoint(40, 25),
         during=lambda: qtbot.keyClick(front, Qt.Key.Key_Escape))
    assert np.array_equal(link.axis_orientation, before)
    assert session.undo_stack.count() == 0


def element_turn(session, eid):
    from app.solver.kinematics import element_transforms
    from app.widgets.scene.layout import current_state

    ids, T = element_transforms(session.puppet.rig, current_state(session.puppet.rig,
                                                                  session.pose))
    return T[list(ids).index(eid), :3, :3]


def longer_lip(session) -> int:
    """Two more bones bending down after the lower lip's right bone (5), linked on, and all
    three joints made ball joints with wide ranges — edits through the undo stack, as the
    window makes them — so the new tip can be placed and turned at once (with fewer joints
    its node fixes its direction). Returns the tip's id."""
    from app.model.edits import AddItem, CompoundEdit, SetAttribute
    from app.model.rig import Bone, Link

    rig = session.puppet.rig
    six = Bone(6, np.array(rig.bones[5].end), rig.bones[5].end + [-0.15, -0.1, 0.0])
    tip = Bone(7, np.array(six.end), six.end + [-0.05, -0.15, 0.0], name="tip")
    wide = {p: (-2.5, 2.5) for p in rig.links[4].ranges}
    session.push(CompoundEdit([
        AddItem("bones", six), AddItem("bones", tip),
        AddItem("links", Link(5, 5, 6, np.array(six.tail), ranges=dict(wide))),
        AddItem("links", Link(6, 6, 7, np.array(tip.tail), ranges=dict(wide))),
        SetAttribute(rig.connections[2], "links", [*rig.connections[2].links, 5, 6]),
        SetAttribute(rig.links[4], "axes", (True, True, True)),
        SetAttribute(rig.links[4], "ranges", wide)], text="Longer lip"))
    return 7


def test_the_effector_turn_handle_turns_the_end_and_holds_its_node(qtbot, session, front):
    hub = scene_hub(session)
    tip_id = longer_lip(session)
    session.set_mode(EditMode.KINEMATIC)
    for layer in ("influence", "magnets", "hand", "ranges"):
        session.set_layer(layer, False)
    session.select_element(tip_id)  # the new tip: an end effector
    handle = next(h for h in hub.layout().handles_of("effector_turn") if h.key == (tip_id,))
    node = handle.data["node"]
    before = handle.data["direction"]
    side = np.cross(before, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    target = node + handle.data["length"] * (0.7 * before + 0.7 * side)
    drag(front, px(front, handle.position), px(front, target), steps=10)
    assert session.undo_stack.count() == 2
    turned = element_turn(session, tip_id)
    bone = session.puppet.rig.bones[tip_id]
    now = turned @ (np.asarray(bone.end) - bone.tail)
    now /= np.linalg.norm(now)
    assert float(now @ before) < 0.9  # the end turned toward the cursor
    end = hub.layout().nodes[tip_id][1]
    assert np.linalg.norm(end - node) < 2e-3 * hub.layout().scale  # its node held
    session.undo_stack.undo()
    assert session.pose is None


def test_keep_direction_holds_the_ends_orientation_while_it_is_dragged(qtbot, session, front):
    rig = session.puppet.rig
    tip_id = longer_lip(session)
    rig.links[6].keep_direction = True
    session.set_mode(EditMode.KINEMATIC)
    for layer in ("influence", "magnets", "hand", "ranges"):
        session.set_layer(layer, False)
    tip = rig.bones[tip_id].end
    drag(front, px(front, tip), px(front, tip + [0.02, -0.05, 0.0]), steps=10)
    assert session.undo_stack.count() == 2 and session.pose is not None
    turned = element_turn(session, tip_id)
    angle = np.degrees(np.arccos(np.clip((np.trace(turned) - 1) / 2, -1, 1)))
    end = scene_hub(session).layout().nodes[tip_id][1]
    assert np.linalg.norm(end - tip) > 0.01  # the end moved ...
    assert angle < 1.0  # ... and kept its rest direction
