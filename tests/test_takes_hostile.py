"""Damaged and hostile takes: every header and frame value is checked before it sizes or
drives anything, each refusal is one line naming the file — and every good studio take, of
either format, replays as a device (``perform --device take:FILE``)."""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import numpy as np
import pytest
from takes_support import frog, recorded_take

from app.devices.frame import GloveFrame
from app.devices.takes import ReplayGlove, encode_take, read_take
from app.model.errors import PuppetFileError
from app.takes.take import encode_performance_take, read_any_take


def _with_header(data: bytes, header: bytes) -> bytes:
    """A performance take whose JSON header is replaced."""
    (n,) = struct.unpack_from("<I", data, 8)
    return data[:8] + struct.pack("<I", len(header)) + header + data[12 + n:]


def _device_take_with_header(data: bytes, header: bytes) -> bytes:
    (n,) = struct.unpack_from("<I", data, 8)
    return data[:8] + struct.pack("<I", len(header)) + header + data[12 + n:]


def _header_of(data: bytes) -> dict:
    (n,) = struct.unpack_from("<I", data, 8)
    return json.loads(data[12:12 + n])


def _refused(path: Path) -> str:
    with pytest.raises(PuppetFileError) as caught:
        read_any_take(path)
    text = str(caught.value)
    assert text.startswith(f"{path}: not a usable take: ") and "\n" not in text, text
    assert len(text) < len(str(path)) + 200
    return caught.value.message


@pytest.fixture(scope="module")
def studio_take() -> bytes:
    take, _ = recorded_take(1.0)
    return encode_performance_take(take)


def _header_cases() -> list[tuple[str, object]]:
    deep = b"[" * 100_000 + b"]" * 100_000
    return [
        ("a list", b"[]"),
        ("ticks 1e999", {"ticks": 1e999}),
        ("ticks a string", {"ticks": "many"}),
        ("ticks negative", {"ticks": -5}),
        ("ticks 5000 digits", b'{"ticks": ' + b"9" * 5000 + b"}"),
        ("rate 1e-300", {"rate": 1e-300}),
        ("rate NaN", b'{"rate": NaN, "ticks": 1}'),
        ("rate Infinity", b'{"rate": Infinity, "ticks": 1}'),
        ("speed 0", {"speed": 0.0}),
        ("element ids of text", {"element_ids": ["jaw"]}),
        ("nested 100,000 deep", deep),
        ("not UTF-8", b"\xff\xfe{}"),
    ]


@pytest.mark.parametrize(("case", "change"), _header_cases(), ids=[c for c, _ in _header_cases()])
def test_a_damaged_performance_header_is_one_line(tmp_path: Path, studio_take: bytes, case,
                                                  change) -> None:
    if isinstance(change, dict):
        header = {**_header_of(studio_take), **change}
        blob = json.dumps(header).encode()
    else:
        blob = change
    path = tmp_path / "bad.pstake"
    path.write_bytes(_with_header(studio_take, blob))
    _refused(path)
    # the same file as a device replays (perform --device take:FILE) is refused the same way
    with pytest.raises(PuppetFileError, match="not a usable take"):
        read_take(path)


@pytest.mark.parametrize("blob", [b"[]", b"[" * 100_000 + b"]" * 100_000, b"7"])
def test_a_damaged_device_take_header_is_one_line(tmp_path: Path, blob: bytes) -> None:
    frames = [GloveFrame(t=0.01 * i, bend=(0.1,) * 5, bend_norm=(0.1,) * 5) for i in range(3)]
    path = tmp_path / "bad.take"
    path.write_bytes(_device_take_with_header(encode_take(frames), blob))
    assert "header is" in _refused(path)


@pytest.mark.parametrize(("field", "value", "words"), [
    ("bend", (0.1, math.nan, 0.1, 0.1, 0.1), "frame 3 holds a bend that is not a finite number"),
    ("bend_norm", (0.1, 0.2, math.inf, 0.1, 0.1), "frame 3 holds a normalised bend outside"),
    ("t", math.nan, "frame 3 holds a time that is not a finite number"),
    ("position", (0.0, 1e308, 0.0), "frame 3 holds a position 1000 m or more"),
    ("orientation", (0.0, 0.0, 0.0, 0.0), "frame 3 holds an orientation that is no rotation"),
    ("extras", (("joy_x", math.nan),), "frame 3 holds a extra value that is not a finite"),
])
def test_a_frame_that_is_not_finite_never_replays(tmp_path: Path, field, value, words) -> None:
    frames = [GloveFrame(t=0.01 * i, bend=(0.1,) * 5, bend_norm=(0.1,) * 5) for i in range(5)]
    kwargs = {"t": 0.02, "bend": (0.1,) * 5, "bend_norm": (0.1,) * 5, field: value}
    frames[2] = GloveFrame(**kwargs)
    path = tmp_path / "nan.take"
    path.write_bytes(encode_take(frames))
    assert words in _refused(path)


def test_every_studio_take_replays_as_a_device_and_reproduces_the_recording(
        tmp_path: Path, studio_take: bytes) -> None:
    """perform --device take:FILE.pstake: the performance take's frames are fed tick by tick
    as its schedule says, so the run reproduces the recorded hull bit for bit."""
    from app.control.performance import Performance, perform
    from app.takes.headless import headless_device

    take, live = recorded_take(1.0)
    path = tmp_path / "studio.pstake"
    path.write_bytes(studio_take)
    device = headless_device(f"take:{path}")
    device.open()
    report = perform(frog(), device, seconds=10.0, performance=Performance(frog()),
                     keep_vertices=True, measure=False)
    assert report.frames == take.total_ticks  # the take ended the run
    replayed = report.vertices[take.preroll:]
    assert len(replayed) == len(live)
    assert all(np.array_equal(a, b) for a, b in zip(replayed, live, strict=True))
    # paced, the same frames come out in their recorded order
    from app.takes.take import decode_performance_take, device_take

    paced = ReplayGlove(device_take(decode_performance_take(studio_take)), paced=True,
                        speed=1000.0)
    paced.open()
    seen = [paced.read(timeout=0.5) for _ in range(3)]
    assert seen == take.frames[:3]
