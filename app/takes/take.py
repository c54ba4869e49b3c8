"""Performance takes: what a puppeteer recorded, stored so playback re-simulates exactly.

A take holds, per fixed-rate tick of the :class:`~app.control.performance.Performance`:

- which raw device frame was fed to ``Performance.step`` (or none: the puppet held) and how
  long the device had been gone — the *schedule*; the raw frames themselves are kept as
  recorded (timestamps included), so feeding them again reproduces the hull bit for bit;
- the solver inputs the performance produced (openness per finger, bends, hand angles,
  whole-puppet transform, element transforms): for the timeline's curves, the VMC sender and
  a check that playback matches the recording.

Channels (what can be armed, layered and punched in): ``mouth`` (every finger that drives a
hand connection), ``chain:ID`` (the fingers driving connection ID), ``motion`` (the glove's
position and orientation: whole-puppet motion, yaw, reach) and ``buttons`` (expressions).

Slow-motion recording (speed ½ .. 1/10): the performer acts slowly in real time; the take's
timeline runs ``speed`` times as fast as the wall clock, so it plays back at normal speed.

This module is the one home of the performance take's file format (PSPERF, which embeds a
device take, PSTAKE, :mod:`app.devices.takes`). A take keeps the filter settings and the
calibration it was recorded through (inside its device take), and :func:`app.takes.bake.
resimulate` puts them back in front of the performance: playback, bake, ``perform`` and the
studio give the hull the performer saw, whatever the Data Glove dock is set to since.

Takes live next to their puppet in ``NAME.takes/`` (:class:`TakeLibrary`), one ``.pstake``
file each, written atomically; a damaged file raises PuppetFileError naming it. The takes of a
bundled sample puppet go to the user's data folder instead (``takes/NAME.takes/`` there, see
:mod:`app.model.io.locations`): the install folder is never written to.
"""

from __future__ import annotations

import copy
import json
import math
import re
import struct
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from app.control.connection_matrix import ConnectionMatrix, TargetKind
from app.devices.frame import GloveFrame
from app.devices.one_euro import FilterSettings
from app.devices.takes import MAGIC as DEVICE_MAGIC
from app.devices.takes import (
    MAX_HEADER,
    MAX_TAKE_BYTES,
    ReplayGlove,
    Take,
    decode_take,
    encode_take,
    header_number,
    header_whole,
    json_header,
    write_take_bytes,
)
from app.model.errors import PuppetFileError, shown
from app.model.glove_profile import GloveProfile
from app.model.io.files import read_regular_file
from app.model.puppet import Puppet
from app.model.ranges import Range

MAGIC = b"PSPERF"
VERSION = 1
SUFFIX = ".pstake"
# A take's ticks per second, its recording speed (slow motion down to 1/10) and where it sits
# on the timeline (seconds).
RATE = Range(10.0, 1000.0, label="tick rate")
SPEED = Range(0.1, 1.0, label="recording speed")
START = Range(-1e7, 1e7, label="start")
MIN_SPEED, MAX_SPEED = SPEED.low, SPEED.high
MOTION, BUTTONS, MOUTH = "motion", "buttons", "mouth"
_U16, _U32 = struct.Struct("<H"), struct.Struct("<I")
NO_FRAME = -1


# -- channels ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Channel:
    """A channel names the parts of a glove frame it owns."""

    name: str
    label: str
    fingers: frozenset[int] = frozenset()
    pose: bool = False  # position + orientation
    buttons: bool = False


def channels_for(puppet: Puppet, matrix: ConnectionMatrix | None = None) -> list[Channel]:
    """The puppet's channels: mouth, one per driven connection, motion, buttons."""
    matrix = matrix.rebound(puppet) if matrix is not None else ConnectionMatrix.of(puppet)
    rig = puppet.rig
    by_conn: dict[int, set[int]] = {}
    for entry in matrix.entries:
        if not entry.active or entry.target < 0:
            continue
        cid = entry.connection
        if entry.kind is TargetKind.EFFECTOR:
            cid = next((c for c in sorted(rig.connections)
                        if entry.target in rig.connection_elements(c)), -1)
        if cid in rig.connections:
            by_conn.setdefault(cid, set()).add(entry.finger)
    out = [Channel(MOUTH, "Mouth", frozenset(f for fs in by_conn.values() for f in fs))]
    for cid in sorted(by_conn):
        name = rig.connections[cid].name or f"connection {cid}"
        out.append(Channel(f"chain:{cid}", name.capitalize(), frozenset(by_conn[cid])))
    out.append(Channel(MOTION, "Whole-puppet motion", pose=True))
    out.append(Channel(BUTTONS, "Expressions (buttons)", buttons=True))
    return out


def all_channel_names(puppet: Puppet, matrix: ConnectionMatrix | None = None) -> frozenset[str]:
    return frozenset(c.name for c in channels_for(puppet, matrix))


# -- the take ---------------------------------------------------------------------------------
INPUT_COLUMNS = (
    [f"openness.{i}" for i in range(5)] + [f"bend.{i}" for i in range(5)]
    + [f"hand_angle.{i}" for i in range(5)] + ["aperture", "mouth_angle"]
    + [f"puppet_transform.{i}" for i in range(16)]
)


@dataclass(eq=False)
class PerformanceTake:
    """``schedule[k]`` is the index into ``frames`` fed at tick k (NO_FRAME: none, hold);
    ``lost_for[k]`` what was passed with it; ``inputs`` (ticks × INPUT_COLUMNS) and
    ``element_transforms`` (ticks × E × 4 × 4) the solver inputs produced (may be empty until
    :func:`app.takes.bake.resimulate` fills them)."""

    rate: float
    frames: list[GloveFrame]
    schedule: np.ndarray  # (ticks,) int64
    lost_for: np.ndarray  # (ticks,) float64
    inputs: np.ndarray = field(default_factory=lambda: np.zeros((0, len(INPUT_COLUMNS))))
    element_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    element_transforms: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4, 4)))
    armed: frozenset[str] = frozenset()
    speed: float = 1.0  # recording speed (0.1..1): the performer acted 1/speed times slower
    name: str = ""
    puppet: str = ""
    device: dict = field(default_factory=dict)
    created: str = ""
    start: float = 0.0  # where tick 0 sits on the timeline (punch-in), seconds
    preroll: int = 0  # ticks before tick 0 (the countdown): simulated on playback, not shown
    # the filter and calibration the frames went through when recorded (None: not known, an
    # older take; whoever replays it uses its own)
    filters: FilterSettings | None = None
    calibration: GloveProfile | None = None

    def __post_init__(self) -> None:
        self.schedule = np.asarray(self.schedule, dtype=np.int64)
        self.lost_for = np.asarray(self.lost_for, dtype=np.float64)
        if self.rate not in RATE:
            raise ValueError(f"a take's tick rate must be {RATE.phrase()} per second, not "
                             f"{shown(self.rate)}")
        if len(self.lost_for) != len(self.schedule):
            raise ValueError("schedule and lost_for differ in length")
        if len(self.schedule) and (self.schedule.max() >= len(self.frames)
                                   or self.schedule.min() < NO_FRAME):
            raise ValueError("the schedule names a frame the take does not have")
        if not MIN_SPEED - 1e-9 <= self.speed <= MAX_SPEED + 1e-9:
            raise ValueError(f"recording speed must be {MIN_SPEED}..{MAX_SPEED}")
        if not 0 <= self.preroll <= len(self.schedule):
            raise ValueError("the pre-roll is longer than the take")

    @property
    def ticks(self) -> int:
        """Ticks of the take proper (the pre-roll not counted)."""
        return int(len(self.schedule)) - self.preroll

    @property
    def total_ticks(self) -> int:
        return int(len(self.schedule))

    @property
    def duration(self) -> float:
        return self.ticks / self.rate

    @property
    def has_inputs(self) -> bool:
        return len(self.inputs) == self.ticks and self.ticks > 0

    def frame_at(self, tick: int) -> GloveFrame | None:
        """The frame fed at ``tick`` (None: hold); negative ticks reach into the pre-roll."""
        i = int(self.schedule[tick + self.preroll])
        return None if i == NO_FRAME else self.frames[i]

    def last_frame_at(self, tick: int) -> GloveFrame | None:
        """The newest frame fed at or before ``tick`` (what the puppet shows then)."""
        fed = self.schedule[: tick + self.preroll + 1]
        fed = fed[fed != NO_FRAME]
        return self.frames[int(fed[-1])] if len(fed) else None

    def column(self, name: str) -> np.ndarray:
        return self.inputs[:, INPUT_COLUMNS.index(name)]

    @staticmethod
    def from_device_frames(frames: Sequence[GloveFrame], rate: float, **kw) -> PerformanceTake:
        """One frame per tick, the way ``perform`` feeds an unpaced replay."""
        n = len(frames)
        return PerformanceTake(rate, list(frames), np.arange(n), np.zeros(n), **kw)


# -- recording --------------------------------------------------------------------------------
class RecordState:
    IDLE, COUNTDOWN, RECORDING, DONE = "idle", "countdown", "recording", "done"


class TakeRecording:
    """Record from a live performance. Call :meth:`step` instead of ``Performance.step`` each
    tick. The performance restarts from rest when the countdown begins (so playback, which
    starts from rest too, can re-simulate exactly); the countdown ticks are kept as the
    take's pre-roll (simulated on playback, never shown), then it records until :meth:`stop`
    (or ``seconds`` of *take* time). Speed < 1 records in slow motion.

    ``armed``: the channels this take will drive when layered (default: all). ``clock``:
    where the countdown's seconds come from — the studio passes ``time.monotonic``, so "3 s"
    are three real seconds however fast its worker ticks; without one (headless runs on the
    simulated clock) the countdown is ``countdown × rate`` ticks."""

    def __init__(self, performance, armed: Iterable[str] | None = None, speed: float = 1.0,
                 countdown: float = 3.0, seconds: float | None = None, name: str = "",
                 start: float = 0.0, clock: Callable[[], float] | None = None) -> None:
        if not MIN_SPEED - 1e-9 <= speed <= MAX_SPEED + 1e-9:
            raise ValueError(f"slow-motion speed must be between {MIN_SPEED} and {MAX_SPEED}")
        if countdown < 0:
            raise ValueError("the countdown cannot be negative")
        self.perf = performance
        self.rate = float(performance.config.rate_hz)
        known = all_channel_names(performance.puppet, performance.matrix)
        self.armed = frozenset(known if armed is None else armed)
        unknown = self.armed - known
        if unknown:
            raise ValueError(f"no such channel: {', '.join(sorted(unknown))}; "
                             f"the puppet has {', '.join(sorted(known))}")
        self.speed = float(speed)
        self.countdown = float(countdown)
        self.countdown_ticks = round(countdown * self.rate)
        self.clock = clock
        self._began = clock() if clock is not None else 0.0
        self.limit = None if seconds is None else round(seconds / self.speed * self.rate)
        self.name, self.start = name, float(start)
        counts = self.countdown > 0 if clock is not None else self.countdown_ticks > 0
        self.state = RecordState.COUNTDOWN if counts else RecordState.RECORDING
        self._tick = 0
        self._frames: list[GloveFrame] = []
        self._index: dict[int, int] = {}
        self._schedule: list[int] = []
        self._lost: list[float] = []
        self._inputs: list[np.ndarray] = []
        self._transforms: list[np.ndarray] = []
        self._preroll = 0
        self.device: dict = {}
        # what the performer's frames go through, kept with the take (copied: the session
        # may change either while the take is being recorded)
        self.filters: FilterSettings = performance.filter.settings
        self.calibration: GloveProfile = copy.deepcopy(performance.calibrator.profile)
        performance.reset()

    @property
    def countdown_left(self) -> float:
        """Seconds until recording starts (for the "3, 2, 1" overlay)."""
        if self.state != RecordState.COUNTDOWN:
            return 0.0
        if self.clock is not None:
            return max(0.0, self.countdown - (self.clock() - self._began))
        return max(0, self.countdown_ticks - self._tick) / self.rate

    def _counted_down(self) -> bool:
        if self.clock is not None:
            return self.clock() - self._began >= self.countdown
        return self._tick >= self.countdown_ticks

    @property
    def recorded_seconds(self) -> float:
        """Take time recorded so far (wall time × speed)."""
        return (len(self._schedule) - self._preroll) / self.rate * self.speed

    def step(self, frame: GloveFrame | None, lost_for: float = 0.0, **kw):
        if self.state == RecordState.DONE:
            return self.perf.step(frame, lost_for, **kw)
        snap = self.perf.step(frame, lost_for, **kw)
        counting = self.state == RecordState.COUNTDOWN
        if counting:
            self._tick += 1
            if self._counted_down():
                self.state = RecordState.RECORDING
        self._feed(frame, lost_for)
        if counting:
            self._preroll += 1
            return snap
        self._inputs.append(snapshot_inputs(snap))
        self._transforms.append(np.array(snap.element_transforms))
        if self.limit is not None and len(self._schedule) - self._preroll >= self.limit:
            self.state = RecordState.DONE
        return snap

    def _feed(self, frame: GloveFrame | None, lost_for: float) -> None:
        if frame is not None:
            key = id(frame)
            if key not in self._index:
                self._index[key] = len(self._frames)
                self._frames.append(frame)
            self._schedule.append(self._index[key])
        else:
            self._schedule.append(NO_FRAME)
        self._lost.append(float(lost_for))

    def stop(self) -> PerformanceTake:
        """The take (slow motion resampled to take time; its solver inputs are then empty
        until re-simulated, since the performance saw the frames at the slow pace)."""
        self.state = RecordState.DONE
        ids = np.asarray(self.perf.ids, dtype=np.int64)
        meta = dict(armed=self.armed, speed=self.speed, name=self.name,
                    puppet=self.perf.puppet.name, device=self.device,
                    created=datetime.now(UTC).isoformat(timespec="seconds"), start=self.start,
                    element_ids=ids, preroll=self._preroll, filters=self.filters,
                    calibration=self.calibration)
        if self.speed == 1.0:
            return PerformanceTake(
                self.rate, self._frames, np.asarray(self._schedule, np.int64),
                np.asarray(self._lost), inputs=np.asarray(self._inputs).reshape(
                    -1, len(INPUT_COLUMNS)),
                element_transforms=np.asarray(self._transforms).reshape(-1, len(ids), 4, 4),
                **meta)
        return _speed_up(self.rate, self._frames, self._schedule, self._lost, self.speed, meta)


def _speed_up(rate: float, frames: list[GloveFrame], schedule: list[int], lost: list[float],
              speed: float, meta: dict) -> PerformanceTake:
    """Slow motion → take time: wall tick j is take time j·speed/rate; take tick k is fed the
    newest frame fed at or before it, with each frame's timestamp compressed by ``speed``
    about the first one so the filters see the take-time pace."""
    from dataclasses import replace

    t0 = frames[0].t if frames else 0.0
    fast = [replace(f, t=t0 + (f.t - t0) * speed) for f in frames]
    n = int(math.floor(len(schedule) * speed + 1e-9))
    meta = {**meta, "preroll": min(n, int(math.floor(meta["preroll"] * speed + 1e-9)))}
    out_sched, out_lost = [], []
    last_fed = NO_FRAME
    for k in range(n):
        j = min(len(schedule) - 1, int(math.floor(k / speed + 1e-9)))
        window = [i for i in schedule[: j + 1] if i != NO_FRAME]
        newest = window[-1] if window else NO_FRAME
        out_sched.append(newest if newest != last_fed else NO_FRAME)
        last_fed = newest if newest != NO_FRAME else last_fed
        out_lost.append(lost[j] * speed)
    return PerformanceTake(rate, fast, np.asarray(out_sched, np.int64), np.asarray(out_lost),
                           **meta)


def snapshot_inputs(snap) -> np.ndarray:
    """One row of INPUT_COLUMNS from a FrameSnapshot."""
    hand = [snap.hand.angle.get(i, 0.0) if snap.hand is not None else 0.0 for i in range(5)]
    row = [*snap.openness, *snap.bends, *hand, snap.aperture, snap.mouth_angle,
           *np.asarray(snap.puppet_transform).reshape(-1)]
    return np.asarray(row, dtype=np.float64)


# -- file format ------------------------------------------------------------------------------
def encode_performance_take(take: PerformanceTake) -> bytes:
    """``PSPERF | u16 version | u32 n | JSON header | u32 n | device take (PSTAKE bytes)`` then
    little-endian arrays: schedule i64, lost_for f64, inputs f64, element transforms f64."""
    header = json.dumps({
        "format": "puppet-studio-performance-take", "version": VERSION, "rate": take.rate,
        "ticks": take.ticks, "armed": sorted(take.armed), "speed": take.speed,
        "name": take.name, "puppet": take.puppet, "created": take.created, "start": take.start,
        "columns": list(INPUT_COLUMNS), "has_inputs": take.has_inputs,
        "element_ids": [int(e) for e in take.element_ids], "preroll": take.preroll,
    }, sort_keys=True).encode("utf-8")
    frames = encode_take(take.frames, take.device, filters=take.filters,
                         calibration=take.calibration)
    parts = [MAGIC, _U16.pack(VERSION), _U32.pack(len(header)), header,
             _U32.pack(len(frames)), frames,
             take.schedule.astype("<i8").tobytes(), take.lost_for.astype("<f8").tobytes()]
    if take.has_inputs:
        parts.append(np.ascontiguousarray(take.inputs, dtype="<f8").tobytes())
        parts.append(np.ascontiguousarray(take.element_transforms, dtype="<f8").tobytes())
    return b"".join(parts)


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
        rate=header_number(header, "rate", RATE, bad),
        speed=header_number(header, "speed", SPEED, bad, 1.0),
        start=header_number(header, "start", START, bad, 0.0),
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


def _complaint(path: str | Path):
    def bad(message: str) -> PuppetFileError:
        return PuppetFileError(path, f"not a usable take: {message}")
    return bad


def decode_performance_take(data: bytes, path: str | Path = "<take>") -> PerformanceTake:
    """Every header value is checked before it sizes anything: a rate of 1e-300 would make an
    export render forever, ``ticks: 1e999`` is no count, a header that is ``[]`` no header."""
    def bad(message: str) -> PuppetFileError:
        return PuppetFileError(path, f"not a usable take: {message}")

    if not data.startswith(MAGIC):
        raise bad("it does not start like a Puppet Studio performance take")
    header, inner, at = split_performance_take(data, path)
    device_take = decode_take(inner, path)
    checked = performance_header(header, path)
    ticks, preroll, ids = checked.ticks, checked.preroll, checked.element_ids
    if checked.columns and list(checked.columns) != list(INPUT_COLUMNS):
        raise bad("the header does not match this studio's take layout")
    if checked.has_inputs and not checked.columns:
        raise bad("the header names no input columns for its inputs")
    has_inputs = checked.has_inputs
    arrays = performance_arrays(data, at, checked, path)
    kw = {}
    if has_inputs:
        kw = dict(inputs=arrays[2].reshape(ticks, len(INPUT_COLUMNS)),
                  element_transforms=arrays[3].reshape(ticks, len(ids), 4, 4))
    try:
        return PerformanceTake(
            checked.rate, device_take.frames, arrays[0], arrays[1],
            element_ids=np.asarray(ids, dtype=np.int64), armed=frozenset(checked.armed),
            speed=checked.speed, name=str(header.get("name", "")),
            puppet=str(header.get("puppet", "")), device=device_take.device,
            created=str(header.get("created", "")), start=checked.start, preroll=preroll,
            filters=device_take.filters, calibration=device_take.calibration, **kw)
    except ValueError as error:  # the take's own consistency checks, in plain words
        raise bad(str(error)) from None


def write_performance_take(path: str | Path, take: PerformanceTake) -> Path:
    return write_take_bytes(path, encode_performance_take(take))


def read_any_take(path: str | Path, rate: float = 120.0) -> PerformanceTake:
    """A performance take, or a raw device take (``perform --record``: one frame per tick at
    ``rate``). Raises PuppetFileError naming the file."""
    data = read_regular_file(path, MAX_TAKE_BYTES, "a take")
    if data.startswith(DEVICE_MAGIC):
        raw = decode_take(data, path)
        if not raw.frames:
            raise PuppetFileError(path, "not a usable take: it has no frames")
        return PerformanceTake.from_device_frames(
            raw.frames, rate, device=raw.device, created=raw.created, name=Path(path).stem,
            filters=raw.filters, calibration=raw.calibration)
    return decode_performance_take(data, path)


def device_take(take: PerformanceTake) -> Take:
    """The take as a device replays it: its frames, with the schedule (pre-roll included)
    saying which frame is fed at each tick, and what they were recorded through."""
    return Take(list(take.frames), dict(take.device), take.created,
                schedule=np.array(take.schedule, dtype=np.int64), filters=take.filters,
                calibration=take.calibration)


def replay_device(path: str | Path) -> ReplayGlove:
    """A take file of either format as an unpaced device: one tick per read, as recorded (a
    performance take by its schedule, a device take one frame per tick), so ``perform`` and
    the studio feed the performance exactly what was recorded. Raises PuppetFileError naming
    the file."""
    data = read_regular_file(path, MAX_TAKE_BYTES, "a take")
    if data.startswith(DEVICE_MAGIC):
        return ReplayGlove(decode_take(data, path), paced=False, where=path)
    return ReplayGlove(device_take(decode_performance_take(data, path)), paced=False,
                       where=path)


# -- several takes per puppet -----------------------------------------------------------------
class TakeLibrary:
    """The takes of one puppet: ``PUPPET.takes/NAME.pstake`` next to ``PUPPET.xml``, or in
    the user's data folder for a puppet bundled with the studio."""

    def __init__(self, puppet_path: str | Path) -> None:
        from app.model.io.locations import data_dir, is_bundled

        p = Path(puppet_path)
        if is_bundled(p):
            self.folder = data_dir() / "takes" / (p.stem + ".takes")
        else:
            self.folder = p.with_name(p.stem + ".takes")

    def names(self) -> list[str]:
        if not self.folder.is_dir():
            return []
        return sorted(f.stem for f in self.folder.glob(f"*{SUFFIX}") if not f.name.startswith("."))

    def path(self, name: str) -> Path:
        if not re.fullmatch(r"[^/\\:\0]+", name) or name.startswith("."):
            raise ValueError(f"{name!r} cannot be a take name")
        return self.folder / f"{name}{SUFFIX}"

    def next_name(self) -> str:
        used = set(self.names())
        n = 1
        while f"take-{n:03d}" in used:
            n += 1
        return f"take-{n:03d}"

    def save(self, take: PerformanceTake, name: str | None = None) -> Path:
        name = name or take.name or self.next_name()
        take.name = name
        self.folder.mkdir(parents=True, exist_ok=True)
        return write_performance_take(self.path(name), take)

    def load(self, name: str) -> PerformanceTake:
        take = read_any_take(self.path(name))
        take.name = name
        return take

    def delete(self, name: str) -> None:
        self.path(name).unlink(missing_ok=True)
