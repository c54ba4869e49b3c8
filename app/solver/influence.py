"""Influence regions: which inner-layer points a bone's superquadric or a box contains
(THESIS §3, eq. 3.1). Arrays in, arrays out; no Qt, no model objects in the hot path."""

from __future__ import annotations

import numpy as np


def superquadric_r(local: np.ndarray, radii: np.ndarray, e: float, n: float) -> np.ndarray:
    """Barr's inside-outside function of eq. 3.1 for points in the region's local frame:

        r = ( |x/a_x|^(2/e) + |y/a_y|^(2/e) )^(e/n) + |z/a_z|^(2/n)

    r < 1 inside, r = 1 on the surface, r > 1 outside; e = n = 1 is a plain ellipsoid."""
    scaled = np.abs(np.asarray(local, dtype=np.float64) / np.asarray(radii, dtype=np.float64))
    across = scaled[:, 0] ** (2.0 / e) + scaled[:, 1] ** (2.0 / e)
    return across ** (e / n) + scaled[:, 2] ** (2.0 / n)


def points_in_superquadric(
    points: np.ndarray, center: np.ndarray, frame: np.ndarray, radii: np.ndarray,
    e: float = 1.0, n: float = 1.0,
) -> np.ndarray:
    """Indices of ``points`` inside the superquadric centred at ``center`` whose local axes
    are the columns of ``frame`` (a 3x3 rotation)."""
    local = (np.asarray(points, dtype=np.float64) - center) @ frame
    return np.flatnonzero(superquadric_r(local, radii, e, n) < 1.0)


def points_in_box(
    points: np.ndarray, center: np.ndarray, frame: np.ndarray, half_extents: np.ndarray
) -> np.ndarray:
    """Indices of ``points`` inside the oriented box (THESIS §3.1.1)."""
    local = (np.asarray(points, dtype=np.float64) - center) @ frame
    return np.flatnonzero(np.all(np.abs(local) <= half_extents, axis=1))
