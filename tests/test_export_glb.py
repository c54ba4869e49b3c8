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

from app.takes.bake import Bake, Cancelled
from app.takes.export_glb import export_glb

VALIDATOR_ENV = "GLTF_VALIDATOR_NODE_PATH"  # a folder holding node_modules/gltf-validator


def _accessor_array(gltf: pygltflib.GLTF2, index: int) -> np.ndarray:
    """Dense float32 values of an accessor (sparse ones expanded), read from the GLB blob."""
    acc = gltf.accessors[index]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[acc.type]
    blob = gltf.binary_blob()
    out = np.zeros((acc.count, width), np.float32)
    if acc.bufferView is not None:
        view = gltf.bufferViews[acc.bufferView]
        out = np.frombuffer(blob, np.float32, acc.count * width,
                            view.byteOffset + (acc.byteOffset or 0)).reshape(-1, width).copy()
    if acc.sparse is not None:
        iv = gltf.bufferViews[acc.sparse.indices.bufferView]
        vv = gltf.bufferViews[acc.sparse.values.bufferView]
        index_type = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32}[
            acc.sparse.indices.componentType]
        idx = np.frombuffer(blob, index_type, acc.sparse.count,
                            iv.byteOffset + (acc.sparse.indices.byteOffset or 0))
        assert np.all(np.diff(idx.astype(np.int64)) > 0)  # the spec: strictly increasing
        out[idx] = np.frombuffer(blob, np.float32, acc.sparse.count * width,
                                 vv.byteOffset).reshape(-1, width)
    return out


@pytest.fixture(scope="module")
def glb(tmp_path_factory):
    path = tmp_path_factory.mktemp("glb") / "frog.glb"
    export_glb(path, frog(), baked(1.0))
    return path


def test_glb_has_one_morph_target_per_frame_and_a_weights_track(glb):
    bake = baked(1.0)
    gltf = pygltflib.GLTF2().load(str(glb))
    hull = next(m for m in gltf.meshes if m.name == "hull")
    targets = hull.primitives[0].targets
    assert len(targets) == bake.frame_count == 30
    assert len(hull.extras["targetNames"]) == 30
    anim = gltf.animations[0]
    weights = next(c for c in anim.channels if c.target.path == "weights")
    sampler = anim.samplers[weights.sampler]
    times = _accessor_array(gltf, sampler.input)[:, 0]
    assert np.allclose(times, np.arange(30) / 30.0)  # frame f at f / fps
    w = _accessor_array(gltf, sampler.output).reshape(30, 30)
    assert np.array_equal(w, np.eye(30))
    # only the diagonal is stored: a zero base (no bufferView) plus 30 sparse values
    output = gltf.accessors[sampler.output]
    assert output.bufferView is None and output.sparse.count == 30


def test_morph_targets_hold_the_simulated_skin(glb):
    bake = baked(1.0)
    gltf = pygltflib.GLTF2().load(str(glb))
    prim = next(m for m in gltf.meshes if m.name == "hull").primitives[0]
    rest = _accessor_array(gltf, prim.attributes.POSITION)
    tol = 1e-5 * np.linalg.norm(np.ptp(bake.rest_vertices, axis=0)) + 1e-6
    for f in (0, 12, 29):
        target = prim.targets[f]  # pygltflib reads targets back as dicts
        got = rest + _accessor_array(gltf, target["POSITION"])
        assert np.abs(got - bake.vertices[f]).max() <= tol
    moved = np.abs(bake.vertices[12] - bake.rest_vertices).max()
    assert moved > 1e-3  # the frog's mouth really moves in this take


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


def test_sparse_targets_read_back_exactly(sparse_glb):
    gltf = pygltflib.GLTF2().load(str(sparse_glb))
    prim = gltf.meshes[0].primitives[0]
    target = prim.targets[29]["POSITION"]
    assert gltf.accessors[target].sparse is not None
    delta = _accessor_array(gltf, target)
    assert delta[:10, 1] == pytest.approx(0.1) and np.abs(delta[10:]).max() == 0.0
    # frame 0 has not moved yet: an all-zero target with no data behind it
    still = gltf.accessors[prim.targets[0]["POSITION"]]
    assert still.bufferView is None and still.sparse is None
    assert not _accessor_array(gltf, prim.targets[0]["POSITION"]).any()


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


def test_file_size_grows_linearly_with_the_take(long_glb, tmp_path):
    double = export_glb(tmp_path / "ball600.glb", frog(), _wobbling_ball(600))
    ratio = double.stat().st_size / long_glb.stat().st_size
    # a dense frames × frames weights track would make this about 3 (and 4 in the limit)
    assert 1.8 < ratio < 2.5, ratio
    gltf = pygltflib.GLTF2().load(str(double))
    assert len(gltf.meshes[0].primitives[0].targets) == 600
    anim = gltf.animations[0]
    sampler = anim.samplers[next(c.sampler for c in anim.channels if c.target.path == "weights")]
    w = _accessor_array(gltf, sampler.output).reshape(600, 600)
    assert np.array_equal(w, np.eye(600))
    times = _accessor_array(gltf, sampler.input)[:, 0]
    assert np.allclose(times, np.arange(600) / 30.0)
    scene = trimesh.load(double, force="scene")
    assert [len(g.vertices) for g in scene.geometry.values()] == [42]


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
