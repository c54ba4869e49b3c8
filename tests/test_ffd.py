"""FFD at joints (fig. 9.3): bending stretches the outside and compresses the inside."""

from __future__ import annotations

import numpy as np

from app.solver.ffd import JointLattice, bent_controls, ffd


def _bend(angle):
    t = np.eye(4)
    c, s = np.cos(angle), np.sin(angle)
    t[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]  # about y through the origin
    return t


def _bar():
    z = np.linspace(-0.5, 0.5, 21)
    outer = np.column_stack([np.full(21, 0.1), np.zeros(21), z])
    inner = np.column_stack([np.full(21, -0.1), np.zeros(21), z])
    return outer, inner


def _lattice():
    return JointLattice(center=np.zeros(3), frame=np.eye(3),
                        half_extents=np.array([0.2, 0.2, 0.5]))


def test_rest_lattice_is_the_identity_and_outside_points_stay():
    lat = _lattice()
    outer, _ = _bar()
    pts = np.vstack([outer, [[2.0, 0, 0]]])
    out = ffd(lat, lat.rest_controls(), pts)
    assert np.allclose(out, pts)
    bent = ffd(lat, bent_controls(lat, np.eye(4), _bend(0.8), np.zeros(3)), pts)
    assert np.array_equal(bent[-1], pts[-1])


def test_bend_stretches_outside_and_compresses_inside():
    lat = _lattice()
    outer, inner = _bar()
    controls = bent_controls(lat, np.eye(4), _bend(np.radians(60)), np.zeros(3))
    length = lambda p: np.linalg.norm(np.diff(p, axis=0), axis=1).sum()  # noqa: E731
    # rotating about +y moves +z toward +x: the -x side is the outside of this bend
    bent_outer, bent_inner = ffd(lat, controls, outer), ffd(lat, controls, inner)
    assert length(bent_inner) > 1.03 * length(inner)
    assert length(bent_outer) < 0.97 * length(outer)
    # the ends follow parent (s = 0) and child (s = 1)
    assert np.allclose(bent_outer[0], outer[0])
    assert np.allclose(bent_outer[-1], _bend(np.radians(60))[:3, :3] @ outer[-1], atol=1e-9)
