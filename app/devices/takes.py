"""Takes: raw glove frames recorded to a file, and a replay device that plays one back as if
it were live — every field bit for bit, so a replay drives the same puppet motion.

File format (little-endian), version 1::

    b"PSTAKE" | u16 version | u32 header length | header (UTF-8 JSON) | u32 frame count
    | frames: f64 t, u32 seq, u32 valid, u32 buttons, u8 flags, u16 source index,
              5 f64 bend, 5 f64 bend_norm, 2 f64 bend_range, [3 f64 position], [4 f64 orientation],
              u16 extras, extras × (u8 name length, name, f64 value)

``flags`` bit 0: position present, bit 1: orientation present, bit 2: calibrated. Files are
written atomically; a damaged or foreign file raises PuppetFileError naming it, and every
value is checked before it is used (a header that is ``[]`` or nested 100,000 deep, a NaN
bend). The studio's performance takes (``PSPERF``, :mod:`app.takes.take`) embed a device take
and a schedule: :func:`read_take` reads those too, so every take replays as a device.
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
from app.model.errors import PuppetFileError, shown
from app.model.io.atomic import atomic_write_bytes
from app.model.io.files import read_regular_file
from app.model.ranges import Range

MAGIC = b"PSTAKE"
PERFORMANCE_MAGIC = b"PSPERF"  # app.takes.take's performance take, which embeds a PSTAKE
VERSION = 1
MAX_HEADER = 1 << 20
MAX_TAKE_BYTES = 1 << 30
# No glove sits a kilometre from its receiver: a recorded position beyond is damage.
POSITION_LIMIT_M = 1000.0
# A performance take's ticks per second, its recording speed (slow motion down to 1/10) and
# where it sits on the timeline (seconds).
TAKE_RATE = Range(10.0, 1000.0, label="tick rate")
TAKE_SPEED = Range(0.1, 1.0, label="recording speed")
TAKE_START = Range(-1e7, 1e7, label="start")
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

    @property
    def duration(self) -> float:
        return self.frames[-1].t - self.frames[0].t if len(self.frames) > 1 else 0.0


def encode_take(frames: Sequence[GloveFrame], device: DeviceInfo | dict | None = None) -> bytes:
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
    header = json.dumps({
        "format": "puppet-studio-take", "version": VERSION, "device": device or {},
        "sources": sources, "created": datetime.now(UTC).isoformat(timespec="seconds"),
    }, sort_keys=True).encode("utf-8")
    return (MAGIC + _U16.pack(VERSION) + _U32.pack(len(header)) + header
            + _U32.pack(len(frames)) + bytes(body))


def decode_take(data: bytes, path: str | Path = "<take>") -> Take:
    """A device take (PSTAKE), or the device frames and schedule inside a performance take
    (PSPERF, :mod:`app.takes.take`): every studio take replays as a device."""
    bad = _complaint(path)
    if data.startswith(PERFORMANCE_MAGIC):
        header, inner, at = split_performance_take(data, path)
        take = decode_take(inner, path)
        schedule = performance_arrays(data, at, performance_header(header, path), path)[0]
        if len(schedule) and (schedule.min() < -1 or schedule.max() >= len(take.frames)):
            raise bad("its schedule names a frame the take does not have")
        take.schedule = schedule
        return take
    if not data.startswith(MAGIC):
        raise bad("it does not start like a Puppet Studio take")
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
    return Take(frames, device, str(header.get("created", "")))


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


def split_performance_take(data: bytes, path: str | Path) -> tuple[dict, bytes, int]:
    """The parts of a performance take (``PSPERF | u16 version | u32 n | JSON header | u32 m
    | device take``, then its arrays): the header, the embedded device take's bytes and the
    offset where the arrays start. Raises PuppetFileError naming the file."""
    bad = _complaint(path)
    try:
        (version,) = _U16.unpack_from(data, 6)
        (n,) = _U32.unpack_from(data, 8)
        if version > VERSION:
            raise bad(f"format version {version} is newer than this studio reads ({VERSION})")
        if n > MAX_HEADER:
            raise bad("the header is implausibly large")
        header = json_header(data[12:12 + n], path)
        at = 12 + n
        (m,) = _U32.unpack_from(data, at)
    except struct.error:
        raise bad("the file is cut short in its header") from None
    at += 4
    if at + m > len(data):
        raise bad("the file is cut short inside its frames")
    return header, data[at:at + m], at + m


@dataclass(frozen=True)
class PerformanceHeader:
    """The checked values of a performance take's header."""

    ticks: int
    preroll: int
    rate: float
    speed: float
    start: float
    element_ids: tuple[int, ...]
    armed: tuple[str, ...]
    has_inputs: bool
    columns: tuple[str, ...]

    @property
    def total_ticks(self) -> int:
        return self.ticks + self.preroll

    @property
    def array_bytes(self) -> list[int]:
        """Sizes of the arrays after the frames: schedule (i64) and lost-for (f64) per tick
        with the pre-roll, then inputs (f64 per column) and element transforms (4x4 f64 per
        element) per tick of the take proper when it has them."""
        sizes = [8 * self.total_ticks, 8 * self.total_ticks]
        if self.has_inputs:
            sizes += [8 * self.ticks * len(self.columns), 128 * self.ticks * len(self.element_ids)]
        return sizes


def performance_header(header: dict, path: str | Path) -> PerformanceHeader:
    """Every value of a performance take's header, checked before it sizes anything (a rate
    of 1e-300 would make an export render for ever, ``ticks: 1e999`` is no count)."""
    bad = _complaint(path)
    ids = header.get("element_ids", [])
    if not isinstance(ids, list) or not all(
            isinstance(i, int) and not isinstance(i, bool) and 0 <= i < 2**63 for i in ids):
        raise bad("the header's element ids are not a list of ids")
    armed = header.get("armed", [])
    if not isinstance(armed, list):
        raise bad("the header's armed channels are not a list")
    columns = header.get("columns", [])
    if not isinstance(columns, list) or not all(isinstance(c, str) for c in columns):
        raise bad("the header's input columns are not a list of names")
    return PerformanceHeader(
        ticks=header_whole(header, "ticks", bad), preroll=header_whole(header, "preroll", bad, 0),
        rate=header_number(header, "rate", TAKE_RATE, bad),
        speed=header_number(header, "speed", TAKE_SPEED, bad, 1.0),
        start=header_number(header, "start", TAKE_START, bad, 0.0),
        element_ids=tuple(ids), armed=tuple(map(str, armed)),
        has_inputs=header.get("has_inputs") is True, columns=tuple(columns))


def performance_arrays(data: bytes, at: int, header: PerformanceHeader, path: str | Path
                       ) -> list[np.ndarray]:
    """The arrays after a performance take's frames, flat, once their sizes match the header
    and every float in them is finite: schedule (int64), lost-for, then inputs and element
    transforms when the take has them."""
    bad = _complaint(path)
    sizes = header.array_bytes
    if at + sum(sizes) != len(data):
        raise bad(f"expected {at + sum(sizes)} bytes for {header.ticks} ticks, found "
                  f"{len(data)}")
    arrays = []
    for size in sizes:
        arrays.append(np.frombuffer(data, dtype="<f8" if arrays else "<i8", count=size // 8,
                                    offset=at).astype(np.float64 if arrays else np.int64))
        at += size
    if not all(np.isfinite(a).all() for a in arrays[1:]):
        raise bad("it holds a value that is not a finite number")
    return arrays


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
               device: DeviceInfo | dict | None = None) -> Path:
    """Atomic: a crash mid-write leaves the previous file (or none), never half a take.
    Raises PuppetFileError naming the file when it cannot be written (a missing folder, a
    read-only file, a full disk)."""
    return write_take_bytes(path, encode_take(frames, device))


def write_take_bytes(path: str | Path, data: bytes) -> Path:
    try:
        return atomic_write_bytes(path, data, keep_backup=False)
    except OSError as error:
        raise PuppetFileError(path, f"the take could not be saved: "
                                    f"{error.strerror or error}") from None


def read_take(path: str | Path) -> Take:
    """A take file of either format (see :func:`decode_take`)."""
    return decode_take(read_regular_file(path, MAX_TAKE_BYTES, "a take"), path)


class TakeRecorder:
    """Collects frames (the worker's ``on_frame`` can feed it) and saves them in one go."""

    def __init__(self, device: DeviceInfo | None = None) -> None:
        self.device = device
        self.frames: list[GloveFrame] = []

    def add(self, frame: GloveFrame) -> None:
        self.frames.append(frame)

    def extend(self, frames: Iterable[GloveFrame]) -> None:
        self.frames.extend(frames)

    def save(self, path: str | Path) -> Path:
        return write_take(path, self.frames, self.device)


class ReplayGlove(GloveDevice):
    """Plays a take. Paced replay waits the recorded gaps between frames (``speed`` scales
    them); frames come out exactly as recorded, recorded ``t`` included, so filters downstream
    reproduce the take. At the end: ``loop`` starts again, otherwise status FINISHED and
    ``read`` returns None."""

    kind = "take"

    def __init__(self, take: str | Path | Take, paced: bool = True, loop: bool = False,
                 speed: float = 1.0) -> None:
        super().__init__()
        if speed <= 0:
            raise DeviceError("replay speed must be positive")
        self.path = None if isinstance(take, Take) else Path(take)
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
        where = str(self.path) if self.path else "memory"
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
