"""The influence-region inside test of eq. 3.1."""

from __future__ import annotations

import numpy as np

from app.model.rig import Bone, Superquadric
from app.solver.influence import points_in_box, points_in_superquadric, superquadric_r


def test_ellipsoid_surface_is_r_equal_one() -> None:
    radii = np.array([1.0, 2.0, 3.0])
    on_surface = np.array([[1.0, 0, 0], [0, 2.0, 0], [0, 0, 3.0], [0, 0, -3.0]])
    np.testing.assert_allclose(superquadric_r(on_surface, radii, 1.0, 1.0), 1.0)
    assert superquadric_r(np.array([[0.5, 0.5, 0.5]]), radii, 1, 1)[0] < 1
    assert superquadric_r(np.array([[0.9, 1.8, 0.0]]), radii, 1, 1)[0] > 1


def test_small_exponents_make_a_box_like_region() -> None:
    corner = np.array([[0.8, 0.8, 0.8]])
    radii = np.ones(3)
    assert superquadric_r(corner, radii, 1.0, 1.0)[0] > 1  # outside the ellipsoid
    assert superquadric_r(corner, radii, 0.2, 0.2)[0] < 1  # inside the squarish one


def test_bone_frame_orients_the_region_along_the_bone() -> None:
    bone = Bone(id=0, tail=np.array([0.0, 0, 0]), end=np.array([4.0, 0, 0]),
                influence=Superquadric(radii=np.array([0.5, 0.5, 2.5])))
    points = np.array([[3.9, 0, 0], [2.0, 0.6, 0], [2.0, 0.0, 0.4], [-0.6, 0, 0]])
    inside = points_in_superquadric(points, bone.midpoint, bone.frame(), bone.influence.radii)
    assert inside.tolist() == [0, 2]


def test_box_contains_only_points_within_its_half_extents() -> None:
    angle = np.pi / 4
    frame = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0],
                      [0, 0, 1]])
    points = np.array([[0.0, 0.0, 0.0], [0.9, 0.9, 0.0], [1.2, 0.0, 0.0]])
    inside = points_in_box(points, np.zeros(3), frame, np.array([1.5, 0.2, 1.0]))
    assert inside.tolist() == [0, 1]
