"""Binding the rig to the inner layer (THESIS §3, §6.2): "Show Cut" preview data, "Cut", the
warning for influence regions that reach beyond their bone, smooth weights across element
borders (no staircase lips, fig. 6.7) and the hand-in-puppet weighting of eq. 6.1.

Arrays in, arrays out; the functions that take a :class:`Rig` only read it, except
:func:`cut`, which is the "Cut" command and writes bindings and CUTMARKs.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse.csgraph import dijkstra

from app.model.edits import Edit, SetAttribute
from app.model.events import Topic
from app.model.geometry import quat_to_matrix
from app.model.rig import Bone, Box, Rig
from app.solver.cut import bone_influence_r
from app.solver.weights import bind_parts_wholly, heat_diffuse, rigid_parts, within

UNBOUND = -1  # element id of the points no element holds: they keep their rest pose
BEYOND_TOLERANCE = 0.25  # a region may reach this fraction of half the bone past each end
DEFAULT_FALLOFF_FRACTION = 0.15  # blend width as a fraction of the hull's bounding diagonal
# heat-diffusion length of the weights, a fraction of the falloff: at 0.3 the frog's jaw
# weights still changed over a few triangles at the hinge and the mouth corners, and those
# patches crossed their neighbours under talk (issue 13: 16 exact crossing pairs with the
# Stiff foam skin; 3 at 1.0)
DEFAULT_DIFFUSION_FRACTION = 1.0
# every influence a vertex gets is kept (a puppet's jaws have six bones, plus the rest pose):
# keeping the largest 4 cut a weight off where it became the fifth, and a diffused blend
# that reaches farther made that cut a crease (the frog's lower lip bent by 21° between two
# neighbouring faces under a 30° curl; 7.6° with all of them)
MAX_INFLUENCES = 8


# ------------------------------------------------------------------------------ cut preview


@dataclass(frozen=True)
class CutPreview:
    """What "Show Cut" draws for one element: the points that "Cut" would bind, and the
    inside-outside value r of every point (eq. 3.1; r < 1 inside) for colouring."""

    element_id: int
    inside: np.ndarray  # (k,) int64 point indices
    r: np.ndarray  # (N,) float64


def box_r(points: np.ndarray, box: Box) -> np.ndarray:
    """A box's inside-outside value: the largest |local / half extent|, squared so it
    compares with eq. 3.1's r (both are 1 on the boundary and < 1 inside)."""
    local = (np.asarray(points, dtype=np.float64) - box.center) @ quat_to_matrix(box.orientation)
    return np.max(np.abs(local) / np.asarray(box.half_extents, dtype=np.float64), axis=1) ** 2


def element_r(points: np.ndarray, element: Bone | Box) -> np.ndarray:
    if isinstance(element, Bone):
        return bone_influence_r(points, element)
    return box_r(points, element)


def show_cut(points: np.ndarray, element: Bone | Box) -> CutPreview:
    """Preview data for "Show Cut" (THESIS §3, §8): nothing is bound yet."""
    r = element_r(points, element)
    return CutPreview(element.id, np.flatnonzero(r < 1.0).astype(np.int64), r)


def cut(rig: Rig, points: np.ndarray, element_ids: Iterable[int] | None = None) -> None:
    """"Cut": bind the points inside each element's region and set its CUTMARK.

    All elements (bones and boxes) compete for a point: it goes to the one whose region it
    lies deepest in (smallest r), so no point is driven rigidly by two elements; the smooth
    blending across borders comes later, from :func:`smooth_vertex_weights`. With
    ``element_ids`` only those elements are (re)bound, still competing with all others."""
    elements = sorted([*rig.bones.values(), *rig.boxes.values()], key=lambda e: e.id)
    if not elements:
        return
    r = np.stack([element_r(points, e) for e in elements])
    deepest = np.argmin(r, axis=0)
    chosen = None if element_ids is None else set(element_ids)
    for row, element in enumerate(elements):
        if chosen is not None and element.id not in chosen:
            continue
        element.bound_points = np.flatnonzero((deepest == row) & (r[row] < 1.0)).astype(np.int64)
        element.cutmark = True


# ------------------------------------------------------------------------------ warning


@dataclass(frozen=True)
class BeyondBoneWarning:
    """A bone's influence region reaches past its end nodes (THESIS §3: such points swing
    wrongly when the bone rotates). ``overshoot`` is how far the region's extent along the
    bone exceeds half the bone's length, as a fraction of half the length; ``points`` are the
    inner points inside the region that lie beyond an end node (to colour as a warning)."""

    bone_id: int
    overshoot: float
    points: np.ndarray

    @property
    def message(self) -> str:
        return (f"The influence region of bone {self.bone_id} reaches "
                f"{100 * self.overshoot:.0f} % past the bone's ends; "
                f"{len(self.points)} point(s) there will swing wrongly when it rotates.")


def binding_edits(rig: Rig, trial: Rig) -> list[Edit]:
    """The edits that turn ``rig``'s bindings into those of ``trial`` (a cut copy of it):
    one per element whose bound points or cut mark changed, so undo restores the old ones."""
    edits: list[Edit] = []
    for table in ("bones", "boxes"):
        for eid, element in getattr(rig, table).items():
            new = getattr(trial, table)[eid]
            if not np.array_equal(new.bound_points, element.bound_points):
                edits.append(SetAttribute(element, "bound_points", new.bound_points,
                                          topic=Topic.BINDING))
            if new.cutmark != element.cutmark:
                edits.append(SetAttribute(element, "cutmark", new.cutmark, topic=Topic.BINDING))
    return edits


def region_beyond_bone(bone: Bone, points: np.ndarray,
                       tolerance: float = BEYOND_TOLERANCE) -> BeyondBoneWarning | None:
    """The warning for ``bone``, or None when its region stays within its extent (plus
    ``tolerance`` of half its length, since regions must overlap a little to bind joints)."""
    half = 0.5 * bone.length
    if half <= 1e-12:
        return None
    frame = bone.frame()
    axis = (bone.end - bone.tail) / (2.0 * half)
    # the region's reach along the bone: its extent in the direction of the bone axis
    local_axis = frame.T @ axis
    reach = float(np.linalg.norm(np.asarray(bone.influence.radii) * local_axis))
    overshoot = reach / half - 1.0
    if overshoot <= tolerance:
        return None
    pts = np.asarray(points, dtype=np.float64)
    inside = bone_influence_r(pts, bone) < 1.0
    along = (pts - bone.midpoint) @ axis
    beyond = np.flatnonzero(inside & (np.abs(along) > half * (1.0 + tolerance)))
    return BeyondBoneWarning(bone.id, overshoot, beyond.astype(np.int64))


# ------------------------------------------------------------------------------ smooth weights


@dataclass(eq=False)
class VertexWeights:
    """Per hull vertex up to M (element, weight) pairs, normalised. ``columns[v, k]`` indexes
    ``element_ids``; the extra column ``len(element_ids)`` means "unbound" (rest pose)."""

    element_ids: np.ndarray  # (E,) int64
    columns: np.ndarray  # (n, M) int64
    weights: np.ndarray  # (n, M) float64, rows sum to 1

    def dense(self) -> np.ndarray:
        """(n, E + 1) weight matrix, the last column the unbound rest pose."""
        n, m = self.columns.shape
        out = np.zeros((n, len(self.element_ids) + 1))
        np.add.at(out, (np.repeat(np.arange(n), m), self.columns.ravel()), self.weights.ravel())
        return out

    def dominant(self) -> np.ndarray:
        """(n,) element id with the largest weight (UNBOUND for the rest column)."""
        ids = np.append(self.element_ids, UNBOUND)
        return ids[np.argmax(self.dense(), axis=1)]


def bound_sets(rig: Rig) -> dict[int, np.ndarray]:
    """Element id → inner points bound to it by "Cut"."""
    return {e.id: np.asarray(e.bound_points, dtype=np.int64)
            for e in sorted([*rig.bones.values(), *rig.boxes.values()], key=lambda e: e.id)}


def _edge_graph(vertices: np.ndarray, faces: np.ndarray) -> sparse.csr_matrix:
    f = np.asarray(faces, dtype=np.int64)
    e = np.vstack([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    e = np.unique(e, axis=0)
    length = np.linalg.norm(vertices[e[:, 0]] - vertices[e[:, 1]], axis=1)
    length = np.maximum(length, 1e-12)  # a zero weight would read as "no edge"
    n = len(vertices)
    return sparse.coo_matrix((length, (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()


def _falloff(t: np.ndarray) -> np.ndarray:
    """Smooth compact kernel: 1 at t = 0, 0 with zero slope at t = 1."""
    t = np.clip(t, 0.0, 1.0)
    return (1.0 - t * t) ** 2


# unbound vertices this share of the falloff from both jaws of a mouth are its slit
SLIT_FRACTION = 0.3


def _open_the_slits(owner: np.ndarray, graph: sparse.csr_matrix, element_ids: np.ndarray,
                    apart: list, width: float) -> None:
    """Unbound vertices near both groups of an ``apart`` pair (the slit between two jaws
    that no region reached: the gap an artist leaves between a head's boxes and a chin's)
    become nobody's (owner -1), so the jaws' blend moves them, each side with its own jaw.
    Left at rest they held the lips back while the jaws opened and the stretched lips
    folded (the frog rigged with boxes in the window: 15 crossing pairs under talk, 8 with
    this; with Stiff foam 4 and 1)."""
    unbound = owner == len(element_ids)
    if width <= 0 or not unbound.any():
        return
    ids = element_ids.tolist()
    for group_a, group_b in apart:
        near = [within(graph, np.isin(owner, [ids.index(e) for e in group if e in ids]),
                       width) for group in (group_a, group_b)]
        owner[unbound & near[0] & near[1]] = -1


def smooth_vertex_weights(
    bound: dict[int, np.ndarray], vertices: np.ndarray, faces: np.ndarray,
    vertex_to_inner: np.ndarray, falloff: float | None = None,
    rigid: Iterable[int] = (), max_influences: int = MAX_INFLUENCES,
    apart: Iterable[tuple[Iterable[int], Iterable[int]]] = (),
    apart_keep: np.ndarray | None = None, diffusion: float | None = None,
    whole_parts: bool = True,
) -> VertexWeights:
    """Weights that blend smoothly across element borders (no staircase, fig. 6.7).

    A hull vertex belongs to the element its inner point is bound to (or to the unbound rest
    pose). For every element the **geodesic** distance d_e along the hull's edges to its
    nearest member vertex is measured (so the upper lip never leaks across the mouth slit into
    the lower one); the raw weight is a smooth kernel (1 - (d_e / falloff)^2)^2, then the
    largest ``max_influences`` are kept and normalised. Vertices of a ``rigid`` element keep
    weight 1 on it, and it reaches no other vertex: a rigid section where the artist asks.

    ``apart`` lists pairs of element groups that do not blend into each other's vertices (a
    mouth's two jaws): a vertex owned by one group keeps only ``apart_keep[v]`` (0..1,
    default 0) of the weight the other would give it. Where the lips of a closed mouth touch
    (no slit between them) the geodesic kernel would otherwise hand each lip half the other's
    motion, and the mouth could hardly open; at the hinge, where the jaws are joined, they
    should still blend (keep 1 there). A vertex neither jaw owns (the rim round a mouth
    corner) sides with the jaw that gives it more weight and keeps as little of the other,
    and so does an unbound vertex in the slit between the jaws (:func:`_open_the_slits`).

    Against folds (issue 13): the kernel weights are then heat-diffused over ``diffusion``
    (default ``DEFAULT_DIFFUSION_FRACTION`` of the falloff; 0 for none, see
    :func:`app.solver.weights.heat_diffuse`), so no weight changes sharply between
    neighbouring vertices; and with ``whole_parts`` every separate shell of the hull beside
    the body (an eye modelled on its own) follows one element wholly."""
    verts = np.asarray(vertices, dtype=np.float64)
    n = len(verts)
    if falloff is None:
        falloff = DEFAULT_FALLOFF_FRACTION * float(np.linalg.norm(np.ptp(verts, axis=0)))
    element_ids = np.array(sorted(bound), dtype=np.int64)
    owner = np.full(len(np.asarray(vertex_to_inner)), len(element_ids), dtype=np.int64)
    for col, eid in enumerate(element_ids):
        owner[np.isin(vertex_to_inner, bound[eid])] = col
    rigid_cols = {int(np.flatnonzero(element_ids == r)[0]) for r in rigid
                  if r in set(element_ids.tolist())}
    graph = _edge_graph(verts, faces)
    apart = list(apart)
    _open_the_slits(owner, graph, element_ids, apart, SLIT_FRACTION * falloff)
    raw = np.zeros((n, len(element_ids) + 1))
    for col in range(len(element_ids) + 1):
        seeds = np.flatnonzero(owner == col)
        if seeds.size == 0:
            continue
        if col in rigid_cols:
            raw[seeds, col] = 1.0
            continue
        d = dijkstra(graph, directed=False, indices=seeds, min_only=True, limit=falloff)
        raw[:, col] = _falloff(d / falloff)
    lost = raw.sum(axis=1) <= 0.0  # nothing reaches it: it stays at rest after all
    raw[lost, len(element_ids)] = 1.0
    if diffusion is None:
        diffusion = DEFAULT_DIFFUSION_FRACTION * falloff
    if diffusion > 0:
        # only the blend bands move: a vertex one element holds alone keeps its weight, so
        # no blend reaches farther than the kernel did (the frog's legs stay still)
        raw /= raw.sum(axis=1, keepdims=True)
        raw = heat_diffuse(raw, verts, faces, diffusion, fixed=raw.max(axis=1) >= 1.0 - 1e-12)
    for col in rigid_cols:  # a rigid element's vertices take no other influence
        members = owner == col
        raw[~members, col] = 0.0  # ... and it reaches no other vertex, diffused or not
        raw[members] = 0.0
        raw[members, col] = 1.0
    column_of = {int(eid): col for col, eid in enumerate(element_ids)}
    for group_a, group_b in apart:
        cols_a = [column_of[e] for e in group_a if e in column_of]
        cols_b = [column_of[e] for e in group_b if e in column_of]
        if not cols_a or not cols_b:
            continue
        keep = np.zeros(n) if apart_keep is None else np.asarray(apart_keep, dtype=np.float64)
        # the side of a vertex: the jaw that owns it, else the jaw that gives it more weight
        a_side = raw[:, cols_a].sum(axis=1) >= raw[:, cols_b].sum(axis=1)
        a_side = np.where(np.isin(owner, cols_a), True,
                          np.where(np.isin(owner, cols_b), False, a_side))
        for rows, other in ((np.flatnonzero(a_side), cols_b), (np.flatnonzero(~a_side), cols_a)):
            raw[np.ix_(rows, other)] *= keep[rows, None]
    if whole_parts:
        raw = bind_parts_wholly(raw, rigid_parts(faces, n))
    m = min(max_influences, raw.shape[1])
    columns = np.argsort(-raw, axis=1, kind="stable")[:, :m]
    weights = np.take_along_axis(raw, columns, axis=1)
    weights /= weights.sum(axis=1, keepdims=True)  # each vertex has weight 1 on its owner
    return VertexWeights(element_ids, columns.astype(np.int64), weights)


def hard_vertex_weights(bound: dict[int, np.ndarray], vertex_to_inner: np.ndarray
                        ) -> VertexWeights:
    """The thesis's original binding: each vertex rigidly follows its inner point's element
    (the staircase of fig. 6.7); kept for comparison and for rigid puppets."""
    element_ids = np.array(sorted(bound), dtype=np.int64)
    owner = np.full(len(np.asarray(vertex_to_inner)), len(element_ids), dtype=np.int64)
    for col, eid in enumerate(element_ids):
        owner[np.isin(vertex_to_inner, bound[eid])] = col
    return VertexWeights(element_ids, owner[:, None], np.ones((len(owner), 1)))


# ------------------------------------------------------------------------------ eq. 6.1


def finger_weights(points: np.ndarray, fingertip: np.ndarray, sigma: float) -> np.ndarray:
    """eq. 6.1 with the digest's fix: q_i = q_0 · exp(-d_i / σ); this returns exp(-d_i / σ),
    the share of the finger's rotation q_0 that point i (distance d_i to the fingertip) gets.
    σ is a length, so the falloff scales with the puppet."""
    if sigma <= 0:
        raise ValueError(f"the falloff sigma must be positive, not {sigma}")
    d = np.linalg.norm(np.asarray(points, dtype=np.float64) - fingertip, axis=1)
    return np.exp(-d / sigma)


def connection_vertex_mask(weights: VertexWeights, rig: Rig, connection_id: int,
                           threshold: float = 0.5) -> np.ndarray:
    """(n,) bool: hull vertices held mostly (≥ threshold) by the elements of a connection."""
    members = set(rig.connection_elements(connection_id))
    cols = [i for i, e in enumerate(weights.element_ids) if int(e) in members]
    return weights.dense()[:, cols].sum(axis=1) >= threshold


def rotate_about(points: np.ndarray, pivot: np.ndarray, axis: np.ndarray,
                 angles: np.ndarray) -> np.ndarray:
    """Rotate each point i about the line (pivot, axis) by angles[i] (Rodrigues)."""
    k = np.asarray(axis, dtype=np.float64)
    k = k / np.linalg.norm(k)
    v = np.asarray(points, dtype=np.float64) - pivot
    c, s = np.cos(angles)[:, None], np.sin(angles)[:, None]
    return pivot + v * c + np.cross(k, v) * s + k * (v @ k)[:, None] * (1.0 - c)


def finger_rotation(points: np.ndarray, members: np.ndarray, fingertip: np.ndarray,
                    pivot: np.ndarray, axis: np.ndarray, angle: float,
                    sigma: float) -> np.ndarray:
    """Hand in the puppet (THESIS §6.2.2, eq. 6.1): a finger's rotation by ``angle`` about the
    hand's rotation point reaches *all* ``members`` (bool mask, the points of its connection),
    each by angle · exp(-d / σ), d = distance to the fingertip; other points stay."""
    pts = np.asarray(points, dtype=np.float64)
    out = pts.copy()
    idx = np.flatnonzero(members)
    share = finger_weights(pts[idx], fingertip, sigma)
    out[idx] = rotate_about(pts[idx], pivot, axis, angle * share)
    return out
