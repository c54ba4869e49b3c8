"""Autosave and the recovery offer after a crash."""

from __future__ import annotations

from conftest import PUPPETS
from PySide6.QtWidgets import QMessageBox

from app.model.edits import SetAttribute
from app.model.io.puppet_xml import load_puppet
from app.widgets import app_settings
from app.widgets.main_window import MainWindow
from app.widgets.recovery import RECOVERY_FOLDER, Recovery, pending_recovery
from app.widgets.session import StudioSession


def crashed_session(folder) -> None:
    """A session edits the frog, autosaves, and dies without closing."""
    session = StudioSession(load_puppet(PUPPETS / "frog.xml"))
    recovery = Recovery(session, folder, interval_s=0)
    recovery.source = PUPPETS / "frog.xml"
    assert not recovery.autosave_if_modified()  # nothing to save yet
    session.push(SetAttribute(session.puppet, "name", "Crashed Frog", topic="name"))
    assert recovery.autosave_if_modified()
    recovery.stop()  # the process "ends": no clean close, the files stay


def recovery_folder() -> object:
    return app_settings.settings_directory(app_settings.open_settings()) / RECOVERY_FOLDER


def test_after_a_crash_the_studio_offers_the_autosaved_work(qtbot, monkeypatch):
    folder = recovery_folder()
    crashed_session(folder)
    pending = pending_recovery(folder)
    assert pending is not None and pending.name == "Crashed Frog"
    asked = []

    def question(parent, title, text, *args, **kwargs):
        asked.append(text)
        return QMessageBox.StandardButton.Yes

    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question", question)
    window = MainWindow()
    qtbot.addWidget(window)
    assert window.offer_recovery()
    assert "Crashed Frog" in asked[0]
    assert window.puppet.name == "Crashed Frog"
    assert window.puppet.hull is not None and len(window.puppet.rig.bones) == 6
    assert window.isWindowModified()  # recovered work is unsaved until saved
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    window.close()
    assert pending_recovery(folder) is None  # a clean close leaves nothing to recover


def test_declining_removes_the_recovery_and_a_clean_close_offers_nothing(qtbot, monkeypatch):
    folder = recovery_folder()
    crashed_session(folder)
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    window = MainWindow()
    qtbot.addWidget(window)
    assert not window.offer_recovery()
    assert pending_recovery(folder) is None and window.puppet.hull is None


def test_autosave_runs_on_its_timer_only_while_modified(qtbot):
    folder = recovery_folder()
    session = StudioSession(load_puppet(PUPPETS / "frog.xml"))
    recovery = Recovery(session, folder, interval_s=0.05)
    try:
        qtbot.wait(150)
        assert pending_recovery(folder) is None
        session.push(SetAttribute(session.puppet, "name", "Edited", topic="name"))
        with qtbot.waitSignal(recovery.autosaved, timeout=3000):
            pass
        assert load_puppet(pending_recovery(folder).puppet_file).name == "Edited"
        assert session.puppet.path == PUPPETS / "frog.xml" or session.puppet.path is not None
    finally:
        recovery.stop()
        recovery.discard()
