"""The main window as a user meets it: opening, bad files, recent files, drops, screenshots."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh
from PySide6.QtCore import QMimeData, QPoint, QPointF, Qt, QUrl
from PySide6.QtGui import QAction, QDragEnterEvent, QDropEvent, QImage
from PySide6.QtWidgets import QApplication, QMessageBox

from app.model.edits import SetAttribute
from app.widgets import app_settings
from app.widgets.main_window import MainWindow
from app.widgets.viewport import probe_opengl


@pytest.fixture(autouse=True)
def temp_settings(tmp_path: Path, monkeypatch) -> Path:
    """Every test gets its own settings file; the user's configuration is never touched."""
    folder = tmp_path / "settings"
    monkeypatch.setenv(app_settings.SETTINGS_DIR_ENV, str(folder))
    return folder


@pytest.fixture(autouse=True)
def questions(monkeypatch) -> list[str]:
    """Answers "Discard" to the unsaved-changes question, so no modal dialog ever blocks a
    test (closing a modified window at teardown would ask)."""
    asked: list[str] = []

    def question(parent, title, text, *args, **kwargs):
        asked.append(text)
        return QMessageBox.StandardButton.Discard

    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question", question)
    return asked


@pytest.fixture
def errors(monkeypatch) -> list[tuple[str, str]]:
    """Captures QMessageBox.critical instead of showing a blocking modal dialog."""
    seen: list[tuple[str, str]] = []

    def critical(parent, title, text, *args, **kwargs):
        seen.append((title, text))

    monkeypatch.setattr("app.widgets.main_window.QMessageBox.critical", critical)
    return seen


def write_mesh(path: Path, scale=(1.0, 1.0, 1.0), subdivisions: int = 2) -> Path:
    mesh = trimesh.creation.icosphere(subdivisions=subdivisions)
    mesh.vertices = mesh.vertices * scale
    mesh.export(path)
    return path


@pytest.fixture
def window(qtbot) -> MainWindow:
    main = MainWindow()
    qtbot.addWidget(main)
    return main


def test_opening_a_mesh_makes_an_unsaved_puppet_and_shows_its_counts(window, tmp_path, errors):
    mesh = write_mesh(tmp_path / "blob.obj")
    assert window.open_file(mesh)
    assert errors == []
    assert window.puppet.hull is not None and len(window.puppet.hull.vertices) == 162
    assert window.puppet.inner_layer is not None
    assert "blob" in window.windowTitle()
    assert not window.isWindowModified()
    assert "162 vertices" in window.counts_label.text()
    inner = len(window.puppet.inner_layer.points)
    assert f"{inner} inner points" in window.counts_label.text()
    assert "0 bones" in window.counts_label.text()
    assert "not saved" in window.file_label.text()
    assert window.viewport.has_hull


def test_a_bad_file_shows_an_error_and_keeps_the_open_document(window, tmp_path, errors):
    good = write_mesh(tmp_path / "good.obj")
    assert window.open_file(good)
    before, title = window.puppet, window.windowTitle()
    junk = tmp_path / "broken.obj"
    junk.write_bytes(b"\x00\xff this is not a mesh \x00" * 20)
    assert not window.open_file(junk)
    assert len(errors) == 1
    dialog_title, text = errors[0]
    assert "broken.obj" in text and dialog_title
    assert window.puppet is before and window.windowTitle() == title
    assert window.source_path == good.resolve()
    assert [p.name for p in window.recent_files()] == ["good.obj"]  # the bad one is not kept


def test_a_missing_file_names_the_file(window, tmp_path, errors):
    assert not window.open_file(tmp_path / "nowhere.xml")
    assert len(errors) == 1 and "nowhere.xml" in errors[0][1] and "not found" in errors[0][1]
    assert window.puppet.hull is None


def test_recent_files_are_newest_first_capped_and_persisted(qtbot, tmp_path, temp_settings,
                                                            errors):
    first = MainWindow()
    qtbot.addWidget(first)
    meshes = [write_mesh(tmp_path / f"m{i}.obj", subdivisions=1) for i in range(10)]
    for mesh in meshes:
        assert first.open_file(mesh)
    assert first.open_file(meshes[3])  # reopening moves it to the top, no duplicate
    expected = [meshes[3], meshes[9], meshes[8], meshes[7], meshes[6], meshes[5], meshes[4],
                meshes[2]]
    assert first.recent_files() == [m.resolve() for m in expected]
    assert len(first.recent_files()) == app_settings.MAX_RECENT_FILES
    assert (temp_settings / f"{app_settings.APPLICATION}.ini").is_file()

    second = MainWindow()  # a new session reads the same list
    qtbot.addWidget(second)
    assert second.recent_files() == first.recent_files()
    second.recent_menu.aboutToShow.emit()
    entries = [a for a in second.recent_menu.actions() if a.objectName().startswith("recent")]
    assert [Path(a.data()) for a in entries] == second.recent_files()

    meshes[9].unlink()  # a file vanished: the menu drops it and says so
    second.recent_menu.aboutToShow.emit()
    assert meshes[9].resolve() not in second.recent_files()
    assert "m9.obj" in second.statusBar().currentMessage()
    entries = [a for a in second.recent_menu.actions() if a.objectName().startswith("recent")]
    assert entries[0].text().endswith("m3.obj")
    entries[0].trigger()  # still there: opens
    assert second.source_path == meshes[3].resolve()


def test_dropping_a_mesh_file_opens_it(window, qtbot, tmp_path, errors):
    mesh = write_mesh(tmp_path / "dropped.obj")
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(mesh))])
    enter = QDragEnterEvent(QPoint(50, 50), Qt.DropAction.CopyAction, mime,
                            Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, enter)
    assert enter.isAccepted()
    drop = QDropEvent(QPointF(50, 50), Qt.DropAction.CopyAction, mime,
                      Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, drop)
    qtbot.waitUntil(lambda: window.source_path == mesh.resolve(), timeout=10000)
    assert window.puppet.hull is not None and errors == []


def test_dropping_other_files_is_refused(window, tmp_path):
    text = tmp_path / "notes.txt"
    text.write_text("hello")
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(text))])
    enter = QDragEnterEvent(QPoint(5, 5), Qt.DropAction.CopyAction, mime,
                            Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, enter)
    assert not enter.isAccepted()


def test_edits_mark_the_document_modified_and_closing_asks(window, tmp_path, errors,
                                                          questions):
    assert window.open_file(write_mesh(tmp_path / "frog.obj"))
    assert questions == []
    window.puppet.notify("rig")  # a bare event is no edit: only the undo stack decides
    assert not window.isWindowModified()
    window.session.push(SetAttribute(window.puppet, "name", "Frog", topic="name"))
    assert window.isWindowModified() and window.windowTitle().startswith("Frog[*]")
    window.undo_action.trigger()
    assert not window.isWindowModified()  # back at the clean state: nothing to save
    window.redo_action.trigger()
    assert window.isWindowModified()
    assert window.open_file(write_mesh(tmp_path / "toad.obj"))  # asks first; "Discard"
    assert len(questions) == 1 and "Frog" in questions[0]
    assert not window.isWindowModified() and "toad" in window.windowTitle()


def test_saving_writes_the_puppet_and_clears_the_marker(window, tmp_path, errors):
    pytest.importorskip("app.model.io.puppet_xml")
    assert window.open_file(write_mesh(tmp_path / "frog.obj"))
    window.session.push(SetAttribute(window.puppet, "name", "Frog", topic="name"))
    assert window.isWindowModified()
    target = tmp_path / "out" / "frog"
    target.parent.mkdir()
    assert window.save_as(target), errors
    saved = target.with_suffix(".xml")
    assert saved.is_file() and not window.isWindowModified()
    assert window.recent_files()[0] == saved.resolve()
    reopened = MainWindow()
    assert reopened.open_file(saved, confirm=False)
    assert reopened.puppet.hull is not None
    reopened.close()
    reopened.deleteLater()


def menu_actions(window: MainWindow) -> list[QAction]:
    """Every action reachable from the menu bar, submenus included."""
    found: list[QAction] = []
    pending = list(window.menuBar().actions())
    while pending:
        action = pending.pop()
        if action.isSeparator():
            continue
        found.append(action)
        if action.menu() is not None:
            action.menu().aboutToShow.emit()
            pending.extend(action.menu().actions())
    return found


def test_every_action_and_menu_explains_itself(window):
    actions = menu_actions(window)
    assert len(actions) >= 40
    for action in actions:
        assert action.statusTip(), f"{action.text()!r} has no status tip"
        assert action.toolTip(), f"{action.text()!r} has no tooltip"
    names = {a.objectName() for a in actions}
    assert {"openAction", "saveAction", "saveAsAction", "quitAction", "frameAllAction",
            "aboutAction", "undoAction", "redoAction", "dataGloveDockToggleAction",
            "connectionMatrixDockToggleAction", "skinSimulationDockToggleAction",
            "kinematicModeAction", "hullLayerAction"} <= names


def test_window_geometry_is_remembered(qtbot):
    first = MainWindow()
    qtbot.addWidget(first)
    first.resize(1210, 790)  # pytest-xvfb's screen is 1600×1000 (pyproject)
    first.show()
    qtbot.waitExposed(first)
    first.close()
    second = MainWindow()
    qtbot.addWidget(second)
    assert (second.width(), second.height()) == (1210, 790)


# --- the studio entry point ------------------------------------------------------------------
def png_pixels(path: Path) -> np.ndarray:
    image = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB888)
    w, h = image.width(), image.height()
    raw = np.frombuffer(image.constBits(), np.uint8).reshape(h, image.bytesPerLine())
    return raw[:, : w * 3].reshape(h, w, 3).astype(np.int16)


@pytest.mark.gl
def test_screenshot_mode_writes_a_png_of_the_puppet(tmp_path):
    if probe_opengl() is not None:
        pytest.skip(f"no OpenGL 3.3 core context: {probe_opengl()}")
    from app.widgets.studio import run_studio

    mesh = write_mesh(tmp_path / "egg.obj", scale=(1.0, 1.4, 1.0))
    shot = tmp_path / "shot.png"
    assert run_studio(mesh, shot, size=(1280, 800)) == 0
    image = png_pixels(shot)
    assert image.shape[:2] == (800, 1280)
    # the egg shows in the main view and the three editing views: warm clay, not the
    # blue-grey background, the grid or the grey docks
    warm = (image[..., 0] - image[..., 2]) > 25
    assert 0.05 < warm.mean() < 0.5
    rows, cols = np.nonzero(warm)
    assert 0.25 * 1280 < np.median(cols) < 0.75 * 1280  # between the docks, not in them
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 200  # shaded, not a flat fill
    # the atomic save leaves no temporary file behind
    assert sorted(p.name for p in tmp_path.iterdir()) == ["egg.obj", "settings", "shot.png"]


def test_screenshot_mode_with_a_bad_file_exits_2_with_one_line(tmp_path, capsys):
    from app.widgets.studio import run_studio

    junk = tmp_path / "junk.obj"
    junk.write_bytes(b"\x00\x01 nonsense")
    shot = tmp_path / "shot.png"
    assert run_studio(junk, shot) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(str(junk)) and "Traceback" not in err[0]
    assert not shot.exists()


def test_cancelling_a_slow_open_keeps_the_open_document(window, tmp_path, errors, monkeypatch):
    assert window.open_file(write_mesh(tmp_path / "first.obj"))
    first = window.puppet
    monkeypatch.setattr("app.widgets.main_window.QProgressDialog.wasCanceled",
                        lambda self: True)  # the artist pressed Cancel as soon as it showed
    assert not window.open_file(write_mesh(tmp_path / "second.obj", subdivisions=3))
    assert window.puppet is first and errors == []
    assert "cancelled" in window.statusBar().currentMessage()


def test_saving_a_bundled_sample_asks_where_instead_of_writing_into_the_install_folder(
        window, tmp_path, monkeypatch, errors):
    from conftest import PUPPETS

    from app.model.io.puppet_xml import load_puppet

    sample = PUPPETS / "teddy.xml"
    before = sample.read_bytes()
    window.set_puppet(load_puppet(sample))
    window.session.push(SetAttribute(window.puppet.rig.bones[0], "name", "my teddy"))
    asked: list[str] = []

    def save_dialog(parent, title, start, *args, **kwargs):
        asked.append(start)
        return str(tmp_path / "my teddy.xml"), ""

    monkeypatch.setattr("app.widgets.main_window.QFileDialog.getSaveFileName", save_dialog)
    assert window.save()
    assert len(asked) == 1 and not Path(asked[0]).resolve().is_relative_to(PUPPETS.parent)
    assert Path(asked[0]).parent == Path.home()  # the test's own home (conftest)
    assert sample.read_bytes() == before and errors == []
    assert (tmp_path / "my teddy.xml").is_file()
    assert window.puppet.path == (tmp_path / "my teddy.xml").resolve()
    assert not window.isWindowModified()
    asked.clear()
    assert window.save()  # the user's own copy now: saved in place, no question
    assert asked == []
