"""The Expressions palette (THESIS fig. 3.10): the puppet's mouth presets — Normal, Happy,
Sad, Funny — called up with a click or Ctrl+1..9 while performing. An expression stays until
"Normal" or "Live Glove" (Ctrl+0) gives the mouth back to the glove."""

from __future__ import annotations

from PySide6.QtCore import Signal
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QGridLayout, QPushButton, QWidget

from app.model.events import Topic
from app.model.expressions import ExpressionPreset
from app.widgets.docks.common import StudioDock, explain
from app.widgets.session import StudioSession


class ExpressionsDock(StudioDock):
    expression_chosen = Signal(object)  # ExpressionPreset, or None: back to the live glove

    def __init__(self, session: StudioSession, parent: QWidget | None = None) -> None:
        super().__init__("expressionsDock", self.tr("Expressions"), session, parent)
        self.describe_toggle(self.tr("Show or hide the palette of mouth expressions"))
        self.buttons: list[QPushButton] = []
        self._grid = QGridLayout()
        self.body_layout.addLayout(self._grid)
        self.release_button = explain(
            QPushButton(self.tr("Live Glove"), self),
            self.tr("Release the expression: the glove drives the mouth again"))
        self.release_button.setObjectName("releaseExpressionButton")
        self.release_button.setShortcut(QKeySequence("Ctrl+0"))
        self.release_button.clicked.connect(lambda: self.expression_chosen.emit(None))
        self.body_layout.addWidget(self.release_button)
        self.finish()
        session.puppet_replaced.connect(self.refresh)
        session.document_changed.connect(
            lambda topic: self.refresh() if topic == Topic.EXPRESSIONS else None)
        self.refresh()

    def refresh(self) -> None:
        for button in self.buttons:
            self._grid.removeWidget(button)
            button.deleteLater()
        self.buttons = []
        for index, preset in enumerate(self.session.puppet.expressions):
            button = QPushButton(preset.name, self)
            button.setObjectName(f"expression{index}Button")
            bends = " · ".join(f"{b:.2f}" for b in preset.bends)
            explain(button, self.tr("Call up the “{0}” mouth (finger bends {1})")
                    .format(preset.name, bends))
            if index < 9:
                button.setShortcut(QKeySequence(f"Ctrl+{index + 1}"))
            button.clicked.connect(lambda _=False, p=preset: self.choose(p))
            self._grid.addWidget(button, index // 2, index % 2)
            self.buttons.append(button)

    def choose(self, preset: ExpressionPreset) -> None:
        self.expression_chosen.emit(preset)
