"""The whole studio window: the dock layout survives a restart, and performing the frog with
the simulated glove's `talk` script moves its mouth and the Data Glove bars."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUPPETS
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QMessageBox

from app.model.io.puppet_xml import load_puppet
from app.widgets.main_window import MainWindow
from app.widgets.workspaces import Workspace


@pytest.fixture(autouse=True)
def no_questions(monkeypatch):
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)


def test_the_dock_layout_survives_a_restart(qtbot):
    first = MainWindow()
    qtbot.addWidget(first)
    first.resize(780, 560)
    first.show()
    qtbot.waitExposed(first)
    skin = first.docks["skinSimulationDock"]
    first.removeDockWidget(skin)
    first.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, skin)
    skin.show()
    first.docks["expressionsDock"].hide()
    first.close()

    second = MainWindow()
    qtbot.addWidget(second)
    second.show()
    qtbot.waitExposed(second)
    assert second.dockWidgetArea(second.docks["skinSimulationDock"]) == \
        Qt.DockWidgetArea.LeftDockWidgetArea
    assert not second.docks["expressionsDock"].isVisible()
    # the Rig workspace (the first start's): the skeleton shows, the glove is Perform's
    assert second.docks["skeletonDock"].isVisibleTo(second)
    assert not second.docks["dataGloveDock"].isVisibleTo(second)
    second.reset_layout()
    assert second.dockWidgetArea(second.docks["skinSimulationDock"]) == \
        Qt.DockWidgetArea.RightDockWidgetArea


def test_performing_the_frog_with_the_talk_script_moves_its_mouth_and_the_bars(qtbot):
    pytest.importorskip("app.control.performance")
    window = MainWindow()
    qtbot.addWidget(window)
    frog = load_puppet(PUPPETS / "frog.xml")
    window.set_puppet(frog)
    window.set_workspace(Workspace.PERFORM)  # where the Data Glove dock and its bars are
    window.show()
    frames = []
    assert window.start_performance("simulated:talk")
    try:
        assert window.pipeline is not None
        window.pipeline.snapshot_ready.connect(frames.append)
        # Shown frames, not computed ones: the view shows only the newest, so a slow machine
        # (software OpenGL drawing four views under load: about one a second) shows few of
        # them, each a later moment of the script. A dozen span seconds of talking.
        qtbot.waitUntil(lambda: len(frames) >= 8, timeout=60000)
        bars = window.glove_dock.bar_heights()
        qtbot.waitUntil(lambda: len(frames) >= 14, timeout=60000)
        later = window.glove_dock.bar_heights()
        assert "Latency" in window.latency_label.text()
    finally:
        window.stop_performance()
    assert not window.performing and not window.latency_label.isVisible()
    assert not np.allclose(bars[0], later[0])  # the raw bars moved
    hulls = np.array([f.hull_vertices for f in frames[5:] if f.hull_vertices is not None])
    motion = np.ptp(hulls, axis=0).max(axis=1)  # per vertex: how far it travelled
    assert motion.max() > 1e-3  # the mouth region moves...
    # ...while the body stays put: a share of the surface, not of the vertices (the lips'
    # fine grid holds many small vertices, the body few large ones); the upper jaw is most of
    # the frog's head, so the still part is the body below
    v, f = frog.hull.vertices, frog.hull.faces
    face_area = np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)
    area = np.bincount(f.ravel(), np.repeat(face_area / 3.0, 3), minlength=len(v))
    still = motion < 0.03 * motion.max()  # moves under 3 % of what the mouth does
    assert area[still].sum() / area.sum() > 0.1  # 0.18 measured on the bundled frog


def test_streaming_sends_the_performance_over_vmc_osc(qtbot):
    import threading

    from pythonosc.dispatcher import Dispatcher
    from pythonosc.osc_server import ThreadingOSCUDPServer

    from app.widgets import app_settings

    got: list[str] = []
    dispatcher = Dispatcher()
    dispatcher.set_default_handler(lambda address, *args: got.append(address))
    server = ThreadingOSCUDPServer(("127.0.0.1", 0), dispatcher)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.01})
    thread.start()
    window = MainWindow()
    qtbot.addWidget(window)
    try:
        window.settings.setValue(app_settings.LIVE_OUT_PORT, server.server_address[1])
        window.set_puppet(load_puppet(PUPPETS / "frog.xml"))
        window.live_out_action.trigger()  # Options → Stream over VMC/OSC: on
        assert window.start_performance("simulated:talk")
        qtbot.waitUntil(lambda: got.count("/VMC/Ext/Blend/Apply") >= 10, timeout=40000)
        window.live_out_action.trigger()  # ... and off again
        qtbot.wait(200)
        sent = got.count("/VMC/Ext/Blend/Apply")
        qtbot.wait(300)
        assert got.count("/VMC/Ext/Blend/Apply") <= sent + 1  # streaming really stopped
        assert "/puppet/blend/mouth" in got
    finally:
        window.stop_performance()
        server.shutdown()
        server.server_close()
        thread.join(timeout=2)
