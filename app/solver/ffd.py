"""Free-form deformation at joints (THESIS §7 / §9 Beyond, fig. 9.3; Parent 2008).

An optional Bernstein lattice spans a joint, its ``along`` axis running from the parent
element's side (s = 0) to the child's (s = 1). When the joint bends, the lattice's control
points are carried by a transform that goes smoothly from the parent's to the child's
(rotation angle and translation eased by smoothstep(s)); points inside follow the lattice. The
control points on the outside of the bend spread apart and those on the inside crowd together,
so the skin stretches outside and compresses inside instead of folding at a crease.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(eq=False)
class JointLattice:
    """An oriented box lattice: ``frame`` columns are its local axes, ``half_extents`` its
    half sizes along them, ``degree`` the Bernstein degree per axis (control points = degree
    + 1 per axis); ``along`` is the local axis that runs parent → child."""

    center: np.ndarray
    frame: np.ndarray
    half_extents: np.ndarray
    degree: tuple[int, int, int] = (2, 2, 3)
    along: int = 2

    def local(self, points: np.ndarray) -> np.ndarray:
        """Lattice coordinates in [0, 1]^3 inside the box."""
        rel = (np.asarray(points, dtype=np.float64) - self.center) @ self.frame
        return 0.5 + 0.5 * rel / np.asarray(self.half_extents, dtype=np.float64)

    def contains(self, points: np.ndarray) -> np.ndarray:
        u = self.local(points)
        return np.all((u >= 0.0) & (u <= 1.0), axis=1)

    def rest_controls(self) -> np.ndarray:
        """(l+1, m+1, n+1, 3) control points of the undeformed lattice."""
        axes = [np.linspace(0.0, 1.0, d + 1) for d in self.degree]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
        rel = (grid - 0.5) * 2.0 * np.asarray(self.half_extents, dtype=np.float64)
        return self.center + rel @ self.frame.T


def _bernstein(degree: int, t: np.ndarray) -> np.ndarray:
    """(len(t), degree + 1) Bernstein basis."""
    k = np.arange(degree + 1)
    binom = np.array([math.comb(degree, i) for i in k], dtype=np.float64)
    t = t[:, None]
    return binom * t**k * (1.0 - t) ** (degree - k)


def _axis_angle(rotation: np.ndarray) -> tuple[np.ndarray, float]:
    angle = math.acos(max(-1.0, min(1.0, 0.5 * (np.trace(rotation) - 1.0))))
    if angle < 1e-12:
        return np.array([1.0, 0.0, 0.0]), 0.0
    axis = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0],
                     rotation[1, 0] - rotation[0, 1]])
    norm = np.linalg.norm(axis)
    if norm < 1e-12:  # 180°: take the axis from the symmetric part
        w, v = np.linalg.eigh(0.5 * (rotation + rotation.T))
        axis = v[:, np.argmax(w)]
        norm = 1.0
    return axis / norm, angle


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    k = axis / np.linalg.norm(axis)
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * kx + (1.0 - math.cos(angle)) * (kx @ kx)


def bent_controls(lattice: JointLattice, parent: np.ndarray, child: np.ndarray,
                  pivot: np.ndarray) -> np.ndarray:
    """Control points for a joint whose parent and child elements moved by the 4x4 rigid
    transforms ``parent`` and ``child`` (relative to rest); the bend happens about ``pivot``
    (the link's rest pivot). s = 0 controls move with the parent, s = 1 with the child."""
    rest = lattice.rest_controls()
    relative = np.linalg.inv(parent) @ child
    axis, angle = _axis_angle(relative[:3, :3])
    # the relative motion as a rotation about the pivot plus what translation remains
    shift = relative[:3, 3] - (pivot - relative[:3, :3] @ pivot)
    steps = lattice.degree[lattice.along] + 1
    out = np.empty_like(rest)
    for i, s in enumerate(np.linspace(0.0, 1.0, steps)):
        ease = s * s * (3.0 - 2.0 * s)
        r = _rotation(axis, ease * angle)
        sl = [slice(None)] * 3
        sl[lattice.along] = i
        pts = rest[tuple(sl)].reshape(-1, 3)
        moved = (pts - pivot) @ r.T + pivot + ease * shift
        moved = moved @ parent[:3, :3].T + parent[:3, 3]
        out[tuple(sl)] = moved.reshape(rest[tuple(sl)].shape)
    return out


def ffd(lattice: JointLattice, controls: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Deform ``points`` by the lattice: inside, the trivariate Bernstein blend of
    ``controls``; outside, unchanged. With rest controls this is the identity."""
    pts = np.asarray(points, dtype=np.float64)
    out = pts.copy()
    inside = lattice.contains(pts)
    if not inside.any():
        return out
    u = lattice.local(pts[inside])
    bu, bv, bw = (_bernstein(d, u[:, k]) for k, d in enumerate(lattice.degree))
    out[inside] = np.einsum("pi,pj,pk,ijkc->pc", bu, bv, bw, controls)
    return out


FFD_REACH = 0.12  # a joint's lattice reaches this fraction of the hull's diagonal across


def joint_lattices(rig, hull_vertices: np.ndarray) -> list[tuple[JointLattice, int, int,
                                                                 np.ndarray]]:
    """A lattice at every joint between two bones (the "use FFD" setting of the Skin
    Simulation dock): centred where the child bone starts, its ``along`` axis from the
    parent's direction to the child's, half as long as the shorter bone and ``FFD_REACH``
    of the hull's diagonal across. (lattice, parent id, child id, pivot) per joint."""
    size = float(np.linalg.norm(np.ptp(np.asarray(hull_vertices, np.float64), axis=0)))
    out = []
    for link in rig.links.values():
        parent, child = rig.bones.get(link.parent), rig.bones.get(link.child)
        if parent is None or child is None:
            continue
        pivot = np.asarray(child.tail, dtype=np.float64)
        d_p = np.asarray(parent.end, np.float64) - np.asarray(parent.tail, np.float64)
        d_c = np.asarray(child.end, np.float64) - pivot
        if np.linalg.norm(d_p) < 1e-12 or np.linalg.norm(d_c) < 1e-12:
            continue
        along = d_p / np.linalg.norm(d_p) + d_c / np.linalg.norm(d_c)
        if np.linalg.norm(along) < 1e-9:  # the child folds straight back: no joint box
            continue
        along /= np.linalg.norm(along)
        helper = np.eye(3)[int(np.argmin(np.abs(along)))]
        side = np.cross(along, helper)
        side /= np.linalg.norm(side)
        frame = np.column_stack([side, np.cross(along, side), along])
        half = 0.25 * min(np.linalg.norm(d_p), np.linalg.norm(d_c))
        out.append((JointLattice(center=pivot, frame=frame,
                                 half_extents=np.array([FFD_REACH * size, FFD_REACH * size,
                                                        half])),
                    int(link.parent), int(link.child), pivot))
    return out
