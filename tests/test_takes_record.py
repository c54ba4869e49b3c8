"""Recording, saving and replaying performance takes (no Qt)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from takes_support import frog, recorded_take

from app.control.performance import ClockedSimulatedGlove, Performance
from app.model.errors import PuppetFileError
from app.takes.bake import fill_inputs, resimulate
from app.takes.take import (
    NO_FRAME,
    RecordState,
    TakeLibrary,
    TakeRecording,
    channels_for,
    encode_performance_take,
    read_any_take,
    snapshot_inputs,
    write_performance_take,
)


def test_frog_channels_are_mouth_each_lip_motion_and_buttons():
    names = {c.name: c for c in channels_for(frog())}
    assert set(names) == {"mouth", "chain:1", "chain:2", "motion", "buttons"}
    assert names["chain:2"].fingers == {0}  # the thumb drives the lower lip
    assert names["chain:1"].fingers == {1, 2, 3, 4}
    assert names["mouth"].fingers == {0, 1, 2, 3, 4}


def test_playback_resimulates_the_recording_bit_for_bit(tmp_path):
    take, live = recorded_take(1.0)
    assert take.ticks == 120 and take.preroll == 12  # 0.1 s countdown at 120 Hz
    path = write_performance_take(tmp_path / "a.pstake", take)
    again = read_any_take(path)
    replayed = [s.vertices for s in resimulate(frog(), again)]
    assert len(replayed) == len(live) == 120
    assert all(np.array_equal(a, b) for a, b in zip(live, replayed, strict=True))
    assert np.array_equal(again.inputs, take.inputs)
    assert np.array_equal(again.element_transforms, take.element_transforms)


def test_countdown_keeps_nothing_and_counts_down():
    perf = Performance(frog())
    glove = ClockedSimulatedGlove("talk")
    glove.open()
    rec = TakeRecording(perf, countdown=0.5, seconds=0.25)
    assert rec.state == RecordState.COUNTDOWN and rec.countdown_left == pytest.approx(0.5)
    for _ in range(30):
        rec.step(glove.read())
    assert rec.countdown_left == pytest.approx(0.25) and rec.recorded_seconds == 0
    while rec.state != RecordState.DONE:
        rec.step(glove.read())
    take = rec.stop()
    assert take.duration == pytest.approx(0.25)


def test_slow_motion_take_plays_back_at_normal_speed():
    perf = Performance(frog())
    glove = ClockedSimulatedGlove("open-close")  # one open-close cycle every 2 s
    glove.open()
    rec = TakeRecording(perf, speed=0.5, countdown=0.0, seconds=1.0)
    ticks = 0
    while rec.state != RecordState.DONE:
        rec.step(glove.read())
        ticks += 1
    take = rec.stop()
    assert ticks == 240  # the performer acted for 2 s of wall time
    assert take.duration == pytest.approx(1.0)  # ... which is 1 s of take
    # the glove's 2 s cycle now fits in the 1 s take: bends span it twice as fast
    fed = [take.frame_at(k) for k in range(take.ticks)]
    stamps = [f.t for f in fed if f is not None]
    assert stamps[-1] - stamps[0] == pytest.approx(1.0, abs=0.02)
    middle = take.last_frame_at(take.ticks // 2)  # 0.5 s of take = 1 s of acting: wide open
    assert middle.bend[1] == pytest.approx(0.0, abs=0.01)
    # ... and shut again at the end: the cycle started shut
    assert take.last_frame_at(take.ticks - 1).bend[1] == pytest.approx(1.0, abs=0.01)
    fill_inputs(frog(), take)
    assert take.has_inputs and take.inputs.shape[0] == take.ticks


def test_unknown_channel_and_bad_speed_are_refused():
    perf = Performance(frog())
    with pytest.raises(ValueError, match="no such channel: tail"):
        TakeRecording(perf, armed=["tail"])
    with pytest.raises(ValueError, match="slow-motion speed"):
        TakeRecording(perf, speed=0.05)


def test_takes_are_stored_next_to_the_puppet(tmp_path):
    take, _ = recorded_take(1.0)
    library = TakeLibrary(tmp_path / "frog.xml")
    first = library.save(take, library.next_name())
    second = library.save(take, library.next_name())
    assert first == tmp_path / "frog.takes" / "take-001.pstake"
    assert second.name == "take-002.pstake"
    assert library.names() == ["take-001", "take-002"]
    assert library.load("take-002").ticks == take.ticks
    library.delete("take-001")
    assert library.names() == ["take-002"]


def test_a_damaged_take_names_the_file(tmp_path):
    take, _ = recorded_take(1.0)
    data = encode_performance_take(take)
    cut = tmp_path / "cut.pstake"
    cut.write_bytes(data[:-100])
    with pytest.raises(PuppetFileError, match="cut.pstake.*not a usable take"):
        read_any_take(cut)
    junk = tmp_path / "junk.pstake"
    junk.write_bytes(b"hello")
    with pytest.raises(PuppetFileError, match="junk.pstake"):
        read_any_take(junk)


def test_a_raw_device_take_plays_one_frame_per_tick(tmp_path):
    from app.devices.takes import write_take

    take, _ = recorded_take(1.0)
    raw = tmp_path / "raw.take"
    write_take(raw, take.frames[:50])
    again = read_any_take(raw)
    assert again.ticks == 50 and list(again.schedule) == list(range(50))
    assert NO_FRAME not in again.schedule


def test_recorded_inputs_follow_the_mouth():
    take, _ = recorded_take(1.0)
    aperture = take.column("aperture")
    angle = take.column("mouth_angle")
    assert np.corrcoef(aperture, angle)[0, 1] > 0.5  # the mouth opens with the hand
    assert len(snapshot_inputs(next(resimulate(frog(), take)))) == take.inputs.shape[1]


def test_takes_of_a_bundled_puppet_go_to_the_user_data_folder(monkeypatch, tmp_path):
    from conftest import PUPPETS

    take, _ = recorded_take(0.5)
    library = TakeLibrary(PUPPETS / "frog.xml")
    data = Path(os.environ["XDG_DATA_HOME"]) / "puppet-studio"  # conftest points it at tmp
    assert library.folder == data / "takes" / "frog.takes"
    saved = library.save(take)
    assert saved.is_file() and saved.is_relative_to(data)
    assert not (PUPPETS / "frog.takes").exists()
    assert TakeLibrary(PUPPETS / "frog.xml").names() == [saved.stem]
    monkeypatch.setenv("PUPPET_STUDIO_DATA_DIR", str(tmp_path / "mine"))
    assert TakeLibrary(PUPPETS / "frog.xml").folder == tmp_path / "mine" / "takes" / "frog.takes"
    # a copy of the frog outside the install folder keeps its takes beside it
    assert TakeLibrary(tmp_path / "frog.xml").folder == tmp_path / "frog.takes"


def test_the_countdown_counts_real_seconds_on_the_clock_it_is_given():
    """The studio's worker may tick slower than its rate: the countdown follows the clock
    (time.monotonic there), not the number of ticks."""
    now = [100.0]
    perf = Performance(frog())
    glove = ClockedSimulatedGlove("talk")
    glove.open()
    rec = TakeRecording(perf, countdown=3.0, clock=lambda: now[0])
    assert rec.state == RecordState.COUNTDOWN and rec.countdown_left == pytest.approx(3.0)
    for _ in range(10):  # ten slow ticks, 0.25 s apart: 2.5 s of the countdown, not 1/12 s
        now[0] += 0.25
        rec.step(glove.read())
    assert rec.state == RecordState.COUNTDOWN
    assert rec.countdown_left == pytest.approx(0.5)
    now[0] += 0.5
    rec.step(glove.read())
    assert rec.state == RecordState.RECORDING and rec.countdown_left == 0.0
    for _ in range(5):
        rec.step(glove.read())
    take = rec.stop()
    assert take.preroll == 11 and take.ticks == 5  # the countdown's ticks are the pre-roll


def test_a_take_recorded_through_a_custom_filter_replays_identically(tmp_path):
    """Playback, bake and perform put the take's own filter and calibration in front of the
    performance (not the default ones): the hull is the one the performer saw."""
    from app.control.performance import PerformanceConfig, perform
    from app.devices.one_euro import FilterSettings, OneEuroParams
    from app.model.glove_profile import FingerCalibration, GloveProfile
    from app.takes.bake import bake_take
    from app.takes.headless import headless_device

    laggy = FilterSettings(bends=(OneEuroParams(min_cutoff=0.4, beta=0.0, d_cutoff=1.0),) * 5)
    narrow = GloveProfile("simulated", [FingerCalibration(rest=0.1, minimum=0.05, maximum=0.7)
                                        for _ in range(5)])
    perf = Performance(frog(), PerformanceConfig(filters=laggy), profile=narrow)
    glove = ClockedSimulatedGlove("talk")
    glove.open()
    rec = TakeRecording(perf, countdown=0.1, seconds=0.5)
    live = []
    while rec.state != RecordState.DONE:
        counting = rec.state == RecordState.COUNTDOWN
        snap = rec.step(glove.read())
        if not counting:
            live.append(snap.vertices.copy())
    path = write_performance_take(tmp_path / "laggy.pstake", rec.stop())
    again = read_any_take(path)
    assert again.filters == laggy and again.calibration == narrow
    replayed = [s.vertices for s in resimulate(frog(), again)]  # no config given: the take's
    assert all(np.array_equal(a, b) for a, b in zip(live, replayed, strict=True))
    baked = bake_take(frog(), again, fps=120.0)
    assert np.array_equal(baked.vertices, np.asarray(live, dtype=np.float32))
    report = perform(frog(), headless_device(f"take:{path}"), 10.0,
                     performance=Performance(frog()), keep_vertices=True, measure=False)
    performed = report.vertices[again.preroll:]
    assert len(performed) == len(live)
    assert all(np.array_equal(a, b) for a, b in zip(live, performed, strict=True))
    # the same frames through the default filter and calibration give another hull
    again.filters = again.calibration = None
    other = [s.vertices for s in resimulate(frog(), again)]
    assert max(float(np.abs(a - b).max()) for a, b in zip(live, other, strict=True)) > 1e-3
