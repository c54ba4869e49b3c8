"""The mouth-puppet assistant in the real window, driven by real mouse clicks in the front
view on a mesh the project does not ship (Suzanne): two clicks, a proposal in the views,
Accept as one undo step, Save, and the saved puppet talks under ``perform``. Each step is
grabbed at 1600×1000 (into the test's tmp_path) to be looked at."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QPainter
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QMessageBox
from scene_support import needs_gl
from window_support import studio_window

from app.cli import main
from app.model.io.documents import puppet_from_mesh

# Suzanne's mouth corners, on the lips' front surface (front view: X right, Y up)
CORNERS = (np.array([-2.74, 0.435, 4.78]), np.array([-2.25, 0.435, 4.78]))


@pytest.fixture(autouse=True)
def no_questions(monkeypatch):
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)


def click(qtbot, widget, x: float, y: float) -> None:
    QTest.mouseClick(widget, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                     QPoint(round(x), round(y)))
    qtbot.wait(50)


@pytest.mark.shared
def test_two_clicks_and_accept_make_suzanne_talk(qtbot, shared_meshes, tmp_path, capsys):
    needs_gl()
    window = studio_window(qtbot, puppet_from_mesh(shared_meshes / "suzanne.obj"))
    shots = []

    def shot(name: str, with_dialog: bool = True) -> None:
        qtbot.wait(100)
        path = tmp_path / f"assistant-{len(shots)}-{name}.png"
        # the studio (its GL views rendered) with the assistant, a window of its own, on top
        image = window.grab().toImage()
        if with_dialog:  # (accepted, the dialog is gone)
            painter = QPainter(image)
            painter.drawPixmap(dialog.geometry().topLeft() - window.geometry().topLeft(),
                               dialog.grab())
            painter.end()
        assert image.save(str(path))
        shots.append(path)

    menu_action = window.findChild(type(window.mouth_assistant_action), "mouthAssistantAction")
    assert menu_action is not None and menu_action.toolTip()
    menu_action.trigger()
    dialog = window.mouth_assistant
    qtbot.waitExposed(dialog)
    dialog.move(window.geometry().topLeft() + QPoint(320, 60))
    view = next(d for d in window.editor_docks
                if d.objectName() == "frontViewDock").widget().scene_view
    qtbot.waitUntil(lambda: view.frames_rendered > 0, timeout=10000)
    view.frame_all()
    for widget in (dialog.accept_button, dialog.restart_button, dialog.hinge_box):
        assert widget.toolTip()
    assert "left corner" in dialog.step_label.text()
    shot("start")

    stack = window.session.undo_stack
    click(qtbot, view, *view.pixel_of(CORNERS[0]))
    assert len(dialog.picks) == 1 and "right corner" in dialog.step_label.text()
    shot("left-corner")
    click(qtbot, view, *view.pixel_of(CORNERS[1]))
    assert dialog.proposal is not None, dialog.summary_label.text()
    # the proposal is shown (its bones are in the document) but not yet an undo step
    assert len(window.session.puppet.rig.bones) == 6 and stack.count() == 0
    assert np.allclose(dialog.picks[0][:2], CORNERS[0][:2], atol=0.02)
    shot("proposal")

    click(qtbot, dialog.accept_button, 5, 5)
    assert stack.count() == 1 and len(window.session.puppet.rig.bones) == 6
    assert "upper jaw" in window.statusBar().currentMessage()
    shot("accepted", with_dialog=False)

    saved = tmp_path / "suzanne.xml"
    assert window.save_as(saved)
    assert main(["perform", str(saved), "--script", "talk", "--seconds", "4", "--json"]) == 0
    talk = json.loads(capsys.readouterr().out)
    assert talk["mouth_open_max_deg"] >= 25.0 and talk["mouth_open_corr"] >= 0.9, talk
    assert talk["lip_crossings"] == 0, talk  # the exact triangle-triangle test
    assert main(["perform", str(saved), "--script", "open-close", "--seconds", "4",
                 "--json"]) == 0
    open_close = json.loads(capsys.readouterr().out)
    assert open_close["mouth_open_max_deg"] >= 25.0 and open_close["mouth_open_corr"] >= 0.9
    assert open_close["lip_crossings"] == 0, open_close

    # one undo step takes the whole rig back, redo brings it again
    stack.undo()
    assert not window.session.puppet.rig.bones and not window.session.puppet.rig.connections
    stack.redo()
    assert len(window.session.puppet.rig.connections) == 2
    assert all(p.stat().st_size > 10_000 for p in shots)


def test_cancel_leaves_the_puppet_as_it_was(qtbot, tmp_path):
    needs_gl()
    from conftest import PUPPETS

    window = studio_window(qtbot, puppet_from_mesh(PUPPETS / "frog.obj"))
    dialog = window.open_mouth_assistant()
    view = dialog.view
    qtbot.waitUntil(lambda: view.frames_rendered > 0, timeout=10000)
    view.frame_all()
    for corner in ((0.53, 0.95, 0.6), (-0.53, 0.95, 0.6)):
        click(qtbot, view, *view.pixel_of(np.array(corner)))
    assert dialog.proposal is not None, dialog.summary_label.text()
    assert window.session.puppet.rig.bones
    dialog.reject()
    assert not window.session.puppet.rig.bones and window.session.undo_stack.count() == 0
