"""numba kernels agree with their numpy references."""

import math

import numpy as np
import pytest

from app.model.io.puppet_xml import load_puppet
from app.model.rig import Bone, Connection, Link, Rig
from app.solver import ccd_kernels as K
from app.solver.ccd import Effector, solve_ccd, sweep, sweep_reference
from app.solver.chain import build_chain, synthetic_chain
from app.solver.constraints import limits_respected, project_joint_reference
from app.solver.fk import frames, frames_reference
from app.solver.jacobian import (
    dls_step,
    dls_step_reference,
    newton_step,
    newton_step_reference,
    project_limits_reference,
)


def random_chain(seed, n=7):
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(n, 3))
    kinds = (rng.uniform(size=n) < 0.2).astype(np.int64)
    lo, hi = -rng.uniform(0.2, 3.0, n), rng.uniform(0.2, 3.0, n)
    return synthetic_chain(rng.uniform(0.3, 1.2, n), axes, lo, hi, kinds=kinds,
                           eps=rng.uniform(0.3, 1.0, n), max_step=1.0)


@pytest.mark.parametrize("seed", range(8))
def test_fk_and_sweep_kernels_match_reference(seed):
    chain = random_chain(seed)
    rng = np.random.default_rng(100 + seed)
    q = rng.uniform(chain.lo, chain.hi)
    base = np.eye(4)
    base[:3, 3] = rng.normal(size=3)
    R, P = frames(chain, q, base)
    Rr, Pr = frames_reference(chain, q, base)
    assert np.allclose(R, Rr, atol=1e-12) and np.allclose(P, Pr, atol=1e-12)
    eff = Effector(chain.n - 1, chain.element_end[-1], rng.normal(size=3) * 2)
    qk, ek = sweep(chain, q, [eff], base)
    qr, er = sweep_reference(chain, q, [eff], base)
    assert np.allclose(qk, qr, atol=1e-10) and ek == pytest.approx(er, rel=1e-9)


def test_tree_sweep_with_two_effectors_matches_reference():
    rig = load_puppet("resources/puppets/frog.xml").rig
    chain = build_chain(rig, 1)
    effs = [Effector(int(chain.element_frame[i]), chain.element_end[i],
                     chain.element_end[i] + [0.0, 0.05, 0.02]) for i in (1, 2)]
    qk, ek = sweep(chain, np.zeros(chain.n), effs)
    qr, er = sweep_reference(chain, np.zeros(chain.n), effs)
    assert np.allclose(qk, qr, atol=1e-12) and ek == pytest.approx(er, rel=1e-10)


def test_cone_projection_kernel_matches_reference():
    rig = Rig()
    rig.bones[0] = Bone(0, np.array([0.0, -1.0, 0.0]), np.zeros(3))
    rig.bones[1] = Bone(1, np.zeros(3), np.array([0.0, 1.0, 0.0]))
    rig.links[1] = Link(1, 0, 1, np.zeros(3), cone_axis=np.array([0.0, 0.0, 1.0]),
                        cone_half_angle=math.radians(25), twist_range=(-0.3, 0.3))
    rig.connections[1] = Connection(1, links=[1], root=0)
    c = build_chain(rig, 1)
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(-1.5, 1.5, 3)
        qk = q.copy()
        K.project_joint(0, qk, c.axis, c.lo, c.hi, c.joint_first, c.joint_count, c.cone_axis,
                        c.cone_cos, c.twist_lo, c.twist_hi, c.rest_dir, c.joint_reversed,
                        np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3)), np.zeros(3))
        assert np.allclose(qk, project_joint_reference(c, 0, q), atol=1e-12)


def cone_rig_chain(seed):
    """Three ball joints with cones and twist limits, axes turned away from the parents'."""
    rng = np.random.default_rng(seed)
    rig = Rig()
    p = np.zeros(3)
    for i in range(4):
        d = rng.normal(size=3)
        rig.bones[i] = Bone(i, p.copy(), p + d / np.linalg.norm(d) * rng.uniform(0.4, 1.0))
        p = rig.bones[i].end
    for i in range(1, 4):
        q = rng.normal(size=4)
        rig.links[i] = Link(i, i - 1, i, rig.bones[i].tail.copy(),
                            axis_orientation=q / np.linalg.norm(q),
                            cone_axis=rng.normal(size=3), cone_half_angle=rng.uniform(0.3, 1.5),
                            twist_range=(-rng.uniform(0.1, 1.0), rng.uniform(0.1, 1.0)))
    rig.connections[1] = Connection(1, links=[1, 2, 3], root=0)
    return build_chain(rig, 1)


@pytest.mark.parametrize("seed", range(6))
def test_dls_step_kernel_matches_reference(seed):
    chain = random_chain(seed, n=6) if seed < 3 else cone_rig_chain(seed)
    rng = np.random.default_rng(seed)
    q = np.clip(rng.uniform(chain.lo, chain.hi) * 1.3, chain.lo, chain.hi)
    if seed >= 3:  # joints on their cone rims and twist limits: the step's active set
        q = project_limits_reference(chain, q)
    tip_frame, mid_frame = chain.n - 1, min(2, chain.n - 2)
    axes = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    effs = [Effector(tip_frame, chain.element_end[-1], rng.normal(size=3),
                     goal_axes=axes * np.sign(np.linalg.det(axes)), w_o=0.7),
            Effector(mid_frame, chain.element_end[2], rng.normal(size=3))]
    qk = dls_step(chain, q, effs, 0.3, 0.8)
    assert np.allclose(qk, dls_step_reference(chain, q, effs, 0.3, 0.8), atol=1e-8)
    assert limits_respected(chain, qk)


@pytest.mark.parametrize("seed", range(6))
def test_newton_step_kernel_matches_reference(seed):
    """The Newton polish's step (closed-form Hessian, active set of ranges, cones, twist)
    against the numpy step whose Hessian is central differences of the Jacobian, for goals
    out of reach (two effectors on a tree-free chain: the tip and a middle node)."""
    chain = random_chain(seed, n=6) if seed < 3 else cone_rig_chain(seed)
    rng = np.random.default_rng(seed)
    q = np.clip(rng.uniform(chain.lo, chain.hi) * 1.3, chain.lo, chain.hi)
    if seed >= 3:
        q = project_limits_reference(chain, q)
    far = 3.0 * float(np.sum(np.linalg.norm(chain.offset, axis=1)) + 1.0)
    effs = [Effector(chain.n - 1, chain.element_end[-1], far * np.array([0.3, 0.9, 0.2])),
            Effector(min(2, chain.n - 2), chain.element_end[2], rng.normal(size=3))]
    for mu in (0.5 * far * far, 5.0 * far * far):
        qk, qr = newton_step(chain, q, effs, mu), newton_step_reference(chain, q, effs, mu)
        assert qk is not None and qr is not None
        assert np.allclose(qk, qr, atol=1e-6)
        assert limits_respected(chain, qk) and not np.allclose(qk, q)
    # an undamped step at a random pose meets negative curvature: the kernel reports it
    # when even its largest damping fails only if the reference says the matrix is not PD
    if newton_step(chain, q, effs, 1e-12) is None:
        assert newton_step_reference(chain, q, effs, 1e-12 * 4.0 ** (K.NEWTON_TRIES - 1)) is None


def test_newton_polish_reaches_the_closest_pose_where_ccd_creeps():
    """Beyond reach on a chain of cone-limited balls the Newton polish ends each descent at
    its local best in a few sweeps; CCD alone is still creeping after its whole budget."""
    from app.bench.ik import ball_case
    case = ball_case(6)
    chain = case.chain
    goal = chain.base_origin + np.array([0.2, 1.0, 0.4]) * 1.3 * case.reach
    effs = [Effector(chain.n - 1, case.tip, goal)]
    newton = solve_ccd(chain, np.zeros(chain.n), effs, case.tol, restarts=0)
    ccd = solve_ccd(chain, np.zeros(chain.n), effs, case.tol, restarts=0, polish_iters=0)
    assert newton.sweeps < 0.5 * ccd.sweeps
    assert newton.position_error <= ccd.position_error + 1e-9 * case.reach
