"""The mouth-puppet assistant in the window (issue 12): click the two mouth corners (and, if
wanted, the hinge) in the front view; the proposed rig appears in every view; Accept makes it
one undo step, Start over or Cancel leaves the puppet as it was.

While the dialog is open, clicks in the front view are the assistant's (they do not select or
pan); the proposal is shown by applying its edit directly and taken back before the accepted
edit goes onto the undo stack, so the stack only ever holds the one accepted step."""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QEvent, QObject, QPointF, Qt, Signal
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import (
    QCheckBox,
    QDialog,
    QDialogButtonBox,
    QLabel,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from app.model.edits import Edit
from app.solver.mouth_assistant import MouthAssistantError, MouthProposal, propose_mouth
from app.widgets.scene import picking
from app.widgets.scene.editor_viewport import SceneViewport
from app.widgets.session import StudioSession

CLICK_PIXELS = 4.0  # a press and release closer than this is a click, not a drag


class MouthAssistantDialog(QDialog):
    """Non-modal: the artist keeps the front view in reach while clicking."""

    accepted_rig = Signal(str)  # the summary line of the accepted rig (for the status bar)

    def __init__(self, session: StudioSession, front_view: SceneViewport,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("mouthAssistantDialog")
        self.setWindowTitle(self.tr("Mouth Puppet Assistant"))
        self.setModal(False)
        self.setMinimumWidth(460)
        self.session = session
        self.view = front_view
        self.picks: list[np.ndarray] = []
        self.proposal: MouthProposal | None = None
        self._preview: Edit | None = None
        self._press: QPointF | None = None

        layout = QVBoxLayout(self)
        self.step_label = QLabel(self)
        self.step_label.setObjectName("mouthAssistantStep")
        self.step_label.setWordWrap(True)
        self.step_label.setToolTip(self.tr("What to click next in the front view"))
        layout.addWidget(self.step_label)
        self.hinge_box = QCheckBox(self.tr("I will also click the hinge"), self)
        self.hinge_box.setObjectName("mouthAssistantHinge")
        self.hinge_box.setToolTip(self.tr(
            "After the corners, click where the jaws should hinge (the wrist of the hand "
            "inside); without it the hinge goes behind and a little below the mouth"))
        self.hinge_box.toggled.connect(self._on_hinge_toggled)
        layout.addWidget(self.hinge_box)
        self.summary_label = QLabel(self)
        self.summary_label.setObjectName("mouthAssistantSummary")
        self.summary_label.setWordWrap(True)
        self.summary_label.setToolTip(self.tr("The proposed rig, shown in the views"))
        layout.addWidget(self.summary_label)
        buttons = QDialogButtonBox(self)
        self.accept_button = buttons.addButton(self.tr("Accept"),
                                               QDialogButtonBox.ButtonRole.AcceptRole)
        self.accept_button.setObjectName("mouthAssistantAccept")
        self.accept_button.setToolTip(self.tr(
            "Add the proposed jaws, magnets, fingertips and finger connections as one undo "
            "step"))
        self.restart_button = QPushButton(self.tr("Start Over"), self)
        self.restart_button.setObjectName("mouthAssistantRestart")
        self.restart_button.setToolTip(self.tr("Forget the clicks and the proposal"))
        buttons.addButton(self.restart_button, QDialogButtonBox.ButtonRole.ResetRole)
        cancel = buttons.addButton(QDialogButtonBox.StandardButton.Cancel)
        cancel.setToolTip(self.tr("Close the assistant and leave the puppet as it was"))
        self.accept_button.clicked.connect(self.accept_proposal)
        self.restart_button.clicked.connect(self.start_over)
        cancel.clicked.connect(self.reject)
        layout.addWidget(buttons)
        self.view.installEventFilter(self)
        session.puppet_replaced.connect(self._on_puppet_replaced)
        self._refresh()

    def _on_puppet_replaced(self) -> None:
        """Another puppet was opened: the preview belonged to the old one."""
        self._preview = None
        self.proposal = None
        self.reject()

    # --- steps ------------------------------------------------------------------------------
    @property
    def wanted(self) -> int:
        return 3 if self.hinge_box.isChecked() else 2

    def _refresh(self) -> None:
        n = len(self.picks)
        texts = [self.tr("Step 1: click the left corner of the mouth in the front view."),
                 self.tr("Step 2: click the right corner of the mouth in the front view."),
                 self.tr("Step 3: click the hinge (where the jaws turn) in the front view.")]
        if n < self.wanted:
            self.step_label.setText(texts[n])
        else:
            self.step_label.setText(self.tr(
                "The proposal is shown in the views. Accept adds it as one undo step."))
        self.accept_button.setEnabled(self.proposal is not None)
        self.restart_button.setEnabled(bool(self.picks))
        self.adjustSize()  # the wrapped texts change length: show them whole

    def _on_hinge_toggled(self, _checked: bool) -> None:
        self.picks = self.picks[:2]
        self._propose()

    def add_pick(self, point: np.ndarray) -> None:
        """One click's 3D point (corner, corner, hinge)."""
        if len(self.picks) >= self.wanted:
            return
        self.picks.append(np.asarray(point, dtype=np.float64))
        self._propose()

    def _propose(self) -> None:
        self._drop_preview()
        self.proposal = None
        if len(self.picks) >= self.wanted:
            hinge = self.picks[2] if self.wanted == 3 else None
            try:
                self.proposal = propose_mouth(self.session.puppet, self.picks[0], self.picks[1],
                                              hinge)
            except MouthAssistantError as error:
                self.summary_label.setText(str(error))
                self.picks = []
            else:
                self._preview = self.proposal.edit(self.session.puppet)
                self._preview.apply(self.session.puppet)
                notes = " ".join(self.proposal.notes)
                self.summary_label.setText(self.proposal.summary() + (f". {notes}" if notes
                                                                      else "."))
        elif self.picks:
            names = [self.tr("left corner"), self.tr("right corner"), self.tr("hinge")]
            where = "; ".join(
                self.tr("{0} at ({1:.3g}, {2:.3g}, {3:.3g})").format(names[i], *p)
                for i, p in enumerate(self.picks))
            self.summary_label.setText(self.tr("{0} of {1} points picked: {2}.").format(
                len(self.picks), self.wanted, where))
        else:
            self.summary_label.setText("")
        self._refresh()

    def _drop_preview(self) -> None:
        if self._preview is not None:
            self._preview.revert(self.session.puppet)
            self._preview = None

    def start_over(self) -> None:
        self.picks = []
        self._propose()

    def accept_proposal(self) -> None:
        if self.proposal is None or self._preview is None:
            return
        edit, summary = self._preview, self.proposal.summary()
        self._drop_preview()
        self.session.push(edit)  # applies it again, as the one undo step
        self.proposal = None
        self.picks = []
        self.accepted_rig.emit(summary)
        self.accept()

    def done(self, result: int) -> None:  # noqa: D401 (Qt override: every way of closing)
        self._drop_preview()
        self.view.removeEventFilter(self)
        super().done(result)

    # --- clicks in the front view -----------------------------------------------------------
    def pick_at(self, x: float, y: float) -> np.ndarray | None:
        """The hull point under the front-view pixel: where the ray enters the hull for a
        corner (the lips' surface), the middle of entry and exit for the hinge (inside)."""
        hull = self.session.puppet.hull
        if hull is None:
            return None
        ray = self.view.ray_at(x, y)
        ts = picking.ray_triangles(ray, hull.vertices, hull.faces)
        if ts.size == 0:
            return None
        t = ts[0] if len(self.picks) < 2 else 0.5 * (ts[0] + ts[-1])
        return ray.at(float(t))

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802
        if watched is not self.view or not self.isVisible():
            return False
        if not isinstance(event, QMouseEvent) or event.button() != Qt.MouseButton.LeftButton:
            return False
        if event.type() == QEvent.Type.MouseButtonPress:
            self._press = event.position()
            return True  # the assistant's click: no selecting, no panning
        if event.type() == QEvent.Type.MouseButtonRelease and self._press is not None:
            pos, start = event.position(), self._press
            self._press = None
            if math.hypot(pos.x() - start.x(), pos.y() - start.y()) < CLICK_PIXELS:
                point = self.pick_at(pos.x(), pos.y())
                if point is None:
                    self.summary_label.setText(self.tr(
                        "That click missed the puppet: click on the mouth"))
                else:
                    self.add_pick(point)
            return True
        return False
