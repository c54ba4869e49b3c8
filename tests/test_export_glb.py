"""GLB export: the hull's simulated skin as per-frame morph targets, the rig as a skin with
joint animation, read back with pygltflib and trimesh (and Khronos's validator if present)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess

import numpy as np
import pygltflib
import pytest
import trimesh
from conftest import REPO
from takes_support import baked, frog

from app.model.io.mesh_io import vertex_normals
from app.takes.bake import Bake, Cancelled
from app.takes.export_glb import (
    MORPH_TOLERANCE,
    decoded_error,
    decoded_frames,
    export_glb,
    morph_basis,
    quantize_hull,
)

VALIDATOR_ENV = "GLTF_VALIDATOR_NODE_PATH"  # a folder holding node_modules/gltf-validator


_DTYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32,
           5126: np.float32}
_NORMALIZE = {np.int8: 127.0, np.uint8: 255.0, np.int16: 32767.0, np.uint16: 65535.0}


def _accessor_array(gltf: pygltflib.GLTF2, index: int) -> np.ndarray:
    """Dense float values of an accessor as a player reads them: sparse ones expanded,
    byteStride honoured, normalized integers mapped to -1..1 (0..1 unsigned)."""
    acc = gltf.accessors[index]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[acc.type]
    dtype = _DTYPES[acc.componentType]
    item = np.dtype(dtype).itemsize
    blob = gltf.binary_blob()
    out = np.zeros((acc.count, width), np.float64)
    if acc.bufferView is not None:
        view = gltf.bufferViews[acc.bufferView]
        stride = view.byteStride or width * item
        start = view.byteOffset + (acc.byteOffset or 0)
        raw = np.frombuffer(blob, np.uint8, stride * (acc.count - 1) + width * item, start)
        rows = np.lib.stride_tricks.as_strided(raw, (acc.count, width * item), (stride, 1))
        out = np.frombuffer(rows.copy().tobytes(), dtype).reshape(-1, width).astype(np.float64)
    if acc.sparse is not None:
        iv = gltf.bufferViews[acc.sparse.indices.bufferView]
        vv = gltf.bufferViews[acc.sparse.values.bufferView]
        idx = np.frombuffer(blob, _DTYPES[acc.sparse.indices.componentType], acc.sparse.count,
                            iv.byteOffset + (acc.sparse.indices.byteOffset or 0))
        assert np.all(np.diff(idx.astype(np.int64)) > 0)  # the spec: strictly increasing
        out[idx] = np.frombuffer(blob, dtype, acc.sparse.count * width,
                                 vv.byteOffset).reshape(-1, width)
    if acc.normalized:
        out = np.maximum(out / _NORMALIZE[dtype], -1.0)
    return out


def _decoded_hull(gltf: pygltflib.GLTF2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rest (n, 3), frames (F, n, 3), normals (F, n, 3) or None) of the hull in the puppet's
    frame, decoded as a player does: rest + weights · targets, then the hull node's
    dequantizing scale and translation."""
    hull = next(m for m in gltf.meshes if m.name == "hull")
    prim = hull.primitives[0]
    node = next(n for n in gltf.nodes if n.mesh == gltf.meshes.index(hull))
    scale = np.asarray(node.scale or [1.0] * 3)
    shift = np.asarray(node.translation or [0.0] * 3)
    rest = _accessor_array(gltf, prim.attributes.POSITION)
    anim = gltf.animations[0]
    chan = next(c for c in anim.channels if c.target.path == "weights")
    k = len(prim.targets)
    weights = _accessor_array(gltf, anim.samplers[chan.sampler].output).reshape(-1, k)
    pos = np.stack([_accessor_array(gltf, t["POSITION"]) for t in prim.targets])
    frames = rest[None] + np.einsum("fk,knc->fnc", weights, pos)
    normals = None
    if prim.attributes.NORMAL is not None:
        nrm = np.stack([_accessor_array(gltf, t["NORMAL"]) for t in prim.targets])
        normals = _accessor_array(gltf, prim.attributes.NORMAL)[None] + np.einsum(
            "fk,knc->fnc", weights, nrm)
    return rest * scale + shift, frames * scale + shift, normals


@pytest.fixture(scope="module")
def glb(tmp_path_factory):
    path = tmp_path_factory.mktemp("glb") / "frog.glb"
    export_glb(path, frog(), baked(1.0))
    return path


def test_glb_is_quantized_with_a_morph_basis_far_smaller_than_the_frames(glb):
    bake = baked(1.0)
    gltf = pygltflib.GLTF2().load(str(glb))
    assert gltf.extensionsUsed == gltf.extensionsRequired == ["KHR_mesh_quantization"]
    hull = next(m for m in gltf.meshes if m.name == "hull")
    prim = hull.primitives[0]
    assert gltf.accessors[prim.attributes.POSITION].componentType == pygltflib.SHORT
    assert gltf.accessors[prim.attributes.POSITION].normalized
    assert gltf.accessors[prim.attributes.NORMAL].componentType == pygltflib.BYTE
    k = len(prim.targets)
    # fewer targets than frames even for a 1 s take (21 of 30 on the frog; a long take needs
    # far fewer per frame, see the long-take test)
    assert 1 <= k < 0.8 * bake.frame_count and len(hull.extras["targetNames"]) == k
    stored = [gltf.accessors[t["POSITION"]] for t in prim.targets]
    stored = [a for a in stored if a.bufferView is not None or a.sparse is not None]
    assert {a.componentType for a in stored} <= {pygltflib.SHORT, pygltflib.BYTE}
    assert all(a.normalized for a in stored)
    # some targets leave out the vertices that do not move (sparse)
    assert any(gltf.accessors[t["POSITION"]].sparse is not None for t in prim.targets)
    anim = gltf.animations[0]
    weights = next(c for c in anim.channels if c.target.path == "weights")
    sampler = anim.samplers[weights.sampler]
    times = _accessor_array(gltf, sampler.input)[:, 0]
    assert np.allclose(times, np.arange(30) / 30.0)  # frame f at f / fps
    assert _accessor_array(gltf, sampler.output).size == 30 * k


def test_decoded_frames_match_the_simulated_skin_within_the_tolerance(glb):
    bake = baked(1.0)
    gltf = pygltflib.GLTF2().load(str(glb))
    rest, frames, normals = _decoded_hull(gltf)
    size = float(np.linalg.norm(np.ptp(bake.rest_vertices, axis=0)))
    assert np.abs(rest - bake.rest_vertices).max() <= 1e-4 * size  # int16 in the hull's box
    err = np.linalg.norm(frames - bake.vertices, axis=2)
    assert err.max() <= MORPH_TOLERANCE * size, err.max() / size
    moved = np.linalg.norm(bake.vertices - bake.rest_vertices, axis=2).max()
    assert moved > 50 * MORPH_TOLERANCE * size  # the frog's mouth really moves in this take
    # the decoded normals point where the simulated skin's do: within 5° but for a few
    # vertices at folds, where a normal flips and is far from linear in the positions
    faces = np.asarray(bake.faces)
    for f in (0, 12, 29):
        truth = vertex_normals(bake.vertices[f].astype(np.float64), faces)
        got = normals[f] / np.linalg.norm(normals[f], axis=1)[:, None]
        cos = np.einsum("ij,ij->i", got, truth)
        assert np.percentile(cos, 99.5) > np.cos(np.radians(5.0))
        assert (cos < np.cos(np.radians(30.0))).mean() < 0.005


def test_the_reference_decoder_agrees_with_the_file(glb):
    """decoded_frames (what the docstring promises) is what the file holds."""
    bake = baked(1.0)
    _, frames, _ = _decoded_hull(pygltflib.GLTF2().load(str(glb)))
    q = quantize_hull(bake)
    assert np.abs(decoded_frames(q) - frames).max() < 1e-5
    size = float(np.linalg.norm(np.ptp(bake.rest_vertices, axis=0)))
    assert decoded_error(q, bake.vertices) <= MORPH_TOLERANCE * size


def test_rig_is_a_gltf_skin_with_animated_joints(glb):
    bake = baked(1.0)
    gltf = pygltflib.GLTF2().load(str(glb))
    skin = gltf.skins[0]
    names = [gltf.nodes[j].name for j in skin.joints]
    assert names[0] == "rig" and set(names[1:]) == {b.name for b in frog().rig.bones.values()}
    animated = {c.target.node for c in gltf.animations[0].channels
                if c.target.path == "rotation"}
    assert set(skin.joints[1:]) <= animated
    # a lip joint really turns during the take
    lip = next(j for j in skin.joints if gltf.nodes[j].name == "lower lip middle")
    chan = next(c for c in gltf.animations[0].channels
                if c.target.node == lip and c.target.path == "rotation")
    q = _accessor_array(gltf, gltf.animations[0].samplers[chan.sampler].output)
    assert len(q) == bake.frame_count and np.ptp(q, axis=0).max() > 0.01


def test_trimesh_loads_the_glb(glb):
    scene = trimesh.load(glb, force="scene")
    sizes = sorted(len(g.vertices) for g in scene.geometry.values())
    assert len(frog().hull.vertices) in sizes


def test_cancel_leaves_no_file(tmp_path):
    path = tmp_path / "x.glb"
    with pytest.raises(Cancelled):
        export_glb(path, frog(), baked(1.0), progress=lambda done, total: done > 5)
    assert list(tmp_path.iterdir()) == []


def _validator_dir() -> str | None:
    # tools/bootstrap.sh installs the validator into .venv/node when npm is there
    for folder in (os.environ.get(VALIDATOR_ENV), str(REPO / ".venv" / "node")):
        if folder and os.path.isdir(os.path.join(folder, "node_modules", "gltf-validator")):
            return folder
    return None


@pytest.fixture(scope="module")
def sparse_glb(tmp_path_factory):
    """A bake where only a few vertices move: its targets are written as sparse accessors."""
    from dataclasses import replace

    bake = baked(1.0)
    verts = np.repeat(bake.rest_vertices[None].astype(np.float32), bake.frame_count, axis=0)
    verts[:, :10, 1] += np.linspace(0.0, 0.1, bake.frame_count, dtype=np.float32)[:, None]
    path = tmp_path_factory.mktemp("sparse") / "sparse.glb"
    export_glb(path, frog(), replace(bake, vertices=verts), normals=False)
    return path


def test_sparse_targets_hold_only_the_vertices_that_move(sparse_glb):
    gltf = pygltflib.GLTF2().load(str(sparse_glb))
    prim = gltf.meshes[0].primitives[0]
    assert len(prim.targets) == 1  # one straight-line motion: one basis target
    target = gltf.accessors[prim.targets[0]["POSITION"]]
    assert target.sparse is not None and target.sparse.count == 10
    _, frames, _ = _decoded_hull(gltf)
    rest = baked(1.0).rest_vertices
    lift = frames - rest
    assert lift[29, :10, 1] == pytest.approx(0.1, abs=1e-4)
    assert np.abs(lift[:, 10:]).max() < 1e-4  # int16 rounding of the rest only
    assert np.abs(lift[0]).max() < 1e-4  # frame 0 has not moved yet


def test_morph_basis_meets_the_tolerance_with_few_targets():
    rng = np.random.default_rng(3)
    shapes = rng.normal(0.0, 1.0, (3, 50, 3))
    coeff = np.sin(np.outer(np.arange(200), [0.05, 0.11, 0.3]))
    deltas = np.einsum("fk,knc->fnc", coeff, shapes)
    deltas[:, 40:] = 0.0  # ten vertices never move
    w, basis = morph_basis(deltas, 1e-6)
    assert basis.shape == (3, 50, 3) and w.shape == (200, 3)
    assert np.abs(basis[:, 40:]).max() == 0.0
    assert np.linalg.norm(w @ basis.reshape(3, -1) - deltas.reshape(200, -1), axis=0).max() \
        < 1e-5
    still_w, still_basis = morph_basis(np.zeros((5, 50, 3)), 1e-6)
    assert still_basis.shape == (0, 50, 3) and still_w.shape == (5, 0)


def _wobbling_ball(frames: int) -> Bake:
    """A small hull (42 vertices, every one moving every frame) and no rig: a take whose
    per-frame data is tiny, so anything in the file that grows faster than the frame count
    dominates its size."""
    ball = trimesh.creation.icosphere(subdivisions=1)
    rest = np.asarray(ball.vertices, np.float64)
    rng = np.random.default_rng(7)
    verts = (rest[None] + rng.normal(0.0, 0.01, (frames, len(rest), 3))).astype(np.float32)
    return Bake(30.0, np.zeros(0, np.int64), np.zeros((frames, 0, 4, 4)), verts,
                np.asarray(ball.faces, np.int64), rest, name="ball")


@pytest.fixture(scope="module")
def long_glb(tmp_path_factory):
    """10 s of the wobbling ball at 30 fps (300 targets)."""
    path = tmp_path_factory.mktemp("long") / "ball300.glb"
    export_glb(path, frog(), _wobbling_ball(300))
    return path


def test_file_size_grows_at_most_linearly_with_the_take(long_glb, tmp_path):
    double = export_glb(tmp_path / "ball600.glb", frog(), _wobbling_ball(600))
    ratio = double.stat().st_size / long_glb.stat().st_size
    # the basis is bounded by the 126 coordinates; only the weights grow with the frames
    assert 1.2 < ratio < 2.2, ratio
    gltf = pygltflib.GLTF2().load(str(double))
    _, frames, _ = _decoded_hull(gltf)
    ball = _wobbling_ball(600)
    size = float(np.linalg.norm(np.ptp(ball.rest_vertices, axis=0)))
    assert np.linalg.norm(frames - ball.vertices, axis=2).max() <= MORPH_TOLERANCE * size
    anim = gltf.animations[0]
    sampler = anim.samplers[next(c.sampler for c in anim.channels if c.target.path == "weights")]
    times = _accessor_array(gltf, sampler.input)[:, 0]
    assert np.allclose(times, np.arange(600) / 30.0)
    scene = trimesh.load(double, force="scene")
    assert [len(g.vertices) for g in scene.geometry.values()] == [42]


def test_a_long_take_uses_the_randomized_basis_and_still_decodes(tmp_path):
    """Above the exact-SVD frame count the basis comes from a randomized range finder."""
    ball = _wobbling_ball(30)
    rng = np.random.default_rng(5)
    modes = rng.normal(0.0, 0.05, (4, 42, 3))
    coeff = np.sin(np.outer(np.arange(900) / 30.0, [1.0, 2.3, 3.1, 0.4]))
    verts = (ball.rest_vertices[None] + np.einsum("fk,knc->fnc", coeff, modes)).astype(np.float32)
    long = Bake(30.0, np.zeros(0, np.int64), np.zeros((900, 0, 4, 4)), verts, ball.faces,
                ball.rest_vertices, name="ball")
    q = quantize_hull(long, normals=False)
    assert len(q.position_targets) == 4
    size = float(np.linalg.norm(np.ptp(ball.rest_vertices, axis=0)))
    assert decoded_error(q, verts) <= MORPH_TOLERANCE * size


@pytest.mark.parametrize("which", ["glb", "sparse_glb", "long_glb"])
def test_khronos_validator_reports_no_errors(which, request):
    glb = request.getfixturevalue(which)
    folder = _validator_dir()
    if shutil.which("node") is None or folder is None:
        pytest.skip(f"node or the npm package gltf-validator is absent (set {VALIDATOR_ENV})")
    script = ("const v=require('gltf-validator');const fs=require('fs');"
              "v.validateBytes(new Uint8Array(fs.readFileSync(process.argv[1])),"
              "{maxIssues:50}).then(r=>console.log(JSON.stringify(r.issues)))"
              ".catch(e=>{console.error(e);process.exit(3);});")
    run = subprocess.run(["node", "-e", script, str(glb)], capture_output=True, text=True,
                         cwd=folder, timeout=120,
                         env={**os.environ, "NODE_PATH": os.path.join(folder, "node_modules")})
    assert run.returncode == 0, run.stderr
    issues = json.loads(run.stdout)
    assert issues["numErrors"] == 0, [m for m in issues["messages"] if m["severity"] == 0]
