"""The connection matrix: finger → element or effector, with gain, inversion and mode."""

from __future__ import annotations

import pytest

from app.control.connection_matrix import (
    ConnectionMatrix,
    DriveMode,
    MatrixEntry,
    TargetKind,
)
from app.devices.frame import GloveFrame, Valid
from app.model.hand import FINGER_MODES, FingerObject


def test_drive_values_follow_gain_invert_and_mode() -> None:
    m = ConnectionMatrix()
    m.set(MatrixEntry(1, TargetKind.ELEMENT, target=3, connection=0, gain=2.0))
    m.set(MatrixEntry(0, TargetKind.ELEMENT, target=4, connection=0, invert=True,
                      mode=DriveMode.ABSOLUTE))
    m.set(MatrixEntry(2, TargetKind.EFFECTOR, target=7))
    m.set(MatrixEntry(3, TargetKind.EFFECTOR, target=-1))  # drives nothing
    frame = GloveFrame(t=0, bend=(0.0,) * 5, bend_norm=(0.25, 0.9, 0.5, 1.0, 0.0),
                       valid=Valid.BENDS & ~Valid.MIDDLE)
    drives = {e.target: v for e, v in m.drives(frame, rest=(0.0, 0.4, 0.0, 0.0, 0.0))}
    assert drives == pytest.approx({3: 1.0, 4: 0.75})  # effector 7: middle finger invalid
    assert [e.target for e in m.targets(TargetKind.EFFECTOR)] == [7]
    m.set(MatrixEntry(1, TargetKind.ELEMENT, target=3, connection=0, gain=-1.0))
    assert len(m.for_finger(1)) == 1 and m.for_finger(1)[0].gain == -1.0


def test_the_matrix_is_a_view_of_the_puppets_fingers_and_round_trips_to_dict() -> None:
    """The puppet's finger objects are the one home of its finger connections: the matrix
    reads them on every use, so an edit of the document is what it says next."""
    import dataclasses

    from app.model.puppet import Puppet
    from app.model.rig import Connection, Link, Rig

    objects = [FingerObject(0, 2, 1, True), FingerObject(1), FingerObject(2, 5, 1, False),
               FingerObject(3), FingerObject(4, 2, 0, True)]
    # links 2 and 5 lead to bones 12 and 15: a row names a link, an effector a bone
    rig = Rig(links={2: Link(2, 11, 12, (0.0, 0.0, 0.0)), 5: Link(5, 12, 15, (0.0, 0.0, 0.0))},
              connections={0: Connection(0, [2]), 1: Connection(1, [2, 5])})
    puppet = Puppet(rig=rig, fingers=objects)
    m = ConnectionMatrix.of(puppet)
    assert [(e.finger, e.target, e.connection, e.active) for e in m.entries] == [
        (0, 2, 1, True), (2, 5, 1, False), (4, 2, 0, True)]
    tuned = [FingerObject(0, 2, 1, True, gain=-2.0, invert=True, mode="rate"), *objects[1:]]
    puppet.fingers = tuned  # an undo step of the dock replaces the list
    entry = m.for_finger(0)[0]
    assert (entry.gain, entry.invert, entry.mode) == (-2.0, True, DriveMode.RATE)
    # aimed at effectors (the multi-mouse switch), and over a thread's copy of the puppet
    effectors = ConnectionMatrix.of(puppet, TargetKind.EFFECTOR)
    assert {e.kind for e in effectors.entries} == {TargetKind.EFFECTOR}
    assert [(e.finger, e.target) for e in effectors.entries] == [(0, 12), (2, 15), (4, 12)]
    copy = dataclasses.replace(puppet, fingers=[dataclasses.replace(o) for o in tuned])
    moved = effectors.rebound(copy)
    copy.fingers[4] = FingerObject(4)
    assert [e.finger for e in moved.entries] == [0, 2]
    assert [e.finger for e in effectors.entries] == [0, 2, 4]  # the original is untouched
    # extra entries the document has no slot for sit beside the puppet's
    m.set(MatrixEntry(3, TargetKind.EFFECTOR, 9, gain=0.5, invert=True, mode=DriveMode.RATE))
    assert [e.finger for e in m.entries] == [0, 2, 4, 3]
    assert ConnectionMatrix.from_dict(m.to_dict()) == m
    assert tuple(m.value for m in DriveMode) == FINGER_MODES
    with pytest.raises(ValueError, match="entry 1"):
        ConnectionMatrix.from_dict({"entries": [{"finger": "sixth"}]})
    with pytest.raises(ValueError):
        MatrixEntry(5)
