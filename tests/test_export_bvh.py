"""BVH export: re-parsed by bvhio (a third-party reader) and by a strict reading of our own."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from takes_support import baked, frog

from app.takes.export_bvh import bvh_joints, export_bvh

with warnings.catch_warnings():  # bvhio's PyGLM import warns about its own future
    warnings.simplefilter("ignore", PendingDeprecationWarning)
    bvhio = pytest.importorskip("bvhio")


@pytest.fixture(scope="module")
def bvh(tmp_path_factory):
    path = tmp_path_factory.mktemp("bvh") / "frog.bvh"
    export_bvh(path, frog(), baked(1.0))
    return path


def test_bvhio_reads_the_rig_joints_and_frame_count(bvh):
    bake = baked(1.0)
    data = bvhio.readAsBvh(str(bvh))
    names = [joint.Name for joint, _, _ in data.Root.layout()]
    expected = {b.name.replace(" ", "_") for b in frog().rig.bones.values()}
    assert names[0] == "puppet" and set(names[1:]) == expected
    assert data.FrameCount == bake.frame_count == 30
    assert data.FrameTime == pytest.approx(1 / 30, abs=1e-7)


def test_joint_positions_follow_the_simulated_rig(bvh):
    """bvhio's forward kinematics puts every joint where the rig's element transform puts
    its head: the BVH is the take's motion, not just a hierarchy."""
    bake = baked(1.0)
    joints = bvh_joints(frog().rig, [int(e) for e in bake.element_ids])
    index = {int(e): i for i, e in enumerate(bake.element_ids)}
    root = bvhio.readAsHierarchy(str(bvh))
    by_name = {j.Name: j for j, _, _ in root.layout()}
    worst = 0.0
    for f in (0, 10, 20, 29):
        root.loadPose(f)
        for joint in joints[1:]:
            T = bake.transforms[f, index[joint.element]]
            expect = T[:3, :3] @ joint.head + T[:3, 3]
            got = np.array(by_name[joint.name].PositionWorld)
            worst = max(worst, float(np.abs(got - expect).max()))
    assert worst < 1e-4


def test_strict_parse_channel_count_matches_every_motion_line(bvh):
    text = bvh.read_text().splitlines()
    channels = sum(int(line.split()[1]) for line in text if line.strip().startswith("CHANNELS"))
    motion = text.index("MOTION")
    assert text[motion + 1] == "Frames: 30"
    rows = text[motion + 3:]
    assert len(rows) == 30 and all(len(r.split()) == channels for r in rows)
    lip = np.array([[float(v) for v in r.split()] for r in rows])
    assert np.ptp(lip, axis=0).max() > 1.0  # some joint turns by more than a degree
