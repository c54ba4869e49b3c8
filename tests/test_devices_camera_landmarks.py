"""Hand landmarks → glove channels (app.devices.hand_landmarks), on hands built from known
joint angles: the bend follows the flexion and saturates at a folded finger, the thumb has its
own measure, the palm's pose and distance come out as posed. No camera, no tracker."""

from __future__ import annotations

import numpy as np
import pytest
from camera_support import H, W, normalised, right_hand, rotate_about_y

from app.devices.frame import quat_to_yaw_pitch_roll
from app.devices.hand_landmarks import (
    FULL_FLEXION_DEG,
    PALM_LENGTH_M,
    focal_length_px,
    hand_position,
    read_hand,
)


def test_a_straight_hand_reads_straight_and_a_fist_reads_bent():
    flat = read_hand(normalised(right_hand(0.0)), W, H, right_handed_view=True)
    fist = read_hand(normalised(right_hand(80.0, thumb="folded")), W, H, right_handed_view=True)
    assert max(flat.bend[1:]) < 0.02 and all(b > 0.99 for b in fist.bend[1:])
    assert flat.bend[0] < 0.3 < 0.7 < fist.bend[0]  # the thumb's own measure
    assert all(flat.in_view) and all(fist.in_view)


@pytest.mark.parametrize("curl", [5.0, 20.0, 40.0, 55.0])
def test_the_bend_is_the_flexion_sum_over_a_half_turn(curl):
    reading = read_hand(normalised(right_hand(curl)), W, H, right_handed_view=True)
    for flexion in reading.flexion_deg:
        assert flexion == pytest.approx(3 * curl, abs=0.5)
    for bend in reading.bend[1:]:
        assert bend == pytest.approx(min(1.0, 3 * curl / FULL_FLEXION_DEG), abs=0.01)


def test_more_curl_never_reads_less_bent():
    bends = [read_hand(normalised(right_hand(c)), W, H, True).bend[2] for c in range(0, 91, 5)]
    assert np.all(np.diff(bends) >= -1e-9) and bends[0] < 0.01 and bends[-1] == 1.0


def test_an_upright_palm_has_no_rotation_and_turning_the_hand_is_yaw():
    hand = right_hand(10.0)
    upright = read_hand(normalised(hand), W, H, right_handed_view=True)
    assert np.allclose(quat_to_yaw_pitch_roll(upright.orientation), 0.0, atol=0.02)
    turned = read_hand(normalised(rotate_about_y(hand, 0.5)), W, H, right_handed_view=True)
    yaw, pitch, roll = quat_to_yaw_pitch_roll(turned.orientation)
    assert yaw == pytest.approx(0.5, abs=0.02) and abs(pitch) < 0.02 and abs(roll) < 0.02


def test_a_left_hand_mirrors_a_right_one_and_is_upright_too():
    mirrored = right_hand(10.0) * np.array([-1.0, 1.0, 1.0])
    left = read_hand(normalised(mirrored), W, H, right_handed_view=False)
    assert np.allclose(quat_to_yaw_pitch_roll(left.orientation), 0.0, atol=0.02)


def test_the_distance_comes_from_the_palm_size_and_the_position_from_its_centre():
    hand = right_hand(0.0)
    near = read_hand(normalised(hand), W, H, True)
    far = read_hand(normalised(hand * 0.5), W, H, True)
    pn, pf = hand_position(near, W, H, 60.0), hand_position(far, W, H, 60.0)
    f = focal_length_px(W, 60.0)
    assert -pn[2] == pytest.approx(f * PALM_LENGTH_M / near.palm_size, rel=1e-9)
    assert -pf[2] == pytest.approx(2 * -pn[2], rel=1e-6)  # half the size: twice as far
    right = read_hand(normalised(hand, centre=(480.0, 240.0)), W, H, True)
    assert hand_position(right, W, H, 60.0)[0] > pn[0] + 0.05  # moved right in the picture


def test_a_finger_outside_the_picture_is_not_in_view():
    hand = normalised(right_hand(0.0), centre=(320.0, 60.0))  # fingertips above the top
    reading = read_hand(hand, W, H, True)
    assert not reading.in_view[2] and reading.in_view[0]


def test_splay_opens_when_the_fingers_spread():
    hand = right_hand(0.0)
    spread = hand.copy()
    for mcp, sign in ((5, -1.0), (17, 1.0)):  # index further left, pinky further right
        for k in range(1, 4):
            spread[mcp + k, 0] += sign * 8.0 * k
    a = read_hand(normalised(hand), W, H, True).splay
    b = read_hand(normalised(spread), W, H, True).splay
    assert b[1] > a[1] + 0.2 and b[4] > a[4] + 0.2 and a[2] == b[2] == 0.0
