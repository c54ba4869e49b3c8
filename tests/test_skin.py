"""Skin solvers: XPBD stays bounded where explicit solvers would not, the thesis's explicit
solvers are stable at their defaults on every sample puppet, a hanging chain sags as theory
says independent of the sub-step count, and stepping is deterministic."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.model.io.puppet_xml import load_puppet
from app.model.skin_parameters import SkinLayer, SkinParameters, SkinSolver
from app.solver.pipeline import build_pipeline, run_frame
from app.solver.skin import SpringLayer, SpringSystem, step_frame

FROG = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"


def _rot_x(pivot, angle):
    c, s = np.cos(angle), np.sin(angle)
    t = np.eye(4)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    t[:3, 3] = pivot - t[:3, :3] @ pivot
    return t


def _stretch(pipe):
    """Largest length / rest over the springs, leaving out the CSG meshes' sliver edges
    (rest shorter than a tenth of the median), whose ratio means nothing visible."""
    system = pipe.skin.system
    rest = system.rest
    ok = rest > 0.1 * np.median(rest[rest > 0])
    return (system.lengths()[ok] / rest[ok]).max()


def test_xpbd_stays_bounded_at_ten_times_stiffness_and_four_times_timestep():
    params = SkinParameters(compliance=1e-7, simulation_rate_hz=30.0, use_constraints=False)
    pipe = build_pipeline(load_puppet(FROG), params, collision=False)
    ids = np.array([3, 4, 5])
    for f in range(20):
        t = _rot_x(np.array([0.0, 0.95, -0.14]), 0.5 * np.sin(0.5 * f))
        verts = run_frame(pipe, ids, np.repeat(t[None], 3, 0))
    assert np.isfinite(verts).all()
    assert _stretch(pipe) < 3.0  # the rig itself stretches the blend band ~1.8x here


@pytest.mark.parametrize("solver", [SkinSolver.EULER, SkinSolver.VERLET])
def test_explicit_solvers_are_stable_at_thesis_defaults_on_every_puppet(solver, sample_puppets):
    for path in sample_puppets:
        puppet = load_puppet(path)
        pipe = build_pipeline(puppet, SkinParameters(solver=solver), collision=False)
        ids = pipe.weights.element_ids
        size = float(np.linalg.norm(np.ptp(pipe.rest_vertices, axis=0)))
        centre = pipe.rest_vertices.mean(axis=0)
        for f in range(12):
            t = _rot_x(centre, 0.3 * np.sin(0.7 * f))
            verts = run_frame(pipe, ids, np.repeat(t[None], len(ids), 0))
        assert np.isfinite(verts).all(), path.name
        assert np.abs(verts - pipe.rest_vertices).max() < 0.5 * size, path.name
        assert _stretch(pipe) < 3.0, path.name


def _chain(count=10, mass=0.1, compliance=1e-3, spacing=0.1):
    pos = np.column_stack([np.zeros(count + 1), -spacing * np.arange(count + 1),
                           np.zeros(count + 1)])
    inv = np.full(count + 1, 1.0 / mass)
    inv[0] = 0.0
    springs = np.column_stack([np.arange(count), np.arange(1, count + 1)])
    return SpringSystem.build(pos, inv, springs, compliance, anchors=np.array([0]))


@pytest.mark.parametrize("substeps", [16, 64])
def test_hanging_chain_settles_at_analytic_sag(substeps):
    count, mass, compliance = 10, 0.1, 1e-3
    system = _chain(count, mass, compliance)
    params = SkinParameters(apply_gravity=True, substeps=substeps, spring_velocity_damping=0.6,
                            use_constraints=False)
    for _ in range(240):
        step_frame(system, None, params)
    sag = -system.pos[1, -1] - 0.1 * count
    # spring k (from the top) carries the count - k masses below it: stretch = alpha m g (n - k)
    analytic = compliance * mass * 9.81 * count * (count + 1) / 2
    assert abs(sag - analytic) / analytic < 0.02


def test_hanging_chain_sag_independent_of_substeps():
    sags = []
    for substeps in (16, 64):
        system = _chain()
        params = SkinParameters(apply_gravity=True, substeps=substeps,
                                spring_velocity_damping=0.6, use_constraints=False)
        for _ in range(240):
            step_frame(system, None, params)
        sags.append(-system.pos[1, -1] - 1.0)
    assert abs(sags[0] - sags[1]) / sags[1] < 0.02


def test_same_inputs_give_identical_vertices():
    runs = []
    for _ in range(2):
        pipe = build_pipeline(load_puppet(FROG))
        t = _rot_x(np.array([0.0, 0.95, -0.14]), 0.3)
        for _ in range(5):
            verts = run_frame(pipe, np.array([3, 4, 5]), np.repeat(t[None], 3, 0))
        runs.append(verts)
    assert np.array_equal(runs[0], runs[1])


@pytest.mark.parametrize("precision,tolerance", [(np.float32, 1e-8), (np.float64, 1e-9)])
def test_rest_pose_is_an_equilibrium(precision, tolerance):
    pipe = build_pipeline(load_puppet(FROG))
    pipe.skin.system.set_precision(precision)
    for _ in range(10):
        verts = run_frame(pipe, np.zeros(0, np.int64), np.zeros((0, 4, 4)))
    # float32 sub-steps: the rest lengths and the rest edges round apart by an ulp of an
    # edge, which moves the hull by ~3e-9 (of a frog 2 units tall)
    assert np.abs(verts - pipe.rest_vertices).max() < tolerance


def test_the_skin_lags_behind_a_moving_rig():
    params = SkinParameters(compliance=1e-4, use_constraints=False)
    pipe = build_pipeline(load_puppet(FROG), params, collision=False)
    t = _rot_x(np.array([0.0, 0.95, -0.14]), 0.3)
    first = run_frame(pipe, np.array([3, 4, 5]), np.repeat(t[None], 3, 0))
    for _ in range(60):
        settled = run_frame(pipe, np.array([3, 4, 5]), np.repeat(t[None], 3, 0))
    goal = pipe.skin.system.anchor_target.T
    assert np.abs(first - goal).max() > 2 * np.abs(settled - goal).max()


def _jaw_snap(layers, frames=480):
    """Snap the frog's jaw open by 0.3 rad and hold it: the lower jaw's largest swing past
    where it comes to rest, and the frame-to-frame motion early and late."""
    params = SkinParameters(compliance=1e-4, use_constraints=False)
    pipe = build_pipeline(load_puppet(FROG), params, collision=False, layers=layers)
    jaw = np.isin(pipe.weights.dominant(), [3, 4, 5])
    t = np.repeat(_rot_x(np.array([0.0, 0.95, -0.14]), 0.3)[None], 3, 0)
    hist = np.array([run_frame(pipe, np.array([3, 4, 5]), t) for _ in range(frames)])
    final = hist[-1, jaw]
    move = final - pipe.rest_vertices[jaw]
    length = np.linalg.norm(move, axis=1)
    ok = length > 0.02
    past = np.einsum("fvc,vc->fv", hist[1:, jaw] - final, move / np.maximum(length, 1e-12)[:, None])
    step = np.abs(np.diff(hist, axis=0)).max(axis=(1, 2))
    return past[:, ok].max(), step[20:30].max(), step[-10:].max(), hist


def test_a_fat_layer_wobbles_on_after_the_jaw_stops_and_it_settles():
    _, _, _, bare = _jaw_snap(())
    _, early, late, hist = _jaw_snap((SpringLayer(),))
    assert np.isfinite(hist).all()

    def wobble(h: np.ndarray) -> float:  # how far the hull still moves 0.5 to 1.7 s after
        return np.abs(np.diff(h, axis=0)).max(axis=(1, 2))[60:200].sum()

    # the fat's inertia keeps the hull swinging after the jaw has stopped (3.7x the bare
    # skin's motion on the frog with its smooth weights, at the dock's softest compliance)
    assert wobble(hist) > 2.0 * wobble(bare)
    assert late < 0.1 * early  # and the wobble dies away


def test_spring_layers_add_particles_after_the_base_and_refuse_bad_values():
    puppet = load_puppet(FROG)
    plain = build_pipeline(puppet, collision=False)
    layered = build_pipeline(puppet, collision=False, layers=(SpringLayer(), SpringLayer()))
    n = plain.vertex_count
    assert layered.skin.system.pos.shape[1] == plain.skin.system.pos.shape[1] + 2 * n
    assert np.array_equal(layered.skin.hull, plain.skin.hull)
    verts = run_frame(layered, np.zeros(0, np.int64), np.zeros((0, 4, 4)))
    assert np.abs(verts - layered.rest_vertices).max() < 1e-8  # the rest pose still rests
    with pytest.raises(ValueError, match="layer mass"):
        build_pipeline(puppet, collision=False, layers=(SpringLayer(mass=0.0),))


def test_a_pipeline_takes_the_fat_layer_the_puppet_file_describes():
    puppet = load_puppet(FROG)
    plain = build_pipeline(puppet, collision=False)
    puppet.skin.extra_layers = (SkinLayer("fat", depth=-0.7, softness=1.5, mass=2.5,
                                          damping=0.2),)
    fat = build_pipeline(puppet, collision=False)  # performing and the studio build it so
    n = plain.vertex_count
    assert fat.skin.system.pos.shape[1] == plain.skin.system.pos.shape[1] + n
    # the same shell as the solver's own layer with those values, field by field
    same = build_pipeline(puppet, collision=False, layers=(SpringLayer(
        depth=-0.7, softness=1.5, mass=2.5, damping=0.2),))
    for name in ("pos", "inv_mass", "compliance", "damping", "rest"):
        assert np.array_equal(getattr(fat.skin.system, name), getattr(same.skin.system, name))
    # an explicit empty list still means no extra layers
    assert build_pipeline(puppet, collision=False, layers=()).skin.system.pos.shape == \
        plain.skin.system.pos.shape
