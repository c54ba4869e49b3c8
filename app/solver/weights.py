"""Skinning-weight helpers over the hull's edge graph (issue 13, "no folds"): heat diffusion
of weight fields and rigid parts.

* :func:`heat_diffuse` — one implicit heat-equation step (M + t L) w = M w0 on the hull,
  the smoothing behind Blender's automatic weights. A blend whose weight changes sharply
  between neighbouring vertices (a seam of small triangles where a boolean cut the lips, a
  jaw's weight leaking round a mouth corner) deforms a small patch non-affinely, and the
  patch's triangles pass through their neighbours across a sharp rim; diffused, the
  weights vary over the diffusion length, not over one edge, so every small patch moves
  almost affinely (an affine map with positive determinant crosses nothing).
* :func:`rigid_parts` — the hull's separate shells (eyes, buttons, teeth) beside the main
  body: each moves wholly with one element, so no blend bends it across a part border.

* :func:`within` — the vertices within a geodesic distance of a set (the slit of a mouth
  between two jaws).

Arrays in, arrays out; scipy's sparse solver, no Qt.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse
from scipy.sparse.csgraph import connected_components, dijkstra
from scipy.sparse.linalg import splu


def edge_list(faces: np.ndarray) -> np.ndarray:
    """(m, 2) unique undirected edges (i < j) of a triangle mesh."""
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    e = np.vstack([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0)


def graph_laplacian(vertices: np.ndarray, faces: np.ndarray
                    ) -> tuple[sparse.csc_matrix, np.ndarray]:
    """The hull's edge-graph Laplacian L (n × n, positive semi-definite, edge weights
    1 / length²) and each vertex's mass M, its count of edges. With L in 1/length², t in
    (M + t L) is a squared length: the implicit step of du/dt = -M⁻¹ L u spreads a value
    over about sqrt(t) whatever the mesh's resolution."""
    v = np.asarray(vertices, dtype=np.float64)
    n = len(v)
    e = edge_list(faces)
    w = 1.0 / np.maximum(np.sum((v[e[:, 0]] - v[e[:, 1]]) ** 2, axis=1), 1e-18)
    rows = np.concatenate([e[:, 0], e[:, 1], e[:, 0], e[:, 1]])
    cols = np.concatenate([e[:, 1], e[:, 0], e[:, 0], e[:, 1]])
    vals = np.concatenate([-w, -w, w, w])
    lap = sparse.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsc()
    degree = np.bincount(e.ravel(), minlength=n).astype(np.float64)
    return lap, np.maximum(degree, 1.0)  # a vertex no edge reaches keeps its value


def heat_diffuse(values: np.ndarray, vertices: np.ndarray, faces: np.ndarray,
                 length: float, fixed: np.ndarray | None = None) -> np.ndarray:
    """``values`` (n,) or (n, k) after one implicit heat step whose diffusion length is
    about ``length`` (t = length²): (M + t L) w = M w0, with the rows where ``fixed`` (n,)
    bool is set held at their values (Dirichlet), so a blend spreads no farther than it
    reached before. Columns stay within their old bounds (the system is an M-matrix), so
    rows that summed to one still do, and none turns negative."""
    w0 = np.asarray(values, dtype=np.float64)
    if length <= 0 or len(w0) == 0:
        return w0.copy()
    cols = w0 if w0.ndim == 2 else w0[:, None]
    lap, mass = graph_laplacian(vertices, faces)
    system = (sparse.diags(mass) + (length * length) * lap).tocsc()
    held = np.zeros(len(cols), dtype=bool) if fixed is None else np.asarray(fixed, bool)
    free = np.flatnonzero(~held)
    out = cols.copy()
    if len(free):
        rhs = mass[free, None] * cols[free]
        if held.any():
            rhs -= system[free][:, np.flatnonzero(held)] @ cols[held]
        out[free] = splu(system[free][:, free].tocsc()).solve(rhs)
    return out if w0.ndim == 2 else out[:, 0]


def heat_diffuse_reference(values: np.ndarray, vertices: np.ndarray, faces: np.ndarray,
                           length: float, fixed: np.ndarray | None = None,
                           iterations: int = 4000) -> np.ndarray:
    """Twin of :func:`heat_diffuse` for tests: the same linear system solved by plain Jacobi
    sweeps over the edge list (numpy only, no factorisation)."""
    w0 = np.asarray(values, dtype=np.float64)
    w0 = w0 if w0.ndim == 2 else w0[:, None]
    v = np.asarray(vertices, dtype=np.float64)
    e = edge_list(faces)
    n = len(v)
    held = np.zeros(n, dtype=bool) if fixed is None else np.asarray(fixed, bool)
    k = 1.0 / np.maximum(np.sum((v[e[:, 0]] - v[e[:, 1]]) ** 2, axis=1), 1e-18)
    degree = np.maximum(np.bincount(e.ravel(), minlength=n).astype(np.float64), 1.0)
    t = length * length
    diag = degree + t * np.bincount(e.ravel(), weights=np.repeat(k, 2), minlength=n)
    w = w0.copy()
    for _ in range(iterations):
        pull = np.zeros_like(w)
        np.add.at(pull, e[:, 0], k[:, None] * w[e[:, 1]])
        np.add.at(pull, e[:, 1], k[:, None] * w[e[:, 0]])
        w = np.where(held[:, None], w0, (degree[:, None] * w0 + t * pull) / diag[:, None])
    return w if np.asarray(values).ndim == 2 else w[:, 0]


def shell_labels(faces: np.ndarray) -> np.ndarray:
    """(F,) the shell of every face: faces are in one shell when a chain of faces sharing
    **edges** joins them. A shared vertex alone does not join two shells: Suzanne's eyes
    each touch her head at one vertex (merged by position on import) and are still their
    own pieces."""
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    count = len(f)
    if count == 0:
        return np.zeros(0, dtype=np.int64)
    e = np.sort(np.stack([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]], axis=1), axis=2)
    _, edge = np.unique(e.reshape(-1, 2), axis=0, return_inverse=True)
    nodes = count + int(edge.max()) + 1  # faces, then edges: a face joins its three edges
    graph = sparse.coo_matrix((np.ones(3 * count), (np.repeat(np.arange(count), 3),
                                                     count + edge.ravel())),
                              shape=(nodes, nodes))
    _, label = connected_components(graph, directed=False)
    return label[:count].astype(np.int64)


def rigid_parts(faces: np.ndarray, vertex_count: int) -> list[np.ndarray]:
    """The vertex sets of the hull's separate shells (:func:`shell_labels`) other than the
    largest one by faces (the body): an eye or a button modelled as its own closed surface,
    largest first. A vertex a shell shares with the body (where an eye touches the head)
    belongs to the shell; vertices no face uses are left out."""
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    label = shell_labels(f)
    if len(label) == 0:
        return []
    sizes = np.bincount(label)
    body = int(np.argmax(sizes))
    order = [int(c) for c in np.argsort(-sizes, kind="stable") if c != body and sizes[c] > 0]
    return [np.unique(f[label == c]) for c in order]


def bind_parts_wholly(raw: np.ndarray, parts: list[np.ndarray]) -> np.ndarray:
    """``raw`` (n, E + 1) weights with every part's vertices bound wholly to the one column
    that holds most of the part's weight (a rigid eye follows one bone, never a blend)."""
    out = np.array(raw, dtype=np.float64, copy=True)
    for members in parts:
        if len(members) == 0:
            continue
        col = int(np.argmax(out[members].sum(axis=0)))
        out[members] = 0.0
        out[members, col] = 1.0
    return out


def within(graph: sparse.spmatrix, seeds: np.ndarray, width: float) -> np.ndarray:
    """(n,) bool: the vertices within geodesic ``width`` (``graph``: edge lengths) of a
    vertex where ``seeds`` (n,) bool is set."""
    if not seeds.any():
        return np.zeros(graph.shape[0], dtype=bool)
    d = dijkstra(graph, directed=False, indices=np.flatnonzero(seeds), min_only=True,
                 limit=width)
    return np.isfinite(d)
