"""Essential Reality P5: pure decoding of the 24-byte HID data reports and the stereo / LED
geometry (DEVICES.md, "Essential Reality P5"; facts from libp5glove's p5glove.c and
usb-dump.txt). No I/O here, so the parser is tested and benchmarked with byte-exact reports.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

REPORT_ID = 1
REPORT_SIZE = 24
VENDOR_ID = 0x0D7F
PRODUCT_ID = 0x0100
DATA_INTERFACE = 1
BEND_MAX = 63
N_SLOTS = 4
N_LEDS = 8
LED_NAMES = ("wrist-top", "pinky-right", "pinky-left", "palm", "index", "thumb-top",
             "wrist-bottom", "thumb-bottom")
# Head separation d ≈ 20.07 cm (DEVICES.md); used when the 0x06 feature report is unusable.
DEFAULT_SEPARATION_M = 0.2007
INCH = 0.0254
# Unwrapping thresholds for the 10-bit LED values (DEVICES.md: |v| ≥ 409 and a jump ≥ 670).
_WRAP_NEAR_EDGE = 409
_WRAP_JUMP = 670
# Pairwise LED distances may differ this much from the reference before a match is rejected.
MATCH_TOLERANCE = 0.20
# Where the towers can see a hand (DEVICES.md: "roughly X −35..43 cm, Y −60..50 cm, Z 38..98
# cm"), widened by USABLE_MARGIN on every side since the figures are rough: a position beyond
# is a reflection or a wrong LED match, not a hand.
USABLE_VOLUME = ((-0.35, 0.43), (-0.60, 0.50), (0.38, 0.98))
USABLE_MARGIN = 0.25


@dataclass(frozen=True, slots=True)
class LedReading:
    """One visible LED slot: LED id 0..7 and its three signed 10-bit sensor values."""

    led: int
    v2: int
    v1: int
    h: int


@dataclass(frozen=True, slots=True)
class P5Report:
    """A decoded report. ``bends`` are thumb..pinky (converted from the device's index, middle,
    ring, pinky, thumb). ``valid`` is False for anything that is not a data report; ``leds_ok``
    is False when the LED slots contradict themselves (then only the bends are trusted)."""

    bends: tuple[int, int, int, int, int]
    buttons: int
    leds: tuple[LedReading, ...]
    valid: bool
    leds_ok: bool = True
    problem: str = ""


def _signed10(value: int) -> int:
    return value - 1024 if value >= 512 else value


def parse_report(data: bytes | bytearray | list[int]) -> P5Report:
    """Decode one 24-byte data report; never raises."""
    try:
        raw = bytes(data)
    except (TypeError, ValueError):
        return _invalid("not a byte sequence")
    if len(raw) != REPORT_SIZE:
        return _invalid(f"report is {len(raw)} bytes, expected {REPORT_SIZE}")
    if raw[0] != REPORT_ID:
        return _invalid(f"report id {raw[0]}, expected {REPORT_ID}")
    d = raw
    index = d[1] >> 2
    middle = ((d[1] & 3) << 4) | (d[2] >> 4)
    ring = ((d[2] & 0xF) << 2) | (d[3] >> 6)
    pinky = d[3] & 0x3F
    thumb = d[4] >> 2
    buttons = d[5] >> 4
    slot_ids = (d[5] & 0xF, d[6] >> 4, d[6] & 0xF, d[7] >> 4)
    bits = int.from_bytes(d, "big")
    leds: list[LedReading] = []
    problem = ""
    for i, led in enumerate(slot_ids):
        if led & 0x8:  # bit 0x8 set: slot empty
            continue
        start = 60 + 30 * i  # MSB-first bit numbering across the report
        word = (bits >> (REPORT_SIZE * 8 - start - 30)) & ((1 << 30) - 1)
        v2 = _signed10(word >> 20)
        v1 = _signed10((word >> 10) & 0x3FF)
        h = _signed10(word & 0x3FF)
        leds.append(LedReading(led, v2, v1, h))
    ids = [r.led for r in leds]
    leds_ok = len(set(ids)) == len(ids)
    if not leds_ok:
        problem = f"LED id seen twice in one report: {ids}"
        leds = []
    return P5Report((thumb, index, middle, ring, pinky), buttons, tuple(leds), True, leds_ok,
                    problem)


def _invalid(problem: str) -> P5Report:
    return P5Report((0, 0, 0, 0, 0), 0, (), valid=False, leds_ok=False, problem=problem)


def build_report(bends: tuple[int, ...], buttons: int = 0,
                 leds: tuple[LedReading, ...] = ()) -> bytes:
    """Encode a report from thumb..pinky bends, buttons and up to four LED slots (the inverse of
    :func:`parse_report`; used by the simulator, the bench and tests)."""
    thumb, index, middle, ring, pinky = (int(b) & 0x3F for b in bends)
    ids = [r.led & 0x7 for r in leds[:N_SLOTS]] + [0x8] * (N_SLOTS - min(len(leds), N_SLOTS))
    bits = 0
    bits |= REPORT_ID << 184
    bits |= index << 178 | middle << 172 | ring << 166 | pinky << 160 | thumb << 154
    bits |= (buttons & 0xF) << 148
    for i, led in enumerate(ids):
        bits |= led << (144 - 4 * i)
    for i, r in enumerate(leds[:N_SLOTS]):
        word = ((r.v2 & 0x3FF) << 20) | ((r.v1 & 0x3FF) << 10) | (r.h & 0x3FF)
        bits |= word << (REPORT_SIZE * 8 - (60 + 30 * i) - 30)
    return bits.to_bytes(REPORT_SIZE, "big")


class ReportStream:
    """Reassembles 24-byte reports from hidapi reads, and finds their start again after any
    number of junk bytes (on Linux the stream can arrive shifted by 8 or 16 bytes, DEVICES.md;
    a flaky cable inserts or drops single bytes).

    In step, a report starts every 24 bytes with the report id 1 and is taken as soon as it
    is complete (no latency added). Out of step, a start is a byte 1 whose report is plausible
    (no LED id twice) and is followed 24 bytes later by the next report id, so a 1 inside a
    report's data is not taken for a start; the bytes before it are dropped and counted.
    ``synced`` says honestly which state the stream is in."""

    def __init__(self) -> None:
        self._buffer = bytearray()
        self.dropped_bytes = 0
        self.reports = 0
        self.synced = False  # no report seen yet: the first one must be confirmed too

    def feed(self, chunk: bytes | bytearray | list[int]) -> list[bytes]:
        self._buffer.extend(bytes(chunk))
        reports: list[bytes] = []
        buf = self._buffer
        while len(buf) >= REPORT_SIZE:
            if self.synced and buf[0] == REPORT_ID:  # (its LED slots are parse_report's)
                reports.append(bytes(buf[:REPORT_SIZE]))
                del buf[:REPORT_SIZE]
                continue
            self.synced = False
            start, confirmed = self._find_start()
            self._drop(start)
            if not confirmed:
                break  # wait for the bytes that confirm (or refute) the candidate
            self.synced = True
        self.reports += len(reports)
        return reports

    def _find_start(self) -> tuple[int, bool]:
        """Where the next report starts in the buffer and whether that is confirmed; when
        nothing can start a report, everything but a last partial report may go."""
        buf = self._buffer
        at = buf.find(REPORT_ID)
        while at >= 0:
            if len(buf) < at + REPORT_SIZE + 1:
                return at, False  # too few bytes after it to tell yet
            if plausible_report(buf[at:at + REPORT_SIZE]) and buf[at + REPORT_SIZE] == REPORT_ID:
                return at, True
            at = buf.find(REPORT_ID, at + 1)
        return max(0, len(buf) - REPORT_SIZE), False

    def _drop(self, count: int) -> None:
        if count:
            del self._buffer[:count]
            self.dropped_bytes += count

    def reset(self) -> None:
        self._buffer.clear()
        self.synced = False


def plausible_report(data: bytes | bytearray) -> bool:
    """Could these 24 bytes be a data report? Report id 1 and no LED id in two slots (all
    other bit patterns are valid bends, buttons and sensor values)."""
    if len(data) != REPORT_SIZE or data[0] != REPORT_ID:
        return False
    ids = [i for i in (data[5] & 0xF, data[6] >> 4, data[6] & 0xF, data[7] >> 4)
           if not i & 0x8]
    return len(set(ids)) == len(ids)


class LedUnwrapper:
    """Real LED readings wrap past ±512: unwrap by ±1024 when |value| ≥ 409 and it jumped ≥ 670
    from the previous sample of the same LED (DEVICES.md)."""

    def __init__(self) -> None:
        self._last: dict[int, list[int]] = {}

    def unwrap(self, reading: LedReading) -> tuple[int, int, int]:
        values = [reading.v2, reading.v1, reading.h]
        last = self._last.get(reading.led)
        if last is not None:
            for k in range(3):
                v = values[k]
                # Compare against the last unwrapped value: a wrapped reading sits near the
                # opposite edge, far from where the LED was.
                if abs(v) >= _WRAP_NEAR_EDGE and abs(v - last[k]) >= _WRAP_JUMP:
                    candidate = v - 1024 if v > 0 else v + 1024
                    if abs(candidate - last[k]) < abs(v - last[k]):
                        values[k] = candidate
        self._last[reading.led] = values
        return values[0], values[1], values[2]

    def forget(self, led: int) -> None:
        self._last.pop(led, None)

    def reset(self) -> None:
        self._last.clear()


@dataclass(frozen=True, slots=True)
class HeadCalibration:
    """Fine vertical offsets of the two sensor heads (radians) and their separation (m)."""

    head0_v: float = 0.0
    head1_v: float = 0.0
    separation: float = DEFAULT_SEPARATION_M


def parse_head_calibration(data: bytes | list[int]) -> HeadCalibration:
    """Feature report 0x06: signed 8-bit offsets in 1/32° then the separation in 0.1 inch.
    [unverified] layout: a separation outside 12..30 cm is not trusted (default kept)."""
    raw = bytes(data)
    if len(raw) < 4:
        return HeadCalibration()

    def s8(b: int) -> int:
        return b - 256 if b >= 128 else b

    h0 = math.radians(s8(raw[1]) / 32.0)
    h1 = math.radians(s8(raw[2]) / 32.0)
    separation = raw[3] * 0.1 * INCH
    if not 0.12 <= separation <= 0.30:
        separation = DEFAULT_SEPARATION_M
    return HeadCalibration(h0, h1, separation)


def parse_led_reference(data: bytes | list[int]) -> dict[int, np.ndarray]:
    """Feature report 0x0C (62 bytes): byte 1 glove type, then 10 LED reference positions as
    big-endian int16 (x, y, z) in 1/100 inch with x negated. Returns LED id → metres for the
    eight named LEDs; {} when the report is short."""
    raw = bytes(data)
    if len(raw) < 2 + 6 * N_LEDS:
        return {}
    out: dict[int, np.ndarray] = {}
    for led in range(N_LEDS):
        at = 2 + 6 * led
        x, y, z = (int.from_bytes(raw[at + 2 * k: at + 2 * k + 2], "big", signed=True)
                   for k in range(3))
        out[led] = np.array([-x, y, z], dtype=float) * (INCH / 100.0)
    return out


def build_led_reference(points: dict[int, np.ndarray], glove_type: int = 1) -> bytes:
    """Inverse of :func:`parse_led_reference` (tests, simulator)."""
    raw = bytearray([0x0C, glove_type]) + bytes(60)
    for led, p in points.items():
        units = np.round(np.asarray(p, dtype=float) / (INCH / 100.0)).astype(int)
        units[0] = -units[0]
        for k in range(3):
            raw[2 + 6 * led + 2 * k: 4 + 6 * led + 2 * k] = int(units[k]).to_bytes(
                2, "big", signed=True)
    return bytes(raw)


def led_position(v2: float, v1: float, h: float,
                 cal: HeadCalibration = HeadCalibration()) -> np.ndarray | None:
    """Stereo position (m) of one LED from its unwrapped raw values (DEVICES.md):
    v1 = atan(raw_v1/512) + head0_v, v2 = atan(raw_v2/512) + head1_v, h = atan(raw_h/512);
    z' = d / (tan v1 − tan v2); x = −sin(h)·z', y = tan(v1)·z' − d/2, z = cos(h)·z' − 2d.
    None when the two heads see it in parallel (no intersection in front of the tower)."""
    d = cal.separation
    a1 = math.atan(v1 / 512.0) + cal.head0_v
    a2 = math.atan(v2 / 512.0) + cal.head1_v
    ah = math.atan(h / 512.0)
    denom = math.tan(a1) - math.tan(a2)
    if denom <= 1e-6:
        return None
    zp = d / denom
    return np.array([-math.sin(ah) * zp, math.tan(a1) * zp - d / 2, math.cos(ah) * zp - 2 * d])


def in_usable_volume(position: tuple[float, ...] | np.ndarray | None) -> bool:
    """Is a hand position (m) one the towers can see (with the margin)?"""
    if position is None:
        return False
    return all(math.isfinite(c) and lo - USABLE_MARGIN <= c <= hi + USABLE_MARGIN
               for c, (lo, hi) in zip(position, USABLE_VOLUME, strict=True))


def led_raw_for_position(p: np.ndarray, cal: HeadCalibration = HeadCalibration()
                         ) -> tuple[float, float, float]:
    """Inverse of :func:`led_position`: (raw_v2, raw_v1, raw_h) before rounding."""
    d = cal.separation
    x, y, z = (float(c) for c in p)
    ah = math.atan2(-x, z + 2 * d)
    zp = math.hypot(x, z + 2 * d)
    t1 = (y + d / 2) / zp
    t2 = t1 - d / zp
    raw_v1 = 512.0 * math.tan(math.atan(t1) - cal.head0_v)
    raw_v2 = 512.0 * math.tan(math.atan(t2) - cal.head1_v)
    return raw_v2, raw_v1, 512.0 * math.tan(ah)


def consistent_matches(measured: dict[int, np.ndarray], reference: dict[int, np.ndarray]
                       ) -> list[int]:
    """LED ids whose pairwise distances agree with the reference within 20 %; the LED with the
    most disagreements is dropped until the rest agree (DEVICES.md)."""
    ids = sorted(led for led in measured if led in reference)
    while len(ids) >= 2:
        bad = dict.fromkeys(ids, 0)
        for i, a in enumerate(ids):
            for b in ids[i + 1:]:
                ref = float(np.linalg.norm(reference[a] - reference[b]))
                got = float(np.linalg.norm(measured[a] - measured[b]))
                if ref <= 1e-9 or abs(got - ref) > MATCH_TOLERANCE * ref:
                    bad[a] += 1
                    bad[b] += 1
        worst = max(ids, key=lambda k: bad[k])
        if bad[worst] == 0:
            break
        ids.remove(worst)
    return ids


def kabsch(reference: np.ndarray, measured: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Rotation R and translation t with measured ≈ R·reference + t (least squares, Kabsch /
    Horn), the full rotation including twist. None for fewer than 3 or collinear points."""
    if len(reference) < 3:
        return None
    ref_c = reference.mean(axis=0)
    mea_c = measured.mean(axis=0)
    p = reference - ref_c
    q = measured - mea_c
    u, s, vt = np.linalg.svd(p.T @ q)
    if s[1] < 1e-9 * max(s[0], 1e-12):
        return None
    sign = 1.0 if np.linalg.det(vt.T @ u.T) >= 0 else -1.0
    r = vt.T @ np.diag([1.0, 1.0, sign]) @ u.T
    return r, mea_c - r @ ref_c


def matrix_to_quat(r: np.ndarray) -> tuple[float, float, float, float]:
    """Rotation matrix → unit quaternion (w, x, y, z), w ≥ 0."""
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = (0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s)
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2
        q = ((r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s)
    elif r[1, 1] > r[2, 2]:
        s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2
        q = ((r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s)
    else:
        s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2
        q = ((r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s)
    n = math.sqrt(sum(c * c for c in q))
    w, x, y, z = (c / n for c in q)
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    return (w, x, y, z)


def quat_to_matrix(q: tuple[float, float, float, float]) -> np.ndarray:
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
