"""Build the inner layer ("reduced model", THESIS §2): a coarse rigid point layer inside the
hull, near its medial surface (Du & Qin 2004; Pfaff & Wüthrich 2007).

Per hull vertex v with outward unit normal n:

1. **Thickness** t(v): a ray cast from v along -n to the first triangle it meets that is not
   one of v's own. A hit counts when the triangle is met from the inside (facing the way most
   first hits face: a back face on a well-wound mesh); a miss (holes in open meshes) or a hit
   facing the other way (a ray that slipped out and met another shell) does not. Uncounted
   vertices take the mean thickness of their measured mesh neighbours, and every thickness is
   clamped to twice the median of its spatial neighbourhood so a ray slipping through a crack
   cannot shoot a point across the model. When most rays along -n miss but those along +n hit,
   the normals point inward and are turned round.
2. **Medial radius** r(v): the shrinking-ball construction (Ma, Bae & Choi 2012). The ball
   tangent to the surface at v, centre c = v - r n, starts at r = t/2 (it then touches the far
   wall the ray hit) and shrinks while a surface sample lies inside it, to the ball through v
   and that sample: r' = |v - q|^2 / (2 n·(v - q)). The final centre lies near the medial
   surface; a cap vertex of a capsule goes to the centre of its hemisphere, not to the middle of
   the capsule where its ray's midpoint is. Faceted meshes have normals a few degrees off the
   smooth surface's, and a tangent ball along a tilted normal would shrink to nothing; so a
   sample must lie more than ``_BALL_TOLERANCE`` r inside the ball, and at a separation angle
   of at least ``_SEPARATION_DEG`` from v, to shrink it.
3. **Inner position** v + inset (c - v) (``InnerLayerParameters.inset``: 0 on the hull, 1 on the
   medial surface).
4. **Clustering** of the inner positions into about ``target_count`` inner points by k-means
   (deterministic farthest-point seeding + Lloyd iterations). The feature of a vertex is its
   inner position plus ``_HULL_WEIGHT`` times its hull position: with inset 1 a whole sphere
   collapses onto its centre, and the hull term still splits it into surface patches of
   similar size. Each inner point is the centroid of its members' inner positions.
5. **Outer counterweight rest offset** (THESIS §2, skin): along the outward normal, a quarter of
   the local thickness 2r, clamped to [0.2 %, 5 %] of the bounding-box diagonal, so thin parts
   (ears) get a thin skin and no counterweight sits absurdly far out on thick ones.

**Dense meshes.** Up to ``MAX_BALL_VERTICES`` vertices every vertex gets its own ray and ball.
A shrinking-ball query near a medial point is close to every surface sample at once (the
centre of a sphere is), so that step grows with the square of the vertex count: 41k vertices
took a minute, 164k more than five. A denser mesh is therefore measured on a bounded, evenly
spread subset — one vertex per cell of a grid sized to give about ``MAX_BALL_VERTICES`` of
them, tested against about three times as many surface samples — and every other vertex takes
the medial radius and the cluster of the subset vertex nearest to it *along the surface*
(multi-source Dijkstra over the edges, so a vertex of the upper lip never takes its radius or
its inner point from the lower lip across the mouth slit). The inner layer holds a few hundred
points; a 1.7-million-vertex sculpt then opens in seconds, with progress and cancel.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import trimesh
from scipy import sparse
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from app.model.errors import MeshVolumeError
from app.model.io.mesh_io import vertex_normals
from app.model.mesh_edges import is_watertight
from app.model.puppet import Hull, InnerLayer, InnerLayerParameters
from app.model.ranges import range_problems

ProgressCallback = Callable[[float, str], None]

_FLAT_RATIO = 1e-4  # smallest / largest spread of the vertices below which a mesh is flat
_HULL_WEIGHT = 0.5  # weight of the hull position in the clustering feature (see step 4)
_SPIKE_FACTOR = 2.0  # thickness clamp: at most this times the neighbourhood median
_SPIKE_NEIGHBOURS = 16
_SEPARATION_DEG = 30.0  # shrinking ball: ignore samples this close in angle (normal noise)
_BALL_TOLERANCE = 0.15  # ... and samples less than this fraction of r inside the ball
_SHRINK_ITERATIONS = 40
_LLOYD_ITERATIONS = 30
_OUTER_FRACTION = 0.25  # outer offset = this times the local thickness
_OUTER_MIN, _OUTER_MAX = 0.002, 0.05  # ... clamped to these fractions of the diagonal
_RAY_CHUNKS = 8
MAX_BALL_VERTICES = 8000  # above this, rays and balls run on an evenly spread subset
_SAMPLES_PER_BALL = 3  # surface samples per ball vertex (a vertex and two triangle centres)
_BALL_CHUNK = 2000  # balls per tree query: progress (and cancel) at least this often
_SUBSET_NEIGHBOURS = 8  # the subset's "mesh neighbours" for filling missed rays
_GRID_BITS = 26  # values a decision reads are snapped to 2^-26 (1.5e-8) of the model's size


class _Progress:
    """Forwards strictly non-decreasing fractions to the caller's callback (if any)."""

    def __init__(self, callback: ProgressCallback | None) -> None:
        self._callback = callback
        self._last = 0.0

    def __call__(self, fraction: float, message: str) -> None:
        if self._callback is None:
            return
        self._last = max(self._last, min(1.0, fraction))
        self._callback(self._last, message)


def build_inner_layer(
    hull: Hull,
    parameters: InnerLayerParameters | None = None,
    progress: ProgressCallback | None = None,
) -> InnerLayer:
    """Approximate the hull's medial surface and reduce it to about
    ``parameters.target_count`` inner points (see the module docstring for the method).

    Raises :class:`MeshVolumeError` for a flat mesh or one that encloses no volume, and
    ``ValueError`` for parameters out of range. Same input gives the identical layer, and on
    another CPU the same layer up to the last bits of its floats (see the snapping below)."""
    parameters = parameters if parameters is not None else InnerLayerParameters()
    _check_parameters(parameters)
    report = _Progress(progress)
    report(0.0, "Checking the hull")
    vertices = np.asarray(hull.vertices, dtype=np.float64)
    faces = np.asarray(hull.faces, dtype=np.int64)
    _check_volume(vertices, faces)
    diagonal = float(np.linalg.norm(np.ptp(vertices, axis=0)))
    # Computed values that feed a decision (a threshold, a nearest sample, a nearest centre)
    # are snapped to a grid far finer than any feature size and far coarser than the last bits
    # in which another CPU's arithmetic differs (SIMD sums, FMA, the single-precision ray
    # engine): a symmetric model has exact ties (two vertices equally far from a seed, one
    # vertex equally near two centres), and they must fall the same way on every machine.
    unit = _grid_unit(diagonal)
    normals = _snap(_unit_normals(hull, vertices, faces), _grid_unit(1.0))
    mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)

    balls, samples, graph = _measured_vertices(mesh, report)
    thickness, valid, normals = _ray_thickness(mesh, balls, normals, diagonal, report)
    thickness = _snap(_fill_from_neighbours(thickness, valid, graph), unit)
    thickness = _clamp_spikes(vertices[balls], thickness)
    report(0.45, "Fitting medial balls")
    radius = _shrink_balls(vertices[balls], normals[balls], 0.5 * thickness, samples, report,
                           bounded=len(balls) < len(vertices))
    source = _nearest_along_surface(mesh, balls, report)
    radius = radius[source]
    medial = vertices - normals * radius[:, None]
    inner_positions = vertices + parameters.inset * (medial - vertices)
    report(0.6, "Grouping hull vertices into inner points")

    count = min(parameters.target_count, len(balls))
    features = _snap(np.hstack([inner_positions, _HULL_WEIGHT * vertices]), unit)
    labels = _kmeans(features[balls], count, report, start=0.6, stop=0.97, unit=unit)[source]
    points = _centroids(inner_positions, labels)
    report(0.98, "Keeping the inner points inside the hull")
    points = _keep_inside(mesh, points, inner_positions, labels)

    local_thickness = 2.0 * radius
    offset_length = np.clip(
        _OUTER_FRACTION * local_thickness, _OUTER_MIN * diagonal, _OUTER_MAX * diagonal
    )
    outer_offsets = normals * offset_length[:, None]
    report(1.0, "Inner layer ready")
    return InnerLayer(
        points=points,
        vertex_to_inner=labels,
        outer_offsets=outer_offsets,
        parameters=InnerLayerParameters(parameters.target_count, parameters.inset),
    )


# --------------------------------------------------------------------------------------------
# checks


def _check_parameters(parameters: InnerLayerParameters) -> None:
    problems = range_problems(parameters)  # the ranges InnerLayerParameters declares
    if problems:
        raise ValueError(problems[0])


def _check_volume(vertices: np.ndarray, faces: np.ndarray) -> None:
    """A mesh whose vertices (nearly) lie in one plane has no inside for an inner layer."""
    if len(vertices) < 4 or len(faces) < 2:
        raise MeshVolumeError(
            "the mesh is flat: it has no volume to put an inner layer in "
            f"(only {len(vertices)} vertices and {len(faces)} triangles)"
        )
    if not np.all(np.isfinite(vertices)):
        raise MeshVolumeError("the mesh has coordinates that are not finite numbers")
    spread = np.linalg.svd(vertices - vertices.mean(axis=0), compute_uv=False)
    if spread[0] <= 0 or spread[-1] <= _FLAT_RATIO * spread[0]:
        raise MeshVolumeError(
            "the mesh is flat: it has no volume to put an inner layer in "
            "(all its vertices lie in one plane)"
        )


def _unit_normals(hull: Hull, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    normals = np.asarray(hull.normals, dtype=np.float64)
    if normals.shape == vertices.shape and np.all(np.isfinite(normals)):
        length = np.linalg.norm(normals, axis=1)
        if np.all(length > 1e-12):
            return normals / length[:, None]
    return vertex_normals(vertices, faces)  # missing or broken normals: derive from faces


# --------------------------------------------------------------------------------------------
# which vertices are measured


def _measured_vertices(mesh: trimesh.Trimesh, report: _Progress
                       ) -> tuple[np.ndarray, np.ndarray, sparse.csr_matrix]:
    """The vertices that get a ray and a ball, the surface samples their balls are tested
    against, and the neighbour graph among them that fills rays which missed: every vertex,
    every vertex and triangle centre, the mesh's edges — or, for a dense mesh, a spread
    subset, about three samples per ball, and the subset's nearest neighbours."""
    vertices = np.asarray(mesh.vertices)
    n = len(vertices)
    if n <= MAX_BALL_VERTICES:
        samples = np.vstack([vertices, np.asarray(mesh.triangles_center)])
        return np.arange(n), samples, _adjacency(np.asarray(mesh.faces), n)
    report(0.01, "Choosing where to measure the dense mesh")
    area = float(mesh.area)
    balls = _spread_subset(vertices, area, MAX_BALL_VERTICES)
    report(0.02, "Choosing where to measure the dense mesh")
    samples = vertices[_spread_subset(vertices, area, _SAMPLES_PER_BALL * MAX_BALL_VERTICES)]
    graph = _neighbour_graph(vertices[balls], _SUBSET_NEIGHBOURS)
    report(0.03, "Preparing the ray caster")
    # one ray builds the ray caster's scene (seconds on a dense mesh) between two reports
    mesh.ray.intersects_any(vertices[:1], np.array([[0.0, 0.0, 1.0]]))
    report(0.04, "Measuring thickness")
    return balls, samples, graph


def _spread_subset(vertices: np.ndarray, area: float, target: int) -> np.ndarray:
    """Sorted indices of about ``target`` vertices spread evenly over the surface: the first
    vertex in each occupied cell of a cubic grid whose cell size gives that many cells
    (deterministic: the same mesh always gives the same subset)."""
    low = vertices.min(axis=0)
    cell = max(np.sqrt(area / target), 1e-12)
    for _ in range(6):
        cells = np.floor((vertices - low) / cell).astype(np.int64)
        span = cells.max(axis=0) + 1
        key = (cells[:, 0] * span[1] + cells[:, 1]) * span[2] + cells[:, 2]
        _, first = np.unique(key, return_index=True)
        if len(first) <= 1.15 * target:
            break
        cell *= np.sqrt(len(first) / target)
    return np.sort(first)


def _neighbour_graph(points: np.ndarray, k: int) -> sparse.csr_matrix:
    """Symmetric 0/1 graph joining each point to its ``k`` nearest others."""
    k = min(k + 1, len(points))
    _, near = cKDTree(points).query(points, k=k)
    rows = np.repeat(np.arange(len(points)), k - 1)
    cols = near[:, 1:].reshape(-1)
    graph = sparse.coo_matrix((np.ones(len(rows)), (rows, cols)),
                              shape=(len(points), len(points))).tocsr()
    return ((graph + graph.T) > 0).astype(np.float64).tocsr()


def _nearest_along_surface(mesh: trimesh.Trimesh, balls: np.ndarray, report: _Progress
                           ) -> np.ndarray:
    """For every vertex the position in ``balls`` of the measured vertex nearest along the
    mesh's edges (itself when it is measured). Vertices no edge path reaches (a shell without
    a measured vertex) take the nearest measured vertex in space."""
    n = len(mesh.vertices)
    if len(balls) == n:
        return np.arange(n)
    report(0.52, "Spreading the measurements over the dense mesh")
    vertices, faces = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    rows, cols = np.concatenate([faces[:, 0], faces[:, 1], faces[:, 2]]), \
        np.concatenate([faces[:, 1], faces[:, 2], faces[:, 0]])
    lengths = np.linalg.norm(vertices[rows] - vertices[cols], axis=1) + 1e-300
    edges = sparse.csr_matrix((lengths, (rows, cols)), shape=(n, n))
    report(0.55, "Spreading the measurements over the dense mesh")
    distance, _, source = dijkstra(edges, directed=False, indices=balls, min_only=True,
                                   return_predecessors=True)
    position = np.full(n, -1, dtype=np.int64)
    position[balls] = np.arange(len(balls))
    nearest = np.full(n, -1, dtype=np.int64)
    reached = np.isfinite(distance) & (source >= 0)
    nearest[reached] = position[source[reached]]
    if not reached.all():
        _, near = cKDTree(vertices[balls]).query(vertices[~reached], k=1)
        nearest[~reached] = near
    report(0.58, "Spreading the measurements over the dense mesh")
    return nearest


# --------------------------------------------------------------------------------------------
# step 1: thickness by inward rays


def _cast(
    mesh: trimesh.Trimesh, index: np.ndarray, directions: np.ndarray, diagonal: float,
    report: _Progress
) -> tuple[np.ndarray, np.ndarray]:
    """Distance from each vertex ``index[i]`` along ``directions[i]`` to the first triangle not
    its own (NaN on a miss) and the cosine between that triangle's normal and the ray (NaN on
    a miss)."""
    vertices = np.asarray(mesh.vertices)[index]
    n = len(vertices)
    # Offset the origins a little so a ray does not start on its own triangles; the second
    # term covers single-precision ray engines on models far from the origin.
    epsilon = 1e-6 * diagonal + 1e-6 * float(np.abs(vertices).max())
    origins = vertices + epsilon * directions
    distance = np.full(n, np.nan)
    facing = np.full(n, np.nan)
    face_normals = np.asarray(mesh.face_normals)
    faces = np.asarray(mesh.faces)
    bounds = np.linspace(0, n, _RAY_CHUNKS + 1).astype(int)
    for chunk, (lo, hi) in enumerate(zip(bounds[:-1], bounds[1:], strict=True)):
        if hi > lo:
            tri, ray, location = mesh.ray.intersects_id(
                origins[lo:hi], directions[lo:hi], multiple_hits=False, return_locations=True
            )
            ray = ray + lo
            foreign = ~np.any(faces[tri] == index[ray][:, None], axis=1)  # not v's own triangle
            length = np.linalg.norm(location - vertices[ray], axis=1)
            keep = foreign & (length > 2 * epsilon)
            distance[ray[keep]] = length[keep]
            facing[ray[keep]] = np.einsum(
                "ij,ij->i", face_normals[tri[keep]], directions[ray[keep]]
            )
        report(0.05 + 0.35 * (chunk + 1) / _RAY_CHUNKS, "Measuring thickness")
    return distance, facing


def _ray_thickness(
    mesh: trimesh.Trimesh, index: np.ndarray, normals: np.ndarray, diagonal: float,
    report: _Progress
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Thickness along -n from the vertices ``index``, which rays count as valid, and all the
    normals (turned round when they point inward). A ray is valid when it meets the far wall
    from the inside: the hit triangle faces the same way as most first hits do (for a
    well-wound mesh a back face), not grazing. Hits facing the other way are rays that
    slipped out through a hole or met another shell from outside."""
    distance, facing = _cast(mesh, index, -normals[index], diagonal, report)
    hits = np.count_nonzero(~np.isnan(distance))
    if hits < 0.9 * len(distance):
        # Many misses: perhaps the normals point inward. Inward rays from a closed surface
        # always meet it again, outward ones mostly escape, so keep the side that hits more.
        out_distance, out_facing = _cast(mesh, index, normals[index], diagonal, report)
        if np.count_nonzero(~np.isnan(out_distance)) > hits:
            normals, distance, facing = -normals, out_distance, out_facing
    measured = ~np.isnan(facing)
    if not np.any(measured):
        raise MeshVolumeError(
            "the mesh encloses no volume: no inward ray meets the surface again, "
            "so there is nowhere to put an inner layer"
        )
    # Mesh winding may disagree with the given normals; the majority sets the convention.
    sign = 1.0 if np.count_nonzero(facing > 0) >= np.count_nonzero(facing < 0) else -1.0
    valid = measured & (sign * np.nan_to_num(facing) > 0.05)
    if not np.any(valid):
        raise MeshVolumeError(
            "the mesh encloses no volume: no inward ray meets the inside of the surface, "
            "so there is nowhere to put an inner layer"
        )
    return np.where(valid, distance, np.nan), valid, normals


def _adjacency(faces: np.ndarray, n: int) -> sparse.csr_matrix:
    rows = np.concatenate([faces[:, 0], faces[:, 1], faces[:, 2]])
    cols = np.concatenate([faces[:, 1], faces[:, 2], faces[:, 0]])
    graph = sparse.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n)).tocsr()
    graph = ((graph + graph.T) > 0).astype(np.float64)
    return graph.tocsr()


def _fill_from_neighbours(
    thickness: np.ndarray, valid: np.ndarray, graph: sparse.csr_matrix
) -> np.ndarray:
    """Vertices whose ray missed (holes) or met a front face take the mean thickness of their
    measured neighbours in ``graph`` (mesh edges, or a subset's nearest neighbours), growing
    ring by ring; a shell with no measured vertex at all takes the median of the whole mesh."""
    thickness = thickness.copy()
    known = valid.copy()
    while not np.all(known):
        values = np.where(known, thickness, 0.0)
        total = graph @ values
        count = graph @ known.astype(np.float64)
        grow = ~known & (count > 0)
        if not np.any(grow):
            break
        thickness[grow] = total[grow] / count[grow]
        known |= grow
    thickness[~known] = np.median(thickness[valid])
    return thickness


def _clamp_spikes(vertices: np.ndarray, thickness: np.ndarray) -> np.ndarray:
    """Limit every thickness to a multiple of the median of its spatial neighbourhood."""
    k = min(_SPIKE_NEIGHBOURS, len(vertices))
    _, neighbours = cKDTree(vertices).query(vertices, k=k)
    local = np.median(thickness[neighbours.reshape(len(vertices), k)], axis=1)
    return np.minimum(thickness, _SPIKE_FACTOR * local)


# --------------------------------------------------------------------------------------------
# step 2: medial radius by shrinking balls


def _shrink_balls(points: np.ndarray, normals: np.ndarray, radius: np.ndarray,
                  samples: np.ndarray, report: _Progress, bounded: bool = False) -> np.ndarray:
    """Shrink each tangent ball at a point (centre p - r n) until no surface sample lies
    strictly inside it. The tree is queried ``_BALL_CHUNK`` balls at a time, so a large job
    reports progress (and can be cancelled) often; the result does not depend on the chunks.

    ``bounded`` (the dense-mesh subset) asks the tree only for samples inside the ball: the
    centre of a round part is near every sample at once, and a bounded search on an uncompacted
    tree skips most of them (5x on a sphere). Ties between equally near samples may then fall
    differently, so the exact path keeps the plain query and its layers stay as they were."""
    tree = cKDTree(samples, compact_nodes=not bounded)
    radius = radius.copy()
    active = np.flatnonzero(radius > 0)
    cos_separation = np.cos(np.radians(_SEPARATION_DEG))
    for iteration in range(_SHRINK_ITERATIONS):
        if len(active) == 0:
            break
        p, n, r = points[active], normals[active], radius[active]
        centre = p - n * r[:, None]
        nearest = np.empty(len(active), dtype=np.int64)
        distance = np.empty(len(active))
        reach = r * (1.0 - _BALL_TOLERANCE)  # a sample nearer than this shrinks the ball
        order = np.argsort(reach, kind="stable") if bounded else np.arange(len(active))
        for lo in range(0, len(active), _BALL_CHUNK):
            chunk = order[lo:lo + _BALL_CHUNK]
            bound = float(reach[chunk].max()) if bounded else np.inf
            distance[chunk], nearest[chunk] = tree.query(centre[chunk], k=1,
                                                         distance_upper_bound=bound)
            report(0.45 + 0.07 * min(1.0, (iteration + lo / len(active)) / 8),
                   "Fitting medial balls")
        inside = distance < reach
        nearest[~inside] = 0  # (no sample within the bound: the tree answers len(samples))
        q = samples[nearest]
        pq = p - q
        along = np.einsum("ij,ij->i", n, pq)
        shrink = inside & (along > 0)
        new_r = np.where(shrink, np.einsum("ij,ij->i", pq, pq) / np.maximum(2 * along, 1e-300), r)
        # Separation angle between v and q seen from the new centre: a tiny angle means q is a
        # near neighbour that only looks inside because vertex normals are approximate.
        new_centre = p - n * new_r[:, None]
        to_p = p - new_centre
        to_q = q - new_centre
        cos_angle = np.einsum("ij,ij->i", to_p, to_q) / np.maximum(
            np.linalg.norm(to_p, axis=1) * np.linalg.norm(to_q, axis=1), 1e-300
        )
        shrink &= cos_angle < cos_separation
        radius[active[shrink]] = new_r[shrink]
        active = active[shrink]
    return radius


# --------------------------------------------------------------------------------------------
# step 4: clustering


def _grid_unit(size: float) -> float:
    """A power of two near ``size`` * 2^-_GRID_BITS: snapping to it is exact arithmetic."""
    return float(2.0 ** (np.floor(np.log2(max(size, 1e-300))) - _GRID_BITS))


def _snap(values: np.ndarray, unit: float) -> np.ndarray:
    return np.round(np.asarray(values, dtype=np.float64) / unit) * unit


def _squared_distances(features: np.ndarray, centre: np.ndarray) -> np.ndarray:
    # column by column, not einsum: the same additions in the same order on every CPU
    step = features - centre
    total = step[:, 0] * step[:, 0]
    for column in range(1, step.shape[1]):
        total = total + step[:, column] * step[:, column]
    return total


def _farthest_point_seeds(features: np.ndarray, count: int, unit: float = 0.0) -> np.ndarray:
    """Deterministic k-means seeding: start next to the mean, then keep taking the point
    farthest from every seed so far (ties go to the lowest index). With a grid ``unit`` the
    distances are compared rounded to it, so near-ties are ties on every CPU."""
    def rounded(d: np.ndarray) -> np.ndarray:
        return _snap(d, unit * unit * 2.0 ** 8) if unit > 0 else d

    centre = _snap(features.mean(axis=0), unit) if unit > 0 else features.mean(axis=0)
    first = int(np.argmin(rounded(_squared_distances(features, centre))))
    seeds = [first]
    distance = rounded(_squared_distances(features, features[first]))
    for _ in range(1, count):
        nxt = int(np.argmax(distance))
        seeds.append(nxt)
        distance = np.minimum(distance, rounded(_squared_distances(features, features[nxt])))
    return np.asarray(seeds, dtype=np.int64)


def _kmeans(
    features: np.ndarray, count: int, report: _Progress, start: float, stop: float,
    unit: float = 0.0
) -> np.ndarray:
    """Labels 0..k-1 (k <= count, every label used) from Lloyd iterations; with a grid
    ``unit`` every centre is snapped to it (see ``build_inner_layer``)."""
    centres = features[_farthest_point_seeds(features, count, unit)].copy()
    report(start + 0.2 * (stop - start), "Grouping hull vertices into inner points")
    labels = np.full(len(features), -1, dtype=np.int64)
    for iteration in range(_LLOYD_ITERATIONS):
        _, new_labels = cKDTree(centres).query(features, k=1)
        new_labels = new_labels.astype(np.int64)
        if np.array_equal(new_labels, labels):
            break
        labels = new_labels
        sizes = np.bincount(labels, minlength=len(centres))
        sums = np.zeros_like(centres)
        np.add.at(sums, labels, features)
        used = sizes > 0
        centres[used] = sums[used] / sizes[used, None]  # an emptied centre stays where it was
        if unit > 0:
            centres = _snap(centres, unit)
        fraction = 0.2 + 0.8 * (iteration + 1) / _LLOYD_ITERATIONS
        report(start + fraction * (stop - start), "Grouping hull vertices into inner points")
    # Renumber so every inner point has members, in order of first appearance of a centre.
    used = np.unique(labels)
    renumber = np.full(len(centres), -1, dtype=np.int64)
    renumber[used] = np.arange(len(used))
    return renumber[labels]


def _keep_inside(
    mesh: trimesh.Trimesh, points: np.ndarray, positions: np.ndarray, labels: np.ndarray
) -> np.ndarray:
    """On a closed hull, an inner point whose cluster bends round a concave region can have its
    centroid just outside; such a point moves to its member inner position nearest the centroid
    (which is inside: it lies between a hull vertex and its medial point)."""
    if not is_watertight(np.asarray(mesh.faces)):
        return points  # inside/outside is undefined for open meshes
    outside = np.flatnonzero(~mesh.contains(points))
    points = points.copy()
    for index in outside:
        members = np.flatnonzero(labels == index)
        offsets = positions[members] - points[index]
        points[index] = positions[members[np.argmin(np.einsum("ij,ij->i", offsets, offsets))]]
    return points


def _centroids(positions: np.ndarray, labels: np.ndarray) -> np.ndarray:
    count = int(labels.max()) + 1
    sums = np.zeros((count, 3))
    np.add.at(sums, labels, positions)
    return sums / np.bincount(labels, minlength=count)[:, None]
