"""The device interface every glove source implements, and discovery of what is plugged in.

A device is opened, read with a blocking call that returns within its timeout, and closed.
``read`` returns ``None`` on timeout and raises :class:`DeviceLost` when the hardware went away
(unplugged, port closed); the worker (``worker.py``) then reopens it until it comes back.
No Qt here: the studio wraps this from its own thread.
"""

from __future__ import annotations

import contextlib
import enum
import threading
from abc import ABC, abstractmethod
from dataclasses import dataclass

from app.devices.frame import GloveFrame


class DeviceStatus(enum.Enum):
    CLOSED = "closed"
    OPEN = "open"  # opened, no sample yet
    LIVE = "live"  # samples arriving
    LOST = "lost"  # was open, went away; the worker keeps trying to reopen
    FINISHED = "finished"  # a replayed take reached its end
    ERROR = "error"  # cannot be opened at all (bad settings, missing backend)


class DeviceError(Exception):
    """The device cannot be opened or used; the message says which device and why."""


class DeviceLost(DeviceError):
    """The device was open and disappeared (unplugged, port closed, link dropped)."""


@dataclass(frozen=True, slots=True)
class DeviceInfo:
    """``identity`` is stable across sessions (calibration profiles are keyed by it), e.g.
    ``p5:SERIAL``, ``lucidgloves:/dev/ttyUSB0``, ``osc:39539``, ``simulated``. ``spec`` reopens
    it with :func:`app.devices.registry.open_device`."""

    kind: str
    identity: str
    name: str
    spec: str
    serial: str = ""


class GloveDevice(ABC):
    """Base class; subclasses implement ``_open``, ``_close`` and ``_read``."""

    kind: str = "device"

    def __init__(self) -> None:
        self._status = DeviceStatus.CLOSED
        self._lock = threading.Lock()
        self._seq = 0
        self.last_error = ""

    # -- the interface -----------------------------------------------------------------------
    @property
    @abstractmethod
    def info(self) -> DeviceInfo: ...

    @property
    def identity(self) -> str:
        return self.info.identity

    @property
    def status(self) -> DeviceStatus:
        return self._status

    @property
    def is_open(self) -> bool:
        return self._status in (DeviceStatus.OPEN, DeviceStatus.LIVE, DeviceStatus.FINISHED)

    def open(self) -> None:
        """Open the device. Raises DeviceError (status ERROR, or LOST when it was open before
        and is not back yet)."""
        with self._lock:
            if self.is_open:
                return
            try:
                self._open()
            except DeviceError as error:
                self.last_error = str(error)
                if self._status != DeviceStatus.LOST:
                    self._status = DeviceStatus.ERROR
                raise
            except OSError as error:
                self.last_error = f"{self.info.name}: {error}"
                if self._status != DeviceStatus.LOST:
                    self._status = DeviceStatus.ERROR
                raise DeviceError(self.last_error) from error
            self._status = DeviceStatus.OPEN

    def close(self) -> None:
        """Close; safe to call twice and after a loss."""
        with self._lock:
            if self._status in (DeviceStatus.CLOSED, DeviceStatus.ERROR):
                return
            with contextlib.suppress(Exception):
                self._close()
            if self._status != DeviceStatus.LOST:
                self._status = DeviceStatus.CLOSED

    def read(self, timeout: float = 0.1) -> GloveFrame | None:
        """Block up to ``timeout`` s for the next sample; None on timeout. Raises DeviceLost."""
        if not self.is_open:
            raise DeviceLost(f"{self.info.name} is not open")
        try:
            frame = self._read(timeout)
        except DeviceLost as error:
            self._mark_lost(str(error))
            raise
        except OSError as error:
            self._mark_lost(f"{self.info.name}: {error}")
            raise DeviceLost(self.last_error) from error
        if frame is not None and self._status == DeviceStatus.OPEN:
            self._status = DeviceStatus.LIVE
        return frame

    def __enter__(self) -> GloveDevice:
        self.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- for subclasses ----------------------------------------------------------------------
    @abstractmethod
    def _open(self) -> None: ...

    @abstractmethod
    def _close(self) -> None: ...

    @abstractmethod
    def _read(self, timeout: float) -> GloveFrame | None: ...

    def _next_seq(self) -> int:
        self._seq += 1
        return self._seq

    def _mark_lost(self, message: str) -> None:
        self.last_error = message
        with contextlib.suppress(Exception):
            self._close()
        self._status = DeviceStatus.LOST

    def _mark_finished(self) -> None:
        self._status = DeviceStatus.FINISHED
