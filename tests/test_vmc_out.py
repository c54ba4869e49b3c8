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
