"""The undo stack adapter: every document edit (``app.model.edits.Edit``) becomes one
QUndoCommand, so Edit → Undo/Redo, the modified flag (``cleanChanged``) and macros (one
gesture = one step) come from Qt's QUndoStack while the edits themselves stay Qt-free."""

from __future__ import annotations

from PySide6.QtCore import QT_TRANSLATE_NOOP, QCoreApplication
from PySide6.QtGui import QUndoCommand, QUndoStack

from app.model.edits import Edit
from app.model.puppet import Puppet

# The names the gestures and docks give their edits (``Edit.text``, Qt-free English): Edit →
# Undo / Redo shows them, so they are listed here for the translation catalogue and
# translated when the step is recorded. A name not listed shows in English.
UNDO_TEXTS = (
    QT_TRANSLATE_NOOP("EditCommand", "New bone"),
    QT_TRANSLATE_NOOP("EditCommand", "New box"),
    QT_TRANSLATE_NOOP("EditCommand", "Link bones"),
    QT_TRANSLATE_NOOP("EditCommand", "Delete bone"),
    QT_TRANSLATE_NOOP("EditCommand", "Delete box"),
    QT_TRANSLATE_NOOP("EditCommand", "Delete link"),
    QT_TRANSLATE_NOOP("EditCommand", "Cut"),
    QT_TRANSLATE_NOOP("EditCommand", "Move effector"),
    QT_TRANSLATE_NOOP("EditCommand", "Rotate link"),
    QT_TRANSLATE_NOOP("EditCommand", "Resize influence region"),
    QT_TRANSLATE_NOOP("EditCommand", "Change link range"),
    QT_TRANSLATE_NOOP("EditCommand", "Orient link cone"),
    QT_TRANSLATE_NOOP("EditCommand", "Open link cone"),
    QT_TRANSLATE_NOOP("EditCommand", "Move magnet"),
    QT_TRANSLATE_NOOP("EditCommand", "Place rotation point"),
    QT_TRANSLATE_NOOP("EditCommand", "Move rotation point"),
    QT_TRANSLATE_NOOP("EditCommand", "Connect finger"),
    QT_TRANSLATE_NOOP("EditCommand", "Switch rotation axis"),
    QT_TRANSLATE_NOOP("EditCommand", "Set working range"),
    QT_TRANSLATE_NOOP("EditCommand", "Set end effector"),
    QT_TRANSLATE_NOOP("EditCommand", "Set link type"),
    QT_TRANSLATE_NOOP("EditCommand", "Apply constraints"),
    QT_TRANSLATE_NOOP("EditCommand", "Change link stiffness"),
    QT_TRANSLATE_NOOP("EditCommand", "Reset skin parameters"),
    # Link Options (translation, cone and twist, influence region, magnets)
    QT_TRANSLATE_NOOP("EditCommand", "Set translation range"),
    QT_TRANSLATE_NOOP("EditCommand", "Add cone limit"),
    QT_TRANSLATE_NOOP("EditCommand", "Remove cone limit"),
    QT_TRANSLATE_NOOP("EditCommand", "Set cone angle"),
    QT_TRANSLATE_NOOP("EditCommand", "Turn cone axis"),
    QT_TRANSLATE_NOOP("EditCommand", "Aim cone axis"),
    QT_TRANSLATE_NOOP("EditCommand", "Set twist range"),
    QT_TRANSLATE_NOOP("EditCommand", "Set region exponent"),
    QT_TRANSLATE_NOOP("EditCommand", "Turn influence region"),
    QT_TRANSLATE_NOOP("EditCommand", "Add motion stoppers"),
    QT_TRANSLATE_NOOP("EditCommand", "Remove motion stoppers"),
    QT_TRANSLATE_NOOP("EditCommand", "Set magnet stopper"),
    QT_TRANSLATE_NOOP("EditCommand", "Set magnet strength"),
    QT_TRANSLATE_NOOP("EditCommand", "Set magnet reach"),
    QT_TRANSLATE_NOOP("EditCommand", "Copy motion stoppers"),
    # Connection Matrix (the hand's settings)
    QT_TRANSLATE_NOOP("EditCommand", "Set yaw gain"),
    QT_TRANSLATE_NOOP("EditCommand", "Set smoothing sigma"),
    QT_TRANSLATE_NOOP("EditCommand", "Set latex resistance"),
    QT_TRANSLATE_NOOP("EditCommand", "Set bend rate"),
)


class EditCommand(QUndoCommand):
    """One edit of one puppet. ``redo`` applies it (Qt calls it on push), ``undo`` reverts."""

    def __init__(self, puppet: Puppet, edit: Edit) -> None:
        super().__init__(QCoreApplication.translate("EditCommand", edit.text))
        self.puppet = puppet
        self.edit = edit

    def redo(self) -> None:
        self.edit.apply(self.puppet)

    def undo(self) -> None:
        self.edit.revert(self.puppet)


def push_edit(stack: QUndoStack, puppet: Puppet, edit: Edit) -> None:
    """Apply ``edit`` and record it as one undo step."""
    stack.push(EditCommand(puppet, edit))
