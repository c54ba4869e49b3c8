"""OSC / VMC in over UDP on 127.0.0.1: VRM finger bones become curls, our /glove namespace
works, malformed packets are dropped and never stop the receiver."""

from __future__ import annotations

import math
import socket

import pytest
from devices_support import no_stray_threads  # noqa: F401
from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
from pythonosc.osc_message_builder import OscMessageBuilder

from app.devices.frame import Valid
from app.devices.registry import open_device
from app.devices.vmc_osc import VMC_PORT, OscDecoder, OscGlove


def _msg(address: str, *args) -> bytes:
    m = OscMessageBuilder(address)
    for a in args:
        m.add_arg(a)
    return m.build().dgram


def _bone(name: str, degrees: float):
    """A VMC bone message rotating ``degrees`` about z."""
    half = math.radians(degrees) / 2
    m = OscMessageBuilder("/VMC/Ext/Bone/Pos")
    for a in (name, 0.0, 0.0, 0.0, 0.0, 0.0, math.sin(half), math.cos(half)):
        m.add_arg(a)
    return m.build()


def _vmc_frame(curls: dict[str, float]) -> bytes:
    """One bundle per frame, as VMC senders do: every bone of every finger."""
    b = OscBundleBuilder(IMMEDIATELY)
    for finger, degrees in curls.items():
        for part in ("Proximal", "Intermediate", "Distal"):
            b.add_content(_bone(f"Right{finger}{part}", degrees))
    b.add_content(_bone("Hips", 45.0))  # other humanoid bones are ignored
    b.add_content(OscMessageBuilder("/VMC/Ext/OK").build())
    return b.build().dgram


@pytest.fixture
def glove():
    g = OscGlove(port=0)
    g.open()
    yield g
    g.close()


def _send(port: int, *dgrams: bytes) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for d in dgrams:
            s.sendto(d, ("127.0.0.1", port))


def test_vmc_finger_bones_become_curls(glove: OscGlove) -> None:
    assert glove.bound_port > 0
    _send(glove.bound_port, _vmc_frame({"Thumb": 30.0, "Index": 90.0, "Middle": 0.0,
                                        "Ring": 45.0, "Little": 60.0}))
    frame = glove.read(1.0)
    assert frame is not None and frame.is_valid(Valid.BENDS)
    assert frame.bend == pytest.approx((90.0, 270.0, 0.0, 135.0, 180.0), abs=1e-3)
    assert frame.bend_norm == pytest.approx((1 / 3, 1.0, 0.0, 0.5, 2 / 3), abs=1e-5)


def test_glove_namespace_and_malformed_packets(glove: OscGlove) -> None:
    port = glove.bound_port
    _send(port,
          b"\x00\x01garbage that is not OSC",
          b"#bundle\x00\xff",  # a truncated bundle
          _msg("/glove/bend", 0.1, 0.2, 0.3),  # three values, needs five
          _msg("/glove/bend", "a", "b", "c", "d", "e"),
          _msg("/some/other/address", 1.0),  # unknown: ignored, not an error
          _msg("/glove/bend", 0.1, 0.2, 0.3, 0.4, 0.5),
          _msg("/glove/position", 0.1, 0.2, 0.6),
          _msg("/glove/orientation", 2.0, 0.0, 0.0, 0.0),
          _msg("/glove/buttons", 5))
    frames = [glove.read(1.0) for _ in range(4)]
    assert frames[0].bend_norm == pytest.approx((0.1, 0.2, 0.3, 0.4, 0.5))
    last = frames[-1]
    assert last.position == pytest.approx((0.1, 0.2, 0.6))
    assert last.orientation == (1.0, 0.0, 0.0, 0.0)  # normalised
    assert last.buttons == 5 and last.is_valid(Valid.ALL)
    assert glove.decoder.dropped == 4 and glove.read(0.05) is None


def test_decoder_survives_random_datagrams() -> None:
    import numpy as np

    rng = np.random.default_rng(7)
    d = OscDecoder()
    good = _msg("/glove/finger", 2, 0.75)
    for n in range(3000):
        raw = rng.integers(0, 256, int(rng.integers(0, 80)), dtype=np.uint8).tobytes()
        if n % 3 == 0:
            raw = b"/glove/bend\x00,fffff\x00\x00" + raw  # plausible header, garbage body
        d.feed(raw, 0.0)
    frame = d.feed(good, 1.0)
    assert frame is not None and frame.bend_norm[2] == 0.75


def test_default_port_is_vmc() -> None:
    assert open_device("osc").port == VMC_PORT == 39539
    assert open_device("osc:9000").port == 9000


def _typed(address: str, kind: str, *args) -> bytes:
    """A message with every argument of one OSC type ('d': float64, so ±1e308 survives)."""
    m = OscMessageBuilder(address)
    for a in args:
        m.add_arg(a, kind)
    return m.build().dgram


@pytest.mark.parametrize("bad", [1e308, -1e308, math.nan, math.inf, 2.0, -0.75])
def test_absurd_bends_never_reach_the_puppet(bad: float) -> None:
    d = OscDecoder()
    good = d.feed(_typed("/glove/bend", "d", 0.1, 0.2, 0.3, 0.4, 0.5), 0.0)
    assert good is not None and good.bend_norm == (0.1, 0.2, 0.3, 0.4, 0.5)
    assert d.feed(_typed("/glove/bend", "d", 0.1, bad, 0.3, 0.4, 0.5), 0.01) is None
    finger = OscMessageBuilder("/glove/finger")
    finger.add_arg(2, "i")
    finger.add_arg(bad, "d")
    assert d.feed(finger.build().dgram, 0.02) is None
    assert d.dropped == 2
    kept = d.frame(0.03)
    assert kept.bend == (0.1, 0.2, 0.3, 0.4, 0.5)  # the last good bends, nothing else


def test_a_slight_overshoot_is_clamped_not_dropped() -> None:
    frame = OscDecoder().feed(_typed("/glove/bend", "d", -0.02, 1.03, 0.5, 0.5, 0.5), 0.0)
    assert frame.bend == (0.0, 1.0, 0.5, 0.5, 0.5) and frame.bend_norm[1] == 1.0


@pytest.mark.parametrize("message", [
    _typed("/glove/position", "d", 0.0, 1e308, 0.0),
    _typed("/glove/position", "d", 0.0, 102.0, 0.0),
    _typed("/glove/orientation", "d", 1e308, 0.0, 0.0, 1e308),
])
def test_absurd_positions_and_orientations_are_dropped(message: bytes) -> None:
    d = OscDecoder()
    assert d.feed(message, 0.0) is None and d.dropped == 1


def test_loopback_by_default_all_interfaces_on_request() -> None:
    local = open_device("osc:9000")
    assert local.host == "127.0.0.1" and local.info.spec == "osc:9000"
    anywhere = open_device("osc:0.0.0.0:9000")
    assert anywhere.host == "0.0.0.0" and anywhere.port == 9000
    assert "all interfaces" in anywhere.info.name
    # the spec round-trips, so the studio reopens the same listener next time
    again = open_device(anywhere.info.spec)
    assert (again.host, again.port) == ("0.0.0.0", 9000)


def test_listening_on_all_interfaces_takes_packets_sent_to_this_machines_address() -> None:
    glove = open_device("osc:0.0.0.0:0")
    glove.open()
    try:
        assert glove._socket.getsockname()[0] == "0.0.0.0"
        _send(glove.bound_port, _msg("/glove/bend", 0.1, 0.2, 0.3, 0.4, 0.5))
        frame = None
        for _ in range(50):
            frame = glove.read(0.05)
            if frame is not None:
                break
        assert frame is not None and frame.bend_norm[2] == pytest.approx(0.3)
    finally:
        glove.close()


@pytest.mark.parametrize("spec", ["osc:port", "osc:0.0.0.0:70000"])
def test_bad_osc_specs_say_why(spec: str) -> None:
    from app.devices.base import DeviceError

    with pytest.raises(DeviceError, match="port"):
        open_device(spec)
