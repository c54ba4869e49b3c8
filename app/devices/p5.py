"""The Essential Reality P5 glove over hidapi (DEVICES.md). ``P5Decoder`` turns reports into
GloveFrames (unwrapping, stereo position, Kabsch orientation); ``P5Glove`` is the device: it
opens the 24-byte data interface, turns the glove's mouse emulation off on open and back on
at close. The HID handle is injectable so the whole path is tested without hardware."""

from __future__ import annotations

import contextlib
import time
from collections import deque
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from app.devices import p5_protocol as proto
from app.devices.base import DeviceError, DeviceInfo, DeviceLost, GloveDevice
from app.devices.frame import GloveFrame, Valid, normalise_raw

MOUSE_OFF = [0x05, 0xFF]
MOUSE_ON = [0x05, 0x01]
# Bytes arriving for this long without one usable report: the stream is garbled (a glove in a
# state we cannot read, another device on the interface). Say so and let the worker reopen.
GARBLED_AFTER_S = 2.0


class HidHandle(Protocol):
    """The part of ``hid.device`` the glove uses (a fake implements it in tests)."""

    def open_path(self, path: bytes) -> None: ...
    def read(self, max_length: int, timeout_ms: int = 0) -> list[int]: ...
    def send_feature_report(self, data: Any) -> int: ...
    def get_feature_report(self, report_num: int, max_length: int) -> list[int]: ...
    def close(self) -> None: ...


class P5Decoder:
    """Stateful decoding of successive reports into frames."""

    def __init__(self, calibration: proto.HeadCalibration | None = None,
                 reference: dict[int, np.ndarray] | None = None, source: str = "p5") -> None:
        self.calibration = calibration or proto.HeadCalibration()
        self.reference = reference or {}
        self.source = source
        self.unwrapper = proto.LedUnwrapper()
        self._rotation = np.eye(3)  # last solved orientation, to place the hand with 1–2 LEDs
        self.invalid_reports = 0
        self.implausible_positions = 0  # hand poses outside the towers' usable volume

    def decode(self, data: bytes, t: float, seq: int = 0) -> GloveFrame | None:
        report = proto.parse_report(data)
        if not report.valid:
            self.invalid_reports += 1
            return None
        return self.frame(report, t, seq)

    def frame(self, report: proto.P5Report, t: float, seq: int = 0) -> GloveFrame:
        valid = Valid.BENDS | Valid.BUTTONS
        seen = {r.led for r in report.leds}
        for led in range(proto.N_LEDS):
            if led not in seen:  # an LED that reappears must not unwrap against stale values
                self.unwrapper.forget(led)
        measured: dict[int, np.ndarray] = {}
        for reading in report.leds:
            v2, v1, h = self.unwrapper.unwrap(reading)
            p = proto.led_position(v2, v1, h, self.calibration)
            if p is not None:
                measured[reading.led] = p
        position = orientation = None
        if measured:
            position, orientation = self._pose(measured)
            if proto.in_usable_volume(position):
                valid |= Valid.POSITION
                if orientation is not None:
                    valid |= Valid.ORIENTATION
            else:  # a reflection or a bad match: 102 m from the tower is no hand
                self.implausible_positions += 1
                position = orientation = None
        bends = tuple(float(b) for b in report.bends)
        return GloveFrame(
            t=t, bend=bends, bend_norm=normalise_raw(bends, 0.0, proto.BEND_MAX),
            bend_range=(0.0, float(proto.BEND_MAX)), position=position, orientation=orientation,
            buttons=report.buttons, valid=valid, seq=seq, source=self.source,
        )

    def _pose(self, measured: dict[int, np.ndarray]):
        """Kabsch on ≥ 3 consistent LEDs gives the full orientation; with fewer, the hand is
        placed from the LEDs seen and the last known orientation (position only)."""
        ids = proto.consistent_matches(measured, self.reference) if self.reference else []
        if len(ids) >= 3:
            solved = proto.kabsch(np.array([self.reference[i] for i in ids]),
                                  np.array([measured[i] for i in ids]))
            if solved is not None:
                self._rotation, t = solved
                return tuple(float(c) for c in t), proto.matrix_to_quat(self._rotation)
        if self.reference and all(i in self.reference for i in measured):
            origins = [measured[i] - self._rotation @ self.reference[i] for i in measured]
            centre = np.mean(origins, axis=0)
        else:
            centre = np.mean(list(measured.values()), axis=0)
        return tuple(float(c) for c in centre), None

    def reset(self) -> None:
        self.unwrapper.reset()


def _hid_module():
    try:
        import hid
    except ImportError as error:  # the wheel is a dependency; say so plainly if it is broken
        raise DeviceError(f"P5 glove: the hidapi package cannot be loaded ({error})") from error
    return hid


def discover() -> list[DeviceInfo]:
    """P5 gloves plugged in: their data interface (1) as reported by hidapi."""
    hid = _hid_module()
    out = []
    for entry in hid.enumerate(proto.VENDOR_ID, proto.PRODUCT_ID):
        if entry.get("interface_number", proto.DATA_INTERFACE) != proto.DATA_INTERFACE:
            continue
        serial = entry.get("serial_number") or ""
        out.append(DeviceInfo("p5", f"p5:{serial or 'unknown'}", "Essential Reality P5",
                              f"p5:{serial}" if serial else "p5", serial))
    return out


class P5Glove(GloveDevice):
    kind = "p5"

    def __init__(self, serial: str | None = None,
                 handle_factory: Callable[[], HidHandle] | None = None,
                 path: bytes | None = None) -> None:
        super().__init__()
        self.serial = serial or ""
        self._factory = handle_factory
        self._path = path
        self._handle: HidHandle | None = None
        self._stream = proto.ReportStream()
        self._last_report = 0.0  # monotonic time of the last usable report (or of opening)
        self._dropped_then = 0  # the stream's dropped bytes at that moment
        self._pending: deque[bytes] = deque()
        self.decoder = P5Decoder(source=self.identity_string())
        self.firmware: tuple[int, int] | None = None

    def identity_string(self) -> str:
        return f"p5:{self.serial or 'unknown'}"

    @property
    def info(self) -> DeviceInfo:
        return DeviceInfo("p5", self.identity_string(), "Essential Reality P5",
                          f"p5:{self.serial}" if self.serial else "p5", self.serial)

    def _find_path(self) -> bytes:
        hid = _hid_module()
        for entry in hid.enumerate(proto.VENDOR_ID, proto.PRODUCT_ID):
            if entry.get("interface_number", proto.DATA_INTERFACE) != proto.DATA_INTERFACE:
                continue
            if self.serial and entry.get("serial_number") != self.serial:
                continue
            return entry["path"]
        raise DeviceLost("P5 glove: not plugged in (USB 0d7f:0100, data interface 1)")

    def _open(self) -> None:
        if self._factory is not None:
            handle = self._factory()
            path = self._path or b"fake"
        else:
            path = self._path or self._find_path()
            handle = _hid_module().device()
        handle.open_path(path)
        self._handle = handle
        self._stream.reset()
        self._last_report, self._dropped_then = time.monotonic(), self._stream.dropped_bytes
        self._pending.clear()
        self.decoder.reset()
        # The glove starts emulating a mouse; the studio reads it as a glove instead.
        with contextlib.suppress(OSError, ValueError):
            handle.send_feature_report(MOUSE_OFF)
        self._read_features(handle)

    def _read_features(self, handle: HidHandle) -> None:
        """Firmware, head calibration and LED reference geometry; each is optional — a glove
        that does not answer still gives bends and positions."""
        with contextlib.suppress(OSError, ValueError, IndexError):
            fw = handle.get_feature_report(0x09, 3)
            if len(fw) >= 3:
                self.firmware = (fw[1], fw[2])
        with contextlib.suppress(OSError, ValueError):
            self.decoder.calibration = proto.parse_head_calibration(
                handle.get_feature_report(0x06, 6))
        with contextlib.suppress(OSError, ValueError):
            self.decoder.reference = proto.parse_led_reference(
                handle.get_feature_report(0x0C, 62))

    def _close(self) -> None:
        handle, self._handle = self._handle, None
        if handle is None:
            return
        with contextlib.suppress(OSError, ValueError):
            handle.send_feature_report(MOUSE_ON)  # give the user their mouse back
        with contextlib.suppress(OSError, ValueError):
            handle.close()

    def _read(self, timeout: float) -> GloveFrame | None:
        handle = self._handle
        if handle is None:
            raise DeviceLost("P5 glove: not open")
        deadline = time.monotonic() + max(0.0, timeout)
        while True:
            while self._pending:
                frame = self.decoder.decode(self._pending.popleft(), time.monotonic(),
                                            self._next_seq())
                if frame is not None:
                    return frame
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return None
            try:
                chunk = handle.read(proto.REPORT_SIZE, max(1, int(remaining * 1000)))
            except (OSError, ValueError) as error:
                raise DeviceLost(f"P5 glove: read failed ({error})") from error
            if chunk:
                self._take(chunk)

    def _take(self, chunk: list[int] | bytes) -> None:
        """Feed the stream; while it is out of step say so in ``last_error``, and when it
        stays garbled for ``GARBLED_AFTER_S`` report the glove lost (the worker reopens it)."""
        reports = self._stream.feed(chunk)
        now = time.monotonic()
        if reports:
            self._pending.extend(reports)
            self._last_report, self._dropped_then = now, self._stream.dropped_bytes
            self.last_error = ""
            return
        skipped = self._stream.dropped_bytes - self._dropped_then
        if skipped:
            self.last_error = (f"P5 glove: the report stream is out of step; {skipped} bytes "
                               "skipped while looking for the next report")
        if skipped and now - self._last_report > GARBLED_AFTER_S:
            raise DeviceLost(f"P5 glove: {skipped} bytes in {now - self._last_report:.1f} s "
                             "held no usable report (the data stream is garbled)")
