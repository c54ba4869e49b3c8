"""FFD inside a pipeline run (fig. 9.3): bending the lamp's elbow with a joint lattice
stretches the outside of the bend and compresses the inside, which plain blending does not."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.model.io.puppet_xml import load_puppet
from app.model.skin_parameters import SkinParameters
from app.solver.ffd import JointLattice
from app.solver.pipeline import FFDJoint, build_pipeline, run_frame
from app.solver.skin import hull_edges

LAMP = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "lamp.xml"
ELBOW = np.array([-0.05, 0.72, 0.0])
ANGLE = np.radians(50)


def _lattice():
    lower = np.array([0.2, 0.62, 0.0]) / np.linalg.norm([0.2, 0.62, 0.0])
    upper = np.array([0.47, 0.36, 0.0]) / np.linalg.norm([0.47, 0.36, 0.0])
    along = (lower + upper) / np.linalg.norm(lower + upper)
    across = np.cross([0.0, 0.0, 1.0], along)
    frame = np.column_stack([across, [0.0, 0.0, 1.0], along])
    return JointLattice(center=ELBOW, frame=frame, half_extents=np.array([0.14, 0.14, 0.22]))


def _bent(with_ffd: bool):
    joints = [FFDJoint(_lattice(), parent=1, child=2, pivot=ELBOW)] if with_ffd else []
    pipe = build_pipeline(load_puppet(LAMP), SkinParameters(use_constraints=False),
                          collision=False, ffd_joints=joints)
    c, s = np.cos(ANGLE), np.sin(ANGLE)
    t = np.eye(4)
    t[:2, :2] = [[c, -s], [s, c]]  # the upper arm and head turn about z at the elbow
    t[:3, 3] = ELBOW - t[:3, :3] @ ELBOW
    for _ in range(40):
        verts = run_frame(pipe, np.array([2, 3]), np.repeat(t[None], 2, 0))
    return pipe, verts


def _side_lengths(pipe, verts):
    """Total hull edge length near the elbow on the bend's outside and inside, over rest."""
    lat = _lattice()
    rest = pipe.rest_vertices
    edges = hull_edges(pipe.faces)
    mid = 0.5 * (rest[edges[:, 0]] + rest[edges[:, 1]])
    near = lat.contains(mid)
    # turning +z by a positive angle folds the +across side (it is the inside of the bend)
    side = (mid - ELBOW) @ lat.frame[:, 0]
    out = []
    for mask in (near & (side < -0.03), near & (side > 0.03)):
        e = edges[mask]
        now = np.linalg.norm(verts[e[:, 0]] - verts[e[:, 1]], axis=1).sum()
        out.append(now / np.linalg.norm(rest[e[:, 0]] - rest[e[:, 1]], axis=1).sum())
    return out


def test_ffd_at_the_elbow_stretches_the_outside_and_compresses_the_inside():
    plain_out, plain_in = _side_lengths(*_bent(False))
    ffd_out, ffd_in = _side_lengths(*_bent(True))
    assert ffd_out > plain_out + 0.02
    assert ffd_in < plain_in - 0.005
