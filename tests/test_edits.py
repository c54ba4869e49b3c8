"""Edits apply and revert exactly, and tell observers what changed."""

from __future__ import annotations

import numpy as np

from app.model.edits import AddItem, CompoundEdit, EditHistory, RemoveItem, SetAttribute
from app.model.puppet import Puppet
from app.model.rig import Bone, Link


def _bone(i: int) -> Bone:
    return Bone(id=i, tail=np.array([0.0, i, 0.0]), end=np.array([0.0, i + 1.0, 0.0]))


def test_add_link_bones_as_one_step_undoes_and_redoes() -> None:
    puppet = Puppet()
    topics: list[str] = []
    puppet.events.changed.connect(topics.append)
    history = EditHistory(puppet)
    gesture = CompoundEdit(
        [AddItem("bones", _bone(0)), AddItem("bones", _bone(1)),
         AddItem("links", Link(id=1, parent=0, child=1, pivot=np.array([0.0, 1.0, 0.0])))],
        text="Link bones",
    )
    history.push(gesture)
    assert set(puppet.rig.bones) == {0, 1} and 1 in puppet.rig.links
    assert topics == ["bone", "bone", "link"]
    assert history.undo()
    assert not puppet.rig.bones and not puppet.rig.links
    assert history.redo()
    assert puppet.rig.links[1].child == 1
    assert not history.redo()


def test_set_attribute_restores_old_value_even_for_arrays() -> None:
    puppet = Puppet()
    bone = _bone(0)
    puppet.rig.bones[0] = bone
    history = EditHistory(puppet)
    history.push(SetAttribute(bone, "end", np.array([5.0, 5.0, 5.0])))
    assert bone.length > 5
    history.undo()
    np.testing.assert_array_equal(bone.end, [0.0, 1.0, 0.0])


def test_remove_then_undo_returns_the_same_object() -> None:
    puppet = Puppet()
    bone = _bone(3)
    puppet.rig.bones[3] = bone
    history = EditHistory(puppet)
    history.push(RemoveItem("bones", 3))
    assert 3 not in puppet.rig.bones
    history.undo()
    assert puppet.rig.bones[3] is bone


def test_adding_a_taken_id_is_refused() -> None:
    puppet = Puppet()
    puppet.rig.bones[0] = _bone(0)
    try:
        EditHistory(puppet).push(AddItem("bones", _bone(0)))
    except ValueError as exc:
        assert "already taken" in str(exc)
    else:
        raise AssertionError("duplicate id accepted")


def test_a_finished_drag_is_one_step_back_to_where_it_started() -> None:
    from app.model.edits import Change

    puppet = Puppet()
    bone = _bone(0)
    puppet.rig.bones[0] = bone
    start = bone.end.copy()
    for step in range(1, 6):  # the live preview of a drag: no history involved
        bone.end = start + step * 0.1
    history = EditHistory(puppet)
    history.push(Change(bone, "end", before=start, after=bone.end.copy()))
    np.testing.assert_allclose(bone.end, start + 0.5)
    history.undo()
    np.testing.assert_array_equal(bone.end, start)
    history.redo()
    np.testing.assert_allclose(bone.end, start + 0.5)
