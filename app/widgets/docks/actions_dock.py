"""Actions (THESIS §8, fig. 8.6): the rotation switch and working range (which of the current
effector's rotation axes are free, its DOF, how far it may turn per step); Animation Mode
(moves go to the puppet); Kinematic Animation (effector moves drive the chain by CCD)."""

from __future__ import annotations

import math

from PySide6.QtWidgets import (
    QButtonGroup,
    QCheckBox,
    QDoubleSpinBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QRadioButton,
    QVBoxLayout,
    QWidget,
)

from app.model.edits import SetAttribute
from app.model.events import Topic
from app.widgets.docks.common import StudioDock, explain
from app.widgets.docks.link_options_dock import current_link
from app.widgets.session import EditMode, StudioSession


class ActionsDock(StudioDock):
    def __init__(self, session: StudioSession, parent: QWidget | None = None) -> None:
        super().__init__("actionsDock", self.tr("Actions"), session, parent)
        self.describe_toggle(self.tr("Show or hide the animation modes and rotation switch"))
        self._build()
        session.mode_changed.connect(self._on_mode_changed)
        for signal in (session.selection_changed, session.puppet_replaced):
            signal.connect(self.refresh)
        session.active_connection_changed.connect(lambda _cid: self.refresh())
        session.document_changed.connect(lambda topic: self.refresh())
        self.refresh()

    def _build(self) -> None:
        modes = QGroupBox(self.tr("Mode"), self)
        explain(modes, self.tr("What a drag in the viewports does"))
        column = QVBoxLayout(modes)
        group = QButtonGroup(self)
        self.mode_radios: dict[EditMode, QRadioButton] = {}
        for mode, text, tip in (
            (EditMode.EDIT, self.tr("Edit Rig"),
             self.tr("Drags edit bones, handles and ranges")),
            (EditMode.ANIMATION, self.tr("Animation Mode"),
             self.tr("Moves go to the puppet: drag a part to pose it")),
            (EditMode.KINEMATIC, self.tr("Kinematic Animation"),
             self.tr("Drag an end effector and the whole chain follows (CCD)")),
        ):
            radio = explain(QRadioButton(text, modes), tip)
            radio.setObjectName(f"{mode.value}ModeRadio")
            radio.clicked.connect(lambda _=False, m=mode: self.session.set_mode(m))
            group.addButton(radio)
            column.addWidget(radio)
            self.mode_radios[mode] = radio
        self.mode_radios[self.session.mode].setChecked(True)
        self.body_layout.addWidget(modes)

        switch = QGroupBox(self.tr("Rotation switch"), self)
        explain(switch, self.tr("The rotation axes of the current effector's joint"))
        form = QFormLayout(switch)
        axes = QHBoxLayout()
        self.axis_checks: list[QCheckBox] = []
        for index, axis in enumerate("XYZ"):
            check = explain(QCheckBox(axis, switch),
                            self.tr("Let the joint turn about its {0} axis").format(axis))
            check.setObjectName(f"switch{axis}Check")
            check.clicked.connect(lambda _=False, i=index: self._on_axis(i))
            axes.addWidget(check)
            self.axis_checks.append(check)
        form.addRow(self.tr("Axes"), axes)
        self.dof_label = explain(QLabel(switch), self.tr("Degrees of freedom of the joint"))
        self.dof_label.setObjectName("dofLabel")
        form.addRow(self.tr("DOF"), self.dof_label)
        self.working_range_spin = explain(
            QDoubleSpinBox(switch),
            self.tr("Working range: the most the joint turns in one solver step"))
        self.working_range_spin.setObjectName("workingRangeSpin")
        self.working_range_spin.setRange(1.0, 180.0)
        self.working_range_spin.setSuffix("°")
        self.working_range_spin.setKeyboardTracking(False)
        self.working_range_spin.valueChanged.connect(self._on_working_range)
        form.addRow(self.tr("Working range"), self.working_range_spin)
        self.body_layout.addWidget(switch)
        self.finish()

    def _on_mode_changed(self, mode: EditMode) -> None:
        self.mode_radios[mode].setChecked(True)

    def refresh(self) -> None:
        link = current_link(self.session)
        for widget in (*self.axis_checks, self.working_range_spin):
            widget.setEnabled(link is not None)
        if link is None:
            self.dof_label.setText("–")
            return
        for check, free in zip(self.axis_checks, link.axes, strict=True):
            check.setChecked(free)
        self.dof_label.setText(str(link.dof))
        self.working_range_spin.blockSignals(True)
        self.working_range_spin.setValue(math.degrees(link.max_step))
        self.working_range_spin.blockSignals(False)

    def _on_axis(self, index: int) -> None:
        link = current_link(self.session)
        if link is None:
            return
        axes = list(link.axes)
        axes[index] = self.axis_checks[index].isChecked()
        self.session.push(SetAttribute(link, "axes", tuple(axes), topic=Topic.LINK,
                                       text="Switch rotation axis"))

    def _on_working_range(self, degrees: float) -> None:
        link = current_link(self.session)
        if link is not None and not math.isclose(math.degrees(link.max_step), degrees):
            self.session.push(SetAttribute(link, "max_step", math.radians(degrees),
                                           topic=Topic.LINK, text="Set working range"))
