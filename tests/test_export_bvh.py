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


def _parse_bvh(text: str) -> tuple[list[dict], np.ndarray]:
    """A small strict BVH reader: joints (name, parent index, offset, channels, end site) in
    file order, and the motion rows."""
    tokens = iter(text.split())
    joints: list[dict] = []
    stack: list[int] = []
    pending: dict | None = None
    for tok in tokens:
        if tok in ("ROOT", "JOINT"):
            pending = {"name": next(tokens), "parent": stack[-1] if stack else -1, "end": None}
        elif tok == "End":
            assert next(tokens) == "Site"
            pending = {"end_of": stack[-1]}
        elif tok == "{":
            if "end_of" in pending:
                stack.append(-2)  # inside an End Site
            else:
                joints.append(pending)
                stack.append(len(joints) - 1)
        elif tok == "}":
            stack.pop()
        elif tok == "OFFSET":
            offset = np.array([float(next(tokens)) for _ in range(3)])
            if stack[-1] == -2:
                joints[pending["end_of"]]["end"] = offset
            else:
                joints[stack[-1]]["offset"] = offset
        elif tok == "CHANNELS":
            joints[stack[-1]]["channels"] = [next(tokens) for _ in range(int(next(tokens)))]
        elif tok == "MOTION":
            break
    assert next(tokens) == "Frames:"
    frames = int(next(tokens))
    assert (next(tokens), next(tokens)) == ("Frame", "Time:")
    next(tokens)
    values = np.array([float(v) for v in tokens])
    return joints, values.reshape(frames, -1)


def _axis_matrix(axis: str, degrees: float) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    i = "XYZ".index(axis)
    m = np.eye(3)
    j, k = (i + 1) % 3, (i + 2) % 3
    m[j, j], m[j, k], m[k, j], m[k, k] = c, -s, s, c
    return m


def _forward_kinematics(joints: list[dict], row: np.ndarray) -> list[np.ndarray]:
    """World head positions: position channels replace the OFFSET, rotations multiply in the
    order the channels are listed."""
    world_r, world_p, out = [], [], []
    column = 0
    for joint in joints:
        local_p, local_r = joint["offset"].copy(), np.eye(3)
        for name in joint["channels"]:
            value = row[column]
            column += 1
            if name.endswith("position"):
                local_p["XYZ".index(name[0])] = value
            else:
                local_r = local_r @ _axis_matrix(name[0], value)
        if joint["parent"] < 0:
            r, p = local_r, local_p
        else:
            pr, pp = world_r[joint["parent"]], world_p[joint["parent"]]
            r, p = pr @ local_r, pr @ local_p + pp
        world_r.append(r)
        world_p.append(p)
        out.append(p)
    return out


def test_offsets_are_the_rest_pose_bone_vectors(bvh):
    rig = frog().rig
    joints, _ = _parse_bvh(bvh.read_text())
    by_name = {b.name.replace(" ", "_"): b for b in rig.bones.values()}
    heads = {"puppet": np.zeros(3)}
    for joint in joints[1:]:
        bone = by_name[joint["name"]]
        parent = joints[joint["parent"]]["name"]
        # a bone's head is its tail (where it starts); the OFFSET reaches it from the parent's
        heads[joint["name"]] = np.asarray(bone.tail, float)
        assert joint["offset"] == pytest.approx(heads[joint["name"]] - heads[parent], abs=1e-6)
        if joint["end"] is not None:
            assert joint["end"] == pytest.approx(np.asarray(bone.end) - bone.tail, abs=1e-6)
    # not a skeleton of zeros: the chains start where the lips are
    assert max(np.linalg.norm(j["offset"]) for j in joints) > 0.5
    middle = next(j for j in joints if j["name"] == "lower_lip_middle")
    assert middle["offset"] == pytest.approx([0.12, 0.8, 0.15], abs=1e-6)


def test_a_small_parser_rebuilds_the_joint_positions_of_frames(bvh):
    bake = baked(1.0)
    ids = [int(e) for e in bake.element_ids]
    expected = bvh_joints(frog().rig, ids)
    index = {e: i for i, e in enumerate(ids)}
    joints, motion = _parse_bvh(bvh.read_text())
    assert [j["name"] for j in joints] == [j.name for j in expected]
    assert motion.shape[0] == bake.frame_count
    size = float(np.linalg.norm(np.ptp(bake.rest_vertices, axis=0)))
    for f in (0, 15, 29):
        got = _forward_kinematics(joints, motion[f])
        for joint, position in zip(expected[1:], got[1:], strict=True):
            T = bake.model[f] @ bake.transforms[f, index[joint.element]]
            want = T[:3, :3] @ joint.head + T[:3, 3]
            assert np.linalg.norm(position - want) < 1e-5 * size, joint.name
    # the rest rows: every joint sits on its OFFSET chain (motion moves them away later)
    rest_row = np.zeros(motion.shape[1])
    column = 0
    for joint in joints:
        for name in joint["channels"]:
            if name.endswith("position"):
                rest_row[column] = joint["offset"]["XYZ".index(name[0])]
            column += 1
    rest = _forward_kinematics(joints, rest_row)
    for joint, position in zip(expected[1:], rest[1:], strict=True):
        assert position == pytest.approx(joint.head, abs=1e-6)
