"""The main 3D view: the shaded hull on a gradient with a floor grid, and a free orbit camera
(THESIS §8: orbit / pan / zoom to frame the final shot).

OpenGL 3.3 core through PyOpenGL inside a QOpenGLWidget. GL trouble never takes the studio
down: no context, an old driver or a shader that does not compile end in a readable message in
place of the picture (``ViewportPanel``) and a log entry.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
from OpenGL import GL
from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import (
    QGuiApplication,
    QKeyEvent,
    QMouseEvent,
    QOffscreenSurface,
    QOpenGLContext,
    QSurfaceFormat,
    QWheelEvent,
)
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QLabel, QStackedWidget, QWidget

from app.model.puppet import Hull
from app.widgets.camera import OrbitCamera
from app.widgets.gl_mesh import (
    SHADER_DIR,
    GLMesh,
    GLSetupError,
    ShaderProgram,
    as_gl_floats,
    draw_gradient_background,
    grid_lines,
    vertex_normals,
)

log = logging.getLogger(__name__)

GL_VERSION = (3, 3)

BACKGROUND_TOP = (0.36, 0.39, 0.44)
BACKGROUND_BOTTOM = (0.11, 0.12, 0.14)
HULL_COLOR = (0.80, 0.68, 0.55)  # warm clay: neutral, shows shading well
GRID_COLOR = (0.62, 0.67, 0.74)
KEY_LIGHT = np.array([-0.45, 0.70, 0.55]) / np.linalg.norm([-0.45, 0.70, 0.55])  # eye space

ORBIT_RADIANS_PER_PIXEL = 0.008
ZOOM_PER_WHEEL_STEP = 0.88
ZOOM_PER_PIXEL = 0.006


def hull_colors(hull: Hull) -> np.ndarray:
    """Per-vertex colours for the shader: the mesh's own (sRGB bytes, brought roughly to the
    shader's linear light so they come out as painted), or the neutral clay everywhere."""
    if hull.colors is None:
        return np.tile(np.asarray(HULL_COLOR, dtype=np.float32), (len(hull.vertices), 1))
    return ((np.asarray(hull.colors, dtype=np.float32) / 255.0) ** 1.15).astype(np.float32)


def default_surface_format() -> QSurfaceFormat:
    """Core profile 3.3 with a depth buffer and 4× multisampling (drivers without MSAA fall
    back to none)."""
    fmt = QSurfaceFormat()
    fmt.setRenderableType(QSurfaceFormat.RenderableType.OpenGL)
    fmt.setVersion(*GL_VERSION)
    fmt.setProfile(QSurfaceFormat.OpenGLContextProfile.CoreProfile)
    fmt.setDepthBufferSize(24)
    fmt.setStencilBufferSize(8)
    fmt.setSamples(4)
    return fmt


_probe_cache: dict[str, str | None] = {}


def probe_opengl() -> str | None:
    """None when this machine gives a 3.3 core context, else why not (in a sentence).

    Probed once per process on a throw-away offscreen context, so a studio without GL never
    even creates the QOpenGLWidget's context (which would only print a warning and paint
    nothing)."""
    if "result" in _probe_cache:
        return _probe_cache["result"]
    if QGuiApplication.instance() is None:
        # Qt crashes on a context made before the application object; not cached, so the
        # probe runs for real once the application exists.
        return "the Qt application has not been started yet"
    problem: str | None = None
    context = QOpenGLContext()
    context.setFormat(default_surface_format())
    if not context.create():
        problem = "could not create an OpenGL context (no GPU driver or display?)"
    else:
        surface = QOffscreenSurface()
        surface.setFormat(context.format())
        surface.create()
        if not context.makeCurrent(surface):
            problem = "could not make an OpenGL context current"
        else:
            fmt = context.format()
            version = (fmt.majorVersion(), fmt.minorVersion())
            if version < GL_VERSION:
                problem = (
                    f"OpenGL {GL_VERSION[0]}.{GL_VERSION[1]} is needed; "
                    f"this system offers {version[0]}.{version[1]}"
                )
            context.doneCurrent()
        surface.destroy()
    if problem:
        log.warning("OpenGL unavailable: %s", problem)
    _probe_cache["result"] = problem
    return problem


class PuppetViewport(QOpenGLWidget):
    """Shows one hull with an orbit camera.

    LMB drag orbits, MMB or Shift+LMB drag pans, the wheel or RMB drag zooms, F frames all.
    :meth:`set_hull` replaces the mesh (new topology); :meth:`set_hull_vertices` is the cheap
    per-frame path for the skin simulation (same vertex count, uploaded on the next paint)."""

    extra_programs: tuple[str, ...] = ()  # more shader programs subclasses draw with

    gl_failed = Signal(str)  # a readable reason; the view stays blank from then on
    frame_rendered = Signal()  # after every completed paint
    camera_changed = Signal()

    def __init__(self, parent: QWidget | None = None, shader_dir: Path = SHADER_DIR) -> None:
        super().__init__(parent)
        self.setObjectName("puppetViewport")
        self.setFormat(default_surface_format())
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setMinimumSize(160, 120)
        self.setToolTip(
            self.tr("Drag to orbit, Shift+drag or middle-drag to pan, wheel or right-drag "
                    "to zoom, F to frame all")
        )
        self.setStatusTip(
            self.tr("3D view: drag to orbit, Shift+drag to pan, wheel to zoom, F frames all")
        )
        self.camera = OrbitCamera()
        self._shader_dir = shader_dir
        self._error: str | None = None
        self._ready = False
        self._context = None  # the QOpenGLContext our GL objects live in
        self._programs: dict[str, ShaderProgram] = {}
        self._empty_vao = 0  # core profile draws need a bound VAO even without attributes
        self._hull_mesh: GLMesh | None = None
        self._grid_mesh: GLMesh | None = None
        # CPU copies: the truth the GL buffers are refreshed from
        self._vertices: np.ndarray | None = None
        self._normals: np.ndarray | None = None
        self._colors: np.ndarray | None = None
        self._faces: np.ndarray | None = None
        self._grid_center = np.zeros(3)
        self._grid_radius = 1.0
        self._mesh_dirty = True  # rebuild hull + grid buffers on the next paint
        self._vertices_dirty = False  # only refresh vertex data on the next paint
        self._frames = 0
        self._show_floor = True
        self._drag_button: Qt.MouseButton | None = None
        self._drag_pan = False
        self._last_pos = QPointF()
        self._update_grid(None)

    # --- state --------------------------------------------------------------------------
    @property
    def error(self) -> str | None:
        """Why the view cannot draw, or None."""
        return self._error

    @property
    def frames_rendered(self) -> int:
        return self._frames

    @property
    def has_hull(self) -> bool:
        return self._vertices is not None

    @property
    def floor_visible(self) -> bool:
        return self._show_floor

    def set_floor_visible(self, visible: bool) -> None:
        """Show or hide the floor grid under the puppet."""
        self._show_floor = bool(visible)
        self.update()

    def set_hull(self, hull: Hull | None, frame: bool = True) -> None:
        """Show ``hull`` (None: an empty scene with only the floor) and, by default, frame it."""
        if hull is None:
            self._vertices = self._normals = self._faces = self._colors = None
        else:
            self._colors = hull_colors(hull)
            self._vertices = as_gl_floats(hull.vertices, "hull vertices")
            normals = hull.normals
            if normals is None or len(normals) != len(hull.vertices):
                normals = vertex_normals(hull.vertices, hull.faces)
            self._normals = as_gl_floats(normals, "hull normals", len(self._vertices))
            self._faces = np.ascontiguousarray(hull.faces, dtype=np.uint32)
        self._update_grid(self._bounds())
        self._mesh_dirty = True
        if frame:
            self.frame_all()
        self.update()

    def set_hull_vertices(self, vertices: np.ndarray, normals: np.ndarray | None = None) -> None:
        """New positions (and normals; recomputed when None) for the current hull, same vertex
        count. Only copies the arrays; the upload happens in the next paint."""
        if self._vertices is None or self._faces is None:
            raise ValueError("there is no hull to move")
        count = len(self._vertices)
        self._vertices = as_gl_floats(vertices, "vertices", count)
        if normals is None:
            normals = vertex_normals(self._vertices, self._faces)
        self._normals = as_gl_floats(normals, "normals", count)
        self._vertices_dirty = True
        self.update()

    def _bounds(self) -> np.ndarray | None:
        if self._vertices is None or len(self._vertices) == 0:
            return None
        return np.array([self._vertices.min(axis=0), self._vertices.max(axis=0)], dtype=float)

    def _aspect(self) -> float:
        return max(self.width(), 1) / max(self.height(), 1)

    def frame_all(self) -> None:
        """Aim the camera so the whole puppet fits the view."""
        bounds = self._bounds()
        if bounds is None:
            bounds = np.array([[-1.0, 0.0, -1.0], [1.0, 1.0, 1.0]])
        self.camera.frame(bounds, self._aspect())
        self.camera_changed.emit()
        self.update()

    def _update_grid(self, bounds: np.ndarray | None) -> None:
        if bounds is None:
            self._grid_center = np.zeros(3)
            self._grid_radius = 2.0
        else:
            self._grid_center = (bounds[0] + bounds[1]) / 2.0
            self._grid_center[1] = bounds[0][1]  # the floor touches the puppet's lowest point
            self._grid_radius = max(float(np.linalg.norm(bounds[1] - bounds[0])), 1e-6)

    # --- GL lifecycle -------------------------------------------------------------------
    def initializeGL(self) -> None:  # noqa: N802 (Qt override)
        context = self.context()
        if context is None or not context.isValid():
            self._fail(self.tr("No OpenGL context could be created for the 3D view."))
            return
        if context is not self._context:
            self._context = context
            # GL objects die with their context: free them while it can still be made current
            context.aboutToBeDestroyed.connect(self._cleanup_gl)
        fmt = context.format()
        version = (fmt.majorVersion(), fmt.minorVersion())
        if version < GL_VERSION:
            self._fail(self.tr("The 3D view needs OpenGL 3.3; this system offers {0}.{1}.")
                       .format(*version))
            return
        try:
            for name in ("background", "grid", "hull", *self.extra_programs):
                self._programs[name] = ShaderProgram(name, self._shader_dir)
            self._empty_vao = GL.glGenVertexArrays(1)
        except (GLSetupError, GL.GLError, OSError) as error:
            log.error("3D view setup failed: %s", error)
            self._delete_gl_objects()
            self._fail(self.tr("The 3D view cannot start: {0}").format(str(error)))
            return
        self._mesh_dirty = True
        self._ready = True
        log.info(
            "OpenGL %d.%d %s", version[0], version[1],
            _gl_string(GL.GL_RENDERER),
        )

    def _fail(self, message: str) -> None:
        self._ready = False
        if self._error is None:
            self._error = message
            log.error("3D view disabled: %s", message)
            self.gl_failed.emit(message)

    def _cleanup_gl(self) -> None:
        if self._context is None:
            return
        self.makeCurrent()
        self._delete_gl_objects()
        self.doneCurrent()
        log.debug("3D view: GL objects freed with their context")
        self._context = None
        self._ready = False
        self._mesh_dirty = True  # a new context (reparenting) re-uploads everything

    def _delete_gl_objects(self) -> None:
        try:
            self._delete_extra_gl_objects()
            for mesh in (self._hull_mesh, self._grid_mesh):
                if mesh is not None:
                    mesh.delete()
            for program in self._programs.values():
                program.delete()
            if self._empty_vao:
                GL.glDeleteVertexArrays(1, np.asarray([self._empty_vao], dtype=np.uint32))
        except GL.GLError as error:  # the context is going anyway; nothing else to free
            log.warning("freeing GL objects failed: %s", error)
        self._hull_mesh = self._grid_mesh = None
        self._programs = {}
        self._empty_vao = 0

    def resizeGL(self, w: int, h: int) -> None:  # noqa: N802 (Qt override)
        self.camera_changed.emit()

    # --- drawing ------------------------------------------------------------------------
    def paintGL(self) -> None:  # noqa: N802 (Qt override)
        if not self._ready:
            return
        try:
            self._upload()
            self._draw()
        except (GLSetupError, GL.GLError, ValueError) as error:
            log.exception("3D view drawing failed")
            self._delete_gl_objects()
            self._fail(self.tr("The 3D view stopped drawing: {0}").format(str(error)))
            return
        self._frames += 1
        self.frame_rendered.emit()

    def _upload(self) -> None:
        if self._mesh_dirty:
            for mesh in (self._hull_mesh, self._grid_mesh):
                if mesh is not None:
                    mesh.delete()
            self._hull_mesh = None
            if self._vertices is not None and self._faces is not None and len(self._faces):
                self._hull_mesh = GLMesh(self._vertices, self._normals, self._faces,
                                         colors=self._colors)
            lines = grid_lines(self._grid_center, self._grid_center[1], self._grid_radius)
            self._grid_mesh = GLMesh(lines, mode=GL.GL_LINES)
            self._mesh_dirty = self._vertices_dirty = False
        elif self._vertices_dirty and self._hull_mesh is not None:
            self._hull_mesh.update_vertices(self._vertices, self._normals)
            self._vertices_dirty = False

    def _draw(self) -> None:
        ratio = self.devicePixelRatioF()
        GL.glViewport(0, 0, int(self.width() * ratio), int(self.height() * ratio))
        GL.glClearColor(*BACKGROUND_BOTTOM, 1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)

        draw_gradient_background(self._programs["background"], self._empty_vao,
                                 BACKGROUND_TOP, BACKGROUND_BOTTOM)

        view = self.camera.view_matrix()
        projection = self.camera.projection_matrix(self._aspect())
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthFunc(GL.GL_LESS)
        GL.glDisable(GL.GL_CULL_FACE)  # open meshes (suzanne) must show their inside

        if self._hull_mesh is not None and self.hull_visible():
            hull = self._programs["hull"]
            hull.use()
            hull.set_matrix4("u_model_view", view)
            hull.set_matrix4("u_projection", projection)
            hull.set_matrix3("u_normal_matrix", view[:3, :3])  # rigid view: no inverse needed
            hull.set_vec3("u_key_direction", KEY_LIGHT)
            self._hull_mesh.draw()

        # the grid last, blended, so it never hides the puppet's feet
        if self._grid_mesh is not None and self._show_floor:
            GL.glEnable(GL.GL_BLEND)
            GL.glBlendFunc(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA)
            GL.glDepthMask(GL.GL_FALSE)
            grid = self._programs["grid"]
            grid.use()
            grid.set_matrix4("u_model_view", view)
            grid.set_matrix4("u_projection", projection)
            grid.set_vec3("u_color", GRID_COLOR)
            grid.set_vec3("u_center", self._grid_center)
            grid.set_float("u_radius", self._grid_radius)
            self._grid_mesh.draw()
            GL.glDepthMask(GL.GL_TRUE)
            GL.glDisable(GL.GL_BLEND)
        self._draw_extras(view, projection)
        GL.glUseProgram(0)

    # --- hooks for the scene viewports -------------------------------------------------
    def hull_visible(self) -> bool:
        """Whether the shaded hull is drawn (the scene views follow the "hull" layer)."""
        return True

    def _draw_extras(self, view: np.ndarray, projection: np.ndarray) -> None:
        """Drawn after the hull and the floor with the same matrices (the rig layers)."""

    def _delete_extra_gl_objects(self) -> None:
        """Free the subclass's GL objects (the context is current)."""

    # --- interaction --------------------------------------------------------------------
    def mousePressEvent(self, event: QMouseEvent) -> None:  # noqa: N802 (Qt override)
        button = event.button()
        if button not in (Qt.MouseButton.LeftButton, Qt.MouseButton.MiddleButton,
                          Qt.MouseButton.RightButton):
            super().mousePressEvent(event)
            return
        self._drag_button = button
        shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        self._drag_pan = button == Qt.MouseButton.MiddleButton or (
            button == Qt.MouseButton.LeftButton and shift
        )
        self._last_pos = event.position()
        event.accept()

    def mouseMoveEvent(self, event: QMouseEvent) -> None:  # noqa: N802 (Qt override)
        if self._drag_button is None:
            super().mouseMoveEvent(event)
            return
        pos = event.position()
        dx, dy = pos.x() - self._last_pos.x(), pos.y() - self._last_pos.y()
        self._last_pos = pos
        if self._drag_pan:
            height = max(self.height(), 1)
            self.camera.pan(dx / height, dy / height)
        elif self._drag_button == Qt.MouseButton.RightButton:
            self.camera.zoom(math.exp(dy * ZOOM_PER_PIXEL))  # drag down: back off
        else:
            # drag right turns the puppet right, drag down tips its top toward the viewer
            self.camera.orbit(-dx * ORBIT_RADIANS_PER_PIXEL, dy * ORBIT_RADIANS_PER_PIXEL)
        self.camera_changed.emit()
        self.update()
        event.accept()

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:  # noqa: N802 (Qt override)
        if event.button() == self._drag_button:
            self._drag_button = None
            event.accept()
            return
        super().mouseReleaseEvent(event)

    def wheelEvent(self, event: QWheelEvent) -> None:  # noqa: N802 (Qt override)
        steps = event.angleDelta().y() / 120.0
        if steps:
            self.camera.zoom(ZOOM_PER_WHEEL_STEP**steps)
            self.camera_changed.emit()
            self.update()
        event.accept()

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 (Qt override)
        if event.key() == Qt.Key.Key_F and not event.modifiers():
            self.frame_all()
            event.accept()
            return
        super().keyPressEvent(event)


def _gl_string(name: int) -> str:
    value = GL.glGetString(name)
    return value.decode(errors="replace") if isinstance(value, bytes) else str(value)


class ViewportPanel(QStackedWidget):
    """The viewport, or in its place a message saying why there is no 3D view."""

    def __init__(self, parent: QWidget | None = None, shader_dir: Path = SHADER_DIR,
                 viewport: PuppetViewport | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("viewportPanel")
        self.viewport = viewport if viewport is not None else PuppetViewport(self, shader_dir)
        self.message = QLabel(self)
        self.message.setObjectName("viewportMessage")
        self.message.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.message.setWordWrap(True)
        self.message.setMargin(24)
        self.message.setToolTip(self.tr("The 3D view is unavailable on this system"))
        self.addWidget(self.viewport)
        self.addWidget(self.message)
        # queued: the failure may be reported from inside paintGL, where hiding the GL
        # widget at once is unsafe
        self.viewport.gl_failed.connect(self.show_problem, Qt.ConnectionType.QueuedConnection)
        problem = probe_opengl()
        if problem is not None:
            self.viewport._error = problem  # the viewport is never shown: it must not try GL
            self.show_problem(problem)

    @property
    def problem(self) -> str | None:
        return self.viewport.error

    def show_problem(self, message: str) -> None:
        self.message.setText(
            self.tr("No 3D view\n\n{0}\n\nThe puppet can still be opened, edited and saved.")
            .format(message)
        )
        self.setCurrentWidget(self.message)
