"""The studio window on the bundled frog, as the dock tests open it: a question about unsaved
changes is answered "Discard", so a test that changes the puppet never waits on a dialog."""

from __future__ import annotations

from conftest import PUPPETS
from PySide6.QtWidgets import QMessageBox

from app.model.io.puppet_xml import load_puppet
from app.widgets.main_window import MainWindow


def frog_window(qtbot, monkeypatch) -> MainWindow:
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    main = MainWindow()
    qtbot.addWidget(main)
    main.set_puppet(load_puppet(PUPPETS / "frog.xml"))
    return main
