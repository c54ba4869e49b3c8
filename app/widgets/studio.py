"""Starting the studio: the application object, the main window, the first puppet, and the
one-shot screenshot mode used by the CLI (``python -m app --screenshot out.png``) and CI."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from PySide6.QtCore import QBuffer, QByteArray, QEventLoop, QIODevice, QPoint, QTimer
from PySide6.QtGui import QIcon, QImage, QPainter, QSurfaceFormat
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QApplication

from app import __version__
from app.model.errors import PuppetFileError
from app.model.io.atomic import atomic_write_bytes
from app.widgets import app_settings
from app.widgets.main_window import MainWindow, load_document
from app.widgets.translation import install_translator, wanted_language
from app.widgets.viewport import default_surface_format

RESOURCES = Path(__file__).resolve().parents[2] / "resources"
DEFAULT_PUPPET = RESOURCES / "puppets" / "frog.xml"
ICON = RESOURCES / "icons" / "puppet_studio.svg"
FIRST_FRAME_TIMEOUT = 20.0  # seconds; llvmpipe on a busy CI runner can be slow to start


def studio_application() -> QApplication:
    """The running QApplication (created when there is none), set up for the studio."""
    app = QApplication.instance()
    if app is None:
        # before the application exists, so every GL widget and the compositor agree on it
        QSurfaceFormat.setDefaultFormat(default_surface_format())
        app = QApplication([sys.argv[0] if sys.argv else "puppet-studio"])
    assert isinstance(app, QApplication)
    app.setOrganizationName(app_settings.ORGANIZATION)
    app.setApplicationName(app_settings.APPLICATION)
    app.setApplicationVersion(__version__)
    app.setStyle("Fusion")
    if ICON.is_file():
        app.setWindowIcon(QIcon(str(ICON)))
    chosen = str(app_settings.value(app_settings.open_settings(), app_settings.LANGUAGE))
    install_translator(app, wanted_language(chosen))
    return app


def grab_window(window: MainWindow) -> QImage:
    """The window as the user sees it. ``QWidget.grab()`` may leave the GL view blank, so
    the viewport's own framebuffer is painted over its place in the grab."""
    image = window.grab().toImage()
    painter = QPainter(image)
    for view in window.findChildren(QOpenGLWidget):  # the main view and the editing views
        if not view.isVisible() or getattr(view, "error", None) is not None:
            continue
        frame = view.grabFramebuffer()
        frame.setDevicePixelRatio(view.devicePixelRatioF())
        painter.drawImage(view.mapTo(window, QPoint(0, 0)), frame)
    painter.end()
    return image


def save_png(image: QImage, path: Path) -> None:
    """Write ``image`` as PNG atomically (the old file or the whole new one, never half)."""
    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    if not image.save(buffer, "PNG"):
        raise OSError(f"{path}: the image could not be encoded as PNG")
    buffer.close()
    atomic_write_bytes(path, bytes(data.data()), keep_backup=False)


def _wait_for_view(app: QApplication, window: MainWindow, timeout: float) -> bool:
    """Process events until the viewport has drawn the current document (or cannot)."""
    viewport = window.viewport
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        app.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 50)
        if viewport.error is not None:
            return False
        if viewport.frames_rendered > 0:
            app.processEvents()  # let the last paint reach the window's backing store
            return True
        time.sleep(0.01)
    return False


def _take_screenshot(app: QApplication, window: MainWindow, screenshot: Path) -> int:
    window.show()
    window.raise_()
    drawn = _wait_for_view(app, window, FIRST_FRAME_TIMEOUT)
    try:
        save_png(grab_window(window), screenshot)
    except OSError as error:
        print(f"{screenshot}: cannot write the screenshot: {error.strerror or error}",
              file=sys.stderr)
        return 1
    if not drawn:
        reason = window.viewport.error or "the 3D view did not draw in time"
        print(f"{screenshot}: written without the 3D view: {reason}", file=sys.stderr)
        return 1
    return 0


def _fit_to_screen(app: QApplication, size: tuple[int, int]) -> tuple[int, int]:
    """``size``, shrunk to 90 % of the screen's free area where the screen is smaller."""
    screen = app.primaryScreen()
    if screen is None:
        return size
    free = screen.availableGeometry()
    return min(size[0], int(free.width() * 0.9)), min(size[1], int(free.height() * 0.9))


def run_studio(
    path: Path | None = None,
    screenshot: Path | None = None,
    size: tuple[int, int] = (1600, 1000),
) -> int:
    """Run the studio on ``path`` (default: the sample frog when present).

    With ``screenshot``: open, render once, save the window as PNG, close; 0 on success,
    2 with one line on stderr when the puppet file is bad, 1 when the picture could not be
    made. Without: show the window and run the event loop (a bad file gets the error dialog
    and an empty studio); returns the application's exit code."""
    app = studio_application()
    if path is None and DEFAULT_PUPPET.is_file():
        path = DEFAULT_PUPPET
    path = Path(path) if path is not None else None

    if screenshot is not None:
        puppet = None
        if path is not None:
            try:
                puppet = load_document(path)
            except PuppetFileError as error:
                print(str(error), file=sys.stderr)
                return 2
        window = MainWindow()
        window.save_layout_on_close = False  # a scripted run must not move the user's window
        window.offer_recovery_on_show = False  # nor ask anything
        try:
            window.resize(*size)
            if puppet is not None:
                window.set_puppet(puppet, source=path.resolve() if path else None)
            return _take_screenshot(app, window, Path(screenshot))
        finally:
            window.close()
            window.deleteLater()
            app.processEvents()

    window = MainWindow()
    window.offer_start_page_on_show = True
    if window.settings.value(app_settings.WINDOW_GEOMETRY) is None:
        window.resize(*_fit_to_screen(app, size))  # first start; later the remembered one

    window.show()
    if path is not None:
        # after the window is up, so an error dialog has a parent on screen
        QTimer.singleShot(0, window, lambda: window.open_file(path, confirm=False))
    return app.exec()
