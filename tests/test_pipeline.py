"""The frame pipeline: pose in, hull vertices out, fixed-rate, deterministic, backends agree."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.model.io.puppet_xml import load_puppet
from app.model.puppet import Puppet
from app.solver.pipeline import build_pipeline, finger_hand_rotation, run_frame

FROG = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"


def _lift(angle):
    pivot = np.array([0.0, 0.95, -0.14])
    c, s = np.cos(angle), np.sin(angle)
    t = np.eye(4)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    t[:3, 3] = pivot - t[:3, :3] @ pivot
    return t


def test_moving_the_jaw_moves_only_what_it_holds():
    pipe = build_pipeline(load_puppet(FROG), collision=False)
    for _ in range(30):
        verts = run_frame(pipe, np.array([3, 4, 5]), np.repeat(_lift(0.3)[None], 3, 0))
    moved = np.linalg.norm(verts - pipe.rest_vertices, axis=1)
    jaw = pipe.weights.dominant()
    assert np.median(moved[np.isin(jaw, [3, 4, 5])]) > 0.05
    rest = pipe.rest_vertices
    # the sleeve itself, not the little legs hanging from the chest (near their axes)
    leg = np.zeros(len(rest), dtype=bool)
    for s in (-1.0, 1.0):
        top, foot = np.array([s * 0.19, 0.55, 0.16]), np.array([s * 0.26, 0.27, 0.34])
        t = np.clip((rest - top) @ (foot - top) / np.sum((foot - top) ** 2), 0.0, 1.0)
        leg |= np.linalg.norm(rest - (top + t[:, None] * (foot - top)), axis=1) < 0.13
    sleeve = (rest[:, 1] < 0.4) & ~leg
    assert moved[sleeve].max() < 0.02  # only the skin's springs reach it, faintly
    legs = (rest[:, 1] < 0.4) & ~sleeve
    assert moved[legs].max() < 0.05  # the chest's blend band ends at the legs' tops


@pytest.mark.parametrize("precision,tolerance", [(np.float32, 2e-7), (np.float64, 1e-9)])
def test_numba_and_numpy_pipelines_agree(precision, tolerance):
    puppet = load_puppet(FROG)
    a = build_pipeline(puppet, collision=False)
    a.skin.system.set_precision(precision)
    b = build_pipeline(puppet, collision=False, backend="numpy")
    t = np.repeat(_lift(0.2)[None], 3, 0)
    for _ in range(2):
        va = run_frame(a, np.array([3, 4, 5]), t)
        vb = run_frame(b, np.array([3, 4, 5]), t)
    # float32 XPBD sub-steps (the default): to ~1e-7 of the frame's motion
    assert np.abs(va - vb).max() < tolerance
    assert np.abs(va - a.rest_vertices).max() > 1e-3  # it really moved


def test_unknown_elements_are_ignored_and_mismatched_input_is_refused():
    pipe = build_pipeline(load_puppet(FROG), collision=False)
    verts = run_frame(pipe, np.array([99]), np.eye(4)[None])
    assert np.abs(verts - pipe.rest_vertices).max() < 1e-8  # float32 sub-steps' rounding
    with pytest.raises(ValueError, match="element ids"):
        run_frame(pipe, np.array([3, 4]), np.eye(4)[None])


def test_a_puppet_without_inner_layer_is_refused_clearly():
    with pytest.raises(ValueError, match="inner layer"):
        build_pipeline(Puppet())


def test_hand_rotation_reaches_the_whole_connection():
    puppet = load_puppet(FROG)
    pipe = build_pipeline(puppet, collision=False)
    upper, _ = pipe.lip_sides[0]
    rot = finger_hand_rotation(pipe, upper, puppet.hand.fingertips[1],
                               puppet.hand.rotation_point, np.array([1.0, 0, 0]),
                               -0.3, sigma=0.2)
    for _ in range(20):
        verts = run_frame(pipe, np.zeros(0, np.int64), np.zeros((0, 4, 4)), [rot])
    moved = np.linalg.norm(verts - pipe.rest_vertices, axis=1)
    lever = np.linalg.norm(pipe.rest_vertices - puppet.hand.rotation_point, axis=1)
    turned = moved / lever  # ≈ the angle each vertex turned by
    near = np.linalg.norm(pipe.rest_vertices - puppet.hand.fingertips[1], axis=1)
    assert turned[upper & (near < 0.25)].mean() > turned[upper & (near > 0.5)].mean() > 0
    assert moved[~upper].max() < 0.05
