"""CCD (THESIS §5): Welman's maximiser, reach annulus, error test, stillness, stiffness."""

import math

import numpy as np
import pytest

from app.solver.ccd import Effector, solve_ccd, sweep, sweep_reference
from app.solver.chain import synthetic_chain
from app.solver.constraints import best_angle_reference, three_candidate_angle, welman_g
from app.solver.fk import element_nodes


def planar(lengths, lo=-math.pi, hi=math.pi, eps=None):
    n = len(lengths)
    return synthetic_chain(np.asarray(lengths, float), np.tile([0.0, 0.0, 1.0], (n, 1)),
                           np.full(n, lo), np.full(n, hi), eps=eps)


def tip_effector(chain, goal):
    return Effector(frame=chain.n - 1, point=chain.element_end[-1], goal=np.asarray(goal, float))


@pytest.mark.parametrize("seed", range(20))
def test_atan2_maximiser_agrees_with_three_candidate_rule(seed):
    k1, k2, k3 = np.random.default_rng(seed).normal(size=3)
    free = math.atan2(k3, k2 - k1)
    assert welman_g(free, k1, k2, k3) == pytest.approx(
        welman_g(three_candidate_angle(k1, k2, k3), k1, k2, k3), abs=1e-12)
    assert welman_g(free, k1, k2, k3) >= welman_g(best_angle_reference(k1, k2, k3, -4, 4),
                                                  k1, k2, k3) - 1e-12


def test_two_link_reach_annulus():  # eq. 5.1: |L1 - L2| <= |X| <= L1 + L2
    chain = planar([1.0, 0.6])
    for r, reachable in ((0.3, False), (0.45, True), (1.0, True), (1.55, True), (1.7, False)):
        goal = np.array([r * math.cos(0.7), r * math.sin(0.7), 0.0])
        res = solve_ccd(chain, np.zeros(2), [tip_effector(chain, goal)], tol=1e-6,
                        restarts=0)
        expected = 0.0 if reachable else abs(r - np.clip(r, 0.4, 1.6))
        assert res.position_error == pytest.approx(expected, abs=1e-5)


def test_unreachable_goal_stretches_chain_and_stays_still():
    chain = planar([1.0, 1.0, 1.0])
    goal = np.array([0.0, 5.0, 0.0])
    q = np.zeros(3)
    poses = []
    for _ in range(6):  # the goal is held over several frames
        q = solve_ccd(chain, q, [tip_effector(chain, goal)], tol=1e-4, restarts=0).q
        poses.append(q.copy())
    _, ends = element_nodes(chain, q)
    assert np.allclose(ends[-1], [0.0, 3.0, 0.0], atol=1e-3)  # stretched toward the goal
    assert np.allclose(poses[-1], poses[-2], atol=1e-12)    # and still


def test_accepted_error_never_increases_and_loop_stops():
    chain = planar([1.0, 0.8, 0.6, 0.4], lo=-1.0, hi=1.0)
    goal = [tip_effector(chain, [-1.0, 1.5, 0.0])]
    one = solve_ccd(chain, np.zeros(4), goal, tol=1e-9, max_sweeps=200, restarts=0)
    assert np.all(np.diff(one.history) <= 1e-15)
    assert one.sweeps < 200  # stopped because the error stopped falling
    res = solve_ccd(chain, np.zeros(4), goal, tol=1e-9, max_sweeps=200)  # and the restarts
    assert np.all(np.diff(res.history) <= 1e-15) and res.error <= one.error


def test_stiff_joints_move_less():  # eq. 5.21: eps spreads motion along the chain
    goal = np.array([1.5, 1.5, 0.0])
    free = planar([1.0, 1.0, 1.0])
    stiff = planar([1.0, 1.0, 1.0], eps=[1.0, 1.0, 0.2])
    q_free, _ = sweep(free, np.zeros(3), [tip_effector(free, goal)])
    q_stiff, _ = sweep(stiff, np.zeros(3), [tip_effector(stiff, goal)])
    assert abs(q_stiff[2]) < abs(q_free[2])


def test_orientation_goal_turns_the_tip():
    chain = planar([1.0, 1.0, 1.0])
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # tip pointing +y
    eff = Effector(frame=2, point=chain.element_end[-1], goal=np.array([1.5, 1.0, 0.0]),
                   goal_axes=R, w_o=1.0)
    res = solve_ccd(chain, np.zeros(3), [eff], tol=1e-6)
    assert res.position_error < 1e-2
    assert abs(res.q.sum() - math.pi / 2) < 0.05


def test_kernel_sweep_matches_reference_with_orientation():
    chain = planar([1.0, 0.7, 0.5])
    eff = Effector(frame=2, point=chain.element_end[-1], goal=np.array([0.5, 1.2, 0.0]),
                   goal_axes=np.eye(3)[:, [1, 0, 2]] * [1, -1, 1], w_o=0.5)
    qk, ek = sweep(chain, np.zeros(3) + 0.1, [eff])
    qr, er = sweep_reference(chain, np.zeros(3) + 0.1, [eff])
    assert np.allclose(qk, qr, atol=1e-12) and ek == pytest.approx(er, rel=1e-12)
