"""Mouth expressions (fig. 3.10): stored finger poses, blended to from keys and buttons."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUPPETS

from app.control.expressions import ExpressionBlender
from app.control.performance import Performance
from app.devices.frame import Button, GloveFrame, Valid
from app.model.io.puppet_xml import load_puppet

DT = 1.0 / 120.0
LIVE = (0.1, 0.1, 0.1, 0.1, 0.1)


def test_a_key_blends_to_the_expression_over_the_blend_time_and_back():
    b = ExpressionBlender(blend_time=0.25)
    b.trigger("happy")
    halfway = None
    for n in range(30):
        b.update(DT)
        if n == 14:
            halfway = b.apply(LIVE)
    happy = b.preset("Happy").bends
    assert b.state.weight == pytest.approx(1.0)
    assert np.allclose(b.apply(LIVE), happy)
    assert np.allclose(halfway, 0.5 * np.array(LIVE) + 0.5 * np.array(happy), atol=0.02)
    b.trigger("Sad")  # switching cross-fades, never jumps
    steps = []
    for _ in range(30):
        before = np.array(b.apply(LIVE))
        b.update(DT)
        steps.append(np.abs(np.array(b.apply(LIVE)) - before).max())
    assert np.allclose(b.apply(LIVE), b.preset("Sad").bends)
    assert max(steps) < 0.05
    b.release()
    for _ in range(30):
        b.update(DT)
    assert np.allclose(b.apply(LIVE), LIVE)
    with pytest.raises(KeyError, match="Normal"):
        b.trigger("Grumpy")


def test_a_held_pad_shows_the_expression_while_held():
    b = ExpressionBlender(blend_time=0.1)
    for _ in range(20):
        b.update(DT, int(Button.EXPRESSION_4))
    assert b.state.name == "Funny" and b.state.weight == pytest.approx(1.0)
    for _ in range(20):
        b.update(DT, 0)
    assert b.state.name is None and b.state.weight == 0.0


def _expression_mouth(name: str):
    perf = Performance(load_puppet(PUPPETS / "frog.xml"))
    rest = (0.35,) * 5
    for n in range(60):  # the hand rests in the puppet, the mouth is shut
        snap = perf.step(GloveFrame(t=n * DT, bend=rest, bend_norm=rest, valid=Valid.BENDS))
    assert abs(snap.hand.angle[1]) < 1e-9
    perf.trigger_expression(name)
    for n in range(60, 150):
        snap = perf.step(GloveFrame(t=n * DT, bend=rest, bend_norm=rest, valid=Valid.BENDS))
    rest_v = perf.pipe.rest_vertices
    upper = perf.pipe.lip_sides[0][0] & (rest_v[:, 2] > 0.2) & (rest_v[:, 1] < 1.15)
    lever = np.linalg.norm(rest_v - perf.hand.pivot, axis=1)
    turned = np.linalg.norm(snap.vertices - rest_v, axis=1) / lever  # ≈ angle turned
    corners = turned[upper & (np.abs(rest_v[:, 0]) > 0.3)].mean()
    centre = turned[upper & (np.abs(rest_v[:, 0]) < 0.08)].mean()
    return snap, corners / centre


def test_happy_lifts_the_upper_lips_corners_sad_lets_them_hang():
    happy, happy_ratio = _expression_mouth("Happy")
    a = happy.hand.angle  # upper lip opens negative: the corners (index, pinky) rise most
    assert a[1] < a[2] < 0 and a[4] < a[3] < 0
    assert happy.expression.name == "Happy"
    sad, sad_ratio = _expression_mouth("Sad")
    assert happy_ratio > 1.08 * sad_ratio  # the audience sees the corners go up for Happy
    assert sad.hand.angle[0] > happy.hand.angle[0] > 0  # Sad drops the lower lip further
