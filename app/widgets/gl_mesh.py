"""OpenGL 3.3 core building blocks for the viewports: shader programs and vertex-array meshes.

Plain PyOpenGL (no Qt here); every function must run with a current context. The numpy
helpers at the top need no context and are tested on their own.
"""

from __future__ import annotations

import ctypes
import logging
from pathlib import Path

import numpy as np
from OpenGL import GL

log = logging.getLogger(__name__)

SHADER_DIR = Path(__file__).resolve().parents[2] / "resources" / "shaders"

POSITION_LOCATION = 0
NORMAL_LOCATION = 1
COLOR_LOCATION = 2


class GLSetupError(RuntimeError):
    """The GL pipeline could not be built (shader compile/link, buffer creation); the message
    is meant for the user, the GL log is attached."""


# --- numpy side --------------------------------------------------------------------------------
def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals (a vertex on no face gets +Y)."""
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    tri = vertices[faces]
    face_normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])  # |n| = 2·area
    normals = np.zeros_like(vertices)
    for corner in range(3):
        np.add.at(normals, faces[:, corner], face_normals)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    unit = np.divide(normals, length, out=np.zeros_like(normals), where=length > 1e-30)
    unit[length[:, 0] <= 1e-30] = (0.0, 1.0, 0.0)
    return unit


def as_gl_floats(array: np.ndarray, name: str, count: int | None = None) -> np.ndarray:
    """(n, 3) C-contiguous float32, the layout the vertex buffers hold."""
    result = np.ascontiguousarray(array, dtype=np.float32)
    if result.ndim != 2 or result.shape[1] != 3:
        raise ValueError(f"{name} must be an (n, 3) array, got shape {result.shape}")
    if count is not None and len(result) != count:
        raise ValueError(f"{name} has {len(result)} rows, the mesh has {count} vertices")
    return result


def grid_lines(center: np.ndarray, floor_y: float, radius: float, cells: int = 20) -> np.ndarray:
    """Line-segment endpoints (2k, 3) of a square floor grid around ``center``'s XZ position,
    with a spacing that is a round number (1, 2, 5 × 10^k) for the puppet's size."""
    raw = 2.0 * radius / cells
    exponent = np.floor(np.log10(raw))
    mantissa = raw / 10.0**exponent
    step = float(min((m for m in (1.0, 2.0, 5.0, 10.0) if m >= mantissa), default=10.0))
    step *= 10.0**exponent
    cx = np.round(center[0] / step) * step
    cz = np.round(center[2] / step) * step
    half = cells // 2 * step
    ticks = np.arange(-(cells // 2), cells // 2 + 1) * step
    segments = []
    for t in ticks:
        segments.append(((cx + t, floor_y, cz - half), (cx + t, floor_y, cz + half)))
        segments.append(((cx - half, floor_y, cz + t), (cx + half, floor_y, cz + t)))
    return np.asarray(segments, dtype=np.float32).reshape(-1, 3)


# --- shaders -----------------------------------------------------------------------------------
def _compile(kind: int, source: str, name: str) -> int:
    shader = GL.glCreateShader(kind)
    GL.glShaderSource(shader, source)
    GL.glCompileShader(shader)
    if not GL.glGetShaderiv(shader, GL.GL_COMPILE_STATUS):
        info = GL.glGetShaderInfoLog(shader)
        GL.glDeleteShader(shader)
        text = info.decode(errors="replace") if isinstance(info, bytes) else str(info)
        raise GLSetupError(f"shader {name} does not compile: {text.strip()}")
    return shader


class ShaderProgram:
    """A linked vertex + fragment program with cached uniform locations."""

    def __init__(self, name: str, shader_dir: Path = SHADER_DIR) -> None:
        self.name = name
        sources = {}
        for suffix in ("vert", "frag"):
            path = shader_dir / f"{name}.{suffix}"
            try:
                sources[suffix] = path.read_text(encoding="utf-8")
            except OSError as error:
                raise GLSetupError(f"cannot read shader {path}: {error.strerror}") from None
        vert = _compile(GL.GL_VERTEX_SHADER, sources["vert"], f"{name}.vert")
        try:
            frag = _compile(GL.GL_FRAGMENT_SHADER, sources["frag"], f"{name}.frag")
        except GLSetupError:
            GL.glDeleteShader(vert)
            raise
        program = GL.glCreateProgram()
        GL.glAttachShader(program, vert)
        GL.glAttachShader(program, frag)
        GL.glLinkProgram(program)
        # the program keeps the compiled code; the shader objects are no longer needed
        GL.glDetachShader(program, vert)
        GL.glDetachShader(program, frag)
        GL.glDeleteShader(vert)
        GL.glDeleteShader(frag)
        if not GL.glGetProgramiv(program, GL.GL_LINK_STATUS):
            info = GL.glGetProgramInfoLog(program)
            GL.glDeleteProgram(program)
            text = info.decode(errors="replace") if isinstance(info, bytes) else str(info)
            raise GLSetupError(f"shader program {name} does not link: {text.strip()}")
        self.program = program
        self._locations: dict[str, int] = {}

    def use(self) -> None:
        GL.glUseProgram(self.program)

    def _location(self, uniform: str) -> int:
        if uniform not in self._locations:
            self._locations[uniform] = GL.glGetUniformLocation(self.program, uniform)
        return self._locations[uniform]

    def set_matrix4(self, uniform: str, matrix: np.ndarray) -> None:
        data = np.ascontiguousarray(matrix, dtype=np.float32)
        GL.glUniformMatrix4fv(self._location(uniform), 1, GL.GL_TRUE, data)  # row-major numpy

    def set_matrix3(self, uniform: str, matrix: np.ndarray) -> None:
        data = np.ascontiguousarray(matrix, dtype=np.float32)
        GL.glUniformMatrix3fv(self._location(uniform), 1, GL.GL_TRUE, data)

    def set_vec3(self, uniform: str, value) -> None:
        x, y, z = (float(v) for v in value)
        GL.glUniform3f(self._location(uniform), x, y, z)

    def set_float(self, uniform: str, value: float) -> None:
        GL.glUniform1f(self._location(uniform), float(value))

    def set_int(self, uniform: str, value: int) -> None:
        GL.glUniform1i(self._location(uniform), int(value))

    def delete(self) -> None:
        if self.program:
            GL.glDeleteProgram(self.program)
            self.program = 0


# --- meshes ------------------------------------------------------------------------------------
class GLMesh:
    """A vertex array with position and (optional) normal buffers and an optional index buffer.

    Positions and normals live in separate buffers allocated ``GL_DYNAMIC_DRAW`` so the skin
    simulation can replace them every frame with :meth:`update_vertices` (one
    ``glBufferSubData`` each, no reallocation) while the indices stay put.
    """

    def __init__(
        self,
        positions: np.ndarray,
        normals: np.ndarray | None = None,
        indices: np.ndarray | None = None,
        mode: int = GL.GL_TRIANGLES,
        colors: np.ndarray | None = None,
    ) -> None:
        positions = as_gl_floats(positions, "positions")
        self.mode = mode
        self.vertex_count = len(positions)
        self.vao = GL.glGenVertexArrays(1)
        self.position_vbo = GL.glGenBuffers(1)
        self.normal_vbo = GL.glGenBuffers(1) if normals is not None else 0
        self.color_vbo = GL.glGenBuffers(1) if colors is not None else 0
        self.index_buffer = GL.glGenBuffers(1) if indices is not None else 0
        self.index_count = 0
        GL.glBindVertexArray(self.vao)
        try:
            self._fill(self.position_vbo, POSITION_LOCATION, positions)
            if normals is not None:
                normals = as_gl_floats(normals, "normals", self.vertex_count)
                self._fill(self.normal_vbo, NORMAL_LOCATION, normals)
            if colors is not None:
                colors = as_gl_floats(colors, "colors", self.vertex_count)
                self._fill(self.color_vbo, COLOR_LOCATION, colors)
            if indices is not None:
                flat = np.ascontiguousarray(indices, dtype=np.uint32).ravel()
                if flat.size and int(flat.max()) >= self.vertex_count:
                    raise ValueError("an index refers past the last vertex")
                self.index_count = int(flat.size)
                # the element buffer binding is VAO state: bind it while the VAO is bound
                GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, self.index_buffer)
                GL.glBufferData(GL.GL_ELEMENT_ARRAY_BUFFER, flat.nbytes, flat, GL.GL_STATIC_DRAW)
        finally:
            GL.glBindVertexArray(0)
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)

    @staticmethod
    def _fill(vbo: int, location: int, data: np.ndarray) -> None:
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, vbo)
        GL.glBufferData(GL.GL_ARRAY_BUFFER, data.nbytes, data, GL.GL_DYNAMIC_DRAW)
        GL.glEnableVertexAttribArray(location)
        GL.glVertexAttribPointer(location, 3, GL.GL_FLOAT, GL.GL_FALSE, 0, ctypes.c_void_p(0))

    def update_vertices(self, positions: np.ndarray, normals: np.ndarray | None = None) -> None:
        """Replace the vertex data in place; the vertex count must not change."""
        positions = as_gl_floats(positions, "positions", self.vertex_count)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.position_vbo)
        GL.glBufferSubData(GL.GL_ARRAY_BUFFER, 0, positions.nbytes, positions)
        if normals is not None and self.normal_vbo:
            normals = as_gl_floats(normals, "normals", self.vertex_count)
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.normal_vbo)
            GL.glBufferSubData(GL.GL_ARRAY_BUFFER, 0, normals.nbytes, normals)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)

    def draw(self) -> None:
        GL.glBindVertexArray(self.vao)
        if self.index_buffer:
            GL.glDrawElements(self.mode, self.index_count, GL.GL_UNSIGNED_INT, ctypes.c_void_p(0))
        else:
            GL.glDrawArrays(self.mode, 0, self.vertex_count)
        GL.glBindVertexArray(0)

    def delete(self) -> None:
        buffers = [b for b in (self.position_vbo, self.normal_vbo, self.color_vbo,
                               self.index_buffer) if b]
        if buffers:
            GL.glDeleteBuffers(len(buffers), np.asarray(buffers, dtype=np.uint32))
        if self.vao:
            GL.glDeleteVertexArrays(1, np.asarray([self.vao], dtype=np.uint32))
        self.vao = self.position_vbo = self.normal_vbo = self.color_vbo = self.index_buffer = 0


def draw_gradient_background(program: ShaderProgram, empty_vao: int, top, bottom) -> None:
    """The vertical gradient behind the puppet: one screen-filling triangle generated in the
    vertex shader (hence the empty VAO core profile needs), with no depth test or writes."""
    GL.glDisable(GL.GL_DEPTH_TEST)
    GL.glDepthMask(GL.GL_FALSE)
    program.use()
    program.set_vec3("u_top_color", top)
    program.set_vec3("u_bottom_color", bottom)
    GL.glBindVertexArray(empty_vao)
    GL.glDrawArrays(GL.GL_TRIANGLES, 0, 3)
    GL.glBindVertexArray(0)
    GL.glDepthMask(GL.GL_TRUE)
