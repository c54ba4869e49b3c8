"""Hostile input, generated: seeded mutants of the bundled puppets, of recorded takes and of
every device's byte stream. Each must end in one of two ways — refused with one line (a
PuppetFileError or DeviceError whose text is one line; on the command line that line and exit
2), or accepted and performed with every vertex a finite number. Never a traceback, a hang
or a NaN.

The mutants are drawn from fixed seeds, so a failure names a mutant that fails again; the
counts keep the whole file to about a minute on a busy two-core machine. The command line is
run for real in a few cases."""

from __future__ import annotations

import json
import math
import os
import re
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO
from takes_support import recorded_take

from app.control.performance import ClockedSimulatedGlove, Performance, perform
from app.devices import p5_protocol as proto
from app.devices.frame import GloveFrame
from app.devices.lucidgloves import LucidDecoder
from app.devices.p5 import P5Decoder
from app.devices.takes import ReplayGlove, decode_take, encode_take
from app.devices.vmc_osc import POSITION_LIMIT_M, OscDecoder
from app.model.errors import PuppetFileError
from app.model.io.puppet_xml import load_puppet, validate_file
from app.model.ranges import declared_ranges, range_of
from app.model.rig import Link, Magnet, Superquadric
from app.model.skin_parameters import SkinLayer, SkinParameters
from app.takes.take import decode_performance_take, device_take, encode_performance_take

pytestmark = pytest.mark.timeout(240)  # a hang fails, it never blocks the suite

PUPPETS = REPO / "resources" / "puppets"
SAMPLES = ("frog", "teddy", "egg", "sheet", "lamp", "sharkfin")
ATTRIBUTE = re.compile(r'(\b[A-Z0-9]+)="([^"]*)"')
HOSTILE = ("-1", "0", "1", "2", "-0.5", "0.5", "1e300", "-1e300", "1e-300", "nan", "inf",
           "-inf", "1e999", "99999999999999999999", "9" * 400, "abc", "", " 1", "+1", "1_0",
           "0x10", "٣", "1e", "--1", "1e9", "-1e9", "7", "100000000", "euler", "verlet",
           "xpbd", "circumstance", "springs", "lock", "translation", "x" * 5000)


def _range_ends() -> tuple[str, ...]:
    """Both ends of every declared range, and just beyond: the values a dock accepts last."""
    ends: set[str] = set()
    for owner in (SkinParameters, SkinLayer, Link, Magnet, Superquadric):
        for declared in declared_ranges(owner).values():
            for value in (declared.low, declared.high):
                if abs(value) < 1e12:
                    ends.update((repr(value), repr(value * 1.01 + 0.01)))
    return tuple(sorted(ends))


VALUES = HOSTILE + _range_ends()


LINK_ENDS = re.compile(r'PARENT="(\d+)" CHILD="(\d+)"')


def _mutant(text: str, rng: np.random.Generator) -> str:
    """One to three edits: an attribute's value replaced (a hostile value, a range end, or
    another attribute's value), a link turned round or onto itself, an attribute dropped, a
    line repeated or deleted."""
    for _ in range(int(rng.integers(1, 4))):
        found = list(ATTRIBUTE.finditer(text))
        kind = rng.random()
        links = list(LINK_ENDS.finditer(text))
        if kind < 0.1 and links:
            m = links[int(rng.integers(len(links)))]
            parent, child = m.group(1), m.group(2)
            ends = (child, parent) if rng.random() < 0.5 else (child, child)
            text = text[:m.start()] + 'PARENT="{}" CHILD="{}"'.format(*ends) + text[m.end():]
        elif kind < 0.75:
            m = found[int(rng.integers(len(found)))]
            value = (VALUES[int(rng.integers(len(VALUES)))] if rng.random() < 0.6
                     else found[int(rng.integers(len(found)))].group(2))
            text = text[:m.start(2)] + value + text[m.end(2):]
        elif kind < 0.85:
            m = found[int(rng.integers(len(found)))]
            text = text[:m.start()] + text[m.end():]
        else:
            lines = text.splitlines(keepends=True)
            i = int(rng.integers(len(lines)))
            if rng.random() < 0.5:
                lines.insert(int(rng.integers(len(lines))), lines[i])
            else:
                del lines[i]
            text = "".join(lines)
    return text


def _one_line(error: Exception) -> str:
    text = str(error)
    assert text and "\n" not in text and "Traceback" not in text, text
    assert len(text) < 500, text  # long values are cut in the echo
    return text


def _performs_finite(puppet, seconds: float = 0.05) -> None:
    """A few frames of the simulated glove: every vertex finite (a skin that blows up is put
    back to its last good state, never shown)."""
    report = perform(puppet, ClockedSimulatedGlove("talk"), seconds,
                     performance=Performance(puppet), keep_vertices=True, measure=False)
    assert report.frames > 0
    assert all(np.isfinite(v).all() for v in report.vertices)


@pytest.fixture(scope="module")
def sample_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("fuzz-puppets")
    for name in SAMPLES:
        (folder / f"{name}.obj").write_bytes((PUPPETS / f"{name}.obj").read_bytes())
    return folder


@pytest.mark.parametrize("name", SAMPLES)
def test_puppet_mutants_are_refused_in_one_line_or_perform_finite(sample_folder: Path,
                                                                  name: str) -> None:
    rng = np.random.default_rng(sum(map(ord, name)))
    original = (PUPPETS / f"{name}.xml").read_text(encoding="utf-8")
    path = sample_folder / f"{name}.xml"
    outcomes = {"refused": 0, "performed": 0}
    for _ in range(12 if name == "frog" else 30):  # the frog is the slowest to perform
        path.write_text(_mutant(original, rng), encoding="utf-8")
        problems = validate_file(path)
        if problems:
            for problem in problems:
                assert str(problem).startswith(f"{path}"), str(problem)
                _one_line(problem)
            outcomes["refused"] += 1
            with pytest.raises(PuppetFileError):  # what validate refuses, loading refuses
                load_puppet(path)
            continue
        _performs_finite(load_puppet(path))
        outcomes["performed"] += 1
    assert outcomes["refused"] and outcomes["performed"], outcomes  # both paths exercised


def test_an_explicit_skin_at_the_docks_stiffest_performs_finite() -> None:
    """Once refused as unstable, now cut into stable pieces (issue 13)."""
    puppet = load_puppet(PUPPETS / "frog.xml")
    puppet.skin.solver = type(puppet.skin.solver)("verlet")
    puppet.skin.spring_constant = range_of(SkinParameters, "spring_constant").high
    performance = Performance(puppet)
    report = perform(puppet, ClockedSimulatedGlove("talk"), 0.5, performance=performance,
                     keep_vertices=True, measure=False)
    assert report.frames > 0
    assert all(np.isfinite(v).all() for v in report.vertices)
    assert performance.pipe.recoveries == 0


# -- takes -----------------------------------------------------------------------------------


def _byte_mutant(data: bytes, rng: np.random.Generator) -> bytes:
    data = bytearray(data)
    kind = rng.random()
    if kind < 0.35:  # flip bytes
        for _ in range(int(rng.integers(1, 8))):
            data[int(rng.integers(len(data)))] = int(rng.integers(256))
    elif kind < 0.55:  # cut short
        del data[int(rng.integers(len(data))):]
    elif kind < 0.7:  # insert junk
        at = int(rng.integers(len(data)))
        data[at:at] = rng.integers(0, 256, int(rng.integers(1, 40)), dtype=np.uint8).tobytes()
    else:  # a float of a frame becomes NaN, infinite or huge
        at = int(rng.integers(0, max(1, len(data) - 8)))
        data[at:at + 8] = struct.pack("<d", [math.nan, math.inf, -1e308, 1e300][
            int(rng.integers(4))])
    return bytes(data)


def _usable_take_frames(frames: list[GloveFrame]) -> None:
    for f in frames:
        assert all(math.isfinite(v) for v in (f.t, *f.bend, *f.bend_range))
        assert all(0.0 <= b <= 1.0 for b in f.bend_norm)


@pytest.mark.parametrize("kind", ["device", "performance"])
def test_take_mutants_are_refused_in_one_line_or_replay_finite(kind: str) -> None:
    take, _ = recorded_take(1.0)
    good = encode_performance_take(take) if kind == "performance" else encode_take(
        take.frames[:60])
    rng = np.random.default_rng(7 if kind == "device" else 8)
    accepted = 0
    puppet = load_puppet(PUPPETS / "egg.xml")  # any frames drive any puppet; the egg is quick
    for n in range(150):
        data = _byte_mutant(good, rng)
        try:
            if kind == "performance":  # replayed as a device by its schedule
                replay = device_take(decode_performance_take(data, "mutant.pstake"))
            else:
                replay = decode_take(data, "mutant.take")
        except PuppetFileError as error:
            assert _one_line(error).startswith("mutant.")
            continue
        accepted += 1
        _usable_take_frames(replay.frames)
        if accepted <= 2 and replay.frames:  # a few are performed through the take device
            device = ReplayGlove(replay, paced=False)
            device.open()
            report = perform(puppet, device, 0.1, performance=Performance(puppet),
                             keep_vertices=True, measure=False)
            assert all(np.isfinite(v).all() for v in report.vertices), n
    assert accepted  # some mutants (a flipped bend byte) are still good takes


# -- device streams --------------------------------------------------------------------------


def test_p5_streams_with_junk_never_raise_and_lose_only_what_the_junk_hits() -> None:
    rng = np.random.default_rng(5)
    reports = []
    for _ in range(3000):
        leds = tuple(proto.LedReading(int(led), *(int(v) for v in rng.integers(-511, 512, 3)))
                     for led in rng.permutation(8)[: int(rng.integers(0, 5))])
        reports.append(proto.build_report(tuple(int(b) for b in rng.integers(0, 64, 5)),
                                          int(rng.integers(0, 16)), leds))
    stream, hits = bytearray(), 0
    for report in reports:
        if rng.random() < 0.03:  # junk of any length, report ids and all
            stream += rng.integers(0, 256, int(rng.integers(1, 60)), dtype=np.uint8).tobytes()
            hits += 1
        stream += report
    s = proto.ReportStream()
    decoder = P5Decoder(reference={i: rng.normal(0, 0.05, 3) for i in range(8)})
    got = []
    at = 0
    while at < len(stream):
        size = int(rng.integers(1, 64))  # reads of every size
        got += s.feed(stream[at:at + size])
        at += size
    assert len(set(got) & set(reports)) >= len(reports) - 2 * hits - 2
    for n, raw in enumerate(got):
        frame = decoder.decode(raw, n / 60.0)
        assert frame is not None and all(math.isfinite(b) for b in frame.bend_norm)
        if frame.position is not None:
            assert proto.in_usable_volume(frame.position)


def test_lucidgloves_line_mutants_never_raise_and_stay_in_range() -> None:
    rng = np.random.default_rng(6)
    good = ["A100B200C300D400E500F512G512P0", "A1023B0C1023D0E1023(AB)512(BB)511JK",
            "A4095B4095C4095D4095E4095(ZV)1", "12&34&56&78&90&512&512&0&0&1&0&0&0"]
    alphabet = "ABCDEFGHIJKLMNOPZ()&-0123456789 \r\t\x00é"
    decoder = LucidDecoder()
    for _ in range(4000):
        line = list(good[int(rng.integers(len(good)))])
        for _ in range(int(rng.integers(0, 5))):
            at = int(rng.integers(len(line) + 1))
            if rng.random() < 0.2:
                line[at:at] = "9" * int(rng.integers(10, 400))  # absurd numbers
            else:
                line[at:at] = alphabet[int(rng.integers(len(alphabet)))]
        frame = decoder.decode("".join(line), 0.0)
        if frame is not None:
            assert all(0.0 <= b <= 1.0 for b in frame.bend_norm)
            assert all(math.isfinite(v) for v in (*frame.bend, *(x for _, x in frame.extras)))
    assert decoder.analog_max in (1023, 4095)


def test_osc_packet_mutants_never_raise_and_never_reach_the_puppet_absurd() -> None:
    from pythonosc.osc_message_builder import OscMessageBuilder

    rng = np.random.default_rng(9)

    def message(address: str, *args: tuple[object, str]) -> bytes:
        m = OscMessageBuilder(address)
        for value, kind in args:
            m.add_arg(value, kind)
        return m.build().dgram

    bad = [1e308, -1e308, math.nan, math.inf, 0.5, 2.0, -1.0, 1e-300]
    decoder = OscDecoder()
    for _ in range(3000):
        pick = rng.random()
        values = [(float(bad[int(rng.integers(len(bad)))]), "d") for _ in range(5)]
        if pick < 0.3:
            dgram = message("/glove/bend", *values)
        elif pick < 0.5:
            dgram = message("/glove/position", *values[:3])
        elif pick < 0.6:
            dgram = message("/glove/orientation", *values[:4])
        elif pick < 0.7:
            dgram = message("/VMC/Ext/Bone/Pos", ("RightIndexProximal", "s"), *values,
                            *values[:2])
        else:
            good = message("/glove/bend", *[(0.2, "f")] * 5)
            dgram = _byte_mutant(good, rng)
        frame = decoder.feed(dgram, 0.0)
        if frame is not None:
            assert all(0.0 <= b <= 1.0 for b in frame.bend_norm)
            assert all(math.isfinite(b) for b in frame.bend)
            if frame.position is not None:
                assert max(map(abs, frame.position)) <= POSITION_LIMIT_M
            if frame.orientation is not None:
                assert math.isclose(math.hypot(*frame.orientation), 1.0, rel_tol=1e-6)
    assert decoder.dropped > 1000


# -- the real command line -------------------------------------------------------------------


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    environment = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    return subprocess.run([sys.executable, "-m", "app", *args], cwd=REPO, capture_output=True,
                          text=True, timeout=180, env=environment)


def test_the_command_line_gives_one_line_and_exit_2_or_works(sample_folder: Path,
                                                              tmp_path: Path) -> None:
    rng = np.random.default_rng(12)
    # the frog: the one sample a glove performs (the others have no finger connected, and
    # perform refuses them in one line before a frame is made)
    original = (PUPPETS / "frog.xml").read_text(encoding="utf-8")
    refused = accepted = None
    while refused is None or accepted is None:
        text = _mutant(original, rng)
        path = sample_folder / ("refused.xml" if refused is None else "accepted.xml")
        path.write_text(text, encoding="utf-8")
        if validate_file(path):
            refused = refused or path
        else:
            accepted = accepted or path
    result = _cli("validate", str(refused))
    assert result.returncode == 2 and result.stdout == ""
    assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.stderr
    result = _cli("perform", str(accepted), "--seconds", "0.2", "--json")
    if result.returncode == 0:
        report = json.loads(result.stdout, parse_constant=lambda name: pytest.fail(name))
        assert report["frames"] > 0
    else:  # a mutant no finger can move any more: said in one line
        assert result.returncode == 2 and len(result.stderr.splitlines()) == 1, result.stderr
    take, _ = recorded_take(1.0)
    damaged = tmp_path / "damaged.pstake"
    damaged.write_bytes(encode_performance_take(take)[:-500])
    result = _cli("perform", str(PUPPETS / "egg.xml"), "--device", f"take:{damaged}",
                  "--seconds", "0.2")
    assert result.returncode == 2 and len(result.stderr.splitlines()) == 1
    assert "not a usable take" in result.stderr and "Traceback" not in result.stderr
    (n,) = struct.unpack_from("<I", damaged.read_bytes(), 8)
    good = encode_performance_take(take)
    damaged.write_bytes(good[:8] + struct.pack("<I", 2) + b"[]" + good[12 + n:])  # header []
    result = _cli("export", str(PUPPETS / "egg.xml"), "--take", str(damaged), "--out",
                  str(tmp_path / "egg.glb"))
    assert result.returncode == 2 and len(result.stderr.splitlines()) == 1, result.stderr
    assert "the header is damaged (it is not a JSON object)" in result.stderr
    assert not (tmp_path / "egg.glb").exists()
