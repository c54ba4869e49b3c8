"""Input → Connection Matrix (THESIS §6): which finger drives which element, with a gain, an
inversion and a drive mode; the hand-model switch (glove as a multi-mouse, 6.2.1, or hand in
the puppet, 6.2.2); and the hand model's rotation point (the wrist).

Everything per finger is the document's FINGER01..05 (saved with the puppet, one undo step per
change); the dock shows the document and hands the :class:`ConnectionMatrix` built from it to
the running performance (``matrix_changed``)."""

from __future__ import annotations

import dataclasses

import numpy as np
from PySide6.QtCore import Signal
from PySide6.QtWidgets import (
    QButtonGroup,
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QRadioButton,
    QTableWidget,
    QVBoxLayout,
    QWidget,
)

from app.control.connection_matrix import ConnectionMatrix, DriveMode, TargetKind
from app.model.edits import Change, CompoundEdit, Edit, SetAttribute
from app.model.events import Topic
from app.model.hand import FingerObject
from app.model.rig import Rig
from app.widgets.docks.common import StudioDock, explain
from app.widgets.session import StudioSession

COLUMNS = 5  # active, element, gain, invert, mode (finger name in the row header)
HAND_CONTROL_UNDO_TEXTS = {"yaw_gain": "Set yaw gain", "sigma": "Set smoothing sigma",
                           "latex": "Set latex resistance", "bend_rate": "Set bend rate"}


def driven_connections(fingers: list[FingerObject]) -> set[int]:
    """Connections an active finger drives."""
    return {o.related_conn for o in fingers if o.active and o.related_link >= 0}


def glove_driven_edits(rig: Rig, before: list[FingerObject], after: list[FingerObject]
                       ) -> list[Edit]:
    """A connection a finger drives is glove-driven (EXTERNCONTROL) with no switch of its
    own: the connections a finger edit starts or stops driving get the flag set or cleared
    (as part of the same undo step); every connection a finger drives gets it, also one an
    older file left unflagged. A flag no finger ever set (a file's) stays."""
    was, now = driven_connections(before), driven_connections(after)
    return [SetAttribute(rig.connections[cid], "extern_control", cid in now,
                         topic=Topic.CONNECTION)
            for cid in sorted(was | now) if cid in rig.connections
            and rig.connections[cid].extern_control != (cid in now)]


class ConnectionMatrixDock(StudioDock):
    matrix_changed = Signal(object)  # ConnectionMatrix
    hand_mode_changed = Signal(object)  # TargetKind: ELEMENT (hand in puppet) | EFFECTOR

    def __init__(self, session: StudioSession, parent: QWidget | None = None) -> None:
        super().__init__("connectionMatrixDock", self.tr("Connection Matrix"), session, parent)
        self.describe_toggle(self.tr("Show or hide which finger drives which element"))
        self.hand_mode = TargetKind.ELEMENT
        self._build()
        session.puppet_replaced.connect(self.refresh)
        session.document_changed.connect(self._on_document_changed)
        self.refresh()

    def _finger_names(self) -> list[str]:
        return [self.tr("Thumb"), self.tr("Index"), self.tr("Middle"), self.tr("Ring"),
                self.tr("Pinky")]

    def _mode_names(self) -> list[tuple[str, str]]:
        """(shown text, FingerObject.mode) of every drive mode."""
        return [(self.tr("Absolute"), DriveMode.ABSOLUTE.value),
                (self.tr("Relative"), DriveMode.RELATIVE.value),
                (self.tr("Rate"), DriveMode.RATE.value)]

    def _build(self) -> None:
        modes = QGroupBox(self.tr("Hand model"), self)
        explain(modes, self.tr("How the glove drives the puppet"))
        row = QHBoxLayout(modes)
        group = QButtonGroup(self)
        self.hand_radio = explain(
            QRadioButton(self.tr("Hand in the puppet"), modes),
            self.tr("Each finger rotates its element about the rotation point (THESIS 6.2.2)"))
        self.hand_radio.setObjectName("handInPuppetRadio")
        self.mouse_radio = explain(
            QRadioButton(self.tr("Glove as multi-mouse"), modes),
            self.tr("Each fingertip drags an end effector solved by CCD (THESIS 6.2.1)"))
        self.mouse_radio.setObjectName("multiMouseRadio")
        for radio in (self.hand_radio, self.mouse_radio):
            group.addButton(radio)
            row.addWidget(radio)
        self.hand_radio.setChecked(True)
        self.hand_radio.toggled.connect(self._on_hand_mode)
        self.body_layout.addWidget(modes)

        self.table = explain(QTableWidget(5, COLUMNS, self),
                             self.tr("Fingers (rows) and the elements they drive"))
        self.table.setObjectName("connectionMatrixTable")
        self.table.setHorizontalHeaderLabels(
            [self.tr("Active"), self.tr("Element"), self.tr("Gain"), self.tr("Invert"),
             self.tr("Mode")])
        self.table.setVerticalHeaderLabels(self._finger_names())
        self.table.horizontalHeader().setStretchLastSection(True)
        self.table.setMinimumHeight(190)
        self.active_checks: list[QCheckBox] = []
        self.target_combos: list[QComboBox] = []
        self.gain_spins: list[QDoubleSpinBox] = []
        self.invert_checks: list[QCheckBox] = []
        self.mode_combos: list[QComboBox] = []
        for finger, name in enumerate(self._finger_names()):
            active = explain(QCheckBox(self.table),
                             self.tr("{0} drives its element").format(name))
            active.setObjectName(f"fingerActive{finger}")
            active.clicked.connect(lambda _=False, f=finger: self._on_finger_edited(f))
            target = explain(QComboBox(self.table),
                             self.tr("The link of a connection the {0} drives").format(name))
            target.setObjectName(f"fingerTarget{finger}")
            target.activated.connect(lambda _=0, f=finger: self._on_finger_edited(f))
            gain = explain(QDoubleSpinBox(self.table),
                           self.tr("How strongly the {0} drives it").format(name))
            gain.setObjectName(f"fingerGain{finger}")
            gain.setRange(-5.0, 5.0)
            gain.setSingleStep(0.1)
            gain.setValue(1.0)
            gain.setKeyboardTracking(False)  # a typed number is one change, not one per key
            gain.valueChanged.connect(lambda v, f=finger: self._on_gain(f, v))
            invert = explain(QCheckBox(self.table),
                             self.tr("Bending the {0} moves the element the other way")
                             .format(name))
            invert.setObjectName(f"fingerInvert{finger}")
            invert.clicked.connect(lambda v, f=finger: self._on_invert(f, v))
            mode = explain(QComboBox(self.table),
                           self.tr("How the {0}'s bend drives the element").format(name))
            mode.setObjectName(f"fingerMode{finger}")
            for text, value in self._mode_names():
                mode.addItem(text, value)
            mode.activated.connect(lambda _=0, f=finger: self._on_mode(f))
            for column, widget in enumerate((active, target, gain, invert, mode)):
                self.table.setCellWidget(finger, column, widget)
            self.active_checks.append(active)
            self.target_combos.append(target)
            self.gain_spins.append(gain)
            self.invert_checks.append(invert)
            self.mode_combos.append(mode)
        self.table.resizeColumnsToContents()
        self.body_layout.addWidget(self.table)

        point = QGroupBox(self.tr("Rotation point"), self)
        explain(point, self.tr("The wrist of the virtual hand inside the puppet"))
        layout = QVBoxLayout(point)
        form = QFormLayout()
        self.point_spins: list[QDoubleSpinBox] = []
        for axis in "XYZ":
            spin = explain(QDoubleSpinBox(point),
                           self.tr("{0} of the rotation point").format(axis))
            spin.setObjectName(f"rotationPoint{axis}")
            spin.setRange(-1e4, 1e4)
            spin.setDecimals(3)
            spin.setSingleStep(0.05)
            spin.setKeyboardTracking(False)
            spin.valueChanged.connect(self._on_rotation_point)
            form.addRow(axis, spin)
            self.point_spins.append(spin)
        layout.addLayout(form)
        self.body_layout.addWidget(point)
        self._build_hand_control()
        self.finish()

    def _build_hand_control(self) -> None:
        """The hand's settings (THESIS §6.2.2, 9.2), saved with the puppet: yaw as a second
        DOF, eq. 6.1's σ, latex resistance and how fast the bend's rate moves a part."""
        box = QGroupBox(self.tr("Hand in the puppet: motion"), self)
        box.setObjectName("handControlBox")
        explain(box, self.tr("How the hand moves the parts its fingers drive (saved with the "
                             "puppet)"))
        form = QFormLayout(box)
        rows = (
            ("yaw_gain", self.tr("Yaw gain"), -5.0, 5.0, 0.1, 2, "",
             self.tr("Turning the hand (yaw) turns the driven parts about the wrist by this "
                     "many times the hand's turn: yaw as a second DOF (0: off)")),
            ("sigma", self.tr("Smoothing σ"), 0.0, 1e6, 0.01, 3, "",
             self.tr("Eq. 6.1: a finger's turn reaches the points of its connection by "
                     "exp(−d/σ), d = distance to its fingertip, in puppet units; smaller is "
                     "more local (Automatic: 0.35 × the mean distance from the rotation point "
                     "to the fingertips)")),
            ("latex", self.tr("Latex resistance"), 0.0, 1.0, 0.01, 3, " s",
             self.tr("How much the latex resists opening further: the damping time at full "
                     "deflection (0: none)")),
            ("bend_rate", self.tr("Bend rate"), 0.0, 20.0, 0.1, 2, "",
             self.tr("How much a fast finger speeds its part up: fast fingers, fast mouth "
                     "(0: the part always glides at the same speed)")),
        )
        self.hand_control_spins: dict[str, QDoubleSpinBox] = {}
        for name, label, low, high, step, decimals, suffix, tip in rows:
            spin = explain(QDoubleSpinBox(box), tip)
            spin.setObjectName(f"handControl_{name}")
            spin.setRange(low, high)
            spin.setSingleStep(step)
            spin.setDecimals(decimals)
            spin.setSuffix(suffix)
            spin.setKeyboardTracking(False)  # a typed number is one change
            if name == "sigma":
                spin.setSpecialValueText(self.tr("Automatic"))
            spin.valueChanged.connect(lambda v, k=name: self._on_hand_control(k, v))
            form.addRow(label, spin)
            self.hand_control_spins[name] = spin
        self.body_layout.addWidget(box)

    def _on_hand_control(self, name: str, value: float) -> None:
        control = self.session.puppet.hand_control
        if float(value) != getattr(control, name):
            self.session.push(SetAttribute(control, name, float(value), topic=Topic.HAND,
                                           text=HAND_CONTROL_UNDO_TEXTS[name]))

    # --- showing --------------------------------------------------------------------------
    def _on_document_changed(self, topic: str) -> None:
        if topic in (Topic.FINGERS, Topic.HAND, Topic.RIG, Topic.CONNECTION, Topic.LINK):
            self.refresh()

    def _targets(self) -> list[tuple[str, int, int]]:
        """(text, connection id, link id) of every link, "nothing" first."""
        rig = self.session.puppet.rig
        out = [(self.tr("— nothing —"), -1, -1)]
        for cid in sorted(rig.connections):
            connection = rig.connections[cid]
            name = connection.name or self.tr("Connection {0}").format(cid)
            for lid in connection.links:
                out.append((self.tr("{0}: link {1}").format(name, lid), cid, lid))
        return out

    def refresh(self) -> None:
        puppet = self.session.puppet
        targets = self._targets()
        self.target_list = [(cid, lid) for _text, cid, lid in targets]
        for finger, combo in enumerate(self.target_combos):
            combo.blockSignals(True)
            combo.clear()
            for text, _cid, _lid in targets:
                combo.addItem(text)
            obj = self._finger_object(finger)
            index = self.find_target(obj.related_conn, obj.related_link)
            combo.setCurrentIndex(max(0, index))
            combo.blockSignals(False)
            # the column grows with the names (sized once at build, the combos were empty)
            combo.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToContents)
            self.active_checks[finger].setChecked(obj.active)
            spin = self.gain_spins[finger]
            spin.blockSignals(True)
            spin.setValue(float(obj.gain))
            spin.blockSignals(False)
            self.invert_checks[finger].setChecked(obj.invert)
            mode = self.mode_combos[finger]
            mode.setCurrentIndex(max(0, mode.findData(obj.mode)))
        self.table.resizeColumnsToContents()
        for spin, value in zip(self.point_spins, puppet.hand.rotation_point, strict=True):
            spin.blockSignals(True)
            spin.setValue(float(value))
            spin.blockSignals(False)
        for name, spin in self.hand_control_spins.items():
            spin.blockSignals(True)
            spin.setValue(float(getattr(puppet.hand_control, name)))
            spin.blockSignals(False)
        self.matrix_changed.emit(self.matrix())

    def find_target(self, connection: int, link: int) -> int:
        """The combo row of (connection, link); -1 when the rig has no such link."""
        try:
            return self.target_list.index((connection, link))
        except ValueError:
            return -1

    def _finger_object(self, finger: int) -> FingerObject:
        for obj in self.session.puppet.fingers:
            if obj.finger == finger:
                return obj
        return FingerObject(finger=finger)

    def matrix(self) -> ConnectionMatrix:
        """The connection matrix as the performance uses it: a view of the document's finger
        objects, aimed at elements or effectors by the hand-model switch."""
        return ConnectionMatrix.of(self.session.puppet, self.hand_mode)

    # --- editing --------------------------------------------------------------------------
    def _set_finger(self, finger: int, text: str, **changes: object) -> None:
        """One undo step: finger object ``finger`` with ``changes`` (nothing when unchanged).
        The whole list is replaced so a document with fewer than five objects gets them."""
        fingers = [dataclasses.replace(o) for o in self.session.puppet.fingers]
        present = {o.finger for o in fingers}
        fingers += [FingerObject(finger=i) for i in range(5) if i not in present]
        fingers = [dataclasses.replace(o, **changes) if o.finger == finger else o
                   for o in fingers]
        if fingers == self.session.puppet.fingers:
            return
        edits: list[Edit] = [SetAttribute(self.session.puppet, "fingers", fingers,
                                          topic=Topic.FINGERS, text=text)]
        edits += glove_driven_edits(self.session.puppet.rig, self.session.puppet.fingers,
                                    fingers)
        self.session.push(edits[0] if len(edits) == 1 else CompoundEdit(edits, text=text))

    def _on_finger_edited(self, finger: int) -> None:
        """Active or target changed. Choosing a target for a finger that drove nothing also
        makes it active: picking what a finger drives is connecting it."""
        cid, lid = self.target_list[max(0, self.target_combos[finger].currentIndex())]
        active = self.active_checks[finger].isChecked()
        if lid >= 0 and self._finger_object(finger).related_link < 0:
            active = True
        self._set_finger(finger, "Connect finger", related_link=lid, related_conn=cid,
                         active=active and lid >= 0)

    def _on_gain(self, finger: int, value: float) -> None:
        self._set_finger(finger, "Set finger gain", gain=float(value))

    def _on_invert(self, finger: int, inverted: bool) -> None:
        self._set_finger(finger, "Invert finger", invert=bool(inverted))

    def _on_mode(self, finger: int) -> None:
        self._set_finger(finger, "Set finger mode",
                         mode=str(self.mode_combos[finger].currentData()))

    def _on_hand_mode(self, hand_in_puppet: bool) -> None:
        self.hand_mode = TargetKind.ELEMENT if hand_in_puppet else TargetKind.EFFECTOR
        self.hand_mode_changed.emit(self.hand_mode)
        self.matrix_changed.emit(self.matrix())

    def _on_rotation_point(self) -> None:
        hand = self.session.puppet.hand
        point = np.array([spin.value() for spin in self.point_spins])
        if not np.allclose(point, hand.rotation_point):
            self.session.push(Change(hand, "rotation_point", hand.rotation_point.copy(), point,
                                     topic=Topic.HAND, text="Move rotation point"))
