"""Skeleton / Connection List (THESIS §8): boxes or skeleton, "New" to draw an element in a
viewport, the Connection List choosing the active chain (drawn blue), "Show Cut" for the
influence regions, "Cut" to bind, "Link Range" to show the joints' valid ranges."""

from __future__ import annotations

import copy

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (
    QButtonGroup,
    QGridLayout,
    QGroupBox,
    QHBoxLayout,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QRadioButton,
    QVBoxLayout,
    QWidget,
)

from app.model.edits import CompoundEdit, Edit
from app.model.events import Topic
from app.widgets.docks.common import StudioDock, explain
from app.widgets.scene.editor_viewport import scene_tools
from app.widgets.session import StructureMode, StudioSession


def cut_edit(session: StudioSession, element_ids: list[int] | None) -> Edit | None:
    """"Cut" as one undo step: the binding is computed on a copy of the rig, then every
    element whose bound points change gets an edit (so undo restores the old binding)."""
    from app.solver.binding import binding_edits, cut

    puppet = session.puppet
    if puppet.inner_layer is None:
        return None
    trial = copy.deepcopy(puppet.rig)
    cut(trial, puppet.inner_layer.points, element_ids)
    edits = binding_edits(puppet.rig, trial)
    return CompoundEdit(edits, text="Cut") if edits else None


class SkeletonDock(StudioDock):
    status_message = Signal(str)  # what Show Cut / Cut found, for the status bar

    def __init__(self, session: StudioSession, parent: QWidget | None = None) -> None:
        super().__init__("skeletonDock", self.tr("Skeleton"), session, parent)
        self.describe_toggle(self.tr("Show or hide the skeleton and its connection list"))
        self._build()
        session.puppet_replaced.connect(self._refresh_connections)
        session.document_changed.connect(self._on_document_changed)
        session.active_connection_changed.connect(self._on_active_connection_changed)
        session.structure_mode_changed.connect(self._on_structure_mode_changed)
        session.layer_toggled.connect(self._on_layer_toggled)
        self._refresh_connections()

    def _build(self) -> None:
        structure = QGroupBox(self.tr("Structure"), self)
        explain(structure, self.tr("Mark the movable parts with bones or with boxes"))
        row = QHBoxLayout(structure)
        self.skeleton_radio = explain(QRadioButton(self.tr("Skeleton"), structure),
                                      self.tr("Rig the puppet with bones and links"))
        self.boxes_radio = explain(QRadioButton(self.tr("Boxes"), structure),
                                   self.tr("Rig the puppet with boxes around its parts"))
        self.skeleton_radio.setObjectName("skeletonRadio")
        self.boxes_radio.setObjectName("boxesRadio")
        group = QButtonGroup(self)
        group.addButton(self.skeleton_radio)
        group.addButton(self.boxes_radio)
        self.skeleton_radio.setChecked(True)
        self.skeleton_radio.toggled.connect(self._on_structure_radio)
        row.addWidget(self.skeleton_radio)
        row.addWidget(self.boxes_radio)
        self.body_layout.addWidget(structure)

        connections = QGroupBox(self.tr("Connection List"), self)
        explain(connections, self.tr("The chains of the rig; the active one is drawn blue"))
        column = QVBoxLayout(connections)
        self.connection_list = explain(
            QListWidget(connections),
            self.tr("Select a connection to make it the active chain (drawn blue)"))
        self.connection_list.setObjectName("connectionList")
        self.connection_list.setMinimumHeight(70)
        self.connection_list.currentItemChanged.connect(self._on_list_selection)
        column.addWidget(self.connection_list)
        self.body_layout.addWidget(connections)

        buttons = QGridLayout()
        self.new_button = explain(QPushButton(self.tr("New"), self),
                                  self.tr("Draw a new bone (or box) in an editing viewport"))
        self.new_button.setObjectName("newElementButton")
        self.new_button.clicked.connect(self._on_new)
        self.show_cut_button = explain(
            QPushButton(self.tr("Show Cut"), self),
            self.tr("Show the influence region of the selected bone and the points inside it"))
        self.show_cut_button.setObjectName("showCutButton")
        self.show_cut_button.setCheckable(True)
        self.show_cut_button.toggled.connect(self._on_show_cut)
        self.cut_button = explain(
            QPushButton(self.tr("Cut"), self),
            self.tr("Bind the inner points inside the influence regions to their bones"))
        self.cut_button.setObjectName("cutButton")
        self.cut_button.clicked.connect(self.cut)
        self.link_range_button = explain(
            QPushButton(self.tr("Link Range"), self),
            self.tr("Show the joints' valid ranges as fans you can drag open or closed"))
        self.link_range_button.setObjectName("linkRangeButton")
        self.link_range_button.setCheckable(True)
        self.link_range_button.setChecked(self.session.layers["ranges"])
        self.link_range_button.toggled.connect(
            lambda shown: self.session.set_layer("ranges", shown))
        for index, button in enumerate((self.new_button, self.show_cut_button,
                                        self.cut_button, self.link_range_button)):
            buttons.addWidget(button, index // 2, index % 2)
        self.body_layout.addLayout(buttons)
        self.finish()

    # --- the connection list --------------------------------------------------------------
    def _refresh_connections(self) -> None:
        rig = self.session.puppet.rig
        self.connection_list.blockSignals(True)
        self.connection_list.clear()
        for cid in sorted(rig.connections):
            connection = rig.connections[cid]
            name = connection.name or self.tr("Connection {0}").format(cid)
            text = self.tr("{0} — {1} links").format(name, len(connection.links))
            item = QListWidgetItem(text, self.connection_list)
            item.setData(256, cid)  # Qt.UserRole
            item.setToolTip(self.tr("Make “{0}” the active chain").format(name))
            if cid == self.session.active_connection:
                self.connection_list.setCurrentItem(item)
        self.connection_list.blockSignals(False)

    def _on_document_changed(self, topic: str) -> None:
        if topic in (Topic.RIG, Topic.CONNECTION, Topic.LINK, Topic.BONE, Topic.BOX):
            self._refresh_connections()

    def _on_list_selection(self, item: QListWidgetItem | None, _previous) -> None:
        self.session.set_active_connection(None if item is None else int(item.data(256)))

    def _on_active_connection_changed(self, cid) -> None:
        for row in range(self.connection_list.count()):
            item = self.connection_list.item(row)
            if item.data(256) == cid:
                self.connection_list.blockSignals(True)
                self.connection_list.setCurrentItem(item)
                self.connection_list.blockSignals(False)
                return

    # --- structure mode -------------------------------------------------------------------
    def _on_structure_radio(self, skeleton: bool) -> None:
        self.session.set_structure_mode(StructureMode.SKELETON if skeleton
                                        else StructureMode.BOXES)

    def _on_structure_mode_changed(self, mode: StructureMode) -> None:
        self.skeleton_radio.setChecked(mode is StructureMode.SKELETON)
        self.boxes_radio.setChecked(mode is StructureMode.BOXES)
        if mode is StructureMode.SKELETON:
            self.new_button.setToolTip(self.tr("Draw a new bone in an editing viewport"))
        else:
            self.new_button.setToolTip(self.tr("Draw a new box in an editing viewport"))

    def _on_layer_toggled(self, name: str, shown: bool) -> None:
        if name == "ranges":
            self.link_range_button.setChecked(shown)
        elif name == "influence" and not shown:
            self.show_cut_button.setChecked(False)

    # --- the buttons ----------------------------------------------------------------------
    def _on_new(self) -> None:
        """Arm the viewports' draw tool: the next drag in a view draws a bone (or a box)."""
        tools = scene_tools(self.session)
        if self.session.structure_mode is StructureMode.BOXES:
            tools.start_new_box()
        else:
            tools.start_new_bone()

    def _on_show_cut(self, shown: bool) -> None:
        self.session.set_layer("influence", shown or self.session.layers["influence"])
        self.session.set_layer("inner_points", shown)
        plan = self.cut_plan() if shown else None
        if plan is not None:  # the views highlight exactly these points (CutPlanItem)
            self.status_message.emit(self.tr("Show Cut: {0}").format(plan.message()))

    def cut_plan(self):
        """What Cut would bind now: to the selected element, or to all (None: no layer)."""
        from app.solver.cut_report import plan_cut

        puppet = self.session.puppet
        if puppet.inner_layer is None:
            return None
        selected = self.session.selected_element
        chosen = [selected] if selected is not None and puppet.rig.has_element(selected) \
            else None
        return plan_cut(puppet.rig, puppet.inner_layer.points, chosen)

    def cut(self) -> None:
        """Bind the selected element (all elements when none is selected), one undo step;
        the status bar says how many points went to which bone, and warns when none did or
        when points lie in two regions."""
        plan = self.cut_plan()
        selected = self.session.selected_element
        edit = cut_edit(self.session, None if selected is None else [selected])
        if edit is not None:
            self.session.push(edit)
        if plan is not None:
            self.status_message.emit(plan.message())
