"""Edits: every change to a puppet document is an object that applies and reverts, so the
GUI's undo stack can wrap it (one gesture = one edit, a drag = one edit on release)."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Any

from app.model.events import Topic
from app.model.puppet import Puppet


class Edit:
    """Base class: ``apply`` then ``revert`` leaves the document exactly as it was."""

    text: str = "Edit"
    topic: Topic = Topic.RIG

    def apply(self, puppet: Puppet) -> None:
        self._do(puppet)
        puppet.notify(self.topic)

    def revert(self, puppet: Puppet) -> None:
        self._undo(puppet)
        puppet.notify(self.topic)

    def _do(self, puppet: Puppet) -> None:
        raise NotImplementedError

    def _undo(self, puppet: Puppet) -> None:
        raise NotImplementedError


@dataclass
class SetAttribute(Edit):
    """Set ``target.name = value`` on any object of the document (a bone, a link, the skin
    parameters...). The old value is remembered on first apply."""

    target: Any
    name: str
    value: Any
    topic: Topic = Topic.RIG
    text: str = ""
    _old: Any = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        self.text = self.text or f"Set {self.name.replace('_', ' ')}"

    def _do(self, puppet: Puppet) -> None:
        self._old = copy.deepcopy(getattr(self.target, self.name))
        setattr(self.target, self.name, copy.deepcopy(self.value))

    def _undo(self, puppet: Puppet) -> None:
        setattr(self.target, self.name, self._old)


@dataclass
class Replace(SetAttribute):
    """Set ``target.name = value`` keeping the very objects: redo puts back the same new
    object and undo the same old one (no copies), so other edits that hold a reference into
    either — a drag's :class:`Change` on a magnet's stopper — still apply and revert. For a
    sub-object a gesture makes or takes away (a new magnet, none)."""

    def __post_init__(self) -> None:
        self.text = self.text or f"Replace {self.name.replace('_', ' ')}"

    def _do(self, puppet: Puppet) -> None:
        self._old = getattr(self.target, self.name)
        setattr(self.target, self.name, self.value)


@dataclass
class Change(Edit):
    """``target.name`` goes from ``before`` to ``after``: the edit a finished drag pushes. The
    drag previews live by setting the value directly; on release this edit records the whole
    gesture as one undo step (its first apply only re-sets ``after``)."""

    target: Any
    name: str
    before: Any
    after: Any
    topic: Topic = Topic.RIG
    text: str = ""

    def __post_init__(self) -> None:
        self.text = self.text or f"Change {self.name.replace('_', ' ')}"

    def _do(self, puppet: Puppet) -> None:
        setattr(self.target, self.name, copy.deepcopy(self.after))

    def _undo(self, puppet: Puppet) -> None:
        setattr(self.target, self.name, copy.deepcopy(self.before))


@dataclass
class AddItem(Edit):
    """Add an item (bone, box, link, connection) to one of the rig's id-keyed tables."""

    table: str  # "bones" | "boxes" | "links" | "connections"
    item: Any
    text: str = ""

    def __post_init__(self) -> None:
        self.text = self.text or f"Add {self.table[:-1]}"
        self.topic = Topic(self.table[:-1] if self.table != "boxes" else "box")

    def _do(self, puppet: Puppet) -> None:
        items = getattr(puppet.rig, self.table)
        if self.item.id in items:
            raise ValueError(f"{self.table[:-1]} id {self.item.id} is already taken")
        items[self.item.id] = self.item

    def _undo(self, puppet: Puppet) -> None:
        del getattr(puppet.rig, self.table)[self.item.id]


@dataclass
class RemoveItem(Edit):
    """Remove an item by id; reverting puts the same object back."""

    table: str
    item_id: int
    text: str = ""
    _removed: Any = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        self.text = self.text or f"Remove {self.table[:-1]}"
        self.topic = Topic(self.table[:-1] if self.table != "boxes" else "box")

    def _do(self, puppet: Puppet) -> None:
        self._removed = getattr(puppet.rig, self.table).pop(self.item_id)

    def _undo(self, puppet: Puppet) -> None:
        getattr(puppet.rig, self.table)[self.item_id] = self._removed


@dataclass
class CompoundEdit(Edit):
    """Several edits as one undo step (e.g. linking two bones adds a link and extends a
    connection). Reverts in reverse order."""

    edits: list[Edit]
    text: str = "Edit"

    def apply(self, puppet: Puppet) -> None:
        for edit in self.edits:
            edit.apply(puppet)

    def revert(self, puppet: Puppet) -> None:
        for edit in reversed(self.edits):
            edit.revert(puppet)


class EditHistory:
    """A plain undo/redo history for headless use (scripts, tests); the GUI uses QUndoStack
    wrapping the same edit objects."""

    def __init__(self, puppet: Puppet) -> None:
        self.puppet = puppet
        self._done: list[Edit] = []
        self._undone: list[Edit] = []

    def push(self, edit: Edit) -> None:
        edit.apply(self.puppet)
        self._done.append(edit)
        self._undone.clear()

    def undo(self) -> bool:
        if not self._done:
            return False
        edit = self._done.pop()
        edit.revert(self.puppet)
        self._undone.append(edit)
        return True

    def redo(self) -> bool:
        if not self._undone:
            return False
        edit = self._undone.pop()
        edit.apply(self.puppet)
        self._done.append(edit)
        return True
