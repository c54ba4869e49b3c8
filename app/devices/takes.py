"""Takes: raw glove frames recorded to a file, and a replay device that plays one back as if
it were live — every field bit for bit, so a replay drives the same puppet motion.

File format (little-endian), version 1::

    b"PSTAKE" | u16 version | u32 header length | header (UTF-8 JSON) | u32 frame count
    | frames: f64 t, u32 seq, u32 valid, u32 buttons, u8 flags, u16 source index,
              5 f64 bend, 5 f64 bend_norm, 2 f64 bend_range, [3 f64 position], [4 f64 orientation],
              u16 extras, extras × (u8 name length, name, f64 value)

``flags`` bit 0: position present, bit 1: orientation present, bit 2: calibrated. Files are
written atomically; a damaged or foreign file raises PuppetFileError naming it.
"""

from __future__ import annotations

import json
import struct
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

from app.devices.base import DeviceError, DeviceInfo, GloveDevice
from app.devices.frame import GloveFrame, Valid
from app.model.errors import PuppetFileError
from app.model.io.atomic import atomic_write_bytes

MAGIC = b"PSTAKE"
VERSION = 1
MAX_HEADER = 1 << 20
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
    def bad(message: str) -> PuppetFileError:
        return PuppetFileError(path, f"not a usable take: {message}")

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
    try:
        header = json.loads(data[at:at + header_len].decode("utf-8"))
        sources = [str(s) for s in header.get("sources", [])]
    except (UnicodeDecodeError, ValueError, AttributeError, TypeError):
        raise bad("the header is damaged") from None
    at += header_len
    frames: list[GloveFrame] = []
    try:
        (count,) = _U32.unpack_from(data, at)
        at += 4
        for n in range(count):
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
            frames.append(GloveFrame(
                t=t, bend=values[0:5], bend_norm=values[5:10], bend_range=values[10:12],
                position=position, orientation=orientation, buttons=buttons,
                valid=Valid(valid & int(Valid.ALL)), seq=seq, source=sources[src],
                calibrated=bool(flags & _CALIBRATED), extras=tuple(extras)))
    except (struct.error, IndexError, UnicodeDecodeError):
        raise bad(f"the file is cut short or damaged after {len(frames)} frames") from None
    if at != len(data):
        raise bad(f"{len(data) - at} stray bytes after the last frame")
    device = header.get("device") if isinstance(header.get("device"), dict) else {}
    return Take(frames, device, str(header.get("created", "")))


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
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        raise PuppetFileError(path, f"cannot read the take ({error.strerror or error})") from None
    return decode_take(data, path)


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
