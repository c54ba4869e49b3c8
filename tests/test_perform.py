"""``python -m app perform``: the headless pipeline device → filter → calibration → control →
solver → skin. The acceptance numbers, a take that replays bit for bit, a glove that is
unplugged and plugged back in, and clear errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import PUPPETS

from app.cli import main
from app.control.performance import Performance, perform
from app.devices.base import DeviceError, DeviceInfo, DeviceLost, GloveDevice
from app.devices.frame import GloveFrame, Valid
from app.model.io.puppet_xml import load_puppet
from app.takes.headless import headless_device

FROG = PUPPETS / "frog.xml"


def test_perform_talk_on_the_frog_meets_the_acceptance_numbers(capsys):
    code = main(["perform", str(FROG), "--device", "simulated", "--script", "talk",
                 "--seconds", "5", "--json"])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    for key in ("frames", "latency_p50_ms", "latency_p99_ms", "mouth_open_corr",
                "lip_crossings"):
        assert key in report
    assert report["frames"] == 600  # 5 s at 120 Hz
    assert report["mouth_open_corr"] >= 0.9  # the mouth follows the hand
    assert report["mouth_open_max_deg"] > 30  # ... and really opens
    assert report["lip_crossings"] == 0
    # latency is reported, not judged here: speed targets are checked by `python -m app bench`
    # and the perform command itself, never by timed unit tests on a shared machine
    assert 0.0 < report["latency_p50_ms"] <= report["latency_p99_ms"]


def test_a_recorded_take_replays_to_the_same_puppet_motion_bit_for_bit(tmp_path):
    puppet = load_puppet(FROG)
    take = tmp_path / "talk.take"
    first = perform(puppet, headless_device("simulated", "wave"), 1.5, record=take,
                    keep_vertices=True, measure=False)
    assert take.exists() and first.record == str(take)
    again = perform(load_puppet(FROG), headless_device(f"take:{take}"), 1.5,
                    keep_vertices=True, measure=False)
    assert again.frames == first.frames == 180
    moved = max(float(np.abs(v - first.vertices[0]).max()) for v in first.vertices)
    assert moved > 0.05  # the take really moves the puppet
    for a, b in zip(first.vertices, again.vertices, strict=True):
        assert np.array_equal(a, b)


def test_a_reset_performance_plays_the_take_again_identically(tmp_path):
    perf = Performance(load_puppet(FROG))
    runs = [perform(perf.puppet, headless_device("simulated", "talk"), 0.5, performance=perf,
                    keep_vertices=True, measure=False) for _ in range(2)]
    assert all(np.array_equal(a, b) for a, b in zip(*(r.vertices for r in runs), strict=True))


class FlakyGlove(GloveDevice):
    """A glove that is unplugged after ``drop_at`` samples and only opens again after
    ``away_for`` failed attempts. First sample: the rest pose; then the hand is open."""

    kind = "test"

    def __init__(self, drop_at: int, away_for: int) -> None:
        super().__init__()
        self.drop_at, self.away_for = drop_at, away_for
        self.n, self.attempts, self.unplugged = 0, 0, False

    @property
    def info(self) -> DeviceInfo:
        return DeviceInfo("test", "test:flaky", "Flaky glove", "test:flaky")

    def _open(self) -> None:
        if self.unplugged:
            self.attempts += 1
            if self.attempts < self.away_for:
                raise DeviceError("flaky glove: not plugged in")
            self.unplugged = False

    def _close(self) -> None:
        pass

    def _read(self, timeout: float) -> GloveFrame | None:
        self.n += 1
        if self.n == self.drop_at:
            self.unplugged = True
            raise DeviceLost("flaky glove: unplugged")
        bend = (0.35,) * 5 if self.n == 1 else (0.05,) * 5
        return GloveFrame(t=self.n / 120 + 0.2 * self.attempts, bend=bend, bend_norm=bend,
                          valid=Valid.BENDS, seq=self.n, source="test")


def test_unplugged_the_puppet_holds_then_fades_to_rest_and_resumes_when_replugged():
    puppet = load_puppet(FROG)
    snaps = []
    report = perform(puppet, FlakyGlove(drop_at=60, away_for=12), 4.0, measure=False,
                     on_snapshot=lambda s: snaps.append((s.device, s.mouth_angle, s.lost_for)))
    assert report.frames == 480 and report.losses == 1
    status = [s[0] for s in snaps]
    angle = np.array([s[1] for s in snaps])
    lost = status.index("holding")
    open_angle = angle[lost - 1]
    assert open_angle > math.radians(30)  # the hand was open: so was the mouth
    holding = [i for i, s in enumerate(status) if s == "holding"]
    assert 0.45 <= len(holding) / 120 <= 0.55  # the grace period
    assert np.allclose(angle[holding], open_angle)  # holds the last pose
    fading = [i for i, s in enumerate(status) if s == "fading"]
    assert np.all(np.diff(angle[fading]) <= 1e-12)  # relaxes, never jumps back open
    rest = [i for i, s in enumerate(status) if s == "rest"]
    assert rest and abs(angle[rest[-1]]) < math.radians(0.5)  # closed at rest
    back = max(i for i, s in enumerate(status) if s != "live") + 1
    assert back < len(status) - 60
    assert angle[-1] > math.radians(30)  # resumed: the open hand opens the mouth again


def test_a_performance_steps_without_any_sample_yet():
    perf = Performance(load_puppet(FROG))
    snap = perf.step(None)
    assert snap.device == "waiting" and snap.index == 0
    assert np.abs(snap.vertices - perf.pipe.rest_vertices).max() < 1e-6
    with pytest.raises(ValueError):
        snap.vertices[0, 0] = 1.0  # snapshots are immutable


def test_bad_puppet_and_bad_device_give_one_line_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.xml"
    bad.write_text("<puppet", encoding="utf-8")
    assert main(["perform", str(bad), "--device", "simulated", "--seconds", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "bad.xml" in err
    assert main(["perform", str(FROG), "--device", "simulated", "--script", "dance",
                 "--seconds", "1"]) == 2
    assert "dance" in capsys.readouterr().err
    take = tmp_path / "broken.take"
    take.write_bytes(b"not a take")
    assert main(["perform", str(FROG), "--device", f"take:{take}", "--seconds", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "broken.take" in err


def test_perform_streams_over_vmc_osc_and_refuses_a_bad_target(capsys):
    import threading

    from pythonosc.dispatcher import Dispatcher
    from pythonosc.osc_server import ThreadingOSCUDPServer

    got: list[str] = []
    bones: set[str] = set()

    def heard(address: str, *args) -> None:
        got.append(address)
        if address == "/VMC/Ext/Bone/Pos":
            bones.add(str(args[0]))

    dispatcher = Dispatcher()
    dispatcher.set_default_handler(heard)
    server = ThreadingOSCUDPServer(("127.0.0.1", 0), dispatcher)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.01})
    thread.start()
    try:
        target = f"127.0.0.1:{server.server_address[1]}"
        assert main(["perform", str(FROG), "--device", "simulated:talk", "--seconds", "0.5",
                     "--vmc-out", target]) == 0
        import time

        end = time.monotonic() + 3
        while time.monotonic() < end and got.count("/VMC/Ext/Blend/Apply") < 60:
            time.sleep(0.01)
        assert got.count("/VMC/Ext/Blend/Apply") == 60  # one bundle per frame, 0.5 s at 120 Hz
        assert "Jaw" in bones  # the suggested humanoid map: the frog's jaw drives Jaw
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=2)
    capsys.readouterr()
    assert main(["perform", str(FROG), "--device", "simulated", "--seconds", "0.5",
                 "--vmc-out", "nowhere"]) == 2
    assert "HOST:PORT" in capsys.readouterr().err
