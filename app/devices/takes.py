"""Takes: raw glove frames recorded to a file, and a replay device that plays one back as if
it were live — every field bit for bit, so a replay drives the same puppet motion.

File format (little-endian), version 1::

    b"PSTAKE" | u16 version | u32 header length | header (UTF-8 JSON) | u32 frame count
    | frames: f64 t, u32 seq, u32 valid, u32 buttons, u8 flags, u16 source index,
              5 f64 bend, 5 f64 bend_norm, 2 f64 bend_range, [3 f64 position], [4 f64 orientation],
              u16 extras, extras × (u8 name length, name, f64 value)

``flags`` bit 0: position present, bit 1: orientation present, bit 2: calibrated. The header
also holds what the take was *recorded through* — the One Euro filter settings and the glove
calibration in front of the puppet (``filters``, ``calibration``; absent in older takes) — so
that whatever re-simulates the take (playback, bake, ``perform``, the studio) puts the same
filter and calibration in front of the same frames and gets the same hull. Files are written
atomically; a damaged or foreign file raises PuppetFileError naming it, and every value is
checked before it is used (a header that is ``[]`` or nested 100,000 deep, a NaN bend).

This module is the one home of the device take (PSTAKE). The studio's performance takes
(PSPERF) embed one; their format lives in :mod:`app.takes.take`, which hands a device
:class:`Take` with its schedule to :class:`ReplayGlove` to replay one as a device.
"""

from __future__ import annotations

import json
import math
import struct
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from app.devices.base import DeviceError, DeviceInfo, GloveDevice
from app.devices.frame import GloveFrame, Valid
from app.devices.one_euro import FilterSettings
from app.model.errors import PuppetFileError, shown
from app.model.glove_profile import GloveProfile, profile_from_json, profile_to_json
from app.model.io.atomic import atomic_write_bytes
from app.model.io.files import read_regular_file
from app.model.ranges import Range

MAGIC = b"PSTAKE"
VERSION = 1
MAX_HEADER = 1 << 20
MAX_TAKE_BYTES = 1 << 30
# No glove sits a kilometre from its receiver: a recorded position beyond is damage.
POSITION_LIMIT_M = 1000.0
_HEAD = struct.Struct("<dIIIBH")
_BENDS = struct.Struct("<12d")
_POS = struct.Struct("<3d")
_ORI = struct.Struct("<4d")
_U16 = struct.Struct("<H")
_U32 = struct.Struct("<I")
_F64 = struct.Struct("<d")
_HAS_POSITION, _HAS_ORIENTATION, _CALIBRATED = 1, 2, 4


@dataclass
class Take:
    frames: list[GloveFrame] = field(default_factory=list)
    device: dict = field(default_factory=dict)  # the recording device's DeviceInfo fields
    created: str = ""
    # a performance take's frame index fed at each tick (-1: none, the puppet held); None
    # for a device take, whose frames are fed one per tick
    schedule: np.ndarray | None = None
    # what the frames went through on their way to the puppet when recorded (None: not
    # recorded, an older take — whoever replays it uses its own)
    filters: FilterSettings | None = None
    calibration: GloveProfile | None = None

    @property
    def duration(self) -> float:
        return self.frames[-1].t - self.frames[0].t if len(self.frames) > 1 else 0.0


def encode_take(frames: Sequence[GloveFrame], device: DeviceInfo | dict | None = None, *,
                filters: FilterSettings | None = None,
                calibration: GloveProfile | None = None) -> bytes:
    sources: list[str] = []
    index: dict[str, int] = {}
    body = bytearray()
    for f in frames:
        if f.source not in index:
            index[f.source] = len(sources)
            sources.append(f.source)
        flags = ((_HAS_POSITION if f.position is not None else 0)
                 | (_HAS_ORIENTATION if f.orientation is not None else 0)
                 | (_CALIBRATED if f.calibrated else 0))
        body += _HEAD.pack(f.t, f.seq & 0xFFFFFFFF, int(f.valid), f.buttons & 0xFFFFFFFF, flags,
                           index[f.source])
        body += _BENDS.pack(*f.bend, *f.bend_norm, *f.bend_range)
        if f.position is not None:
            body += _POS.pack(*f.position)
        if f.orientation is not None:
            body += _ORI.pack(*f.orientation)
        body += _U16.pack(len(f.extras))
        for name, value in f.extras:
            raw = name.encode("utf-8")[:255]
            body += bytes([len(raw)]) + raw + _F64.pack(value)
    if isinstance(device, DeviceInfo):
        device = {"kind": device.kind, "identity": device.identity, "name": device.name,
                  "spec": device.spec, "serial": device.serial}
    fields: dict = {
        "format": "puppet-studio-take", "version": VERSION, "device": device or {},
        "sources": sources, "created": datetime.now(UTC).isoformat(timespec="seconds"),
    }
    if filters is not None:
        fields["filters"] = filters.to_dict()
    if calibration is not None:
        fields["calibration"] = json.loads(profile_to_json(calibration))
    header = json.dumps(fields, sort_keys=True).encode("utf-8")
    return (MAGIC + _U16.pack(VERSION) + _U32.pack(len(header)) + header
            + _U32.pack(len(frames)) + bytes(body))


def decode_take(data: bytes, path: str | Path = "<take>") -> Take:
    """A device take (PSTAKE). Raises PuppetFileError naming ``path``."""
    bad = _complaint(path)
    if not data.startswith(MAGIC):
        raise bad("it does not start like a Puppet Studio device take")
    try:
        (version,) = _U16.unpack_from(data, len(MAGIC))
        (header_len,) = _U32.unpack_from(data, len(MAGIC) + 2)
    except struct.error:
        raise bad("the file is cut short in its header") from None
    if version > VERSION:
        raise bad(f"format version {version} is newer than this studio reads ({VERSION})")
    if header_len > MAX_HEADER:
        raise bad("the header is implausibly large")
    at = len(MAGIC) + 6
    header = json_header(data[at:at + header_len], path)
    sources = header.get("sources", [])
    if not isinstance(sources, list):
        raise bad("the header is damaged (its sources are no list)")
    sources = [str(s) for s in sources]
    at += header_len
    frames: list[GloveFrame] = []
    try:
        (count,) = _U32.unpack_from(data, at)
        at += 4
        for n in range(count):
            frame, at = _frame(data, at, sources, n, bad)
            frames.append(frame)
    except (struct.error, IndexError, UnicodeDecodeError):
        raise bad(f"the file is cut short or damaged after {len(frames)} frames") from None
    if at != len(data):
        raise bad(f"{len(data) - at} stray bytes after the last frame")
    device = header.get("device") if isinstance(header.get("device"), dict) else {}
    filters, calibration = recorded_through(header, path)
    return Take(frames, device, str(header.get("created", "")), filters=filters,
                calibration=calibration)


def recorded_through(header: dict, path: str | Path
                     ) -> tuple[FilterSettings | None, GloveProfile | None]:
    """The filter settings and calibration a take's header says it was recorded through
    (None where it does not say: an older take)."""
    bad = _complaint(path)
    filters = calibration = None
    if "filters" in header:
        try:
            filters = FilterSettings.from_dict(header["filters"])
        except (KeyError, TypeError, ValueError, AttributeError):
            raise bad("the header's filter settings are damaged") from None
        values = [v for p in (*filters.bends, filters.position, filters.orientation)
                  for v in (p.min_cutoff, p.beta, p.d_cutoff)]
        if not all(math.isfinite(v) for v in values):
            raise bad("the header's filter settings hold a number that is not finite")
    if "calibration" in header:
        try:
            blob = json.dumps(header["calibration"]).encode("utf-8")
        except (TypeError, ValueError):
            raise bad("the header's calibration is damaged") from None
        try:
            calibration = profile_from_json(blob, path)
        except PuppetFileError:
            raise bad("the header's calibration is damaged") from None
    return filters, calibration


def _frame(data: bytes, at: int, sources: list[str], n: int, bad
           ) -> tuple[GloveFrame, int]:
    t, seq, valid, buttons, flags, src = _HEAD.unpack_from(data, at)
    at += _HEAD.size
    values = _BENDS.unpack_from(data, at)
    at += _BENDS.size
    position = orientation = None
    if flags & _HAS_POSITION:
        position = _POS.unpack_from(data, at)
        at += _POS.size
    if flags & _HAS_ORIENTATION:
        orientation = _ORI.unpack_from(data, at)
        at += _ORI.size
    (n_extras,) = _U16.unpack_from(data, at)
    at += 2
    extras = []
    for _ in range(n_extras):
        size = data[at]
        name = data[at + 1:at + 1 + size].decode("utf-8")
        at += 1 + size
        extras.append((name, _F64.unpack_from(data, at)[0]))
        at += 8
    if src >= len(sources):
        raise bad(f"frame {n + 1} names an unknown source")
    frame = GloveFrame(
        t=t, bend=values[0:5], bend_norm=values[5:10], bend_range=values[10:12],
        position=position, orientation=orientation, buttons=buttons,
        valid=Valid(valid & int(Valid.ALL)), seq=seq, source=sources[src],
        calibrated=bool(flags & _CALIBRATED), extras=tuple(extras))
    problem = frame_problem(frame)
    if problem:
        raise bad(f"frame {n + 1} {problem}")
    return frame, at


def frame_problem(frame: GloveFrame) -> str | None:
    """What makes a recorded frame unusable ("holds a bend that is not a finite number"), or
    None: a replayed NaN would reach the puppet, and the solvers would carry it to every
    vertex."""
    numbers = {"time": (frame.t,), "bend": frame.bend, "bend range": frame.bend_range,
               "position": frame.position or (), "orientation": frame.orientation or (),
               "extra value": tuple(v for _, v in frame.extras)}
    for what, values in numbers.items():
        if not all(math.isfinite(v) for v in values):
            return f"holds a {what} that is not a finite number"
    if not all(0.0 <= b <= 1.0 for b in frame.bend_norm):
        return "holds a normalised bend outside 0..1"
    if frame.position is not None and max(map(abs, frame.position)) > POSITION_LIMIT_M:
        return f"holds a position {POSITION_LIMIT_M:g} m or more from the receiver"
    if frame.orientation is not None and not 1e-6 < math.hypot(*frame.orientation) < 1e6:
        return "holds an orientation that is no rotation (a zero quaternion)"
    return None


def json_header(blob: bytes, path: str | Path) -> dict:
    """A take's JSON header: an object, nothing nested absurdly deep, no NaN or Infinity."""
    bad = _complaint(path)

    def refuse_constant(name: str) -> None:
        raise ValueError(name)

    try:
        header = json.loads(blob.decode("utf-8"), parse_constant=refuse_constant)
    except RecursionError:
        raise bad("the header is nested too deeply to be a take's") from None
    except (UnicodeDecodeError, ValueError):
        raise bad("the header is damaged") from None
    if not isinstance(header, dict):
        raise bad("the header is damaged (it is not a JSON object)")
    return header


def header_whole(header: dict, key: str, bad, default: int | None = None) -> int:
    """A non-negative whole number of the header (a count of ticks, frames)."""
    value = header.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < 2**40:
        raise bad(f"the header's {key} is not a count ({shown(value)})")
    return value


def header_number(header: dict, key: str, within: Range, bad,
                  default: float | None = None) -> float:
    """A number of the header in its declared range."""
    value = header.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int | float) or value not in within:
        raise bad(f"the header's {key} must be {within.phrase()}, not {shown(value)}")
    return float(value)


def _complaint(path: str | Path):
    def bad(message: str) -> PuppetFileError:
        return PuppetFileError(path, f"not a usable take: {message}")
    return bad


def write_take(path: str | Path, frames: Sequence[GloveFrame],
               device: DeviceInfo | dict | None = None, *,
               filters: FilterSettings | None = None,
               calibration: GloveProfile | None = None) -> Path:
    """Atomic: a crash mid-write leaves the previous file (or none), never half a take.
    Raises PuppetFileError naming the file when it cannot be written (a missing folder, a
    read-only file, a full disk)."""
    return write_take_bytes(path, encode_take(frames, device, filters=filters,
                                              calibration=calibration))


def write_take_bytes(path: str | Path, data: bytes) -> Path:
    try:
        return atomic_write_bytes(path, data, keep_backup=False)
    except OSError as error:
        raise PuppetFileError(path, f"the take could not be saved: "
                                    f"{error.strerror or error}") from None


def read_take(path: str | Path) -> Take:
    """A device take file (see :func:`decode_take`)."""
    return decode_take(read_regular_file(path, MAX_TAKE_BYTES, "a take"), path)


class TakeRecorder:
    """Collects frames (the worker's ``on_frame`` can feed it) and saves them in one go,
    with the filter and calibration they were performed through."""

    def __init__(self, device: DeviceInfo | None = None, *,
                 filters: FilterSettings | None = None,
                 calibration: GloveProfile | None = None) -> None:
        self.device = device
        self.filters = filters
        self.calibration = calibration
        self.frames: list[GloveFrame] = []

    def add(self, frame: GloveFrame) -> None:
        self.frames.append(frame)

    def extend(self, frames: Iterable[GloveFrame]) -> None:
        self.frames.extend(frames)

    def save(self, path: str | Path) -> Path:
        return write_take(path, self.frames, self.device, filters=self.filters,
                          calibration=self.calibration)


class ReplayGlove(GloveDevice):
    """Plays a take. Paced replay waits the recorded gaps between frames (``speed`` scales
    them); frames come out exactly as recorded, recorded ``t`` included, so filters downstream
    reproduce the take. At the end: ``loop`` starts again, otherwise status FINISHED and
    ``read`` returns None."""

    kind = "take"

    def __init__(self, take: str | Path | Take, paced: bool = True, loop: bool = False,
                 speed: float = 1.0, where: str | Path | None = None) -> None:
        """``take``: a device take file, or a Take already read (``where``: the file it came
        from, for the device's name)."""
        super().__init__()
        if speed <= 0:
            raise DeviceError("replay speed must be positive")
        self.path = None if isinstance(take, Take) else Path(take)
        self.where = Path(where) if where is not None else self.path
        self._take = take if isinstance(take, Take) else None
        self.paced = paced
        self.loop = loop
        self.speed = speed
        self._i = 0
        self._start = 0.0

    @property
    def take(self) -> Take:
        if self._take is None:
            assert self.path is not None
            self._take = read_take(self.path)
        return self._take

    @property
    def info(self) -> DeviceInfo:
        where = str(self.where) if self.where else "memory"
        return DeviceInfo("take", f"take:{where}", f"Take {where}", f"take:{where}")

    def _open(self) -> None:
        try:
            take = self.take
        except PuppetFileError as error:
            raise DeviceError(str(error)) from None
        if not take.frames:
            raise DeviceError(f"{self.info.name}: the take has no frames")
        self._i = 0
        self._start = time.monotonic()

    def _close(self) -> None:
        pass

    def _read(self, timeout: float) -> GloveFrame | None:
        schedule = self.take.schedule
        if not self.paced and schedule is not None:
            return self._read_scheduled(schedule, timeout)
        frames = self.take.frames
        if self._i >= len(frames):
            if not self.loop:
                self._mark_finished()
                time.sleep(max(0.0, min(timeout, 0.01)))
                return None
            self._i = 0
            self._start = time.monotonic()
        frame = frames[self._i]
        if self.paced:
            due = self._start + (frame.t - frames[0].t) / self.speed
            wait = due - time.monotonic()
            if wait > timeout:
                time.sleep(max(0.0, timeout))
                return None
            if wait > 0:
                time.sleep(wait)
        self._i += 1
        return frame

    def _read_scheduled(self, schedule: np.ndarray, timeout: float) -> GloveFrame | None:
        """An unpaced performance take, one tick per read: the frame fed at that tick, or
        None where the recording had none (the puppet held), so the run re-simulates it."""
        if self._i >= len(schedule):
            if not self.loop:
                self._mark_finished()
                time.sleep(max(0.0, min(timeout, 0.01)))
                return None
            self._i = 0
        index = int(schedule[self._i])
        self._i += 1
        return None if index < 0 else self.take.frames[index]
