"""Solve-level kinematics: several effectors at once (a hand of five fingers, two nodes of one
chain), interior effectors through ``Kinematics.solve`` (start free / end fixed, fixed end
direction, figs. 5.12/5.13 option, E_l/E_r reconnection), the per-rig cache, held goals."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.model.rig import Bone, Connection, Link, Rig
from app.solver.ccd import Effector, solve_ccd
from app.solver.chain import synthetic_chain
from app.solver.fk import element_nodes
from app.solver.interior import solve_interior
from app.solver.kinematics import (
    Goal,
    Kinematics,
    element_positions,
    element_transforms,
    rest_state,
    solve,
)

settings.register_profile("ik-solve", max_examples=25, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])


def hinge(link_id, parent, child, pivot, lo=-1.2, hi=1.2, axes=(True, True, False)):
    planes = {"YZ": (lo, hi), "XZ": (lo, hi), "XY": (lo, hi)}
    return Link(link_id, parent, child, np.asarray(pivot, float), axes=axes, ranges=planes)


def hand_rig() -> Rig:
    """A palm (bone 0) with five fingers of three bones each, one connection (a tree)."""
    rig = Rig()
    rig.bones[0] = Bone(0, np.array([0.0, -1.0, 0.0]), np.zeros(3))
    links = []
    for f in range(5):
        base = np.array([-1.0 + 0.5 * f, 0.0, 0.0])
        prev, top = 0, np.zeros(3)
        for s in range(3):
            bid = 1 + 3 * f + s
            tail = base + np.array([0.0, 0.4 * s, 0.0])
            end = tail + np.array([0.0, 0.4, 0.0])
            rig.bones[bid] = Bone(bid, tail, end)
            pivot = top if s == 0 else tail
            rig.links[bid] = hinge(bid, prev, bid, pivot)
            links.append(bid)
            prev, top = bid, end
    rig.connections[1] = Connection(1, links=links, root=0)
    return rig


def serial_rig(n=5, fixed=(), length=1.0) -> Rig:
    rig = Rig()
    for i in range(n):
        rig.bones[i] = Bone(i, np.array([length * i, 0, 0.0]), np.array([length * (i + 1),
                                                                         0, 0.0]))
    for i in range(1, n):
        # the bone frame's z runs along the bone: bend about its x and y
        rig.links[i] = hinge(i, i - 1, i, [length * i, 0, 0], -2.5, 2.5)
    rig.connections[1] = Connection(1, links=list(range(1, n)), root=0,
                                    fixed_ends=list(fixed))
    return rig


def posed_goals(kin: Kinematics, rng, elements, scale=1.0) -> dict[int, np.ndarray]:
    """Goals that are reachable within the limits: the nodes of a random admissible pose
    (``scale`` < 1 gives the poses on the way there from rest)."""
    state = kin.rest_state()
    chain = kin.chains[1]
    q = rng.uniform(chain.lo, chain.hi) * 0.8 * scale
    from app.solver.kinematics import _values_from_q
    state.connections[1].values = _values_from_q(chain, q)
    pos = kin.element_positions(state)
    return {e: pos[e][1] for e in elements}


def test_five_fingertips_drive_five_chains_together_each_frame():
    rig = hand_rig()
    kin = Kinematics(rig)
    tips = [3, 6, 9, 12, 15]
    rng = np.random.default_rng(3)
    state = kin.rest_state()
    start = posed_goals(kin, rng, tips)
    end = posed_goals(kin, rng, tips)
    for t in np.linspace(0.0, 1.0, 6):  # the glove moves all five fingers at once
        goals = [Goal(e, (1 - t) * start[e] + t * end[e]) for e in tips]
        state, pos = kin.solve(state, goals, tol=1e-4)
        for g in goals:
            assert np.linalg.norm(pos[g.element_id][1] - g.position) < 1e-3
    assert np.linalg.norm(pos[0][1]) < 1e-12  # the palm (root) did not move


def test_two_effectors_on_one_chain():
    rig = serial_rig(6)
    kin = Kinematics(rig)
    for seed in range(6):  # dragged over frames from the rest pose, as a live session does
        state = kin.rest_state()
        for t in np.linspace(0.2, 1.0, 5):
            goals = posed_goals(kin, np.random.default_rng(seed), [2, 5], scale=t)
            frame = [Goal(e, p) for e, p in goals.items()]
            state, pos = kin.solve(state, frame, tol=1e-5)
            for g in frame:
                assert np.linalg.norm(pos[g.element_id][1] - g.position) < 1e-3, (seed, t)


def test_cached_and_uncached_paths_agree():
    rig = hand_rig()
    kin = Kinematics(rig)
    goals = [Goal(e, p) for e, p in posed_goals(kin, np.random.default_rng(9),
                                                   [3, 9, 15]).items()]
    s_cached, pos_cached = kin.solve(kin.rest_state(), goals)
    s_plain, pos_plain = solve(rig, rest_state(rig), goals)
    for cid in s_cached.connections:
        for link, v in s_cached.connections[cid].values.items():
            assert np.allclose(v, s_plain.connections[cid].values[link], atol=1e-12)
    ids_c, T_c = kin.element_transforms(s_cached)
    ids_u, T_u = element_transforms(rig, s_cached)
    assert np.array_equal(ids_c, ids_u) and np.allclose(T_c, T_u, atol=1e-12)
    for e, (tail, end) in element_positions(rig, s_cached).items():
        assert np.allclose(pos_cached[e][0], tail) and np.allclose(pos_cached[e][1], end)
    assert not np.allclose(T_c[3], np.eye(4))  # the solve really moved the fingers


def test_interior_node_with_free_start_and_fixed_end():
    rig = serial_rig(5, fixed=[4])  # root (bone 0) free, the last bone fixed
    kin = Kinematics(rig)
    state = kin.rest_state()
    before = kin.element_positions(state)
    goal = before[1][1] + np.array([0.3, 0.8, 0.0])  # the node between bones 1 and 2
    state, pos = kin.solve(state, [Goal(1, goal)], tol=1e-6)
    assert np.linalg.norm(pos[1][1] - goal) < 1e-4
    assert np.allclose(pos[4][0], before[4][0], atol=1e-9)   # the fixed end keeps its node
    assert np.allclose(pos[4][1], before[4][1], atol=1e-9)   # ... and its direction
    for a in range(4):                                        # connected
        assert np.allclose(pos[a][1], pos[a + 1][0], atol=1e-9)
    assert np.linalg.norm(pos[0][0] - before[0][0]) > 0.1     # the free start followed


def five_link():
    return synthetic_chain(np.ones(5), np.tile([0, 0, 1.0], (5, 1)), np.full(5, -2.5),
                           np.full(5, 2.5))


def test_fixed_end_keeps_its_direction_when_asked():
    chain = five_link()
    q = np.array([0.3, -0.4, 0.5, -0.2, 0.1])
    tails, ends = element_nodes(chain, q)
    goal = ends[2] + np.array([0.3, 0.4, 0.0])  # node 2: two links on either side
    loose = solve_interior(chain, q, 2, goal, tol=1e-7, end_fixed=True)
    kept = solve_interior(chain, q, 2, goal, tol=1e-7, end_fixed=True, keep_end_direction=True)
    assert kept.end_drift < 1e-3 and loose.end_drift < 1e-3
    assert loose.end_turn > 0.1                 # without the option the direction turns,
    assert kept.end_turn < 0.1 * loose.end_turn  # with it it is held (CCD, not exact)
    t2, e2 = element_nodes(chain, kept.q)
    assert np.linalg.norm(e2[2] - kept.goal_used) < 1e-3
    assert np.linalg.norm(kept.goal_used - ends[2]) > 0.03  # the node did move
    assert np.allclose(t2[1:], e2[:-1], atol=1e-12)


def test_node_next_to_fixed_end_can_act_as_end_effector():  # figs. 5.12/5.13
    chain = five_link()
    q = np.zeros(5)
    goal = np.array([3.6, 0.7, 0.0])  # the node before the last element
    fixed = solve_interior(chain, q, 4, goal, tol=1e-7, end_fixed=True)
    rigid = solve_interior(chain, q, 4, goal, tol=1e-7, end_fixed=True, near_end_rigid=True)
    _, e_fixed = element_nodes(chain, fixed.q)
    _, e_rigid = element_nodes(chain, rigid.q)
    assert np.linalg.norm(e_fixed[-1] - [5.0, 0, 0]) < 1e-4   # fixed: the end stays put
    assert rigid.q[-1] == pytest.approx(0.0, abs=1e-12)       # end effector: the last
    assert np.linalg.norm(e_rigid[-1] - [5.0, 0, 0]) > 0.3    # element follows rigidly
    assert np.linalg.norm(e_rigid[-2] - goal) < 1e-5


def test_halves_are_reconnected_when_they_cannot_meet():  # E_l vs E_r, E_lr'
    chain = five_link()
    q = np.array([0.2, 0.2, 0.2, 0.2, 0.2])
    goal = np.array([0.0, 6.0, 0.0])  # far outside both reach balls
    res = solve_interior(chain, q, 2, goal, tol=1e-6, end_fixed=True)
    tails, ends = element_nodes(chain, res.q)
    assert res.halves_gap <= 1e-6 and res.end_drift < 1e-5
    assert np.allclose(tails[1:], ends[:-1], atol=1e-12)
    assert np.linalg.norm(ends[2] - res.goal_used) < 1e-4


@settings.get_profile("ik-solve")
@given(st.integers(0, 2**31 - 1), st.integers(2, 7))
def test_goal_held_against_the_limits_gives_a_still_pose(seed, n):
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(n, 3))
    chain = synthetic_chain(rng.uniform(0.3, 1.2, n), axes, -rng.uniform(0.05, 0.6, n),
                            rng.uniform(0.05, 0.6, n), eps=rng.uniform(0.3, 1.0, n))
    reach = float(np.sum(chain.element_end[:, 0] - chain.element_tail[:, 0]))
    goal = rng.normal(size=3)
    goal = goal / np.linalg.norm(goal) * rng.uniform(0.2, 0.9) * reach  # within reach,
    q = np.zeros(n)                                                       # blocked by limits
    poses = []
    for _ in range(6):  # the same goal held over frames
        q = solve_ccd(chain, q, [Effector(n - 1, chain.element_end[-1], goal)], tol=1e-9,
                      restarts=0).q
        poses.append(q.copy())
    for a, b in zip(poses[1:], poses[2:], strict=False):
        assert np.array_equal(a, b)  # not a single bit of creep once settled


def test_held_goal_is_still_through_kinematics_solve():
    rig = serial_rig(4)
    for link in rig.links.values():  # tight limits: the goal cannot be reached
        link.ranges = {p: (-0.2, 0.2) for p in link.ranges}
    kin = Kinematics(rig)
    state = kin.rest_state()
    goal = [Goal(3, np.array([1.0, 2.5, 0.0]))]
    frames = []
    for _ in range(5):
        state, pos = kin.solve(state, goal)
        frames.append(pos[3][1].copy())
    assert all(np.array_equal(frames[1], f) for f in frames[2:])
    assert math.isfinite(float(frames[-1][0]))
