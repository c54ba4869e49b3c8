"""Shared helpers of the scene-view tests: a frog session and a shown view, framebuffer
pixels, and colour masks."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUPPETS
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QImage
from PySide6.QtTest import QTest

from app.model.io.documents import open_document
from app.widgets.scene.editor_viewport import SceneViewport
from app.widgets.session import StudioSession
from app.widgets.viewport import probe_opengl

SIZE = (480, 480)

LEFT = Qt.MouseButton.LeftButton
SHIFT = Qt.KeyboardModifier.ShiftModifier
ALT = Qt.KeyboardModifier.AltModifier
NONE = Qt.KeyboardModifier.NoModifier


def needs_gl() -> None:
    problem = probe_opengl()
    if problem is not None:
        pytest.skip(f"no OpenGL 3.3 core context on this display: {problem}")


def frog_session(name: str = "frog") -> StudioSession:
    session = StudioSession()
    session.set_puppet(open_document(PUPPETS / f"{name}.xml"))
    return session


def show_view(qtbot, session: StudioSession, kind: str = "front") -> SceneViewport:
    view = SceneViewport(session, kind)
    qtbot.addWidget(view)
    view.resize(*SIZE)
    view.show()
    qtbot.waitExposed(view)
    qtbot.waitUntil(lambda: view.frames_rendered > 0 or view.error is not None, timeout=10000)
    assert view.error is None
    view.frame_all()
    return view


def px(view: SceneViewport, point) -> QPoint:
    """The widget pixel a world point is drawn at."""
    x, y = view.pixel_of(np.asarray(point, dtype=np.float64))
    return QPoint(round(x), round(y))


def drag(view: SceneViewport, start: QPoint, end: QPoint, modifier=NONE, steps: int = 8,
         during=None) -> None:
    """Press, move in steps (each painted), release: real mouse events on the widget.
    ``during`` runs before the release, while the drag is still live."""
    QTest.mousePress(view, LEFT, modifier, start)
    for i in range(1, steps + 1):
        QTest.mouseMove(view, start + (end - start) * (i / steps))
        view.repaint()
    if during is not None:
        during()
    QTest.mouseRelease(view, LEFT, modifier, end)


def pixels(image: QImage) -> np.ndarray:
    image = image.convertToFormat(QImage.Format.Format_RGB888)
    w, h = image.width(), image.height()
    raw = np.frombuffer(image.constBits(), np.uint8).reshape(h, image.bytesPerLine())
    return raw[:, : w * 3].reshape(h, w, 3).astype(np.int16)


def render(view: SceneViewport) -> np.ndarray:
    return pixels(view.grabFramebuffer())


def region(image: np.ndarray, view: SceneViewport, point, radius: int = 12) -> np.ndarray:
    ratio = image.shape[1] / view.width()
    x, y = view.pixel_of(np.asarray(point, dtype=np.float64))
    x, y, r = int(x * ratio), int(y * ratio), int(radius * ratio)
    return image[max(y - r, 0):y + r + 1, max(x - r, 0):x + r + 1]


def red(image: np.ndarray) -> np.ndarray:
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return (r > 140) & (g < 70) & (b < 70)


def blue(image: np.ndarray) -> np.ndarray:
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return (b > 150) & (r < 90) & (g < 150) & (b - g > 60)


def orange(image: np.ndarray) -> np.ndarray:
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return (r > 180) & (g > 80) & (g < 190) & (b < 60) & (r - g > 50)


def close_session(session: StudioSession) -> None:
    """Sessions made in a test die with Python's garbage collector; their undo stack must not
    signal into the half-deleted session then."""
    session.undo_stack.cleanChanged.disconnect()
