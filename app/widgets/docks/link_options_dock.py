"""Link Options (THESIS §8, fig. 8.5): end effector and whether it keeps its direction;
rotation / translation / lock link; the joint's axes (its own frame, turned from the parent's
— the views' axis gizmo aims them by drag); the constraints (free axes and the valid range
per plane); Rotate Link (FK by hand); Apply Constraints; the Link Stiffness slider 0..1 —
the joint's colour follows it. Beyond the figure: a translation link's range, the cone and
twist limits (THESIS §4, fig. 7.2), the element's influence region (eq. 3.1 exponents and
orientation) and its motion stoppers / magnets (§6.2.2, fig. 6.12) with strength and reach."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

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

from app.model.edits import Change, CompoundEdit, Edit, Replace, SetAttribute
from app.model.events import Topic
from app.model.geometry import quat_from_matrix, quat_identity, quat_to_matrix
from app.model.hand import FingerObject
from app.model.rig import PLANES, Box, Link, LinkType, Magnet, Rig, link_frame
from app.widgets.docks.common import StudioDock, explain
from app.widgets.session import EditMode, StudioSession

STIFFNESS_STEPS = 100
# A translation link made in the window slides this fraction of its child's length each way
TRANSLATION_SHARE = 0.5
DEFAULT_CONE_DEG = 45.0  # a new cone opens this far around the child's rest direction
# A new magnet (fig. 6.12): the part opens this far from rest and presses this far past it
MAGNET_OPEN_DEG = 45.0
MAGNET_PRESS_DEG = 5.0
MAGNET_UNDO_TEXTS = {"lower": "Set magnet stopper", "upper": "Set magnet stopper",
                     "strength": "Set magnet strength", "reach": "Set magnet reach"}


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


def current_element(session: StudioSession) -> int | None:
    """The element whose influence region and magnet the dock edits: the selected one, else
    the child of the current link."""
    rig = session.puppet.rig
    if session.selected_element is not None and rig.has_element(session.selected_element):
        return session.selected_element
    link = current_link(session)
    return link.child if link is not None and rig.has_element(link.child) else None


def element_ends(rig: Rig, element_id: int) -> tuple[np.ndarray, np.ndarray]:
    """Tail and end of an element: a bone's nodes, a box's longest axis through its centre."""
    element = rig.element(element_id)
    if isinstance(element, Box):
        axis = int(np.argmax(element.half_extents))
        half = quat_to_matrix(element.orientation)[:, axis] * float(element.half_extents[axis])
        return element.center - half, element.center + half
    return np.asarray(element.tail, dtype=np.float64), np.asarray(element.end, dtype=np.float64)


def default_translation_range(rig: Rig, link: Link) -> tuple[float, float]:
    """A usable slide for a new translation link: ± half its child's length (the parent's
    when the child has none), so the joint moves as soon as it is made."""
    for element_id in (link.child, link.parent):
        if rig.has_element(element_id):
            tail, end = element_ends(rig, element_id)
            length = float(np.linalg.norm(end - tail))
            if length > 1e-9:
                return (-TRANSLATION_SHARE * length, TRANSLATION_SHARE * length)
    return (-0.1, 0.1)


def rest_direction_in_link_frame(rig: Rig, link: Link) -> np.ndarray:
    """The child's rest direction in the link's own frame: where a new cone points (the
    solver limits that direction, ``app.solver.chain``)."""
    frame = link_frame(rig, link)
    tail, end = element_ends(rig, link.child)
    d = end - tail
    if np.linalg.norm(d) < 1e-12:
        return np.array([0.0, 0.0, 1.0])
    local = frame.T @ (d / np.linalg.norm(d))
    return local / np.linalg.norm(local)


def default_magnet(fingers: Sequence[FingerObject], rig: Rig, element_id: int) -> Magnet:
    """A new magnet for an element (fig. 6.12). It opens the way the thesis's hand opens a
    mouth: the lower jaw opens positive (downward about the hand's lateral axis), the upper
    jaw negative (upward). Which jaw the element is: a part only the thumb drives is the
    lower one, a part the other fingers drive the upper one; with no finger connected yet,
    a connection whose elements sit above the mean of all connections' is the upper one.
    A part that is neither gets the model's default."""
    upper = Magnet(lower=-math.radians(MAGNET_OPEN_DEG), upper=math.radians(MAGNET_PRESS_DEG))
    lower = Magnet(lower=-math.radians(MAGNET_PRESS_DEG), upper=math.radians(MAGNET_OPEN_DEG))
    own = [cid for cid in rig.connections if element_id in rig.connection_elements(cid)]
    driving = {f.finger for f in fingers if f.active and f.related_conn in own}
    if driving:
        return lower if 0 in driving and len(driving) == 1 else upper
    chained = [cid for cid in rig.connections if rig.connections[cid].links]
    if not own or len(chained) < 2:
        return Magnet()

    def height(cids: list[int]) -> float:
        ends = [element_ends(rig, e) for c in cids for e in rig.connection_elements(c)]
        return float(np.mean([0.5 * (t[1] + e[1]) for t, e in ends]))

    return upper if height(own) > height(chained) else lower


def degree_spin(parent: QWidget, low: float, high: float, name: str, tip: str
                ) -> QDoubleSpinBox:
    """An angle box in degrees; a typed value is one change (one undo step)."""
    spin = QDoubleSpinBox(parent)
    spin.setRange(low, high)
    spin.setDecimals(1)
    spin.setSuffix("°")
    spin.setKeyboardTracking(False)
    spin.setObjectName(name)
    explain(spin, tip)
    return spin


def set_quietly(spin: QDoubleSpinBox, value: float) -> None:
    """Show a value without it counting as the user's edit."""
    spin.blockSignals(True)
    spin.setValue(value)
    spin.blockSignals(False)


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
        self._build_translation()
        self._build_cone_twist()
        self._build_influence()
        self._build_magnet()
        self.problem_label = QLabel(self)
        self.problem_label.setObjectName("linkProblemLabel")
        self.problem_label.setWordWrap(True)
        explain(self.problem_label, self.tr("Why the last value was not used"))
        self.body_layout.addWidget(self.problem_label)
        self.finish()

    def _build_translation(self) -> None:
        """A translation link's slide along its child's bone, in puppet units."""
        self.translation_box = QGroupBox(self.tr("Translation range"), self)
        self.translation_box.setObjectName("translationBox")
        explain(self.translation_box, self.tr(
            "How far a translation link slides its child along the child's bone, from rest, "
            "in puppet units"))
        form = QFormLayout(self.translation_box)
        self.translation_spins: list[QDoubleSpinBox] = []
        for index, (name, label, tip) in enumerate((
                ("translationMin", self.tr("Min"),
                 self.tr("How far the joint slides back from rest (negative: toward the "
                         "child's tail)")),
                ("translationMax", self.tr("Max"),
                 self.tr("How far the joint slides forward from rest")))):
            spin = QDoubleSpinBox(self.translation_box)
            spin.setRange(-1e4, 1e4)
            spin.setDecimals(4)
            spin.setSingleStep(0.01)
            spin.setKeyboardTracking(False)
            spin.setObjectName(name)
            explain(spin, tip)
            spin.valueChanged.connect(lambda v, i=index: self._on_translation(i, v))
            form.addRow(label, spin)
            self.translation_spins.append(spin)
        self.body_layout.addWidget(self.translation_box)

    def _build_cone_twist(self) -> None:
        """The cone the child's direction stays in (fig. 7.2) and the twist about it."""
        self.cone_box = QGroupBox(self.tr("Cone and twist limits"), self)
        self.cone_box.setObjectName("coneBox")
        explain(self.cone_box, self.tr(
            "Instead of the bands per plane: the child's direction stays inside a cone, and "
            "its twist about that direction stays in a range"))
        grid = QGridLayout(self.cone_box)
        self.cone_check = explain(
            QCheckBox(self.tr("Limit to a cone"), self.cone_box),
            self.tr("Keep the child's direction inside a cone around an axis; a new cone "
                    "points along the child's rest direction"))
        self.cone_check.setObjectName("coneCheck")
        self.cone_check.clicked.connect(self._on_cone_toggled)
        grid.addWidget(self.cone_check, 0, 0, 1, 4)
        grid.addWidget(QLabel(self.tr("Half angle"), self.cone_box), 1, 0)
        self.cone_angle_spin = degree_spin(
            self.cone_box, 0.0, 180.0, "coneHalfAngle",
            self.tr("How far the child's direction may lean away from the cone's axis"))
        self.cone_angle_spin.valueChanged.connect(self._on_cone_angle)
        grid.addWidget(self.cone_angle_spin, 1, 1, 1, 3)
        grid.addWidget(QLabel(self.tr("Axis"), self.cone_box), 2, 0)
        self.cone_axis_spins: list[QDoubleSpinBox] = []
        for column, axis in enumerate("XYZ"):
            spin = QDoubleSpinBox(self.cone_box)
            spin.setRange(-1.0, 1.0)
            spin.setDecimals(3)
            spin.setSingleStep(0.05)
            spin.setKeyboardTracking(False)
            spin.setObjectName(f"coneAxis{axis}")
            explain(spin, self.tr("{0} of the cone's axis in the joint's frame (made unit "
                                  "length when used)").format(axis))
            spin.valueChanged.connect(lambda v, i=column: self._on_cone_axis(i, v))
            grid.addWidget(spin, 2, column + 1)
            self.cone_axis_spins.append(spin)
        self.cone_aim_button = explain(
            QPushButton(self.tr("Aim at rest direction"), self.cone_box),
            self.tr("Point the cone's axis along the child's rest direction (one undo step)"))
        self.cone_aim_button.setObjectName("coneAimButton")
        self.cone_aim_button.clicked.connect(self.aim_cone)
        grid.addWidget(self.cone_aim_button, 3, 0, 1, 4)
        grid.addWidget(QLabel(self.tr("Twist"), self.cone_box), 4, 0)
        self.twist_spins: list[QDoubleSpinBox] = []
        for column, (name, tip) in enumerate((
                ("twistMin", self.tr("Lowest twist of the child about its own direction")),
                ("twistMax", self.tr("Highest twist of the child about its own direction")))):
            spin = degree_spin(self.cone_box, -180.0, 180.0, name, tip)
            spin.valueChanged.connect(lambda v, i=column: self._on_twist(i, v))
            grid.addWidget(spin, 4, 1 + column)
            self.twist_spins.append(spin)
        self.body_layout.addWidget(self.cone_box)

    def _build_influence(self) -> None:
        """The element's influence region beyond its radii (eq. 3.1): Barr's exponents and
        the region's own orientation, turned from the bone's frame."""
        self.influence_box = QGroupBox(self.tr("Influence region"), self)
        self.influence_box.setObjectName("influenceBox")
        explain(self.influence_box, self.tr(
            "The shape of the selected bone's influence region (Cut binds the points inside "
            "it): its exponents and how it is turned from the bone"))
        grid = QGridLayout(self.influence_box)
        self.influence_label = QLabel(self.influence_box)
        self.influence_label.setObjectName("influenceLabel")
        explain(self.influence_label, self.tr("The bone whose region these values shape"))
        grid.addWidget(self.influence_label, 0, 0, 1, 3)
        self.exponent_spins: dict[str, QDoubleSpinBox] = {}
        for column, (name, label, tip) in enumerate((
                ("e", self.tr("Exponent e"),
                 self.tr("Roundness across the bone: 1 is an ellipse, below 1 squarer, above "
                         "1 pinched (eq. 3.1)")),
                ("n", self.tr("Exponent n"),
                 self.tr("Roundness along the bone: 1 is an ellipse, below 1 squarer, above "
                         "1 pinched (eq. 3.1)")))):
            grid.addWidget(QLabel(label, self.influence_box), 1, column)
            spin = QDoubleSpinBox(self.influence_box)
            spin.setRange(0.1, 4.0)
            spin.setDecimals(2)
            spin.setSingleStep(0.05)
            spin.setKeyboardTracking(False)
            spin.setObjectName(f"influenceExponent{name.upper()}")
            explain(spin, tip)
            spin.valueChanged.connect(lambda v, k=name: self._on_exponent(k, v))
            grid.addWidget(spin, 2, column)
            self.exponent_spins[name] = spin
        self.region_turn_spins: list[QDoubleSpinBox] = []
        for column, axis in enumerate("XYZ"):
            grid.addWidget(QLabel(self.tr("Turn {0}").format(axis), self.influence_box), 3,
                           column)
            spin = degree_spin(self.influence_box, -180.0, 180.0, f"influenceTurn{axis}",
                               self.tr("Turn the region about the bone's {0} axis (applied "
                                       "X, then Y, then Z)").format(axis))
            spin.setWrapping(True)
            spin.valueChanged.connect(lambda v, i=column: self._on_region_turn(i, v))
            grid.addWidget(spin, 4, column)
            self.region_turn_spins.append(spin)
        self.body_layout.addWidget(self.influence_box)

    def _build_magnet(self) -> None:
        """Motion stoppers / magnets of the element (THESIS §6.2.2, fig. 6.12)."""
        self.magnet_box = QGroupBox(self.tr("Motion stoppers (magnet)"), self)
        self.magnet_box.setObjectName("magnetBox")
        explain(self.magnet_box, self.tr(
            "Two motion stoppers of the element: the hand turns it between them, and near "
            "each a magnet pushes back so it slows before it stops"))
        grid = QGridLayout(self.magnet_box)
        self.magnet_label = QLabel(self.magnet_box)
        self.magnet_label.setObjectName("magnetLabel")
        explain(self.magnet_label, self.tr("The element these stoppers belong to"))
        grid.addWidget(self.magnet_label, 0, 0, 1, 2)
        self.magnet_check = explain(
            QCheckBox(self.tr("Motion stoppers"), self.magnet_box),
            self.tr("Give the element stoppers and magnets (a new one opens the way its "
                    "finger opens a mouth: the thumb's part downward, the other fingers' "
                    "upward) or take them away — one undo step"))
        self.magnet_check.setObjectName("magnetCheck")
        self.magnet_check.clicked.connect(self._on_magnet_toggled)
        grid.addWidget(self.magnet_check, 1, 0, 1, 2)
        self.magnet_spins: dict[str, QDoubleSpinBox] = {}
        rows = (
            ("lower", self.tr("Lower stopper"), -180.0, 180.0, True,
             self.tr("The stopper on the negative side of rest (about the hand's lateral "
                     "axis)")),
            ("upper", self.tr("Upper stopper"), -180.0, 180.0, True,
             self.tr("The stopper on the positive side of rest")),
            ("strength", self.tr("Strength"), 0.0, 100.0, False,
             self.tr("How hard the magnets push back near a stopper (0: a hard stop)")),
            ("reach", self.tr("Reach"), 0.0, 180.0, True,
             self.tr("How far before a stopper its magnet starts to push back")),
        )
        for row, (name, label, low, high, angle, tip) in enumerate(rows, start=2):
            grid.addWidget(QLabel(label, self.magnet_box), row, 0)
            if angle:
                spin = degree_spin(self.magnet_box, low, high, f"magnet{name.title()}", tip)
            else:
                spin = QDoubleSpinBox(self.magnet_box)
                spin.setRange(low, high)
                spin.setDecimals(2)
                spin.setSingleStep(0.1)
                spin.setKeyboardTracking(False)
                spin.setObjectName(f"magnet{name.title()}")
                explain(spin, tip)
            spin.valueChanged.connect(lambda v, k=name: self._on_magnet_value(k, v))
            grid.addWidget(spin, row, 1)
            self.magnet_spins[name] = spin
        self.magnet_copy_button = explain(
            QPushButton(self.tr("Use for the whole connection"), self.magnet_box),
            self.tr("Give every element of this element's connection these stoppers (one "
                    "undo step); the hand uses the magnet of the element nearest each "
                    "fingertip"))
        self.magnet_copy_button.setObjectName("magnetCopyButton")
        self.magnet_copy_button.clicked.connect(self.copy_magnet_to_connection)
        grid.addWidget(self.magnet_copy_button, len(rows) + 2, 0, 1, 2)
        self.body_layout.addWidget(self.magnet_box)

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
        if topic in (Topic.RIG, Topic.LINK, Topic.CONNECTION, Topic.BONE, Topic.BOX,
                     Topic.FINGERS):
            self.refresh()

    def _refresh_extras(self, link: Link | None) -> None:
        """The translation range, cone and twist of the link; influence region and magnet
        of the current element."""
        rig = self.session.puppet.rig
        sliding = link is not None and link.kind is LinkType.TRANSLATION
        self.translation_box.setEnabled(sliding)
        if link is not None:
            for spin, value in zip(self.translation_spins, link.translation_range, strict=True):
                set_quietly(spin, float(value))
        turning = link is not None and link.kind is LinkType.ROTATION
        self.cone_box.setEnabled(turning)
        cone = link is not None and link.cone_axis is not None and \
            link.cone_half_angle < math.pi
        self.cone_check.setChecked(cone)
        for widget in (self.cone_angle_spin, self.cone_aim_button, *self.cone_axis_spins):
            widget.setEnabled(cone)
        if link is not None:
            set_quietly(self.cone_angle_spin, math.degrees(link.cone_half_angle))
            axis = link.cone_axis if link.cone_axis is not None else \
                rest_direction_in_link_frame(rig, link)
            for spin, value in zip(self.cone_axis_spins, axis, strict=True):
                set_quietly(spin, float(value))
            for spin, value in zip(self.twist_spins, link.twist_range, strict=True):
                set_quietly(spin, math.degrees(value))
        element_id = current_element(self.session)
        bone = rig.bones.get(element_id) if element_id is not None else None
        self.influence_box.setEnabled(bone is not None)
        self.influence_label.setText(
            self.tr("Bone {0} {1}").format(bone.id, bone.name).strip() if bone is not None
            else self.tr("Select a bone to shape its region"))
        if bone is not None:
            for name, spin in self.exponent_spins.items():
                set_quietly(spin, float(getattr(bone.influence, name)))
            for spin, value in zip(self.region_turn_spins,
                                   axis_turns(bone.influence.orientation), strict=True):
                set_quietly(spin, round(value, 1))
        element = rig.element(element_id) if element_id is not None else None
        self.magnet_box.setEnabled(element is not None)
        magnet = element.magnet if element is not None else None
        self.magnet_check.setChecked(magnet is not None)
        for widget in (self.magnet_copy_button, *self.magnet_spins.values()):
            widget.setEnabled(magnet is not None)
        if element is None:
            self.magnet_label.setText(self.tr("Select an element"))
            return
        self.magnet_label.setText(self.tr("Element {0} {1}").format(
            element_id, element.name).strip())
        shown = magnet if magnet is not None else default_magnet(
            self.session.puppet.fingers, rig, element_id)
        for name, spin in self.magnet_spins.items():
            value = float(getattr(shown, name))
            set_quietly(spin, value if name == "strength" else math.degrees(value))

    def refresh(self) -> None:
        link = current_link(self.session)
        for widget in (self.end_effector_check, self.keep_direction_check, self.constraints_box,
                       self.axes_box, self.rotate_link_button, self.stiffness_slider,
                       *self.kind_radios.values()):
            widget.setEnabled(link is not None)
        self._refresh_extras(link)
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
        self.problem_label.setText("")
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
        """The link's type (one undo step). A link made a translation link with no slide yet
        gets a usable one with it, so it moves at once."""
        link = current_link(self.session)
        if link is None or link.kind is kind:
            return
        edit: Edit = SetAttribute(link, "kind", kind, topic=Topic.LINK, text="Set link type")
        lo, hi = link.translation_range
        if kind is LinkType.TRANSLATION and not lo < hi:
            edit = CompoundEdit([edit, SetAttribute(
                link, "translation_range", default_translation_range(self.session.puppet.rig,
                                                                     link), topic=Topic.LINK)],
                text="Set link type")
        self._push(edit)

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

    # --- translation, cone and twist --------------------------------------------------------
    def _on_translation(self, index: int, value: float) -> None:
        link = current_link(self.session)
        if link is None:
            return
        lo_hi = list(link.translation_range)
        lo_hi[index] = float(value)
        if lo_hi[0] > lo_hi[1]:
            self._refuse(self.tr("The translation's Min must not be above its Max"))
            return
        if tuple(lo_hi) != tuple(link.translation_range):
            self._push(SetAttribute(link, "translation_range", tuple(lo_hi), topic=Topic.LINK,
                                    text="Set translation range"))

    def _on_cone_toggled(self, checked: bool) -> None:
        """A cone around the child's rest direction (45°) or none (one undo step)."""
        link = current_link(self.session)
        if link is None:
            return
        if checked:
            axis = rest_direction_in_link_frame(self.session.puppet.rig, link)
            edit: Edit = CompoundEdit([
                SetAttribute(link, "cone_axis", axis, topic=Topic.LINK),
                SetAttribute(link, "cone_half_angle", math.radians(DEFAULT_CONE_DEG),
                             topic=Topic.LINK)], text="Add cone limit")
        else:
            edit = CompoundEdit([
                SetAttribute(link, "cone_axis", None, topic=Topic.LINK),
                SetAttribute(link, "cone_half_angle", math.pi, topic=Topic.LINK)],
                text="Remove cone limit")
        self._push(edit)

    def _on_cone_angle(self, degrees: float) -> None:
        link = current_link(self.session)
        value = math.radians(degrees)
        if link is not None and link.cone_axis is not None and \
                not math.isclose(value, link.cone_half_angle, abs_tol=1e-9):
            self._push(SetAttribute(link, "cone_half_angle", value, topic=Topic.LINK,
                                    text="Set cone angle"))

    def _on_cone_axis(self, index: int, value: float) -> None:
        link = current_link(self.session)
        if link is None or link.cone_axis is None:
            return
        axis = np.array(link.cone_axis, dtype=np.float64)  # the others exactly, not rounded
        axis[index] = value
        if np.linalg.norm(axis) < 1e-6:
            self._refuse(self.tr("The cone's axis cannot be the zero vector"))
            return
        axis /= np.linalg.norm(axis)
        if not np.allclose(axis, link.cone_axis, atol=1e-9):
            self._push(SetAttribute(link, "cone_axis", axis, topic=Topic.LINK,
                                    text="Turn cone axis"))

    def aim_cone(self) -> None:
        link = current_link(self.session)
        if link is None or link.cone_axis is None:
            return
        axis = rest_direction_in_link_frame(self.session.puppet.rig, link)
        if not np.allclose(axis, link.cone_axis, atol=1e-12):
            self._push(SetAttribute(link, "cone_axis", axis, topic=Topic.LINK,
                                    text="Aim cone axis"))

    def _on_twist(self, index: int, degrees: float) -> None:
        link = current_link(self.session)
        if link is None:
            return
        lo_hi = list(link.twist_range)
        lo_hi[index] = math.radians(degrees)
        if lo_hi[0] > lo_hi[1]:
            self._refuse(self.tr("The lowest twist must not be above the highest"))
            return
        if not np.allclose(lo_hi, link.twist_range, atol=1e-9):
            self._push(SetAttribute(link, "twist_range", tuple(lo_hi), topic=Topic.LINK,
                                    text="Set twist range"))

    # --- influence region -------------------------------------------------------------------
    def _edit_influence(self, text: str, name: str, value: object) -> None:
        """One field of the bone's region, changed in place (the views' handle drags edit the
        same object, so their undo steps and these interleave)."""
        element_id = current_element(self.session)
        bone = self.session.puppet.rig.bones.get(element_id) if element_id is not None \
            else None
        if bone is None:
            return
        before = getattr(bone.influence, name)
        if not np.array_equal(np.asarray(before), np.asarray(value)):
            self._push(SetAttribute(bone.influence, name, value, topic=Topic.BONE, text=text))

    def _on_exponent(self, name: str, value: float) -> None:
        self._edit_influence("Set region exponent", name, float(value))

    def _on_region_turn(self, index: int, value: float) -> None:
        element_id = current_element(self.session)
        bone = self.session.puppet.rig.bones.get(element_id) if element_id is not None \
            else None
        if bone is None:
            return
        turns = list(axis_turns(bone.influence.orientation))
        turns[index] = value
        q = turns_quaternion(*turns)
        if np.allclose(quat_to_matrix(q), quat_to_matrix(bone.influence.orientation),
                       atol=1e-12):
            return
        self._edit_influence("Turn influence region", "orientation", q)

    # --- magnets / motion stoppers -----------------------------------------------------------
    def _magnet_element(self):
        element_id = current_element(self.session)
        return None if element_id is None else self.session.puppet.rig.element(element_id)

    def _on_magnet_toggled(self, checked: bool) -> None:
        """Tick: the element gets the magnet the boxes show (a default that opens the way its
        finger opens the mouth); untick: it has none (one undo step)."""
        element = self._magnet_element()
        if element is None:
            return
        # Replace, not SetAttribute: undo gives back the very magnet a view's stopper drag
        # may have edited, so the drag's own undo step still reaches it
        if checked and element.magnet is None:
            magnet = default_magnet(self.session.puppet.fingers, self.session.puppet.rig,
                                    element.id)
            self._push(Replace(element, "magnet", magnet, topic=self._topic(element),
                               text="Add motion stoppers"))
        elif not checked and element.magnet is not None:
            self._push(Replace(element, "magnet", None, topic=self._topic(element),
                               text="Remove motion stoppers"))

    def _on_magnet_value(self, name: str, value: float) -> None:
        element = self._magnet_element()
        if element is None or element.magnet is None:
            return
        number = float(value) if name == "strength" else math.radians(value)
        magnet = dataclasses.replace(element.magnet, **{name: number})
        if magnet.lower > magnet.upper:
            self._refuse(self.tr("The lower stopper must not be above the upper one"))
            return
        if not math.isclose(number, getattr(element.magnet, name), rel_tol=0.0, abs_tol=1e-12):
            # in place: the magnet a view's drag edits is this same object
            self._push(SetAttribute(element.magnet, name, number, topic=self._topic(element),
                                    text=MAGNET_UNDO_TEXTS[name]))

    def copy_magnet_to_connection(self) -> None:
        element = self._magnet_element()
        if element is None or element.magnet is None:
            return
        rig = self.session.puppet.rig
        members = {e for cid in rig.connections for e in rig.connection_elements(cid)
                   if element.id in rig.connection_elements(cid)}
        edits: list[Edit] = []
        for other_id in sorted(members - {element.id}):
            other = rig.element(other_id)
            if other.magnet is None:
                edits.append(Replace(other, "magnet", dataclasses.replace(element.magnet),
                                     topic=self._topic(other)))
                continue
            for name in MAGNET_UNDO_TEXTS:  # the element's own magnet object, field by field
                if getattr(other.magnet, name) != getattr(element.magnet, name):
                    edits.append(SetAttribute(other.magnet, name, getattr(element.magnet, name),
                                              topic=self._topic(other)))
        if edits:
            self._push(CompoundEdit(edits, text="Copy motion stoppers"))

    @staticmethod
    def _topic(element) -> Topic:
        return Topic.BOX if isinstance(element, Box) else Topic.BONE

    def _refuse(self, message: str) -> None:
        """A value the model cannot take: say why and show the document's value again."""
        self.problem_label.setText(message)
        self.refresh()
