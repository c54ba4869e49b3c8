"""The editing session: the open puppet plus what the studio is doing with it — the undo
stack, the selection, the active connection (drawn blue), the editing mode and which layers
are shown. Every view and dock reads it and sends edits through :meth:`StudioSession.push`;
none of them talks to another directly.

Document events (psygnal, synchronous) are re-emitted as the Qt signal ``document_changed``
so views can connect with Qt semantics (queued across threads)."""

from __future__ import annotations

import enum

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoStack

from app.model.edits import Edit
from app.model.puppet import Puppet
from app.widgets.undo import push_edit


class EditMode(enum.Enum):
    """THESIS §8 Action menu: editing the rig, Animation Mode (moves go to the puppet), and
    Kinematic Animation (effector moves drive the whole chain by CCD)."""

    EDIT = "edit"
    ANIMATION = "animation"
    KINEMATIC = "kinematic"


class StructureMode(enum.Enum):
    """After loading a puppet the artist chooses boxes or a skeleton (THESIS §8)."""

    SKELETON = "skeleton"
    BOXES = "boxes"


LAYERS = {  # Options → Puppet Visualization: layer name → shown by default
    "hull": True,
    "wireframe": False,
    "inner_points": False,
    "bound_points": False,  # the inner layer only when asked for (View menu)
    "bones": True,
    "influence": True,
    "boxes": True,
    "ranges": True,
    "magnets": True,
    "hand": True,
    # the main view shows the final puppet for framing the shot (THESIS §8); the rig layers
    # are drawn in the editing views, and in the main view only when the artist asks
    "rig_in_main_view": False,
}


class StudioSession(QObject):
    puppet_replaced = Signal()  # a different document is open
    document_changed = Signal(str)  # topic of the edit (see app.model.events)
    selection_changed = Signal()
    active_connection_changed = Signal(object)  # connection id or None
    mode_changed = Signal(object)  # EditMode
    structure_mode_changed = Signal(object)  # StructureMode
    layer_toggled = Signal(str, bool)
    modified_changed = Signal(bool)
    pose_changed = Signal()  # the rig's joint state (kinematic drag, Rotate Link, undo)

    def __init__(self, puppet: Puppet | None = None, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.undo_stack = QUndoStack(self)
        self.undo_stack.setObjectName("undoStack")
        # a bound slot, not a lambda: Qt drops it when the session goes, so the stack's last
        # cleanChanged during teardown does not reach a deleted session
        self.undo_stack.cleanChanged.connect(self._on_clean_changed)
        self.puppet = puppet if puppet is not None else Puppet()
        self.selected_element: int | None = None
        self.selected_link: int | None = None
        self.active_connection: int | None = None
        self.mode = EditMode.EDIT
        self.structure_mode = StructureMode.SKELETON
        self.layers = dict(LAYERS)
        # the current rig pose (app.solver.kinematics.JointState), None = rest; an undoable
        # document-level value: a kinematic drag pushes Change(session, "pose", before, after)
        self._pose = None
        self.puppet.events.changed.connect(self._on_puppet_changed)

    # --- the document -------------------------------------------------------------------
    def set_puppet(self, puppet: Puppet) -> None:
        """Open ``puppet``: a fresh history, nothing selected, unmodified."""
        self.puppet.events.changed.disconnect(self._on_puppet_changed)
        self.puppet = puppet
        self.puppet.events.changed.connect(self._on_puppet_changed)
        self.undo_stack.clear()
        self.undo_stack.setClean()
        self.selected_element = self.selected_link = None
        self._pose = None
        self.active_connection = min(puppet.rig.connections, default=None)
        self.puppet_replaced.emit()
        self.selection_changed.emit()
        self.active_connection_changed.emit(self.active_connection)

    def push(self, edit: Edit) -> None:
        """Apply an edit as one undo step."""
        push_edit(self.undo_stack, self.puppet, edit)

    def begin_gesture(self, text: str) -> None:
        """Group the edits of one gesture (e.g. Shift-link = add link + extend connection)."""
        self.undo_stack.beginMacro(text)

    def end_gesture(self) -> None:
        self.undo_stack.endMacro()

    @property
    def pose(self):
        """The rig's joint state (a ``JointState``), or None for the rest pose."""
        return self._pose

    @pose.setter
    def pose(self, state) -> None:
        self._pose = state
        self.pose_changed.emit()

    @property
    def is_modified(self) -> bool:
        return not self.undo_stack.isClean()

    def mark_saved(self) -> None:
        self.undo_stack.setClean()

    def _on_clean_changed(self, clean: bool) -> None:
        self.modified_changed.emit(not clean)

    def _on_puppet_changed(self, topic: str) -> None:
        self.document_changed.emit(topic)

    # --- selection and modes ------------------------------------------------------------
    def select_element(self, element_id: int | None) -> None:
        if element_id == self.selected_element:
            return
        self.selected_element = element_id
        self.selected_link = None
        if element_id is not None:
            for cid, conn in self.puppet.rig.connections.items():
                if element_id in self.puppet.rig.connection_elements(cid) and conn.links:
                    self.set_active_connection(cid)
                    break
        self.selection_changed.emit()

    def select_link(self, link_id: int | None) -> None:
        if link_id == self.selected_link:
            return
        self.selected_link = link_id
        self.selection_changed.emit()

    def set_active_connection(self, connection_id: int | None) -> None:
        if connection_id == self.active_connection:
            return
        self.active_connection = connection_id
        self.active_connection_changed.emit(connection_id)

    def set_mode(self, mode: EditMode) -> None:
        if mode is not self.mode:
            self.mode = mode
            self.mode_changed.emit(mode)

    def set_structure_mode(self, mode: StructureMode) -> None:
        if mode is not self.structure_mode:
            self.structure_mode = mode
            self.structure_mode_changed.emit(mode)

    def set_layer(self, name: str, shown: bool) -> None:
        if name not in self.layers:
            raise KeyError(f"no layer called {name!r}; layers: {', '.join(self.layers)}")
        if self.layers[name] != shown:
            self.layers[name] = shown
            self.layer_toggled.emit(name, shown)
