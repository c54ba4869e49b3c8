"""VMC / OSC sender: bundles over UDP on 127.0.0.1, received by python-osc's own server."""

from __future__ import annotations

import threading

import numpy as np
import pytest
from pythonosc.dispatcher import Dispatcher
from pythonosc.osc_server import ThreadingOSCUDPServer
from takes_support import frog

from app.devices.vmc_out import VmcSender, part_names_for, to_unity


@pytest.fixture
def receiver():
    got: list[tuple[str, tuple]] = []
    dispatcher = Dispatcher()
    dispatcher.set_default_handler(lambda address, *args: got.append((address, args)))
    server = ThreadingOSCUDPServer(("127.0.0.1", 0), dispatcher)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.01})
    thread.start()
    yield server.server_address[1], got
    server.shutdown()
    server.server_close()
    thread.join(timeout=2)


def _wait(got, count, timeout=2.0):
    import time

    end = time.monotonic() + timeout
    while time.monotonic() < end and sum(a == "/VMC/Ext/Blend/Apply" for a, _ in got) < count:
        time.sleep(0.01)


def test_one_bundle_per_frame_with_parts_and_blends(receiver):
    port, got = receiver
    rig = frog().rig
    names = part_names_for(rig)
    ids = np.array(sorted(names))
    sender = VmcSender(port=port, part_names=names, humanoid={"lower_lip_middle": "Jaw"})
    T = np.tile(np.eye(4), (len(ids), 1, 1))
    T[ids.tolist().index(4), :3, 3] = (0.0, -0.25, 0.0)  # the lower lip drops
    world = np.eye(4)
    world[:3, 3] = (1.0, 2.0, 3.0)
    for frame in range(3):
        sender.send_frame(frame / 30, ids, T, world, {"mouth": 0.75, "thumb": 0.5})
    _wait(got, 3)
    sender.close()
    addresses = [a for a, _ in got]
    assert addresses.count("/VMC/Ext/Blend/Apply") == 3 and addresses.count("/VMC/Ext/OK") == 3
    blend = next(args for a, args in got if a == "/VMC/Ext/Blend/Val" and args[0] == "A")
    assert blend[1] == pytest.approx(0.75)
    root = next(args for a, args in got if a == "/VMC/Ext/Root/Pos")
    assert root[0] == "root" and root[1:4] == pytest.approx((-1.0, 2.0, 3.0))  # x mirrored
    jaw = next(args for a, args in got if a == "/VMC/Ext/Bone/Pos")
    assert jaw[0] == "Jaw"
    lip = next(args for a, args in got if a == "/puppet/part/lower_lip_middle")
    assert lip[:3] == pytest.approx((1.0, 1.75, 3.0)) and lip[3] == pytest.approx(1.0)
    assert {a for a in addresses if a.startswith("/puppet/part/")} == {
        f"/puppet/part/{n}" for n in names.values()}


def test_unity_conversion_mirrors_x():
    p, q = to_unity(np.array([1.0, 2.0, 3.0]), np.array([0.1, 0.2, 0.3, 0.9]))
    assert p == [-1.0, 2.0, 3.0] and q == pytest.approx([0.1, -0.2, -0.3, 0.9])


def test_bad_port_is_refused():
    with pytest.raises(ValueError, match="port"):
        VmcSender(port=70000)


def test_humanoid_bones_go_out_as_local_poses_of_the_rig(receiver):
    """With the rig's geometry, a mapped part's Bone/Pos is its rotation from rest relative
    to its parent part, at its head's place in the parent's frame (Unity's axes)."""
    from scipy.spatial.transform import Rotation

    from app.devices.vmc_out import rig_geometry

    port, got = receiver
    rig = frog().rig
    names = part_names_for(rig)
    ids = np.array(sorted(names))
    parents, heads = rig_geometry(rig)
    assert parents[3] == 4 and 4 not in parents  # lower lip left hangs on the middle
    sender = VmcSender(port=port, part_names=names, parents=parents, heads=heads,
                       humanoid={"lower_lip_middle": "Jaw", "lower_lip_left": "LeftLowerArm"})
    T = np.tile(np.eye(4), (len(ids), 1, 1))

    def turn(e: int, degrees: float, pivot: np.ndarray) -> None:
        R = Rotation.from_euler("x", degrees, degrees=True).as_matrix()
        T[ids.tolist().index(e), :3, :3] = R
        T[ids.tolist().index(e), :3, 3] = pivot - R @ pivot

    turn(4, 20.0, heads[4])  # the jaw opens 20° about its head
    turn(3, 20.0 + 15.0, heads[4])  # the left part follows it and turns 15° more
    sender.send_frame(0.0, ids, T, np.eye(4), {"mouth": 0.5})
    _wait(got, 1)
    sender.close()
    bones = {args[0]: args[1:] for a, args in got if a == "/VMC/Ext/Bone/Pos"}
    assert set(bones) == {"Jaw", "LeftLowerArm"}
    jaw = bones["Jaw"]
    assert jaw[:3] == pytest.approx([-heads[4][0], heads[4][1], heads[4][2]], abs=1e-6)
    _, q = to_unity(np.zeros(3), Rotation.from_euler("x", 20.0, degrees=True).as_quat())
    assert jaw[3:] == pytest.approx(q, abs=1e-6)
    arm = bones["LeftLowerArm"]
    _, q = to_unity(np.zeros(3), Rotation.from_euler("x", 15.0, degrees=True).as_quat())
    assert arm[3:] == pytest.approx(q, abs=1e-6)  # relative to the jaw, not the world
    # the left part's head is where it is at rest relative to the jaw's head: the rest offset
    offset = heads[3] - heads[4]
    assert arm[:3] == pytest.approx([-offset[0], offset[1], offset[2]], abs=1e-6)


def test_a_bone_map_must_name_humanoid_bones_once():
    from app.devices.vmc_out import HUMANOID_BONES, check_bone_map, suggested_bone_map

    assert len(HUMANOID_BONES) == 55 and "Jaw" in HUMANOID_BONES
    assert check_bone_map({"a": "Jaw", "b": "Head"}) is None
    assert "both a and b" in check_bone_map({"a": "Jaw", "b": "Jaw"})
    assert "not a humanoid bone" in check_bone_map({"a": "Tail"})
    with pytest.raises(ValueError, match="both"):
        VmcSender(port=9, humanoid={"a": "Jaw", "b": "Jaw"})
    assert suggested_bone_map(part_names_for(frog().rig)) == {"lower_lip_middle": "Jaw"}
