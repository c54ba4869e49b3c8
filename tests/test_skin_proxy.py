"""Puppets of any size (issue 13, item 6): a big hull's skin runs on a bounded proxy that
carries the full hull; the frog keeps its direct skin; the carried hull stays close to a
direct simulation of the same hull, keeps its lips apart, is smooth, deterministic and
recovers from a blow-up like a direct skin."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from frog_jaw import FROG, JAW
from frog_jaw import jaw_turned as _jaw

from app.bench.skin import _subdivided
from app.control.metrics import LipIntersections
from app.model.io.puppet_xml import load_puppet
from app.model.skin_parameters import SkinParameters
from app.solver import proxy as P
from app.solver import skin_reference as R
from app.solver.pipeline import (
    build_pipeline,
    finger_hand_rotation,
    remember_good_state,
    run_frame,
)
from app.solver.skin import CollisionSet, SpringLayer, hull_edges

# open wide, then press the jaw up into the upper lip (negative: past the closed mouth)
ANGLES = [0.5 * np.sin(0.3 * f) for f in range(24)]


def _size(pipe) -> float:
    return float(np.linalg.norm(np.ptp(pipe.rest_vertices, axis=0)))


@pytest.fixture(scope="module")
def frog():
    return load_puppet(FROG)


@pytest.fixture(scope="module")
def frog23k(frog):
    """The frog's hull split once (23k vertices): above the threshold, so proxied."""
    return _subdivided(frog, 1)


@pytest.fixture(scope="module")
def _proxied23k(frog23k):
    pipe = build_pipeline(frog23k, SkinParameters(substeps=16))
    return pipe, pipe.skin.system.copy()


@pytest.fixture
def proxied23k(_proxied23k):
    """The proxied 23k frog, its skin back at rest (one bind for the module's tests)."""
    pipe, start = _proxied23k
    _restart(pipe, start)
    return pipe


def _restart(pipe, start) -> None:
    system = pipe.skin.system
    for name, value in vars(start).items():
        getattr(system, name)[...] = value
    remember_good_state(pipe)


def test_the_frog_is_simulated_directly_and_a_big_hull_on_a_bounded_proxy(frog, proxied23k):
    assert build_pipeline(frog, collision=False).proxy is None  # 5.6k vertices: its own look
    proxy = proxied23k.proxy
    assert proxy is not None and proxied23k.vertex_count > P.PROXY_THRESHOLD
    assert 500 < proxy.vertex_count <= P.PROXY_TARGET
    inner = proxy.pipe
    # proxy vertices are hull vertices: the same rest points, weights and lip sides
    assert np.array_equal(inner.rest_vertices, proxied23k.rest_vertices[proxy.vertices])
    assert np.array_equal(inner.weights.weights, proxied23k.weights.weights[proxy.vertices])
    (upper, lower), = inner.lip_sides
    assert upper.sum() > 30 and lower.sum() > 30 and not (upper & lower).any()
    assert not inner.collision.empty and not proxy.lip.empty
    # the skin the app resets and reads is the proxy's
    assert proxied23k.skin is inner.skin
    assert np.allclose(proxy.w.sum(axis=1), 1.0) and (proxy.w >= 0).all()


def test_the_rest_pose_is_exact_and_an_unknown_bone_moves_nothing(proxied23k):
    out = run_frame(proxied23k, np.array([99]), np.eye(4)[None])
    # the proxy's packed float32 sub-step state is all that rounds
    assert np.abs(out - proxied23k.rest_vertices).max() < 1e-7
    assert np.array_equal(proxied23k.hull_vertices(), out)


def _roughness(pipe, out: np.ndarray, transforms: np.ndarray) -> float:
    """How much the displacement from the skinned target jumps across a hull edge (99.9th
    percentile, edges off the lips, whose pressed faces are flattened on purpose)."""
    target = _targets(dataclasses.replace(pipe, proxy=None), JAW, transforms).T
    disp = out - target
    lips = np.zeros(len(out), bool)
    for a, b in pipe.lip_sides:
        lips |= a | b
    e = hull_edges(pipe.faces)
    e = e[~lips[e].any(axis=1)]
    return float(np.percentile(np.linalg.norm(disp[e[:, 0]] - disp[e[:, 1]], axis=1), 99.9))


def test_the_carried_hull_is_as_smooth_as_a_directly_simulated_one(frog23k, proxied23k):
    """No facets or cluster seams: across the hull's edges the carried displacement jumps
    no more than a direct simulation of the same hull does; carried by its nearest proxy
    vertex alone (a vertex-snapped embedding) it is clearly rougher."""
    direct = build_pipeline(frog23k, SkinParameters(substeps=16), proxy=False)
    for a in ANGLES[:6]:
        out = run_frame(proxied23k, JAW, _jaw(a))
        vd = run_frame(direct, JAW, _jaw(a))
    t = _jaw(ANGLES[5])
    smooth, reference = _roughness(proxied23k, out, t), _roughness(direct, vd, t)
    assert smooth < 1.5 * reference, (smooth, reference)
    proxy = proxied23k.proxy
    system = proxy.pipe.skin.system
    disp = system.pos[:, proxy.pipe.skin.hull] - system.anchor_target
    target = _targets(dataclasses.replace(proxied23k, proxy=None), JAW, t).T
    snapped = target + disp[:, proxy.idx[:, 0]].T
    assert _roughness(proxied23k, snapped, t) > 1.4 * smooth


def _targets(pipe, ids, transforms, rotations=()):
    from app.solver.pipeline import inner_targets

    return inner_targets(pipe, ids, transforms, rotations).copy()


def test_the_same_pose_sequence_gives_the_same_vertices_bit_for_bit(frog23k, _proxied23k):
    one, start = _proxied23k
    _restart(one, start)
    first = [run_frame(one, JAW, _jaw(a)) for a in ANGLES[:8]]
    other = build_pipeline(frog23k, SkinParameters(substeps=16))  # a second bind, too
    _restart(one, start)  # and the same pipeline replayed from rest
    for a, va in zip(ANGLES[:8], first, strict=True):
        assert np.array_equal(run_frame(other, JAW, _jaw(a)), va)
        assert np.array_equal(run_frame(one, JAW, _jaw(a)), va)


def test_a_blown_up_proxy_goes_back_to_its_last_good_state(proxied23k):
    pipe = proxied23k
    good = run_frame(pipe, JAW, _jaw(0.2))
    system = pipe.skin.system
    system.pos[:, pipe.proxy.pipe.skin.hull[:10]] = np.nan
    out = run_frame(pipe, JAW, _jaw(0.2))
    assert np.isfinite(out).all() and pipe.recovered and pipe.recoveries >= 1
    assert np.abs(out - good).max() < 0.05 * _size(pipe)
    run_frame(pipe, JAW, _jaw(0.2))
    assert not pipe.recovered


def test_hand_rotations_take_the_full_targets_path_with_the_same_result(frog, _proxied23k):
    """eq. 6.1 rotations (and FFD) need the full hull's targets: that path agrees with the
    fused skinning path when the rotation is nil, and a real rotation opens the mouth."""
    b, start = _proxied23k
    upper, _ = b.lip_sides[0]
    nil = finger_hand_rotation(b, upper, frog.hand.fingertips[1], frog.hand.rotation_point,
                               np.array([1.0, 0, 0]), 0.0, sigma=0.2)
    _restart(b, start)
    fused = [run_frame(b, JAW, _jaw(angle)) for angle in ANGLES[:4]]
    _restart(b, start)
    full = [run_frame(b, JAW, _jaw(angle), [nil]) for angle in ANGLES[:4]]
    assert np.abs(fused[-1] - full[-1]).max() < 1e-6  # the fused pass's float32 weights
    assert np.abs(fused[-1] - b.rest_vertices).max() > 0.01
    turn = dataclasses.replace(nil, angle=-0.3)
    for _ in range(10):
        vb = run_frame(b, np.zeros(0, np.int64), np.zeros((0, 4, 4)), [turn])
    goal = _targets(dataclasses.replace(b, proxy=None), np.zeros(0, np.int64),
                    np.zeros((0, 4, 4)), [turn]).T
    wanted = np.linalg.norm(goal - b.rest_vertices, axis=1)[upper]
    off = np.linalg.norm(vb - goal, axis=1)[upper]
    assert np.median(wanted) > 0.01  # the rotation does reach the upper lip ...
    assert np.median(off) < 0.25 * np.median(wanted)  # ... and the carried hull follows it


def test_ffd_joints_and_spring_layers_work_on_a_proxied_hull(frog23k):
    ffd = build_pipeline(frog23k, SkinParameters(substeps=8, use_ffd=True), collision=False)
    assert ffd.ffd_joints and ffd.proxy is not None
    fat = build_pipeline(frog23k, SkinParameters(substeps=8), collision=False,
                         layers=[SpringLayer(softness=4.0, mass=8.0, damping=0.0)])
    plain = build_pipeline(frog23k, SkinParameters(substeps=8), collision=False, layers=())
    n = plain.proxy.vertex_count
    assert fat.skin.system.pos.shape[1] == plain.skin.system.pos.shape[1] + n
    for a in ANGLES[:6]:
        vf = run_frame(ffd, JAW, _jaw(a))
        vl = run_frame(fat, JAW, _jaw(a))
        vp = run_frame(plain, JAW, _jaw(a))
    assert np.isfinite(vf).all()
    assert np.abs(vf - vp).max() > 1e-4  # the lattice bends the joint its own way
    assert 1e-5 < np.abs(vl - vp).max() < 0.05 * _size(plain)  # the fat lags a little


def test_a_proxy_for_the_frog_looks_like_its_direct_skin(frog):
    """Offered for the frog too (``proxy=True``): close to the frog's own skin."""
    params = SkinParameters(substeps=16)
    direct = build_pipeline(frog, params)
    proxied = build_pipeline(frog, params, proxy=True)
    lips = LipIntersections(direct.rest_vertices, direct.faces, direct.lip_sides)
    worst = 0.0
    for a in ANGLES:
        vd = run_frame(direct, JAW, _jaw(a))
        vp = run_frame(proxied, JAW, _jaw(a))
        worst = max(worst, float(np.linalg.norm(vd - vp, axis=1).max()))
        assert lips.count(vp) <= lips.rest
    assert worst < 0.03 * _size(direct)


@pytest.mark.timeout(900)  # two binds of a 89k hull (~1 min each on a busy machine)
def test_the_frog_split_twice_on_its_proxy_stays_close_to_its_direct_skin_with_lips_apart(
        frog):
    big = _subdivided(frog, 2)  # the benchmark's big hull (pipeline_ms_60k_16)
    params = SkinParameters(substeps=16)
    proxied = build_pipeline(big, params)
    assert proxied.vertex_count > 60_000 and proxied.proxy.vertex_count <= P.PROXY_TARGET
    direct = build_pipeline(big, params, proxy=False)
    lips = LipIntersections(direct.rest_vertices, direct.faces, direct.lip_sides)
    assert lips.rest == 0
    size = _size(direct)
    for f, a in enumerate(ANGLES[::2]):
        vp = run_frame(proxied, JAW, _jaw(a))
        vd = run_frame(direct, JAW, _jaw(a))
        dev = np.linalg.norm(vp - vd, axis=1)
        assert dev.max() < 0.03 * size, (f, a, dev.max() / size)
        assert np.percentile(dev, 99) < 0.015 * size
        assert lips.count(vp) == 0, (f, a)


def test_embedding_kernels_match_their_numpy_twins():
    rng = np.random.default_rng(3)
    n, m, k = 500, 40, 6
    targets = rng.normal(size=(3, n))
    pos = rng.normal(size=(3, 3 * m))
    hull = 3 * np.arange(m) + 1
    anchor = rng.normal(size=(3, m))
    idx = rng.integers(0, m, size=(n, k))
    w = rng.random((n, k))
    w /= w.sum(axis=1, keepdims=True)
    out = np.empty((n, 3))
    P.embed_kernel(targets, pos, hull, anchor, idx, w, np.empty((m, 3)), out)
    ref = R.embed(targets, pos, hull, anchor, idx, w)
    assert np.abs(out - ref).max() < 1e-12
    # the fused skinning: linear blend skinning of rest columns, then the same embedding
    rest = rng.normal(size=(3, n))
    cols = rng.integers(0, 4, size=(n, 3))
    cw = rng.random((n, 3))
    cw[::7, 1] = 0.0
    cw /= cw.sum(axis=1, keepdims=True)
    mats = rng.normal(size=(4, 3, 4))
    fused = np.empty((n, 3))
    P.skin_embed_kernel(rest, cols, cw, mats, pos, hull, anchor, idx, w, np.empty((m, 3)),
                        fused)
    lbs = np.einsum("vk,vkcd,dv->cv", cw, mats[cols],
                    np.vstack([rest, np.ones((1, n))]))
    assert np.abs(fused - R.embed(lbs, pos, hull, anchor, idx, w)).max() < 1e-12
    # ... with the compact types the pipeline streams (uint8 / int16 indices, float32)
    compact = np.empty((n, 3))
    P.skin_embed_kernel(rest, cols.astype(np.uint8), cw.astype(np.float32), mats, pos, hull,
                        anchor, idx.astype(np.int16), w.astype(np.float32), np.empty((m, 3)),
                        compact)
    assert np.abs(compact - fused).max() < 1e-5
    # the lip projection onto a separating surface carried by its anchors
    g, t, nq = 30, 40, 100
    lip = CollisionSet(
        queries=rng.choice(n, nq, replace=False), sign=rng.choice([-1.0, 1.0], nq),
        margins=rng.random(nq) * 0.1, node_idx=rng.integers(0, 50, size=(g, 2)),
        node_w=np.full((g, 2), 0.5), node_off=0.1 * rng.normal(size=(3, g)),
        tris=np.array([rng.choice(g, 3, replace=False) for _ in range(t)]),
        q_tri=rng.integers(0, t, size=nq), q_bary=rng.dirichlet(np.ones(3), size=nq))
    anchors = rng.normal(size=(3, 50))
    a, b = out.copy(), out.copy()
    P.lip_project_kernel(a, anchors, lip.node_idx, lip.node_w, lip.node_off, lip.tris,
                         lip.q_tri, lip.q_bary, lip.queries, lip.sign, lip.margins,
                         np.empty((3, g)), np.empty((3, g)))
    R.lip_project(b, anchors, lip.node_idx, lip.node_w, lip.node_off, lip.tris, lip.q_tri,
                  lip.q_bary, lip.queries, lip.sign, lip.margins)
    assert np.abs(a - b).max() < 1e-12 and np.abs(a - out).max() > 1e-3
    foot, normal = lip.feet(anchors, "numpy")
    d = ((a[lip.queries].T - foot) * normal * lip.sign).sum(axis=0)
    assert (d >= lip.margins - 1e-12).all()


def test_decimation_keeps_lips_and_shells_apart():
    """Two touching sheets (a closed mouth) and a separate shell: no proxy face joins
    them, each keeps proxy vertices, and the count respects the target."""
    g = np.linspace(0.0, 1.0, 41)
    x, y = np.meshgrid(g, g, indexing="ij")
    sheet = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    i, j = np.meshgrid(np.arange(40), np.arange(40), indexing="ij")
    a = (i * 41 + j).ravel()
    quads = np.column_stack([a, a + 41, a + 1, a + 1, a + 41, a + 42])
    faces = quads.reshape(-1, 3)
    n = len(sheet)
    verts = np.vstack([sheet, sheet + [0, 0, 1e-4], sheet + [3.0, 0, 0]])
    faces = np.vstack([faces, faces[:, ::-1] + n, faces + 2 * n])
    label = np.repeat([1, 2, 0], n)
    reps, pfaces, cluster = P.decimate(verts, faces, label, np.zeros(3 * n, bool), 200)
    assert len(reps) <= 200
    part = np.repeat([0, 1, 2], n)[reps]
    assert (np.bincount(part, minlength=3) > 20).all()
    assert (part[pfaces] == part[pfaces[:, :1]]).all()  # no face across sheets or shells
    assert np.array_equal(cluster[reps], np.arange(len(reps)))


@pytest.mark.shared
def test_a_subdivided_suzanne_talks_on_its_proxy_like_on_its_direct_skin(shared_meshes):
    """A mesh the project does not ship, rigged by the mouth-puppet assistant and split
    twice (7.8k vertices), performed through the live session on a proxy and directly:
    the proxy's mouth opens about as wide, and its full-resolution lips pass through each
    other in no more frames than the direct skin's do (the split Suzanne's direct skin is
    not free of lip crossings itself)."""
    from test_mouth_assistant import SUZANNE_CORNERS, rig_with_assistant

    from app.control.performance import ClockedSimulatedGlove, Performance, perform
    from app.model.io.documents import puppet_from_mesh

    puppet = puppet_from_mesh(shared_meshes / "suzanne.obj")
    rig_with_assistant(puppet, SUZANNE_CORNERS)
    big = _subdivided(puppet, 2)
    reports = []
    for proxy in (True, False):
        pipe = build_pipeline(big, proxy=proxy)
        assert (pipe.proxy is not None) == proxy
        perf = Performance(big, pipeline=pipe)
        reports.append(perform(big, ClockedSimulatedGlove("talk"), 2.0, performance=perf))
    proxied, direct = reports
    assert proxied.skin_recoveries == 0
    assert abs(proxied.mouth_open_max_deg - direct.mouth_open_max_deg) \
        <= 0.15 * direct.mouth_open_max_deg
    assert proxied.lip_crossings <= direct.lip_crossings
    assert proxied.lip_intersections_max <= max(direct.lip_intersections_max, 2)


@pytest.mark.shared
@pytest.mark.timeout(900)  # a 31k hull performed directly (~1 min on a busy machine)
def test_a_31k_suzanne_opens_its_mouth_on_its_proxy_about_as_wide_as_directly(shared_meshes):
    """The look stays the same on a big hull: the Suzanne rigged by the mouth-puppet
    assistant and split three times (31k vertices), talking through the live session, opens
    its mouth within 10 % as wide on its proxy as when simulated directly."""
    from test_mouth_assistant import SUZANNE_CORNERS, rig_with_assistant

    from app.control.performance import ClockedSimulatedGlove, Performance, perform
    from app.model.io.documents import puppet_from_mesh

    puppet = puppet_from_mesh(shared_meshes / "suzanne.obj")
    rig_with_assistant(puppet, SUZANNE_CORNERS)
    big = _subdivided(puppet, 3)
    assert len(big.hull.vertices) > 30_000
    widest = {}
    for proxy in (True, False):
        pipe = build_pipeline(big, proxy=proxy)
        perf = Performance(big, pipeline=pipe)
        report = perform(big, ClockedSimulatedGlove("talk"), 2.0, performance=perf)
        assert report.skin_recoveries == 0
        widest[proxy] = report.mouth_open_max_deg
    assert widest[False] > 30.0  # the talk does open the mouth wide
    assert abs(widest[True] - widest[False]) <= 0.10 * widest[False], widest
