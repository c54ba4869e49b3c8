"""The studio's main window: one puppet document, the 3D view of it, files in and out.

The window holds one :class:`StudioSession` (the puppet, its undo stack, selection, modes,
layers); the main view, the editing viewports and the thesis's docks all read it and send
edits through it, so the modified flag is the undo stack's ``cleanChanged``. It never computes
anything itself: loading goes through ``app.model.io.documents``, saving through
``app.model.io.puppet_xml``, performing through the frame worker (``app.widgets.worker``).
"""

from __future__ import annotations

import copy
import logging
import os
import time
from pathlib import Path

import numpy as np
from PySide6.QtCore import QLocale, QMimeData, QSettings, Qt, QTimer, Signal
from PySide6.QtGui import (
    QAction,
    QActionGroup,
    QCloseEvent,
    QDragEnterEvent,
    QDropEvent,
    QKeySequence,
)
from PySide6.QtWidgets import (
    QDockWidget,
    QFileDialog,
    QLabel,
    QMainWindow,
    QMenu,
    QMessageBox,
    QProgressDialog,
    QToolBar,
    QWidget,
)

from app import __version__
from app.control.live_session import (
    ApplyExpression,
    LiveSession,
    ReleaseExpression,
    SetLiveOut,
    SetMotion,
    SetSkinParams,
)
from app.devices.base import DeviceStatus
from app.model.edits import SetAttribute
from app.model.errors import OperationCancelled, PuppetFileError
from app.model.events import Topic
from app.model.io.locations import is_bundled
from app.model.puppet import Puppet
from app.widgets import app_settings
from app.widgets.docks import (
    ConnectionMatrixDock,
    DataGloveDock,
    ExpressionsDock,
    TimelineDock,
    create_docks,
)
from app.widgets.recovery import (
    RECOVERY_FOLDER,
    Recovery,
    load_recovered,
    pending_recovery,
    recovery_in_use,
)
from app.widgets.scene.editor_viewport import create_editor_docks, create_main_view
from app.widgets.session import EditMode, StudioSession
from app.widgets.take_jobs import puppet_for_thread
from app.widgets.worker import FrameSnapshot, PipelineThread
from app.widgets.workspaces import Workspace, lay_out, saved_state, size_docks

log = logging.getLogger(__name__)

PUPPET_SUFFIXES = (".xml",)
FALLBACK_MESH_SUFFIXES = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")
PROGRESS_STEPS = 1000


def mesh_suffixes() -> tuple[str, ...]:
    try:
        from app.model.io.mesh_io import MESH_SUFFIXES
    except ImportError:  # the mesh reader is optional at import time, required when opening
        return FALLBACK_MESH_SUFFIXES
    return tuple(MESH_SUFFIXES)


def openable_suffixes() -> tuple[str, ...]:
    return PUPPET_SUFFIXES + mesh_suffixes()


def load_document(path: Path, progress=None) -> Puppet:
    """Open a puppet XML or a mesh (→ a new puppet with its inner layer). Raises
    PuppetFileError for every problem, also a missing file or a reader that is absent."""
    if not path.is_file():
        raise PuppetFileError(path, "file not found" if not path.exists() else "is not a file")
    try:
        from app.model.io.documents import open_document

        return open_document(path, progress=progress)
    except ImportError as error:  # a reader missing from this installation
        log.exception("no reader for %s", path)
        raise PuppetFileError(path, f"this studio cannot read this file ({error})") from None


def save_document(puppet: Puppet, path: Path) -> None:
    try:
        from app.model.io.puppet_xml import save_puppet
    except ImportError as error:
        raise PuppetFileError(path, f"this studio cannot write puppets yet ({error})") from None
    save_puppet(puppet, path)


EDITOR_DOCKS = ("frontViewDock", "sideViewDock", "topViewDock")
LATENCY_REFRESH_MS = 500


class MainWindow(QMainWindow):
    """The studio window: one :class:`StudioSession`, the main view, the thesis's docks."""

    document_replaced = Signal()  # a different puppet is now open (or the empty one)

    def __init__(self, settings: QSettings | None = None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("mainWindow")
        self.settings = settings if settings is not None else app_settings.open_settings()
        self.session = StudioSession(parent=self)
        self._source_path: Path | None = None  # the file the document came from
        self.save_layout_on_close = True  # off for one-shot runs (screenshots)
        self.offer_recovery_on_show = True
        self.offer_start_page_on_show = False  # the interactive studio turns it on
        self._performing_spec: str | None = None  # the glove the performance reads
        self._shown_once = False
        self.pipeline: PipelineThread | None = None
        self.live: LiveSession | None = None  # the session the worker thread ticks
        self._calibration_seen = 0
        self._skin_recoveries_seen = 0  # the live performance's, when the status bar last said
        self._lost_warned = False
        self.workspace = Workspace.from_setting(
            app_settings.value(self.settings, app_settings.WORKSPACE))
        self._layout_is_default = True  # sized again once shown (docks have no room before)

        self._create_central_view()
        self.setDockNestingEnabled(True)
        self.setCorner(Qt.Corner.BottomLeftCorner, Qt.DockWidgetArea.LeftDockWidgetArea)
        self.setCorner(Qt.Corner.BottomRightCorner, Qt.DockWidgetArea.RightDockWidgetArea)
        self._create_docks()
        self._create_actions()
        self._create_menus()
        self._create_workspace_bar()
        self._create_status_bar()
        self.setAcceptDrops(True)
        self.resize(1280, 800)
        self._default_layout()
        self._restore_window()
        self.recovery = Recovery(
            self.session, app_settings.settings_directory(self.settings) / RECOVERY_FOLDER,
            float(app_settings.value(self.settings, app_settings.AUTOSAVE_SECONDS)), self)
        self.recovery.failed.connect(
            lambda reason: self.statusBar().showMessage(
                self.tr("Autosave failed: {0}").format(reason), 8000))
        self.session.modified_changed.connect(self._on_modified_changed)
        self.session.document_changed.connect(self._on_document_changed)
        self._refresh_document_views()

    # --- building -----------------------------------------------------------------------
    def _create_central_view(self) -> None:
        self.main_view = create_main_view(self.session)
        self.viewport = self.main_view.scene_view
        self.viewport_panel = self.main_view
        self.main_view.setObjectName(self.main_view.objectName() or "mainView")
        self.setCentralWidget(self.main_view)

    def _create_docks(self) -> None:
        self.editor_docks: list[QDockWidget] = list(create_editor_docks(self.session, self))
        self.docks: dict[str, QDockWidget] = create_docks(self.session, self)
        glove = self.glove_dock
        glove.device_requested.connect(self.start_performance)
        glove.disconnect_requested.connect(self.stop_performance)
        glove.guided_calibration_requested.connect(lambda: self.open_calibration_wizard())
        glove.device_spec_changed.connect(
            lambda spec: self.settings.setValue(app_settings.GLOVE_DEVICE, spec))
        self.expressions_dock.expression_chosen.connect(self._on_expression_chosen)
        self.matrix_dock.matrix_changed.connect(self._on_matrix_changed)
        timeline = self.timeline_dock
        timeline.view = self.main_view
        timeline.matrix_provider = self.matrix_dock.matrix
        timeline.record_requested.connect(self._on_record_requested)
        timeline.status_message.connect(lambda text: self.statusBar().showMessage(text, 6000))
        self.docks["skeletonDock"].status_message.connect(
            lambda text: self.statusBar().showMessage(text, 10000))

    @property
    def glove_dock(self) -> DataGloveDock:
        return self.docks["dataGloveDock"]  # type: ignore[return-value]

    @property
    def expressions_dock(self) -> ExpressionsDock:
        return self.docks["expressionsDock"]  # type: ignore[return-value]

    @property
    def matrix_dock(self) -> ConnectionMatrixDock:
        return self.docks["connectionMatrixDock"]  # type: ignore[return-value]

    @property
    def timeline_dock(self) -> TimelineDock:
        return self.docks["timelineDock"]  # type: ignore[return-value]

    def all_docks(self) -> list[QDockWidget]:
        return [*self.editor_docks, *self.docks.values()]

    def docks_by_name(self) -> dict[str, QDockWidget]:
        return {dock.objectName(): dock for dock in self.all_docks()}

    def _default_layout(self) -> None:
        """The first-start layout of the current workspace (``app.widgets.workspaces``):
        only its docks, sized for the window."""
        lay_out(self, self.workspace, self.docks_by_name())
        self._layout_is_default = True

    def _create_workspace_bar(self) -> None:
        """Rig | Perform, as Character Animator's Rig and Record: each shows only its docks."""
        bar = QToolBar(self.tr("Workspace"), self)
        bar.setObjectName("workspaceToolBar")
        bar.setMovable(False)
        bar.setFloatable(False)
        bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        bar.toggleViewAction().setToolTip(self.tr("Show or hide the workspace switcher"))
        self.addToolBar(Qt.ToolBarArea.TopToolBarArea, bar)
        self.workspace_bar = bar
        group = QActionGroup(self)
        self.workspace_actions: dict[Workspace, QAction] = {}
        for workspace, key in ((Workspace.RIG, "Ctrl+1"), (Workspace.PERFORM, "Ctrl+2")):
            action = self._action(
                f"{workspace.value}WorkspaceAction", workspace.title, workspace.tip,
                lambda _=False, w=workspace: self.set_workspace(w), QKeySequence(key),
                checkable=True)
            group.addAction(action)
            bar.addAction(action)
            self.workspace_menu.addAction(action)
            self.workspace_actions[workspace] = action
        self.workspace_actions[self.workspace].setChecked(True)

    def set_workspace(self, workspace: Workspace) -> None:
        """Show ``workspace``: the current one's arrangement is kept for coming back, the
        other's comes back as the user left it (its default layout the first time)."""
        self.workspace_actions[workspace].setChecked(True)
        if workspace is self.workspace:
            return
        self._store_workspace_state()
        self.workspace = workspace
        self.settings.setValue(app_settings.WORKSPACE, workspace.value)
        self._restore_workspace_state()

    def _workspace_key(self, workspace: Workspace) -> str:
        return (app_settings.RIG_STATE if workspace is Workspace.RIG
                else app_settings.PERFORM_STATE)

    def _store_workspace_state(self) -> None:
        self.settings.setValue(self._workspace_key(self.workspace),
                               self.saveState(app_settings.WINDOW_STATE_VERSION))

    def _restore_workspace_state(self) -> None:
        state = saved_state(self.settings.value(self._workspace_key(self.workspace)))
        if state is None or not self.restoreState(state, app_settings.WINDOW_STATE_VERSION):
            self._default_layout()
            if self.isVisible():
                size_docks(self, self.workspace, self.docks_by_name())
        else:
            self._layout_is_default = False
        self.workspace_bar.show()

    def _action(self, name: str, text: str, tip: str, slot=None, shortcut=None,
                checkable: bool = False) -> QAction:
        action = QAction(text, self)
        action.setObjectName(name)
        action.setToolTip(tip)
        action.setStatusTip(tip)
        action.setCheckable(checkable)
        if shortcut is not None:
            action.setShortcut(shortcut)
        if slot is not None:
            action.triggered.connect(slot)
        return action

    def _create_actions(self) -> None:
        self.open_action = self._action(
            "openAction", self.tr("&Open…"),
            self.tr("Open a puppet file, or a mesh to make a new puppet from it"),
            self._on_open_triggered, QKeySequence.StandardKey.Open)
        self.save_action = self._action(
            "saveAction", self.tr("&Save"), self.tr("Save the puppet with its rig"),
            self.save, QKeySequence.StandardKey.Save)
        self.save_as_action = self._action(
            "saveAsAction", self.tr("Save &As…"), self.tr("Save the puppet under a new name"),
            lambda: self.save_as(), QKeySequence.StandardKey.SaveAs)
        self.clear_recent_action = self._action(
            "clearRecentAction", self.tr("&Clear List"), self.tr("Forget the recent files"),
            self._on_clear_recent)
        self.quit_action = self._action(
            "quitAction", self.tr("&Quit"), self.tr("Close the studio"), self.close,
            QKeySequence.StandardKey.Quit)
        self.quit_action.setMenuRole(QAction.MenuRole.QuitRole)
        stack = self.session.undo_stack
        self.undo_action = stack.createUndoAction(self, self.tr("&Undo"))
        self.undo_action.setObjectName("undoAction")
        self.undo_action.setShortcut(QKeySequence.StandardKey.Undo)
        self.redo_action = stack.createRedoAction(self, self.tr("&Redo"))
        self.redo_action.setObjectName("redoAction")
        self.redo_action.setShortcut(QKeySequence.StandardKey.Redo)
        for action, tip in ((self.undo_action, self.tr("Take back the last edit")),
                            (self.redo_action, self.tr("Do the edit you took back again"))):
            action.setStatusTip(tip)
            action.setToolTip(tip)
        self.frame_all_action = self._action(
            "frameAllAction", self.tr("&Frame All"),
            self.tr("Move the camera so the whole puppet is in view"),
            self._frame_all, QKeySequence(Qt.Key.Key_F))
        self.reset_layout_action = self._action(
            "resetLayoutAction", self.tr("&Reset Layout"),
            self.tr("Put every dock back where it was at the first start"),
            self.reset_layout)
        self.perform_action = self._action(
            "performAction", self.tr("&Perform with Glove"),
            self.tr("Drive the puppet live from the chosen glove"), self._on_perform_toggled,
            QKeySequence(Qt.Key.Key_F5), checkable=True)
        self.export_action = self._action(
            "exportAction", self.tr("&Export…"),
            self.tr("Write the take the timeline plays as GLB, BVH, MP4 or a PNG sequence"),
            self._on_export_triggered, QKeySequence("Ctrl+Shift+E"))
        self.record_action = self._action(
            "recordAction", self.tr("&Record Take"),
            self.tr("Record a take from the glove (with the timeline's countdown and armed "
                    "channels); again to stop"), self._on_record_action,
            QKeySequence("Ctrl+R"))
        self.play_action = self._action(
            "playAction", self.tr("&Play / Pause Take"),
            self.tr("Play or pause the take in the timeline"),
            lambda: self.timeline_dock.toggle_play(), QKeySequence("Ctrl+Space"))
        self.about_action = self._action(
            "aboutAction", self.tr("&About Puppet Studio"),
            self.tr("Version and OpenGL information"), self._on_about)
        self.about_action.setMenuRole(QAction.MenuRole.AboutRole)
        self.mouth_assistant_action = self._action(
            "mouthAssistantAction", self.tr("&Mouth Puppet Assistant…"),
            self.tr("Rig a talking mouth puppet in one step: click the two mouth corners in "
                    "the front view, look at the proposal, accept"),
            lambda: self.open_mouth_assistant())
        self.mode_actions: dict[EditMode, QAction] = {}
        group = QActionGroup(self)
        for mode, name, text, tip, key in (
            (EditMode.EDIT, "editModeAction", self.tr("&Edit Rig"),
             self.tr("Drags edit bones, handles and ranges"), "Ctrl+E"),
            (EditMode.ANIMATION, "animationModeAction", self.tr("&Animation Mode"),
             self.tr("Moves go to the puppet: drag a part to pose it"), "Ctrl+M"),
            (EditMode.KINEMATIC, "kinematicModeAction", self.tr("&Kinematic Animation"),
             self.tr("Drag an end effector and the whole chain follows (CCD)"), "Ctrl+K"),
        ):
            action = self._action(name, text, tip,
                                  lambda _=False, m=mode: self.session.set_mode(m),
                                  QKeySequence(key), checkable=True)
            group.addAction(action)
            self.mode_actions[mode] = action
        self.mode_actions[self.session.mode].setChecked(True)
        self.session.mode_changed.connect(lambda m: self.mode_actions[m].setChecked(True))

    def _layer_names(self) -> dict[str, str]:
        return {
            "hull": self.tr("&Hull"), "wireframe": self.tr("&Wireframe"),
            "inner_points": self.tr("&Inner Layer Points"),
            "bound_points": self.tr("&Bound Points"), "bones": self.tr("B&ones"),
            "influence": self.tr("In&fluence Regions"), "boxes": self.tr("Bo&xes"),
            "ranges": self.tr("Link &Ranges"), "magnets": self.tr("&Magnets"),
            "hand": self.tr("Hand &Model"),
            "rig_in_main_view": self.tr("Rig in the Main &View"),
        }

    def _create_menus(self) -> None:
        bar = self.menuBar()
        file_menu = self._menu(bar, "fileMenu", self.tr("&File"),
                               self.tr("Open, save and recent puppets"))
        file_menu.addAction(self.open_action)
        self.recent_menu = QMenu(self.tr("Open &Recent"), self)
        self.recent_menu.setObjectName("recentMenu")
        self.recent_menu.setToolTipsVisible(True)
        self._describe_menu(self.recent_menu, self.tr("Open one of the last puppets"))
        self.recent_menu.aboutToShow.connect(self._rebuild_recent_menu)
        file_menu.addMenu(self.recent_menu)
        file_menu.addSeparator()
        file_menu.addAction(self.save_action)
        file_menu.addAction(self.save_as_action)
        file_menu.addSeparator()
        file_menu.addAction(self.export_action)
        file_menu.addSeparator()
        file_menu.addAction(self.quit_action)

        edit_menu = self._menu(bar, "editMenu", self.tr("&Edit"), self.tr("Undo and redo"))
        edit_menu.addAction(self.undo_action)
        edit_menu.addAction(self.redo_action)

        view_menu = self._menu(bar, "viewMenu", self.tr("&View"),
                               self.tr("Camera, viewports and docks"))
        view_menu.addAction(self.frame_all_action)
        view_menu.addSeparator()
        self.workspace_menu = QMenu(self.tr("&Workspace"), self)
        self.workspace_menu.setObjectName("workspaceMenu")
        self._describe_menu(self.workspace_menu,
                            self.tr("Rig to build the puppet, Perform to play it"))
        view_menu.addMenu(self.workspace_menu)
        view_menu.addSeparator()
        for dock in self.editor_docks:
            action = dock.toggleViewAction()
            if not action.statusTip():
                tip = self.tr("Show or hide the {0}").format(dock.windowTitle())
                action.setToolTip(tip)
                action.setStatusTip(tip)
            view_menu.addAction(action)
        if self.editor_docks:
            view_menu.addSeparator()
        for dock in self.docks.values():
            view_menu.addAction(dock.toggleViewAction())
        view_menu.addSeparator()
        view_menu.addAction(self.reset_layout_action)
        self.view_menu = view_menu

        input_menu = self._menu(bar, "inputMenu", self.tr("&Input"),
                                self.tr("The data glove and what it drives"))
        input_menu.addAction(self.docks["dataGloveDock"].toggleViewAction())
        input_menu.addAction(self.docks["connectionMatrixDock"].toggleViewAction())
        input_menu.addSeparator()
        input_menu.addAction(self.perform_action)
        input_menu.addSeparator()
        input_menu.addAction(self.record_action)
        input_menu.addAction(self.play_action)

        options_menu = self._menu(bar, "optionsMenu", self.tr("&Options"),
                                  self.tr("What is drawn, the skin, the language"))
        layers = QMenu(self.tr("Puppet &Visualization"), self)
        layers.setObjectName("visualizationMenu")
        self._describe_menu(layers, self.tr("Choose the layers the views draw"))
        options_menu.addMenu(layers)
        self.layer_actions: dict[str, QAction] = {}
        for name, text in self._layer_names().items():
            action = self._action(
                f"{name}LayerAction", text,
                self.tr("Show or hide this layer in the views"),
                lambda shown, n=name: self.session.set_layer(n, shown), checkable=True)
            action.setChecked(self.session.layers[name])
            layers.addAction(action)
            self.layer_actions[name] = action
        self.session.layer_toggled.connect(
            lambda n, shown: self.layer_actions[n].setChecked(shown))
        options_menu.addAction(self.docks["skinSimulationDock"].toggleViewAction())
        self.inner_layer_action = self._action(
            "innerLayerAction", self.tr("&Inner Layer…"),
            self.tr("The inner layer's density and inset, and a rebuild with them"),
            lambda: self.open_inner_layer_dialog())
        options_menu.addAction(self.inner_layer_action)
        self.live_out_action = self._action(
            "liveOutAction", self.tr("Stream over &VMC/OSC"),
            self.tr("While performing, send every frame to {0}:{1} over VMC/OSC (UDP) so other "
                    "tools can receive the performance").format(
                app_settings.value(self.settings, app_settings.LIVE_OUT_HOST),
                app_settings.value(self.settings, app_settings.LIVE_OUT_PORT)),
            self._on_live_out_toggled, checkable=True)
        self.live_out_action.setChecked(
            bool(app_settings.value(self.settings, app_settings.LIVE_OUT_ENABLED)))
        options_menu.addAction(self.live_out_action)
        self.vmc_bone_map_action = self._action(
            "vmcBoneMapAction", self.tr("VMC &Bone Map…"),
            self.tr("Which puppet part drives which humanoid bone of a VMC receiver "
                    "(sent as /VMC/Ext/Bone/Pos while streaming)"),
            lambda: self.open_vmc_bone_map())
        options_menu.addAction(self.vmc_bone_map_action)
        self.motion_action = self._action(
            "puppetMotionAction", self.tr("Whole-puppet &motion"),
            self.tr("While performing, the glove's position and orientation move and turn the "
                    "whole puppet"), self._on_motion_toggled, checkable=True)
        self.motion_action.setChecked(
            bool(app_settings.value(self.settings, app_settings.PUPPET_MOTION)))
        options_menu.addAction(self.motion_action)
        language = QMenu(self.tr("&Language"), self)
        language.setObjectName("languageMenu")
        self._describe_menu(language, self.tr("The language of the studio (switches at once)"))
        options_menu.addMenu(language)
        group = QActionGroup(self)
        chosen = str(app_settings.value(self.settings, app_settings.LANGUAGE))
        for code, text in (("", self.tr("System Language")), ("en", "English"),
                           ("de", "Deutsch")):
            action = self._action(f"language_{code or 'system'}Action", text,
                                  self.tr("Switch the studio to this language now"),
                                  lambda _=False, c=code: self._set_language(c), checkable=True)
            action.setChecked(code == chosen)
            group.addAction(action)
            language.addAction(action)

        action_menu = self._menu(bar, "actionMenu", self.tr("&Action"),
                                 self.tr("What a drag in the viewports does"))
        for action in self.mode_actions.values():
            action_menu.addAction(action)
        action_menu.addSeparator()
        action_menu.addAction(self.mouth_assistant_action)
        action_menu.addSeparator()
        action_menu.addAction(self.docks["actionsDock"].toggleViewAction())

        # the inner layer is drawn only when asked for (hundreds of dots hide the rig)
        for name in ("inner_points", "bound_points"):
            view_menu.insertAction(self.reset_layout_action, self.layer_actions[name])
        view_menu.insertSeparator(self.reset_layout_action)

        help_menu = self._menu(bar, "helpMenu", self.tr("&Help"),
                               self.tr("First steps, keyboard shortcuts, the start page"))
        self.quick_start_action = self._action(
            "quickStartAction", self.tr("&Quick Start"),
            self.tr("The first steps: open, rig, calibrate, perform, record, export"),
            lambda: self.show_quick_start(), QKeySequence(QKeySequence.StandardKey.HelpContents))
        self.shortcuts_action = self._action(
            "shortcutsAction", self.tr("&Keyboard Shortcuts"),
            self.tr("Every key of the studio"), lambda: self.show_shortcuts())
        self.start_page_action = self._action(
            "startPageAction", self.tr("&Start Page…"),
            self.tr("The bundled puppets, opening a mesh, the mouth assistant, calibration"),
            lambda: self.show_start_page())
        self.calibration_action = self._action(
            "guidedCalibrationAction", self.tr("&Guided Calibration…"),
            self.tr("Calibrate the glove step by step: open hand, fist, rest"),
            lambda: self.open_calibration_wizard())
        input_menu.insertAction(self.perform_action, self.calibration_action)
        for action in (self.quick_start_action, self.shortcuts_action, self.start_page_action):
            help_menu.addAction(action)
        help_menu.addSeparator()
        help_menu.addAction(self.about_action)
        self._rebuild_recent_menu()

    def _menu(self, bar, name: str, title: str, tip: str) -> QMenu:
        menu = bar.addMenu(title)
        menu.setObjectName(name)
        self._describe_menu(menu, tip)
        return menu

    @staticmethod
    def _describe_menu(menu: QMenu, tip: str) -> None:
        menu.menuAction().setToolTip(tip)
        menu.menuAction().setStatusTip(tip)

    def _create_status_bar(self) -> None:
        status = self.statusBar()
        status.setObjectName("statusBar")
        self.latency_label = QLabel(self)
        self.latency_label.setObjectName("latencyLabel")
        self.latency_label.setToolTip(
            self.tr("Time from a glove sample to the skin drawn: median and 99th percentile"))
        self.latency_label.hide()
        self.file_label = QLabel(self)
        self.file_label.setObjectName("fileLabel")
        self.file_label.setToolTip(self.tr("The file the puppet was opened from"))
        self.counts_label = QLabel(self)
        self.counts_label.setObjectName("countsLabel")
        self.counts_label.setToolTip(
            self.tr("Hull vertices, inner-layer points and bones of the puppet"))
        status.addPermanentWidget(self.latency_label)
        status.addPermanentWidget(self.file_label)
        status.addPermanentWidget(self.counts_label)
        self._latency_timer = QTimer(self)
        self._latency_timer.setInterval(LATENCY_REFRESH_MS)
        self._latency_timer.timeout.connect(self._show_latency)

    def _frame_all(self) -> None:
        self.main_view.frame_all()

    def _set_language(self, code: str) -> None:
        """Speak the chosen language at once: every open window's texts are retranslated
        (``app.widgets.translation.switch_language``), and the choice is kept."""
        from PySide6.QtWidgets import QApplication

        from app.widgets.translation import current_language, switch_language, wanted_language

        self.settings.setValue(app_settings.LANGUAGE, code)
        self.settings.sync()
        app = QApplication.instance()
        roots = [w for w in QApplication.topLevelWidgets() if w is self or w.isVisible()]
        switch_language(app, code or wanted_language(""), roots)
        name = QLocale(current_language(app)).nativeLanguageName() or "English"
        self.statusBar().showMessage(self.tr("The studio speaks {0} now.").format(name), 5000)

    def retranslate(self) -> None:
        """After a language switch: the texts made from data (title, file, counts)."""
        self._refresh_document_views()
        self._rebuild_recent_menu()

    # --- window state -------------------------------------------------------------------
    def _restore_window(self) -> None:
        geometry = self.settings.value(app_settings.WINDOW_GEOMETRY)
        if geometry is not None:
            self.restoreGeometry(geometry)
        self._restore_workspace_state()

    def _save_window(self) -> None:
        self.settings.setValue(app_settings.WINDOW_GEOMETRY, self.saveGeometry())
        self._store_workspace_state()
        self.settings.setValue(app_settings.WORKSPACE, self.workspace.value)
        self.settings.sync()

    def reset_layout(self) -> None:
        """The current workspace's docks back where they were at the first start."""
        self._default_layout()
        size_docks(self, self.workspace, self.docks_by_name())

    def showEvent(self, event) -> None:  # noqa: N802 (Qt override)
        super().showEvent(event)
        if not self._shown_once:
            self._shown_once = True
            if self.offer_start_page_on_show and bool(
                    app_settings.value(self.settings, app_settings.START_PAGE)):
                QTimer.singleShot(0, self, lambda: self.show_start_page())
            if self._layout_is_default:  # now the docks have the window's room to share
                size_docks(self, self.workspace, self.docks_by_name())
            if self.offer_recovery_on_show:
                QTimer.singleShot(0, self, self.offer_recovery)

    def closeEvent(self, event: QCloseEvent) -> None:  # noqa: N802 (Qt override)
        if not self._confirm_discard():
            event.ignore()
            return
        self.stop_performance()
        self.timeline_dock.shutdown()
        if self.save_layout_on_close:
            self._save_window()
        self.recovery.stop()
        self.recovery.discard()  # closed on purpose: nothing to recover next time
        event.accept()

    # --- recovery -----------------------------------------------------------------------
    def offer_recovery(self) -> bool:
        """After a crash: offer the autosaved document. Returns whether it was recovered."""
        pending = pending_recovery(self.recovery.folder)
        if pending is None or (pending.pid == os.getpid()
                               and recovery_in_use(pending, excluding=self.recovery)):
            return False
        when = time.strftime("%Y-%m-%d %H:%M", time.localtime(pending.saved_at))
        name = pending.name or self.tr("Untitled")
        answer = QMessageBox.question(
            self, self.tr("Recover unsaved work?"),
            self.tr("The studio did not close properly last time. Unsaved changes to {0} "
                    "were kept at {1}. Recover them?").format(name, when),
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.Discard,
            QMessageBox.StandardButton.Yes)
        if answer != QMessageBox.StandardButton.Yes:
            self.recovery.discard()
            return False
        try:
            puppet = load_recovered(pending)
        except PuppetFileError as error:
            self._show_file_error(self.tr("Cannot recover"), pending.puppet_file, error)
            self.recovery.discard()
            return False
        self.set_puppet(puppet, source=pending.source)
        self.recovery.source = pending.source
        self._mark_recovered()
        self.statusBar().showMessage(self.tr("Recovered {0}: save it to keep it.")
                                     .format(name), 8000)
        return True

    def _mark_recovered(self) -> None:
        """A recovered document is unsaved work: modified until the user saves it."""
        stack = self.session.undo_stack
        stack.resetClean()  # clean index −1: modified whatever is undone or redone
        self._on_modified_changed(True)

    # --- the document -------------------------------------------------------------------
    @property
    def puppet(self) -> Puppet:
        return self.session.puppet

    @property
    def is_modified(self) -> bool:
        return self.session.is_modified

    @property
    def source_path(self) -> Path | None:
        return self._source_path

    def open_inner_layer_dialog(self):
        from app.widgets.inner_layer_dialog import InnerLayerDialog

        dialog = InnerLayerDialog(self.session, self)
        dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        self.inner_layer_dialog = dialog
        dialog.show()
        return dialog

    def open_mouth_assistant(self):
        """Show the front view and the mouth-puppet assistant beside it (non-modal)."""
        from app.widgets.mouth_assistant_dialog import MouthAssistantDialog

        if self.session.puppet.hull is None:
            self.statusBar().showMessage(
                self.tr("Open a mesh first: the assistant rigs the puppet's mouth"), 6000)
            return None
        dock = next(d for d in self.editor_docks if d.objectName() == "frontViewDock")
        if not dock.isVisible():
            self.set_workspace(Workspace.RIG)  # the editing views are Rig's
        dock.show()
        dock.raise_()
        dialog = MouthAssistantDialog(self.session, dock.widget().scene_view, self)
        dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        dialog.accepted_rig.connect(lambda text: self.statusBar().showMessage(text, 8000))
        self.mouth_assistant = dialog
        dialog.show()
        return dialog

    def set_puppet(self, puppet: Puppet, source: Path | None = None) -> None:
        """Make ``puppet`` the open document (unmodified, with a fresh undo history). A
        glove that was connected stays connected: the performance goes on with the new
        puppet (its calibration comes along through the glove's saved profile)."""
        keep = self._performing_spec if self.live is not None else None
        if keep is not None and keep.startswith("take:"):
            keep = None  # a replayed take belonged to the old puppet
        self.stop_performance()
        self.session.set_puppet(puppet)
        self._source_path = source if source is not None else puppet.path
        self.recovery.source = self._source_path
        self.recovery.discard()
        self._refresh_document_views()
        self.document_replaced.emit()
        if keep is not None:
            self.start_performance(keep)
        if puppet.hull is None:
            self.statusBar().showMessage(
                self.tr("This puppet has no hull (rig only): the 3D view stays empty."))

    def _on_document_changed(self, topic: str) -> None:
        if topic == Topic.SKIN and self.pipeline is not None:
            self._apply_skin_live()
        self._refresh_document_views()

    def _on_modified_changed(self, modified: bool) -> None:
        self.setWindowModified(modified)

    def _document_name(self) -> str:
        if self.puppet.name:
            return self.puppet.name
        if self._source_path is not None:
            return self._source_path.stem
        return self.tr("Untitled")

    def _refresh_document_views(self) -> None:
        self.setWindowTitle(self.tr("{0}[*] — Puppet Studio").format(self._document_name()))
        self.setWindowModified(self.is_modified)
        if self._source_path is None:
            self.file_label.setText(self.tr("No file"))
        elif self.puppet.path is None:
            self.file_label.setText(self.tr("{0} (new puppet, not saved yet)")
                                    .format(self._source_path.name))
        else:
            self.file_label.setText(self._source_path.name)
        self.file_label.setStatusTip(str(self._source_path or ""))
        puppet = self.puppet
        vertices = 0 if puppet.hull is None else len(puppet.hull.vertices)
        inner = 0 if puppet.inner_layer is None else len(puppet.inner_layer.points)
        self.counts_label.setText(
            self.tr("{0} vertices · {1} inner points · {2} bones")
            .format(f"{vertices:,}", f"{inner:,}", len(puppet.rig.bones)))

    # --- performing ---------------------------------------------------------------------
    @property
    def performing(self) -> bool:
        return self.pipeline is not None

    def _on_perform_toggled(self, on: bool) -> None:
        if on:
            spec = self.glove_dock.chosen_spec() or str(
                app_settings.value(self.settings, app_settings.GLOVE_DEVICE))
            if not self.start_performance(str(spec)):
                self.perform_action.setChecked(False)
        else:
            self.stop_performance()

    def start_performance(self, spec: str) -> bool:
        """Open the glove ``spec`` and run the live session on the worker thread. Without
        a rig that can be performed the bars still move (glove input only)."""
        from app.devices.base import DeviceError
        from app.devices.registry import open_device
        from app.takes.headless import headless_device

        self.stop_performance()
        try:
            # a take plays one recorded frame per tick of the worker (not on the device's own
            # clock), so it gives the studio the same hull as ``perform`` bit for bit
            device = headless_device(spec) if spec.startswith("take:") else open_device(spec)
        except DeviceError as error:
            QMessageBox.critical(self, self.tr("Cannot use the glove"), str(error))
            return False
        session, problem = self._build_session(device)
        if problem:
            self.statusBar().showMessage(
                self.tr("Reading the glove only: {0}").format(problem), 8000)
        self.live = session
        self._calibration_seen = session.calibration_version
        self._skin_recoveries_seen = 0
        if not problem:
            self.timeline_dock.attach_source(session)
        rate = float(app_settings.value(self.settings, app_settings.PIPELINE_RATE_HZ))
        display = float(app_settings.value(self.settings, app_settings.DISPLAY_RATE_HZ))
        self.pipeline = PipelineThread(session, rate, display, self)
        self.pipeline.snapshot_ready.connect(self._on_snapshot)
        self.pipeline.failed.connect(self._on_pipeline_failed)
        self.glove_dock.set_input(session)
        self._performing_spec = spec
        self.settings.setValue(app_settings.GLOVE_DEVICE, spec)
        self._lost_warned = False
        self.pipeline.start()
        self.latency_label.setText(self.tr("Latency: measuring…"))
        self.latency_label.show()
        self._latency_timer.start()
        self.perform_action.setChecked(True)
        return True

    def _build_session(self, device) -> tuple[LiveSession, str]:
        """The live session for ``device``: performing the puppet, or (with the reason why
        it cannot be performed) reading the glove only."""
        from app.control.performance import PerformanceConfig
        from app.control.puppet_motion import MotionParams

        config = PerformanceConfig(motion=MotionParams(enabled=self.motion_action.isChecked()))
        common = dict(filter_settings=self.glove_dock.filter_settings(),
                      profile_store=self.glove_dock.store, config=config)
        puppet = self.puppet
        problem = ""
        if puppet.hull is None or puppet.inner_layer is None:
            problem = self.tr("the puppet has no hull to move")
        else:
            try:
                # the worker thread gets its own rig, hand and skin (GUI edits cannot race
                # it); hull and inner layer are only read
                return LiveSession(puppet_for_thread(puppet), device,
                                   matrix=self.matrix_dock.matrix(),
                                   live_out=self._live_out_sender(), **common), ""
            except (ValueError, KeyError, IndexError) as error:
                problem = str(error)
        return LiveSession(puppet_for_thread(puppet), device, glove_only=True,
                           **common), problem

    def _live_out_sender(self):
        """A VMC/OSC sender for the performance when streaming is on, else None."""
        if not self.live_out_action.isChecked():
            return None
        from app.devices.vmc_out import VmcSender, part_names_for, rig_geometry
        from app.widgets.vmc_bone_map import load_bone_map

        host = str(app_settings.value(self.settings, app_settings.LIVE_OUT_HOST))
        port = int(app_settings.value(self.settings, app_settings.LIVE_OUT_PORT))
        names = part_names_for(self.puppet.rig)
        humanoid = load_bone_map(self.settings, self.puppet.name or "puppet",
                                 list(names.values()))
        parents, heads = rig_geometry(self.puppet.rig)
        try:
            return VmcSender(host, port, names, humanoid=humanoid, parents=parents,
                             heads=heads)
        except (OSError, ValueError) as error:
            self.statusBar().showMessage(
                self.tr("Cannot stream to {0}:{1}: {2}").format(host, port, error), 8000)
            return None

    def open_vmc_bone_map(self) -> None:
        """Options → VMC Bone Map…: edit this puppet's map; a running stream takes it now."""
        from app.devices.vmc_out import part_names_for
        from app.widgets.vmc_bone_map import edit_bone_map

        names = list(part_names_for(self.puppet.rig).values())
        if edit_bone_map(self.settings, self.puppet.name or "puppet", names, self) is None:
            return
        if self.live is not None and self.live_out_action.isChecked():
            self.live.submit(SetLiveOut(self._live_out_sender()))

    def _on_live_out_toggled(self, on: bool) -> None:
        self.settings.setValue(app_settings.LIVE_OUT_ENABLED, on)
        if self.live is not None:  # the session closes the sender it had
            self.live.submit(SetLiveOut(self._live_out_sender()))

    def _on_motion_toggled(self, on: bool) -> None:
        from app.control.puppet_motion import MotionParams

        self.settings.setValue(app_settings.PUPPET_MOTION, on)
        if self.live is not None:
            self.live.submit(SetMotion(MotionParams(enabled=on)))

    def stop_performance(self) -> None:
        self.timeline_dock.attach_source(None)  # a take being recorded is kept
        pipeline, self.pipeline = self.pipeline, None
        self._latency_timer.stop()
        self.latency_label.hide()
        if pipeline is not None:
            if not pipeline.stop():
                log.error("the frame pipeline thread did not stop")
            pipeline.deleteLater()
        self.live = None
        self.glove_dock.set_input(None)
        self.perform_action.setChecked(False)
        if self.puppet.hull is not None:  # back to the rest pose of the edited puppet
            self.main_view.set_frame(self.puppet.hull.vertices)

    def _on_snapshot(self, snapshot: FrameSnapshot) -> None:
        readout = snapshot.glove
        self.glove_dock.show_readout(readout)  # type: ignore[arg-type]
        if readout is not None:
            self._check_device(readout.status)  # type: ignore[attr-defined]
        if snapshot.calibration_version != self._calibration_seen and self.live is not None:
            self._calibration_seen = snapshot.calibration_version
            self._store_calibration(self.live.profile_copy)
        if snapshot.skin_recoveries > self._skin_recoveries_seen:
            self.statusBar().showMessage(self.tr(
                "The skin simulation blew up and was put back to its last good state "
                "({0} times): lower the spring constant or the timestep in Skin Simulation")
                .format(snapshot.skin_recoveries), 8000)
        self._skin_recoveries_seen = snapshot.skin_recoveries
        if snapshot.vertices.size and not self.timeline_dock.playing:
            vertices, normals = snapshot.vertices, snapshot.normals
            T = snapshot.puppet_transform
            if not np.array_equal(T, np.eye(4)):  # whole-puppet motion, drawn on top
                vertices = vertices @ T[:3, :3].T + T[:3, 3]
                normals = None if normals is None else normals @ T[:3, :3].T
            self.main_view.set_frame(vertices, normals)

    def _store_calibration(self, profile) -> None:
        """A calibration captured while performing goes into the puppet (its GLOVEPROFILE),
        one undo step per capture."""
        if profile == self.puppet.glove_profile:
            return
        self.session.push(SetAttribute(self.puppet, "glove_profile", profile,
                                       topic=Topic.GLOVE_PROFILE,
                                       text=self.tr("Capture glove calibration")))

    def _check_device(self, status: DeviceStatus) -> None:
        if status is DeviceStatus.LOST and not self._lost_warned:
            self._lost_warned = True
            self.statusBar().showMessage(self.tr("The glove was lost; waiting for it…"))
            box = QMessageBox(QMessageBox.Icon.Warning, self.tr("Glove lost"),
                              self.tr("The glove stopped sending. The puppet holds its pose, "
                                      "then returns to rest; plug the glove back in to go on."),
                              QMessageBox.StandardButton.Ok, self)
            box.setObjectName("gloveLostDialog")
            box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
            box.setWindowModality(Qt.WindowModality.NonModal)  # the show goes on meanwhile
            box.show()
        elif status is DeviceStatus.LIVE and self._lost_warned:
            self._lost_warned = False
            self.statusBar().showMessage(self.tr("The glove is back."), 4000)

    def _on_pipeline_failed(self, reason: str) -> None:
        log.error("frame pipeline failed: %s", reason)
        self.stop_performance()
        QMessageBox.critical(self, self.tr("Performance stopped"),
                             self.tr("The performance stopped because of an error:\n\n{0}")
                             .format(reason))

    def _show_latency(self) -> None:
        if self.pipeline is None:
            return
        latency = self.pipeline.latency()
        if latency is None:
            return
        p50, p99 = latency
        self.latency_label.setText(self.tr("Latency p50 {0:.1f} ms · p99 {1:.1f} ms")
                                   .format(1000 * p50, 1000 * p99))

    def _apply_skin_live(self) -> None:
        """Skin parameters take effect in the running performance at once."""
        if self.live is not None:
            self.live.submit(SetSkinParams(copy.deepcopy(self.puppet.skin)))

    def _on_expression_chosen(self, preset) -> None:
        """An expression latches until another is chosen; "Normal" (or the dock's Live
        Glove button, ``preset`` None) hands the mouth back to the glove."""
        if preset is None or preset.name.lower() == "normal":
            if self.live is not None:
                self.live.submit(ReleaseExpression())
            self.statusBar().showMessage(self.tr("Expression: the live glove"), 3000)
            return
        if self.live is not None:
            self.live.submit(ApplyExpression(preset.name))
        self.statusBar().showMessage(self.tr("Expression: {0}").format(preset.name), 3000)

    def _on_matrix_changed(self, matrix) -> None:
        if self.live is not None:
            self.statusBar().showMessage(
                self.tr("The new connection matrix is used from the next performance."), 4000)

    # --- takes ---------------------------------------------------------------------------
    def _on_record_action(self) -> None:
        if self.timeline_dock.recording:
            self.timeline_dock.stop_recording()
        else:
            self._on_record_requested()

    def _on_record_requested(self) -> None:
        """Record: connect the glove chosen in the Data Glove dock first when needed."""
        if not self.timeline_dock.can_record:
            spec = self.glove_dock.chosen_spec() or str(
                app_settings.value(self.settings, app_settings.GLOVE_DEVICE))
            if not self.start_performance(str(spec)):
                return
        if not self.timeline_dock.can_record:
            QMessageBox.warning(self, self.tr("Cannot record"),
                                self.tr("This puppet cannot be performed, so there is nothing "
                                        "to record (it needs a hull and a rig)."))
            return
        if not self.timeline_dock.isVisible():
            self.set_workspace(Workspace.PERFORM)  # where the timeline is
        self.timeline_dock.show()
        self.timeline_dock.raise_()
        self.timeline_dock.start_recording()

    def _on_export_triggered(self) -> None:
        from app.widgets.export_dialog import ask_export_options

        source = self.timeline_dock.take_factory()
        if source is None or self.puppet.hull is None:
            QMessageBox.information(
                self, self.tr("Nothing to export"),
                self.tr("Record a take or select one in the timeline first."))
            return
        name, _ = source
        folder = self._source_path.parent if self._source_path else Path.home()
        stem = f"{self._document_name()}-{name}".replace(" + ", "+")
        options = ask_export_options(name, folder / f"{stem}.glb", self)
        if options is not None:
            self.export_take(options)

    def export_take(self, options) -> Path | None:
        """Export what the timeline plays (``app.widgets.take_jobs.ExportOptions``) with a
        progress dialog that can be cancelled. Returns what was written, or None."""
        from app.widgets.export_dialog import run_export
        from app.widgets.video_export import view_look

        source = self.timeline_dock.take_factory()
        if source is None:
            return None
        self.timeline_dock.pause()
        # a video is framed as the main view shows the puppet (camera, floor grid)
        written = run_export(self, self.puppet, source[1], options, view_look(self.viewport))
        if written is not None:
            from app.widgets.export_notice import notify_exported

            self.statusBar().showMessage(self.tr("Exported {0}").format(written.name), 6000)
            self.export_notice = notify_exported(self, written)
        return written

    # --- opening ------------------------------------------------------------------------
    def open_file(self, path: str | Path, confirm: bool = True) -> bool:
        """Open a puppet or mesh file. On a bad file an error dialog names it and the
        current document stays as it was. Returns whether the file was opened."""
        path = Path(path)
        if confirm and not self._confirm_discard():
            return False
        try:
            puppet = self._load_with_progress(path)
        except OperationCancelled:
            self.statusBar().showMessage(
                self.tr("Opening {0} was cancelled; nothing changed").format(path.name), 5000)
            return False
        except PuppetFileError as error:
            log.warning("cannot open %s", error)
            self._show_file_error(self.tr("Cannot open puppet"), path, error)
            if not path.exists():
                self._prune_recent()
            return False
        self.set_puppet(puppet, source=path.resolve())
        self._add_recent(path)
        self.statusBar().showMessage(self.tr("Opened {0}").format(path.name), 5000)
        if puppet.load_warnings:
            # the file opened with values changed (old skin values clamped): say which
            for line in puppet.load_warnings:
                log.warning("%s", line)
            self.statusBar().showMessage(
                self.tr("Opened {0}, with {1} value(s) changed: {2}").format(
                    path.name, len(puppet.load_warnings), puppet.load_warnings[0]), 15000)
        return True

    def _load_with_progress(self, path: Path) -> Puppet:
        dialog = QProgressDialog(self)
        dialog.setObjectName("openProgressDialog")
        dialog.setWindowTitle(self.tr("Opening {0}").format(path.name))
        dialog.setLabelText(self.tr("Opening {0}…").format(path.name))
        dialog.setCancelButtonText(self.tr("Cancel"))
        dialog.setRange(0, PROGRESS_STEPS)
        dialog.setWindowModality(Qt.WindowModality.WindowModal)
        dialog.setMinimumDuration(400)  # quick files never flash a dialog
        dialog.setAutoClose(False)
        dialog.setAutoReset(False)

        def progress(fraction: float, message: str) -> None:
            # the loader builds a fresh document, so stopping it here leaves nothing behind
            if dialog.wasCanceled():
                raise OperationCancelled(str(path))
            if message:
                dialog.setLabelText(f"{path.name}: {message}")
            dialog.setValue(int(max(0.0, min(1.0, fraction)) * PROGRESS_STEPS))

        try:
            return load_document(path, progress=progress)
        finally:
            dialog.reset()  # also stops its "show after minimumDuration" timer
            dialog.close()
            dialog.deleteLater()

    def _show_file_error(self, title: str, path: Path, error: PuppetFileError) -> None:
        text = self.tr("The file {0} could not be used.").format(path.name)
        problem = error.message
        if error.line is not None:
            problem = self.tr("Line {0}: {1}").format(error.line, error.message)
        box_text = f"{text}\n\n{problem}\n\n{error.path}"
        QMessageBox.critical(self, title, box_text)

    def _on_open_triggered(self) -> None:
        patterns = " ".join(f"*{s}" for s in openable_suffixes())
        meshes = " ".join(f"*{s}" for s in mesh_suffixes())
        filters = ";;".join([
            self.tr("Puppets and meshes ({0})").format(patterns),
            self.tr("Puppets (*.xml)"),
            self.tr("Meshes ({0})").format(meshes),
            self.tr("All files (*)"),
        ])
        start = str(self.settings.value(app_settings.LAST_DIRECTORY, "") or "")
        name, _ = QFileDialog.getOpenFileName(self, self.tr("Open Puppet"), start, filters)
        if name:
            self.settings.setValue(app_settings.LAST_DIRECTORY, str(Path(name).parent))
            self.open_file(name)

    # --- saving -------------------------------------------------------------------------
    def save(self) -> bool:
        # A bundled sample lives in the install folder: saving asks where the user's copy
        # goes instead of writing there.
        if self.puppet.path is None or is_bundled(self.puppet.path):
            return self.save_as()
        return self._save_to(Path(self.puppet.path))

    def save_as(self, path: str | Path | None = None) -> bool:
        if path is None:
            bundled = self.puppet.path is not None and is_bundled(self.puppet.path)
            start = str(self._suggested_save_path() if bundled or self.puppet.path is None
                        else self.puppet.path)
            name, _ = QFileDialog.getSaveFileName(
                self, self.tr("Save Puppet As"), start, self.tr("Puppets (*.xml)"))
            if not name:
                return False
            path = name
        path = Path(path)
        if path.suffix.lower() not in PUPPET_SUFFIXES:
            path = path.with_name(path.name + ".xml")
        return self._save_to(path)

    def _suggested_save_path(self) -> Path:
        source = self._source_path
        folder = source.parent if source and not is_bundled(source) else Path.home()
        return folder / f"{self._document_name()}.xml"

    def _save_to(self, path: Path) -> bool:
        try:
            save_document(self.puppet, path)
        except PuppetFileError as error:
            self._show_file_error(self.tr("Cannot save puppet"), path, error)
            return False
        except OSError as error:
            message = error.strerror or str(error)
            self._show_file_error(self.tr("Cannot save puppet"), path,
                                  PuppetFileError(path, message))
            return False
        self.puppet.path = path.resolve()
        self._source_path = self.puppet.path
        self.recovery.source = self._source_path
        self.session.mark_saved()
        self.recovery.discard()
        self._refresh_document_views()
        self._add_recent(path)
        self.timeline_dock.puppet_saved()
        self.statusBar().showMessage(self.tr("Saved {0}").format(path.name), 5000)
        return True

    def _confirm_discard(self) -> bool:
        """True when the current document may be replaced (saved, or the user says so)."""
        if not self.is_modified:
            return True
        answer = QMessageBox.question(
            self, self.tr("Unsaved changes"),
            self.tr("{0} has unsaved changes. Save them first?").format(self._document_name()),
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
            | QMessageBox.StandardButton.Cancel,
            QMessageBox.StandardButton.Save,
        )
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

    # --- recent files -------------------------------------------------------------------
    def recent_files(self) -> list[Path]:
        return app_settings.recent_files(self.settings)

    def _add_recent(self, path: Path) -> None:
        app_settings.add_recent_file(self.settings, path)
        self._rebuild_recent_menu()

    def _prune_recent(self) -> list[Path]:
        missing = app_settings.prune_recent_files(self.settings)
        if missing:
            names = ", ".join(p.name for p in missing)
            self.statusBar().showMessage(
                self.tr("Removed from the recent files because they no longer exist: {0}")
                .format(names), 8000)
        return missing

    def _rebuild_recent_menu(self) -> None:
        self._prune_recent()  # says in the status bar which ones went
        menu = self.recent_menu
        menu.clear()
        paths = self.recent_files()
        for number, path in enumerate(paths, start=1):
            action = QAction(f"&{number} {path.name}", menu)
            action.setObjectName(f"recentFileAction{number}")
            action.setToolTip(str(path))
            action.setStatusTip(self.tr("Open {0}").format(str(path)))
            action.setData(str(path))
            action.triggered.connect(lambda _=False, p=path: self.open_file(p))
            menu.addAction(action)
        if not paths:
            empty = QAction(self.tr("No recent files"), menu)
            empty.setObjectName("noRecentFilesAction")
            empty.setEnabled(False)
            empty.setToolTip(self.tr("Files you open or save appear here"))
            empty.setStatusTip(self.tr("Files you open or save appear here"))
            menu.addAction(empty)
        menu.addSeparator()
        menu.addAction(self.clear_recent_action)
        self.clear_recent_action.setEnabled(bool(paths))

    def _on_clear_recent(self) -> None:
        app_settings.set_recent_files(self.settings, [])
        self._rebuild_recent_menu()

    # --- drag and drop ------------------------------------------------------------------
    @staticmethod
    def dropped_path(mime: QMimeData) -> Path | None:
        """The first local file in ``mime`` the studio can open."""
        if not mime.hasUrls():
            return None
        suffixes = openable_suffixes()
        for url in mime.urls():
            if url.isLocalFile():
                path = Path(url.toLocalFile())
                if path.suffix.lower() in suffixes:
                    return path
        return None

    def dragEnterEvent(self, event: QDragEnterEvent) -> None:  # noqa: N802 (Qt override)
        if self.dropped_path(event.mimeData()) is not None:
            event.acceptProposedAction()
        else:
            event.ignore()

    def dragMoveEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if self.dropped_path(event.mimeData()) is not None:
            event.acceptProposedAction()
        else:
            event.ignore()

    def dropEvent(self, event: QDropEvent) -> None:  # noqa: N802 (Qt override)
        path = self.dropped_path(event.mimeData())
        if path is None:
            event.ignore()
            return
        event.acceptProposedAction()
        # open after the drop returns: a modal dialog inside the drop would stall the source
        QTimer.singleShot(0, self, lambda: self.open_file(path))

    # --- help ---------------------------------------------------------------------------
    def show_quick_start(self):
        from app.widgets.help_dialogs import QuickStartDialog

        dialog = QuickStartDialog(self)
        dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        self.quick_start_dialog = dialog
        dialog.show()
        return dialog

    def show_shortcuts(self):
        from app.widgets.help_dialogs import ShortcutsDialog

        actions = []
        for menu_action in self.menuBar().actions():
            menu = menu_action.menu()
            if menu is not None:
                actions.extend(_menu_actions(menu))
        dialog = ShortcutsDialog(actions, self)
        dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        self.shortcuts_dialog = dialog
        dialog.show()
        return dialog

    def show_start_page(self):
        """The bundled puppets as pictures, opening a mesh, the mouth assistant, the guided
        calibration (non-modal: the studio stays usable behind it)."""
        from app.widgets.start_page import StartPage

        page = StartPage(self.settings, self)
        page.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        page.puppet_chosen.connect(lambda path: self.open_file(path))
        page.open_mesh_requested.connect(self._on_open_triggered)
        page.mouth_assistant_requested.connect(lambda: self.open_mouth_assistant())
        page.calibration_requested.connect(lambda: self.open_calibration_wizard())
        page.quick_start_requested.connect(lambda: self.show_quick_start())
        self.start_page = page
        page.show()
        return page

    def open_calibration_wizard(self, seconds: float | None = None):
        """The guided calibration in the Perform workspace; connects the chosen glove
        first when none is connected."""
        from app.widgets.calibration_wizard import STEP_SECONDS, CalibrationWizard

        self.set_workspace(Workspace.PERFORM)
        if self.live is None:
            spec = self.glove_dock.chosen_spec() or str(
                app_settings.value(self.settings, app_settings.GLOVE_DEVICE))
            self.start_performance(str(spec))
        wizard = CalibrationWizard(self.glove_dock, self,
                                   seconds=STEP_SECONDS if seconds is None else seconds)
        wizard.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        self.calibration_wizard = wizard
        wizard.show()
        return wizard

    def _on_about(self) -> None:
        gl = self.viewport.error or self.tr("OpenGL 3.3 core view")
        QMessageBox.about(
            self, self.tr("About Puppet Studio"),
            self.tr("<b>Puppet Studio</b> {0}<br><br>Rig any 3D puppet model and perform it "
                    "live with the mouse or a data glove, with a physical skin.<br><br>"
                    "After D. Bierwirth, Bauhaus-Universität Weimar, 2008.<br><br>"
                    "Qt {1} · {2}").format(__version__, _qt_version(), gl))


def _menu_actions(menu: QMenu) -> list[QAction]:
    """A menu's actions, its submenus' too, in order."""
    out: list[QAction] = []
    for action in menu.actions():
        if action.menu() is not None:
            out.extend(_menu_actions(action.menu()))
        elif not action.isSeparator():
            out.append(action)
    return out


def _qt_version() -> str:
    from PySide6 import __version__ as pyside_version

    return pyside_version

