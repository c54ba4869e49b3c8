"""Interior effectors (eqs. 5.22-5.24, figs. 5.10-5.13, 5.16, 5.17)."""

import math

import numpy as np

from app.solver.chain import synthetic_chain
from app.solver.fk import element_nodes
from app.solver.interior import in_valid_region, solve_interior, substitute_goal


def four_link():
    return synthetic_chain(np.ones(4), np.tile([0, 0, 1.0], (4, 1)), np.full(4, -math.pi),
                           np.full(4, math.pi))


def test_range_test_and_substitute_goal():  # fig. 5.10: the third joint as effector
    start, end = np.zeros(3), np.array([4.0, 0.0, 0.0])
    assert in_valid_region(np.array([2.0, 1.0, 0.0]), start, end, 2.0 + 1e-9, 2.0 + 1e-9) is \
        False
    assert in_valid_region(np.array([1.5, 0.5, 0.0]), start, np.array([3.0, 0, 0]), 2.0, 2.0)
    g = substitute_goal(np.array([2.0, 0.0, 0.0]), np.array([2.0, 3.0, 0.0]), start, end,
                        2.0, 2.0)
    assert np.allclose(g, [2.0, 0.0, 0.0], atol=1e-5)  # both sides already fully stretched
    g = substitute_goal(np.array([1.0, 0.0, 0.0]), np.array([1.0, 3.0, 0.0]), start,
                        np.array([3.0, 0, 0]), 2.0, 10.0)
    assert abs(np.linalg.norm(g) - 2.0) < 1e-9 and g[0] == 1.0


def test_thesis_four_link_chain_third_joint_with_fixed_end():  # fig. 5.11
    chain = synthetic_chain(np.ones(4), np.tile([0, 0, 1.0], (4, 1)), np.full(4, -math.pi),
                            np.full(4, math.pi))
    q = np.zeros(4)
    q[0], q[2] = 0.4, -0.8  # a bent start pose
    q[1], q[3] = 0.3, 0.2
    tails, ends = element_nodes(chain, q)
    end_before = ends[-1].copy()
    goal = ends[2] + np.array([-0.2, 0.1, 0.0])  # inside both reach balls
    res = solve_interior(chain, q, 2, goal, tol=1e-6, end_fixed=True)
    tails, ends = element_nodes(chain, res.q)
    assert np.linalg.norm(ends[2] - res.goal_used) < 1e-4
    assert np.linalg.norm(ends[-1] - end_before) < 1e-4       # the end stayed put
    assert np.allclose(tails[1:], ends[:-1], atol=1e-12)      # never broken


def test_unreachable_interior_goal_is_substituted():
    chain = four_link()
    res = solve_interior(chain, np.zeros(4), 2, np.array([2.0, 5.0, 0.0]), tol=1e-6,
                         end_fixed=True)
    assert np.linalg.norm(res.goal_used - np.array([2.0, 5.0, 0.0])) > 1.0
    _, ends = element_nodes(chain, res.q)
    assert np.linalg.norm(ends[-1] - [4.0, 0.0, 0.0]) < 1e-4


def test_free_end_follows_rigidly():  # fig. 5.12: the node acts as an end effector
    chain = four_link()
    res = solve_interior(chain, np.zeros(4), 2, np.array([1.5, 1.0, 0.0]), tol=1e-6,
                         end_fixed=False)
    assert np.allclose(res.q[3], 0.0) and np.allclose(res.q[2], 0.0)
    _, ends = element_nodes(chain, res.q)
    assert np.linalg.norm(ends[2] - [1.5, 1.0, 0.0]) < 1e-5
