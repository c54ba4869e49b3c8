"""The editing session: undo steps, the modified flag from the undo stack, selection."""

from __future__ import annotations

import numpy as np
from conftest import PUPPETS

from app.model.edits import AddItem, Change
from app.model.io.puppet_xml import load_puppet
from app.model.rig import Bone
from app.widgets.session import EditMode, StudioSession


def test_edits_are_undo_steps_and_drive_the_modified_flag(qtbot) -> None:
    session = StudioSession()
    flags: list[bool] = []
    topics: list[str] = []
    session.modified_changed.connect(flags.append)
    session.document_changed.connect(topics.append)
    session.push(AddItem("bones", Bone(id=0, tail=np.zeros(3), end=np.ones(3))))
    assert session.is_modified and flags == [True] and topics == ["bone"]
    session.undo_stack.undo()
    assert not session.puppet.rig.bones and not session.is_modified and flags == [True, False]
    session.undo_stack.redo()
    session.mark_saved()
    assert not session.is_modified


def test_a_gesture_of_several_edits_is_one_undo_step(qtbot) -> None:
    session = StudioSession()
    session.begin_gesture("Draw two bones")
    session.push(AddItem("bones", Bone(id=0, tail=np.zeros(3), end=np.ones(3))))
    bone = Bone(id=1, tail=np.ones(3), end=np.full(3, 2.0))
    session.push(AddItem("bones", bone))
    session.push(Change(bone, "end", before=bone.end.copy(), after=np.full(3, 3.0)))
    session.end_gesture()
    assert session.undo_stack.count() == 1
    session.undo_stack.undo()
    assert not session.puppet.rig.bones


def test_opening_a_puppet_resets_history_and_picks_a_connection(qtbot) -> None:
    session = StudioSession()
    session.push(AddItem("bones", Bone(id=0, tail=np.zeros(3), end=np.ones(3))))
    session.set_mode(EditMode.KINEMATIC)
    frog = load_puppet(PUPPETS / "frog.xml")
    with qtbot.waitSignal(session.puppet_replaced):
        session.set_puppet(frog)
    assert session.undo_stack.count() == 0 and not session.is_modified
    assert session.active_connection in frog.rig.connections
    lower = max(frog.rig.connections)
    element = frog.rig.connection_elements(lower)[-1]
    session.select_element(element)
    assert session.active_connection == lower
