"""One plain thread per device: blocking reads, the newest sample handed over, hot-plug.

Unplugging sets the status to LOST (``lost_since`` says when, so the control layer can hold
then fade to rest); the worker retries opening every ``reconnect_interval`` so a replugged
glove resumes well within a second. Nothing a device does — exceptions included — stops the
thread or reaches the caller; ``stop()`` always joins it.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from app.devices.base import DeviceError, DeviceLost, DeviceStatus, GloveDevice
from app.devices.frame import GloveFrame

RECONNECT_INTERVAL = 0.2
READ_TIMEOUT = 0.05


@dataclass(frozen=True, slots=True)
class WorkerStats:
    frames: int
    losses: int
    reconnects: int
    errors: int
    last_error: str
    rate_hz: float  # measured from sample timestamps, never assumed


class DeviceWorker:
    """``on_frame(frame)`` and ``on_status(status)`` run on the worker thread; keep them short
    (the studio re-emits them as Qt signals). Callback errors are counted, never fatal."""

    def __init__(self, device: GloveDevice, *,
                 on_frame: Callable[[GloveFrame], None] | None = None,
                 on_status: Callable[[DeviceStatus], None] | None = None,
                 reconnect_interval: float = RECONNECT_INTERVAL,
                 read_timeout: float = READ_TIMEOUT) -> None:
        self.device = device
        self.on_frame = on_frame
        self.on_status = on_status
        self.reconnect_interval = reconnect_interval
        self.read_timeout = read_timeout
        self._stop = threading.Event()
        self._cond = threading.Condition()
        self._latest: GloveFrame | None = None
        self._count = 0
        self._status = DeviceStatus.CLOSED
        self._lost_since: float | None = None
        self._thread: threading.Thread | None = None
        self._losses = self._reconnects = self._errors = 0
        self._last_error = ""
        self._rate = 0.0
        self._dt = 0.0
        self._was_open = False

    # -- control -------------------------------------------------------------------------------
    def start(self) -> DeviceWorker:
        if self._thread is not None and self._thread.is_alive():
            return self
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name=f"glove:{self.device.identity}",
                                        daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout: float = 2.0) -> bool:
        """Stop reading, close the device, join. True when the thread has ended."""
        self._stop.set()
        with self._cond:
            self._cond.notify_all()
        thread = self._thread
        if thread is not None:
            thread.join(timeout)
            if thread.is_alive():
                return False
            self._thread = None
        return True

    def __enter__(self) -> DeviceWorker:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    # -- what the consumer reads -------------------------------------------------------------------
    @property
    def status(self) -> DeviceStatus:
        return self._status

    @property
    def lost_since(self) -> float | None:
        """time.monotonic() when the device was lost; None while it is fine."""
        return self._lost_since

    def latest(self) -> GloveFrame | None:
        """The newest sample (older ones are superseded, never queued)."""
        return self._latest

    @property
    def frame_count(self) -> int:
        return self._count

    def wait_frame(self, after: int = 0, timeout: float = 1.0) -> GloveFrame | None:
        """Block until more than ``after`` frames have arrived (pass ``frame_count`` from
        before); the newest frame, or None on timeout or stop."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._count <= after and not self._stop.is_set():
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return None
                self._cond.wait(remaining)
            return self._latest if self._count > after else None

    def stats(self) -> WorkerStats:
        return WorkerStats(self._count, self._losses, self._reconnects, self._errors,
                           self._last_error, self._rate)

    # -- the thread ------------------------------------------------------------------------------
    def _set_status(self, status: DeviceStatus) -> None:
        if status == self._status:
            return
        self._status = status
        if status == DeviceStatus.LOST and self._lost_since is None:
            self._lost_since = time.monotonic()
        elif status in (DeviceStatus.OPEN, DeviceStatus.LIVE):
            self._lost_since = None
        if self.on_status is not None:
            try:
                self.on_status(status)
            except Exception as error:  # a consumer bug must not kill the reader
                self._note_error(f"status callback: {error!r}")

    def _note_error(self, message: str) -> None:
        self._errors += 1
        self._last_error = message

    def _run(self) -> None:
        try:
            while not self._stop.is_set():
                if not self.device.is_open:
                    if not self._try_open():
                        self._stop.wait(self.reconnect_interval)
                    continue
                self._read_once()
        finally:
            with contextlib.suppress(Exception):
                self.device.close()
            self._set_status(DeviceStatus.CLOSED)
            with self._cond:
                self._cond.notify_all()

    def _try_open(self) -> bool:
        try:
            self.device.open()
        except DeviceLost as error:  # not there (yet): keep looking
            self._last_error = str(error)
            self._set_status(DeviceStatus.LOST)
            return False
        except DeviceError as error:
            # Opened before → it is gone for now; never opened → bad settings (still retried).
            self._last_error = str(error)
            self._set_status(DeviceStatus.LOST if self._was_open else DeviceStatus.ERROR)
            return False
        except Exception as error:
            self._note_error(f"open: {error!r}")
            self._set_status(DeviceStatus.ERROR)
            return False
        if self._was_open:
            self._reconnects += 1
        self._was_open = True
        self._set_status(DeviceStatus.OPEN)
        return True

    def _read_once(self) -> None:
        try:
            frame = self.device.read(self.read_timeout)
        except DeviceError as error:
            self._losses += 1
            self._last_error = str(error)
            with contextlib.suppress(Exception):
                self.device.close()
            self._set_status(DeviceStatus.LOST)
            return
        except Exception as error:  # a driver bug: count it, drop the sample, go on
            self._note_error(f"read: {error!r}")
            with contextlib.suppress(Exception):
                self.device.close()
            self._set_status(DeviceStatus.LOST)
            self._stop.wait(self.reconnect_interval)
            return
        if frame is None:
            if self.device.status == DeviceStatus.FINISHED:
                self._set_status(DeviceStatus.FINISHED)
            return
        self._publish(frame)

    def _publish(self, frame: GloveFrame) -> None:
        previous = self._latest
        if previous is not None and frame.t > previous.t:
            # Average the intervals, not their inverses (the mean of 1/dt is biased high).
            dt = frame.t - previous.t
            self._dt = dt if self._dt == 0 else 0.95 * self._dt + 0.05 * dt
            self._rate = 1.0 / self._dt
        with self._cond:
            self._latest = frame
            self._count += 1
            self._cond.notify_all()
        self._set_status(DeviceStatus.LIVE)
        if self.on_frame is not None:
            try:
                self.on_frame(frame)
            except Exception as error:
                self._note_error(f"frame callback: {error!r}")
