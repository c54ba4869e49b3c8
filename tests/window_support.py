"""The studio window on the bundled frog, as the dock tests open it: a question about unsaved
changes is answered "Discard", so a test that changes the puppet never waits on a dialog."""

from __future__ import annotations

from conftest import PUPPETS
from PySide6.QtWidgets import QMessageBox

from app.model.io.puppet_xml import load_puppet
from app.model.puppet import Puppet
from app.widgets.main_window import MainWindow


def frog_window(qtbot, monkeypatch) -> MainWindow:
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    main = MainWindow()
    qtbot.addWidget(main)
    main.set_puppet(load_puppet(PUPPETS / "frog.xml"))
    return main


def studio_window(qtbot, puppet: Puppet) -> MainWindow:
    """The studio shown at 1600x1000 in the screen's corner on ``puppet``, as a user sees it,
    with no layout saved on close and no recovery offered."""
    window = MainWindow()
    window.save_layout_on_close = False
    window.offer_recovery_on_show = False
    qtbot.addWidget(window)
    window.resize(1600, 1000)
    window.move(0, 0)
    window.set_puppet(puppet)
    window.show()
    qtbot.waitExposed(window)
    return window
