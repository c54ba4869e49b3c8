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
from takes_support import baked, frog

from app.model.io.export_glb import export_glb
from app.takes.bake import Cancelled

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
        idx = np.frombuffer(blob, np.uint32, acc.sparse.count, iv.byteOffset)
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
    for folder in (os.environ.get(VALIDATOR_ENV), "/tmp/gv"):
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


@pytest.mark.parametrize("which", ["glb", "sparse_glb"])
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
