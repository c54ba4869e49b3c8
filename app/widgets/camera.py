"""The free orbit camera of the main view (THESIS §8: orbit / pan / zoom for framing the final
shot). Plain numpy, no Qt, so the maths is tested without a window.

Conventions: right-handed world with +Y up (the OBJ / glTF convention most puppet meshes use);
matrices are 4×4 float64 for column vectors (``clip = P @ V @ world``), so they go to GLSL with
``transpose=True`` from row-major numpy memory.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

WORLD_UP = np.array([0.0, 1.0, 0.0])
PITCH_LIMIT = math.radians(89.0)  # never look straight down the up axis: the basis degenerates


def _vec3(x: float, y: float, z: float) -> np.ndarray:
    return np.array([x, y, z], dtype=np.float64)


@dataclass
class OrbitCamera:
    """A camera on a sphere of radius ``distance`` around ``target``.

    ``yaw`` turns about world +Y (0 looks along -Z, from +Z), ``pitch`` lifts the eye above the
    target's horizontal plane. ``scene_radius`` (set by :meth:`frame`) scales the zoom limits and
    the clipping planes to the puppet's size, so any mesh unit works.
    """

    target: np.ndarray = field(default_factory=lambda: _vec3(0.0, 0.0, 0.0))
    distance: float = 3.0
    yaw: float = math.radians(30.0)
    pitch: float = math.radians(15.0)
    fov_y: float = math.radians(40.0)
    scene_radius: float = 1.0

    # zoom limits, relative to scene_radius
    min_distance_factor: float = 0.05
    max_distance_factor: float = 50.0

    @property
    def min_distance(self) -> float:
        return self.scene_radius * self.min_distance_factor

    @property
    def max_distance(self) -> float:
        return self.scene_radius * self.max_distance_factor

    # --- basis -----------------------------------------------------------------------------
    def forward(self) -> np.ndarray:
        """Unit vector from the eye toward the target."""
        cp = math.cos(self.pitch)
        return -_vec3(cp * math.sin(self.yaw), math.sin(self.pitch), cp * math.cos(self.yaw))

    def right(self) -> np.ndarray:
        r = np.cross(self.forward(), WORLD_UP)
        return r / np.linalg.norm(r)

    def up(self) -> np.ndarray:
        return np.cross(self.right(), self.forward())

    def eye(self) -> np.ndarray:
        return np.asarray(self.target, dtype=np.float64) - self.distance * self.forward()

    # --- matrices --------------------------------------------------------------------------
    def view_matrix(self) -> np.ndarray:
        """World → eye space (a look-at matrix)."""
        f, r, u = self.forward(), self.right(), self.up()
        eye = self.eye()
        view = np.identity(4)
        view[0, :3], view[1, :3], view[2, :3] = r, u, -f
        view[:3, 3] = -view[:3, :3] @ eye
        return view

    def clip_planes(self) -> tuple[float, float]:
        """Near and far planes that keep the whole scene (and a floor twice its size) in view
        while keeping depth precision: near never hugs zero."""
        near = max(self.distance - 3.0 * self.scene_radius, self.distance * 0.02, 1e-6)
        far = self.distance + 6.0 * self.scene_radius
        return near, far

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Eye → clip space, a symmetric perspective frustum (the gluPerspective matrix)."""
        aspect = max(aspect, 1e-6)
        near, far = self.clip_planes()
        f = 1.0 / math.tan(self.fov_y / 2.0)
        proj = np.zeros((4, 4))
        proj[0, 0] = f / aspect
        proj[1, 1] = f
        proj[2, 2] = (far + near) / (near - far)
        proj[2, 3] = 2.0 * far * near / (near - far)
        proj[3, 2] = -1.0
        return proj

    def fov_x(self, aspect: float) -> float:
        return 2.0 * math.atan(math.tan(self.fov_y / 2.0) * aspect)

    # --- interaction -----------------------------------------------------------------------
    def orbit(self, d_yaw: float, d_pitch: float) -> None:
        """Turn the eye around the target; the distance stays, the pitch stops short of the
        poles."""
        self.yaw = (self.yaw + d_yaw) % (2.0 * math.pi)
        self.pitch = min(max(self.pitch + d_pitch, -PITCH_LIMIT), PITCH_LIMIT)

    def pan(self, dx: float, dy: float) -> None:
        """Slide target and eye in the view plane. ``dx``/``dy`` are in units of the viewport
        height, so a drag across the full height moves the target by the visible height at
        the target's depth (the point under the cursor stays under it)."""
        visible_height = 2.0 * self.distance * math.tan(self.fov_y / 2.0)
        offset = (-dx * self.right() + dy * self.up()) * visible_height
        self.target = np.asarray(self.target, dtype=np.float64) + offset

    def zoom(self, factor: float) -> None:
        """Multiply the distance by ``factor`` (< 1 moves closer), clamped to the zoom limits."""
        if factor <= 0.0 or not math.isfinite(factor):
            return
        self.distance = min(max(self.distance * factor, self.min_distance), self.max_distance)

    def frame(self, bounds: np.ndarray, aspect: float, margin: float = 1.15) -> None:
        """Aim at the centre of ``bounds`` (2×3: min, max) and back off until the bounding
        sphere, enlarged by ``margin``, fits the narrower of the two fields of view."""
        bounds = np.asarray(bounds, dtype=np.float64)
        lo, hi = bounds[0], bounds[1]
        radius = float(np.linalg.norm(hi - lo)) / 2.0
        if not math.isfinite(radius) or radius <= 0.0:
            radius = 1.0
        self.target = (lo + hi) / 2.0
        self.scene_radius = radius
        half_fov = min(self.fov_y, self.fov_x(aspect)) / 2.0
        # the sphere touches the frustum's side planes when sin(half_fov) = r / d
        self.distance = radius * margin / math.sin(half_fov)


# --- the editing viewports' orthographic cameras --------------------------------------------
# view name → (direction the camera looks along, screen-up direction), world axes, +Y up
ORTHO_VIEWS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "front": ((0.0, 0.0, -1.0), (0.0, 1.0, 0.0)),  # from +Z: X right, Y up
    "side": ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),  # from +X: -Z right, Y up
    "top": ((0.0, -1.0, 0.0), (0.0, 0.0, -1.0)),  # from +Y: X right, -Z up
}


@dataclass
class OrthoCamera:
    """A fixed-direction orthographic camera for the front / side / top editing viewports:
    pan and zoom only (THESIS §8: editing views show the rig undistorted, so a bone drawn in
    the front view lies exactly in the XY plane). ``half_height`` is half the visible world
    height; ``target`` the point at the view centre."""

    view: str = "front"
    target: np.ndarray = field(default_factory=lambda: _vec3(0.0, 0.0, 0.0))
    half_height: float = 1.5
    scene_radius: float = 1.0

    def __post_init__(self) -> None:
        if self.view not in ORTHO_VIEWS:
            raise ValueError(f"unknown view {self.view!r}; choose one of {', '.join(ORTHO_VIEWS)}")

    def forward(self) -> np.ndarray:
        return np.array(ORTHO_VIEWS[self.view][0], dtype=np.float64)

    def up(self) -> np.ndarray:
        return np.array(ORTHO_VIEWS[self.view][1], dtype=np.float64)

    def right(self) -> np.ndarray:
        return np.cross(self.forward(), self.up())

    @property
    def distance(self) -> float:
        # the eye backs off far enough that the whole scene is in front of it
        return 4.0 * self.scene_radius

    def eye(self) -> np.ndarray:
        return np.asarray(self.target, dtype=np.float64) - self.distance * self.forward()

    def view_matrix(self) -> np.ndarray:
        f, r, u = self.forward(), self.right(), self.up()
        view = np.identity(4)
        view[0, :3], view[1, :3], view[2, :3] = r, u, -f
        view[:3, 3] = -view[:3, :3] @ self.eye()
        return view

    def clip_planes(self) -> tuple[float, float]:
        return max(self.distance - 3.0 * self.scene_radius, 1e-6), self.distance + 3.0 * \
            self.scene_radius

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Eye → clip space, the glOrtho matrix of a box ``half_height * aspect`` wide."""
        aspect = max(aspect, 1e-6)
        near, far = self.clip_planes()
        top = self.half_height
        right = top * aspect
        proj = np.identity(4)
        proj[0, 0] = 1.0 / right
        proj[1, 1] = 1.0 / top
        proj[2, 2] = -2.0 / (far - near)
        proj[2, 3] = -(far + near) / (far - near)
        return proj

    def orbit(self, d_yaw: float, d_pitch: float) -> None:
        """Editing views never orbit: their axis is the point of them."""

    def pan(self, dx: float, dy: float) -> None:
        """Slide the view; ``dx``/``dy`` in units of the viewport height (the point under the
        cursor stays under it)."""
        offset = (-dx * self.right() + dy * self.up()) * 2.0 * self.half_height
        self.target = np.asarray(self.target, dtype=np.float64) + offset

    def zoom(self, factor: float) -> None:
        if factor <= 0.0 or not math.isfinite(factor):
            return
        lo, hi = self.scene_radius * 0.02, self.scene_radius * 50.0
        self.half_height = min(max(self.half_height * factor, lo), hi)

    def frame(self, bounds: np.ndarray, aspect: float, margin: float = 1.15) -> None:
        """Centre ``bounds`` (2×3) and zoom so its projection fits the view."""
        bounds = np.asarray(bounds, dtype=np.float64)
        lo, hi = bounds[0], bounds[1]
        radius = float(np.linalg.norm(hi - lo)) / 2.0
        if not math.isfinite(radius) or radius <= 0.0:
            radius = 1.0
        self.target = (lo + hi) / 2.0
        self.scene_radius = radius
        extent = np.abs(hi - lo) / 2.0
        half_w = float(abs(self.right()) @ extent)
        half_h = float(abs(self.up()) @ extent)
        self.half_height = max(half_h, half_w / max(aspect, 1e-6), 1e-3 * radius) * margin
