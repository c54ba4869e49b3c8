"""The Timeline dock and File → Export as a user meets them: the puppet's takes are listed,
Play moves the main view through the re-simulated take, the slider scrubs, Record takes a
take from the simulated glove (slow motion plays back faster than it was acted), and an
export from the menu writes a file that re-reads — or, cancelled, nothing at all."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QDialog, QMenu, QMessageBox, QProgressDialog
from takes_support import PUPPETS, recorded_take

from app.model.io.puppet_xml import load_puppet
from app.takes.take import RecordState, TakeLibrary
from app.widgets.export_dialog import ExportDialog
from app.widgets.main_window import MainWindow

JOB_THREADS = ("take playback", "take export")


@pytest.fixture
def dialogs(monkeypatch) -> list[tuple[str, str]]:
    """No modal dialog ever blocks: questions are answered Discard, errors are collected."""
    seen: list[tuple[str, str]] = []
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    for module in ("main_window", "export_dialog"):
        for kind in ("critical", "warning", "information"):
            monkeypatch.setattr(f"app.widgets.{module}.QMessageBox.{kind}",
                                lambda parent, title, text, *a, **k: seen.append((title, text)))
    return seen


@pytest.fixture
def frog_file(tmp_path: Path) -> Path:
    """Where the frog "lives" for this test: its takes folder is in tmp_path."""
    return tmp_path / "frog.xml"


@pytest.fixture
def window(qtbot, dialogs, frog_file):
    take, _ = recorded_take(1.0)
    library = TakeLibrary(frog_file)
    library.save(take, "talk")
    main = MainWindow()
    main.save_layout_on_close = False
    main.offer_recovery_on_show = False
    qtbot.addWidget(main)
    puppet = load_puppet(PUPPETS / "frog.xml")
    puppet.path = frog_file
    main.set_puppet(puppet)
    main.show()
    qtbot.waitExposed(main)
    yield main
    main.close()
    assert not main.performing
    alive = [t.name for t in threading.enumerate() if t.name in JOB_THREADS and t.is_alive()]
    assert alive == [], alive


def wait_simulated(qtbot, dock, timeout=30000) -> None:
    qtbot.waitUntil(lambda: dock.frames is not None
                    and dock.frames.ready_ticks() == dock.frames.ticks, timeout=timeout)


def shown(window) -> np.ndarray:
    return np.array(window.main_view.scene_view.hub.hull_vertices())


def test_the_dock_lists_the_puppets_takes_and_says_where_they_are_kept(window, frog_file,
                                                                      tmp_path, dialogs):
    dock = window.timeline_dock
    assert window.findChild(type(dock), "timelineDock") is dock
    assert dock.toggleViewAction() in window.findChild(QMenu, "viewMenu").actions()
    assert dock.isVisible()
    assert dock.take_names() == ["talk"]
    assert "talk · 1.0 s" in dock.take_list.item(0).text()
    assert "frog.takes" in dock.storage_label.text()
    TakeLibrary(frog_file).save(recorded_take(1.0)[0], "second")
    again = load_puppet(PUPPETS / "frog.xml")
    again.path = frog_file
    window.set_puppet(again)
    assert dock.take_names() == ["second", "talk"]

    new = load_puppet(PUPPETS / "frog.xml")
    new.path = None  # a puppet made from a mesh: no file yet
    window.set_puppet(new)
    assert dock.take_names() == []
    assert "memory" in dock.storage_label.text()
    name = dock.add_take(recorded_take(1.0)[0])
    assert "not saved" in dock.take_list.currentItem().text()
    assert window.save_as(tmp_path / "newfrog.xml"), dialogs
    assert (tmp_path / "newfrog.takes" / f"{name}.pstake").is_file()
    assert "not saved" not in dock.take_list.currentItem().text()


def test_play_moves_the_main_view_through_the_recorded_performance(window, qtbot):
    dock = window.timeline_dock
    _, live = recorded_take(1.0)
    wait_simulated(qtbot, dock)
    first = shown(window).copy()  # tick 0 of the take
    dock.play_button.click()
    assert dock.playing
    started = time.monotonic()
    qtbot.waitUntil(lambda: dock.clock.time > 0.4, timeout=5000)
    dock.pause()
    elapsed = time.monotonic() - started
    assert dock.clock.time <= elapsed + 0.1  # real-time pace, not as fast as possible
    tick = dock.clock.tick
    view = shown(window)
    assert not np.allclose(view, first, atol=1e-4)  # the mouth moved
    # what is shown is what the glove made live at that tick (re-simulated exactly)
    frame = tick // dock.frames.stride * dock.frames.stride
    np.testing.assert_allclose(view, live[frame], atol=1e-5)
    assert dock.play_button.text() == "Play"


def test_the_slider_scrubs_and_loop_wraps_around(window, qtbot):
    dock = window.timeline_dock
    _, live = recorded_take(1.0)
    wait_simulated(qtbot, dock)
    dock.slider.setValue(60)
    assert dock.clock.tick == 60 and abs(dock.clock.time - 0.5) < 1e-9
    np.testing.assert_allclose(shown(window), live[60], atol=1e-5)
    assert dock.time_label.text().startswith("0.50 /")
    dock.slider.setValue(10)
    np.testing.assert_allclose(shown(window), live[10], atol=1e-5)
    dock.loop_check.setChecked(True)
    dock.seek(dock.clock.duration - 0.05)
    dock.play()
    qtbot.waitUntil(lambda: dock.clock.time < 0.5, timeout=5000)  # wrapped to the start
    assert dock.playing
    dock.pause()


def test_recording_half_speed_from_the_simulated_glove_makes_a_take_half_as_long(window,
                                                                               qtbot):
    dock = window.timeline_dock
    dock.countdown_spin.setValue(0.3)
    dock.set_slow_motion(2)
    assert window.start_performance("simulated:talk")
    dock.record_button.click()
    assert dock.recording
    assert dock.record_label.text().startswith("Recording in")
    qtbot.waitUntil(lambda: dock._recording.state == RecordState.RECORDING, timeout=10000)
    qtbot.waitUntil(lambda: dock.record_label.text().startswith("● Recording"), timeout=2000)
    qtbot.wait(1000)
    ticks = len(dock._recording._schedule) - dock._recording._preroll
    dock.record_button.click()
    assert not dock.recording
    window.stop_performance()
    names = dock.take_names()
    assert len(names) == 2
    new = next(n for n in names if n != "talk")
    take = dock.takes[new]
    assert take.speed == 0.5
    rate = take.rate
    # half speed: every two recorded ticks make one tick of take time, so the take plays back
    # in half the time it was acted (counted in the worker's ticks, not the wall clock, which
    # a shared machine stretches either way)
    assert take.duration == pytest.approx(ticks / rate * 0.5, abs=0.02)
    assert take.duration > 0.1
    assert (TakeLibrary(window.puppet.path).path(new)).is_file()
    assert dock.selected_name() == new
    wait_simulated(qtbot, dock)
    assert dock.clock.duration == pytest.approx(take.duration)


def _accept_export(monkeypatch, path: Path, kind: str = "glb") -> None:
    def exec_(self):
        self.format_combo.setCurrentIndex(self.format_combo.findData(kind))
        self.path_edit.setText(str(path))
        self.fps_spin.setValue(30.0)
        return QDialog.DialogCode.Accepted

    monkeypatch.setattr(ExportDialog, "exec", exec_)


def test_file_export_writes_a_glb_that_re_reads(window, qtbot, monkeypatch, tmp_path, dialogs):
    import pygltflib

    out = tmp_path / "frog-talk.glb"
    _accept_export(monkeypatch, out)
    window.export_action.trigger()
    assert dialogs == []
    assert out.is_file()
    gltf = pygltflib.GLTF2().load(str(out))
    hull = gltf.meshes[0]
    # 1 s at 30 fps: 30 keyframes of the morph basis' weights
    assert gltf.animations[0].extras["frames"] == 30 and hull.primitives[0].targets
    assert gltf.animations and "Exported frog-talk.glb" in window.statusBar().currentMessage()


def test_cancel_mid_export_leaves_no_file(window, qtbot, monkeypatch, tmp_path, dialogs):
    out = tmp_path / "cancelled.glb"
    _accept_export(monkeypatch, out)
    seen = []

    def cancel_when_under_way() -> None:
        dialog = window.findChild(QProgressDialog, "exportProgressDialog")
        if dialog is not None and 0 < dialog.value() < dialog.maximum():
            seen.append(dialog.value())
            dialog.cancel()
        else:
            QTimer.singleShot(20, cancel_when_under_way)

    QTimer.singleShot(20, cancel_when_under_way)
    window.export_action.trigger()
    assert seen, "the export finished before it could be cancelled"
    assert dialogs == []
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir() if "cancelled" in p.name] == []


def test_an_export_into_a_missing_folder_names_the_file(window, monkeypatch, tmp_path,
                                                        dialogs):
    out = tmp_path / "nowhere" / "frog.bvh"
    _accept_export(monkeypatch, out, "bvh")
    window.export_action.trigger()
    assert len(dialogs) == 1 and "frog.bvh" in dialogs[0][1]
    assert not out.exists()
