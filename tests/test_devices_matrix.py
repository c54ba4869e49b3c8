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


def test_round_trips_to_finger_objects_and_dict() -> None:
    objects = [FingerObject(0, 2, 1, True), FingerObject(1), FingerObject(2, 5, 1, False),
               FingerObject(3), FingerObject(4, 2, 0, True)]
    m = ConnectionMatrix.from_finger_objects(objects)
    assert m.to_finger_objects() == objects
    m.set(MatrixEntry(3, TargetKind.EFFECTOR, 9, gain=0.5, invert=True, mode=DriveMode.RATE))
    assert ConnectionMatrix.from_dict(m.to_dict()) == m
    tuned = [FingerObject(0, 2, 1, True, gain=-2.0, invert=True, mode="rate"), *objects[1:]]
    entry = ConnectionMatrix.from_finger_objects(tuned).for_finger(0)[0]
    assert (entry.gain, entry.invert, entry.mode) == (-2.0, True, DriveMode.RATE)
    assert ConnectionMatrix.from_finger_objects(tuned).to_finger_objects() == tuned
    assert tuple(m.value for m in DriveMode) == FINGER_MODES
    with pytest.raises(ValueError, match="entry 1"):
        ConnectionMatrix.from_dict({"entries": [{"finger": "sixth"}]})
    with pytest.raises(ValueError):
        MatrixEntry(5)
