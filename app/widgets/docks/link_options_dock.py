"""Link Options (THESIS §8, fig. 8.5): end effector; rotation / translation / lock link; the
constraints (free axes and the valid range per plane); Rotate Link (FK by hand); Apply
Constraints; the Link Stiffness slider 0..1 — the joint's colour follows it."""

from __future__ import annotations

import math

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QButtonGroup,
    QCheckBox,
    QDoubleSpinBox,
    QFormLayout,
    QFrame,
    QGridLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QRadioButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from app.model.edits import Change, CompoundEdit, Edit, SetAttribute
from app.model.rig import PLANES, Link, LinkType
from app.widgets.docks.common import StudioDock, explain
from app.widgets.session import EditMode, StudioSession

STIFFNESS_STEPS = 100


def stiffness_color(stiffness: float) -> QColor:
    """The joint's colour: green moves freely (1), red is stiff (0) — as the viewports draw
    it, so the slider and the joint agree."""
    s = min(1.0, max(0.0, stiffness))
    return QColor.fromRgbF(1.0 - s, 0.25 + 0.6 * s, 0.2)


def current_link(session: StudioSession) -> Link | None:
    """The link the dock edits: the selected one, else the one ending at the selected
    element, else the last link of the active connection."""
    rig = session.puppet.rig
    if session.selected_link is not None and session.selected_link in rig.links:
        return rig.links[session.selected_link]
    if session.selected_element is not None:
        for link in rig.links.values():
            if link.child == session.selected_element:
                return link
    if session.active_connection in rig.connections:
        links = rig.connections[session.active_connection].links
        if links and links[-1] in rig.links:
            return rig.links[links[-1]]
    return None


class LinkOptionsDock(StudioDock):
    def __init__(self, session: StudioSession, parent: QWidget | None = None) -> None:
        super().__init__("linkOptionsDock", self.tr("Link Options"), session, parent)
        self.describe_toggle(self.tr("Show or hide the options of the selected link"))
        self._stiffness_before: float | None = None
        self._build()
        for signal in (session.selection_changed, session.puppet_replaced):
            signal.connect(self.refresh)
        session.active_connection_changed.connect(lambda _cid: self.refresh())
        session.document_changed.connect(self._on_document_changed)
        self.refresh()

    def _build(self) -> None:
        self.link_label = QLabel(self)
        self.link_label.setObjectName("linkLabel")
        explain(self.link_label, self.tr("The link these options apply to"))
        self.body_layout.addWidget(self.link_label)

        self.end_effector_check = explain(
            QCheckBox(self.tr("Endeffector"), self),
            self.tr("Make the link's child an end effector that can be dragged (drawn as a torus)"))
        self.end_effector_check.setObjectName("endEffectorCheck")
        self.end_effector_check.clicked.connect(self._on_end_effector)
        self.body_layout.addWidget(self.end_effector_check)

        kinds = QGroupBox(self.tr("Link type"), self)
        explain(kinds, self.tr("How the joint may move"))
        row = QVBoxLayout(kinds)
        self.kind_radios: dict[LinkType, QRadioButton] = {}
        group = QButtonGroup(self)
        for kind, text, tip in (
            (LinkType.ROTATION, self.tr("Rotation link"), self.tr("The joint rotates")),
            (LinkType.TRANSLATION, self.tr("Translation link"),
             self.tr("The joint slides along its bone")),
            (LinkType.LOCK, self.tr("Lock link"), self.tr("The joint does not move")),
        ):
            radio = explain(QRadioButton(text, kinds), tip)
            radio.setObjectName(f"{kind.value}LinkRadio")
            radio.clicked.connect(lambda _=False, k=kind: self._on_kind(k))
            group.addButton(radio)
            row.addWidget(radio)
            self.kind_radios[kind] = radio
        self.body_layout.addWidget(kinds)

        self.constraints_box = QGroupBox(self.tr("Constraints"), self)
        self.constraints_box.setObjectName("constraintsBox")
        explain(self.constraints_box,
                self.tr("Free rotation axes and the valid angle range per plane, in degrees"))
        grid = QGridLayout(self.constraints_box)
        self.axis_checks: list[QCheckBox] = []
        for column, axis in enumerate("XYZ"):
            check = explain(QCheckBox(axis, self.constraints_box),
                            self.tr("The joint may rotate about its local {0} axis").format(axis))
            check.setObjectName(f"axis{axis}Check")
            grid.addWidget(check, 0, column + 1)
            self.axis_checks.append(check)
        self.range_spins: dict[str, tuple[QDoubleSpinBox, QDoubleSpinBox]] = {}
        for row_index, plane in enumerate(PLANES, start=1):
            grid.addWidget(QLabel(plane, self.constraints_box), row_index, 0)
            low, high = QDoubleSpinBox(self.constraints_box), QDoubleSpinBox(self.constraints_box)
            for spin, tip in ((low, self.tr("Lowest angle in the {0} plane")),
                              (high, self.tr("Highest angle in the {0} plane"))):
                spin.setRange(-180.0, 180.0)
                spin.setDecimals(1)
                spin.setSuffix("°")
                explain(spin, tip.format(plane))
            low.setObjectName(f"range{plane}Low")
            high.setObjectName(f"range{plane}High")
            grid.addWidget(low, row_index, 1)
            grid.addWidget(high, row_index, 2)
            self.range_spins[plane] = (low, high)
        self.apply_constraints_button = explain(
            QPushButton(self.tr("Apply Constraints"), self.constraints_box),
            self.tr("Use these axes and ranges for the joint (one undo step)"))
        self.apply_constraints_button.setObjectName("applyConstraintsButton")
        self.apply_constraints_button.clicked.connect(self.apply_constraints)
        grid.addWidget(self.apply_constraints_button, len(PLANES) + 1, 0, 1, 4)
        self.body_layout.addWidget(self.constraints_box)

        self.rotate_link_button = explain(
            QPushButton(self.tr("Rotate Link"), self),
            self.tr("Turn the link by hand in a viewport (forward kinematics)"))
        self.rotate_link_button.setObjectName("rotateLinkButton")
        self.rotate_link_button.setCheckable(True)
        self.rotate_link_button.toggled.connect(self._on_rotate_link)
        self.body_layout.addWidget(self.rotate_link_button)

        stiffness = QFormLayout()
        line = QHBoxLayout()
        self.stiffness_slider = explain(
            QSlider(Qt.Orientation.Horizontal, self),
            self.tr("Link stiffness 0 (stiff) .. 1 (moves freely) for kinematic animation"))
        self.stiffness_slider.setObjectName("stiffnessSlider")
        self.stiffness_slider.setRange(0, STIFFNESS_STEPS)
        self.stiffness_slider.sliderPressed.connect(self._on_stiffness_pressed)
        self.stiffness_slider.valueChanged.connect(self._on_stiffness_moved)
        self.stiffness_slider.sliderReleased.connect(self._on_stiffness_released)
        self.stiffness_swatch = explain(QFrame(self), self.tr("The joint's colour"))
        self.stiffness_swatch.setObjectName("stiffnessSwatch")
        self.stiffness_swatch.setFixedSize(22, 22)
        self.stiffness_swatch.setFrameShape(QFrame.Shape.Box)
        self.stiffness_swatch.setAutoFillBackground(True)
        line.addWidget(self.stiffness_slider, 1)
        line.addWidget(self.stiffness_swatch)
        stiffness.addRow(self.tr("Link Stiffness"), line)
        self.body_layout.addLayout(stiffness)
        self.finish()

    # --- showing the link -----------------------------------------------------------------
    def _on_document_changed(self, topic: str) -> None:
        if topic in ("rig", "link", "connection"):
            self.refresh()

    def refresh(self) -> None:
        link = current_link(self.session)
        for widget in (self.end_effector_check, self.constraints_box,
                       self.rotate_link_button, self.stiffness_slider,
                       *self.kind_radios.values()):
            widget.setEnabled(link is not None)
        if link is None:
            self.link_label.setText(self.tr("No link selected"))
            self._show_stiffness(1.0)
            return
        self.link_label.setText(self.tr("Link {0}: element {1} → {2}")
                                .format(link.id, link.parent, link.child))
        self.end_effector_check.setChecked(link.end_effector)
        self.kind_radios[link.kind].setChecked(True)
        for check, free in zip(self.axis_checks, link.axes, strict=True):
            check.setChecked(free)
        for plane, (low, high) in self.range_spins.items():
            lo, hi = link.ranges[plane]
            low.setValue(math.degrees(lo))
            high.setValue(math.degrees(hi))
        if self._stiffness_before is None:  # not while the user drags
            self.stiffness_slider.blockSignals(True)
            self.stiffness_slider.setValue(round(link.stiffness * STIFFNESS_STEPS))
            self.stiffness_slider.blockSignals(False)
            self._show_stiffness(link.stiffness)

    def _show_stiffness(self, stiffness: float) -> None:
        color = stiffness_color(stiffness)
        self.stiffness_swatch.setStyleSheet(f"background-color: {color.name()};")
        self.stiffness_swatch.setProperty("jointColor", color.name())

    # --- edits ----------------------------------------------------------------------------
    def _push(self, edit: Edit) -> None:
        self.session.push(edit)

    def _on_end_effector(self, checked: bool) -> None:
        link = current_link(self.session)
        if link is not None:
            self._push(SetAttribute(link, "end_effector", checked, topic="link",
                                    text="Set end effector"))

    def _on_kind(self, kind: LinkType) -> None:
        link = current_link(self.session)
        if link is not None and link.kind is not kind:
            self._push(SetAttribute(link, "kind", kind, topic="link", text="Set link type"))

    def apply_constraints(self) -> None:
        link = current_link(self.session)
        if link is None:
            return
        axes = tuple(check.isChecked() for check in self.axis_checks)
        ranges = {}
        for plane, (low, high) in self.range_spins.items():
            lo, hi = sorted((math.radians(low.value()), math.radians(high.value())))
            ranges[plane] = (lo, hi)
        edits: list[Edit] = []
        if axes != link.axes:
            edits.append(SetAttribute(link, "axes", axes, topic="link"))
        if ranges != link.ranges:
            edits.append(SetAttribute(link, "ranges", ranges, topic="link"))
        if edits:
            self._push(CompoundEdit(edits, text="Apply constraints"))

    def _on_rotate_link(self, armed: bool) -> None:
        """Rotate Link (forward kinematics): in Animation Mode, dragging a joint in a view
        turns its link by hand; releasing the button goes back to editing."""
        self.session.set_mode(EditMode.ANIMATION if armed else EditMode.EDIT)

    def _on_stiffness_pressed(self) -> None:
        link = current_link(self.session)
        self._stiffness_before = None if link is None else link.stiffness

    def _on_stiffness_moved(self, steps: int) -> None:
        value = steps / STIFFNESS_STEPS
        self._show_stiffness(value)
        link = current_link(self.session)
        if link is None:
            return
        if self._stiffness_before is not None:
            link.stiffness = value  # live preview while dragging; one undo step on release
            return
        if value != link.stiffness:  # keyboard or click on the groove: one step each
            self._push(Change(link, "stiffness", link.stiffness, value, topic="link",
                              text="Change link stiffness"))

    def _on_stiffness_released(self) -> None:
        link = current_link(self.session)
        before, self._stiffness_before = self._stiffness_before, None
        if link is None or before is None:
            return
        after = self.stiffness_slider.value() / STIFFNESS_STEPS
        if after != before:
            self._push(Change(link, "stiffness", before, after, topic="link",
                              text="Change link stiffness"))
