"""The frame pipeline (ARCHITECTURE "One frame, one direction"):

    rig pose (element ids + 4x4 rigid transforms relative to rest)
      ─► inner-layer points (smooth blend of the element transforms, eq. 6.1 hand rotations,
         optional FFD lattices at joints)
      ─► skin sub-steps (XPBD / Euler / Verlet at a fixed rate, lip collision)
      ─► hull vertices

:func:`build_pipeline` does the bind-time work once (weights, springs, collision sets);
:func:`run_frame` is the per-frame function. Arrays in, arrays out; no Qt; deterministic: the
same sequence of poses gives the same vertices, bit for bit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from app.model.puppet import Puppet
from app.model.skin_parameters import SkinParameters
from app.solver import skin_kernels as K
from app.solver import skin_reference as R
from app.solver.binding import (
    VertexWeights,
    bound_sets,
    connection_vertex_mask,
    finger_weights,
    rotate_about,
    smooth_vertex_weights,
)
from app.solver.collision import build_lip_collision, lip_pairs_from_rig
from app.solver.ffd import JointLattice, bent_controls, ffd, joint_lattices
from app.solver.skin import (
    BACKENDS,
    CollisionSet,
    PuppetSkin,
    SpringLayer,
    build_puppet_skin,
    step_frame,
)

if TYPE_CHECKING:
    from app.solver.proxy import HullProxy


@dataclass(eq=False)
class HandRotation:
    """One finger's rotation in hand-in-puppet mode (THESIS §6.2.2, eq. 6.1): every vertex v
    turns by ``angle * shares[v]`` about the line (pivot, axis)."""

    shares: np.ndarray  # (n,) in [0, 1]; exp(-d / sigma) on the connection, 0 elsewhere
    pivot: np.ndarray
    axis: np.ndarray
    angle: float


@dataclass(eq=False)
class FFDJoint:
    """An FFD lattice over the joint between two elements (fig. 9.3)."""

    lattice: JointLattice
    parent: int
    child: int
    pivot: np.ndarray


@dataclass(eq=False)
class SkinPipeline:
    params: SkinParameters
    weights: VertexWeights
    rest_vertices: np.ndarray  # (n, 3)
    faces: np.ndarray
    inner_rest: np.ndarray  # (3, n) inner mass points at rest (= hull rest vertices)
    skin: PuppetSkin
    collision: CollisionSet
    lip_sides: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    ffd_joints: list[FFDJoint] = field(default_factory=list)
    backend: str = "numba"
    # big hulls: the skin is simulated on a proxy that carries this hull (app.solver.proxy);
    # then ``skin`` and ``collision`` are the proxy's
    proxy: HullProxy | None = None

    # frames whose skin came out non-finite or blown up and were put back to the last good
    # state (the status bar says so); ``recovered`` is whether the latest frame was one
    recoveries: int = 0
    recovered: bool = False

    def __post_init__(self) -> None:
        e = len(self.weights.element_ids)
        system = self.skin.system
        self._good = tuple(np.array(a, copy=True) for a in _state(system))
        self._rest_centre = self.rest_vertices.mean(axis=0)[:, None] if len(
            self.rest_vertices) else np.zeros((3, 1))
        size = float(np.linalg.norm(np.ptp(self.rest_vertices, axis=0))) if len(
            self.rest_vertices) else 1.0
        self._blown_up = SKIN_BLOWN_UP * max(size, 1e-9)
        self._mats = np.zeros((e + 1, 3, 4))
        self._mats[:, :, :3] = np.eye(3)
        self._column = {int(eid): i for i, eid in enumerate(self.weights.element_ids)}
        self._anchors = np.zeros_like(self.inner_rest)
        self._rest_columns = np.ascontiguousarray(self.inner_rest)

    @property
    def vertex_count(self) -> int:
        return len(self.rest_vertices)

    def hull_vertices(self) -> np.ndarray:
        if self.proxy is not None:
            return self.proxy.last.copy()
        return self.skin.hull_vertices()


SKIN_BLOWN_UP = 10.0  # a particle this many model sizes from the rest centre: diverged


def _state(system) -> tuple[np.ndarray, ...]:
    """The arrays a sub-step changes: what a recovery puts back."""
    return (system.pos, system.prev, system.vel, system.anchor_target, system.explicit_h)


def remember_good_state(pipe: SkinPipeline) -> None:
    """The skin's present state is the one a blow-up goes back to (after a reset), and the
    recovery count starts again."""
    for keep, now in zip(pipe._good, _state(pipe.skin.system), strict=True):
        np.copyto(keep, now)
    pipe.recoveries = 0
    pipe.recovered = False
    if pipe.proxy is not None:  # the proxy's own pipeline keeps the state it goes back to
        remember_good_state(pipe.proxy.pipe)


def _keep_or_restore(pipe: SkinPipeline) -> None:
    """After a frame: a sane state becomes the last good one; a non-finite or blown-up one
    (NaN fails the comparison too) is replaced by it, so no frame ever shows NaN."""
    system = pipe.skin.system
    state = _state(system)
    if K.max_offset(system.pos, pipe._rest_centre[:, 0]) <= pipe._blown_up:
        for keep, now in zip(pipe._good, state, strict=True):
            np.copyto(keep, now)
        pipe.recovered = False
        return
    for keep, now in zip(pipe._good, state, strict=True):
        np.copyto(now, keep)
    pipe.recoveries += 1
    pipe.recovered = True


def spring_layers(params: SkinParameters) -> list[SpringLayer]:
    """The solver's shells for the artist's extra layers (same order: the first hangs on
    the hull)."""
    return [SpringLayer(depth=layer.depth, softness=layer.softness, mass=layer.mass,
                        damping=layer.damping) for layer in params.extra_layers]


def build_pipeline(puppet: Puppet, params: SkinParameters | None = None,
                   weights: VertexWeights | None = None, falloff: float | None = None,
                   rigid: Sequence[int] = (), lip_pairs: Sequence[tuple[int, int]] | None = None,
                   collision: bool = True, ffd_joints: Sequence[FFDJoint] = (),
                   backend: str = "numba",
                   layers: Sequence[SpringLayer] | None = None,
                   proxy: bool | None = None) -> SkinPipeline:
    """Bind a puppet's hull to its rig through the inner layer and set up its skin.

    ``weights`` default to :func:`smooth_vertex_weights` over the bindings made by "Cut";
    ``lip_pairs`` default to every pair of hand-driven connections (a finger drives them or
    they are marked EXTERNCONTROL); ``layers`` are extra
    fat / muscle shells on the same base (:class:`app.solver.skin.SpringLayer`), by default
    the ones the skin parameters describe (``params.extra_layers``, the document's when
    ``params`` is None); pass ``()`` for none. ``proxy``: simulate on a bounded-size proxy
    that carries the hull (:mod:`app.solver.proxy`); None: when the hull has more than
    ``PROXY_THRESHOLD`` vertices."""
    if puppet.hull is None or puppet.inner_layer is None:
        raise ValueError("the puppet needs a hull and an inner layer before it can be skinned")
    if backend not in BACKENDS:
        raise ValueError(f"unknown skin backend {backend!r}; choose one of {BACKENDS}")
    params = params if params is not None else puppet.skin
    problems = params.problems()
    if problems:
        raise ValueError("skin parameters: " + "; ".join(problems))
    hull, layer = puppet.hull, puppet.inner_layer
    verts = np.asarray(hull.vertices, dtype=np.float64)
    faces = np.asarray(hull.faces, dtype=np.int64)
    inner_rest = verts  # inner mass points at rest: see app.solver.skin
    pairs = (lip_pairs_from_rig(puppet.rig, puppet.fingers) if lip_pairs is None
             else list(lip_pairs))
    if weights is None:
        # the jaws of a mouth do not blend into each other near the lips (a closed mouth has
        # no slit between them), only near the hinge
        apart = [(puppet.rig.connection_elements(a), puppet.rig.connection_elements(b))
                 for a, b in pairs]
        keep = lip_blend_keep(puppet, verts, {c for pair in pairs for c in pair})
        if falloff is None and len(verts):
            falloff = params.blend_width * float(np.linalg.norm(np.ptp(verts, axis=0)))
        weights = smooth_vertex_weights(bound_sets(puppet.rig), verts, faces,
                                        layer.vertex_to_inner, falloff=falloff, rigid=rigid,
                                        apart=apart if keep is not None else (),
                                        apart_keep=keep)
    if layers is None:
        layers = spring_layers(params)
    if params.use_ffd and not ffd_joints:
        ffd_joints = [FFDJoint(lattice, parent, child, pivot)
                      for lattice, parent, child, pivot in joint_lattices(puppet.rig, verts)]
    from app.solver import proxy as P  # (it builds on this module)

    if proxy or (proxy is None and len(verts) > P.PROXY_THRESHOLD):
        return P.build_proxied_pipeline(
            params, weights, verts, faces, layer.outer_offsets,
            [(connection_vertex_mask(weights, puppet.rig, a),
              connection_vertex_mask(weights, puppet.rig, b)) for a, b in pairs],
            layers, ffd_joints, backend, collision)
    skin = build_puppet_skin(verts, faces, layer.outer_offsets, params, layers)
    sides = [(connection_vertex_mask(weights, puppet.rig, a),
              connection_vertex_mask(weights, puppet.rig, b)) for a, b in pairs]
    coll = (build_lip_collision(skin, verts, faces, sides).for_moving(skin.system.inv_mass)
            if collision and sides else CollisionSet())
    return SkinPipeline(params=params, weights=weights, rest_vertices=verts, faces=faces,
                        inner_rest=np.ascontiguousarray(inner_rest.T), skin=skin,
                        collision=coll, lip_sides=sides, ffd_joints=list(ffd_joints),
                        backend=backend)


LIPS_APART = (0.6, 0.9)  # lip blending fades out between these fractions of the way to the lips


def lip_blend_keep(puppet: Puppet, vertices: np.ndarray, connections: set[int]
                   ) -> np.ndarray | None:
    """Per hull vertex, how much of the other jaw's weight it keeps (1 blends as anywhere
    else, 0 not at all): measured along the line from the hand's rotation point (the hinge)
    to the mean fingertip of the fingers driving the jaws, full up to 60 % of the way to the
    lips, none from 90 % on, smooth between. None without a hand model on those jaws."""
    tips = [puppet.hand.fingertips[f.finger] for f in puppet.fingers
            if f.active and f.related_conn in connections]
    if not tips:
        return None
    pivot = np.asarray(puppet.hand.rotation_point, dtype=np.float64)
    reach = np.mean(np.asarray(tips, dtype=np.float64), axis=0) - pivot
    length = float(np.linalg.norm(reach))
    if length < 1e-12:
        return None
    v = np.asarray(vertices, dtype=np.float64)
    along = (v - pivot) @ (reach / length) / length
    lo, hi = LIPS_APART
    t = _smoothstep((along - lo) / (hi - lo))
    # ... and only between the fingers across the mouth: beyond its corners the jaws are
    # joined (cheeks) and blend as anywhere else
    tips_arr = np.asarray(tips, dtype=np.float64)
    lateral = np.asarray(puppet.hand.fingertips[1] - puppet.hand.fingertips[4], np.float64)
    if np.linalg.norm(lateral) > 1e-12:
        axis = lateral / np.linalg.norm(lateral)
        centre = float(tips_arr.mean(axis=0) @ axis)
        span = max(float(np.abs(tips_arr @ axis - centre).max()), 1e-9)
        side = np.abs(v @ axis - centre) / span
        t = t * (1.0 - _smoothstep((side - 0.9) / 0.4))
    return 1.0 - t


def _smoothstep(x: np.ndarray) -> np.ndarray:
    """0 below 0, 1 above 1, smooth between (no crease where a fade starts or ends)."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def finger_hand_rotation(pipe: SkinPipeline, connection_mask: np.ndarray,
                         fingertip: np.ndarray, pivot: np.ndarray, axis: np.ndarray,
                         angle: float, sigma: float) -> HandRotation:
    """eq. 6.1: the finger's rotation reaches every vertex of its connection, weighted by
    exp(-d / sigma) with d the rest distance of the vertex's inner point to the fingertip."""
    shares = np.zeros(pipe.vertex_count)
    idx = np.flatnonzero(connection_mask)
    shares[idx] = finger_weights(pipe.inner_rest.T[idx], np.asarray(fingertip), sigma)
    return HandRotation(shares, np.asarray(pivot, np.float64), np.asarray(axis, np.float64),
                        float(angle))


def pose_matrices(pipe: SkinPipeline, element_ids: np.ndarray,
                  transforms: np.ndarray) -> np.ndarray:
    """(E + 1, 3, 4) transforms in the weights' column order; elements not given stay at rest,
    ids the weights do not know are ignored (a bone bound to nothing moves no skin)."""
    mats = pipe._mats
    mats[:] = 0.0
    mats[:, :, :3] = np.eye(3)
    t = np.asarray(transforms, dtype=np.float64).reshape(-1, 4, 4)
    ids = np.asarray(element_ids, dtype=np.int64).reshape(-1)
    if len(ids) != len(t):
        raise ValueError(f"{len(ids)} element ids but {len(t)} transforms")
    for eid, m in zip(ids.tolist(), t, strict=True):
        col = pipe._column.get(eid)
        if col is not None:
            mats[col] = m[:3, :4]
    return mats


def inner_targets(pipe: SkinPipeline, element_ids: np.ndarray, transforms: np.ndarray,
                  hand_rotations: Sequence[HandRotation] = ()) -> np.ndarray:
    """(3, n) where each vertex's inner mass point goes this frame."""
    mats = pose_matrices(pipe, element_ids, transforms)
    w = pipe.weights
    if pipe.backend == "numba":
        K.lbs_kernel(pipe._rest_columns, w.columns, w.weights, mats, pipe._anchors)
        out = pipe._anchors
    else:
        out = R.lbs(pipe._rest_columns, w.columns, w.weights, mats)
    if hand_rotations or pipe.ffd_joints:
        pts = out.T.copy()
        for rot in hand_rotations:
            pts = rotate_about(pts, rot.pivot, rot.axis, rot.angle * rot.shares)
        full = _full_transforms(pipe, element_ids, transforms)
        for joint in pipe.ffd_joints:
            inside = joint.lattice.contains(pipe.inner_rest.T)
            if not inside.any():
                continue
            controls = bent_controls(joint.lattice, full(joint.parent), full(joint.child),
                                     joint.pivot)
            pts[inside] = ffd(joint.lattice, controls, pipe.inner_rest.T[inside])
        out = np.ascontiguousarray(pts.T)
    return out


def _full_transforms(pipe: SkinPipeline, element_ids, transforms):
    lookup = {int(e): np.asarray(m, np.float64) for e, m in
              zip(np.asarray(element_ids).reshape(-1).tolist(),
                  np.asarray(transforms).reshape(-1, 4, 4), strict=True)}
    return lambda eid: lookup.get(int(eid), np.eye(4))


def run_frame(pipe: SkinPipeline, element_ids: np.ndarray, transforms: np.ndarray,
              hand_rotations: Sequence[HandRotation] = ()) -> np.ndarray:
    """One frame: rig pose → inner-layer points → ``params.substeps`` skin sub-steps → hull
    vertices (n, 3), a fresh array the caller may keep (e.g. in a frame snapshot)."""
    if pipe.proxy is not None:  # a big hull: simulated on its proxy, carried by it
        return pipe.proxy.run(pipe, element_ids, transforms, hand_rotations)
    targets = pipe.skin.anchor_targets(inner_targets(pipe, element_ids, transforms,
                                                     hand_rotations))
    step_frame(pipe.skin.system, targets, pipe.params, pipe.collision, backend=pipe.backend)
    _keep_or_restore(pipe)
    return pipe.skin.hull_vertices()
