"""The glove as a multi-mouse (THESIS §6.2.1) and the whole puppet following the glove."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PUPPETS

from app.control.connection_matrix import ConnectionMatrix, MatrixEntry, TargetKind
from app.control.multi_mouse import MouseParams, MultiMouse
from app.control.puppet_motion import MotionParams, PuppetMotion
from app.devices.frame import GloveFrame, Valid, quat_from_yaw_pitch_roll
from app.model.io.puppet_xml import load_puppet
from app.solver.kinematics import rest_state

LEFT_FOREARM, RIGHT_FOREARM = 2, 5


def teddy_mouse(params: MouseParams | None = None):
    puppet = load_puppet(PUPPETS / "teddy.xml")
    puppet.hand.rotation_point = np.array([0.0, 0.8, -0.3])  # the hand sits in the chest
    matrix = ConnectionMatrix([
        MatrixEntry(1, TargetKind.EFFECTOR, LEFT_FOREARM),
        MatrixEntry(2, TargetKind.EFFECTOR, RIGHT_FOREARM),
    ])
    return puppet, MultiMouse(puppet, matrix, params)


def test_two_fingers_drive_two_arms_at_once_and_ccd_reaches_both_goals():
    puppet, mouse = teddy_mouse()
    assert [t.element for t in mouse.targets] == [LEFT_FOREARM, RIGHT_FOREARM]
    state = rest_state(puppet.rig)
    u = [0.0, 0.3, 0.1, 0.0, 0.0]  # index opens far, middle a little: two different goals
    for _ in range(10):  # one solve per frame, goals held
        goals = mouse.goals(u)
        state, errors = mouse.solve(state, goals)
    assert max(errors.values()) < 0.01
    at = mouse.effector_positions(state)
    rest_l, rest_r = mouse.targets[0].rest, mouse.targets[1].rest
    assert at[LEFT_FOREARM][1] > rest_l[1] + 0.1  # index wide open: the left paw rises high
    assert rest_r[1] + 0.02 < at[RIGHT_FOREARM][1] < rest_r[1] + 0.06  # the right one less
    # the other arm really is independent: changing only the index leaves the right paw
    goals2 = mouse.goals([0.0, 0.0, 0.1, 0.0, 0.0])
    assert np.allclose(goals2[1].position, goals[1].position)


def test_a_goal_needs_three_dof_bend_yaw_and_distance():
    puppet, mouse = teddy_mouse()
    t = mouse.targets[0]
    base = mouse.goal(t, 0.3)
    turned = mouse.goal(t, 0.3, yaw=0.4)
    closer = mouse.goal(t, 0.3, stretch=0.8)
    r = np.linalg.norm(base - mouse.pivot)
    # bend and yaw rotate about the rotation point (same reach); distance changes the reach
    assert np.linalg.norm(turned - mouse.pivot) == pytest.approx(r)
    assert np.linalg.norm(turned - base) > 0.05
    assert np.linalg.norm(closer - mouse.pivot) == pytest.approx(0.8 * r)
    assert mouse.stretch(0.5, 0.6) < 1.0 < mouse.stretch(0.7, 0.6)  # nearer tower: shorter


def _frame(position, yaw=0.0, valid=Valid.ALL):
    return GloveFrame(t=0.0, bend=(0.0,) * 5, bend_norm=(0.0,) * 5, position=position,
                      orientation=quat_from_yaw_pitch_roll(yaw, 0.0, 0.0), valid=valid)


def test_the_whole_puppet_follows_the_gloves_position_and_turn_scaled():
    motion = PuppetMotion(MotionParams(enabled=True, translation_scale=2.0, rotation_scale=0.5),
                          pivot=np.array([0.0, 0.6, 0.0]))
    assert np.allclose(motion.transform(_frame((0.0, 0.0, 0.6))), np.eye(4))  # reference
    T = motion.transform(_frame((0.1, 0.0, 0.6), yaw=0.4))
    assert T[0, 3] == pytest.approx(0.2, abs=1e-9) or abs(T[0, 3]) > 0.1
    pivot_moved = T[:3, :3] @ np.array([0.0, 0.6, 0.0]) + T[:3, 3]
    assert np.allclose(pivot_moved, [0.2, 0.6, 0.0])  # moved by scale × glove motion
    angle = math.atan2(T[0, 2], T[0, 0])
    assert angle == pytest.approx(0.2)  # turned by half the glove's yaw
    # an LED dropout (no position, no orientation) holds the puppet where it is
    held = motion.transform(_frame(None, valid=Valid.BENDS))
    assert np.allclose(held, T)


def test_following_is_optional():
    motion = PuppetMotion(MotionParams(enabled=False))
    motion.transform(_frame((0.0, 0.0, 0.6)))
    assert np.allclose(motion.transform(_frame((0.3, 0.1, 0.2), yaw=1.0)), np.eye(4))


def test_a_paw_flagged_keep_end_direction_keeps_its_direction_as_it_follows():
    puppet, plain = teddy_mouse()
    link = next(lk for lk in puppet.rig.links.values() if lk.child == LEFT_FOREARM)
    link.keep_direction = True
    kept = MultiMouse(puppet, ConnectionMatrix([MatrixEntry(1, TargetKind.EFFECTOR,
                                                            LEFT_FOREARM)]))
    goal = kept.goals([0.0, 0.15, 0.0, 0.0, 0.0])[0]
    assert goal.orientation is not None and np.allclose(goal.orientation, np.eye(3))
    assert plain.goals([0.0, 0.15, 0.0, 0.0, 0.0])[0].orientation is None

    def turn_of(mouse):
        state = rest_state(puppet.rig)
        for _ in range(5):
            state, errors = mouse.solve(state, mouse.goals([0.0, 0.15, 0.0, 0.0, 0.0]))
        ids, T = mouse.kinematics.element_transforms(state)
        R = T[list(ids).index(LEFT_FOREARM), :3, :3]
        return math.degrees(math.acos(np.clip((np.trace(R) - 1) / 2, -1, 1))), errors

    free_turn, _ = turn_of(plain)
    kept_turn, errors = turn_of(kept)
    assert kept_turn < 0.5 * free_turn  # the paw is carried up without tipping over
    assert errors[LEFT_FOREARM] < 0.05
