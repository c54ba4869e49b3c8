"""The frame worker: snapshots arrive rate-limited on the GUI thread, they are immutable, and
stopping leaves no thread running."""

from __future__ import annotations

import dataclasses
import threading

import numpy as np
import pytest
from PySide6.QtCore import QThread

from app.control.live_session import CaptureRest, GloveOnly, LiveSession
from app.control.performance import PerformanceConfig
from app.devices.simulated import SimulatedGlove
from app.model.glove_profile import GloveProfile
from app.model.puppet import Puppet
from app.widgets.worker import FrameSnapshot, PipelineThread, frozen


def snapshot(index: int, vertices: np.ndarray) -> FrameSnapshot:
    """A snapshot with only its index and vertices meaning anything."""
    snap = GloveOnly(PerformanceConfig(), GloveProfile()).step(None)
    return dataclasses.replace(snap, index=index, vertices=vertices)


@pytest.fixture(autouse=True)
def no_thread_left():
    """Fails a test that leaves a glove reader or the pipeline thread running."""
    before = {t.ident for t in threading.enumerate()}
    yield
    left = [t.name for t in threading.enumerate() if t.ident not in before and t.is_alive()
            and not isinstance(t, threading._DummyThread)]  # QThreads are checked apart
    assert not left, f"threads left running: {left}"


class CountingSource:
    def __init__(self) -> None:
        self.steps = 0
        self.closed = False
        self.thread: QThread | None = None

    def tick(self) -> FrameSnapshot:
        self.steps += 1
        self.thread = QThread.currentThread()
        return snapshot(self.steps, frozen(np.full((4, 3), self.steps)))

    def close(self) -> None:
        self.closed = True


def test_snapshots_come_from_the_worker_thread_rate_limited(qtbot):
    source = CountingSource()
    pipeline = PipelineThread(source, rate_hz=200, display_hz=20)
    shown: list[FrameSnapshot] = []
    pipeline.snapshot_ready.connect(shown.append)
    pipeline.start()
    try:
        qtbot.waitUntil(lambda: len(shown) >= 5, timeout=5000)
    finally:
        assert pipeline.stop()
    assert source.closed and not pipeline.running
    assert source.thread is not None and source.thread is not QThread.currentThread()
    # the GUI saw fewer frames than were computed: old ones were dropped, never queued
    assert pipeline.frames_received > len(shown) * 2
    seqs = [s.index for s in shown]
    assert seqs == sorted(set(seqs))
    with pytest.raises(ValueError):
        shown[-1].hull_vertices[0, 0] = 1.0  # read-only: neither thread can change it
    p50, p99 = pipeline.latency()
    assert 0 <= p50 <= p99


def test_a_failing_pipeline_reports_and_stops_cleanly(qtbot):
    class Broken(CountingSource):
        def tick(self):
            raise RuntimeError("kaboom")

    pipeline = PipelineThread(Broken(), rate_hz=100)
    with qtbot.waitSignal(pipeline.failed, timeout=5000) as blocker:
        pipeline.start()
    assert "kaboom" in blocker.args[0]
    assert pipeline.stop()


def test_the_simulated_glove_gives_moving_calibrated_readouts(qtbot):
    glove = LiveSession(Puppet(), SimulatedGlove("talk"), glove_only=True)
    pipeline = PipelineThread(glove, rate_hz=120, display_hz=30)
    readouts = []
    pipeline.snapshot_ready.connect(lambda s: readouts.append(s.glove))
    pipeline.start()
    try:
        qtbot.waitUntil(lambda: len(readouts) >= 12, timeout=8000)
        glove.submit(CaptureRest()).done.result(timeout=5)
    finally:
        assert pipeline.stop()
    raws = np.array([r.raw for r in readouts])
    assert np.ptp(raws[:, 1]) > 0.02  # the index finger talks
    assert glove.profile_copy.fingers[1].rest > 0  # captured from the recent samples
    assert not glove.reader.worker.running
