"""One Euro filter: smooths jitter at rest, lags little when moving fast, filters rotations by
slerp, and its lag estimate matches the lag it really adds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.devices.frame import GloveFrame, Valid, quat_from_yaw_pitch_roll
from app.devices.one_euro import (
    FilterSettings,
    GloveFilter,
    OneEuroFilter,
    OneEuroParams,
    QuaternionOneEuroFilter,
    quat_angle,
)

RATE = 120.0


def test_still_hand_jitter_is_removed() -> None:
    rng = np.random.default_rng(3)
    f = OneEuroFilter(OneEuroParams(min_cutoff=1.0, beta=0.5))
    noisy = 0.4 + rng.normal(0, 0.02, 600)
    out = np.array([f(x, n / RATE)[()] for n, x in enumerate(noisy)])
    assert out[120:].std() < noisy[120:].std() / 4
    assert abs(out[120:].mean() - 0.4) < 0.01


@pytest.mark.parametrize("min_cutoff", [0.5, 1.0, 3.0])
def test_lag_estimate_matches_the_lag_on_a_ramp(min_cutoff: float) -> None:
    params = OneEuroParams(min_cutoff=min_cutoff, beta=0.0)
    f = OneEuroFilter(params)
    speed = 0.2  # units per second
    for n in range(2000):
        out = f(speed * n / RATE, n / RATE)[()]
    measured = (speed * 1999 / RATE - out) / speed
    assert measured == pytest.approx(f.lag, rel=0.02)
    assert f.lag == pytest.approx(params.lag())


def test_beta_cuts_the_lag_of_fast_moves() -> None:
    slow, fast = OneEuroFilter(OneEuroParams(1.0, 0.0)), OneEuroFilter(OneEuroParams(1.0, 5.0))
    for n in range(400):
        x = 2.0 * n / RATE
        a, b = slow(x, n / RATE)[()], fast(x, n / RATE)[()]
    assert (x - b) < (x - a) / 5
    assert fast.lag < slow.lag / 5


def test_orientation_is_filtered_by_slerp() -> None:
    rng = np.random.default_rng(5)
    f = QuaternionOneEuroFilter(OneEuroParams(1.0, 0.2))
    target = quat_from_yaw_pitch_roll(0.6, 0.1, -0.2)
    raw_err, out_err = [], []
    for n in range(600):
        noisy = quat_from_yaw_pitch_roll(*(np.array([0.6, 0.1, -0.2]) + rng.normal(0, 0.03, 3)))
        q = f(noisy, n / RATE)
        assert math.isclose(sum(c * c for c in q), 1.0, rel_tol=1e-9)
        if n > 120:
            raw_err.append(quat_angle(noisy, target))
            out_err.append(quat_angle(q, target))
    assert np.mean(out_err) < np.mean(raw_err) / 3


def _frame(n: int, bends, valid=Valid.ALL, position=(0.0, 0.0, 0.5)) -> GloveFrame:
    return GloveFrame(t=n / RATE, bend=tuple(bends), bend_norm=tuple(bends), valid=valid,
                      position=position, orientation=(1.0, 0.0, 0.0, 0.0))


def test_glove_filter_per_channel_parameters_and_invalid_channels() -> None:
    settings = FilterSettings(bends=(OneEuroParams(0.5),) + (OneEuroParams(5.0),) * 4)
    g = GloveFilter(settings)
    lags = settings.max_lag()
    assert lags["thumb"] > lags["index"] * 9
    for n in range(60):
        out = g.apply(_frame(n, [n / 60] * 5))
    assert out.bend_norm[0] < out.bend_norm[1]  # the slower thumb lags more
    assert out.bend == tuple([59 / 60] * 5)  # raw bends are left as read
    held = out.position
    lost = g.apply(_frame(60, [1.0] * 5, valid=Valid.BENDS, position=(9.0, 9.0, 9.0)))
    assert lost.position == (9.0, 9.0, 9.0) and not lost.is_valid(Valid.POSITION)
    back = g.apply(_frame(61, [1.0] * 5))
    assert np.allclose(back.position, held, atol=1e-3)  # resumed from where it was held
    assert set(g.lag()) == {"thumb", "index", "middle", "ring", "pinky", "position",
                            "orientation"}
    off = GloveFilter(FilterSettings(enabled=False))
    frame = _frame(0, [0.3] * 5)
    assert off.apply(frame) is frame and off.lag()["thumb"] == 0.0
    assert FilterSettings.from_dict(settings.to_dict()) == settings


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(ValueError):
        OneEuroParams(min_cutoff=0.0)
    with pytest.raises(ValueError):
        FilterSettings(bends=(OneEuroParams(),) * 4)
