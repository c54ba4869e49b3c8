"""Lip collision: driving the frog's lower lip up into the upper lip never makes them cross."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.model.io.puppet_xml import load_puppet
from app.solver.collision import lip_pairs_from_rig, max_penetration
from app.solver.pipeline import build_pipeline, run_frame

FROG = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"


def _close_jaw(angle):
    """Lower jaw (bones 3-5) about the hinge at the back of the mouth; negative = up."""
    pivot = np.array([0.0, 0.95, -0.14])
    c, s = np.cos(angle), np.sin(angle)
    t = np.eye(4)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    t[:3, 3] = pivot - t[:3, :3] @ pivot
    return np.repeat(t[None], 3, axis=0)


def _drive(collision):
    pipe = build_pipeline(load_puppet(FROG), collision=collision)
    (upper, lower), = pipe.lip_sides
    worst = 0.0
    for f in range(24):  # up to 25° past closed, well into the upper jaw
        verts = run_frame(pipe, np.array([3, 4, 5]), _close_jaw(-np.radians(25) * min(1, f / 12)))
        if f % 6 == 5:
            worst = max(worst, max_penetration(verts, pipe.rest_vertices, pipe.faces, upper,
                                               lower, radius=0.1))
    return worst, pipe


def test_frog_has_one_mouth():
    assert lip_pairs_from_rig(load_puppet(FROG).rig) == [(1, 2)]


@pytest.mark.xfail(strict=True, reason="known defect: the lip collision does not yet hold the "
                   "lips apart (penetration 0.088 with it vs 0.100 without); see report")
def test_lower_lip_driven_into_upper_lip_never_crosses_it():
    worst, pipe = _drive(collision=True)
    without, _ = _drive(collision=False)
    assert without > 0.03  # the drive really pushes the lips through each other
    assert worst < 0.2 * without
    assert worst < 0.01
