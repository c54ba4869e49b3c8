"""Jacobian IK (ch. 4): eq. 4.7 against finite differences, the three pseudo-inverse cases,
DLS honouring limits."""

import math

import numpy as np
import pytest

from app.solver.ccd import Effector
from app.solver.chain import synthetic_chain
from app.solver.fk import element_nodes
from app.solver.jacobian import geometric_jacobian, pinv_step, pseudo_inverse, solve_dls


def chain3d(n=5, seed=0):
    rng = np.random.default_rng(seed)
    axes = np.array([[0, 0, 1.0] if i % 2 == 0 else [0, 1.0, 0] for i in range(n)])
    return synthetic_chain(rng.uniform(0.5, 1.5, n), axes, np.full(n, -2.0), np.full(n, 2.0))


def tip(chain, q):
    return element_nodes(chain, q)[1][-1]


def test_geometric_jacobian_matches_finite_differences():
    chain = chain3d()
    q = np.random.default_rng(3).uniform(-1, 1, chain.n)
    eff = Effector(chain.n - 1, chain.element_end[-1], np.zeros(3))
    J = geometric_jacobian(chain, q, eff)
    h = 1e-6
    num = np.column_stack([(tip(chain, q + h * e) - tip(chain, q - h * e)) / (2 * h)
                           for e in np.eye(chain.n)])
    assert np.allclose(J, num, atol=1e-6)


@pytest.mark.parametrize("shape", [(3, 3), (6, 3), (3, 6)])
def test_pseudo_inverse_cases_agree_with_svd(shape):
    J = np.random.default_rng(sum(shape)).normal(size=shape)
    assert np.allclose(pseudo_inverse(J), pseudo_inverse(J, "svd"), atol=1e-9)


def test_pinv_steps_converge_on_reachable_goal():
    chain = chain3d(3)
    goal = tip(chain, np.array([0.3, -0.4, 0.5]))
    q = np.full(3, 0.1)
    eff = Effector(chain.n - 1, chain.element_end[-1], goal)
    for _ in range(30):
        q = pinv_step(chain, q, eff)
    assert np.linalg.norm(tip(chain, q) - goal) < 1e-8


def test_dls_reaches_and_keeps_limits():
    chain = chain3d(6, seed=1)
    rng = np.random.default_rng(5)
    for _ in range(10):
        goal = tip(chain, rng.uniform(chain.lo, chain.hi))
        res = solve_dls(chain, np.zeros(chain.n), [Effector(chain.n - 1,
                                                            chain.element_end[-1], goal)],
                        tol=1e-4, damping=0.05, clamp=0.5, max_iters=500)
        assert np.all(res.q >= chain.lo) and np.all(res.q <= chain.hi)
        assert math.sqrt(res.error) < 1e-3
