"""Where the Connection Matrix is (issue 12): a finger's connection is glove-driven without a
switch of its own, the lips collide whatever the flag says, the hand's yaw gain, eq. 6.1's σ,
latex resistance and bend rate are puppet settings, and the chain chosen for the multi-mouse
is the chain that moves (teddy) — all through the real dock's controls."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUPPETS
from PySide6.QtWidgets import QMessageBox

from app.control.hand_in_puppet import HandInPuppet, HandParams, hand_params_for
from app.control.multi_mouse import MultiMouse
from app.model.hand import FingerObject, HandControl
from app.model.io.puppet_xml import load_puppet, puppet_from_bytes, puppet_to_bytes, save_puppet
from app.solver.collision import lip_pairs_from_rig
from app.solver.kinematics import rest_state
from app.widgets.main_window import MainWindow


@pytest.fixture
def window(qtbot, monkeypatch) -> MainWindow:
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    main = MainWindow()
    qtbot.addWidget(main)
    return main


def choose(dock, finger: int, connection: int, link: int) -> None:
    """Pick a finger's target in its combo as a user does (the combo's activated signal)."""
    combo = dock.target_combos[finger]
    index = dock.find_target(connection, link)
    assert index > 0, (connection, link)
    combo.setCurrentIndex(index)
    combo.activated.emit(index)


def test_a_connection_a_finger_drives_is_glove_driven_without_a_switch(window):
    puppet = load_puppet(PUPPETS / "frog.xml")
    puppet.fingers = [FingerObject(finger=i) for i in range(5)]  # as a fresh rig has them
    for connection in puppet.rig.connections.values():
        connection.extern_control = False
    window.set_puppet(puppet)
    dock, stack = window.docks["connectionMatrixDock"], window.session.undo_stack
    rig = window.puppet.rig
    choose(dock, 1, 1, 1)  # the index finger on the upper lip
    assert stack.count() == 1
    assert window.puppet.fingers[1].active and dock.active_checks[1].isChecked()
    assert rig.connections[1].extern_control and not rig.connections[2].extern_control
    choose(dock, 0, 2, 3)  # the thumb on the lower lip
    assert rig.connections[2].extern_control and stack.count() == 2
    dock.active_checks[0].click()  # the thumb lets go: its lip is no longer glove-driven
    assert not window.puppet.fingers[0].active and not rig.connections[2].extern_control
    assert stack.count() == 3
    window.undo_action.trigger()
    assert rig.connections[2].extern_control and window.puppet.fingers[0].active
    window.undo_action.trigger()
    window.undo_action.trigger()
    assert not rig.connections[1].extern_control and not window.puppet.fingers[1].active


def test_the_lips_collide_whatever_the_extern_control_flag_says():
    from app.solver.pipeline import build_pipeline

    puppet = load_puppet(PUPPETS / "frog.xml")
    for connection in puppet.rig.connections.values():
        connection.extern_control = False
    assert lip_pairs_from_rig(puppet.rig) == []  # the flag alone: no lips
    assert lip_pairs_from_rig(puppet.rig, puppet.fingers) == [(1, 2)]  # the fingers say so
    pipe = build_pipeline(puppet)
    assert len(pipe.lip_sides) == 1
    upper, lower = pipe.lip_sides[0]
    assert upper.sum() > 50 and lower.sum() > 20 and not (upper & lower).any()
    idle = [FingerObject(finger=i) for i in range(5)]
    assert lip_pairs_from_rig(puppet.rig, idle) == []  # fingers that drive nothing: none


def test_the_hands_settings_are_puppet_settings_set_in_the_dock(window, tmp_path):
    window.set_puppet(load_puppet(PUPPETS / "frog.xml"))
    dock, stack = window.docks["connectionMatrixDock"], window.session.undo_stack
    spins = dock.hand_control_spins
    assert spins["sigma"].text() == "Automatic" and spins["latex"].value() == 0.02
    assert hand_params_for(window.puppet) == HandParams()  # the defaults perform as before
    for name, value in (("yaw_gain", 1.5), ("sigma", 0.12), ("latex", 0.2),
                        ("bend_rate", 6.0)):
        spins[name].setValue(value)
    assert stack.count() == 4
    assert window.puppet.hand_control == HandControl(yaw_gain=1.5, sigma=0.12, latex=0.2,
                                                     bend_rate=6.0)
    save_puppet(window.puppet, tmp_path / "frog.xml")
    back = load_puppet(tmp_path / "frog.xml")
    assert back.hand_control == window.puppet.hand_control
    # ... and the performance uses them: yaw turns the parts, σ and latex are the puppet's
    from app.control.performance import Performance

    perf = Performance(back)
    assert perf.hand.sigma == pytest.approx(0.12)
    assert perf.hand.params.latex == 0.2 and perf.hand.params.rate_gain == 6.0
    assert perf.hand.step([0.0] * 5, 1 / 120, yaw=0.2).yaw == pytest.approx(0.3)
    stiff, loose = HandInPuppet(back), HandInPuppet(load_puppet(PUPPETS / "frog.xml"))
    for _ in range(20):
        a, b = stiff.step([1.0] * 5, 1 / 120), loose.step([1.0] * 5, 1 / 120)
    assert 0.0 < abs(a.angle[1]) < 0.9 * abs(b.angle[1])  # more latex: it opens slower
    for _ in range(4):
        window.undo_action.trigger()
    assert window.puppet.hand_control == HandControl()
    assert spins["yaw_gain"].value() == 0.0 and spins["sigma"].text() == "Automatic"


def test_hand_settings_round_trip_and_a_thesis_file_gets_the_defaults(tmp_path):
    puppet = load_puppet(PUPPETS / "frog.xml")
    puppet.hand_control = HandControl(yaw_gain=-0.7, sigma=2.5, latex=0.0, bend_rate=0.0)
    data = puppet_to_bytes(puppet, PUPPETS)
    assert b'YAWGAIN="-0.7"' in data and b'BENDRATE="0.0"' in data
    again = puppet_from_bytes(data, PUPPETS / "again.xml")
    assert again.hand_control == puppet.hand_control and again.same_content(puppet)
    bad = data.replace(b'LATEX="0.0"', b'LATEX="7"')
    from app.model.errors import PuppetFileError

    with pytest.raises(PuppetFileError, match="LATEX"):
        puppet_from_bytes(bad, PUPPETS / "bad.xml")
    thesis = (b'<PUPPET><HANDOBJECT><ROTATEPOINT X="0" Y="0" Z="0"/></HANDOBJECT>'
              b'</PUPPET>')
    assert puppet_from_bytes(thesis, tmp_path / "thesis.xml").hand_control == HandControl()


def moved_elements(puppet, matrix, finger: int) -> set[int]:
    """Elements whose pose changes when ``finger`` opens, the multi-mouse solving as the
    performance does (one CCD solve per frame)."""
    mouse = MultiMouse(puppet, matrix)
    state = rest_state(puppet.rig)
    before = mouse.kinematics.element_positions(state)
    u = [0.0] * 5
    u[finger] = 0.6
    for _ in range(10):
        state, _errors = mouse.solve(state, mouse.goals(u))
    after = mouse.kinematics.element_positions(state)
    return {e for e in before
            if not all(np.allclose(a, b, atol=1e-9) for a, b in zip(before[e], after[e],
                                                                     strict=True))}


def test_the_chain_chosen_for_the_multi_mouse_is_the_chain_that_moves(window):
    """Teddy: link 5 is the left ear's, but bone 5 is the right forearm — the link id was
    taken for a bone id, so choosing the left ear moved the right arm."""
    window.set_puppet(load_puppet(PUPPETS / "teddy.xml"))
    dock = window.docks["connectionMatrixDock"]
    rig = window.puppet.rig
    dock.mouse_radio.click()
    choose(dock, 1, 3, 5)  # the index finger on "left ear: link 5"
    entries = dock.matrix().entries
    assert [(e.finger, e.target, e.connection) for e in entries] == [(1, 7, 3)]
    moved = moved_elements(window.puppet, dock.matrix(), 1)
    assert moved == {7}  # the left ear, nothing of the right forearm (bone 5)
    assert moved <= set(rig.connection_elements(3))
    choose(dock, 2, 2, 4)  # the middle finger on the right arm's last link: its forearm
    assert {e.target for e in dock.matrix().entries if e.finger == 2} == {5}
    moved = moved_elements(window.puppet, dock.matrix(), 2)
    assert moved and moved <= set(rig.connection_elements(2)) and 5 in moved
    assert sorted(t.element for t in MultiMouse(window.puppet, dock.matrix()).targets) == [5, 7]
    dock.hand_radio.click()  # hand in the puppet: rows are links of connections again
    assert {e.target for e in dock.matrix().entries} == {5, 4}


def test_performing_the_teddy_as_a_multi_mouse_moves_only_the_chosen_chain(window):
    """The same through the performance the live glove runs: the index finger opens from its
    rest pose and only the left ear (the chain chosen in the dock) turns."""
    from app.control.performance import Performance, PerformanceConfig
    from app.devices.frame import GloveFrame

    window.set_puppet(load_puppet(PUPPETS / "teddy.xml"))
    dock = window.docks["connectionMatrixDock"]
    dock.mouse_radio.click()
    choose(dock, 1, 3, 5)  # "left ear: link 5"
    perf = Performance(window.puppet, PerformanceConfig(collision=False), matrix=dock.matrix())
    first = None
    for n in range(90):
        index = 0.5 if n < 10 else max(0.05, 0.5 - 0.02 * (n - 10))  # straightens: opens
        bend = (0.5, index, 0.5, 0.5, 0.5)
        snap = perf.step(GloveFrame(t=n / 120, bend=bend, bend_norm=bend, calibrated=True))
        first = snap.element_transforms.copy() if first is None else first
    moved = {int(e) for e, a, b in zip(snap.element_ids, first, snap.element_transforms,
                                       strict=True) if not np.allclose(a, b, atol=1e-9)}
    assert moved == {7}
    ear = int(np.flatnonzero(snap.element_ids == 7)[0])
    assert np.abs(snap.element_transforms[ear] - first[ear]).max() > 0.05  # really turns
