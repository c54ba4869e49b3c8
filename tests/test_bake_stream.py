"""A bake streamed from a thread: frames come in order as they are simulated, the result is
the plain bake's bit for bit, and what stops the bake reaches whoever waits for a frame."""

from __future__ import annotations

import numpy as np
import pytest
from takes_support import frog, recorded_take

from app.takes.bake import BakeStream, Cancelled, bake_take


def test_a_streamed_bake_is_the_bake_and_hands_out_frames_in_order():
    take, _ = recorded_take(1.0)
    plain = bake_take(frog(), take, 30.0)
    stream = BakeStream(frog(), take, 30.0)
    assert stream.frame_count == plain.frame_count == 30
    assert stream.wait(0, timeout=0.01) is None  # not started: nothing to hand out yet
    seen = []
    stream.start()
    for f in range(stream.frame_count):
        bake = stream.wait(f, timeout=120.0)
        assert bake is not None and stream.ready > f
        seen.append(bake.vertices[f].copy())  # what a renderer would draw now
    stream.join(120.0)
    done = stream.wait(stream.frame_count - 1)
    np.testing.assert_array_equal(np.asarray(seen), plain.vertices)
    np.testing.assert_array_equal(done.vertices, plain.vertices)
    np.testing.assert_array_equal(done.transforms, plain.transforms)
    np.testing.assert_array_equal(done.model, plain.model)
    for name, values in plain.blends.items():
        np.testing.assert_array_equal(done.blends[name], values)
    assert stream.seconds > 0 and stream.cpu_seconds > 0
    with pytest.raises(IndexError):
        stream.wait(stream.frame_count)


def test_a_cancelled_bake_stops_whoever_waits_for_its_frames():
    take, _ = recorded_take(1.0)
    stream = BakeStream(frog(), take, 30.0)
    stream.start(progress=lambda done, total: done >= 20)  # cancel after 20 of 120 ticks
    with pytest.raises(Cancelled):
        stream.wait(stream.frame_count - 1, timeout=120.0)
    stream.join(120.0)
    assert 0 < stream.ready < stream.frame_count  # the first frames had come in
    assert stream.wait(0) is not None  # and stay readable
