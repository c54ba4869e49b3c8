"""LucidGloves / OpenGloves over a serial port (DEVICES.md; LucidVR firmware AlphaEncoding.cpp):
one ASCII line per sample at 115200 baud, in the alpha encoding
``A<thumb>B<index>C<middle>D<ring>E<pinky>F<joyX>G<joyY>P<trigger>`` + flags, or the legacy
``f0&f1&f2&f3&f4&joyX&joyY&joyClick&trigger&A&B&grab&pinch``. Parsing is pure; the device reads
with pyserial (tested through a pseudo-terminal)."""

from __future__ import annotations

import contextlib
import re
import time
from collections import deque
from dataclasses import dataclass

from app.devices.base import DeviceError, DeviceInfo, DeviceLost, GloveDevice
from app.devices.frame import Button, GloveFrame, Valid

BAUD = 115200
MAX_LINE = 512  # a longer line is noise (no framing), not a sample
MAX_DIGITS = 6  # no analog value of the firmware has more; a longer number is line noise
AVR_MAX, ESP32_MAX = 1023, 4095  # 10-bit and 12-bit ADCs (DEVICES.md)
# The 12-bit scale is taken when the firmware announces itself: the OpenGloves firmware that
# sends (ZV) firmware / (ZG) device type / (ZH) hand info encodes every analog value on
# 0..4095 (its AlphaEncoding MAX_ANALOG_VALUE) [unverified on hardware]; or when at least
# SCALE_SUSTAIN of the last SCALE_WINDOW lines read above 1023. One noisy line must not make
# a full curl read 0.25 for the rest of the session.
SCALE_WINDOW, SCALE_SUSTAIN = 60, 30
_INFO_KEYS = ("ZV", "ZG", "ZH")

# Alpha flags present only when true (Config.h / AlphaEncoding.cpp).
ALPHA_FLAGS = {
    "H": Button.JOY_CLICK, "I": Button.TRIGGER, "J": Button.A, "K": Button.B,
    "L": Button.GRAB, "M": Button.PINCH, "N": Button.MENU, "O": Button.CALIBRATE,
}
_FINGER_KEYS = "ABCDE"  # thumb, index, middle, ring, pinky
_TOKEN = re.compile(r"\(([A-Z]{2,3})\)([^A-Z(]*)|([A-Z])(-?\d*)")
_LEGACY_BUTTONS = (Button.JOY_CLICK, Button.TRIGGER, Button.A, Button.B, Button.GRAB, Button.PINCH)


@dataclass(frozen=True, slots=True)
class LucidSample:
    """One decoded line. ``curls`` are raw analog values thumb..pinky; ``trigger`` raw analog;
    ``splay`` and ``joints`` (4 per finger, 20) raw or None; ``info`` holds (ZV)/(ZG)/(ZH)."""

    curls: tuple[int, ...]
    joystick: tuple[int, int] = (0, 0)
    trigger: int = 0
    buttons: int = 0
    splay: tuple[int, ...] | None = None
    joints: tuple[int, ...] | None = None
    info: tuple[tuple[str, str], ...] = ()


class LineError(ValueError):
    """A line that is not a sample (dropped, counted)."""


def parse_alpha(line: str) -> LucidSample:
    line = line.strip()
    pos = 0
    values: dict[str, int] = {}
    buttons = 0
    splay: dict[int, int] = {}
    joints: dict[int, int] = {}
    info: list[tuple[str, str]] = []
    while pos < len(line):
        m = _TOKEN.match(line, pos)
        if m is None:
            raise LineError(f"unexpected {line[pos:pos + 8]!r} at column {pos + 1}")
        pos = m.end()
        if m.group(1):
            key, text = m.group(1), m.group(2).strip()
            if key[0] == "Z":
                info.append((key, text))
                continue
            number = _int(text, key)
            if len(key) == 2 and key[1] == "B" and key[0] in _FINGER_KEYS:
                splay[_FINGER_KEYS.index(key[0])] = number  # (AB)n .. (EB)n
            elif len(key) == 3 and key[1] == "A" and key[0] in _FINGER_KEYS and key[2] in "ABCD":
                joints[_FINGER_KEYS.index(key[0]) * 4 + "ABCD".index(key[2])] = number
            # other parenthesised keys are newer firmware fields: ignored, not fatal
            continue
        key, text = m.group(3), m.group(4)
        if key in ALPHA_FLAGS:
            buttons |= ALPHA_FLAGS[key]
        elif key in "ABCDEFGP":
            values[key] = _int(text, key)
        # unknown single letters: ignored like unknown OSC addresses
    if not all(k in values for k in _FINGER_KEYS):
        if joints and len(joints) == 20:  # per-joint only: a finger's curl is its joints' mean
            for f, k in enumerate(_FINGER_KEYS):
                values[k] = round(sum(joints[f * 4 + j] for j in range(4)) / 4)
        else:
            raise LineError("a finger value (A..E) is missing")
    return LucidSample(
        curls=tuple(values[k] for k in _FINGER_KEYS),
        joystick=(values.get("F", 0), values.get("G", 0)),
        trigger=values.get("P", 0),
        buttons=buttons,
        splay=tuple(splay.get(i, 0) for i in range(5)) if splay else None,
        joints=tuple(joints.get(i, 0) for i in range(20)) if joints else None,
        info=tuple(info),
    )


def _int(text: str, key: str) -> int:
    digits = text.lstrip("+-")
    if len(digits) > MAX_DIGITS:
        raise LineError(f"{key} holds a {len(digits)}-digit number, which no glove sends")
    try:
        return int(text)
    except ValueError:
        raise LineError(f"{key} has no number ({text[:12]!r})") from None


def parse_legacy(line: str) -> LucidSample:
    parts = line.strip().split("&")
    if len(parts) < 5:
        raise LineError(f"legacy line has {len(parts)} fields, needs at least 5")
    numbers = [_int(p.strip(), f"legacy field {n + 1}") for n, p in enumerate(parts)]
    numbers += [0] * (13 - len(numbers))
    buttons = 0
    # fields 7.. are joyClick, trigger(analog), A, B, grab, pinch
    for flag, value in zip(_LEGACY_BUTTONS, numbers[7:13], strict=False):
        if value:
            buttons |= flag
    return LucidSample(curls=tuple(numbers[:5]), joystick=(numbers[5], numbers[6]),
                       trigger=numbers[8], buttons=buttons)


def parse_line(line: str) -> LucidSample:
    """Either encoding, told apart by its first character."""
    text = line.strip()
    if not text:
        raise LineError("empty line")
    if text[0].isdigit() or text[0] == "-":
        return parse_legacy(text)
    return parse_alpha(text)


class LucidDecoder:
    """Lines → frames. ``analog_max`` is 1023 (AVR) or 4095 (ESP32); None detects it: from
    the firmware's (ZV) / (ZG) / (ZH) info when it sends any, else from a sustained range (see
    ``SCALE_SUSTAIN``). A curl outside 0..analog_max is an outlier: the finger keeps its last
    good bend and is flagged invalid for that frame, never read on the wrong scale."""

    def __init__(self, analog_max: int | None = None, source: str = "lucidgloves") -> None:
        self.fixed_max = analog_max
        self.analog_max = analog_max or AVR_MAX
        self.source = source
        self.bad_lines = 0
        self.outliers = 0  # finger values flagged invalid
        self.last_problem = ""
        self._high: deque[bool] = deque(maxlen=SCALE_WINDOW)
        self._last_norm = [0.0] * 5

    def decode(self, line: str, t: float, seq: int = 0) -> GloveFrame | None:
        try:
            sample = parse_line(line)
        except LineError as error:
            self.bad_lines += 1
            self.last_problem = str(error)
            return None
        return self.frame(sample, t, seq)

    def _learn_scale(self, s: LucidSample) -> None:
        if self.fixed_max is not None:
            return
        if any(key in _INFO_KEYS for key, _ in s.info):
            self.fixed_max = self.analog_max = ESP32_MAX
            return
        if self.analog_max < ESP32_MAX:
            self._high.append(AVR_MAX < max(s.curls) <= ESP32_MAX)
            if sum(self._high) >= SCALE_SUSTAIN:
                self.analog_max = ESP32_MAX

    def frame(self, s: LucidSample, t: float, seq: int = 0) -> GloveFrame:
        self._learn_scale(s)
        top = float(self.analog_max)
        curls = tuple(float(c) for c in s.curls)
        valid = Valid.BUTTONS
        norm = []
        for i, c in enumerate(curls):
            if 0.0 <= c <= top:
                self._last_norm[i] = c / top  # curl = value / max
                valid |= Valid.finger(i)
            else:
                self.outliers += 1
            norm.append(self._last_norm[i])
        extras: list[tuple[str, float]] = [
            ("joy_x", 2.0 * s.joystick[0] / top - 1.0),  # joystick = 2·value/max − 1
            ("joy_y", 2.0 * s.joystick[1] / top - 1.0),
            ("trigger", s.trigger / top),
        ]
        if s.splay is not None:
            names = ("thumb", "index", "middle", "ring", "pinky")
            extras += [(f"splay_{n}", (v / top - 0.5) * 2.0)  # splay = (value/max − 0.5)·2
                       for n, v in zip(names, s.splay, strict=True)]
        if s.joints is not None:
            extras += [(f"joint_{i // 4}_{i % 4}", v / top) for i, v in enumerate(s.joints)]
        return GloveFrame(t=t, bend=curls, bend_norm=tuple(norm), bend_range=(0.0, top),
                          buttons=int(s.buttons), valid=valid, seq=seq,
                          source=self.source, extras=tuple(extras))


def discover() -> list[DeviceInfo]:
    """Serial ports that may carry a LucidGloves (USB serial adapters); listed, not probed."""
    from serial.tools import list_ports

    out = []
    for port in list_ports.comports():
        if port.vid is None:  # built-in UARTs are not gloves
            continue
        out.append(DeviceInfo("lucidgloves", f"lucidgloves:{port.serial_number or port.device}",
                              f"LucidGloves? {port.description}", f"lucidgloves:{port.device}",
                              port.serial_number or ""))
    return out


class LucidGlove(GloveDevice):
    kind = "lucidgloves"

    def __init__(self, port: str, baud: int = BAUD, analog_max: int | None = None) -> None:
        super().__init__()
        self.port = port
        self.baud = baud
        self.decoder = LucidDecoder(analog_max, source=f"lucidgloves:{port}")
        self._serial = None
        self._buffer = bytearray()
        self._lines: deque[bytes] = deque()

    @property
    def info(self) -> DeviceInfo:
        return DeviceInfo("lucidgloves", f"lucidgloves:{self.port}", f"LucidGloves on {self.port}",
                          f"lucidgloves:{self.port}")

    def _open(self) -> None:
        import serial

        try:
            self._serial = serial.Serial(self.port, self.baud, timeout=0.05)
        except (serial.SerialException, OSError, ValueError) as error:
            raise DeviceLost(f"LucidGloves: cannot open {self.port} ({error})") from error
        self._buffer.clear()
        self._lines.clear()

    def _close(self) -> None:
        port, self._serial = self._serial, None
        if port is not None:
            with contextlib.suppress(Exception):
                port.close()

    def _read(self, timeout: float) -> GloveFrame | None:
        import serial

        port = self._serial
        if port is None:
            raise DeviceLost(f"LucidGloves: {self.port} is not open")
        deadline = time.monotonic() + max(0.0, timeout)
        while True:
            while self._lines:
                line = self._lines.popleft()
                frame = self.decoder.decode(line.decode("ascii", "replace"), time.monotonic(),
                                            self._seq + 1)
                if frame is not None:
                    self._next_seq()
                    return frame
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return None
            try:
                port.timeout = min(remaining, 0.05)
                chunk = port.read(max(1, port.in_waiting))
            except (serial.SerialException, OSError, TypeError) as error:
                raise DeviceLost(f"LucidGloves: {self.port} went away ({error})") from error
            if chunk:
                self._split(chunk)

    def _split(self, chunk: bytes) -> None:
        self._buffer.extend(chunk)
        while True:
            end = self._buffer.find(b"\n")
            if end < 0:
                if len(self._buffer) > MAX_LINE:
                    self._buffer.clear()
                    self.decoder.bad_lines += 1
                return
            line = bytes(self._buffer[:end]).rstrip(b"\r")
            del self._buffer[: end + 1]
            if line:
                self._lines.append(line)

    def send(self, command: str) -> None:
        """Host → glove (force feedback ``A..E<int>``, ``(ZA)`` start, ``ZClearData`` ...)."""
        port = self._serial
        if port is None:
            raise DeviceError(f"LucidGloves: {self.port} is not open")
        port.write(command.encode("ascii") + b"\n")
