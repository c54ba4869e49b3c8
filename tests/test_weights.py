"""Skinning weights against folds (issue 13): heat diffusion of weight fields (against its
numpy twin), rigid separate shells, and what the diffusion does to a real blend border."""

from __future__ import annotations

import numpy as np
import trimesh

from app.solver.binding import smooth_vertex_weights
from app.solver.weights import (
    bind_parts_wholly,
    heat_diffuse,
    heat_diffuse_reference,
    rigid_parts,
)


def _strip(n: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """A flat strip two vertices high and ``n`` long, 0.1 apart."""
    verts = np.array([[0.1 * i, 0.1 * j, 0.0] for j in (0, 1) for i in range(n)])
    faces = []
    for i in range(n - 1):
        a, b, c, d = i, i + 1, n + i + 1, n + i
        faces += [[a, b, c], [a, c, d]]
    return verts, np.array(faces)


def test_heat_diffusion_matches_its_numpy_twin_and_keeps_bounds_and_sums():
    verts, faces = _strip()
    n = len(verts)  # two rows of n // 2
    step = (verts[:, 0] > 0.55).astype(float)  # a hard border half way along
    w0 = np.column_stack([1.0 - step, step])
    held = (verts[:, 0] < 0.25) | (verts[:, 0] > 0.85)
    fast = heat_diffuse(w0, verts, faces, 0.3, fixed=held)
    slow = heat_diffuse_reference(w0, verts, faces, 0.3, fixed=held)
    assert np.abs(fast - slow).max() < 1e-6
    assert np.allclose(fast.sum(axis=1), 1.0)
    assert fast.min() >= -1e-12 and fast.max() <= 1.0 + 1e-12
    assert np.array_equal(fast[held], w0[held])  # held rows keep their weights
    # the border is no longer a jump from one vertex to the next
    jump = lambda w: np.abs(np.diff(w[: n // 2, 1])).max()  # noqa: E731  (bottom row)
    assert jump(w0) == 1.0 and jump(fast) < 0.35
    free = heat_diffuse(w0[:, 1], verts, faces, 0.15)
    assert free.shape == (n,) and np.allclose(free, heat_diffuse_reference(
        w0[:, 1], verts, faces, 0.15), atol=1e-6)
    assert np.array_equal(heat_diffuse(w0, verts, faces, 0.0), w0)


def test_a_separate_shell_is_found_and_follows_one_element_wholly():
    body = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    eye = trimesh.creation.icosphere(subdivisions=1, radius=0.2)
    eye.apply_translation((0.9, 0.3, 0.0))
    mesh = trimesh.util.concatenate([body, eye])
    parts = rigid_parts(mesh.faces, len(mesh.vertices))
    assert len(parts) == 1 and np.array_equal(parts[0], np.arange(len(body.vertices),
                                                                       len(mesh.vertices)))
    # an eye straddling two elements' border: a blend would bend it, whole it stays rigid
    x = mesh.vertices[:, 1]
    raw = np.column_stack([np.clip(0.5 - x, 0, 1), np.clip(0.5 + x, 0, 1), np.zeros(len(x))])
    whole = bind_parts_wholly(raw, parts)
    eye_rows = whole[parts[0]]
    assert np.all(eye_rows[:, 1] == 1.0) and np.all(eye_rows[:, [0, 2]] == 0.0)
    assert np.array_equal(whole[: len(body.vertices)], raw[: len(body.vertices)])


def test_smooth_weights_bind_a_separate_eye_to_one_bone():
    body = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    eye = trimesh.creation.icosphere(subdivisions=1, radius=0.25)
    eye.apply_translation((0.0, 0.8, 0.5))
    mesh = trimesh.util.concatenate([body, eye])
    v = mesh.vertices
    # the inner points: one per vertex; bone 1 holds the left, bone 2 the right
    bound = {1: np.flatnonzero(v[:, 0] < 0.0), 2: np.flatnonzero(v[:, 0] >= 0.0)}
    weights = smooth_vertex_weights(bound, v, mesh.faces, np.arange(len(v)), falloff=0.5)
    dense = weights.dense()
    eye_rows = dense[len(body.vertices):]
    assert np.allclose(eye_rows.max(axis=1), 1.0)
    assert len({int(np.argmax(row)) for row in eye_rows}) == 1
    loose = smooth_vertex_weights(bound, v, mesh.faces, np.arange(len(v)), falloff=0.5,
                                  whole_parts=False).dense()[len(body.vertices):]
    assert (loose.max(axis=1) < 0.9).any()  # without: the eye blends across the border


def _sheet(n: int = 21) -> tuple[np.ndarray, np.ndarray]:
    """A flat n × n sheet, 0.05 apart (1 unit across)."""
    verts = np.array([[0.05 * i, 0.05 * j, 0.0] for j in range(n) for i in range(n)])
    faces = []
    for j in range(n - 1):
        for i in range(n - 1):
            a, b, c, d = j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i
            faces += [[a, b, c], [a, c, d]]
    return verts, np.array(faces)


def test_the_unbound_slit_between_two_jaws_moves_with_them_and_a_body_stays_at_rest():
    """A mouth drawn with two boxes that leave a gap: the jaws (rows above and below the
    middle, all but the right fifth) and the unbound slit between them; the right fifth is a
    body no box reached. The slit is no rest pose (held back, it stretched the opening lips into
    folds), the body is."""
    verts, faces = _sheet()
    x, y = verts[:, 0], verts[:, 1]
    upper, lower = np.flatnonzero((y > 0.52) & (x < 0.8)), np.flatnonzero((y < 0.48) & (x < 0.8))
    slit = (np.abs(y - 0.5) < 0.01) & (x < 0.45)
    body = x > 0.99  # beyond the falloff from the jaws
    idx = np.arange(len(verts))

    def rest_weight(apart) -> np.ndarray:
        w = smooth_vertex_weights({1: upper, 2: lower}, verts, faces, idx, falloff=0.2,
                                  apart=apart).dense()
        return w[:, -1]

    jaws = [([1], [2])]
    assert rest_weight(jaws)[slit].max() < 0.05
    assert rest_weight(())[slit].min() > 0.2  # without jaws kept apart it is rest as before
    assert np.allclose(rest_weight(jaws)[body], 1.0)
