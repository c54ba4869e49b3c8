"""The frame worker: a ``QThread`` running the live session
(:class:`app.control.live_session.LiveSession`) at a fixed rate (ARCHITECTURE "One frame, one
direction"). Each tick calls the session's ``tick()``, which drains the commands the docks
submitted and returns the newest :class:`~app.control.performance.FrameSnapshot`; the GUI side
(:class:`PipelineThread`) keeps only the newest one and hands it to the views at display rate,
so a slow repaint never queues frames up and a slow frame never blocks the GUI.

This module is only the thread and the timers: everything a frame does lives in the Qt-free
session, which ``python -m app perform`` runs the same way without a window.
"""

from __future__ import annotations

import contextlib
import threading
from collections import deque
from typing import Protocol

import numpy as np
from PySide6.QtCore import QObject, Qt, QThread, QTimer, Signal, Slot

from app.control.live_session import GloveReadout
from app.control.performance import FrameSnapshot

__all__ = ["FrameSnapshot", "GloveReadout", "PipelineThread", "SnapshotMailbox"]

LATENCY_WINDOW = 240  # frames the p50/p99 readout is computed over (2 s at 120 Hz)


def frozen(array: np.ndarray | None) -> np.ndarray | None:
    """A read-only copy, so neither thread can change what the other holds."""
    if array is None:
        return None
    out = np.array(array, copy=True)
    out.flags.writeable = False
    return out


class FrameSource(Protocol):
    """What the worker ticks: a LiveSession (tests use small stand-ins)."""

    def tick(self) -> FrameSnapshot | None: ...

    def close(self) -> None: ...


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
            self._compute.append(snapshot.latency_ms / 1000.0)

    def latest(self) -> FrameSnapshot | None:
        with self._lock:
            return self._latest

    def newest(self) -> tuple[int, FrameSnapshot | None]:
        """(how many frames have arrived, the newest) in one look."""
        with self._lock:
            return self._received, self._latest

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
        try:
            snapshot = self.source.tick()
        except Exception as error:  # a pipeline bug must not kill the thread silently
            if self._timer is not None:
                self._timer.stop()
            self.failed.emit(f"{type(error).__name__}: {error}")
            return
        if snapshot is not None:
            self.mailbox.put(snapshot)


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
        count, snapshot = self._mailbox.newest()
        if snapshot is not None and count != self._delivered:
            self._delivered = count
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
