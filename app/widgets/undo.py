"""The undo stack adapter: every document edit (``app.model.edits.Edit``) becomes one
QUndoCommand, so Edit → Undo/Redo, the modified flag (``cleanChanged``) and macros (one
gesture = one step) come from Qt's QUndoStack while the edits themselves stay Qt-free."""

from __future__ import annotations

from PySide6.QtGui import QUndoCommand, QUndoStack

from app.model.edits import Edit
from app.model.puppet import Puppet


class EditCommand(QUndoCommand):
    """One edit of one puppet. ``redo`` applies it (Qt calls it on push), ``undo`` reverts."""

    def __init__(self, puppet: Puppet, edit: Edit) -> None:
        super().__init__(edit.text)
        self.puppet = puppet
        self.edit = edit

    def redo(self) -> None:
        self.edit.apply(self.puppet)

    def undo(self) -> None:
        self.edit.revert(self.puppet)


def push_edit(stack: QUndoStack, puppet: Puppet, edit: Edit) -> None:
    """Apply ``edit`` and record it as one undo step."""
    stack.push(EditCommand(puppet, edit))
