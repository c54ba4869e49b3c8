"""Workspaces: the studio's two layouts, as Character Animator splits Rig and Record.

*Rig* shows what building a puppet needs (the skeleton, link options, actions, the skin and
the three editing views); *Perform* what playing it needs (the glove, the connection matrix,
expressions and a full-width timeline). Each workspace shows only its docks; the user's
rearrangement of a workspace is kept per workspace (``QMainWindow.saveState``) and the chosen
workspace persists in the settings. The default layouts fit 1280×800 and 1600×1000 with no
clipped text in English or German (``tests/test_workspaces.py`` measures every text).
"""

from __future__ import annotations

import enum

from PySide6.QtCore import QByteArray, QCoreApplication, Qt
from PySide6.QtWidgets import QDockWidget, QMainWindow, QScrollArea


class Workspace(enum.Enum):
    RIG = "rig"
    PERFORM = "perform"

    @property
    def title(self) -> str:
        if self is Workspace.RIG:
            return QCoreApplication.translate("Workspace", "Rig")
        return QCoreApplication.translate("Workspace", "Perform")

    @property
    def tip(self) -> str:
        if self is Workspace.RIG:
            return QCoreApplication.translate(
                "Workspace", "Build the puppet: skeleton, link options, skin and the three "
                "editing views")
        return QCoreApplication.translate(
            "Workspace", "Play the puppet: the glove, its calibration, the connection matrix, "
            "expressions and the timeline for takes")

    @classmethod
    def from_setting(cls, text: object) -> Workspace:
        try:
            return cls(str(text))
        except ValueError:
            return cls.RIG


EDITOR_DOCKS = ("frontViewDock", "sideViewDock", "topViewDock")
EDITOR_VIEW_MIN_WIDTH, EDITOR_VIEW_MIN_HEIGHT = 110, 100
DOCKS: dict[Workspace, tuple[str, ...]] = {
    Workspace.RIG: ("skeletonDock", "linkOptionsDock", "actionsDock", "skinSimulationDock",
                    *EDITOR_DOCKS),
    Workspace.PERFORM: ("dataGloveDock", "connectionMatrixDock", "expressionsDock",
                        "timelineDock"),
}


def workspace_of(dock_name: str) -> Workspace | None:
    """The workspace a dock belongs to."""
    return next((w for w, names in DOCKS.items() if dock_name in names), None)


def needed_width(dock: QDockWidget) -> int:
    """The width at which ``dock`` shows its body without scrolling sideways (its texts
    in the present language), with room for the vertical scroll bar."""
    scroll = dock.widget()
    if not isinstance(scroll, QScrollArea) or scroll.widget() is None:
        return dock.minimumSizeHint().width()
    bar = scroll.verticalScrollBar().sizeHint().width()
    return scroll.widget().minimumSizeHint().width() + bar + 2 * scroll.frameWidth() + 4


def needed_height(dock: QDockWidget) -> int:
    """The height at which ``dock`` shows its whole body (title bar included)."""
    scroll = dock.widget()
    body = scroll.widget() if isinstance(scroll, QScrollArea) else scroll
    title = dock.fontMetrics().height() + 8
    return (body.sizeHint().height() if body is not None else 0) + title + 4


def _share(window: QMainWindow, top: QDockWidget, fraction: float, limit: float) -> int:
    """The height of ``top`` in a column: ``fraction`` of the window, more when its body
    needs it (up to ``limit`` of the window), so short docks show whole."""
    height = window.height()
    return int(min(max(height * fraction, needed_height(top)), height * limit))


def _side_widths(window: QMainWindow, left_docks: list[QDockWidget],
                 right_docks: list[QDockWidget]) -> tuple[int, int]:
    """Left and right column: about a quarter of the window each, so the main view keeps
    half; the right one a little wider (the skin's and the matrix's spin boxes); each at
    least as wide as its docks need in the present language."""
    width = window.width()
    left = max(300, min(400, int(width * 0.24)), *(needed_width(d) for d in left_docks))
    right = max(380, min(460, int(width * 0.30)), *(needed_width(d) for d in right_docks))
    return min(left, int(width * 0.34)), min(right, int(width * 0.36))


def lay_out(window: QMainWindow, workspace: Workspace, docks: dict[str, QDockWidget]) -> None:
    """Put ``workspace``'s docks where they go at the first start and hide all others.
    ``docks``: every dock of the window by objectName."""
    left = Qt.DockWidgetArea.LeftDockWidgetArea
    right = Qt.DockWidgetArea.RightDockWidgetArea
    bottom = Qt.DockWidgetArea.BottomDockWidgetArea
    wanted = DOCKS[workspace]
    for name, dock in docks.items():
        if name in wanted:
            dock.setFloating(False)
            window.removeDockWidget(dock)  # placed again below
        else:
            # hidden but kept in the layout: saveState then records it as hidden (a dock
            # missing from a saved state is shown again by restoreState)
            if window.dockWidgetArea(dock) == Qt.DockWidgetArea.NoDockWidgetArea:
                window.addDockWidget(right, dock)
            dock.hide()
    if workspace is Workspace.RIG:
        # the side columns reach down to the status bar; the editing views sit under the
        # main view only
        window.setCorner(Qt.Corner.BottomLeftCorner, left)
        window.setCorner(Qt.Corner.BottomRightCorner, right)
        # no tabs: every dock shows its whole title and is one click away
        window.addDockWidget(left, docks["skeletonDock"])
        window.addDockWidget(left, docks["linkOptionsDock"], Qt.Orientation.Vertical)
        window.addDockWidget(right, docks["actionsDock"])
        window.addDockWidget(right, docks["skinSimulationDock"], Qt.Orientation.Vertical)
        previous = None
        for name in EDITOR_DOCKS:
            # the three views share the room under the main view: each may get narrower
            # than a view's default minimum, so a German Link Options column still fits
            docks[name].widget().setMinimumSize(EDITOR_VIEW_MIN_WIDTH, EDITOR_VIEW_MIN_HEIGHT)
            if previous is None:
                window.addDockWidget(bottom, docks[name])
            else:
                window.splitDockWidget(previous, docks[name], Qt.Orientation.Horizontal)
            previous = docks[name]
        for name in wanted:
            docks[name].show()
    else:
        # the timeline spans the whole width: its take list and channels get room
        window.setCorner(Qt.Corner.BottomLeftCorner, bottom)
        window.setCorner(Qt.Corner.BottomRightCorner, bottom)
        window.addDockWidget(left, docks["dataGloveDock"])
        window.addDockWidget(right, docks["connectionMatrixDock"])
        window.addDockWidget(right, docks["expressionsDock"], Qt.Orientation.Vertical)
        window.addDockWidget(bottom, docks["timelineDock"])
        for name in wanted:
            docks[name].show()
    size_docks(window, workspace, docks)


def size_docks(window: QMainWindow, workspace: Workspace,
               docks: dict[str, QDockWidget]) -> None:
    """The default sizes of ``workspace``'s docks for the window's present size."""
    height = window.height()
    if workspace is Workspace.RIG:
        left, right = _side_widths(
            window, [docks["skeletonDock"], docks["linkOptionsDock"]],
            [docks["actionsDock"], docks["skinSimulationDock"]])
        window.resizeDocks([docks["skeletonDock"], docks["actionsDock"]], [left, right],
                           Qt.Orientation.Horizontal)
        skeleton = _share(window, docks["skeletonDock"], 0.34, 0.45)
        window.resizeDocks([docks["skeletonDock"], docks["linkOptionsDock"]],
                           [skeleton, height - skeleton], Qt.Orientation.Vertical)
        actions = _share(window, docks["actionsDock"], 0.26, 0.40)
        window.resizeDocks([docks["actionsDock"], docks["skinSimulationDock"]],
                           [actions, height - actions], Qt.Orientation.Vertical)
        window.resizeDocks([docks["frontViewDock"]], [int(height * 0.30)],
                           Qt.Orientation.Vertical)
        views = [docks[name] for name in EDITOR_DOCKS]
        share = max(EDITOR_VIEW_MIN_WIDTH, (window.width() - left - right) // len(views))
        window.resizeDocks(views, [share] * len(views), Qt.Orientation.Horizontal)
    else:
        left, right = _side_widths(window, [docks["dataGloveDock"]],
                                   [docks["connectionMatrixDock"], docks["expressionsDock"]])
        window.resizeDocks([docks["dataGloveDock"], docks["connectionMatrixDock"]],
                           [left, right], Qt.Orientation.Horizontal)
        window.resizeDocks([docks["timelineDock"]], [int(height * 0.30)],
                           Qt.Orientation.Vertical)
        window.resizeDocks([docks["connectionMatrixDock"], docks["expressionsDock"]],
                           [int(height * 0.40), int(height * 0.18)], Qt.Orientation.Vertical)


def saved_state(value: object) -> QByteArray | None:
    return value if isinstance(value, QByteArray) and not value.isEmpty() else None
