"""Help → Quick Start and Keyboard Shortcuts: the manual's steps inside the studio (the same
order as the README's tour), and every shortcut the window's actions really have, read from
the actions themselves so the list is never out of date."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QHeaderView,
    QTableWidget,
    QTableWidgetItem,
    QTextBrowser,
    QVBoxLayout,
    QWidget,
)


class QuickStartDialog(QDialog):
    """The first steps: open a puppet, rig it, calibrate the glove, perform, record, export."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("quickStartDialog")
        self.setWindowTitle(self.tr("Quick Start"))
        self.resize(640, 560)
        layout = QVBoxLayout(self)
        self.browser = QTextBrowser(self)
        self.browser.setObjectName("quickStartText")
        self.browser.setToolTip(self.tr("The studio's first steps"))
        self.browser.setOpenExternalLinks(False)
        self.browser.setHtml(self.text())
        layout.addWidget(self.browser)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, self)
        buttons.rejected.connect(self.reject)
        layout.addWidget(buttons)

    def text(self) -> str:
        steps = [
            (self.tr("Choose a puppet"),
             self.tr("The start page shows the bundled puppets (the frog, the teddy and the "
                     "thesis's demos): click one. <b>File → Open…</b> (Ctrl+O) opens a puppet "
                     "(.xml) or any mesh (.obj, .ply, .stl, .off, .gltf, .glb); a mesh becomes "
                     "a new puppet with its inner layer. You can also drop a file onto the "
                     "window.")),
            (self.tr("Rig it (workspace Rig, Ctrl+1)"),
             self.tr("In <b>Skeleton</b> press <b>New</b> and drag in an editing view from "
                     "where a bone starts to where it ends. Shift + click a node of one bone, "
                     "then of another, to link them into a chain. Select a bone, press "
                     "<b>Show Cut</b> to see its influence region, then <b>Cut</b> to bind "
                     "the points inside it. <b>Link Options</b> sets the joint type, axes, "
                     "ranges and stiffness. For a talking mouth, <b>Action → Mouth Puppet "
                     "Assistant…</b> does all of this in one step.")),
            (self.tr("Try it with the mouse"),
             self.tr("<b>Action → Animation Mode</b> (Ctrl+M): drag a part to pose it. "
                     "<b>Kinematic Animation</b> (Ctrl+K): drag an end effector and the chain "
                     "follows. Every gesture is one step of <b>Edit → Undo</b> (Ctrl+Z).")),
            (self.tr("Calibrate the glove (workspace Perform, Ctrl+2)"),
             self.tr("In <b>Data Glove</b> choose your glove (the simulated one always "
                     "works), press <b>Connect</b>, then <b>Guided Calibration…</b>: open the "
                     "hand wide, make a fist, then rest the hand inside the puppet, each with "
                     "a countdown. The studio checks that the hand really moved and asks "
                     "again when it did not.")),
            (self.tr("Perform"),
             self.tr("<b>Input → Perform with Glove</b> (F5): opening your hand opens the "
                     "puppet's mouth. <b>Connection Matrix</b> says which finger drives what; "
                     "the <b>Expressions</b> call up Normal, Happy, Sad and Funny, and "
                     "<b>Live Glove</b> hands the mouth back to the glove.")),
            (self.tr("Record and export"),
             self.tr("In the <b>Timeline</b> press <b>Record</b> (Ctrl+R): a countdown, then "
                     "the take runs until you press it again. Play it back (Ctrl+Space), "
                     "layer takes, and write them with <b>File → Export…</b> as GLB, BVH, "
                     "MP4 or PNG pictures.")),
            (self.tr("Save"),
             self.tr("<b>File → Save</b> (Ctrl+S) writes the rig, the bindings, the hand "
                     "model and the glove calibration into the puppet's XML. The studio "
                     "autosaves and offers the work back after a crash.")),
        ]
        items = "".join(f"<li><p><b>{title}</b><br>{body}</p></li>" for title, body in steps)
        tips = self.tr("Every control explains itself in its tooltip and in the status bar. "
                       "<b>Help → Keyboard Shortcuts</b> lists every key.")
        return f"<h2>{self.tr('Quick Start')}</h2><ol>{items}</ol><p>{tips}</p>"


def shortcut_rows(actions: list[QAction]) -> list[tuple[str, str]]:
    """(what, keys) for every action that has a shortcut, in menu order, without doubles."""
    rows: list[tuple[str, str]] = []
    seen: set[tuple[str, str]] = set()
    for action in actions:
        keys = ", ".join(s.toString(QKeySequence.SequenceFormat.NativeText)
                         for s in action.shortcuts() if not s.isEmpty())
        if not keys:
            continue
        name = action.text().replace("&&", "\0").replace("&", "").replace("\0", "&")
        name = name.removesuffix("…").removesuffix("...").strip()
        row = (name, keys)
        if row not in seen:
            seen.add(row)
            rows.append(row)
    return rows


class ShortcutsDialog(QDialog):
    """Every keyboard shortcut of the window, read from its actions, plus the views' keys."""

    def __init__(self, actions: list[QAction], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("shortcutsDialog")
        self.setWindowTitle(self.tr("Keyboard Shortcuts"))
        self.resize(520, 560)
        rows = shortcut_rows(actions) + [
            (self.tr("Orbit the main view"), self.tr("Drag")),
            (self.tr("Pan the view"), self.tr("Middle-drag or Shift + drag")),
            (self.tr("Zoom the view"), self.tr("Wheel or right-drag")),
            (self.tr("Frame the selection"), "Shift+F"),
        ]
        layout = QVBoxLayout(self)
        self.table = QTableWidget(len(rows), 2, self)
        self.table.setObjectName("shortcutsTable")
        self.table.setToolTip(self.tr("What each key does"))
        self.table.setHorizontalHeaderLabels([self.tr("Command"), self.tr("Keys")])
        self.table.verticalHeader().hide()
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        for i, (name, keys) in enumerate(rows):
            self.table.setItem(i, 0, QTableWidgetItem(name))
            item = QTableWidgetItem(keys)
            item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsEditable)
            self.table.setItem(i, 1, item)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.ResizeToContents)
        layout.addWidget(self.table)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, self)
        buttons.rejected.connect(self.reject)
        layout.addWidget(buttons)
        self.rows = rows
