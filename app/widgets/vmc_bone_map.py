"""Options → VMC Bone Map…: which puppet part drives which humanoid bone of a VMC receiver
(VSeeFace, Warudo, a VRM avatar), sent as ``/VMC/Ext/Bone/Pos`` while streaming.

The map is kept per puppet (by its name) in the studio's settings (``output/vmc_bone_maps``,
JSON), so it does not change the puppet file; a puppet never mapped starts from
:func:`app.devices.vmc_out.suggested_bone_map` (its jaw drives "Jaw").
"""

from __future__ import annotations

import json

from PySide6.QtCore import QSettings, Qt
from PySide6.QtWidgets import (
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QHeaderView,
    QLabel,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from app.devices.vmc_out import HUMANOID_BONES, check_bone_map, suggested_bone_map
from app.widgets import app_settings
from app.widgets.docks.common import explain


def _all_maps(settings: QSettings) -> dict[str, dict[str, str]]:
    try:
        data = json.loads(str(app_settings.value(settings, app_settings.VMC_BONE_MAPS)))
    except ValueError:
        return {}
    if not isinstance(data, dict):
        return {}
    return {str(k): {str(p): str(b) for p, b in v.items()} for k, v in data.items()
            if isinstance(v, dict)}


def load_bone_map(settings: QSettings, puppet_name: str, part_names: list[str]) -> dict[str, str]:
    """The stored map of this puppet (only parts it still has, only valid bones), else the
    suggested one."""
    maps = _all_maps(settings)
    if puppet_name not in maps:
        return suggested_bone_map(part_names)
    known = set(part_names)
    kept = {p: b for p, b in maps[puppet_name].items() if p in known and b in HUMANOID_BONES}
    return kept if check_bone_map(kept) is None else {}


def save_bone_map(settings: QSettings, puppet_name: str, mapping: dict[str, str]) -> None:
    maps = _all_maps(settings)
    maps[puppet_name] = dict(mapping)
    settings.setValue(app_settings.VMC_BONE_MAPS, json.dumps(maps, sort_keys=True))


class BoneMapDialog(QDialog):
    """One row per puppet part: the humanoid bone it drives, or none."""

    def __init__(self, puppet_name: str, part_names: list[str], mapping: dict[str, str],
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("vmcBoneMapDialog")
        self.setWindowTitle(self.tr("VMC Bone Map: {0}").format(puppet_name))
        layout = QVBoxLayout(self)
        intro = QLabel(self.tr("While streaming over VMC, each part below drives the "
                               "humanoid bone chosen for it (/VMC/Ext/Bone/Pos)."), self)
        intro.setWordWrap(True)
        layout.addWidget(intro)
        self.table = QTableWidget(len(part_names), 2, self)
        self.table.setObjectName("vmcBoneMapTable")
        self.table.setHorizontalHeaderLabels([self.tr("Puppet part"), self.tr("Humanoid bone")])
        self.table.verticalHeader().hide()
        self.table.horizontalHeader().setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        self.table.horizontalHeader().setSectionResizeMode(
            1, QHeaderView.ResizeMode.ResizeToContents)
        explain(self.table, self.tr("Puppet parts and the humanoid bones they drive"))
        self.combos: dict[str, QComboBox] = {}
        for row, part in enumerate(part_names):
            item = QTableWidgetItem(part)
            item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsEditable)
            self.table.setItem(row, 0, item)
            combo = QComboBox(self.table)
            combo.setObjectName(f"vmcBone_{part}")
            combo.addItem(self.tr("(none)"), "")
            for bone in HUMANOID_BONES:
                combo.addItem(bone, bone)
            combo.setCurrentIndex(max(0, combo.findData(mapping.get(part, ""))))
            explain(combo, self.tr("The humanoid bone {0} drives (none: not sent as a "
                                   "bone)").format(part))
            combo.currentIndexChanged.connect(self._check)
            self.table.setCellWidget(row, 1, combo)
            self.combos[part] = combo
        layout.addWidget(self.table, 1)
        self.problem = QLabel(self)
        self.problem.setObjectName("vmcBoneMapProblem")
        self.problem.setWordWrap(True)
        layout.addWidget(self.problem)
        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel, self)
        self.ok_button = buttons.button(QDialogButtonBox.StandardButton.Ok)
        explain(self.ok_button, self.tr("Keep this map for the puppet"))
        explain(buttons.button(QDialogButtonBox.StandardButton.Cancel),
                self.tr("Close without changing the map"))
        clear = QPushButton(self.tr("Clear"), self)
        clear.setObjectName("vmcBoneMapClear")
        explain(clear, self.tr("Map no part to any bone"))
        clear.clicked.connect(lambda: [c.setCurrentIndex(0) for c in self.combos.values()])
        buttons.addButton(clear, QDialogButtonBox.ButtonRole.ResetRole)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout.addWidget(buttons)
        self.resize(460, 360)
        self._check()

    def mapping(self) -> dict[str, str]:
        return {part: str(c.currentData()) for part, c in self.combos.items() if c.currentData()}

    def _check(self) -> None:
        problem = check_bone_map(self.mapping())
        self.problem.setText("" if problem is None else
                             self.tr("Cannot keep this map: {0}").format(problem))
        self.ok_button.setEnabled(problem is None)


def edit_bone_map(settings: QSettings, puppet_name: str, part_names: list[str],
                  parent: QWidget | None = None) -> dict[str, str] | None:
    """Show the dialog; the new map (also saved) when accepted, else None."""
    dialog = BoneMapDialog(puppet_name, part_names,
                           load_bone_map(settings, puppet_name, part_names), parent)
    try:
        if dialog.exec() != QDialog.DialogCode.Accepted:
            return None
        mapping = dialog.mapping()
        save_bone_map(settings, puppet_name, mapping)
        return mapping
    finally:
        dialog.deleteLater()
