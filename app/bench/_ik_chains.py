"""Chains built through the document API (bones, links, a connection), for the IK benchmark
and the IK property tests: hinges about chosen or random axes (``Link.axis_orientation``) and
ball joints limited by cones and twist ranges."""

from __future__ import annotations

import math

import numpy as np

from app.model.rig import Bone, Connection, Link, Rig, aimed_axis_orientation, link_frame
from app.solver.chain import ChainArrays
from app.solver.fk import frames
from app.solver.jacobian import project_limits_reference

ROOT_LENGTH = 1e-3  # the fixed root bone the chain hangs from


def _hinge(link_id: int, parent: int, pivot: np.ndarray, lo: float, hi: float) -> Link:
    """A one-DOF rotation link about its frame's x axis, range lo..hi."""
    return Link(link_id, parent, link_id, np.array(pivot, dtype=np.float64),
                axes=(True, False, False), ranges={"YZ": (lo, hi), "XZ": (0.0, 0.0),
                                                   "XY": (0.0, 0.0)})


def _straight_bones(lengths: np.ndarray) -> Rig:
    """A rig of bones in a straight line along +x from the origin, after a short root."""
    rig = Rig()
    rig.bones[0] = Bone(0, np.array([-ROOT_LENGTH, 0.0, 0.0]), np.zeros(3), name="root")
    x = np.concatenate([[0.0], np.cumsum(lengths)])
    for i in range(len(lengths)):
        rig.bones[i + 1] = Bone(i + 1, np.array([x[i], 0.0, 0.0]),
                                np.array([x[i + 1], 0.0, 0.0]), name=f"bone {i + 1}")
    rig.connections[1] = Connection(1, links=list(range(1, len(lengths) + 1)), root=0)
    return rig


def hinge_chain_rig(lengths: np.ndarray, axes: np.ndarray, lo: np.ndarray, hi: np.ndarray
                    ) -> Rig:
    """A straight chain of bones along +x, joint i a hinge about the world direction
    ``axes[i]`` with range lo[i]..hi[i] — the benchmark's standard chain, rigged the way a
    user rigs it (each hinge's axis aimed with the axis gizmo's function)."""
    rig = _straight_bones(lengths)
    for i in range(len(lengths)):
        link = _hinge(i + 1, i, rig.bones[i + 1].tail, float(lo[i]), float(hi[i]))
        link.axis_orientation = aimed_axis_orientation(rig, link, 0, axes[i])
        rig.links[i + 1] = link
    return rig


def ball_chain_rig(lengths: np.ndarray, half_angles: np.ndarray, twist: np.ndarray) -> Rig:
    """A straight chain along +x of ball joints (three free axes), each limited to a cone of
    half angle ``half_angles[i]`` about its bone and a twist of ±``twist[i]``."""
    rig = _straight_bones(lengths)
    for i in range(len(lengths)):
        link = Link(i + 1, i, i + 1, rig.bones[i + 1].tail.copy(),
                    cone_half_angle=float(half_angles[i]),
                    twist_range=(-float(twist[i]), float(twist[i])))
        link.cone_axis = link_frame(rig, link).T @ np.array([1.0, 0.0, 0.0])
        rig.links[i + 1] = link
    return rig


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def random_chain_rig(rng: np.random.Generator, joints: int, ball_share: float = 0.5) -> Rig:
    """A serial chain wandering in 3D: bone lengths 0.2..1.5; each joint a hinge about a
    random axis (range −(0.2..2.8)..(0.2..2.8) rad) or a ball joint whose cone (half angle
    0.3..2 rad, its axis up to 0.8 of that away from the bone, so rest is inside) and twist
    range (±0.2..2.5 rad) limit it, its axes turned to a random frame."""
    rig = Rig()
    d = _unit(rng.normal(size=3))
    p = np.zeros(3)
    rig.bones[0] = Bone(0, p - 0.3 * d, p.copy(), name="root")
    for i in range(1, joints + 1):
        d = _unit(d + 0.9 * rng.normal(size=3))
        length = rng.uniform(0.2, 1.5)
        rig.bones[i] = Bone(i, p.copy(), p + length * d, name=f"bone {i}")
        turn = _unit(rng.normal(size=4))
        if rng.uniform() < ball_share:
            link = Link(i, i - 1, i, p.copy(), axis_orientation=turn)
            half = rng.uniform(0.3, 2.0)
            off = rng.uniform(0.0, 0.8 * half)
            side = _unit(np.cross(d, rng.normal(size=3)))
            link.cone_axis = link_frame(rig, link).T @ (math.cos(off) * d + math.sin(off) * side)
            link.cone_half_angle = half
            link.twist_range = (-rng.uniform(0.2, 2.5), rng.uniform(0.2, 2.5))
        else:
            link = _hinge(i, i - 1, p, -rng.uniform(0.2, 2.8), rng.uniform(0.2, 2.8))
            link.axis_orientation = turn
        rig.links[i] = link
        p = p + length * d
    rig.connections[1] = Connection(1, links=list(range(1, joints + 1)), root=0)
    return rig


def admissible_pose(chain: ChainArrays, rng: np.random.Generator) -> np.ndarray:
    """A random pose within every limit: uniform in the ranges drawn toward rest by a random
    factor, then projected onto the cones and twist limits."""
    lo, hi = np.maximum(chain.lo, -math.pi), np.minimum(chain.hi, math.pi)
    return project_limits_reference(chain, rng.uniform(lo, hi) * rng.uniform(0.2, 1.0))


def tip_pose(chain: ChainArrays, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(position, rest-relative rotation) of the last element's end node at q."""
    R, P = frames(chain, q)
    f = int(chain.element_frame[-1])
    return R[f] @ (chain.element_end[-1] - chain.pivot_rest[f]) + P[f], R[f]
