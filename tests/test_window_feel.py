"""The studio for a new user: the start page with the bundled puppets as pictures (cached in
the user's folder, never the install folder), Help with real content, the glove staying
connected when a file is opened, and the language switching live without a restart."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from conftest import PUPPETS, REPO
from PySide6.QtWidgets import QApplication, QMessageBox

from app.model.io.puppet_xml import load_puppet
from app.widgets.main_window import MainWindow
from app.widgets.translation import current_language, install_translator


@pytest.fixture(autouse=True)
def no_questions(monkeypatch):
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)


@pytest.fixture
def window(qtbot):
    window = MainWindow()
    qtbot.addWidget(window)
    yield window
    window.stop_performance()


def test_the_start_page_shows_the_bundled_puppets_and_caches_their_pictures(qtbot, window):
    from app.widgets.start_page import StartPage, thumbnail_folder, thumbnail_path

    window.show()
    page = window.show_start_page()
    assert isinstance(page, StartPage)
    names = sorted(p.stem for p in page.puppet_buttons)
    assert names == sorted(p.stem for p in PUPPETS.glob("*.xml"))
    assert {"frog", "teddy"} <= set(names)
    qtbot.waitUntil(lambda: not page.loading, timeout=120000)
    folder = thumbnail_folder()
    assert folder.is_relative_to(Path(os.environ["PUPPET_STUDIO_SETTINGS_DIR"]))
    assert not folder.is_relative_to(REPO)
    if page.rendered == 0:
        pytest.skip("no OpenGL for offscreen pictures here")
    assert page.rendered == len(names)
    frog = PUPPETS / "frog.xml"
    assert thumbnail_path(frog).is_file()
    assert all(not button.icon().isNull() for button in page.puppet_buttons.values())
    page.close()

    again = window.show_start_page()  # the second time: from the cache
    qtbot.waitUntil(lambda: not again.loading, timeout=60000)
    assert again.rendered == 0
    assert all(not button.icon().isNull() for button in again.puppet_buttons.values())
    again.puppet_buttons[frog].click()  # clicking a picture opens that puppet
    assert window.source_path == frog.resolve()
    assert window.puppet.hull is not None


def test_the_start_page_leads_to_the_assistant_the_calibration_and_a_mesh(window,
                                                                          monkeypatch):
    calls: list[str] = []
    monkeypatch.setattr(window, "_on_open_triggered", lambda: calls.append("open"))
    monkeypatch.setattr(window, "open_mouth_assistant", lambda: calls.append("mouth"))
    monkeypatch.setattr(window, "open_calibration_wizard", lambda: calls.append("calibrate"))
    for name in ("startOpenMeshButton", "startMouthButton", "startCalibrateButton"):
        page = window.show_start_page()
        page._pending = []  # no pictures needed here
        button = page.findChild(type(page.show_check).__mro__[1], name)
        assert button is not None and button.toolTip()
        button.click()
    assert calls == ["open", "mouth", "calibrate"]


def test_help_has_a_quick_start_and_every_shortcut(window):
    help_menu = window.findChild(type(window.recent_menu), "helpMenu")
    names = [a.objectName() for a in help_menu.actions() if not a.isSeparator()]
    assert names == ["quickStartAction", "shortcutsAction", "startPageAction", "aboutAction"]
    quick = window.show_quick_start()
    text = quick.browser.toPlainText()
    for step in ("Choose a puppet", "Rig it", "Calibrate the glove", "Perform",
                 "Record and export", "Save"):
        assert step in text
    quick.close()
    shortcuts = window.show_shortcuts()
    rows = dict(shortcuts.rows)
    assert rows["Open"] == "Ctrl+O"
    assert rows["Record Take"] == "Ctrl+R"
    assert rows["Rig"] == "Ctrl+1" and rows["Perform"] == "Ctrl+2"
    assert rows["Perform with Glove"] == "F5"
    assert shortcuts.table.rowCount() == len(shortcuts.rows) >= 15
    shortcuts.close()


def test_the_glove_stays_connected_when_a_file_is_opened(qtbot, window):
    window.set_puppet(load_puppet(PUPPETS / "frog.xml"))
    window.show()
    assert window.start_performance("simulated:talk")
    dock = window.glove_dock
    qtbot.waitUntil(lambda: dock.readouts_shown >= 3, timeout=60000)
    assert window.open_file(PUPPETS / "teddy.xml", confirm=False)
    assert window.source_path == (PUPPETS / "teddy.xml").resolve()
    assert window.performing and dock.input is not None
    assert dock.connect_button.text() == "Disconnect"
    seen = dock.readouts_shown
    qtbot.waitUntil(lambda: dock.readouts_shown >= seen + 3, timeout=60000)  # bars go on
    assert not window.is_modified  # carrying the glove over is no edit of the new puppet


def test_the_language_switches_live_and_back(qtbot, window):
    app = QApplication.instance()
    window.set_puppet(load_puppet(PUPPETS / "frog.xml"))
    window.show()
    try:
        assert window.menuBar().actions()[0].text() == "&File"
        window.findChild(type(window.open_action), "language_deAction").trigger()
        assert current_language(app) == "de"
        assert [a.text() for a in window.menuBar().actions()][:3] == [
            "&Datei", "&Bearbeiten", "&Ansicht"]
        assert window.docks["dataGloveDock"].windowTitle() == "Datenhandschuh"
        assert window.docks["skeletonDock"].cut_button.text() == "Schneiden"
        dock = window.glove_dock
        assert [label.text() for label in dock.finger_name_labels][4] == "Kleiner Finger"
        assert dock.device_combo.itemText(0).startswith("Simulierter Handschuh")
        assert window.workspace_actions[window.workspace].text() in ("Rig", "Spielen")
        channels = [c.text() for c in window.timeline_dock.findChildren(
            type(dock.fingers_check)) if c.objectName().startswith("arm_")]
        assert "Maul" in channels and "Mouth" not in channels, channels
        assert "Punkte" in window.counts_label.text()  # texts made from data too
        assert window.settings.value("ui/language") == "de"
        window.findChild(type(window.open_action), "language_enAction").trigger()
        assert current_language(app) == "en"
        assert window.menuBar().actions()[0].text() == "&File"
        assert window.docks["dataGloveDock"].windowTitle() == "Data Glove"
        assert dock.device_combo.itemText(0) == "Simulated glove (talk)"
        assert dock.finger_name_labels[4].text() == "Pinky"
    finally:
        install_translator(app, "en")
