"""Binding: Show Cut / Cut, the beyond-the-bone warning, smooth weights without staircase
(fig. 6.7) and the eq. 6.1 finger weighting."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.model.io.puppet_xml import load_puppet
from app.model.rig import Bone, Superquadric
from app.solver.binding import (
    bound_sets,
    cut,
    finger_rotation,
    finger_weights,
    hard_vertex_weights,
    region_beyond_bone,
    show_cut,
    smooth_vertex_weights,
)
from app.solver.pipeline import build_pipeline, run_frame

FROG = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"


def _rot(pivot, axis, angle):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    r = np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx
    t = np.eye(4)
    t[:3, :3] = r
    t[:3, 3] = pivot - r @ pivot
    return t


def test_show_cut_previews_what_cut_binds():
    puppet = load_puppet(FROG)
    pts = puppet.inner_layer.points
    bone = puppet.rig.bones[4]
    preview = show_cut(pts, bone)
    assert len(preview.inside) > 0 and np.all(preview.r[preview.inside] < 1)
    cut(puppet.rig, pts)
    assert bone.cutmark
    assert set(bone.bound_points.tolist()) <= set(preview.inside.tolist())
    # the file's bindings were made by the same rule
    assert all(len(b.bound_points) > 0 for b in puppet.rig.bones.values())


def test_region_reaching_past_the_bone_warns():
    bone = Bone(id=7, tail=np.zeros(3), end=np.array([0.0, 0.0, 1.0]),
                influence=Superquadric(radii=np.array([0.2, 0.2, 0.5])))
    points = np.array([[0.0, 0.0, 0.5], [0.0, 0.0, 1.4], [0.0, 0.0, -0.4]])
    assert region_beyond_bone(bone, points) is None
    bone.influence.radii = np.array([0.2, 0.2, 1.0])
    warning = region_beyond_bone(bone, points)
    assert warning is not None and warning.overshoot > 0.9
    assert set(warning.points.tolist()) == {1, 2}
    assert "bone 7" in warning.message


def _face_jump(verts, rest, faces, owner):
    """Largest change of the angle between neighbouring faces across element borders,
    over edges between reasonably shaped triangles (the CSG mesh has slivers)."""
    def normals(x):
        n = np.cross(x[faces[:, 1]] - x[faces[:, 0]], x[faces[:, 2]] - x[faces[:, 0]])
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    a, b, c = rest[faces[:, 0]], rest[faces[:, 1]], rest[faces[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    quality = 4 * np.sqrt(3) * area / (((b - a) ** 2).sum(1) + ((c - b) ** 2).sum(1)
                                      + ((a - c) ** 2).sum(1))
    e = np.vstack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    f = np.tile(np.arange(len(faces)), 3)
    e.sort(axis=1)
    key = e[:, 0] * len(rest) + e[:, 1]
    order = np.argsort(key, kind="stable")
    same = key[order][1:] == key[order][:-1]
    f1, f2, edges = f[order][:-1][same], f[order][1:][same], e[order][:-1][same]
    n0, n1 = normals(rest), normals(verts)
    a0 = np.arccos(np.clip((n0[f1] * n0[f2]).sum(1), -1, 1))
    a1 = np.arccos(np.clip((n1[f1] * n1[f2]).sum(1), -1, 1))
    border = (owner[edges[:, 0]] != owner[edges[:, 1]]) & (quality[f1] > 0.2) & (quality[f2] > 0.2)
    return np.degrees(np.abs(a1 - a0)[border]).max()


def _curl_lower_lip(puppet, weights=None):
    pipe = build_pipeline(puppet, weights=weights, collision=False)
    ids = np.array([3, 5])  # the lower lip's corners about their link pivots, 30° down
    ts = np.stack([_rot(puppet.rig.links[3].pivot, (0, 0, 1), np.radians(-30)),
                   _rot(puppet.rig.links[4].pivot, (0, 0, 1), np.radians(30))])
    for _ in range(40):
        verts = run_frame(pipe, ids, ts)
    return verts, pipe


def test_rotating_the_frog_jaw_30_degrees_gives_no_staircase():
    puppet = load_puppet(FROG)
    verts, pipe = _curl_lower_lip(puppet)
    owner = pipe.weights.dominant()
    assert _face_jump(verts, pipe.rest_vertices, pipe.faces, owner) <= 15.0
    # the thesis's rigid binding does make the staircase the smooth weights remove
    hard = hard_vertex_weights(bound_sets(puppet.rig), puppet.inner_layer.vertex_to_inner)
    verts_h, pipe_h = _curl_lower_lip(puppet, hard)
    assert _face_jump(verts_h, pipe_h.rest_vertices, pipe_h.faces, owner) > 30.0


def test_weights_are_normalised_and_rigid_sections_stay_rigid():
    puppet = load_puppet(FROG)
    hull, layer = puppet.hull, puppet.inner_layer
    w = smooth_vertex_weights(bound_sets(puppet.rig), hull.vertices, hull.faces,
                              layer.vertex_to_inner, rigid=[4])
    assert np.allclose(w.weights.sum(axis=1), 1.0)
    dense = w.dense()
    col = list(w.element_ids).index(4)
    members = np.isin(layer.vertex_to_inner, puppet.rig.bones[4].bound_points)
    assert np.all(dense[members, col] == 1.0)
    assert np.all(dense[~members, col] == 0.0)
    blended = smooth_vertex_weights(bound_sets(puppet.rig), hull.vertices, hull.faces,
                                    layer.vertex_to_inner)
    assert ((blended.dense()[:, col] > 0) & (blended.dense()[:, col] < 1)).any()


def test_eq_6_1_finger_rotation_falls_off_with_distance_and_scales():
    pts = np.column_stack([np.linspace(0, 1, 11), np.zeros(11), np.zeros(11)])
    w = finger_weights(pts, np.zeros(3), sigma=0.5)
    assert w[0] == 1.0 and np.all(np.diff(w) < 0)
    assert np.isclose(w[2], np.exp(-0.2 / 0.5))
    assert np.allclose(finger_weights(3 * pts, np.zeros(3), 1.5), w)  # scale independent
    members = np.ones(11, bool)
    members[-1] = False
    moved = finger_rotation(pts, members, np.zeros(3), pivot=np.array([0, -1.0, 0]),
                            axis=np.array([0, 0, 1.0]), angle=0.4, sigma=0.5)
    assert np.allclose(moved[-1], pts[-1])  # not in the connection
    turned = np.linalg.norm(moved - pts, axis=1)
    assert turned[0] > turned[5] > 0
