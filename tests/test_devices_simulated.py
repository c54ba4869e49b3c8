"""The simulated glove (the default when nothing is plugged in) and device discovery."""

from __future__ import annotations

import time

import numpy as np
import pytest
from devices_support import no_stray_threads  # noqa: F401

from app.devices.base import DeviceError
from app.devices.frame import Valid
from app.devices.registry import default_device, discover, open_device
from app.devices.simulated import SCRIPTS, SimulatedGlove, talk_aperture


def _run(glove: SimulatedGlove, n: int) -> list:
    with glove:
        return [glove.read(1.0) for _ in range(n)]


def test_talk_opens_and_closes_the_hand_with_the_mouth() -> None:
    frames = _run(SimulatedGlove("talk", paced=False), 600)
    bends = np.array([f.bend_norm for f in frames])
    aperture = np.array([talk_aperture(n / 120.0) for n in range(1, 601)])
    # opening the hand (fingers and thumb straighten) is opening the mouth
    assert np.corrcoef(1.0 - bends[:, 1], aperture)[0, 1] > 0.99
    assert np.corrcoef(1.0 - bends[:, 0], aperture)[0, 1] > 0.99
    assert bends.max() - bends.min() > 0.6  # a real mouth motion, not a twitch
    assert all(f.is_valid(Valid.ALL) for f in frames)


def test_scripts_are_deterministic_and_distinct() -> None:
    seen = {}
    for name in ("talk", "open-close", "wave", "idle"):
        a = [f.bend_norm for f in _run(SimulatedGlove(name, paced=False), 240)]
        b = [f.bend_norm for f in _run(SimulatedGlove(name, paced=False), 240)]
        assert a == b
        seen[name] = np.array(a)
    assert np.ptp(seen["idle"], axis=0).max() < 0.1  # idle barely moves
    assert np.ptp(seen["open-close"], axis=0).min() > 0.9
    wave = seen["wave"]
    assert not np.allclose(wave[:, 0], wave[:, 4])  # fingers out of phase
    assert set(SCRIPTS) >= {"talk", "open-close", "wave", "idle"}


def test_sliders_override_the_script() -> None:
    glove = SimulatedGlove("wave", paced=False)
    glove.set_slider(2, 0.25)
    glove.set_slider(4, 7.0)  # clamped
    with glove:
        frames = [glove.read(1.0) for _ in range(50)]
        glove.set_slider(2, None)
        after = glove.read(1.0)
    assert {f.bend_norm[2] for f in frames} == {0.25} and frames[0].bend_norm[4] == 1.0
    assert after.bend_norm[2] != 0.25
    with pytest.raises(ValueError):
        glove.set_slider(5, 0.1)


def test_paced_glove_runs_at_its_rate() -> None:
    glove = SimulatedGlove("idle", rate=120.0)
    with glove:
        start = time.monotonic()
        frames = [glove.read(1.0) for _ in range(60)]
        elapsed = time.monotonic() - start
    assert 0.4 < elapsed < 1.0  # 60 samples at 120 Hz ≈ 0.5 s
    ts = [f.t for f in frames]
    assert ts == sorted(ts) and [f.seq for f in frames] == list(range(1, 61))


def test_unknown_script_is_a_clear_error() -> None:
    with pytest.raises(DeviceError, match="no script 'dance'.*talk"):
        SimulatedGlove("dance")


def test_discovery_and_default_device() -> None:
    found = discover()
    assert found and found[-1].kind == "simulated"  # always there, last
    assert default_device().kind == "simulated"  # no glove on this machine
    assert open_device("simulated:wave").script == "wave"
    with pytest.raises(DeviceError, match="unknown device 'dataglove'"):
        open_device("dataglove")
    with pytest.raises(DeviceError, match="serial port"):
        open_device("lucidgloves")
