"""Small vector and quaternion helpers shared by the document (no Qt, no numba)."""

from __future__ import annotations

import numpy as np

from app.model.ranges import Range

Vec3 = np.ndarray  # shape (3,), float64

# Positions in puppet space (mesh vertices, bone nodes, pivots, the hand). Far beyond any
# puppet, and small enough that squared distances and float32 rendering never overflow.
COORDINATE_LIMIT = 1e7
COORDINATE = Range(-COORDINATE_LIMIT, COORDINATE_LIMIT, label="coordinate")
SIZE = Range(0.0, 2 * COORDINATE_LIMIT, low_open=True, label="size")  # radii, lengths


def vec3(x: float, y: float, z: float) -> Vec3:
    return np.array([x, y, z], dtype=np.float64)


def quat_identity() -> np.ndarray:
    """Unit quaternion (w, x, y, z) for no rotation."""
    return np.array([1.0, 0.0, 0.0, 0.0])


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """3x3 rotation matrix of a (not necessarily normalised) quaternion (w, x, y, z)."""
    w, x, y, z = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = np.asarray(axis, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    half = 0.5 * angle
    return np.concatenate([[np.cos(half)], np.sin(half) * axis])


def quat_from_matrix(m: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w >= 0 of a 3x3 rotation matrix (Shepperd's method:
    the largest of the four squared components is taken as the pivot, for accuracy)."""
    m = np.asarray(m, dtype=np.float64)
    t = np.trace(m)
    squares = np.array([1.0 + t, 1.0 + 2 * m[0, 0] - t, 1.0 + 2 * m[1, 1] - t,
                        1.0 + 2 * m[2, 2] - t])
    i = int(np.argmax(squares))
    r = 0.5 * np.sqrt(max(squares[i], 0.0))
    f = 0.25 / r
    if i == 0:
        q = [r, (m[2, 1] - m[1, 2]) * f, (m[0, 2] - m[2, 0]) * f, (m[1, 0] - m[0, 1]) * f]
    elif i == 1:
        q = [(m[2, 1] - m[1, 2]) * f, r, (m[0, 1] + m[1, 0]) * f, (m[0, 2] + m[2, 0]) * f]
    elif i == 2:
        q = [(m[0, 2] - m[2, 0]) * f, (m[0, 1] + m[1, 0]) * f, r, (m[1, 2] + m[2, 1]) * f]
    else:
        q = [(m[1, 0] - m[0, 1]) * f, (m[0, 2] + m[2, 0]) * f, (m[1, 2] + m[2, 1]) * f, r]
    out = np.asarray(q, dtype=np.float64)
    out /= np.linalg.norm(out)
    return -out if out[0] < 0 else out
