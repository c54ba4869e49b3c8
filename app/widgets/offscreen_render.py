"""Offscreen rendering of the hull for video / PNG export: the main view's look (gradient,
lit hull, vertex colours, the floor grid under the puppet) drawn into a framebuffer object,
no window.

Needs a real X server with OpenGL (Xvfb + Mesa in tests): ``QT_QPA_PLATFORM=offscreen``
cannot create GL contexts. A QGuiApplication must exist (one is made when missing).
"""

from __future__ import annotations

import ctypes
import math

import numpy as np
from OpenGL import GL
from PySide6.QtGui import QGuiApplication, QOffscreenSurface, QOpenGLContext, QSurfaceFormat
from PySide6.QtOpenGL import QOpenGLFramebufferObject, QOpenGLFramebufferObjectFormat

from app.model.puppet import Hull
from app.takes.export_video import over_background, shading_normals
from app.widgets.camera import OrbitCamera
from app.widgets.gl_mesh import (
    GLMesh,
    GLSetupError,
    ShaderProgram,
    draw_gradient_background,
    grid_lines,
)
from app.widgets.viewport import (
    BACKGROUND_BOTTOM,
    BACKGROUND_TOP,
    GRID_COLOR,
    KEY_LIGHT,
    hull_colors,
)
from app.widgets.virtual_display import ensure_display

MAX_SIZE = 8192


def ensure_gui_app() -> QGuiApplication:
    app = QGuiApplication.instance()
    if app is not None:
        return app  # type: ignore[return-value]
    ensure_display()  # no screen (SSH, CI): a private Xvfb, or a clear NoDisplayError
    return QGuiApplication([])


def floor_grid(bounds: np.ndarray) -> tuple[np.ndarray, float]:
    """(centre, radius) of the floor grid for a hull's (2, 3) bounds — the main view's rule:
    centred under the box, touching its lowest point, as wide as its diagonal."""
    lo, hi = np.asarray(bounds, dtype=np.float64)
    center = (lo + hi) / 2.0
    center[1] = lo[1]
    return center, max(float(np.linalg.norm(hi - lo)), 1e-6)


class OffscreenRenderer:
    """``render(vertices, model)`` → (H, W, 3) uint8 RGB of the hull, with the main view's
    look: ``camera`` (a copy of the view's; by default one framing the hull) and, when
    ``floor`` = (centre, radius) is given, the floor grid drawn as the view draws it."""

    def __init__(self, hull: Hull, width: int, height: int, samples: int = 4,
                 camera: OrbitCamera | None = None,
                 floor: tuple[np.ndarray, float] | None = None) -> None:
        if not (0 < width <= MAX_SIZE and 0 < height <= MAX_SIZE):
            raise ValueError(f"the render size must be 1..{MAX_SIZE} pixels each way")
        ensure_gui_app()
        self.width, self.height = int(width), int(height)
        fmt = QSurfaceFormat()
        fmt.setRenderableType(QSurfaceFormat.RenderableType.OpenGL)
        fmt.setVersion(3, 3)
        fmt.setProfile(QSurfaceFormat.OpenGLContextProfile.CoreProfile)
        self.context = QOpenGLContext()
        self.context.setFormat(fmt)
        if not self.context.create():
            raise GLSetupError("cannot create an OpenGL 3.3 context for rendering (is there an "
                               "X server with OpenGL?)")
        self.surface = QOffscreenSurface()
        self.surface.setFormat(self.context.format())
        self.surface.create()
        if not self.context.makeCurrent(self.surface):
            raise GLSetupError("cannot make the offscreen OpenGL context current")
        fbo_format = QOpenGLFramebufferObjectFormat()
        fbo_format.setAttachment(QOpenGLFramebufferObject.Attachment.Depth)
        fbo_format.setSamples(samples)
        self.fbo = QOpenGLFramebufferObject(self.width, self.height, fbo_format)
        # single-sampled copy to read from (without multisampling: the one framebuffer)
        self.resolve = QOpenGLFramebufferObject(self.width, self.height) if samples > 1 \
            else self.fbo
        if not (self.fbo.isValid() and self.resolve.isValid()):
            raise GLSetupError("cannot create the framebuffer to render into")
        self.faces = np.asarray(hull.faces, dtype=np.int64)
        self.programs = {name: ShaderProgram(name) for name in ("background", "hull", "grid")}
        verts = np.asarray(hull.vertices, dtype=np.float64)
        # the main view's shading normals (area-weighted, as the live session gives it)
        self.mesh = GLMesh(verts, shading_normals(verts, self.faces), self.faces,
                           colors=hull_colors(hull))
        self.floor = None if floor is None else (np.asarray(floor[0], np.float64),
                                                 float(floor[1]))
        self.grid = None if self.floor is None else GLMesh(
            grid_lines(self.floor[0], self.floor[0][1], self.floor[1]), mode=GL.GL_LINES)
        self.empty_vao = GL.glGenVertexArrays(1)
        self.camera = camera or OrbitCamera()
        if camera is None:
            self.camera.frame(hull.bounds, self.aspect)
        self.background = self._draw_background()
        # state that stays for every frame (this context draws nothing else): set once, so a
        # frame makes few GL calls — each one lets a bake thread take the GIL in between
        GL.glClearColor(0.0, 0.0, 0.0, 0.0)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthFunc(GL.GL_LESS)
        GL.glDisable(GL.GL_CULL_FACE)
        # the floor: alpha accumulates as coverage (premultiplied "over")
        GL.glBlendFuncSeparate(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA,
                               GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        self._scene: tuple[bytes, bytes] | None = None  # the camera the uniforms were set for

    def _draw_background(self) -> np.ndarray:
        """The view's gradient, drawn once (single-sampled, as a multisampled draw of it
        resolves to): every frame is laid over it (:func:`over_background`)."""
        self.resolve.bind()
        GL.glViewport(0, 0, self.width, self.height)
        GL.glClearColor(*BACKGROUND_BOTTOM, 1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        draw_gradient_background(self.programs["background"], self.empty_vao,
                                 BACKGROUND_TOP, BACKGROUND_BOTTOM)
        GL.glUseProgram(0)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        rgba = self._read()
        self.resolve.release()
        return np.ascontiguousarray(rgba[::-1, :, :3])

    def _set_scene(self) -> np.ndarray:
        """The camera's uniforms (projection, light, the floor's), set again only when the
        camera changed; returns the view matrix."""
        view = self.camera.view_matrix()
        projection = self.camera.projection_matrix(self.aspect)
        scene = (view.tobytes(), projection.tobytes())
        if scene != self._scene:
            hull = self.programs["hull"]
            hull.use()
            hull.set_matrix4("u_projection", projection)
            hull.set_vec3("u_key_direction", KEY_LIGHT)
            if self.floor is not None:
                grid = self.programs["grid"]
                grid.use()
                grid.set_matrix4("u_model_view", view)
                grid.set_matrix4("u_projection", projection)
                grid.set_vec3("u_color", GRID_COLOR)
                grid.set_vec3("u_center", self.floor[0])
                grid.set_float("u_radius", self.floor[1])
            self._scene = scene
        return view

    def _read(self) -> np.ndarray:
        """(H, W, 4) RGBA of the bound framebuffer, bottom-up (RGBA: the format llvmpipe
        keeps, read without a conversion)."""
        raw = GL.glReadPixels(0, 0, self.width, self.height, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE)
        buf = raw if isinstance(raw, bytes | bytearray) else ctypes.string_at(raw, 0)
        return np.frombuffer(buf, dtype=np.uint8).reshape(self.height, self.width, 4)

    @property
    def aspect(self) -> float:
        return self.width / self.height

    def frame_bounds(self, bounds: np.ndarray) -> None:
        """Frame a box (2×3) — e.g. every vertex of a take, under its puppet motion."""
        self.camera.frame(bounds, self.aspect)

    def render(self, vertices: np.ndarray, model: np.ndarray | None = None) -> np.ndarray:
        self.context.makeCurrent(self.surface)
        verts = np.asarray(vertices, dtype=np.float32)
        self.mesh.update_vertices(verts, shading_normals(verts, self.faces))
        view = self._set_scene()
        self.fbo.bind()
        GL.glViewport(0, 0, self.width, self.height)
        # transparent black: after the resolve, alpha is how much of each pixel the puppet
        # and the floor cover, and the colour is premultiplied by it — laid over the
        # gradient drawn once (see _draw_background), as the view draws it behind
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        model_view = view if model is None else view @ np.asarray(model, dtype=np.float64)
        hull = self.programs["hull"]
        hull.use()
        hull.set_matrix4("u_model_view", model_view)
        hull.set_matrix3("u_normal_matrix", model_view[:3, :3])  # rigid: no inverse needed
        self.mesh.draw()
        if self.grid is not None:
            # as the main view: the world's floor (not moved by the puppet's motion), drawn
            # last and blended so it never hides the puppet's feet
            GL.glEnable(GL.GL_BLEND)
            GL.glDepthMask(GL.GL_FALSE)
            self.programs["grid"].use()
            self.grid.draw()
            GL.glDepthMask(GL.GL_TRUE)
            GL.glDisable(GL.GL_BLEND)
        self.fbo.release()
        if self.fbo is not self.resolve:
            QOpenGLFramebufferObject.blitFramebuffer(self.resolve, self.fbo)
        self.resolve.bind()
        rgba = self._read()
        self.resolve.release()
        return over_background(rgba, self.background)

    def close(self) -> None:
        if self.context is None:
            return
        self.context.makeCurrent(self.surface)
        self.mesh.delete()
        if self.grid is not None:
            self.grid.delete()
        for program in self.programs.values():
            program.delete()
        GL.glDeleteVertexArrays(1, np.asarray([self.empty_vao], dtype=np.uint32))
        self.fbo = self.resolve = None
        self.context.doneCurrent()
        self.surface.destroy()
        self.context = None

    def __enter__(self) -> OffscreenRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def take_bounds(vertices: np.ndarray, models: np.ndarray, stride: int = 1) -> np.ndarray:
    """(2, 3) bounds of every frame's hull under its puppet motion (sampled every ``stride``)."""
    lo = np.full(3, math.inf)
    hi = np.full(3, -math.inf)
    for f in range(0, len(vertices), max(1, stride)):
        v = vertices[f].astype(np.float64) @ models[f][:3, :3].T + models[f][:3, 3]
        lo, hi = np.minimum(lo, v.min(axis=0)), np.maximum(hi, v.max(axis=0))
    return np.array([lo, hi])
