"""The studio's main window: one puppet document, the 3D view of it, files in and out.

The window owns the current :class:`Puppet`; it listens to the document's change events
(psygnal) instead of polling, and never computes anything itself: loading goes through
``app.model.io.documents``, saving through ``app.model.io.puppet_xml``.
"""

from __future__ import annotations

import logging
from pathlib import Path

from PySide6.QtCore import QMimeData, QSettings, Qt, QTimer, Signal
from PySide6.QtGui import (
    QAction,
    QCloseEvent,
    QDragEnterEvent,
    QDropEvent,
    QKeySequence,
)
from PySide6.QtWidgets import (
    QFileDialog,
    QLabel,
    QMainWindow,
    QMenu,
    QMessageBox,
    QProgressDialog,
    QWidget,
)

from app import __version__
from app.model.errors import PuppetFileError
from app.model.puppet import Puppet
from app.widgets import app_settings
from app.widgets.viewport import ViewportPanel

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


class MainWindow(QMainWindow):
    """The studio window holding the current puppet document."""

    document_replaced = Signal()  # a different puppet is now open (or the empty one)

    def __init__(self, settings: QSettings | None = None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("mainWindow")
        self.settings = settings if settings is not None else app_settings.open_settings()
        self.puppet = Puppet()
        self._source_path: Path | None = None  # the file the document came from
        self._modified = False
        self.save_layout_on_close = True  # off for one-shot runs (screenshots)

        self.viewport_panel = ViewportPanel(self)
        self.viewport = self.viewport_panel.viewport
        self.setCentralWidget(self.viewport_panel)
        self._create_actions()
        self._create_menus()
        self._create_status_bar()
        self.setAcceptDrops(True)
        self.resize(1280, 800)
        self._restore_window()
        self._connect_document()
        self._refresh_document_views()

    # --- building -----------------------------------------------------------------------
    def _action(self, name: str, text: str, tip: str, slot, shortcut=None) -> QAction:
        action = QAction(text, self)
        action.setObjectName(name)
        action.setToolTip(tip)
        action.setStatusTip(tip)
        if shortcut is not None:
            action.setShortcut(shortcut)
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
        self.frame_all_action = self._action(
            "frameAllAction", self.tr("&Frame All"),
            self.tr("Move the camera so the whole puppet is in view"),
            self.viewport.frame_all, QKeySequence(Qt.Key.Key_F))
        self.about_action = self._action(
            "aboutAction", self.tr("&About Puppet Studio"),
            self.tr("Version and OpenGL information"), self._on_about)
        self.about_action.setMenuRole(QAction.MenuRole.AboutRole)

    def _create_menus(self) -> None:
        bar = self.menuBar()
        file_menu = bar.addMenu(self.tr("&File"))
        file_menu.setObjectName("fileMenu")
        self._describe_menu(file_menu, self.tr("Open, save and recent puppets"))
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
        file_menu.addAction(self.quit_action)
        view_menu = bar.addMenu(self.tr("&View"))
        view_menu.setObjectName("viewMenu")
        self._describe_menu(view_menu, self.tr("Camera and display"))
        view_menu.addAction(self.frame_all_action)
        help_menu = bar.addMenu(self.tr("&Help"))
        help_menu.setObjectName("helpMenu")
        self._describe_menu(help_menu, self.tr("About the studio"))
        help_menu.addAction(self.about_action)
        self._rebuild_recent_menu()

    @staticmethod
    def _describe_menu(menu: QMenu, tip: str) -> None:
        menu.menuAction().setToolTip(tip)
        menu.menuAction().setStatusTip(tip)

    def _create_status_bar(self) -> None:
        status = self.statusBar()
        status.setObjectName("statusBar")
        self.file_label = QLabel(self)
        self.file_label.setObjectName("fileLabel")
        self.file_label.setToolTip(self.tr("The file the puppet was opened from"))
        self.counts_label = QLabel(self)
        self.counts_label.setObjectName("countsLabel")
        self.counts_label.setToolTip(
            self.tr("Hull vertices, inner-layer points and bones of the puppet"))
        status.addPermanentWidget(self.file_label)
        status.addPermanentWidget(self.counts_label)

    # --- window state -------------------------------------------------------------------
    def _restore_window(self) -> None:
        geometry = self.settings.value(app_settings.WINDOW_GEOMETRY)
        if geometry is not None:
            self.restoreGeometry(geometry)
        state = self.settings.value(app_settings.WINDOW_STATE)
        if state is not None:
            self.restoreState(state, app_settings.WINDOW_STATE_VERSION)

    def _save_window(self) -> None:
        self.settings.setValue(app_settings.WINDOW_GEOMETRY, self.saveGeometry())
        self.settings.setValue(
            app_settings.WINDOW_STATE, self.saveState(app_settings.WINDOW_STATE_VERSION))
        self.settings.sync()

    def closeEvent(self, event: QCloseEvent) -> None:  # noqa: N802 (Qt override)
        if not self._confirm_discard():
            event.ignore()
            return
        if self.save_layout_on_close:
            self._save_window()
        self._disconnect_document()
        event.accept()

    # --- the document -------------------------------------------------------------------
    @property
    def is_modified(self) -> bool:
        return self._modified

    @property
    def source_path(self) -> Path | None:
        return self._source_path

    def set_puppet(self, puppet: Puppet, source: Path | None = None) -> None:
        """Make ``puppet`` the open document (unmodified)."""
        self._disconnect_document()
        self.puppet = puppet
        self._source_path = source if source is not None else puppet.path
        self._modified = False
        self._connect_document()
        self.viewport.set_hull(puppet.hull)
        self._refresh_document_views()
        self.document_replaced.emit()
        if puppet.hull is None:
            self.statusBar().showMessage(
                self.tr("This puppet has no hull (rig only): the 3D view stays empty."))

    def _connect_document(self) -> None:
        self.puppet.events.changed.connect(self._on_document_changed)

    def _disconnect_document(self) -> None:
        self.puppet.events.changed.disconnect(self._on_document_changed)

    def _on_document_changed(self, topic: str) -> None:
        if topic == "hull":
            self.viewport.set_hull(self.puppet.hull, frame=False)
        if topic != "path":
            self._modified = True
        self._refresh_document_views()

    def _document_name(self) -> str:
        if self.puppet.name:
            return self.puppet.name
        if self._source_path is not None:
            return self._source_path.stem
        return self.tr("Untitled")

    def _refresh_document_views(self) -> None:
        self.setWindowTitle(self.tr("{0}[*] — Puppet Studio").format(self._document_name()))
        self.setWindowModified(self._modified)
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

    # --- opening ------------------------------------------------------------------------
    def open_file(self, path: str | Path, confirm: bool = True) -> bool:
        """Open a puppet or mesh file. On a bad file an error dialog names it and the
        current document stays as it was. Returns whether the file was opened."""
        path = Path(path)
        if confirm and not self._confirm_discard():
            return False
        try:
            puppet = self._load_with_progress(path)
        except PuppetFileError as error:
            log.warning("cannot open %s", error)
            self._show_file_error(self.tr("Cannot open puppet"), path, error)
            if not path.exists():
                self._prune_recent()
            return False
        self.set_puppet(puppet, source=path.resolve())
        self._add_recent(path)
        self.statusBar().showMessage(self.tr("Opened {0}").format(path.name), 5000)
        return True

    def _load_with_progress(self, path: Path) -> Puppet:
        dialog = QProgressDialog(self)
        dialog.setObjectName("openProgressDialog")
        dialog.setWindowTitle(self.tr("Opening {0}").format(path.name))
        dialog.setLabelText(self.tr("Opening {0}…").format(path.name))
        dialog.setCancelButton(None)  # loaders cannot stop half-way without leaving a mess
        dialog.setRange(0, PROGRESS_STEPS)
        dialog.setWindowModality(Qt.WindowModality.WindowModal)
        dialog.setMinimumDuration(400)  # quick files never flash a dialog
        dialog.setAutoClose(False)
        dialog.setAutoReset(False)

        def progress(fraction: float, message: str) -> None:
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
        if self.puppet.path is None:
            return self.save_as()
        return self._save_to(Path(self.puppet.path))

    def save_as(self, path: str | Path | None = None) -> bool:
        if path is None:
            start = str(self.puppet.path or self._suggested_save_path())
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
        folder = self._source_path.parent if self._source_path else Path.home()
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
        self._modified = False
        self._refresh_document_views()
        self._add_recent(path)
        self.statusBar().showMessage(self.tr("Saved {0}").format(path.name), 5000)
        return True

    def _confirm_discard(self) -> bool:
        """True when the current document may be replaced (saved, or the user says so)."""
        if not self._modified:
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
    def _on_about(self) -> None:
        gl = self.viewport.error or self.tr("OpenGL 3.3 core view")
        QMessageBox.about(
            self, self.tr("About Puppet Studio"),
            self.tr("<b>Puppet Studio</b> {0}<br><br>Rig any 3D puppet model and perform it "
                    "live with the mouse or a data glove, with a physical skin.<br><br>"
                    "After D. Bierwirth, Bauhaus-Universität Weimar, 2008.<br><br>"
                    "Qt {1} · {2}").format(__version__, _qt_version(), gl))


def _qt_version() -> str:
    from PySide6 import __version__ as pyside_version

    return pyside_version

