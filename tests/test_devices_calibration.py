"""Calibration: rest pose, per-finger range by capture or continuous tracking, inversion,
clamping; profiles per device identity in the config dir, importable and exportable."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.devices.calibration import CalibrationError, Calibrator, hold_then_fade
from app.devices.frame import GloveFrame, Valid
from app.model.errors import PuppetFileError
from app.model.glove_profile import (
    CONFIG_ENV,
    ProfileStore,
    config_dir,
    export_profile,
    import_profile,
)


def _f(*bends: float, valid: Valid = Valid.BENDS) -> GloveFrame:
    return GloveFrame(t=0.0, bend=bends, bend_norm=bends, valid=valid)


@pytest.fixture(autouse=True)
def private_config(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv(CONFIG_ENV, str(tmp_path / "config"))  # never the real one
    return tmp_path / "config"


def test_captured_range_maps_open_to_0_and_fist_to_1_with_inversion() -> None:
    c = Calibrator()
    # the ring sensor reads high when straight: it is detected as inverted
    skipped = c.capture_range([_f(0.2, 0.1, 0.1, 0.9, 0.3)] * 3, [_f(0.6, 0.7, 0.5, 0.3, 0.3)])
    assert skipped == ["pinky"]  # did not move: kept as it was
    assert c.profile.fingers[3].inverted and not c.profile.fingers[0].inverted
    assert c.apply(_f(0.2, 0.1, 0.1, 0.9, 0.3)).bend_norm[:4] == (0.0, 0.0, 0.0, 0.0)
    out = c.apply(_f(0.4, 0.7, 0.9, 0.3, 0.3))
    assert out.bend_norm[:4] == pytest.approx((0.5, 1.0, 1.0, 1.0))  # clamped past the fist
    assert out.calibrated and out.bend == (0.4, 0.7, 0.9, 0.3, 0.3)
    with pytest.raises(ValueError, match="already calibrated"):
        c.apply(out)


def test_rest_pose_and_relative_motion() -> None:
    c = Calibrator()
    c.capture_rest([_f(0.3, 0.3, 0.3, 0.3, 0.3), _f(0.5, 0.5, 0.5, 0.5, 0.5)])
    assert c.rest_norm() == pytest.approx((0.4,) * 5)
    rel = c.relative(c.apply(_f(0.4, 0.9, 0.1, 0.4, 0.4)))
    assert rel == pytest.approx((0.0, 0.5, -0.3, 0.0, 0.0))
    with pytest.raises(CalibrationError):
        c.capture_rest([_f(0.1, 0.1, 0.1, 0.1, 0.1, valid=Valid.NONE)])


def test_continuous_tracking_grows_the_range_like_lucidgloves() -> None:
    c = Calibrator()
    c.start_tracking()
    for b in (0.4, 0.5, 0.3, 0.8, 0.6):
        out = c.apply(_f(b, b, b, b, b, valid=Valid.THUMB))
    f = c.profile.fingers
    assert (f[0].minimum, f[0].maximum) == (0.3, 0.8)
    assert (f[1].minimum, f[1].maximum) == (0.0, 1.0)  # invalid finger not tracked
    assert out.bend_norm[0] == pytest.approx(0.6)
    c.stop_tracking()
    c.apply(_f(0.95, 0, 0, 0, 0))
    assert f[0].maximum == 0.8


def test_profiles_are_saved_per_device_identity(private_config: Path) -> None:
    assert config_dir() == private_config
    store = ProfileStore()
    c = Calibrator()
    c.profile.device = "p5:ABC/1"
    c.capture_range(_f(0.1, 0.1, 0.1, 0.1, 0.9), _f(0.9, 0.9, 0.9, 0.9, 0.1))
    path = store.save(c.profile)
    assert path.parent == private_config / "gloves" and "/" not in path.name[:-5]
    other = Calibrator().profile
    other.device = "lucidgloves:/dev/ttyUSB0"
    store.save(other)
    assert store.load("p5:ABC/1") == c.profile
    assert store.load("p5:unknown") is None
    assert sorted(store.identities()) == ["lucidgloves:/dev/ttyUSB0", "p5:ABC/1"]


def test_export_import_and_damaged_profiles(tmp_path: Path) -> None:
    c = Calibrator()
    c.profile.device = "simulated"
    c.capture_rest(_f(0.2, 0.3, 0.4, 0.5, 0.6))
    path = export_profile(c.profile, tmp_path / "mine.json")
    assert import_profile(path) == c.profile
    bad = {"notjson.json": "{", "other.json": '{"format": "x"}',
           "four.json": '{"format": "puppet-studio-glove-profile", "version": 1, "fingers": []}',
           "nan.json": path.read_text().replace('"rest": 0.2', '"rest": "high"')}
    for name, text in bad.items():
        (tmp_path / name).write_text(text)
        with pytest.raises(PuppetFileError) as err:
            import_profile(tmp_path / name)
        assert name in str(err.value)
    (tmp_path / "swap.json").write_text(path.read_text().replace('"minimum": 0.0', '"minimum": 5'))
    with pytest.raises(PuppetFileError, match="minimum is above maximum"):
        import_profile(tmp_path / "swap.json")


def test_a_lost_glove_holds_then_fades_to_rest() -> None:
    last = _f(1.0, 1.0, 1.0, 1.0, 1.0)
    rest = (0.2,) * 5
    assert hold_then_fade(last, rest, 0.3) is last
    assert hold_then_fade(last, rest, 1.0).bend_norm == pytest.approx((0.6,) * 5)
    assert hold_then_fade(last, rest, 9.0).bend_norm == pytest.approx(rest)
