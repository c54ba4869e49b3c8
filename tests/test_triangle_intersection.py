"""The exact triangle–triangle crossing count behind the lip and self-intersection metrics:
the numba kernel agrees with its numpy twin, a closed surface at rest has none, a vertex
pushed through the far side makes some, and touching or shared-vertex contacts are not
crossings."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from app.solver.triangle_intersection import (
    count_crossings,
    crossing_pairs,
    crossing_pairs_reference,
)


def _as_set(pairs: np.ndarray) -> set[tuple[int, int]]:
    return {(int(a), int(b)) for a, b in pairs}


@pytest.mark.parametrize("seed", range(6))
def test_the_kernel_finds_exactly_the_pairs_its_numpy_twin_finds(seed):
    rng = np.random.default_rng(seed)
    vertices = rng.normal(size=(90, 3))
    tris_a = rng.integers(0, 90, size=(40, 3))
    tris_b = rng.integers(0, 90, size=(35, 3))
    between = crossing_pairs(vertices, tris_a, tris_b)
    assert _as_set(between) == _as_set(crossing_pairs_reference(vertices, tris_a, tris_b))
    inside = crossing_pairs(vertices, tris_a)
    assert _as_set(inside) == _as_set(crossing_pairs_reference(vertices, tris_a))
    assert len(between) > 0 and len(inside) > 0  # random soups do cross: the test can fail


def test_two_triangles_through_each_other_cross_and_touching_ones_do_not():
    v = np.array([[0, 0, 0], [2, 0, 0], [0, 2, 0],  # flat in z = 0
                  [0.5, 0.5, -1], [0.5, 0.5, 1], [1.5, 1.5, 0.2],  # pierces it
                  [0.5, 0.5, 0.0], [0.5, 0.5, 1], [1.0, 0.2, 1]],  # touches it at one point
                 dtype=float)
    flat, through, touching = [0, 1, 2], [3, 4, 5], [6, 7, 8]
    assert count_crossings(v, [flat], [through]) == 1
    assert count_crossings(v, [flat], [touching]) == 0


def test_neighbours_sharing_a_vertex_are_not_a_fold():
    sphere = trimesh.creation.icosphere(subdivisions=3)
    assert count_crossings(sphere.vertices, sphere.faces) == 0


def test_a_vertex_pushed_through_the_far_side_folds_the_surface():
    sphere = trimesh.creation.icosphere(subdivisions=3)
    v = np.array(sphere.vertices)
    top = int(np.argmax(v[:, 2]))
    v[top] = [0.071, 0.043, -1.3]  # the north pole pushed out through the south (off the
    # axis: on it, south-cap vertices lie exactly in the spikes' planes, a tie either way)
    pairs = crossing_pairs(v, sphere.faces)
    assert len(pairs) > 0
    assert _as_set(pairs) == _as_set(crossing_pairs_reference(v, sphere.faces))
    # every crossing involves a triangle at the moved vertex
    at_top = np.any(sphere.faces == top, axis=1)
    assert all(at_top[a] or at_top[b] for a, b in pairs)


def test_the_limit_keeps_the_first_pairs_and_still_counts_them_all():
    sphere = trimesh.creation.icosphere(subdivisions=2)
    v = np.array(sphere.vertices)
    v[:, 2] *= -1.0 * (v[:, 2] > 0) + 1.0 * (v[:, 2] <= 0)  # fold the top half inside out
    every = crossing_pairs(v, sphere.faces)
    first = crossing_pairs(v, sphere.faces, limit=3)
    assert len(every) > 3 and len(first) == 3
    assert _as_set(first) <= _as_set(every)
