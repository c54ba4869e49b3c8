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
    it with :func:`open_device`."""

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


# -- discovery --------------------------------------------------------------------------------
def discover() -> list[DeviceInfo]:
    """What is plugged in now: P5 gloves (HID), serial ports that may be LucidGloves, MIDI
    inputs, and the simulated glove last (always there). Never raises: a missing backend just
    contributes nothing."""
    from app.devices import camera, lucidgloves, midi, p5, simulated

    found: list[DeviceInfo] = []
    for finder in (p5.discover, lucidgloves.discover, midi.discover, camera.discover):
        with contextlib.suppress(Exception):
            found.extend(finder())
    found.append(simulated.SimulatedGlove().info)
    return found


def default_device() -> GloveDevice:
    """The first real glove plugged in, else the simulated glove (so the studio performs out of
    the box). Serial ports are not guessed as gloves: they must be chosen explicitly."""
    for info in discover():
        if info.kind in ("p5",):
            return open_device(info.spec)
    return open_device("simulated")


def open_device(spec: str) -> GloveDevice:
    """Build (not open) a device from a spec string:
    ``simulated[:SCRIPT][?noise=SD]``, ``p5[:SERIAL]``, ``lucidgloves:PORT``,
    ``osc[:[BIND_ADDRESS:]PORT]``, ``midi[:PORT NAME][?cc=T,I,M,R,P]``, ``take:PATH``,
    ``camera[:INDEX|:VIDEO|:IMAGE_DIR][?OPTIONS]``.
    Raises DeviceError on an unknown spec."""
    kind, _, arg = spec.partition(":")
    kind = kind.strip().lower()
    if kind == "simulated":
        from app.devices.simulated import SimulatedGlove

        script, _, query = arg.partition("?")  # simulated:idle?noise=0.03
        noise = 0.0
        for option in filter(None, query.split("&")):
            key, _, text = option.partition("=")
            if key != "noise":
                raise DeviceError(f"simulated glove: unknown option {key!r} (noise=SD)")
            try:
                noise = float(text)
            except ValueError:
                raise DeviceError(f"simulated glove: noise must be a number, not {text!r}") \
                    from None
        return SimulatedGlove(script=script or "talk", noise=noise)
    if kind == "p5":
        from app.devices.p5 import P5Glove

        return P5Glove(serial=arg or None)
    if kind in ("lucidgloves", "serial", "opengloves"):
        from app.devices.lucidgloves import LucidGlove

        if not arg:
            raise DeviceError("lucidgloves needs a serial port, e.g. lucidgloves:/dev/ttyUSB0")
        return LucidGlove(arg)
    if kind in ("osc", "vmc"):
        from app.devices.vmc_osc import OscGlove

        # osc[:PORT] listens on loopback; osc:HOST:PORT binds HOST (0.0.0.0: every interface)
        host, _, port_text = arg.rpartition(":")
        try:
            port = int(port_text) if port_text else None
        except ValueError:
            raise DeviceError(f"osc: port must be a number, not {port_text!r}") from None
        if port is not None and not 0 <= port <= 65535:
            raise DeviceError(f"osc: port {port} is not between 0 and 65535")
        kw: dict = {} if port is None else {"port": port}
        return OscGlove(host=host, **kw) if host else OscGlove(**kw)
    if kind == "midi":
        from app.devices.midi import MidiGlove, mapping_from_query

        name, _, query = arg.partition("?")
        return MidiGlove(port_name=name or None, mapping=mapping_from_query(query))
    if kind == "take":
        from app.devices.takes import ReplayGlove

        if not arg:
            raise DeviceError("take needs a file, e.g. take:performance.take")
        return ReplayGlove(arg)
    if kind == "camera":
        from app.devices.camera import open_camera

        return open_camera(arg)
    raise DeviceError(
        f"unknown device {spec!r}; use simulated, p5, lucidgloves:PORT, osc[:PORT], midi, "
        "take:PATH or camera[:INDEX|:FILE|:FOLDER]"
    )
