"""The Rig and Perform workspaces: each shows only its docks, the choice survives a restart,
and at 1600×1000 and 1280×800, in English and in German, no text of either is wider than
its widget (labels, buttons, check boxes, group boxes, combo boxes, tabs, dock titles)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from conftest import PUPPETS
from PySide6.QtWidgets import QApplication, QMessageBox
from text_fit_support import clipped_texts

from app.model.io.puppet_xml import load_puppet
from app.widgets.main_window import MainWindow
from app.widgets.studio import grab_window, save_png
from app.widgets.translation import install_translator
from app.widgets.workspaces import DOCKS, Workspace

SIZES = ((1600, 1000), (1280, 800))
SHOTS_VARIABLE = "PUPPET_STUDIO_WORKSPACE_SHOTS"  # a folder to keep the screenshots in


@pytest.fixture(autouse=True)
def no_questions(monkeypatch):
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)


def _shown_docks(window: MainWindow) -> set[str]:
    return {d.objectName() for d in window.all_docks() if d.isVisible()}


def _settle(qtbot, window: MainWindow) -> None:
    QApplication.processEvents()
    qtbot.wait(80)  # the dock layout settles over a few event rounds
    QApplication.processEvents()


def test_each_workspace_shows_only_its_docks_and_the_choice_persists(qtbot):
    window = MainWindow()
    qtbot.addWidget(window)
    window.show()
    qtbot.waitExposed(window)
    assert window.workspace is Workspace.RIG  # the first start builds the puppet
    _settle(qtbot, window)
    assert _shown_docks(window) == set(DOCKS[Workspace.RIG])
    assert not window.docks["timelineDock"].isVisible()
    window.workspace_actions[Workspace.PERFORM].trigger()
    _settle(qtbot, window)
    assert window.workspace is Workspace.PERFORM
    assert _shown_docks(window) == set(DOCKS[Workspace.PERFORM])
    # the timeline gets real room in Perform, not a 120 px strip
    assert window.docks["timelineDock"].height() >= 200
    window.docks["expressionsDock"].hide()  # the user's change to Perform is kept
    window.close()

    second = MainWindow()
    qtbot.addWidget(second)
    second.show()
    qtbot.waitExposed(second)
    _settle(qtbot, second)
    assert second.workspace is Workspace.PERFORM
    assert second.workspace_actions[Workspace.PERFORM].isChecked()
    assert _shown_docks(second) == set(DOCKS[Workspace.PERFORM]) - {"expressionsDock"}
    second.set_workspace(Workspace.RIG)
    _settle(qtbot, second)
    assert _shown_docks(second) == set(DOCKS[Workspace.RIG])
    second.set_workspace(Workspace.PERFORM)
    second.reset_layout()
    _settle(qtbot, second)
    assert _shown_docks(second) == set(DOCKS[Workspace.PERFORM])


def test_inner_layer_points_are_drawn_only_when_asked_for(qtbot):
    window = MainWindow()
    qtbot.addWidget(window)
    assert not window.session.layers["inner_points"]
    assert not window.session.layers["bound_points"]
    view_actions = window.view_menu.actions()
    action = window.layer_actions["bound_points"]
    assert action in view_actions and window.layer_actions["inner_points"] in view_actions
    action.trigger()
    assert window.session.layers["bound_points"]


@pytest.mark.parametrize("language", ["en", "de"])
def test_no_text_is_clipped_in_either_workspace(qtbot, tmp_path: Path, language: str):
    app = QApplication.instance()
    if language != "en":
        assert install_translator(app, language) is not None
    shots = Path(os.environ.get(SHOTS_VARIABLE) or tmp_path)
    try:
        window = MainWindow()
        qtbot.addWidget(window)
        window.set_puppet(load_puppet(PUPPETS / "frog.xml"))
        window.show()
        qtbot.waitExposed(window)
        problems: list[str] = []
        checked = 0
        for size in SIZES:
            window.resize(*size)
            for workspace in Workspace:
                window.set_workspace(workspace)
                window.reset_layout()
                _settle(qtbot, window)
                assert window.width() == size[0] and window.height() == size[1]
                assert _shown_docks(window) == set(DOCKS[workspace])
                found = clipped_texts(window)
                problems += [f"{workspace.value} {size[0]}×{size[1]}: {p}" for p in found]
                checked += 1
                qtbot.wait(300)  # the GL views draw at their new sizes before the picture
                save_png(grab_window(window),
                         shots / f"{workspace.value}-{language}-{size[0]}x{size[1]}.png")
        assert checked == 4
        assert not problems, "\n".join(problems)
        if language == "de":  # the German studio really is German here
            assert window.docks["dataGloveDock"].windowTitle() == "Datenhandschuh"
            names = [label.text() for label in window.glove_dock.finger_name_labels]
            assert names[4] == "Kleiner Finger"
    finally:
        install_translator(app, "en")


def test_the_checker_finds_a_clipped_label(qtbot):
    """The measure itself: a label narrower than its text is reported, a wide one not."""
    from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

    root = QWidget()
    qtbot.addWidget(root)
    layout = QVBoxLayout(root)
    narrow = QLabel("Connection Matrix and more words", root)
    narrow.setFixedWidth(60)
    wide = QLabel("Fits", root)
    layout.addWidget(narrow)
    layout.addWidget(wide)
    root.show()
    qtbot.waitExposed(root)
    problems = clipped_texts(root)
    assert len(problems) == 1 and "Connection Matrix" in problems[0]
