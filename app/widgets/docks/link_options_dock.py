"""Link Options (THESIS §8, fig. 8.5): end effector and whether it keeps its direction;
rotation / translation / lock link; the joint's axes (its own frame, turned from the parent's
— the views' axis gizmo aims them by drag); the constraints (free axes and the valid range
per plane); Rotate Link (FK by hand); Apply Constraints; the Link Stiffness slider 0..1 —
the joint's colour follows it."""

from __future__ import annotations

import math

import numpy as np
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
from app.model.events import Topic
from app.model.geometry import quat_from_matrix, quat_identity, quat_to_matrix
from app.model.rig import PLANES, Link, LinkType, link_frame
from app.widgets.docks.common import StudioDock, explain
from app.widgets.session import EditMode, StudioSession

STIFFNESS_STEPS = 100


def axis_turns(q: np.ndarray) -> tuple[float, float, float]:
    """(a, b, c) in degrees with quaternion q = Rz(c) Ry(b) Rx(a): the link's frame turned
    about the parent's x, then y, then z."""
    R = quat_to_matrix(q)
    b = math.asin(max(-1.0, min(1.0, -float(R[2, 0]))))
    if abs(math.cos(b)) > 1e-9:
        a, c = math.atan2(R[2, 1], R[2, 2]), math.atan2(R[1, 0], R[0, 0])
    else:  # gimbal lock: all of the turn about z
        a, c = 0.0, math.atan2(-R[0, 1], R[1, 1])
    return math.degrees(a), math.degrees(b), math.degrees(c)


def turns_quaternion(a: float, b: float, c: float) -> np.ndarray:
    """The inverse of ``axis_turns`` (degrees in, unit quaternion out)."""
    def about(i: int, angle: float) -> np.ndarray:
        m = np.eye(3)
        j, k = (i + 1) % 3, (i + 2) % 3
        cs, sn = math.cos(math.radians(angle)), math.sin(math.radians(angle))
        m[j, j], m[j, k], m[k, j], m[k, k] = cs, -sn, sn, cs
        return m
    return quat_from_matrix(about(2, c) @ about(1, b) @ about(0, a))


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
        self.keep_direction_check = explain(
            QCheckBox(self.tr("Keep end direction"), self),
            self.tr("While the link's child is dragged as an effector, or held as its chain's "
                    "fixed end, it keeps its direction as well as its position"))
        self.keep_direction_check.setObjectName("keepDirectionCheck")
        self.keep_direction_check.clicked.connect(self._on_keep_direction)
        self.body_layout.addWidget(self.keep_direction_check)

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

        self._build_axes()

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

    def _build_axes(self) -> None:
        """The joint's axes: its frame as three turns of the parent's (one undo step per
        changed value), Reset, and where its free axes point in the puppet."""
        self.axes_box = QGroupBox(self.tr("Joint axes"), self)
        self.axes_box.setObjectName("jointAxesBox")
        explain(self.axes_box, self.tr(
            "The frame the joint rotates in, turned from its parent's: its X, Y and Z are the "
            "rotation axes below. In a view, drag the tip of an axis to aim it"))
        grid = QGridLayout(self.axes_box)
        self.turn_spins: list[QDoubleSpinBox] = []
        for column, axis in enumerate("XYZ"):
            grid.addWidget(QLabel(self.tr("Turn {0}").format(axis), self.axes_box), 0, column)
            spin = QDoubleSpinBox(self.axes_box)
            spin.setRange(-180.0, 180.0)
            spin.setDecimals(1)
            spin.setSuffix("°")
            spin.setWrapping(True)
            spin.setKeyboardTracking(False)  # one change (one undo step) per typed value
            spin.setObjectName(f"turn{axis}Spin")
            explain(spin, self.tr("Turn the joint's frame about its parent's {0} axis "
                                  "(applied X, then Y, then Z)").format(axis))
            spin.valueChanged.connect(lambda value, i=column: self._on_turn(i, value))
            grid.addWidget(spin, 1, column)
            self.turn_spins.append(spin)
        self.reset_axes_button = explain(
            QPushButton(self.tr("Reset axes"), self.axes_box),
            self.tr("Use the parent's own axes again (one undo step)"))
        self.reset_axes_button.setObjectName("resetAxesButton")
        self.reset_axes_button.clicked.connect(self.reset_axes)
        grid.addWidget(self.reset_axes_button, 2, 0, 1, 3)
        self.axes_label = QLabel(self.axes_box)
        self.axes_label.setObjectName("axesLabel")
        self.axes_label.setWordWrap(True)
        explain(self.axes_label, self.tr("Where the joint's free axes point in the puppet, at "
                                         "rest"))
        grid.addWidget(self.axes_label, 3, 0, 1, 3)
        self.body_layout.addWidget(self.axes_box)

    # --- showing the link -----------------------------------------------------------------
    def _on_document_changed(self, topic: str) -> None:
        if topic in (Topic.RIG, Topic.LINK, Topic.CONNECTION):
            self.refresh()

    def refresh(self) -> None:
        link = current_link(self.session)
        for widget in (self.end_effector_check, self.keep_direction_check, self.constraints_box,
                       self.axes_box, self.rotate_link_button, self.stiffness_slider,
                       *self.kind_radios.values()):
            widget.setEnabled(link is not None)
        if link is None:
            self.link_label.setText(self.tr("No link selected"))
            self._show_stiffness(1.0)
            return
        self.link_label.setText(self.tr("Link {0}: element {1} → {2}")
                                .format(link.id, link.parent, link.child))
        self.end_effector_check.setChecked(link.end_effector)
        self.keep_direction_check.setChecked(link.keep_direction)
        self.kind_radios[link.kind].setChecked(True)
        self._show_axes(link)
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

    def _show_axes(self, link: Link) -> None:
        for spin, value in zip(self.turn_spins, axis_turns(link.axis_orientation),
                               strict=True):
            spin.blockSignals(True)
            spin.setValue(round(value, 1))
            spin.blockSignals(False)
        try:
            frame = link_frame(self.session.puppet.rig, link)
        except KeyError:  # the parent is gone (a half-built rig)
            self.axes_label.setText("")
            return
        free = [f"{axis} → ({frame[0, i]:.2f}, {frame[1, i]:.2f}, {frame[2, i]:.2f})"
                for i, axis in enumerate("XYZ") if link.axes[i]]
        self.axes_label.setText(self.tr("Free axes: {0}").format("; ".join(free))
                                if free else self.tr("No free rotation axis"))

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
            self._push(SetAttribute(link, "end_effector", checked, topic=Topic.LINK,
                                    text="Set end effector"))

    def _on_keep_direction(self, checked: bool) -> None:
        link = current_link(self.session)
        if link is not None and link.keep_direction != checked:
            self._push(SetAttribute(link, "keep_direction", checked, topic=Topic.LINK,
                                    text="Keep end direction"))

    def _on_turn(self, index: int, value: float) -> None:
        """Turn ``index`` changed: the link's frame with that turn set and the other two as
        they are exactly (not as the boxes round them) — one undo step."""
        link = current_link(self.session)
        if link is None:
            return
        turns = list(axis_turns(link.axis_orientation))
        turns[index] = value
        q = turns_quaternion(*turns)
        if np.allclose(quat_to_matrix(q), quat_to_matrix(link.axis_orientation), atol=1e-12):
            return
        self._push(SetAttribute(link, "axis_orientation", q, topic=Topic.LINK,
                                text="Turn joint axes"))

    def reset_axes(self) -> None:
        link = current_link(self.session)
        if link is not None and not np.array_equal(link.axis_orientation, quat_identity()):
            self._push(SetAttribute(link, "axis_orientation", quat_identity(), topic=Topic.LINK,
                                    text="Reset joint axes"))

    def _on_kind(self, kind: LinkType) -> None:
        link = current_link(self.session)
        if link is not None and link.kind is not kind:
            self._push(SetAttribute(link, "kind", kind, topic=Topic.LINK, text="Set link type"))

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
            edits.append(SetAttribute(link, "axes", axes, topic=Topic.LINK))
        if ranges != link.ranges:
            edits.append(SetAttribute(link, "ranges", ranges, topic=Topic.LINK))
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
            self._push(Change(link, "stiffness", link.stiffness, value, topic=Topic.LINK,
                              text="Change link stiffness"))

    def _on_stiffness_released(self) -> None:
        link = current_link(self.session)
        before, self._stiffness_before = self._stiffness_before, None
        if link is None or before is None:
            return
        after = self.stiffness_slider.value() / STIFFNESS_STEPS
        if after != before:
            self._push(Change(link, "stiffness", before, after, topic=Topic.LINK,
                              text="Change link stiffness"))
