"""Triangle meshes and polylines for the gizmos: spheres, tori, cylinders, the eq. 3.1
superquadric surface, joint range fans and cones. Plain numpy (no Qt, no GL), so the shapes
that are drawn are the shapes that are picked and tested."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

Mesh = tuple[np.ndarray, np.ndarray, np.ndarray]  # positions (n,3), normals (n,3), faces (m,3)

# a stable palette for bound points / per-element colours (distinct hues, never red or blue:
# those mean "bone" and "active chain")
PALETTE = np.array([
    (0.95, 0.75, 0.10), (0.20, 0.80, 0.35), (0.80, 0.35, 0.90), (0.10, 0.80, 0.80),
    (0.95, 0.50, 0.15), (0.55, 0.85, 0.10), (0.95, 0.45, 0.70), (0.45, 0.60, 0.30),
    (0.70, 0.55, 0.35), (0.30, 0.95, 0.65),
])


def palette_color(index: int) -> np.ndarray:
    return PALETTE[int(index) % len(PALETTE)]


@lru_cache(maxsize=64)
def _grid_faces(rows: int, cols: int, wrap_cols: bool) -> np.ndarray:
    """Quads of a (rows+1) × cols vertex grid split into triangles (cached: the gizmos are
    rebuilt on every drag step)."""
    faces = []
    width = cols if wrap_cols else cols + 1
    for i in range(rows):
        for j in range(cols):
            a = i * width + j
            b = i * width + (j + 1) % width
            c = (i + 1) * width + j
            d = (i + 1) * width + (j + 1) % width
            faces.append((a, c, b))
            faces.append((b, c, d))
    return np.asarray(faces, dtype=np.uint32)


def sphere(center: np.ndarray, radius: float, rings: int = 8, segments: int = 12) -> Mesh:
    theta = np.linspace(0.0, math.pi, rings + 1)
    phi = np.linspace(0.0, 2.0 * math.pi, segments, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    n = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], axis=-1).reshape(-1, 3)
    return (np.asarray(center) + radius * n, n, _grid_faces(rings, segments, True))


def _basis(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    z = np.asarray(axis, dtype=np.float64)
    z = z / max(np.linalg.norm(z), 1e-12)
    helper = np.array([0.0, 1.0, 0.0]) if abs(z[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return x, np.cross(z, x), z


def torus(center: np.ndarray, axis: np.ndarray, major: float, minor: float,
          rings: int = 20, sides: int = 8) -> Mesh:
    """A ring around ``axis`` (the effector marker of THESIS §8)."""
    x, y, z = _basis(axis)
    u = np.linspace(0.0, 2.0 * math.pi, rings, endpoint=False)
    v = np.linspace(0.0, 2.0 * math.pi, sides, endpoint=False)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    radial = np.cos(uu)[..., None] * x + np.sin(uu)[..., None] * y
    normal = np.cos(vv)[..., None] * radial + np.sin(vv)[..., None] * z
    pos = np.asarray(center) + major * radial + minor * normal
    return pos.reshape(-1, 3), normal.reshape(-1, 3), _torus_faces(rings, sides)


@lru_cache(maxsize=16)
def _torus_faces(rings: int, sides: int) -> np.ndarray:
    faces = []
    for i in range(rings):
        for j in range(sides):
            a, b = i * sides + j, i * sides + (j + 1) % sides
            c, d = ((i + 1) % rings) * sides + j, ((i + 1) % rings) * sides + (j + 1) % sides
            faces += [(a, c, b), (b, c, d)]
    return np.asarray(faces, dtype=np.uint32)


def cylinder(a: np.ndarray, b: np.ndarray, radius: float, segments: int = 10) -> Mesh:
    """An open tube from ``a`` to ``b`` (a bone)."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    axis = b - a if np.linalg.norm(b - a) > 1e-12 else np.array([0.0, 0.0, 1.0])
    x, y, _ = _basis(axis)
    phi = np.linspace(0.0, 2.0 * math.pi, segments, endpoint=False)
    ring = np.cos(phi)[:, None] * x + np.sin(phi)[:, None] * y
    pos = np.concatenate([a + radius * ring, b + radius * ring])
    return pos, np.concatenate([ring, ring]), _grid_faces(1, segments, True)


def cube(center: np.ndarray, half: float) -> Mesh:
    """A small axis-aligned cube (handles, magnets) with flat normals."""
    pos, nrm, faces = [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u, v = np.zeros(3), np.zeros(3)
            u[(axis + 1) % 3], v[(axis + 2) % 3] = 1.0, 1.0
            base = len(pos)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                pos.append(np.asarray(center) + half * (n + du * u + dv * v))
                nrm.append(n)
            faces += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return np.asarray(pos), np.asarray(nrm), np.asarray(faces, dtype=np.uint32)


def orient_faces(positions: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Faces wound counter-clockwise seen from the side their vertex normals point to (the
    hull shader lights two-sided by ``gl_FrontFacing``, so a flipped face would show dark)."""
    f = np.asarray(faces, dtype=np.uint32).copy()
    if not len(f):
        return f
    p = np.asarray(positions, dtype=np.float64)
    geometric = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    smooth = np.asarray(normals, dtype=np.float64)[f].sum(axis=1)
    flip = np.einsum("ij,ij->i", geometric, smooth) < 0.0
    f[flip] = f[flip][:, [0, 2, 1]]
    return f


def merge(meshes: list[Mesh]) -> Mesh:
    """One mesh from many (one draw call per layer)."""
    if not meshes:
        return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3), dtype=np.uint32)
    pos, nrm, faces, offset = [], [], [], 0
    for p, n, f in meshes:
        pos.append(p)
        nrm.append(n)
        faces.append(orient_faces(p, n, f) + offset)
        offset += len(p)
    return np.concatenate(pos), np.concatenate(nrm), np.concatenate(faces)


def _signed_pow(base: np.ndarray, exponent: float) -> np.ndarray:
    return np.sign(base) * np.abs(base) ** exponent


def superquadric_surface(center: np.ndarray, frame: np.ndarray, radii: np.ndarray, e: float,
                         n: float, rings: int = 12, segments: int = 20) -> Mesh:
    """The r = 1 surface of eq. 3.1 (Barr's parametric form): a point at latitude eta and
    longitude omega is (a1 cos^n(eta) cos^e(omega), a2 cos^n(eta) sin^e(omega), a3 sin^n(eta))
    in the bone's frame, which satisfies r = 1 for the inside-outside function of eq. 3.1."""
    eta = np.linspace(-math.pi / 2.0, math.pi / 2.0, rings + 1)
    omega = np.linspace(-math.pi, math.pi, segments, endpoint=False)
    et, om = np.meshgrid(eta, omega, indexing="ij")
    ce, se = _signed_pow(np.cos(et), n), _signed_pow(np.sin(et), n)
    local = np.stack([radii[0] * ce * _signed_pow(np.cos(om), e),
                      radii[1] * ce * _signed_pow(np.sin(om), e),
                      radii[2] * se], axis=-1).reshape(-1, 3)
    world = np.asarray(center) + local @ np.asarray(frame).T
    normals = world - np.asarray(center)
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    return world, normals, _grid_faces(rings, segments, True)


def mesh_edges(faces: np.ndarray) -> np.ndarray:
    """(k, 2) unique undirected edges of a triangle list (the wireframe)."""
    f = np.asarray(faces, dtype=np.int64)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0).astype(np.uint32)


def rotate_vector(v: np.ndarray, axis: np.ndarray, angle) -> np.ndarray:
    """Rodrigues' rotation of ``v`` about the unit ``axis``; an array of angles gives one
    rotated vector per angle, (k, 3)."""
    k = np.asarray(axis, dtype=np.float64)
    k = k / max(float(np.linalg.norm(k)), 1e-12)
    v = np.asarray(v, dtype=np.float64)
    a = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(a)[..., None], np.sin(a)[..., None]
    out = v * c + np.cross(k, v) * s + k * float(k @ v) * (1.0 - c)
    return out if a.ndim else out.reshape(3)


def fan(pivot: np.ndarray, axis: np.ndarray, reference: np.ndarray, lo: float, hi: float,
        radius: float, steps: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """A flat fan-shaped band (THESIS §4: one per plane) around ``axis`` from angle ``lo`` to
    ``hi`` measured from ``reference``: (triangle positions (3k, 3), rim points (steps+1, 3))."""
    angles = np.linspace(lo, hi, steps + 1)
    rim = np.asarray(pivot) + radius * rotate_vector(reference, axis, angles)
    tris = np.empty((steps, 3, 3))
    tris[:, 0], tris[:, 1], tris[:, 2] = pivot, rim[:-1], rim[1:]
    return tris.reshape(-1, 3), rim


def cone(apex: np.ndarray, axis: np.ndarray, half_angle: float, length: float,
         segments: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """The open cone of a cone-limited joint (fig. 7.2): (triangle positions, rim points)."""
    x, y, z = _basis(axis)
    half_angle = min(max(half_angle, 1e-3), math.pi - 1e-3)
    phi = np.linspace(0.0, 2.0 * math.pi, segments + 1)
    dirs = (math.cos(half_angle) * z + math.sin(half_angle) *
            (np.cos(phi)[:, None] * x + np.sin(phi)[:, None] * y))
    rim = np.asarray(apex) + length * dirs
    tris = np.empty((segments, 3, 3))
    tris[:, 0], tris[:, 1], tris[:, 2] = apex, rim[:-1], rim[1:]
    return tris.reshape(-1, 3), rim


def catmull_rom(points: np.ndarray, samples: int = 8) -> np.ndarray:
    """A smooth polyline through control points (the hand model's finger curves)."""
    p = np.asarray(points, dtype=np.float64)
    if len(p) < 3:
        return p
    ext = np.concatenate([p[:1], p, p[-1:]])
    out = []
    for i in range(1, len(ext) - 2):
        p0, p1, p2, p3 = ext[i - 1], ext[i], ext[i + 1], ext[i + 2]
        for t in np.linspace(0.0, 1.0, samples, endpoint=False):
            out.append(0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t * t
                              + (-p0 + 3 * p1 - 3 * p2 + p3) * t ** 3))
    out.append(p[-1])
    return np.asarray(out)


def polyline_segments(points: np.ndarray) -> np.ndarray:
    """GL_LINES endpoints of a polyline."""
    p = np.asarray(points, dtype=np.float64)
    if len(p) < 2:
        return np.zeros((0, 3))
    return np.stack([p[:-1], p[1:]], axis=1).reshape(-1, 3)
