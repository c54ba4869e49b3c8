"""Hand in the puppet (THESIS §6.2.2) on the frog: what a puppeteer notices — opening the
hand opens the mouth, near a magnet the same finger motion turns the lip less, latex resists
opening, fast fingers move the lips fast, eq. 6.1 spreads a finger over the whole lip."""

from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache

import numpy as np
import pytest
from conftest import PUPPETS

from app.control.connection_matrix import DriveMode, MatrixEntry
from app.control.hand_in_puppet import HandInPuppet, HandParams, openness, stopper
from app.control.performance import Performance
from app.devices.frame import GloveFrame, Valid
from app.model.io.puppet_xml import load_puppet
from app.solver.kinematics import element_transforms, rest_state

DT = 1.0 / 120.0
UPPER, LOWER = 1, 2  # the frog's upper and lower lip connections


@lru_cache(maxsize=1)
def frog():
    return load_puppet(PUPPETS / "frog.xml")


def hold(hand: HandInPuppet, u, frames: int = 120):
    pose = None
    for _ in range(frames):
        pose = hand.step([u] * 5 if np.isscalar(u) else u, DT)
    return pose


def test_default_mapping_four_fingers_upper_lip_thumb_lower_lip():
    hand = HandInPuppet(frog())
    on = {d.finger: d.connection for d in hand.drives}
    assert on == {0: LOWER, 1: UPPER, 2: UPPER, 3: UPPER, 4: UPPER}


def test_opening_the_hand_opens_the_mouth_upper_lip_up_lower_lip_down():
    hand = HandInPuppet(frog())
    pose = hold(hand, 0.6)
    assert pose.connection_angle[UPPER] < math.radians(-15)  # negative about +X = upward
    assert pose.connection_angle[LOWER] > math.radians(10)  # positive = downward
    # the rig carries it: a point on the upper lip's front rises, one on the lower lip sinks
    T = hand.connection_transforms(pose)
    tip_up, tip_lo = frog().hand.fingertips[2], frog().hand.fingertips[0]
    assert (T[UPPER][:3, :3] @ tip_up + T[UPPER][:3, 3])[1] > tip_up[1] + 0.04
    assert (T[LOWER][:3, :3] @ tip_lo + T[LOWER][:3, 3])[1] < tip_lo[1] - 0.03
    # and closing the hand again closes it
    pose = hold(hand, 0.0)
    assert abs(pose.connection_angle[UPPER]) < 1e-9 and abs(pose.connection_angle[LOWER]) < 1e-9


def test_the_lips_never_pass_their_stoppers():
    hand = HandInPuppet(frog())
    for u in (1.0, -1.0):
        pose = hold(hand, u, 240)
        for d in hand.drives:
            assert d.lower - 1e-12 <= pose.angle[d.finger] <= d.upper + 1e-12


def test_near_a_magnet_the_same_finger_motion_turns_the_lip_less():
    hand = HandInPuppet(frog())
    d = next(d for d in hand.drives if d.finger == 1)  # upper lip, opens to −40°
    early = abs(hand.settle_angle(d, hand.target_angle(d, 0.2))
                - hand.settle_angle(d, hand.target_angle(d, 0.0)))
    late = abs(hand.settle_angle(d, hand.target_angle(d, 1.0))
               - hand.settle_angle(d, hand.target_angle(d, 0.8)))
    assert late < 0.75 * early  # the magnet pushes back near the stopper
    free = HandInPuppet(frog(), HandParams(magnets=False))
    late_free = abs(free.settle_angle(d, free.target_angle(d, 1.0))
                    - free.settle_angle(d, free.target_angle(d, 0.8)))
    assert late_free == pytest.approx(early)  # without magnets: linear all the way
    # the push-back is smooth: where the magnet zone starts nothing jumps
    angles = [stopper(-math.radians(a), d.lower, d.upper, d.strength, d.reach)
              for a in np.linspace(0, 60, 601)]
    assert np.all(np.diff(angles) <= 1e-12) and np.max(np.abs(np.diff(angles))) < 0.002
    assert min(angles) >= d.lower - 1e-12


def test_latex_resists_opening_further_more_than_near_rest():
    def frames_to_reach(hand, u0, u1):
        hold(hand, u0, 240)
        d = next(d for d in hand.drives if d.finger == 2)
        goal = hand.settle_angle(d, hand.target_angle(d, u1))
        start = hand.step([u0] * 5, DT).angle[2]
        for n in range(1, 400):
            a = hand.step([u1] * 5, DT).angle[2]
            if abs(a - goal) <= 0.1 * abs(goal - start):
                return n
        return 400

    slow = dict(base_speed=math.radians(2000), rate_gain=0.0)  # isolate the damping
    latex = HandInPuppet(frog(), HandParams(latex=0.08, **slow))
    near_rest = frames_to_reach(latex, 0.0, 0.2)
    wide = frames_to_reach(latex, 0.6, 0.8)
    assert wide > near_rest + 3  # deflected latex resists
    none = HandInPuppet(frog(), HandParams(latex=0.0, **slow))
    assert frames_to_reach(none, 0.6, 0.8) <= 2
    # closing is not damped: the lip springs back at once
    hold(latex, 0.8, 240)
    assert abs(hold(latex, 0.0, 3).angle[2]) < 1e-9


def test_the_bends_rate_of_change_sets_how_fast_the_lip_moves():
    def peak_speed(frames):
        hand = HandInPuppet(frog(), HandParams(latex=0.0))
        angles = [hand.step([min(1.0, n / frames)] * 5, DT).angle[1] for n in range(frames + 60)]
        return np.max(np.abs(np.diff(angles))) / DT

    fast, slow = peak_speed(6), peak_speed(60)  # open the hand in 50 ms vs 0.5 s
    assert fast > 3 * slow
    # without the rate term a fast hand is held to the base speed: the lip lags behind
    capped = HandInPuppet(frog(), HandParams(latex=0.0, rate_gain=0.0))
    angles = [capped.step([min(1.0, n / 6)] * 5, DT).angle[1] for n in range(66)]
    assert np.max(np.abs(np.diff(angles))) / DT < 0.5 * fast


def test_rate_mode_integrates_the_bend_change():
    entry = MatrixEntry(1, target=1, connection=UPPER, mode=DriveMode.RATE)
    from app.control.connection_matrix import ConnectionMatrix

    hand = HandInPuppet(frog(), HandParams(latex=0.0), ConnectionMatrix([entry]))
    for u in np.linspace(0, 0.5, 30):
        pose = hand.step([0, u, 0, 0, 0], DT)
    pose = hold(hand, [0, 0.5, 0, 0, 0], 120)  # finger stops: the lip stays open
    assert pose.angle[1] < math.radians(-10)


def test_openness_is_relative_to_the_rest_pose_and_honours_invert_and_gain():
    e = MatrixEntry(1, target=1, connection=UPPER)
    assert openness(e, 0.35, 0.35) == 0.0
    assert openness(e, 0.0, 0.35) == pytest.approx(1.0)  # straightened fully: wide open
    assert openness(e, 1.0, 0.35) == pytest.approx(-1.0)  # fist: pressed shut
    assert openness(replace(e, invert=True), 0.0, 0.35) == pytest.approx(-1.0)
    assert openness(replace(e, gain=0.5), 0.0, 0.35) == pytest.approx(0.5)


def test_the_hands_yaw_is_an_optional_second_dof():
    still = HandInPuppet(frog())
    assert still.step([0.5] * 5, DT, yaw=0.3).yaw == 0.0
    hand = HandInPuppet(frog(), HandParams(yaw_gain=1.0))
    pose = hand.step([0.0] * 5, DT, yaw=0.3)
    T = hand.connection_transforms(pose)[UPPER]
    tip = frog().hand.fingertips[2]
    moved = T[:3, :3] @ tip + T[:3, 3]
    assert abs(moved[0] - tip[0]) > 0.05  # the lip sweeps sideways, not only up


def test_rig_transforms_of_hand_connections_match_the_kinematics():
    """The fast path (every element of a hand-driven connection gets its transform) equals
    what the solver's forward kinematics gives for the same base."""
    puppet = frog()
    perf = Performance(puppet)
    pose = hold(perf.hand, 0.5)
    T, _ = perf._pose(pose)
    state = rest_state(puppet.rig)
    for cid, M in perf.hand.connection_transforms(pose).items():
        state.connections[cid].base = M
    ids, T_ref = element_transforms(puppet.rig, state)
    assert np.array_equal(ids, perf.ids)
    assert np.allclose(T, T_ref, atol=1e-12)


def test_eq61_one_finger_bends_the_whole_lip_smoothly():
    """Only the index finger opens: the lip turns most near its tip and less and less away
    from it — across the whole connection, no staircase at bone borders (fig. 6.7)."""
    puppet = frog()
    perf = Performance(puppet)
    rest = (0.35,) * 5
    bends = list(rest)
    bends[1] = 0.0  # index straightened
    for n in range(90):
        frame = GloveFrame(t=n * DT, bend=tuple(bends), bend_norm=tuple(bends),
                           valid=Valid.BENDS)
        if n == 0:
            frame = GloveFrame(t=0.0, bend=rest, bend_norm=rest, valid=Valid.BENDS)
        snap = perf.step(frame)
    verts, rest_v = snap.vertices, perf.pipe.rest_vertices
    pivot = puppet.hand.rotation_point
    lever = np.linalg.norm(rest_v - pivot, axis=1)
    turned = np.linalg.norm(verts - rest_v, axis=1) / lever
    front = rest_v[:, 2] > 0.35
    upper = perf.pipe.lip_sides[0][0] & front & (np.abs(rest_v[:, 1] - 1.12) < 0.15)
    x = rest_v[upper, 0]
    index_side = turned[upper][x > 0.25].mean()
    middle = turned[upper][np.abs(x) < 0.08].mean()
    far_side = turned[upper][x < -0.25].mean()
    assert index_side > middle > far_side > 0.0  # falls off with distance, reaches all
    # smooth: neighbours along x never differ by a step
    order = np.argsort(x)
    profile = np.convolve(turned[upper][order], np.ones(25) / 25, mode="valid")
    assert np.max(np.abs(np.diff(profile))) < 0.1 * index_side
