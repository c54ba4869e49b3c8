"""Options → VMC Bone Map…: the dialog, where the map is kept, and the stream sending it."""

from __future__ import annotations

import threading

import pytest
from conftest import PUPPETS
from PySide6.QtWidgets import QDialog, QMessageBox

from app.model.io.puppet_xml import load_puppet
from app.widgets import app_settings
from app.widgets.vmc_bone_map import BoneMapDialog, load_bone_map, save_bone_map

PARTS = ["lower_lip_left", "lower_lip_middle", "upper_lip_middle"]


def test_the_dialog_offers_every_bone_and_refuses_one_bone_twice(qtbot):
    dialog = BoneMapDialog("frog", PARTS, {"lower_lip_middle": "Jaw"})
    qtbot.addWidget(dialog)
    combo = dialog.combos["upper_lip_middle"]
    assert combo.count() == 56 and combo.toolTip()  # "(none)" + 55 bones
    assert dialog.mapping() == {"lower_lip_middle": "Jaw"} and dialog.ok_button.isEnabled()
    combo.setCurrentIndex(combo.findData("Jaw"))
    assert not dialog.ok_button.isEnabled() and "Jaw" in dialog.problem.text()
    combo.setCurrentIndex(combo.findData("Head"))
    assert dialog.ok_button.isEnabled() and dialog.problem.text() == ""
    assert dialog.mapping() == {"lower_lip_middle": "Jaw", "upper_lip_middle": "Head"}


def test_maps_are_kept_per_puppet_in_the_settings():
    settings = app_settings.open_settings()
    assert load_bone_map(settings, "frog", PARTS) == {"lower_lip_middle": "Jaw"}  # suggested
    save_bone_map(settings, "frog", {"upper_lip_middle": "Head"})
    save_bone_map(settings, "other", {"lower_lip_left": "Jaw"})
    again = app_settings.open_settings()
    assert load_bone_map(again, "frog", PARTS) == {"upper_lip_middle": "Head"}
    assert load_bone_map(again, "other", PARTS) == {"lower_lip_left": "Jaw"}
    # a part the puppet no longer has is dropped; a cleared map stays cleared
    save_bone_map(again, "frog", {"gone": "Head"})
    assert load_bone_map(again, "frog", PARTS) == {}


def test_the_map_set_in_the_window_goes_out_as_bone_poses(qtbot, monkeypatch):
    from pythonosc.dispatcher import Dispatcher
    from pythonosc.osc_server import ThreadingOSCUDPServer

    from app.widgets.main_window import MainWindow

    pytest.importorskip("app.control.performance")
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)

    def choose(dialog: BoneMapDialog) -> int:  # the user picks a bone and presses OK
        combo = dialog.combos["upper_lip_middle"]
        combo.setCurrentIndex(combo.findData("Head"))
        return QDialog.DialogCode.Accepted

    monkeypatch.setattr(BoneMapDialog, "exec", choose)
    bones: list[str] = []
    dispatcher = Dispatcher()
    dispatcher.map("/VMC/Ext/Bone/Pos", lambda address, *args: bones.append(args[0]))
    # bound before anything is sent: datagrams wait in the socket until the thread reads
    server = ThreadingOSCUDPServer(("127.0.0.1", 0), dispatcher)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.01})
    thread.start()
    window = MainWindow()
    qtbot.addWidget(window)
    try:
        window.settings.setValue(app_settings.LIVE_OUT_PORT, server.server_address[1])
        window.set_puppet(load_puppet(PUPPETS / "frog.xml"))
        assert window.vmc_bone_map_action.toolTip()
        window.vmc_bone_map_action.trigger()
        stored = load_bone_map(window.settings, window.puppet.name, PARTS)
        assert stored == {"lower_lip_middle": "Jaw", "upper_lip_middle": "Head"}
        window.live_out_action.setChecked(True)
        assert window.start_performance("simulated:talk")
        qtbot.waitUntil(lambda: bones.count("Head") >= 3 and bones.count("Jaw") >= 3,
                        timeout=40000)
        assert set(bones) == {"Head", "Jaw"}
    finally:
        window.stop_performance()
        window.live_out_action.setChecked(False)
        server.shutdown()
        server.server_close()
        thread.join(timeout=2)
