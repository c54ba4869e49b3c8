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
from app.widgets.workspaces import Workspace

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
    window.set_workspace(Workspace.PERFORM)  # the Timeline is a Perform dock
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


def test_exporting_the_same_take_again_simulates_nothing(window, monkeypatch, tmp_path,
                                                         dialogs):
    """The bake is made once: a second export of the take (another format, or the same
    again) reuses it, and writes the same file."""
    import app.takes.bake as bake_module
    from app.widgets.take_jobs import EXPORT_BAKES

    EXPORT_BAKES.clear()
    first, second = tmp_path / "one.bvh", tmp_path / "two.bvh"
    _accept_export(monkeypatch, first, "bvh")
    window.export_action.trigger()
    hits = EXPORT_BAKES.hits
    bakes = []
    real = bake_module.bake_take
    monkeypatch.setattr(bake_module, "bake_take", lambda *a, **k: bakes.append(1) or real(*a, **k))
    _accept_export(monkeypatch, second, "bvh")
    window.export_action.trigger()
    assert dialogs == [] and bakes == [] and EXPORT_BAKES.hits == hits + 1
    assert second.read_bytes() == first.read_bytes()


def test_an_export_ends_with_a_message_that_shows_its_folder(window, qtbot, monkeypatch,
                                                             tmp_path, dialogs):
    """Issue 16: the export says it is done, and "Show in Folder" opens the folder the file
    is in (the desktop's file manager is not launched here: its URL is caught)."""
    from PySide6.QtWidgets import QPushButton

    opened = []
    monkeypatch.setattr("app.widgets.export_notice.QDesktopServices.openUrl",
                        lambda url: opened.append(url) or True)
    out = tmp_path / "exports" / "frog-talk.bvh"
    out.parent.mkdir()
    _accept_export(monkeypatch, out, "bvh")
    window.export_action.trigger()
    assert dialogs == [] and out.is_file()
    box = window.findChild(QMessageBox, "exportDoneMessage")
    assert box is not None and box.isVisible() and not box.isModal()
    assert "frog-talk.bvh" in box.text() and str(out.parent) in box.informativeText()
    button = box.findChild(QPushButton, "showInFolderButton")
    assert button is not None and button.toolTip()
    button.click()
    assert len(opened) == 1 and opened[0].isLocalFile()
    assert Path(opened[0].toLocalFile()) == out.parent


def test_an_mp4_export_renders_while_the_take_is_baked(window, monkeypatch, tmp_path,
                                                       dialogs):
    """Issue 16: the studio's MP4 is rendered frame by frame as the bake thread hands the
    frames over (the render starts before the bake has finished) and has every frame."""
    import imageio.v2 as imageio

    import app.widgets.video_export as video_export
    from app.takes.bake import BakeStream
    from app.widgets.take_jobs import EXPORT_BAKES

    EXPORT_BAKES.clear()  # a kept bake would be handed over finished
    out = tmp_path / "frog-talk.mp4"
    _accept_export(monkeypatch, out, "mp4")
    real_size = ExportDialog.options

    def small(self):
        self.width_spin.setValue(160)
        self.height_spin.setValue(90)
        return real_size(self)

    monkeypatch.setattr(ExportDialog, "options", small)
    first_frame: list[tuple[int, int]] = []  # (frames baked, of all) when frame 0 was drawn
    real_export = video_export.export_video

    def watching(path, puppet, bake, *args, **kwargs):
        assert isinstance(bake, BakeStream)
        bake.wait(0, 120.0)
        first_frame.append((bake.ready, bake.frame_count))
        return real_export(path, puppet, bake, *args, **kwargs)

    monkeypatch.setattr(video_export, "export_video", watching)
    window.export_action.trigger()
    assert dialogs == [] and out.is_file()
    assert first_frame and first_frame[0][0] < first_frame[0][1]  # the bake was under way
    reader = imageio.get_reader(out)
    assert reader.count_frames() == 30 and reader.get_meta_data()["size"] == (160, 90)
    reader.close()
    assert len(EXPORT_BAKES) == 1  # the finished bake is kept for the next export


def test_cancel_mid_export_leaves_no_file(window, qtbot, monkeypatch, tmp_path, dialogs):
    from app.widgets.take_jobs import EXPORT_BAKES

    EXPORT_BAKES.clear()  # a bake kept from another test would leave nothing to cancel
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


def _talk_take(seconds: float):
    """A take of the simulated glove talking, made without simulating anything (the dock's
    bake is the only simulation)."""
    from app.control.performance import ClockedSimulatedGlove
    from app.takes.take import PerformanceTake

    glove = ClockedSimulatedGlove("talk")
    glove.open()
    frames = [glove.read() for _ in range(round(seconds * 120))]
    glove.close()
    return PerformanceTake.from_device_frames(frames, 120.0, name="long")


def test_a_baked_10_s_take_plays_in_10_s_and_is_baked_once(window, qtbot):
    """Issue 16: playback from baked frames at real time, baked once, re-baked only when an
    edit changes what the simulation sees."""
    from app.model.edits import SetAttribute
    from app.model.events import Topic

    dock = window.timeline_dock
    dock.add_take(_talk_take(10.0))
    assert dock.selected_name() == "long"
    qtbot.waitUntil(lambda: dock.frames is not None and dock.frames.complete, timeout=600000)
    baked = dock.frames
    assert baked.complete and dock.clock.duration == pytest.approx(10.0)
    seen: list[tuple[float, float]] = []  # (monotonic wall, clock time) at every move
    dock.clock.listeners.append(lambda t: seen.append((time.monotonic(), t)))
    started = time.monotonic()
    dock.play()
    qtbot.waitUntil(lambda: not dock.playing, timeout=30000)
    walls = np.array([w for w, _ in seen]) - started
    times = np.array([t for _, t in seen])
    # the clock keeps real time all along (a playback that re-simulated or buffered would
    # fall behind): within 2 % of 10 s at every frame the timeline showed ...
    running = times < 10.0
    assert running.sum() >= 5
    assert np.abs(times[running] - walls[running]).max() <= 0.2, (walls, times)
    # ... and it ends at 10 s of take, 10 s +- 2 % after it started: never before 9.8 s, and
    # at the first display tick after the clock ran out — the tick before it came no later
    # than 10.2 s (a shared machine may stall the GUI for a while before that last tick; the
    # clock itself counts wall time and does not drift)
    assert times[-1] == pytest.approx(10.0) and walls[-1] >= 9.8, walls[-3:]
    assert times[-2] < 10.0 and walls[-2] <= 10.2, walls[-3:]
    assert not dock.playing

    # going to another take and back, or an edit the simulation does not see: no re-bake
    hits = dock.bake_cache.hits
    dock.select("talk")
    qtbot.waitUntil(lambda: dock.frames.complete, timeout=60000)
    dock.select("long")
    assert dock.frames is baked and dock.bake_cache.hits > hits  # nothing re-simulated
    window.session.push(SetAttribute(window.puppet, "name", "renamed frog", topic=Topic.NAME))
    qtbot.wait(2 * 400 + 100)
    assert dock.frames is baked
    # a skin edit changes the hull: the take is baked again
    skin = window.puppet.skin
    window.session.push(SetAttribute(skin, "spring_constant", skin.spring_constant * 2,
                                     topic=Topic.SKIN))
    qtbot.waitUntil(lambda: dock.frames is not baked, timeout=5000)
    assert dock.frames.key != baked.key


def _resources_status() -> set[str]:
    import subprocess

    from conftest import REPO

    result = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all", "--",
                             "resources"], cwd=REPO, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    return set(result.stdout.splitlines())


def test_recording_the_bundled_frog_writes_nothing_into_the_install_folder(window, qtbot):
    """Issue 16: a take of a bundled puppet goes to the user's data folder; ``git status``
    shows nothing new under resources/ after recording in the studio."""
    import os

    before = _resources_status()
    assert window.open_file(PUPPETS / "frog.xml", confirm=False)
    dock = window.timeline_dock
    data = Path(os.environ["XDG_DATA_HOME"]) / "puppet-studio"  # conftest: in tmp
    assert dock.library is not None and dock.library.folder.is_relative_to(data)
    dock.countdown_spin.setValue(0.1)
    assert window.start_performance("simulated:talk")
    dock.record_button.click()
    qtbot.waitUntil(lambda: dock._recording.state == RecordState.RECORDING, timeout=20000)
    qtbot.wait(500)
    name = dock.stop_recording()
    window.stop_performance()
    assert name is not None and (dock.library.folder / f"{name}.pstake").is_file()
    assert not (PUPPETS / "frog.takes").exists()
    assert _resources_status() == before


def test_perform_and_export_from_the_cli_write_nothing_into_the_install_folder(tmp_path):
    from test_cli_no_display import run_cli

    before = _resources_status()
    take = tmp_path / "talk.take"
    done = run_cli("perform", PUPPETS / "frog.xml", "--seconds", "0.3", "--record", take)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "talk.bvh"
    done = run_cli("export", PUPPETS / "frog.xml", "--take", take, "--out", out)
    assert done.returncode == 0, done.stderr
    assert take.is_file() and out.is_file()
    assert _resources_status() == before
