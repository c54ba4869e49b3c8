"""Issue 12's acceptance for the manual tools: a mesh the project does not ship (Suzanne) rigged
in the real window with real mouse events in the editing views and the docks' own controls —
no assistant: jaw bones drawn at the mesh's depth and linked by Shift+click, their influence
regions sized with the six handles, Cut, the hand's rotation point and five fingertips dragged
into place, magnets / motion stoppers in Link Options, the fingers connected in the
Connection Matrix. Saved, the puppet talks under ``perform``; then every step is undone to
the empty rig and redone. Each manual step is grabbed at 1600×1000 (into the test's
tmp_path, and into ``$PUPPET_STUDIO_SHOTS`` when set) to be looked at."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QMessageBox
from scene_support import LEFT, NONE, SHIFT, needs_gl, px
from scene_support import drag as drag_pixels
from window_support import studio_window

from app.cli import main
from app.model.io.documents import puppet_from_mesh
from app.model.io.puppet_xml import load_puppet
from app.widgets.main_window import MainWindow
from app.widgets.scene import picking
from app.widgets.scene.editor_viewport import scene_hub
from app.widgets.session import EditMode

MIDDLE_X = -2.495  # Suzanne's mouth: between its corners at x = -2.74 and -2.25, y = 0.435
UPPER_Y, LOWER_Y = 1.2, 0.36  # the upper jaw's bones through the head, the lower's the chin
HALF_WIDTH = 0.25
# region radii in the world's terms: across (y), in depth (z) and along the bones (x)
UPPER_REGION = {"y": 1.0, "z": 1.0, "x": 1.0}
LOWER_REGION = {"y": 0.1, "z": 0.3, "x": 0.4}
# the wrist behind and below the mouth; the thumb under the lower lip, four fingers over
# the upper lip, each just inside the lip's front
ROTATION_POINT = np.array([-2.495, 0.312, 4.495])
FINGERTIPS = np.array([[-2.495, 0.385, 4.703], [-2.343, 0.532, 4.763],
                       [-2.446, 0.532, 4.779], [-2.544, 0.532, 4.779],
                       [-2.647, 0.532, 4.763]])


@pytest.fixture(autouse=True)
def no_questions(monkeypatch):
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)


def drag(view, start, end, modifier=NONE, steps: int = 6, during=None) -> None:
    """A drag between two world points, as the mouse moves over the view."""
    drag_pixels(view, px(view, start), px(view, end), modifier, steps, during)


def click(view, point, modifier=NONE) -> None:
    QTest.mouseClick(view, LEFT, modifier, px(view, point))


def scene_view(window: MainWindow, name: str):
    return next(d for d in window.editor_docks
                if d.objectName() == f"{name}ViewDock").widget().scene_view


def choose(dock, finger: int, connection: int, link: int) -> None:
    """A finger's target picked in its combo as a user does (the combo's activated signal)."""
    combo = dock.target_combos[finger]
    index = dock.find_target(connection, link)
    assert index > 0, (connection, link)
    combo.setCurrentIndex(index)
    combo.activated.emit(index)


def perform(path: Path, script: str, capsys) -> dict:
    assert main(["perform", str(path), "--script", script, "--seconds", "4", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.shared
def test_suzanne_rigged_by_hand_in_the_window_talks(qtbot, shared_meshes, tmp_path, capsys):
    needs_gl()
    window = studio_window(qtbot, puppet_from_mesh(shared_meshes / "suzanne.obj"))
    session, rig = window.session, window.session.puppet.rig
    stack, hub = session.undo_stack, scene_hub(session)
    front, side = scene_view(window, "front"), scene_view(window, "side")
    for view in (front, side):
        view.parentWidget().parentWidget().show()
        qtbot.waitUntil(lambda v=view: v.frames_rendered > 0, timeout=10000)
        view.frame_all()
    # the editing views look at the mouth (wheel zoom as a user would)
    shots: list[Path] = []
    extra = os.environ.get("PUPPET_STUDIO_SHOTS")

    def shot(name: str) -> None:
        qtbot.wait(80)
        path = tmp_path / f"manual-{len(shots):02d}-{name}.png"
        assert window.grab().toImage().save(str(path))
        shots.append(path)
        if extra:
            Path(extra).mkdir(parents=True, exist_ok=True)
            shutil.copy(path, Path(extra) / path.name)

    shot("open")
    skeleton = window.docks["skeletonDock"]

    # 1. the jaws: two bones each from the mouth's middle outward, the second one's tail
    #    snapped onto the first one's (New, then a drag in the front view)
    jaws = []
    for y in (UPPER_Y, LOWER_Y):
        ids = []
        for sign in (1.0, -1.0):
            skeleton.new_button.click()
            start = np.array([MIDDLE_X, y, 0.0]) if not ids else rig.bones[ids[0]].tail
            before = set(rig.bones)
            during = None
            if not jaws and not ids:  # the first bone: its depth shown while it is drawn
                def during() -> None:
                    assert len(hub.preview_depth) == 2
                    assert "deep of" in window.statusBar().currentMessage()
                    shot("depth-feedback")
            drag(front, start, [MIDDLE_X + sign * HALF_WIDTH, y, 0.0], during=during)
            (new,) = set(rig.bones) - before
            ids.append(new)
        jaws.append(ids)
        assert np.array_equal(rig.bones[ids[0]].tail, rig.bones[ids[1]].tail)
        for bone_id in ids:  # at the mesh's depth: halfway through it under each node
            bone = rig.bones[bone_id]
            for node in (bone.tail, bone.end):
                ray = picking.Ray(np.array([node[0], node[1], 20.0]),
                                  np.array([0.0, 0.0, -1.0]))
                entry, leave = picking.hull_span(ray, rig_hull(session).vertices,
                                                 rig_hull(session).faces)
                assert node[2] == pytest.approx(20.0 - 0.5 * (entry + leave), abs=0.02)
    assert stack.count() == 4
    shot("jaw-bones")

    # 2. link each jaw: Shift+click the first bone's tail, then the second's, at their grips
    for first, second in jaws:
        grips = hub.layout().node_grips
        click(front, grips[(first, 0)], SHIFT)
        click(front, grips[(second, 0)], SHIFT)
    assert stack.count() == 6 and len(rig.connections) == 2
    upper_conn, lower_conn = sorted(rig.connections)
    assert rig.connections[upper_conn].root == jaws[0][0]
    upper_link = rig.connections[upper_conn].links[0]
    lower_link = rig.connections[lower_conn].links[0]
    shot("linked")

    # 3. influence regions: select each bone, drag its handles (front view: across and along,
    #    side view: in depth) out to the sizes wanted
    for ids, region in ((jaws[0], UPPER_REGION), (jaws[1], LOWER_REGION)):
        for bone_id in ids:
            click(front, rig.bones[bone_id].midpoint)
            assert session.selected_element == bone_id
            for axis_name, radius in region.items():
                world = "xyz".index(axis_name)
                handle = next(h for h in hub.layout().handles_of("influence")
                              if h.key[0] == bone_id and h.data["direction"][world] > 0.9)
                view = side if axis_name == "z" else front
                target = handle.data["center"] + radius * handle.data["direction"]
                drag(view, handle.position, target)
                axis = handle.data["axis"]
                assert rig.bones[bone_id].influence.radii[axis] == pytest.approx(radius,
                                                                                 abs=0.03)
    assert stack.count() == 6 + 12
    shot("regions")

    # 4. Cut with nothing selected binds every bone's points
    click(front, [MIDDLE_X + 1.2, 2.0, 0.0])  # empty space: nothing selected
    assert session.selected_element is None
    skeleton.show_cut_button.click()
    shot("show-cut")
    skeleton.cut_button.click()
    assert stack.count() == 19
    upper_points = sum(len(rig.bones[b].bound_points) for b in jaws[0])
    lower_points = sum(len(rig.bones[b].bound_points) for b in jaws[1])
    assert upper_points > 60 and lower_points >= 3
    assert "bound" in window.statusBar().currentMessage()
    skeleton.show_cut_button.click()
    shot("cut")

    # 5. the hand: its rotation point and five fingertips dragged into place (front view for
    #    across and up — at the mesh's depth as they go in — then the side view for depth)
    hand = session.puppet.hand
    (grip,) = hub.layout().handles_of("rotation_point")  # never placed: in the mesh's middle
    drag(front, grip.position, ROTATION_POINT)
    drag(side, hand.rotation_point, [hand.rotation_point[0], ROTATION_POINT[1],
                                     ROTATION_POINT[2]])
    assert hand.rotation_point == pytest.approx(ROTATION_POINT, abs=0.02)
    for finger, target in enumerate(FINGERTIPS):
        grip = next(h.position for h in hub.layout().handles_of("fingertip")
                    if h.key == (finger,))
        drag(front, grip, target)
        tip = np.array(hand.fingertips[finger])
        drag(side, tip, [tip[0], target[1], target[2]])
        assert hand.fingertips[finger] == pytest.approx(target, abs=0.02)
    assert stack.count() == 19 + 12
    shot("hand")

    # 6. magnets / motion stoppers in Link Options: one per jaw, copied over its chain
    link_options = window.docks["linkOptionsDock"]
    for ids in jaws:
        click(front, rig.bones[ids[0]].midpoint)
        assert session.selected_element == ids[0]
        link_options.magnet_check.click()
        link_options.magnet_copy_button.click()
    assert all(rig.bones[b].magnet is not None for ids in jaws for b in ids)
    shot("magnets")

    # 7. the fingers in the Connection Matrix: four on the upper lip, the thumb on the lower
    matrix = window.docks["connectionMatrixDock"]
    choose(matrix, 0, lower_conn, lower_link)
    for finger in range(1, 5):
        choose(matrix, finger, upper_conn, upper_link)
    assert all(rig.connections[c].extern_control for c in rig.connections)
    steps = stack.count()
    shot("fingers")

    # F re-centres the editing view in Kinematic Animation mode too
    session.set_mode(EditMode.KINEMATIC)
    front.setFocus()
    framed = front.pixel_of(np.array(rig.bones[jaws[0][0]].tail))
    front.camera.pan(0.3, 0.2)
    QTest.keyClick(front, Qt.Key.Key_F)
    assert front.pixel_of(np.array(rig.bones[jaws[0][0]].tail)) == pytest.approx(framed, abs=3)
    session.set_mode(EditMode.EDIT)

    saved = tmp_path / "suzanne-manual.xml"
    assert window.save_as(saved)
    assert load_puppet(saved).rig.validate() == []
    if extra:
        shutil.copy(saved, Path(extra) / saved.name)
    talk = perform(saved, "talk", capsys)
    assert talk["mouth_open_max_deg"] >= 25.0 and talk["mouth_open_corr"] >= 0.9, talk
    assert talk["lip_crossings"] == 0, talk
    open_close = perform(saved, "open-close", capsys)
    assert open_close["mouth_open_max_deg"] >= 25.0, open_close
    assert open_close["mouth_open_corr"] >= 0.9, open_close
    assert open_close["lip_crossings"] == 0, open_close

    # every step undone leaves the empty rig; redone, the same rig again
    saved_rig = load_puppet(saved).rig
    while stack.canUndo():
        stack.undo()
    assert not rig.bones and not rig.links and not rig.connections
    assert not any(f.active for f in session.puppet.fingers)
    for _ in range(steps):
        stack.redo()
    assert set(rig.bones) == set(saved_rig.bones) and set(rig.links) == set(saved_rig.links)
    for bone_id, bone in saved_rig.bones.items():
        assert np.array_equal(np.sort(rig.bones[bone_id].bound_points),
                              np.sort(bone.bound_points))
        assert rig.bones[bone_id].magnet == bone.magnet
    assert all(p.stat().st_size > 10_000 for p in shots)


def rig_hull(session):
    return session.puppet.hull


# the frog's mesh rigged with boxes: two over the head (the upper jaw), two over the chin
FROG_BOXES = (((0.02, 0.96), (0.6, 1.37)), ((-0.02, 0.96), (-0.6, 1.37)),
              ((0.02, 0.67), (0.6, 0.94)), ((-0.02, 0.67), (-0.6, 0.94)))
FROG_DEPTHS = ((-0.46, 0.54), (-0.46, 0.54), (0.04, 0.52), (0.04, 0.52))  # z back, front
FROG_WRIST = np.array([0.0, 0.632, 0.039])
FROG_TIPS = np.array([[0.0, 0.791, 0.305], [0.329, 1.109, 0.257], [0.106, 1.109, 0.34],
                      [-0.106, 1.109, 0.34], [-0.329, 1.109, 0.257]])


def test_a_box_rig_made_in_the_window_performs_under_the_glove(qtbot, tmp_path, capsys):
    """Boxes drawn in the front view, their depth set with the face handles in the side view,
    linked by Shift+click, Cut; hand, magnets and fingers as for bones: the puppet talks."""
    from conftest import PUPPETS

    needs_gl()
    window = studio_window(qtbot, puppet_from_mesh(PUPPETS / "frog.obj"))
    session, rig = window.session, window.session.puppet.rig
    stack, hub = session.undo_stack, scene_hub(session)
    front, side = scene_view(window, "front"), scene_view(window, "side")
    for view in (front, side):
        qtbot.waitUntil(lambda v=view: v.frames_rendered > 0, timeout=10000)
        view.frame_all()
    skeleton = window.docks["skeletonDock"]
    skeleton.boxes_radio.click()
    boxes = []
    for (a, b), (back, fore) in zip(FROG_BOXES, FROG_DEPTHS, strict=True):
        skeleton.new_button.click()
        before = set(rig.boxes)
        drag(front, [a[0], a[1], 0.0], [b[0], b[1], 0.0])
        (box_id,) = set(rig.boxes) - before
        boxes.append(box_id)
        for k, z in ((4, back), (5, fore)):  # the -z and +z faces, in the side view
            face = next(h for h in hub.layout().handles_of("box_face")
                        if h.key == (box_id, k))
            drag(side, face.position, [face.position[0], face.position[1], z])
        box = rig.boxes[box_id]
        assert box.center[2] - box.half_extents[2] == pytest.approx(back, abs=0.02)
        assert box.center[2] + box.half_extents[2] == pytest.approx(fore, abs=0.02)
    assert stack.count() == 12
    for first, second in ((boxes[0], boxes[1]), (boxes[2], boxes[3])):
        click(front, rig.boxes[first].center + [-0.2, 0.0, 0.0], SHIFT)
        click(front, rig.boxes[second].center + [0.2, 0.0, 0.0], SHIFT)
    assert len(rig.connections) == 2 and stack.count() == 14
    upper_conn, lower_conn = sorted(rig.connections)
    click(front, [0.0, 1.6, 0.0])  # nothing selected: Cut binds every box
    skeleton.cut_button.click()
    assert all(len(rig.boxes[b].bound_points) > 20 for b in boxes)
    hand = session.puppet.hand
    grip = hub.layout().handles_of("rotation_point")[0].position
    drag(front, grip, FROG_WRIST)
    drag(side, hand.rotation_point, FROG_WRIST)
    for finger, target in enumerate(FROG_TIPS):
        grip = next(h.position for h in hub.layout().handles_of("fingertip")
                    if h.key == (finger,))
        drag(front, grip, target)
        drag(side, hand.fingertips[finger], target)
        assert hand.fingertips[finger] == pytest.approx(target, abs=0.02)
    link_options = window.docks["linkOptionsDock"]
    for first in (boxes[0], boxes[2]):
        click(front, rig.boxes[first].center + [0.1, 0.0, 0.0])
        assert session.selected_element == first
        link_options.magnet_check.click()
        link_options.magnet_copy_button.click()
    matrix = window.docks["connectionMatrixDock"]
    choose(matrix, 0, lower_conn, rig.connections[lower_conn].links[0])
    for finger in range(1, 5):
        choose(matrix, finger, upper_conn, rig.connections[upper_conn].links[0])
    path = tmp_path / "frog-boxes.xml"
    window.grab().toImage().save(str(tmp_path / "boxes.png"))
    assert window.save_as(path)
    talk = perform(path, "talk", capsys)
    assert talk["mouth_open_max_deg"] >= 25.0 and talk["mouth_open_corr"] >= 0.9, talk
    assert talk["lip_crossings"] == 0, talk
