"""The 3D view draws the puppet a user can see: real pixels from Mesa under Xvfb."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QImage, QWheelEvent

from app.model.puppet import Hull
from app.widgets.gl_mesh import SHADER_DIR, vertex_normals
from app.widgets.viewport import PuppetViewport, ViewportPanel, probe_opengl

pytestmark = pytest.mark.gl

SIZE = (640, 480)


@pytest.fixture(autouse=True)
def _needs_gl(qapp) -> None:
    problem = probe_opengl()
    if problem is not None:
        pytest.skip(f"no OpenGL 3.3 core context on this display: {problem}")


def lumpy_hull(offset=(0.0, 0.0, 0.0)) -> Hull:
    """An icosphere stretched into an egg with a nose, so orbiting changes the silhouette."""
    mesh = trimesh.creation.icosphere(subdivisions=3)
    v = mesh.vertices * [1.6, 1.0, 0.7]
    nose = np.exp(-8.0 * np.sum((mesh.vertices - [0.0, 0.3, 1.0]) ** 2, axis=1))
    v = v + nose[:, None] * [0.0, 0.0, 0.9]
    v = v + offset
    return Hull(v, mesh.faces.astype(np.int64), vertex_normals(v, mesh.faces))


def pixels(image: QImage) -> np.ndarray:
    image = image.convertToFormat(QImage.Format.Format_RGB888)
    w, h = image.width(), image.height()
    raw = np.frombuffer(image.constBits(), np.uint8).reshape(h, image.bytesPerLine())
    return raw[:, : w * 3].reshape(h, w, 3).astype(np.int16)


def render(viewport: PuppetViewport) -> np.ndarray:
    return pixels(viewport.grabFramebuffer())


@pytest.fixture
def viewport(qtbot) -> PuppetViewport:
    view = PuppetViewport()
    qtbot.addWidget(view)
    view.resize(*SIZE)
    view.set_floor_visible(False)  # coverage is measured against the bare background
    view.show()
    qtbot.waitExposed(view)
    qtbot.waitUntil(lambda: view.frames_rendered > 0 or view.error is not None, timeout=10000)
    assert view.error is None
    return view


@pytest.fixture
def background(viewport: PuppetViewport) -> np.ndarray:
    viewport.set_hull(None)
    return render(viewport)


def covered(image: np.ndarray, background: np.ndarray) -> np.ndarray:
    return np.abs(image - background).max(axis=2) > 12


def interior(mask: np.ndarray, margin: int = 3) -> np.ndarray:
    """The mask shrunk by ``margin`` pixels, so antialiased edges do not count as shading."""
    inner = mask.copy()
    for axis in (0, 1):
        for shift in range(1, margin + 1):
            inner &= np.roll(mask, shift, axis) & np.roll(mask, -shift, axis)
    return inner


def test_the_hull_covers_a_sensible_share_and_is_shaded(viewport, background):
    viewport.set_hull(lumpy_hull())
    image = render(viewport)
    assert image.shape[:2] == (SIZE[1], SIZE[0])
    mask = covered(image, background)
    assert 0.10 < mask.mean() < 0.80, f"the puppet covers {mask.mean():.0%} of the view"
    gray = image[interior(mask)].mean(axis=1)
    levels = np.unique((gray // 8).astype(int))
    assert len(levels) >= 8, f"flat shading: only {len(levels)} intensity bands"
    assert gray.max() - gray.min() > 60


def test_orbit_drag_changes_the_picture_and_frame_all_centres(viewport, background, qtbot):
    hull = lumpy_hull(offset=(6.0, -2.0, 3.0))
    viewport.set_hull(hull, frame=False)  # the default camera looks at the origin: off-centre
    before = render(viewport)
    viewport.frame_all()
    framed = render(viewport)
    mask = covered(framed, background)
    assert 0.10 < mask.mean() < 0.80
    rows, cols = np.nonzero(mask)
    assert abs(cols.mean() - SIZE[0] / 2) < 0.08 * SIZE[0]
    assert abs(rows.mean() - SIZE[1] / 2) < 0.08 * SIZE[1]
    assert covered(before, background).mean() < mask.mean()  # framing brought it into view

    distance = viewport.camera.distance
    start = QPoint(200, 240)
    qtbot.mousePress(viewport, Qt.MouseButton.LeftButton, pos=start)
    for step in range(1, 11):
        qtbot.mouseMove(viewport, start + QPoint(18 * step, 4 * step))
    qtbot.mouseRelease(viewport, Qt.MouseButton.LeftButton, pos=start + QPoint(180, 40))
    orbited = render(viewport)
    changed = np.abs(orbited - framed).max(axis=2) > 12
    assert changed.mean() > 0.03, "an orbit drag did not change the picture"
    assert viewport.camera.distance == pytest.approx(distance)


def test_wheel_zooms_in(viewport, background):
    viewport.set_hull(lumpy_hull())
    framed = covered(render(viewport), background).mean()
    distance = viewport.camera.distance
    centre = QPointF(SIZE[0] / 2, SIZE[1] / 2)
    event = QWheelEvent(centre, viewport.mapToGlobal(centre), QPoint(), QPoint(0, 240),
                        Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier,
                        Qt.ScrollPhase.NoScrollPhase, False)
    viewport.wheelEvent(event)
    assert viewport.camera.distance < distance
    assert covered(render(viewport), background).mean() > framed * 1.2


def test_new_vertex_positions_show_on_the_next_frame(viewport, background):
    hull = lumpy_hull()
    viewport.set_hull(hull)
    full = covered(render(viewport), background).mean()
    viewport.set_hull_vertices(hull.vertices * 0.5)  # the skin shrank; the camera stays
    half = covered(render(viewport), background).mean()
    assert half == pytest.approx(full / 4, rel=0.35)
    with pytest.raises(ValueError, match="vertices"):
        viewport.set_hull_vertices(hull.vertices[:10])


def test_empty_scene_draws_the_floor(qtbot):
    view = PuppetViewport()
    qtbot.addWidget(view)
    view.resize(*SIZE)
    view.show()
    qtbot.waitUntil(lambda: view.frames_rendered > 0, timeout=10000)
    with_floor = render(view)
    view.set_floor_visible(False)
    without = render(view)
    assert view.error is None and not view.has_hull
    assert (np.abs(with_floor - without).max(axis=2) > 12).mean() > 0.01


def test_a_broken_shader_shows_a_message_instead_of_crashing(qtbot, tmp_path: Path):
    shaders = tmp_path / "shaders"
    shutil.copytree(SHADER_DIR, shaders)
    (shaders / "hull.frag").write_text("#version 330 core\nvoid main() { nonsense; }\n")
    panel = ViewportPanel(shader_dir=shaders)
    qtbot.addWidget(panel)
    panel.resize(*SIZE)
    panel.show()
    qtbot.waitUntil(lambda: panel.currentWidget() is panel.message, timeout=10000)
    assert "hull.frag" in panel.message.text()
    assert panel.problem is not None
    panel.viewport.set_hull(lumpy_hull())  # still safe to use
    qtbot.wait(20)


def test_moving_the_view_to_another_window_rebuilds_its_gl_objects(viewport, background, qtbot):
    """Reparenting destroys the GL context (the GL objects are freed with it) and creates a
    new one; the puppet must come back, not a blank or crashed view."""
    from PySide6.QtWidgets import QVBoxLayout, QWidget

    viewport.set_hull(lumpy_hull())
    first = covered(render(viewport), background).mean()
    host = QWidget()
    qtbot.addWidget(host)
    QVBoxLayout(host).addWidget(viewport)
    host.resize(*SIZE)
    host.show()
    qtbot.waitExposed(host)
    viewport.resize(*SIZE)
    qtbot.waitUntil(lambda: viewport.frames_rendered > 0, timeout=10000)
    again = covered(render(viewport), background)
    assert viewport.error is None
    assert again.mean() > 0.5 * first
    viewport.setParent(None)  # back to a top-level, so teardown closes each widget once
