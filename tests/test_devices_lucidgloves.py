"""LucidGloves / OpenGloves: both encodings parsed, and a real byte stream played through a
pseudo-terminal into the real pyserial reader, including unplug and replug."""

from __future__ import annotations

import contextlib
import os
import time
from pathlib import Path

import pytest
from devices_support import no_stray_threads  # noqa: F401

from app.devices.base import DeviceStatus
from app.devices.frame import Button, Valid
from app.devices.lucidgloves import (
    SCALE_SUSTAIN,
    SCALE_WINDOW,
    LineError,
    LucidDecoder,
    LucidGlove,
    parse_line,
)
from app.devices.worker import DeviceWorker


def test_alpha_encoding_with_flags_splay_and_joints() -> None:
    s = parse_line("A100B2000C3000D4000E4095F2048G0P1024HIJM(AB)2048(EB)4095(ZV)0.5\n")
    assert s.curls == (100, 2000, 3000, 4000, 4095)
    assert s.joystick == (2048, 0) and s.trigger == 1024
    assert s.buttons == Button.JOY_CLICK | Button.TRIGGER | Button.A | Button.PINCH
    assert s.splay == (2048, 0, 0, 0, 4095) and ("ZV", "0.5") in s.info
    joints = "".join(f"({k}A{j}){(i * 4 + n) * 10}" for i, k in enumerate("ABCDE")
                     for n, j in enumerate("ABCD"))
    s = parse_line(joints)
    assert s.joints == tuple(range(0, 200, 10))
    assert s.curls[0] == 15  # curl of thumb = mean of its four joints (0, 10, 20, 30)


def test_legacy_encoding() -> None:
    s = parse_line("10&20&30&40&50&512&600&1&0&1&0&1&0")
    assert s.curls == (10, 20, 30, 40, 50) and s.joystick == (512, 600)
    assert s.buttons == Button.JOY_CLICK | Button.A | Button.GRAB


@pytest.mark.parametrize("line", ["", "garbage", "A1B2C3D4", "A1B2C3D4Ex", "1&2&3",
                                  "A1B2C3D4E5%", "1&2&x&4&5"])
def test_bad_lines_are_rejected_with_a_reason(line: str) -> None:
    with pytest.raises(LineError):
        parse_line(line)


def test_decoding_normalises_and_detects_the_analog_range() -> None:
    d = LucidDecoder()
    f = d.decode("A0B511C1023D0E0F1023G0P0(AB)1023", 0.0)
    assert f.bend_norm[1] == pytest.approx(511 / 1023) and f.bend_range == (0.0, 1023.0)
    assert f.extra("joy_x") == pytest.approx(1.0) and f.extra("joy_y") == pytest.approx(-1.0)
    assert f.extra("splay_thumb") == pytest.approx(1.0)
    assert f.valid == Valid.BENDS | Valid.BUTTONS
    assert d.decode("oops", 0.0) is None and d.bad_lines == 1


def test_one_line_above_1023_is_an_outlier_not_a_new_scale() -> None:
    d = LucidDecoder()
    full = d.decode("A1023B0C0D0E0", 0.0)
    assert full.bend_norm[0] == 1.0
    spike = d.decode("A4095B512C0D0E0", 0.001)  # line noise on an AVR glove
    assert d.analog_max == 1023 and d.outliers == 1
    assert not spike.is_valid(Valid.THUMB) and spike.is_valid(Valid.INDEX)
    assert spike.bend_norm[0] == 1.0  # the thumb keeps its last good bend
    assert d.decode("A1023B0C0D0E0", 0.002).bend_norm[0] == 1.0  # a full curl stays full


def test_a_sustained_range_above_1023_switches_to_the_esp32_scale() -> None:
    d = LucidDecoder()
    frames = [d.decode(f"A{2000 + n}B4095C0D0E0", n * 0.001) for n in range(SCALE_WINDOW)]
    assert d.analog_max == 4095
    assert not frames[SCALE_SUSTAIN - 2].is_valid(Valid.THUMB)  # held until it is sure
    last = frames[-1]
    assert last.is_valid(Valid.BENDS) and last.bend_norm[1] == 1.0
    assert last.bend_norm[0] == pytest.approx((2000 + SCALE_WINDOW - 1) / 4095)


@pytest.mark.parametrize("info", ["(ZV)1", "(ZG)0", "(ZH)1", "(ZV)1(ZG)0(ZH)0"])
def test_firmware_that_announces_itself_decides_the_scale(info: str) -> None:
    """The OpenGloves firmware that sends device info encodes curls on 0..4095."""
    d = LucidDecoder()
    f = d.decode(f"A1000B0C0D0E0{info}", 0.0)
    assert d.analog_max == 4095 and f.bend_norm[0] == pytest.approx(1000 / 4095)
    assert d.decode("A4095B0C0D0E0", 0.001).bend_norm[0] == 1.0


@pytest.mark.parametrize("line", ["A" + "9" * 400 + "B0C0D0E0", "1&2&3&4&" + "5" * 400,
                                  "A1B2C3D4E5F" + "9" * 400, "A-" + "1" * 50 + "B0C0D0E0"])
def test_a_400_digit_value_is_a_bad_line_not_an_error(line: str) -> None:
    d = LucidDecoder()
    assert d.decode(line, 0.0) is None and d.bad_lines == 1
    assert "digit number, which no glove sends" in d.last_problem


class Pty:
    """A pseudo-terminal standing in for the glove's USB serial port, reachable through a
    stable symlink (like /dev/serial/by-id) so it can be unplugged and plugged again."""

    def __init__(self, link: Path) -> None:
        self.link = link
        self.plug()

    def plug(self) -> None:
        self.master, self.slave = os.openpty()
        with contextlib.suppress(FileNotFoundError):
            self.link.unlink()
        self.link.symlink_to(os.ttyname(self.slave))

    def unplug(self) -> None:
        os.close(self.master)
        os.close(self.slave)
        self.master = self.slave = -1

    def send(self, data: bytes) -> None:
        os.write(self.master, data)

    def close(self) -> None:
        if self.master >= 0:
            self.unplug()


@pytest.fixture
def pty(tmp_path: Path):
    p = Pty(tmp_path / "ttyGLOVE")
    yield p
    p.close()


def test_real_byte_stream_through_a_pty(pty: Pty) -> None:
    glove = LucidGlove(str(pty.link), analog_max=4095)
    with glove:
        # a cut line first (as when opening mid-stream), then lines split across writes
        pty.send(b"00D12E3\nA4095B0C0D0E0F0G0P0J\nA10")
        pty.send(b"0B200C300D400E500F2048G2048P0\r\n1&2&3&4&5&0&0&0&0&0&1&0&0\n")
        frames = [glove.read(1.0) for _ in range(3)]
        assert glove.read(0.05) is None
    assert [f.bend[0] for f in frames] == [4095.0, 100.0, 1.0]
    assert frames[0].pressed(Button.A) and frames[2].pressed(Button.B)
    assert frames[1].bend == (100.0, 200.0, 300.0, 400.0, 500.0)
    assert glove.decoder.bad_lines == 1 and glove.status == DeviceStatus.CLOSED


def test_missing_port_is_reported_by_name(tmp_path: Path) -> None:
    glove = LucidGlove(str(tmp_path / "nothing"))
    with pytest.raises(Exception, match="nothing"):
        glove.open()


def test_unplug_and_replug_a_pty_glove(pty: Pty) -> None:
    worker = DeviceWorker(LucidGlove(str(pty.link)), reconnect_interval=0.1)
    with worker:
        deadline = time.monotonic() + 2.0
        while worker.status != DeviceStatus.OPEN and time.monotonic() < deadline:
            time.sleep(0.01)
        pty.send(b"A1B2C3D4E5\n")
        assert worker.wait_frame(0, timeout=2.0).bend == (1.0, 2.0, 3.0, 4.0, 5.0)
        pty.unplug()
        while worker.status != DeviceStatus.LOST and time.monotonic() < deadline + 1:
            time.sleep(0.01)
        assert worker.status == DeviceStatus.LOST
        time.sleep(0.3)  # stays lost while unplugged, keeps trying
        assert worker.status == DeviceStatus.LOST and worker.running
        pty.plug()
        replugged = time.monotonic()
        count = worker.frame_count
        frame = None
        while frame is None and time.monotonic() - replugged < 1.0:
            with contextlib.suppress(OSError):
                pty.send(b"A9B9C9D9E9\n")
            frame = worker.wait_frame(count, timeout=0.05)
        assert frame is not None and frame.bend == (9.0,) * 5
        assert time.monotonic() - replugged < 1.0
    assert not worker.running
