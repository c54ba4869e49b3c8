"""The P5 path: byte-exact 24-byte reports built from the protocol facts, fed through the real
decoder and the real device code over a fake hidapi handle."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from devices_support import FakeHid, no_stray_threads  # noqa: F401

from app.devices import p5_protocol as proto
from app.devices.base import DeviceLost, DeviceStatus
from app.devices.frame import Button, Valid, quat_from_yaw_pitch_roll
from app.devices.one_euro import quat_angle
from app.devices.p5 import MOUSE_OFF, MOUSE_ON, P5Decoder, P5Glove
from app.devices.worker import DeviceWorker


def _report_from_bits(fields: list[tuple[int, int, int]]) -> bytes:
    """Independent encoder: set ``width`` bits at MSB-first bit ``start`` for each field."""
    bits = ["0"] * 192
    for start, width, value in fields:
        text = format(value & ((1 << width) - 1), f"0{width}b")
        bits[start:start + width] = list(text)
    return bytes(int("".join(bits[i:i + 8]), 2) for i in range(0, 192, 8))


def test_hand_built_report_decodes_to_the_protocol_fields() -> None:
    # device order index, middle, ring, pinky, thumb at bits 8, 14, 20, 26, 32
    report = _report_from_bits([
        (0, 8, 1), (8, 6, 63), (14, 6, 0), (20, 6, 21), (26, 6, 42), (32, 6, 5),
        (40, 4, 0b0101), (44, 4, 3), (48, 4, 0x8), (52, 4, 6), (56, 4, 0xF),
        (60, 10, -1), (70, 10, 256), (80, 10, -512),  # slot 0: v2, v1, h
        (120, 10, 100), (130, 10, -200), (140, 10, 511),  # slot 2
    ])
    assert report[:8] == bytes([0x01, 0xFC, 0x05, 0x6A, 0x14, 0x53, 0x86, 0xFF])
    r = proto.parse_report(report)
    assert r.valid and r.leds_ok
    assert r.bends == (5, 63, 0, 21, 42)  # thumb first
    assert r.buttons == Button.A | Button.C
    assert r.leds == (proto.LedReading(3, -1, 256, -512), proto.LedReading(6, 100, -200, 511))
    # the encoder used by simulator and bench agrees with the hand-built bits
    again = proto.parse_report(proto.build_report(r.bends, r.buttons, r.leds))
    assert (again.bends, again.buttons, again.leds) == (r.bends, r.buttons, r.leds)


def test_not_a_data_report_is_invalid_not_an_error() -> None:
    assert not proto.parse_report(bytes(24)).valid  # report id 0
    assert not proto.parse_report(bytes([1] * 23)).valid  # short
    assert not proto.parse_report([1] + [300] * 23).valid  # not bytes
    dup = proto.build_report((1, 2, 3, 4, 5), 0, (proto.LedReading(4, 0, 0, 0),) * 2)
    r = proto.parse_report(dup)
    assert r.valid and not r.leds_ok and r.leds == () and "twice" in r.problem


def test_100k_random_reports_never_crash_and_are_flagged() -> None:
    rng = np.random.default_rng(20080)
    data = rng.integers(0, 256, size=(100_000, 24), dtype=np.uint8)
    data[::2, 0] = 1  # half claim to be data reports, so the LED paths are exercised too
    decoder = P5Decoder(reference={i: rng.normal(0, 0.05, 3) for i in range(8)})
    invalid = 0
    for n, row in enumerate(data):
        raw = row.tobytes()
        report = proto.parse_report(raw)
        assert report.valid == (raw[0] == 1)
        if not report.valid:
            invalid += 1
        elif n % 4 == 0:  # the whole decoder (unwrap, stereo, Kabsch) on a quarter of them
            frame = decoder.frame(report, float(n))
            assert frame.is_valid(Valid.BENDS)
            if frame.position is not None:
                assert all(math.isfinite(c) for c in frame.position)
    assert invalid == int((data[:, 0] != 1).sum()) > 40_000
    for size in (0, 1, 23, 25, 48):
        assert not proto.parse_report(rng.integers(0, 256, size, dtype=np.uint8).tobytes()).valid


def test_stream_shifted_by_16_bytes_is_resynchronised() -> None:
    reports = [proto.build_report((i, 2 * i, 3, 4, 5), i % 16) for i in range(1, 5)]
    stream = bytes([0, 7, 7, 7, 7, 7, 7, 7, 0, 9, 9, 9, 9, 9, 9, 9]) + b"".join(reports)
    chunks = [stream[i:i + 24] for i in range(0, len(stream), 24)]
    s = proto.ReportStream()
    got = [r for c in chunks for r in s.feed(c)]
    assert got == reports and s.dropped_bytes == 16
    assert s.feed(reports[0][:20]) == [] and s.feed(reports[0][20:]) == [reports[0]]


def test_led_values_that_wrap_past_512_are_unwrapped() -> None:
    u = proto.LedUnwrapper()
    seq = [480, 500, 505, 514, 530, 500, 470]
    wrapped = [v - 1024 if v > 511 else v for v in seq]
    got = [u.unwrap(proto.LedReading(2, w, w, 0))[1] for w in wrapped]
    assert got == seq
    # a genuine big move that is not near an edge is kept
    assert u.unwrap(proto.LedReading(2, 0, -200, 0))[1] == -200


def test_stereo_position_recovers_a_known_point() -> None:
    cal = proto.HeadCalibration()
    for p in ([0.05, 0.10, 0.60], [-0.3, -0.4, 0.45], [0.4, 0.3, 0.9]):
        raw = proto.led_raw_for_position(np.array(p), cal)
        assert all(-512 <= r < 512 for r in raw)
        back = proto.led_position(*(round(r) for r in raw), cal)
        assert back is not None and np.linalg.norm(back - p) < 0.02


def _hand_reference() -> dict[int, np.ndarray]:
    """Eight LEDs spread over a hand-sized frame (metres)."""
    pts = [(0.0, 0.0, 0.0), (-0.06, 0.02, 0.06), (-0.07, -0.02, 0.05), (0.0, 0.03, 0.07),
           (0.05, 0.02, 0.10), (0.07, 0.0, 0.02), (0.0, -0.03, 0.0), (0.06, -0.03, 0.03)]
    return {i: np.array(p) for i, p in enumerate(pts)}


def _report_for_pose(ref, q, origin, leds, bends=(10, 20, 30, 40, 50), buttons=0) -> bytes:
    rot = proto.quat_to_matrix(q)
    readings = []
    for led in leds:
        raw = proto.led_raw_for_position(rot @ ref[led] + origin)
        v2, v1, h = (round(r) for r in raw)
        readings.append(proto.LedReading(led, v2, v1, h))
    return proto.build_report(bends, buttons, tuple(readings))


def test_orientation_with_twist_from_four_leds_by_kabsch() -> None:
    ref = _hand_reference()
    decoder = P5Decoder(reference=ref)
    origin = np.array([0.05, 0.0, 0.40])
    for yaw, pitch, roll in ((0.5, 0.2, 0.35), (-0.3, 0.0, 1.0), (0.0, 0.0, 0.0)):
        q = quat_from_yaw_pitch_roll(yaw, pitch, roll)
        frame = decoder.decode(_report_for_pose(ref, q, origin, (0, 1, 4, 5)), 1.0)
        assert frame is not None and frame.is_valid(Valid.POSITION | Valid.ORIENTATION)
        assert math.degrees(quat_angle(frame.orientation, q)) < 6.0
        assert np.linalg.norm(np.array(frame.position) - origin) < 0.02
        y, p, r = frame.yaw_pitch_roll()
        assert abs(r - roll) < 0.1  # the twist the plane-normal method would lose


def test_led_dropout_keeps_bends_and_position_only() -> None:
    ref = _hand_reference()
    decoder = P5Decoder(reference=ref)
    q = quat_from_yaw_pitch_roll(0.2, 0.0, 0.0)
    origin = np.array([0.0, 0.05, 0.5])
    decoder.decode(_report_for_pose(ref, q, origin, (0, 1, 4)), 0.0)
    frame = decoder.decode(_report_for_pose(ref, q, origin, (4,), bends=(1, 2, 3, 4, 63)), 0.01)
    assert frame.is_valid(Valid.BENDS | Valid.POSITION)
    assert not frame.is_valid(Valid.ORIENTATION) and frame.orientation is None
    assert np.linalg.norm(np.array(frame.position) - origin) < 0.03  # placed with the last R
    assert frame.bend == (1.0, 2.0, 3.0, 4.0, 63.0) and frame.bend_norm[4] == 1.0
    none = decoder.decode(proto.build_report((0, 0, 0, 0, 0)), 0.02)
    assert none.position is None and not none.is_valid(Valid.POSITION)


def test_feature_reports_parse() -> None:
    ref = _hand_reference()
    back = proto.parse_led_reference(proto.build_led_reference(ref))
    assert all(np.allclose(back[i], ref[i], atol=0.0003) for i in range(8))
    cal = proto.parse_head_calibration([6, 32, 0xE0, 79, 0, 0])  # +1°, −1°, 7.9 in
    assert math.isclose(math.degrees(cal.head0_v), 1.0) and math.isclose(cal.separation, 0.20066)
    assert proto.parse_head_calibration([6, 0, 0, 0, 0, 0]).separation == 0.2007  # untrusted


def test_device_turns_mouse_emulation_off_and_restores_it() -> None:
    reports = [proto.build_report((i, 0, 0, 0, 63), Button.B) for i in range(3)]
    handle = FakeHid(chunks=reports, features={
        0x09: [9, 1, 7], 0x0C: proto.build_led_reference(_hand_reference())})
    glove = P5Glove(serial="ABC", handle_factory=lambda: handle)
    with glove:
        assert handle.sent[0] == MOUSE_OFF
        frames = [glove.read(0.2) for _ in range(3)]
        assert glove.read(0.02) is None  # timeout, no data
        assert glove.status == DeviceStatus.LIVE
    assert handle.sent[-1] == MOUSE_ON and handle.closed
    assert [f.bend[0] for f in frames] == [0.0, 1.0, 2.0]
    assert all(f.pressed(Button.B) and f.bend_norm[4] == 1.0 for f in frames)
    assert glove.firmware == (1, 7) and glove.identity == "p5:ABC"
    assert len(glove.decoder.reference) == 8


class _EndlessHid(FakeHid):
    def read(self, max_length: int, timeout_ms: int = 0) -> list[int]:
        if not self.plugged:
            raise OSError("read error")
        time.sleep(0.004)
        return list(proto.build_report((5, 6, 7, 8, 9)))


def test_unplug_sets_lost_and_replug_resumes_within_a_second() -> None:
    handle = _EndlessHid()
    statuses: list[DeviceStatus] = []
    worker = DeviceWorker(P5Glove(handle_factory=lambda: handle), on_status=statuses.append)
    with worker:
        assert worker.wait_frame(0, timeout=2.0) is not None
        handle.plugged = False  # unplugged: hidapi raises on every call
        deadline = time.monotonic() + 2.0
        while worker.status != DeviceStatus.LOST and time.monotonic() < deadline:
            time.sleep(0.005)
        assert worker.status == DeviceStatus.LOST and worker.lost_since is not None
        time.sleep(0.3)
        count = worker.frame_count
        handle.plugged = True
        replugged = time.monotonic()
        assert worker.wait_frame(count, timeout=1.0) is not None
        assert time.monotonic() - replugged < 1.0
        assert worker.status == DeviceStatus.LIVE and worker.lost_since is None
        assert worker.stats().reconnects >= 1
    assert not worker.running
    assert DeviceStatus.LOST in statuses and statuses[-1] == DeviceStatus.CLOSED
    assert handle.sent[-1] == MOUSE_ON


@pytest.mark.parametrize("bad", [b"", b"\x01", bytes(range(24))])
def test_decoder_drops_what_is_not_a_report(bad: bytes) -> None:
    decoder = P5Decoder()
    assert decoder.decode(bad, 0.0) is None and decoder.invalid_reports == 1


def _varied_reports(count: int, seed: int) -> list[bytes]:
    """Reports whose data bytes are often 1 (bends of 0 and 1, LED values of 1), so a 1 inside
    a report would be taken for a report start by a naive search."""
    rng = np.random.default_rng(seed)
    reports = []
    for _ in range(count):
        leds = tuple(proto.LedReading(int(led), int(rng.integers(-3, 4)), 1,
                                      int(rng.integers(-3, 4)))
                     for led in rng.permutation(8)[: int(rng.integers(0, 5))])
        bends = tuple(int(b) for b in rng.choice([0, 1, 4, 16, 63], 5))
        reports.append(proto.build_report(bends, int(rng.integers(0, 16)), leds))
    return reports


@pytest.mark.parametrize("junk", [*range(1, 26), 47, 48, 49, 100, 1000])
def test_the_stream_realigns_after_any_number_of_junk_bytes(junk: int) -> None:
    """Junk of every length between reports: every report but none is lost (the old search
    looked only 8 and 16 bytes ahead and froze for good after 1, 2, 3, 5 ... junk bytes)."""
    rng = np.random.default_rng(junk)
    reports = _varied_reports(1000, junk)
    noise = rng.integers(0, 256, junk, dtype=np.uint8).tobytes()
    noise = noise.replace(b"\x01", b"\x02")  # junk that never looks like a start
    stream = b"".join(reports[:500]) + noise + b"".join(reports[500:])
    s = proto.ReportStream()
    got = []
    for at in range(0, len(stream), 24):  # hidapi reads of 24 bytes, now out of step
        got += s.feed(stream[at:at + 24])
    assert got == reports  # not one lost: the junk sits between two reports
    assert s.dropped_bytes == junk and s.synced


def test_junk_full_of_report_ids_costs_at_most_the_reports_it_hits() -> None:
    rng = np.random.default_rng(11)
    reports = _varied_reports(600, 11)
    stream = bytearray()
    for n, report in enumerate(reports):
        stream += report
        if n % 50 == 25:  # junk that does look like starts, and cuts into the next report
            stream += bytes([1]) * int(rng.integers(1, 30)) + rng.integers(
                0, 256, int(rng.integers(1, 30)), dtype=np.uint8).tobytes()
    s = proto.ReportStream()
    got = [r for at in range(0, len(stream), 17) for r in s.feed(stream[at:at + 17])]
    assert len(set(got) & set(reports)) >= len(reports) - 2 * 12 - 1
    assert all(proto.plausible_report(r) or proto.parse_report(r).valid for r in got)


class _JunkHid(FakeHid):
    """A glove whose interface sends only noise (never a pair of report starts)."""

    def read(self, max_length: int, timeout_ms: int = 0) -> list[int]:
        time.sleep(0.002)
        return [0x55] * max_length


def test_a_stream_that_stays_garbled_is_reported_lost_not_left_open() -> None:
    glove = P5Glove(handle_factory=_JunkHid)
    glove.open()
    try:
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline:
            try:
                assert glove.read(0.05) is None
            except DeviceLost:
                break
            assert "out of step" in glove.last_error
        assert glove.status == DeviceStatus.LOST
        assert "held no usable report (the data stream is garbled)" in glove.last_error
    finally:
        glove.close()


def test_positions_outside_the_usable_volume_are_flagged_invalid() -> None:
    ref = _hand_reference()
    decoder = P5Decoder(reference=ref)
    rot = np.eye(3)
    for origin, inside in (([0.0, 0.0, 0.6], True), ([0.0, 0.0, 20.0], False),
                           ([3.0, 0.0, 0.6], False), ([0.0, -1.0, 1.5], False)):
        leds = []
        for led in (0, 3, 4, 5):
            raw = proto.led_raw_for_position(rot @ ref[led] + np.array(origin))
            leds.append(proto.LedReading(led, *(int(np.clip(round(r), -512, 511)) for r in raw)))
        decoder.reset()
        frame = decoder.decode(proto.build_report((1, 2, 3, 4, 5), 0, tuple(leds)), 0.0)
        assert frame.is_valid(Valid.BENDS)  # the bends stay valid either way
        assert frame.is_valid(Valid.POSITION) == inside
        assert (frame.position is not None) == inside
    assert decoder.implausible_positions == 3
