"""Rigid pieces (issue 13, "no folds"): a separate small shell of the hull (an eye, a button)
moves rigidly with its part while the skin around it deforms; with the option off it is skin
again (it bends where the lips push it); the option is saved in the puppet file and one
undo step in the Skin Simulation dock; a big hull simulated on a proxy keeps it too."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import trimesh
from conftest import PUPPETS
from test_mouth_assistant import FROG_CORNERS, rig_with_assistant

from app.control.performance import ClockedSimulatedGlove, Performance, perform
from app.model.io.documents import puppet_from_mesh
from app.model.io.puppet_xml import load_puppet, save_puppet
from app.model.puppet import Puppet
from app.model.skin_parameters import SkinParameters, SkinSolver
from app.solver import pipeline_cache
from app.solver import proxy as P
from app.solver.pipeline import build_pipeline, run_frame
from app.solver.skin import piece_transforms, rigid_pieces
from app.solver.weights import rigid_parts

EYE_RADIUS = 0.07


def frog_with_eyes(folder: Path) -> Puppet:
    """The bundled frog's mesh with two eyeballs (their own shells) set into the front of
    its lower lip, rigged by the mouth assistant: the lips' collision and the jaw's blend
    reach them."""
    frog = trimesh.load(PUPPETS / "frog.obj", process=False)
    parts = [frog]
    for side in (1.0, -1.0):
        near = np.flatnonzero(np.abs(frog.vertices[:, 0] - side * 0.3) < 0.05)
        eye = trimesh.creation.icosphere(subdivisions=2, radius=EYE_RADIUS)
        eye.apply_translation(frog.vertices[near[np.argmax(frog.vertices[near, 2])]])
        parts.append(eye)
    path = folder / "frog_eyes.obj"
    trimesh.util.concatenate(parts).export(path)
    puppet = puppet_from_mesh(path)
    rig_with_assistant(puppet, FROG_CORNERS)
    return puppet


@pytest.fixture(scope="module")
def eyed_frog(tmp_path_factory) -> Puppet:
    return frog_with_eyes(tmp_path_factory.mktemp("eyes"))


def worst_shape_change(puppet: Puppet, frames: list[np.ndarray]) -> float:
    """The largest change of any distance between two vertices of one piece, any frame."""
    rest = np.asarray(puppet.hull.vertices)
    worst = 0.0
    for piece in rigid_pieces(puppet.hull.faces, len(rest)):
        d0 = np.linalg.norm(rest[piece][:, None] - rest[piece][None], axis=2)
        for frame in frames:
            d = np.linalg.norm(frame[piece][:, None] - frame[piece][None], axis=2)
            worst = max(worst, float(np.abs(d - d0).max()))
    return worst


def talk(puppet: Puppet, rigid: bool, seconds: float = 1.5):
    puppet.skin = dataclasses.replace(puppet.skin, rigid_pieces=rigid)
    return perform(puppet, ClockedSimulatedGlove("talk"), seconds,
                   performance=Performance(puppet), keep_vertices=True)


def test_the_eyes_are_found_as_two_small_pieces_beside_the_body(eyed_frog):
    n = len(eyed_frog.hull.vertices)
    pieces = rigid_pieces(eyed_frog.hull.faces, n)
    assert [len(p) for p in pieces] == [162, 162]  # two icospheres, the body is not one
    assert rigid_pieces(eyed_frog.hull.faces, n, fraction=0.01) == []  # too big for 1 %


def test_a_shell_touching_the_body_at_one_vertex_is_still_its_own_piece():
    """Suzanne's eyes each share one vertex with her head once seams are merged."""
    body = trimesh.creation.icosphere(subdivisions=2)
    eye = trimesh.creation.icosphere(subdivisions=1, radius=0.2)
    eye.apply_translation(body.vertices[0] - eye.vertices[0])  # eye vertex 0 on body's
    faces = np.vstack([body.faces, np.where(eye.faces == 0, 0, eye.faces + len(body.vertices))])
    n = len(body.vertices) + len(eye.vertices)
    (piece,) = rigid_parts(faces, n)
    assert 0 in piece and len(piece) == len(eye.vertices)


def test_a_rigid_piece_keeps_its_shape_exactly_while_the_jaw_talks(eyed_frog):
    report = talk(eyed_frog, rigid=True)
    assert worst_shape_change(eyed_frog, report.vertices) < 1e-9
    assert report.mouth_open_max_deg >= 25.0  # ... while the skin round it deforms
    rest = np.asarray(eyed_frog.hull.vertices)
    moved = max(float(np.abs(f - rest).max()) for f in report.vertices)
    assert moved > 0.1


def test_off_the_piece_is_skin_again_and_deforms_under_the_lips(eyed_frog):
    report = talk(eyed_frog, rigid=False)
    assert worst_shape_change(eyed_frog, report.vertices) > 0.01 * 2 * EYE_RADIUS


def test_a_piece_moves_by_the_best_fitting_rigid_transform():
    rng = np.random.default_rng(3)
    rest = rng.normal(size=(3, 20))
    angle = 0.7
    rot = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0],
                    [0, 0, 1]])
    moved = rot @ rest + np.array([[1.0], [2.0], [3.0]])
    moved[:, 10:] = rest[:, 10:]  # a second piece that stays where it is
    r, t = piece_transforms(rest, moved, np.array([0, 10]))
    assert np.allclose(r[0], rot) and np.allclose(t[0], [1, 2, 3])
    assert np.allclose(r[1], np.eye(3)) and np.allclose(t[1], 0, atol=1e-12)
    assert np.allclose(np.linalg.det(r), 1.0)


def test_the_option_is_on_by_default_and_saved_in_the_puppet_file(tmp_path):
    assert SkinParameters().rigid_pieces
    puppet = load_puppet(PUPPETS / "frog.xml")
    assert puppet.skin.rigid_pieces
    puppet.skin = dataclasses.replace(puppet.skin, rigid_pieces=False)
    save_puppet(puppet, tmp_path / "frog.xml")
    assert 'RIGIDPIECES="0"' in (tmp_path / "frog.xml").read_text()
    assert not load_puppet(tmp_path / "frog.xml").skin.rigid_pieces


def test_a_proxied_hull_keeps_its_pieces_rigid(eyed_frog, monkeypatch):
    monkeypatch.setattr(P, "PROXY_THRESHOLD", 1000)  # the frog with eyes goes on a proxy
    pipeline_cache.clear()  # (not the direct skin built for this puppet before)
    eyed_frog.skin = dataclasses.replace(eyed_frog.skin, rigid_pieces=True)
    performance = Performance(eyed_frog)
    assert performance.pipe.proxy is not None
    report = perform(eyed_frog, ClockedSimulatedGlove("talk"), 1.0, performance=performance,
                     keep_vertices=True)
    assert worst_shape_change(eyed_frog, report.vertices) < 1e-5
    assert report.mouth_open_max_deg >= 20.0


@pytest.mark.parametrize("solver,backend", [(SkinSolver.XPBD, "numba"),
                                            (SkinSolver.XPBD, "numpy"),
                                            (SkinSolver.EULER, "numba"),
                                            (SkinSolver.VERLET, "numba")])
def test_every_solver_keeps_the_pieces_rigid(eyed_frog, solver, backend):
    params = dataclasses.replace(eyed_frog.skin, solver=solver, rigid_pieces=True)
    pipe = build_pipeline(eyed_frog, params, backend=backend)
    ids = np.array(sorted(eyed_frog.rig.bones))
    frames = []
    for k in range(6):  # the whole rig turns and lifts: the pieces with it
        angle = 0.1 * (k + 1)
        t = np.repeat(np.eye(4)[None], len(ids), axis=0)
        t[:, 1:3, 1:3] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
        t[ids >= ids.min() + 3, :3, 3] = [0.0, 0.05 * k, 0.0]  # the lower jaw apart
        frames.append(run_frame(pipe, ids, t))
    assert np.isfinite(frames[-1]).all()
    assert worst_shape_change(eyed_frog, frames) < 1e-9
    assert float(np.abs(frames[-1] - np.asarray(eyed_frog.hull.vertices)).max()) > 0.1
