"""Shared pieces of the docks: the dock base class and small helpers that give every control
its tooltip and status-bar hint in one call (a test walks all docks for missing tooltips)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget, QScrollArea, QVBoxLayout, QWidget

from app.widgets.session import StudioSession


def explain(widget: QWidget, tip: str) -> QWidget:
    """Tooltip and status-bar hint for a control (the same sentence)."""
    widget.setToolTip(tip)
    widget.setStatusTip(tip)
    return widget


class StudioDock(QDockWidget):
    """A dock with a scrollable body; subclasses fill ``self.body_layout``."""

    def __init__(self, object_name: str, title: str, session: StudioSession,
                 parent: QWidget | None = None) -> None:
        super().__init__(title, parent)
        self.setObjectName(object_name)  # saveState/restoreState find docks by it
        self.session = session
        self.setAllowedAreas(Qt.DockWidgetArea.AllDockWidgetAreas)
        body = QWidget(self)
        body.setObjectName(f"{object_name}Body")
        self.body_layout = QVBoxLayout(body)
        self.body_layout.setContentsMargins(6, 6, 6, 6)
        scroll = QScrollArea(self)
        scroll.setObjectName(f"{object_name}Scroll")
        scroll.setWidgetResizable(True)
        scroll.setFrameShape(QScrollArea.Shape.NoFrame)
        scroll.setWidget(body)
        self.setWidget(scroll)
        action = self.toggleViewAction()
        action.setObjectName(f"{object_name}ToggleAction")

    def describe_toggle(self, tip: str) -> None:
        """The View-menu action that shows and hides this dock."""
        action = self.toggleViewAction()
        action.setToolTip(tip)
        action.setStatusTip(tip)

    def finish(self) -> None:
        self.body_layout.addStretch(1)
