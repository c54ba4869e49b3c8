"""Playback clock and layering of takes (no Qt)."""

from __future__ import annotations

import numpy as np
import pytest
from takes_support import frog, recorded_take

from app.takes.bake import resimulate
from app.takes.playback import LayerStack, PlaybackClock


def test_clock_plays_pauses_scrubs_and_loops():
    clock = PlaybackClock(2.0, rate=120.0)
    seen = []
    clock.listeners.append(seen.append)
    clock.advance(0.5)
    assert clock.time == 0.0  # paused: time stands
    clock.play()
    clock.advance(0.5)
    assert clock.time == pytest.approx(0.5) and clock.tick == 60
    clock.seek(5.0)
    assert clock.time == 2.0 and clock.tick == 239
    clock.advance(0.1)
    assert not clock.playing  # stopped at the end
    clock.loop = True
    clock.play()
    clock.seek(1.9)
    clock.advance(0.3)
    assert clock.time == pytest.approx(0.2) and clock.playing
    clock.pause()
    assert seen and seen[-1] == pytest.approx(0.2)


def test_a_single_full_layer_is_the_take_itself():
    take, _ = recorded_take(1.0)
    stack = LayerStack(frog())
    stack.add(take)
    assert stack.compose() is take


def test_mouth_from_take_two_over_body_from_take_one():
    talk, _ = recorded_take(1.0, "talk")
    wave, _ = recorded_take(1.0, "wave")
    stack = LayerStack(frog())
    stack.add(wave)  # everything
    stack.add(talk, channels={"chain:2"})  # the lower lip (thumb) from the talking take
    merged = stack.compose()
    assert merged.ticks == 120
    for k in (0, 40, 119):
        frame = merged.last_frame_at(k)
        assert frame.bend[0] == talk.last_frame_at(k).bend[0]  # thumb from take 2
        assert frame.bend[1:] == wave.last_frame_at(k).bend[1:]  # fingers from take 1
        assert frame.orientation == wave.last_frame_at(k).orientation  # motion from take 1
    owners = stack.owners(0.5)
    assert owners["chain:2"].take is talk and owners["chain:1"].take is wave


def test_punch_in_replaces_a_time_range_only():
    talk, _ = recorded_take(1.0, "talk")
    wave, _ = recorded_take(1.0, "wave")
    stack = LayerStack(frog())
    stack.add(talk)
    stack.add(wave, channels={"mouth"}, punch=(0.25, 0.5))
    merged = stack.compose()
    assert merged.last_frame_at(10).bend == talk.last_frame_at(10).bend
    assert merged.last_frame_at(40).bend == wave.last_frame_at(40).bend
    assert merged.last_frame_at(90).bend == talk.last_frame_at(90).bend
    # and the layered take plays: the skin differs from the plain take inside the punch
    plain = [s.vertices for s in resimulate(frog(), talk)]
    layered = [s.vertices for s in resimulate(frog(), merged)]
    assert np.abs(layered[50] - plain[50]).max() > 1e-4
    assert np.array_equal(layered[20], plain[20])  # before the punch: the plain take exactly


def test_takes_at_different_rates_cannot_be_layered():
    talk, _ = recorded_take(1.0, "talk")
    from dataclasses import replace

    other = replace(talk, rate=60.0)
    stack = LayerStack(frog())
    stack.add(talk)
    stack.add(other, channels={"motion"})
    with pytest.raises(ValueError, match="different rates"):
        stack.compose()
