"""The start page: the bundled puppets as pictures to click, "Open a mesh…", the mouth puppet
assistant, the guided glove calibration and the quick start — what a new user needs first.

The pictures are rendered offscreen once per puppet file and kept in the user's cache folder
(``thumbnails/`` under the settings override, else the platform's cache location), never in
the install folder; a changed puppet file gets a new picture (the file's size, time and name
are in the cached file's name). They are rendered after the page shows, one per event-loop
turn, so the page comes up at once."""

from __future__ import annotations

import hashlib
import logging
import os
from pathlib import Path

from PySide6.QtCore import QSize, QStandardPaths, Qt, QTimer, Signal
from PySide6.QtGui import QIcon, QImage, QPixmap
from PySide6.QtWidgets import (
    QCheckBox,
    QDialog,
    QGridLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from app.widgets import app_settings

log = logging.getLogger(__name__)

PUPPETS = Path(__file__).resolve().parents[2] / "resources" / "puppets"
THUMB_SIZE = QSize(176, 132)
COLUMNS = 3


def thumbnail_folder() -> Path:
    """Where the pictures are cached: beside the settings when they are redirected (tests,
    throw-away profiles), else the platform's cache folder for the studio."""
    override = os.environ.get(app_settings.SETTINGS_DIR_ENV)
    if override:
        return Path(override) / "thumbnails"
    cache = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.CacheLocation)
    return Path(cache or Path.home() / ".cache" / "puppet-studio") / "thumbnails"


def thumbnail_path(puppet: Path, folder: Path | None = None) -> Path:
    """The cached picture of ``puppet``: named after the file and its size and time, so an
    edited puppet gets a fresh one."""
    stat = puppet.stat()
    key = hashlib.sha1(f"{puppet.resolve()}|{stat.st_size}|{stat.st_mtime_ns}".encode())
    return (folder or thumbnail_folder()) / f"{puppet.stem}-{key.hexdigest()[:12]}.png"


def render_thumbnail(puppet: Path, size: QSize = THUMB_SIZE) -> QImage:
    """The puppet's hull in the main view's look (offscreen, its whole hull framed)."""
    from app.model.io.puppet_xml import load_puppet
    from app.widgets.offscreen_render import OffscreenRenderer

    document = load_puppet(puppet)
    if document.hull is None:
        raise ValueError(f"{puppet.name}: no hull to draw")
    # twice the size, scaled down: smooth edges on any OpenGL
    with OffscreenRenderer(document.hull, 2 * size.width(), 2 * size.height()) as renderer:
        rgb = renderer.render(document.hull.vertices)
    h, w = rgb.shape[:2]
    image = QImage(rgb.data, w, h, 3 * w, QImage.Format.Format_RGB888).copy()
    return image.scaled(size, Qt.AspectRatioMode.KeepAspectRatio,
                        Qt.TransformationMode.SmoothTransformation)


def cached_thumbnail(puppet: Path, folder: Path | None = None) -> tuple[QImage | None, bool]:
    """(picture, rendered now): from the cache, else rendered and cached. None when it
    cannot be drawn (no OpenGL, a broken file): the page then shows the name only."""
    path = thumbnail_path(puppet, folder)
    if path.is_file():
        image = QImage(str(path))
        if not image.isNull():
            return image, False
    try:
        image = render_thumbnail(puppet)
    except Exception as error:  # noqa: BLE001 (no OpenGL, a bad file: the name is enough)
        log.info("no thumbnail for %s: %s", puppet.name, error)
        return None, False
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        image.save(str(path), "PNG")
    except OSError as error:
        log.info("cannot cache the thumbnail of %s: %s", puppet.name, error)
    return image, True


class StartPage(QDialog):
    """Shown at the first start (and from Help → Start Page)."""

    puppet_chosen = Signal(Path)
    open_mesh_requested = Signal()
    mouth_assistant_requested = Signal()
    calibration_requested = Signal()
    quick_start_requested = Signal()

    def __init__(self, settings, parent: QWidget | None = None,
                 puppets: list[Path] | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("startPage")
        self.setWindowTitle(self.tr("Welcome to Puppet Studio"))
        self.settings = settings
        self.puppets = puppets if puppets is not None else sorted(PUPPETS.glob("*.xml"))
        self.rendered = 0  # pictures drawn now (not taken from the cache)
        self._pending: list[Path] = list(self.puppets)  # pictures still to show
        self._build()
        QTimer.singleShot(0, self, self.load_thumbnails)

    def _build(self) -> None:
        layout = QVBoxLayout(self)
        title = QLabel(self.tr("<h2>Welcome to Puppet Studio</h2>"
                               "Rig any 3D model as a hand puppet and perform it live with "
                               "the mouse or a data glove."), self)
        title.setObjectName("startTitle")
        title.setToolTip(self.tr("What the studio does"))
        title.setWordWrap(True)
        layout.addWidget(title)

        puppets = QGroupBox(self.tr("Open a bundled puppet"), self)
        puppets.setToolTip(self.tr("The sample puppets that come with the studio"))
        grid = QGridLayout(puppets)
        self.puppet_buttons: dict[Path, QToolButton] = {}
        for index, path in enumerate(self.puppets):
            button = QToolButton(puppets)
            button.setObjectName(f"startPuppet_{path.stem}")
            button.setText(path.stem.capitalize())
            button.setToolTip(self.tr("Open the {0} puppet").format(path.stem))
            button.setStatusTip(str(path))
            button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextUnderIcon)
            button.setIconSize(THUMB_SIZE)
            button.setMinimumSize(THUMB_SIZE.width() + 16, THUMB_SIZE.height() + 36)
            button.setAutoRaise(True)
            button.clicked.connect(lambda _=False, p=path: self._choose(p))
            grid.addWidget(button, index // COLUMNS, index % COLUMNS)
            self.puppet_buttons[path] = button
        layout.addWidget(puppets)

        actions = QHBoxLayout()
        for name, text, tip, signal in (
            ("startOpenMeshButton", self.tr("Open a Mesh…"),
             self.tr("Make a new puppet from any mesh (.obj, .ply, .stl, .off, .gltf, .glb)"),
             self.open_mesh_requested),
            ("startMouthButton", self.tr("Mouth Puppet Assistant…"),
             self.tr("Rig a talking mouth in one step: click the two mouth corners"),
             self.mouth_assistant_requested),
            ("startCalibrateButton", self.tr("Calibrate the Glove…"),
             self.tr("Guided: open hand, fist, rest, each with a countdown"),
             self.calibration_requested),
            ("startQuickStartButton", self.tr("Quick Start"),
             self.tr("The first steps, from rigging to export"), self.quick_start_requested),
        ):
            button = QPushButton(text, self)
            button.setObjectName(name)
            button.setToolTip(tip)
            button.setStatusTip(tip)
            button.clicked.connect(lambda _=False, s=signal: self._request(s))
            actions.addWidget(button)
        layout.addLayout(actions)

        bottom = QHBoxLayout()
        self.show_check = QCheckBox(self.tr("Show this page at start"), self)
        self.show_check.setObjectName("startShowCheck")
        self.show_check.setToolTip(self.tr("Off: the studio opens straight to the last layout "
                                           "(Help → Start Page brings it back)"))
        self.show_check.setChecked(bool(app_settings.value(self.settings,
                                                           app_settings.START_PAGE)))
        self.show_check.toggled.connect(
            lambda on: self.settings.setValue(app_settings.START_PAGE, on))
        close = QPushButton(self.tr("Close"), self)
        close.setObjectName("startCloseButton")
        close.setToolTip(self.tr("Go on with the puppet that is open"))
        close.clicked.connect(self.accept)
        bottom.addWidget(self.show_check)
        bottom.addStretch(1)
        bottom.addWidget(close)
        layout.addLayout(bottom)

    def load_thumbnails(self) -> None:
        """Cached pictures at once; missing ones rendered one per event-loop turn."""
        self._pending = []
        for path in self.puppets:
            if thumbnail_path(path).is_file():
                self._show_thumbnail(path)
            else:
                self._pending.append(path)
        self._render_next()

    def _render_next(self) -> None:
        if not self._pending:
            return
        self._show_thumbnail(self._pending.pop(0))
        QTimer.singleShot(0, self, self._render_next)

    def _show_thumbnail(self, path: Path) -> None:
        image, rendered = cached_thumbnail(path)
        self.rendered += int(rendered)
        if image is not None:
            self.puppet_buttons[path].setIcon(QIcon(QPixmap.fromImage(image)))

    @property
    def loading(self) -> bool:
        return bool(self._pending)

    def _choose(self, path: Path) -> None:
        self.accept()
        self.puppet_chosen.emit(path)

    def _request(self, signal) -> None:
        self.accept()
        signal.emit()
