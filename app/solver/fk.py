"""Forward kinematics (THESIS §5, "Rotate Link"): poses of every DOF frame and element of a
chain from its joint values. ``frames`` runs the numba kernel; ``frames_reference`` is the
plain numpy version built from 4x4 homogeneous matrices, which the tests compare with it."""

from __future__ import annotations

import numpy as np

from app.solver import ccd_kernels as K
from app.solver.chain import KIND_ROTATION, ChainArrays


def base_frame(chain: ChainArrays, base: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """(R0, p0): rotation of the base element and the world position of its reference
    pivot, from the base element's 4x4 rest-relative transform (None = at rest)."""
    if base is None:
        return np.eye(3), chain.base_origin.copy()
    R0 = np.ascontiguousarray(base[:3, :3], dtype=np.float64)
    return R0, R0 @ chain.base_origin + base[:3, 3]


def frames(chain: ChainArrays, q: np.ndarray, base: np.ndarray | None = None
           ) -> tuple[np.ndarray, np.ndarray]:
    """(R, P): (n, 3, 3) rest-relative rotations and (n, 3) pivot positions of all DOF frames."""
    R0, p0 = base_frame(chain, base)
    n = chain.n
    R, P = np.zeros((n, 3, 3)), np.zeros((n, 3))
    K.fk_frames(chain.parent, chain.offset, chain.axis, chain.kind,
                np.ascontiguousarray(q, dtype=np.float64), R0, p0, R, P, np.zeros((3, 3)))
    return R, P


def axis_angle_matrix(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' formula, numpy version."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    cross = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + np.sin(angle) * cross + (1.0 - np.cos(angle)) * (cross @ cross)


def frames_reference(chain: ChainArrays, q: np.ndarray, base: np.ndarray | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Reference FK: each DOF is T(offset) · Rot(axis, q) (or a slide along its axis) in its
    parent's homogeneous frame, composed as 4x4 matrices."""
    R0, p0 = base_frame(chain, base)
    base4 = np.eye(4)
    base4[:3, :3], base4[:3, 3] = R0, p0
    world = []
    for k in range(chain.n):
        parent = base4 if chain.parent[k] < 0 else world[chain.parent[k]]
        local = np.eye(4)
        local[:3, 3] = chain.offset[k]
        if chain.kind[k] == KIND_ROTATION:
            local[:3, :3] = axis_angle_matrix(chain.axis[k], q[k])
        else:
            local[:3, 3] += chain.axis[k] * q[k]
        world.append(parent @ local)
    if not world:
        return np.zeros((0, 3, 3)), np.zeros((0, 3))
    stack = np.stack(world)
    return stack[:, :3, :3].copy(), stack[:, :3, 3].copy()


def element_matrices(chain: ChainArrays, q: np.ndarray, base: np.ndarray | None = None
                     ) -> np.ndarray:
    """(E, 4, 4) rest-relative rigid transforms of the chain's elements, in
    ``chain.element_ids`` order: an element on frame k maps x to R_k (x − pivot_k) + P_k."""
    R, P = frames(chain, q, base)
    R0, p0 = base_frame(chain, base)
    out = np.tile(np.eye(4), (len(chain.element_ids), 1, 1))
    for i, f in enumerate(chain.element_frame):
        Rf, Pf, org = (R0, p0, chain.base_origin) if f < 0 else (R[f], P[f],
                                                                 chain.pivot_rest[f])
        out[i, :3, :3] = Rf
        out[i, :3, 3] = Pf - Rf @ org
    return out


def element_nodes(chain: ChainArrays, q: np.ndarray, base: np.ndarray | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Current (E, 3) tail and end nodes of every element."""
    T = element_matrices(chain, q, base)
    tails = np.einsum("eij,ej->ei", T[:, :3, :3], chain.element_tail) + T[:, :3, 3]
    ends = np.einsum("eij,ej->ei", T[:, :3, :3], chain.element_end) + T[:, :3, 3]
    return tails, ends


def rotate_link(chain: ChainArrays, q: np.ndarray, dof: int, delta: float) -> np.ndarray:
    """"Rotate Link" by hand: change one DOF by ``delta``, clamped to its range; the
    sub-chain below it follows (forward kinematics)."""
    out = np.array(q, dtype=np.float64)
    out[dof] = np.clip(out[dof] + delta, chain.lo[dof], chain.hi[dof])
    return out
