"""The frame worker: a ``QThread`` running the frame pipeline at a fixed rate (ARCHITECTURE
"One frame, one direction"). Each tick asks a *frame source* for the next frame and emits an
immutable :class:`FrameSnapshot`; the GUI side (:class:`PipelineThread`) keeps only the newest
one and hands it to the views at display rate, so a slow repaint never queues frames up and a
slow frame never blocks the GUI.

A frame source is any object with ``step() -> FrameSnapshot | None`` and ``close()``; the
studio uses :class:`GloveInput` (device → One Euro filter → calibration, for the Data Glove
dock) wrapped with the performance pipeline when there is one.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Protocol

import numpy as np
from PySide6.QtCore import QObject, Qt, QThread, QTimer, Signal, Slot

from app.devices.base import DeviceStatus, GloveDevice
from app.devices.calibration import Calibrator
from app.devices.frame import GloveFrame
from app.devices.one_euro import FilterSettings, GloveFilter
from app.devices.worker import DeviceWorker
from app.model.glove_profile import GloveProfile

CAPTURE_SECONDS = 0.5  # how much recent input a "capture rest" averages over
LATENCY_WINDOW = 240  # frames the p50/p99 readout is computed over (2 s at 120 Hz)


@dataclass(frozen=True, slots=True)
class GloveReadout:
    """What the Data Glove dock shows for one frame: per finger the filtered device bend
    (before calibration), the calibrated one, and the calibration (rest, range)."""

    identity: str
    status: DeviceStatus
    raw: tuple[float, ...]
    calibrated: tuple[float, ...]
    rest: tuple[float, ...]
    minimum: tuple[float, ...]
    maximum: tuple[float, ...]
    filter_lag: float  # seconds the filter adds right now (the slowest finger)


@dataclass(frozen=True, slots=True)
class FrameSnapshot:
    """One finished frame. Arrays are read-only copies: the GUI may keep them."""

    seq: int
    time: float  # time.monotonic() when the frame was finished
    glove: GloveReadout | None = None
    hull_vertices: np.ndarray | None = None
    normals: np.ndarray | None = None
    compute_seconds: float = 0.0  # how long the pipeline took for this frame
    latency_seconds: float = 0.0  # device sample → finished frame
    performance: object | None = None  # app.control.performance.FrameSnapshot, if performing


def frozen(array: np.ndarray | None) -> np.ndarray | None:
    """A read-only copy, so neither thread can change what the other holds."""
    if array is None:
        return None
    out = np.array(array, copy=True)
    out.flags.writeable = False
    return out


class FrameSource(Protocol):
    def step(self) -> FrameSnapshot | None: ...

    def close(self) -> None: ...


class GloveInput:
    """device → filter → calibration, thread-safe. The device is read on its own thread by
    :class:`DeviceWorker`; :meth:`step` (worker thread) takes the newest sample; the capture
    methods (GUI thread) average the recent samples under the same lock."""

    def __init__(self, device: GloveDevice, profile: GloveProfile | None = None,
                 filter_settings: FilterSettings | None = None) -> None:
        self.device = device
        self.reader = DeviceWorker(device)
        self.filter = GloveFilter(filter_settings)
        self.calibrator = Calibrator(profile or GloveProfile(device=device.identity))
        self.lock = threading.RLock()  # also held by PerformanceSource around a frame
        self._lock = self.lock
        self._recent: deque[GloveFrame] = deque()
        self._seen = 0
        self._last_filtered: GloveFrame | None = None
        self._last_calibrated: GloveFrame | None = None
        self.reader.start()

    @property
    def identity(self) -> str:
        return self.device.identity

    def next_frames(self) -> tuple[GloveFrame, GloveFrame] | None:
        """(filtered, calibrated) for the newest sample, or the last pair when none is new."""
        count = self.reader.frame_count
        frame = self.reader.latest()
        with self._lock:
            if frame is not None and count != self._seen:
                self._seen = count
                filtered = self.filter.apply(frame)
                self._recent.append(filtered)
                while self._recent and filtered.t - self._recent[0].t > CAPTURE_SECONDS:
                    self._recent.popleft()
                self._last_filtered = filtered
                self._last_calibrated = self.calibrator.apply(filtered)
            if self._last_filtered is None or self._last_calibrated is None:
                return None
            return self._last_filtered, self._last_calibrated

    def readout(self) -> GloveReadout | None:
        frames = self.next_frames()
        if frames is None:
            return GloveReadout(self.identity, self.reader.status, (0.0,) * 5, (0.0,) * 5,
                                *self._calibration(), 0.0)
        filtered, calibrated = frames
        with self._lock:
            lag = max(self.filter.lag().values(), default=0.0)
        return GloveReadout(self.identity, self.reader.status, filtered.bend_norm,
                            calibrated.bend_norm, *self._calibration(), lag)

    def _calibration(self) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        with self._lock:
            fingers = self.calibrator.profile.fingers
            return (tuple(f.rest for f in fingers), tuple(f.minimum for f in fingers),
                    tuple(f.maximum for f in fingers))

    def step(self) -> FrameSnapshot | None:
        readout = self.readout()
        return FrameSnapshot(0, time.monotonic(), glove=readout)

    # --- from the GUI thread ---------------------------------------------------------------
    def capture_rest(self) -> None:
        """The relaxed hand: the average of the last CAPTURE_SECONDS of input."""
        with self._lock:
            self.calibrator.capture_rest(list(self._recent))
        self.calibration_changed()

    def start_range(self) -> None:
        """Range capture by tracking: open and close the hand fully until :meth:`stop_range`."""
        with self._lock:
            self.calibrator.start_tracking()

    def stop_range(self) -> None:
        with self._lock:
            self.calibrator.stop_tracking()

    @property
    def tracking(self) -> bool:
        return self.calibrator.tracking

    def configure_filter(self, settings: FilterSettings) -> None:
        with self._lock:
            self.filter.configure(settings)

    def set_profile(self, profile: GloveProfile) -> None:
        with self._lock:
            self.calibrator.profile = profile
        self.calibration_changed()

    def calibration_changed(self) -> None:
        """Hook: the calibration was replaced or captured (the performance re-reads it)."""

    def profile(self) -> GloveProfile:
        with self._lock:
            return self.calibrator.profile

    def close(self) -> None:
        self.reader.stop()
        with contextlib.suppress(Exception):
            self.device.close()


class PerformanceSource:
    """The whole performance per frame: the newest sample from the glove's reader thread →
    :class:`app.control.performance.Performance` (filter, calibration, matrix, control,
    solver, skin) → a snapshot with the hull and the glove readout for the bars. The glove
    input shares the performance's calibrator, so captures in the dock drive the puppet."""

    def __init__(self, glove: GloveInput, performance, live_out=None) -> None:
        self.glove = glove
        self.performance = performance
        # a sender with send_snapshot(snapshot) (app.devices.vmc_out.VmcSender), or None;
        # it runs here on the worker thread, right after the frame is finished
        self.live_out = live_out
        self.live_out_error: str | None = None
        glove.calibrator = performance.calibrator
        glove.calibration_changed = self._on_calibration_changed  # type: ignore[method-assign]
        self._seen = 0

    def _on_calibration_changed(self) -> None:
        with self.glove.lock:
            self.performance.rest = self.performance.calibrator.rest_norm()

    def step(self) -> FrameSnapshot | None:
        reader = self.glove.reader
        received = time.perf_counter()
        with self.glove.lock:
            count, frame = reader.frame_count, reader.latest()
            new = frame if count != self._seen else None
            self._seen = count
            lost_since = reader.lost_since
            lost_for = 0.0 if lost_since is None else time.monotonic() - lost_since
            snap = self.performance.step(new, lost_for, received=received)
            self._send_live(snap)  # under the lock: the GUI may swap the sender
        readout = self.glove.readout()
        return FrameSnapshot(0, time.monotonic(), glove=readout, hull_vertices=snap.vertices,
                             latency_seconds=snap.latency_ms / 1000.0, performance=snap)

    def _send_live(self, snap) -> None:
        sender = self.live_out
        if sender is None:
            return
        try:
            sender.send_snapshot(snap)
        except OSError as error:  # receiver gone, network down: stop streaming, keep performing
            self.live_out = None
            self.live_out_error = f"{type(error).__name__}: {error}"

    def close(self) -> None:
        if self.live_out is not None:
            with contextlib.suppress(OSError):
                self.live_out.close()
        self.glove.close()


class SnapshotMailbox:
    """The newest finished frame, handed from the worker thread to the GUI thread.

    Snapshots do not travel through queued Qt signals: the GUI wants only the newest frame
    (older ones are superseded, never queued), and Python objects carried across threads by
    queued connections have been fragile in recent PySide6 releases (PYSIDE-3124). A lock
    and one slot say exactly what is meant."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._latest: FrameSnapshot | None = None
        self._received = 0
        self._compute: deque[float] = deque(maxlen=LATENCY_WINDOW)

    def put(self, snapshot: FrameSnapshot) -> None:
        with self._lock:
            self._latest = snapshot
            self._received += 1
            self._compute.append(snapshot.latency_seconds or snapshot.compute_seconds)

    def latest(self) -> FrameSnapshot | None:
        with self._lock:
            return self._latest

    @property
    def received(self) -> int:
        with self._lock:
            return self._received

    def compute_times(self) -> list[float]:
        with self._lock:
            return list(self._compute)


class FrameWorker(QObject):
    """Lives on the worker thread; a precise timer calls the source at ``rate_hz`` and posts
    each finished frame to the mailbox."""

    failed = Signal(str)  # a readable reason; the worker stops stepping
    stopped = Signal()

    def __init__(self, source: FrameSource, rate_hz: float, mailbox: SnapshotMailbox) -> None:
        super().__init__()
        self.source = source
        self.rate_hz = rate_hz
        self.mailbox = mailbox
        self._timer: QTimer | None = None
        self._seq = 0

    @Slot()
    def start(self) -> None:
        self._timer = QTimer(self)
        self._timer.setTimerType(Qt.TimerType.PreciseTimer)
        self._timer.setInterval(max(1, round(1000.0 / self.rate_hz)))
        self._timer.timeout.connect(self._tick)
        self._timer.start()

    @Slot()
    def stop(self) -> None:
        if self._timer is not None:
            self._timer.stop()
            self._timer.deleteLater()
            self._timer = None
        with contextlib.suppress(Exception):
            self.source.close()
        self.stopped.emit()
        # quit from here: the GUI thread is blocked in wait(), a queued quit would never run
        QThread.currentThread().quit()

    @Slot()
    def _tick(self) -> None:
        started = time.monotonic()
        try:
            snapshot = self.source.step()
        except Exception as error:  # a pipeline bug must not kill the thread silently
            if self._timer is not None:
                self._timer.stop()
            self.failed.emit(f"{type(error).__name__}: {error}")
            return
        if snapshot is None:
            return
        self._seq += 1
        finished = time.monotonic()
        self.mailbox.put(replace(snapshot, seq=self._seq, time=finished,
                                 compute_seconds=finished - started))


class PipelineThread(QObject):
    """GUI-side owner of the worker thread. ``snapshot_ready`` fires at most ``display_hz``
    times a second with the newest snapshot; older ones are dropped, never queued."""

    snapshot_ready = Signal(object)  # FrameSnapshot
    failed = Signal(str)
    _stop_requested = Signal()

    def __init__(self, source: FrameSource, rate_hz: float = 120.0, display_hz: float = 60.0,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.source = source
        self._thread = QThread()
        self._thread.setObjectName("framePipeline")
        self._mailbox = SnapshotMailbox()
        self._worker = FrameWorker(source, rate_hz, self._mailbox)
        self._worker.moveToThread(self._thread)
        self._thread.started.connect(self._worker.start)
        self._stop_requested.connect(self._worker.stop)
        self._thread.finished.connect(self._worker.deleteLater)
        self._worker.failed.connect(self._on_failed)
        self._delivered = 0
        self._display = QTimer(self)
        self._display.setInterval(max(1, round(1000.0 / display_hz)))
        self._display.timeout.connect(self._deliver)

    def start(self) -> None:
        self._thread.start()
        self._display.start()

    @property
    def running(self) -> bool:
        return self._thread.isRunning()

    @property
    def latest(self) -> FrameSnapshot | None:
        return self._mailbox.latest()

    @property
    def frames_received(self) -> int:
        """Frames the worker finished (most are superseded before they are shown)."""
        return self._mailbox.received

    @Slot(str)
    def _on_failed(self, reason: str) -> None:
        self.failed.emit(reason)

    @Slot()
    def _deliver(self) -> None:
        snapshot = self._mailbox.latest()
        if snapshot is not None and snapshot.seq != self._delivered:
            self._delivered = snapshot.seq
            self.snapshot_ready.emit(snapshot)

    def latency(self) -> tuple[float, float] | None:
        """(p50, p99) seconds from device sample to finished frame over the last frames."""
        times = self._mailbox.compute_times()
        if not times:
            return None
        values = np.asarray(times, dtype=float)
        return float(np.percentile(values, 50)), float(np.percentile(values, 99))

    def stop(self, timeout_ms: int = 3000) -> bool:
        """Stop stepping, close the source, end the thread. True when it has ended."""
        self._display.stop()
        if not self._thread.isRunning():
            with contextlib.suppress(Exception):
                self.source.close()
            return True
        self._stop_requested.emit()  # queued: runs on the worker thread, then quits it
        ended = self._thread.wait(timeout_ms)
        if not ended:
            self._thread.quit()
            ended = self._thread.wait(timeout_ms)
        return ended


def run_synchronously(source: FrameSource, frames: int,
                      on_frame: Callable[[FrameSnapshot], None] | None = None
                      ) -> FrameSnapshot | None:
    """The same pipeline without a thread (headless runs, tests)."""
    last = None
    for n in range(frames):
        snapshot = source.step()
        if snapshot is not None:
            last = replace(snapshot, seq=n + 1)
            if on_frame is not None:
                on_frame(last)
    return last
