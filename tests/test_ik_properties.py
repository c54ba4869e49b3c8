"""Property tests over random chains, limits and goals (hypothesis, bounded and seeded)."""

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.solver.ccd import Effector, solve_ccd
from app.solver.chain import synthetic_chain
from app.solver.constraints import limits_respected
from app.solver.fk import element_nodes
from app.solver.interior import solve_interior

settings.register_profile("ik", max_examples=40, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ik")


@st.composite
def chains(draw):
    n = draw(st.integers(2, 8))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(n, 3))
    lo, hi = -rng.uniform(0.1, 3.0, n), rng.uniform(0.1, 3.0, n)
    chain = synthetic_chain(rng.uniform(0.2, 1.5, n), axes, lo, hi,
                            eps=rng.uniform(0.3, 1.0, n))
    goal = rng.normal(size=3) * rng.uniform(0.1, 2.0) * np.sum(chain.offset[:, 0] + 1)
    return chain, goal


def tip(chain, goal):
    return [Effector(chain.n - 1, chain.element_end[-1], goal)]


@given(chains())
def test_ccd_is_sane_on_random_chains(case):
    chain, goal = case
    res = solve_ccd(chain, np.zeros(chain.n), tip(chain, goal), tol=1e-6, max_sweeps=100)
    assert np.all(np.isfinite(res.q))
    assert limits_respected(chain, res.q)
    assert np.all(np.diff(res.history) <= 1e-12 * (1 + res.history[:-1]))
    tails, ends = element_nodes(chain, res.q)
    rest = np.linalg.norm(chain.element_end - chain.element_tail, axis=1)
    assert np.allclose(np.linalg.norm(ends - tails, axis=1), rest, rtol=1e-9, atol=1e-12)


@given(chains())
def test_held_out_of_reach_goal_gives_a_still_pose(case):
    chain, goal = case
    reach = float(np.sum(np.linalg.norm(chain.element_end - chain.element_tail, axis=1)))
    far = goal / max(np.linalg.norm(goal), 1e-9) * 3 * reach
    q = np.zeros(chain.n)
    frames, errors = [], []
    for _ in range(8):  # the goal is held over frames: the pose settles, never swings back
        res = solve_ccd(chain, q, tip(chain, far), tol=1e-6, restarts=0)
        q = res.q
        frames.append(q.copy())
        errors.append(res.error)
    assert np.all(np.diff(errors) <= 1e-12 * errors[0])
    assert np.max(np.abs(frames[-1] - frames[-2])) < 1e-3


@given(chains(), st.integers(1, 6))
def test_interior_moves_never_break_the_chain(case, node):
    chain, goal = case
    node = min(node, chain.n - 1)
    res = solve_interior(chain, np.zeros(chain.n), node, goal, tol=1e-5, end_fixed=True)
    tails, ends = element_nodes(chain, res.q)
    assert np.allclose(tails[1:], ends[:-1], atol=1e-9)
    assert np.all(np.isfinite(res.q)) and limits_respected(chain, res.q)


def test_reachable_targets_within_limits_are_reached():
    rng = np.random.default_rng(7)
    n = 6
    axes = np.array([[0, 0, 1.0] if i % 2 == 0 else [0, 1.0, 0] for i in range(n)])
    chain = synthetic_chain(rng.uniform(0.5, 1.5, n), axes,
                            -rng.uniform(math.radians(45), math.radians(150), n),
                            rng.uniform(math.radians(45), math.radians(150), n))
    tol = 1e-3 * float(np.sum(np.linalg.norm(chain.element_end - chain.element_tail, axis=1)))
    reached = 0
    for _ in range(200):  # limits must not lock the chain: naive clamping fails ~1/3 here
        goal = element_nodes(chain, rng.uniform(chain.lo, chain.hi))[1][-1]
        reached += solve_ccd(chain, np.zeros(n), tip(chain, goal), tol=tol).position_error <= tol
    assert reached >= 0.98 * 200
