"""Takes: frames recorded to a file and replayed as if live, bit for bit."""

from __future__ import annotations

import struct
import time
from pathlib import Path

import pytest
from devices_support import no_stray_threads  # noqa: F401

from app.devices.base import DeviceStatus
from app.devices.calibration import Calibrator
from app.devices.frame import GloveFrame, Valid
from app.devices.lucidgloves import LucidDecoder
from app.devices.one_euro import GloveFilter
from app.devices.registry import open_device
from app.devices.simulated import SimulatedGlove
from app.devices.takes import (
    ReplayGlove,
    TakeRecorder,
    decode_take,
    encode_take,
    read_take,
    write_take,
)
from app.devices.worker import DeviceWorker
from app.model.errors import PuppetFileError


def _frames() -> list[GloveFrame]:
    sim = SimulatedGlove("wave", paced=False)
    frames = [sim.sample(n, 100.0 + n / 120.0 + 1e-13 * n) for n in range(200)]
    lucid = LucidDecoder(4095).decode("A1B2C3D4E5F6G7P8IJ(AB)9(ZV)x", 102.0, 201)
    frames.append(lucid)
    frames.append(GloveFrame(t=103.0, bend=(1.0,) * 5, bend_norm=(0.1,) * 5,
                             valid=Valid.BENDS, calibrated=True, buttons=2**31))
    return frames


def test_a_take_round_trips_bit_for_bit(tmp_path: Path) -> None:
    frames = _frames()
    path = write_take(tmp_path / "show.take", frames, {"identity": "simulated"})
    take = read_take(path)
    assert take.frames == frames and take.device["identity"] == "simulated"
    pack = struct.Struct("<d")
    assert [pack.pack(f.t) for f in take.frames] == [pack.pack(f.t) for f in frames]
    assert take.frames[-2].extra("splay_thumb") == frames[-2].extra("splay_thumb")
    assert take.frames[0].orientation is not None and take.frames[-1].position is None
    assert path.stat().st_size < 200 * 220  # compact


def test_replay_plays_as_if_live_and_the_pipeline_reproduces(tmp_path: Path) -> None:
    frames = _frames()[:200]
    write_take(tmp_path / "a.take", frames)

    def pipeline(source: list[GloveFrame]) -> list[GloveFrame]:
        filt, cal = GloveFilter(), Calibrator()
        return [cal.apply(filt.apply(f)) for f in source]

    replay = open_device(f"take:{tmp_path / 'a.take'}")
    replay.paced = False
    with replay:
        played = [replay.read(0.5) for _ in range(200)]
        assert replay.read(0.01) is None and replay.status == DeviceStatus.FINISHED
    assert played == frames
    assert pipeline(played) == pipeline(frames)  # same puppet inputs, bit for bit


def test_paced_replay_keeps_the_recorded_timing() -> None:
    frames = [GloveFrame(t=5.0 + n * 0.02, bend=(0.0,) * 5, bend_norm=(0.0,) * 5)
              for n in range(16)]
    from app.devices.takes import Take

    replay = ReplayGlove(Take(frames))
    with replay:
        start = time.monotonic()
        got = [replay.read(1.0) for _ in range(16)]
        elapsed = time.monotonic() - start
    assert got == frames and 0.27 < elapsed < 0.6  # 15 gaps of 20 ms


def test_recording_from_a_worker(tmp_path: Path) -> None:
    glove = SimulatedGlove("talk", rate=240.0)
    recorder = TakeRecorder(glove.info)
    with DeviceWorker(glove, on_frame=recorder.add) as worker:
        worker.wait_frame(20, timeout=2.0)
    assert len(recorder.frames) >= 20
    take = read_take(recorder.save(tmp_path / "rec.take"))
    assert take.frames == recorder.frames and take.device["kind"] == "simulated"


def test_damaged_takes_name_the_file(tmp_path: Path) -> None:
    good = encode_take(_frames()[:10])
    cases = {"foreign.take": b"PK\x03\x04 a zip", "cut.take": good[:-7],
             "newer.take": good[:6] + b"\x09\x00" + good[8:], "stray.take": good + b"\x00"}
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)
        with pytest.raises(PuppetFileError) as err:
            read_take(tmp_path / name)
        assert name in str(err.value)
    with pytest.raises(PuppetFileError, match="absent.take: does not exist"):
        read_take(tmp_path / "absent.take")
    assert decode_take(good).frames == _frames()[:10]


def test_overwriting_a_take_is_atomic(tmp_path: Path) -> None:
    path = tmp_path / "t.take"
    write_take(path, _frames()[:5])
    write_take(path, _frames()[:7])
    assert len(read_take(path).frames) == 7
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.take"]  # no temp files left
