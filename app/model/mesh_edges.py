"""Row and edge bookkeeping of triangle meshes with sorts of int64 keys: the first occurrence
of each distinct row, and watertightness / winding consistency exactly as trimesh defines
them. ``np.unique(axis=0)`` and trimesh's face graph spend seconds on a 1.7-million-vertex
mesh (structured sorts, Python-level grouping); these give the same answers in a fraction.
"""

from __future__ import annotations

import numpy as np


def first_rows(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For an (n, k) integer array: the index of the first occurrence of each distinct row
    and, per row, which distinct row it is — the ``return_index`` / ``return_inverse`` of
    ``np.unique(rows, axis=0)`` (distinct rows in lexicographic order)."""
    n = len(rows)
    if n == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    order = _row_order(rows)  # stable: equal rows keep their file order
    ordered = rows[order]
    starts = np.ones(n, dtype=bool)
    starts[1:] = np.any(ordered[1:] != ordered[:-1], axis=1)
    inverse = np.empty(n, dtype=np.int64)
    inverse[order] = np.cumsum(starts) - 1
    return order[starts].astype(np.int64), inverse


def _row_order(rows: np.ndarray) -> np.ndarray:
    """The stable lexicographic order of integer rows; one sort of packed keys when three
    non-negative columns fit 21 bits each (faces of meshes below two million vertices),
    which is several times faster than a lexsort and sorts the same."""
    if rows.shape[1] == 3 and rows.min() >= 0 and rows.max() < 1 << 21:
        packed = (rows[:, 0] << 42) | (rows[:, 1] << 21) | rows[:, 2]
        return np.argsort(packed, kind="stable")
    return np.lexsort(rows.T[::-1])


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (n, 3) arrays: np.cross's arithmetic, operation for
    operation (so the same bits), without its generic axis handling (4x faster)."""
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    return np.column_stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def float_rows_as_keys(values: np.ndarray) -> np.ndarray:
    """Finite float64 rows as integer rows that are equal exactly when the floats are
    (``-0.0`` first becomes ``0.0``)."""
    return np.ascontiguousarray(values + 0.0, dtype=np.float64).view(np.int64)


def _edge_runs(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The directed edges of every triangle (trimesh's order: 01 12 20), the order sorting
    them by undirected edge, and the run length of the undirected edge at each sorted place."""
    edges = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2).astype(np.int64)
    n = int(edges.max()) + 1 if len(edges) else 1
    key = np.minimum(edges[:, 0], edges[:, 1]) * n + np.maximum(edges[:, 0], edges[:, 1])
    order = np.argsort(key, kind="stable")
    ordered = key[order]
    starts = np.flatnonzero(np.concatenate([[True], ordered[1:] != ordered[:-1]]))
    lengths = np.diff(np.concatenate([starts, [len(ordered)]]))
    return edges, order, np.repeat(lengths, lengths)


def is_watertight(faces: np.ndarray) -> bool:
    """Every edge is shared by exactly two triangles."""
    if len(faces) == 0:
        return False
    _, _, run = _edge_runs(faces)
    return bool(np.all(run == 2))


def is_winding_consistent(faces: np.ndarray) -> bool:
    """Every edge shared by exactly two triangles is walked in opposite directions by them
    (edges with one or three triangles are not judged, as in trimesh)."""
    if len(faces) == 0:
        return False
    edges, order, run = _edge_runs(faces)
    paired = edges[order[run == 2]].reshape(-1, 4)  # the two directed edges of each pair
    return bool(np.all(paired[:, 1] == paired[:, 2]))
