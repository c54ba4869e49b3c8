"""A link's own axes (``Link.axis_orientation``): a hinge or ball joint about any direction the
user aims, the ranges and cone measured in that frame, the reach of chains on boxes."""

import math

import numpy as np
import pytest

from app.model.geometry import quat_from_axis_angle, quat_to_matrix
from app.model.rig import (
    Bone,
    Box,
    Connection,
    Link,
    Rig,
    aimed_axis_orientation,
    bone_frame,
    link_frame,
)
from app.solver.chain import build_chain
from app.solver.fk import element_nodes
from app.solver.kinematics import Goal, Kinematics


def two_bones(direction=(1.0, 0.0, 0.0)) -> Rig:
    rig = Rig()
    rig.bones[0] = Bone(0, np.array([-1.0, 0.0, 0.0]), np.zeros(3))
    rig.bones[1] = Bone(1, np.zeros(3), np.asarray(direction, dtype=np.float64))
    rig.links[1] = Link(1, 0, 1, np.zeros(3), axes=(True, False, False),
                        ranges={"YZ": (-2.0, 2.0), "XZ": (0.0, 0.0), "XY": (0.0, 0.0)})
    rig.connections[1] = Connection(1, links=[1], root=0)
    return rig


@pytest.mark.parametrize("axis", [(0, 0, 1.0), (0, 1.0, 0), (0.3, -0.5, 0.81)])
def test_a_hinge_turns_about_the_axis_it_was_aimed_at(axis):
    rig = two_bones((0.0, 1.0, 0.0))
    axis = np.asarray(axis) / np.linalg.norm(axis)
    link = rig.links[1]
    link.axis_orientation = aimed_axis_orientation(rig, link, 0, axis)
    assert np.allclose(link_frame(rig, link)[:, 0], axis, atol=1e-12)
    chain = build_chain(rig, 1)
    assert np.allclose(chain.axis[0], axis, atol=1e-12)
    _, ends = element_nodes(chain, np.array([0.7]))
    rest = rig.bones[1].end
    expected = quat_to_matrix(quat_from_axis_angle(axis, 0.7)) @ rest
    assert np.allclose(ends[1], expected, atol=1e-12)


def test_identity_axes_are_the_parents_frame_as_before():
    rig = two_bones()
    assert np.allclose(link_frame(rig, rig.links[1]), bone_frame(rig.bones[0].tail,
                                                                 rig.bones[0].end))


def test_ranges_and_the_cone_are_measured_in_the_links_frame():
    rig = two_bones()
    link = rig.links[1]
    link.axes = (True, True, True)
    link.ranges = {p: (-math.pi, math.pi) for p in link.ranges}
    link.cone_axis = np.array([0.0, 0.0, 1.0])
    link.cone_half_angle = 0.3
    before = build_chain(rig, 1).cone_axis[0].copy()
    turn = quat_from_axis_angle([0.0, 1.0, 0.0], 0.9)
    link.axis_orientation = turn
    after = build_chain(rig, 1)
    assert np.allclose(after.cone_axis[0], link_frame(rig, link)[:, 2], atol=1e-12)
    assert not np.allclose(after.cone_axis[0], before)
    assert np.allclose(after.axis[:3], link_frame(rig, link).T, atol=1e-12)  # x, y, z stacked


def test_a_chain_on_a_box_has_its_real_reach_and_tolerance():
    rig = Rig()
    rig.boxes[0] = Box(0, np.zeros(3), np.array([0.5, 0.5, 0.5]),
                       orientation=quat_from_axis_angle([0.0, 0.0, 1.0], 0.4))
    rig.boxes[1] = Box(1, np.array([2.0, 0.0, 0.0]), np.array([0.3, 0.3, 0.3]))
    rig.links[1] = Link(1, 0, 1, np.array([1.0, 0.0, 0.0]), axes=(False, False, True),
                        ranges={"XY": (-2.0, 2.0), "XZ": (0.0, 0.0), "YZ": (0.0, 0.0)})
    rig.connections[1] = Connection(1, links=[1], root=0)
    kin = Kinematics(rig)
    assert kin.reach(1) == pytest.approx(2.0)  # box centre → pivot → the moving box's centre
    goal = np.array([1.0, 1.0, 0.0])  # within reach, on the circle the box centre can reach
    _, pos = kin.solve(kin.rest_state(), [Goal(1, goal)])
    assert np.linalg.norm(pos[1][1] - goal) <= 1e-3 * 2.0
