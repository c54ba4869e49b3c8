"""Joint constraints: hinge to 180°, cone + twist, max step, in-interval optimum, rig links."""

import math

import numpy as np
import pytest

from app.model.rig import Bone, Connection, Link, LinkType, Rig
from app.solver.ccd import Effector, solve_ccd, sweep
from app.solver.ccd_kernels import best_angle
from app.solver.chain import build_chain, synthetic_chain
from app.solver.constraints import best_angle_reference, limits_respected, swing_twist
from app.solver.fk import element_nodes


@pytest.mark.parametrize("seed", range(30))
def test_interval_optimum_matches_brute_force(seed):
    rng = np.random.default_rng(seed)
    k1, k2, k3 = rng.normal(size=3)
    a, b = -rng.uniform(0, 3), rng.uniform(0, 3)
    t = best_angle(k1, k2, k3, a, b)
    ref = best_angle_reference(k1, k2, k3, a, b)
    g = lambda x: k1 * (1 - math.cos(x)) + k2 * math.cos(x) + k3 * math.sin(x)  # noqa: E731
    assert a - 1e-12 <= t <= b + 1e-12
    assert g(t) >= g(ref) - 1e-9


def test_hinge_limited_to_180_degrees():
    chain = synthetic_chain(np.array([1.0, 1.0]), np.tile([0, 0, 1.0], (2, 1)),
                            np.array([-math.pi, 0.0]), np.array([math.pi, math.pi]))
    # a goal that needs the elbow bent the "wrong" way: the elbow stays in 0..180°
    goal = np.array([1.0 + math.cos(-1.0), math.sin(-1.0), 0.0])
    res = solve_ccd(chain, np.zeros(2), [Effector(1, chain.element_end[-1], goal)], tol=1e-6)
    assert 0.0 <= res.q[1] <= math.pi
    assert res.position_error < 1e-6  # reached with the elbow bent the allowed way


def _two_bone_rig(link: Link) -> Rig:
    rig = Rig()
    rig.bones[0] = Bone(0, np.array([0.0, -1.0, 0.0]), np.array([0.0, 0.0, 0.0]))
    rig.bones[1] = Bone(1, np.array([0.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    rig.links[1] = link
    rig.connections[1] = Connection(1, links=[1], root=0, fixed_ends=[0])
    return rig


def test_cone_limited_ball_joint():
    half = math.radians(30.0)
    link = Link(1, 0, 1, np.zeros(3), cone_axis=np.array([0.0, 0.0, 1.0]),
                cone_half_angle=half, twist_range=(-0.2, 0.2))
    rig = _two_bone_rig(link)
    chain = build_chain(rig, 1)
    assert chain.n == 3
    goal = np.array([1.0, 0.2, 0.0])  # far outside the 30° cone around +y
    res = solve_ccd(chain, np.zeros(3), [Effector(int(chain.element_frame[1]),
                                                  chain.element_end[1], goal)], tol=1e-6)
    _, ends = element_nodes(chain, res.q)
    direction = ends[1] / np.linalg.norm(ends[1])
    assert math.acos(np.clip(direction[1], -1, 1)) <= half + 1e-6
    assert math.acos(np.clip(direction[1], -1, 1)) > half - 0.02  # pressed against the rim
    assert direction[0] > 0.3   # and leaning toward the goal
    assert limits_respected(chain, res.q)


def test_twist_measured_about_the_bone():
    R = np.array([[math.cos(0.3), 0, math.sin(0.3)], [0, 1, 0], [-math.sin(0.3), 0,
                                                                  math.cos(0.3)]])
    swing, twist = swing_twist(R, np.array([0.0, 1.0, 0.0]))
    assert swing == pytest.approx(0.0, abs=1e-12) and twist == pytest.approx(0.3)


def test_max_step_bounds_each_update():
    chain = synthetic_chain(np.array([1.0, 1.0]), np.tile([0, 0, 1.0], (2, 1)),
                            np.full(2, -math.pi), np.full(2, math.pi), max_step=0.1)
    q, _ = sweep(chain, np.zeros(2), [Effector(1, chain.element_end[-1],
                                               np.array([-1.0, 1.0, 0.0]))])
    assert np.all(np.abs(q) <= 0.1 + 1e-12)


def test_translation_and_lock_links():
    slide = Link(1, 0, 1, np.zeros(3), kind=LinkType.TRANSLATION, translation_range=(0.0, 0.5))
    rig = _two_bone_rig(slide)
    chain = build_chain(rig, 1)
    res = solve_ccd(chain, np.zeros(1), [Effector(0, chain.element_end[1],
                                                  np.array([0.0, 3.0, 0.0]))], tol=1e-6)
    assert res.q[0] == pytest.approx(0.5)  # slid out to its limit toward the goal
    lock = _two_bone_rig(Link(1, 0, 1, np.zeros(3), kind=LinkType.LOCK))
    assert build_chain(lock, 1).n == 0


def test_rig_limits_are_per_plane_ranges():
    from app.model.io.puppet_xml import load_puppet
    rig = load_puppet("resources/puppets/teddy.xml").rig
    chain = build_chain(rig, 1)
    link = rig.links[2]  # the elbow: a 1-DOF hinge 0..150°
    j = list(chain.joint_link).index(2)
    f = chain.joint_first[j]
    assert chain.joint_count[j] == 1
    assert (chain.lo[f], chain.hi[f]) == pytest.approx((0.0, math.radians(150.0)))
    assert link.dof == 1


def test_rotation_just_outside_the_cone_maps_to_its_rim_in_the_same_swing_direction():
    from app.solver import ccd_kernels as K
    from app.solver.constraints import euler_values, joint_rotation, project_joint_reference
    from app.solver.fk import axis_angle_matrix
    half = math.radians(30.0)
    link = Link(1, 0, 1, np.zeros(3), cone_axis=np.array([0.0, 0.0, 1.0]),
                cone_half_angle=half, twist_range=(-0.2, 0.2))
    chain = build_chain(_two_bone_rig(link), 1)
    d, c = chain.rest_dir[0], chain.cone_axis[0]
    for azimuth in np.linspace(0.0, 2 * math.pi, 7)[:-1]:
        u = axis_angle_matrix(d, azimuth) @ np.cross(d, [1.0, 0, 0] if abs(d[0]) < 0.9
                                                     else [0, 1.0, 0])
        u /= np.linalg.norm(u)
        R = axis_angle_matrix(u, half + 0.05) @ axis_angle_matrix(d, 0.1)  # swing · twist
        q = euler_values(chain, 0, R, np.zeros(3))
        assert np.allclose(joint_rotation(chain, 0, q), R, atol=1e-12)
        qk = q.copy()
        K.project_joint(0, qk, chain.axis, chain.lo, chain.hi, chain.joint_first,
                        chain.joint_count, chain.cone_axis, chain.cone_cos, chain.twist_lo,
                        chain.twist_hi, chain.rest_dir, chain.joint_reversed,
                        np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3)), np.zeros(3))
        assert np.allclose(qk, project_joint_reference(chain, 0, q), atol=1e-12)
        Rp = joint_rotation(chain, 0, qk)
        t_before, t_after = R @ d, Rp @ d
        assert math.acos(np.clip(t_after @ c, -1, 1)) == pytest.approx(half, abs=1e-9)
        # same swing direction: the azimuth about the cone axis is kept
        flat = lambda v: (v - (v @ c) * c) / np.linalg.norm(v - (v @ c) * c)  # noqa: E731
        assert flat(t_after) @ flat(t_before) == pytest.approx(1.0, abs=1e-9)
        assert swing_twist(Rp, d)[1] == pytest.approx(0.1, abs=1e-9)  # twist untouched
        assert limits_respected(chain, qk)
