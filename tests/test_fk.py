"""Forward kinematics: kernel vs. 4x4 reference, rig chains, element transforms contract."""

import math

import numpy as np
import pytest

from app.model.io.puppet_xml import load_puppet
from app.solver import kinematics as kin
from app.solver.chain import build_chain, synthetic_chain
from app.solver.fk import element_nodes, frames, frames_reference, rotate_link

PUPPETS = ["teddy", "lamp", "sheet", "frog", "egg", "sharkfin"]


@pytest.fixture(scope="module", params=PUPPETS)
def rig(request):
    return load_puppet(f"resources/puppets/{request.param}.xml").rig


def test_rest_state_gives_identity_and_rest_nodes(rig):
    ids, T = kin.element_transforms(rig, kin.rest_state(rig))
    assert sorted(ids.tolist()) == sorted([*rig.bones, *rig.boxes])
    assert np.allclose(T, np.eye(4))
    for cid in rig.connections:
        chain = build_chain(rig, cid)
        tails, ends = element_nodes(chain, np.zeros(chain.n))
        for i, e in enumerate(chain.element_ids):
            assert np.allclose(tails[i], rig.bones[int(e)].tail)
            assert np.allclose(ends[i], rig.bones[int(e)].end)


def test_kernel_matches_reference_on_rig_chains(rig):
    rng = np.random.default_rng(1)
    for cid in rig.connections:
        chain = build_chain(rig, cid)
        q = rng.uniform(chain.lo, chain.hi)
        R, P = frames(chain, q)
        Rr, Pr = frames_reference(chain, q)
        assert np.allclose(R, Rr, atol=1e-12) and np.allclose(P, Pr, atol=1e-12)


def test_chain_stays_connected_and_rigid(rig):
    rng = np.random.default_rng(2)
    for cid in rig.connections:
        chain = build_chain(rig, cid)
        tails, ends = element_nodes(chain, rng.uniform(chain.lo, chain.hi))
        rest = np.linalg.norm(chain.element_end - chain.element_tail, axis=1)
        assert np.allclose(np.linalg.norm(ends - tails, axis=1), rest, rtol=1e-9)
        for link_id in rig.connections[cid].links:
            link = rig.links[link_id]
            child = chain.element_index(link.child)
            # the child's tail is the joint and stays on the parent's end node
            parent = chain.element_index(link.parent)
            if np.allclose(rig.bones[link.parent].end, rig.bones[link.child].tail):
                assert np.allclose(tails[child], ends[parent], atol=1e-12)


def test_rotate_link_turns_the_subchain_about_the_pivot():
    chain = synthetic_chain(np.array([1.0, 1.0]), np.array([[0, 0, 1.0], [0, 0, 1.0]]),
                            np.full(2, -math.pi), np.full(2, math.pi))
    q = rotate_link(chain, np.zeros(2), 0, math.pi / 2)
    _, ends = element_nodes(chain, q)
    assert np.allclose(ends[-1], [0.0, 2.0, 0.0], atol=1e-12)
    q = rotate_link(chain, np.zeros(2), 1, 10.0)  # clamped to the range
    assert q[1] == pytest.approx(math.pi)


def test_element_transforms_follow_a_solved_pose():
    rig = load_puppet("resources/puppets/teddy.xml").rig
    state = kin.rest_state(rig)
    cid = 1
    paw = rig.connection_ends(cid)[-1]
    chain = build_chain(rig, cid)
    q = 0.5 * (chain.lo + chain.hi)  # a pose within the limits, so the goal is reachable
    goal = element_nodes(chain, q)[1][-1]
    new, pos = kin.solve(rig, state, [kin.Goal(paw, goal)])
    ids, T = kin.element_transforms(rig, new)
    i = int(np.flatnonzero(ids == paw)[0])
    moved = T[i, :3, :3] @ rig.bones[paw].end + T[i, :3, 3]
    assert np.allclose(moved, pos[paw][1], atol=1e-12)
    assert np.linalg.norm(moved - goal) < 1e-3
    R = T[i, :3, :3]
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
