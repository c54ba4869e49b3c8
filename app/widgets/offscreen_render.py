"""Offscreen rendering of the hull for video / PNG export: the main view's look (gradient,
lit hull, vertex colours, the floor grid under the puppet) drawn into a framebuffer object,
no window.

Needs a real X server with OpenGL (Xvfb + Mesa in tests): ``QT_QPA_PLATFORM=offscreen``
cannot create GL contexts. A QGuiApplication must exist (one is made when missing).
"""

from __future__ import annotations

import ctypes
import math
from dataclasses import dataclass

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


# A frame's drawn region reaches this many pixels past its hull's projected corners (the
# multisample positions and the rasterizer's rounding stay inside one pixel)
REGION_MARGIN = 2
# A hull this little below the floor (times the floor's radius: float32 rounding of feet
# standing on it) still counts as standing on it
ON_FLOOR = 1e-6


@dataclass(eq=False)
class RawFrame:
    """A frame as read back (:meth:`OffscreenRenderer.render_raw`): premultiplied RGBA,
    bottom-up, of the pixels at ``x``, ``y`` (GL's bottom-left origin) that the hull can
    reach — the rest of the picture is the ``background`` alone, which the floor grid is
    already in when ``floor_drawn`` is False."""

    rgba: np.ndarray  # (h, w, 4) uint8
    x: int
    y: int
    floor_drawn: bool


class OffscreenRenderer:
    """``render(vertices, model)`` → (H, W, 3) uint8 RGB of the hull, with the main view's
    look: ``camera`` (a copy of the view's; by default one framing the hull) and, when
    ``floor`` = (centre, radius) is given, the floor grid drawn as the view draws it.

    Only the pixels the hull can reach (its projected bounds) are drawn and read each frame;
    the gradient — and, while the hull stands on the eye's side of the floor, the floor grid
    — is drawn once and the frame laid over it."""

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
        # Per frame the framebuffers are bound and blitted through PyOpenGL, not Qt: its
        # calls release the GIL while Mesa works (the resolve waits for the frame's
        # rasterizing), so a bake thread runs its Python meanwhile
        self._draw_fbo, self._read_fbo = int(self.fbo.handle()), int(self.resolve.handle())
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
        self._floor_background: tuple[object, np.ndarray] | None = None  # (camera, picture)
        # state that stays for every frame (this context draws nothing else): set once, so a
        # frame makes few GL calls — each one lets a bake thread take the GIL in between
        GL.glClearColor(0.0, 0.0, 0.0, 0.0)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthFunc(GL.GL_LESS)
        # A closed hull whose faces all turn outward (wound counter-clockwise seen from
        # outside) seen from outside shows only its front faces: the first face a ray from
        # the eye meets is where it enters the solid. Culling the back faces then leaves the
        # picture as it is and halves what the rasterizer does (most of a frame's cost with
        # multisampling in a software renderer). Not when the near plane cuts the hull
        # (the inside shows through the cut; an eye inside the hull cuts it too) or the
        # puppet's motion mirrors it (the winding turns over). A skin folded through itself
        # could show a back face inside the fold, which culling would leave out (the skin's
        # tests keep the sample puppets' folds at none).
        self.closed = closed_outward(verts, self.faces)
        GL.glCullFace(GL.GL_BACK)
        GL.glFrontFace(GL.GL_CCW)
        GL.glDisable(GL.GL_CULL_FACE)
        self._culling = False
        # the floor: alpha accumulates as coverage (premultiplied "over")
        GL.glBlendFuncSeparate(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA,
                               GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        # the frame's region: clear, draw, resolve and read only there
        GL.glEnable(GL.GL_SCISSOR_TEST)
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

    def _read(self, x: int = 0, y: int = 0, width: int | None = None,
              height: int | None = None) -> np.ndarray:
        """(h, w, 4) RGBA of the bound framebuffer's rectangle at ``x``, ``y`` (by default
        all of it), bottom-up (RGBA: the format llvmpipe keeps, read without a
        conversion)."""
        w = self.width if width is None else width
        h = self.height if height is None else height
        raw = GL.glReadPixels(x, y, w, h, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE)
        buf = raw if isinstance(raw, bytes | bytearray) else ctypes.string_at(raw, 0)
        return np.frombuffer(buf, dtype=np.uint8).reshape(h, w, 4)

    @property
    def aspect(self) -> float:
        return self.width / self.height

    def frame_bounds(self, bounds: np.ndarray) -> None:
        """Frame a box (2×3) — e.g. every vertex of a take, under its puppet motion."""
        self.camera.frame(bounds, self.aspect)

    def render(self, vertices: np.ndarray, model: np.ndarray | None = None) -> np.ndarray:
        return self.finish(self.render_raw(vertices, model))

    def finish(self, raw: RawFrame) -> np.ndarray:
        """A :meth:`render_raw` frame laid over the background, top-down RGB (needs no GL:
        may run on another thread)."""
        background = self.background if raw.floor_drawn or self._floor_background is None \
            else self._floor_background[1]
        out = background.copy()
        h, w = raw.rgba.shape[:2]
        if h and w:
            rows = slice(self.height - raw.y - h, self.height - raw.y)  # top-down rows
            cols = slice(raw.x, raw.x + w)
            out[rows, cols] = over_background(raw.rgba, background[rows, cols])
        return out

    def render_raw(self, vertices: np.ndarray, model: np.ndarray | None = None) -> RawFrame:
        """The frame as read back: the region the hull can reach, premultiplied RGBA,
        bottom-up, without the background (:class:`RawFrame`)."""
        self.context.makeCurrent(self.surface)
        verts = np.asarray(vertices, dtype=np.float32)
        self.mesh.update_vertices(verts, shading_normals(verts, self.faces))
        view = self._set_scene()
        model = np.eye(4) if model is None else np.asarray(model, dtype=np.float64)
        model_view = view @ model
        # the floor goes into the background when the hull is on the eye's side of it
        # (it then hides the floor and the floor never covers it: the same picture)
        floor_drawn = self.floor is not None and not self._stands_on_floor(verts, model)
        region = self._region(verts, model_view)  # None: the near plane cuts the hull
        self._cull(region is not None and self.closed
                   and float(np.linalg.det(model[:3, :3])) > 0.0)
        if floor_drawn or region is None:
            x, y, w, h = 0, 0, self.width, self.height
        else:
            x, y, w, h = region
        if not floor_drawn and self.floor is not None:
            self._ensure_floor_background()
        if w == 0 or h == 0:  # nothing of the hull in the picture
            return RawFrame(np.zeros((0, 0, 4), np.uint8), 0, 0, floor_drawn)
        GL.glScissor(x, y, w, h)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._draw_fbo)
        GL.glViewport(0, 0, self.width, self.height)
        # transparent black: after the resolve, alpha is how much of each pixel the puppet
        # and the floor cover, and the colour is premultiplied by it — laid over the
        # gradient drawn once (see _draw_background), as the view draws it behind
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        hull = self.programs["hull"]
        hull.use()
        hull.set_matrix4("u_model_view", model_view)
        hull.set_matrix3("u_normal_matrix", model_view[:3, :3])  # rigid: no inverse needed
        self.mesh.draw()
        if floor_drawn:
            self._draw_floor()
        return RawFrame(self._resolved(x, y, w, h), x, y, floor_drawn)

    def _draw_floor(self) -> None:
        # as the main view: the world's floor (not moved by the puppet's motion), drawn
        # last and blended so it never hides the puppet's feet
        GL.glEnable(GL.GL_BLEND)
        GL.glDepthMask(GL.GL_FALSE)
        self.programs["grid"].use()
        self.grid.draw()
        GL.glDepthMask(GL.GL_TRUE)
        GL.glDisable(GL.GL_BLEND)

    def _resolved(self, x: int, y: int, w: int, h: int) -> np.ndarray:
        """The rectangle of the frame just drawn, resolved to one sample a pixel and read."""
        if self._draw_fbo != self._read_fbo:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._draw_fbo)
            GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._read_fbo)
            GL.glBlitFramebuffer(x, y, x + w, y + h, x, y, x + w, y + h,
                                 GL.GL_COLOR_BUFFER_BIT, GL.GL_NEAREST)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._read_fbo)
        return self._read(x, y, w, h)

    def _stands_on_floor(self, verts: np.ndarray, model: np.ndarray) -> bool:
        """Whether the whole hull is on the eye's side of the floor (above it, the eye
        above too): then every floor point behind a hull pixel is farther than the hull."""
        assert self.floor is not None
        floor_y = self.floor[0][1]
        if self.camera.eye()[1] <= floor_y:
            return False
        # world heights: row 1 of the puppet's motion applied to its hull
        lowest = float((verts @ model[1, :3].astype(np.float32)).min()) + model[1, 3]
        return lowest >= floor_y - ON_FLOOR * self.floor[1]

    def _cull(self, on: bool) -> None:
        """Back faces culled (or not) from now on."""
        if on != self._culling:
            (GL.glEnable if on else GL.glDisable)(GL.GL_CULL_FACE)
            self._culling = on

    def _region(self, verts: np.ndarray,
                model_view: np.ndarray) -> tuple[int, int, int, int] | None:
        """(x, y, w, h): the pixels the hull can cover — its projected bounds and a margin;
        None when part of it is at or behind the near plane."""
        near, _ = self.camera.clip_planes()
        eye = verts @ model_view[:3, :3].T.astype(np.float32) + model_view[:3, 3]
        depth = -eye[:, 2]
        if float(depth.min()) <= near:
            return None
        projection = self.camera.projection_matrix(self.aspect)
        # the perspective (or orthographic) divide of x and y
        w = eye[:, 2] * projection[3, 2] + projection[3, 3]
        px = (eye[:, 0] * projection[0, 0] + eye[:, 2] * projection[0, 2] + projection[0, 3]) / w
        py = (eye[:, 1] * projection[1, 1] + eye[:, 2] * projection[1, 2] + projection[1, 3]) / w
        x0 = max(0, math.floor((float(px.min()) + 1) * 0.5 * self.width) - REGION_MARGIN)
        x1 = min(self.width, math.ceil((float(px.max()) + 1) * 0.5 * self.width) + REGION_MARGIN)
        y0 = max(0, math.floor((float(py.min()) + 1) * 0.5 * self.height) - REGION_MARGIN)
        y1 = min(self.height,
                 math.ceil((float(py.max()) + 1) * 0.5 * self.height) + REGION_MARGIN)
        return x0, y0, max(0, x1 - x0), max(0, y1 - y0)

    def _ensure_floor_background(self) -> None:
        """The gradient with the floor grid over it (drawn alone, multisampled as in a frame),
        made again when the camera changed."""
        scene = self._scene
        if self._floor_background is not None and self._floor_background[0] == scene:
            return
        GL.glScissor(0, 0, self.width, self.height)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._draw_fbo)
        GL.glViewport(0, 0, self.width, self.height)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        self._draw_floor()
        floor = self._resolved(0, 0, self.width, self.height)
        self._floor_background = (scene, over_background(floor, self.background))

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


def closed_outward(vertices: np.ndarray, faces: np.ndarray) -> bool:
    """Whether the faces close a surface (each edge in two faces that run it opposite ways:
    one consistent winding) that winds counter-clockwise seen from outside (positive signed
    volume)."""
    faces = np.asarray(faces, dtype=np.int64)
    if len(faces) == 0:
        return False
    n = int(faces.max()) + 1
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    forward = edges[:, 0] * n + edges[:, 1]
    backward = edges[:, 1] * n + edges[:, 0]
    if len(np.unique(forward)) != len(forward) or not np.isin(backward, forward).all():
        return False
    v = np.asarray(vertices, dtype=np.float64)
    a, b, c = v[faces[:, 0]], v[faces[:, 1]], v[faces[:, 2]]
    return float(np.einsum("ij,ij->", a, np.cross(b, c))) > 0.0


def take_bounds(vertices: np.ndarray, models: np.ndarray, stride: int = 1) -> np.ndarray:
    """(2, 3) bounds of every frame's hull under its puppet motion (sampled every ``stride``)."""
    lo = np.full(3, math.inf)
    hi = np.full(3, -math.inf)
    for f in range(0, len(vertices), max(1, stride)):
        v = vertices[f].astype(np.float64) @ models[f][:3, :3].T + models[f][:3, 3]
        lo, hi = np.minimum(lo, v.min(axis=0)), np.maximum(hi, v.max(axis=0))
    return np.array([lo, hi])
