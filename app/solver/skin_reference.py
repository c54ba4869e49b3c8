"""Plain numpy twins of :mod:`app.solver.skin_kernels` (numba is a speed-up, not a dependency of
correctness). Same arguments, same results to rounding; the tests compare them to 1e-9.

The Gauss-Seidel sweeps of the kernels run over springs sorted by colour: no two springs of
one colour share a moving particle, so a colour can be projected all at once with numpy and
gives exactly what the sequential loop gives.
"""

from __future__ import annotations

import numpy as np


def lbs(rest: np.ndarray, idx: np.ndarray, w: np.ndarray, mats: np.ndarray) -> np.ndarray:
    """Linear blend skinning; rest (3, n), idx / w (n, M), mats (E, 3, 4) → (3, n)."""
    homogeneous = np.vstack([rest, np.ones((1, rest.shape[1]))])  # (4, n)
    out = np.zeros_like(rest)
    for k in range(idx.shape[1]):
        moved = np.einsum("nij,jn->in", mats[idx[:, k]], homogeneous)
        out += w[:, k] * moved
    return out


def _set_anchors(pos, vel, anchors, a0, a1, t, inv_span):
    pos[:, anchors] = a0 + (a1 - a0) * t
    vel[:, anchors] = (a1 - a0) * inv_span


def _colour_slices(color_offsets):
    return [slice(int(a), int(b)) for a, b in zip(color_offsets[:-1], color_offsets[1:],
                                                    strict=True)]


def project_limits(pos, inv_mass, si, sj, rest, lo, hi, color_offsets):
    for sl in _colour_slices(color_offsets):
        i, j = si[sl], sj[sl]
        wi, wj = inv_mass[i], inv_mass[j]
        wsum = wi + wj
        d = pos[:, i] - pos[:, j]
        length = np.sqrt((d * d).sum(axis=0))
        target = np.clip(length, lo * rest[sl], hi * rest[sl])
        act = (wsum > 0) & (rest[sl] > 0) & (length >= 1e-12) & (target != length)
        safe_len = np.where(act, length, 1.0)
        safe_w = np.where(act, wsum, 1.0)
        s = np.where(act, (length - target) / (safe_w * safe_len), 0.0)
        pos[:, i] -= wi * s * d
        pos[:, j] += wj * s * d


def closest_on_triangles(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray):
    """Vectorised Ericson closest point of p (3,) to triangles (3, T): (q (3, T), u, v, w)."""
    ab, ac = b - a, c - a
    ap, bp, cp = p[:, None] - a, p[:, None] - b, p[:, None] - c
    d1, d2 = (ab * ap).sum(0), (ac * ap).sum(0)
    d3, d4 = (ab * bp).sum(0), (ac * bp).sum(0)
    d5, d6 = (ab * cp).sum(0), (ac * cp).sum(0)
    vc, vb, va = d1 * d4 - d3 * d2, d5 * d2 - d1 * d6, d3 * d6 - d5 * d4
    with np.errstate(divide="ignore", invalid="ignore"):
        t_ab = d1 / (d1 - d3)
        t_ac = d2 / (d2 - d6)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        denom = va + vb + vc
        v_in, w_in = vb / denom, vc / denom
    conds = [
        (d1 <= 0) & (d2 <= 0),
        (d3 >= 0) & (d4 <= d3),
        (d6 >= 0) & (d5 <= d6),
        (vc <= 0) & (d1 >= 0) & (d3 <= 0),
        (vb <= 0) & (d2 >= 0) & (d6 <= 0),
        (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0),
    ]
    v = np.select(conds, [0.0, 1.0, 0.0, t_ab, 0.0, 1.0 - t_bc], v_in)
    w = np.select(conds, [0.0, 0.0, 1.0, 0.0, t_ac, t_bc], w_in)
    u = np.select(conds, [1.0, 0.0, 0.0, 1.0 - t_ab, 1.0 - t_ac, 0.0], 1.0 - v_in - w_in)
    q = u * a + v * b + w * c
    return q, u, v, w


def separate(pos, vel, inv_mass, queries, sign, margins, f0, f1, n0, n1, t,
             fix_velocity) -> None:
    """Twin of ``separate_kernel`` (queries are distinct particles, so all at once)."""
    if len(queries) == 0:
        return
    n = n0 + (n1 - n0) * t
    nl = np.sqrt((n * n).sum(axis=0))
    ok = (inv_mass[queries] != 0.0) & (nl >= 1e-300)
    n = n * (sign / np.where(ok, nl, 1.0))
    foot = f0 + (f1 - f0) * t
    d = ((pos[:, queries] - foot) * n).sum(axis=0)
    act = ok & (d < margins)
    push = np.where(act, margins - d, 0.0)
    pos[:, queries] += push * n
    if fix_velocity:
        vn = (vel[:, queries] * n).sum(axis=0)
        vel[:, queries] -= np.where(act & (vn < 0.0), vn, 0.0) * n


def surface_feet(nodes: np.ndarray, tris: np.ndarray, q_tri: np.ndarray,
                 q_bary: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Twin of ``surface_feet_kernel`` given the surface's nodes (3, G)."""
    a, b, c = (nodes[:, tris[:, k]] for k in range(3))
    face = np.cross((b - a).T, (c - a).T).T  # length = 2 area: area weighting
    g = nodes.shape[1]
    flat = tris.ravel()
    normal = np.stack([np.bincount(flat, weights=np.repeat(face[k], 3), minlength=g)
                       for k in range(3)])
    normal /= np.maximum(np.sqrt((normal * normal).sum(axis=0)), 1e-300)
    corners = tris[q_tri]  # (Q, 3)
    foot = (nodes[:, corners] * q_bary).sum(axis=2)
    n = (normal[:, corners] * q_bary).sum(axis=2)
    n /= np.maximum(np.sqrt((n * n).sum(axis=0)), 1e-300)
    return np.ascontiguousarray(foot), np.ascontiguousarray(n)


def _limit_factor(length, f, rest, wsum, lo, hi):
    """Twin of the kernels' ``_limit_factor``, for arrays."""
    new_len = length * f
    target = np.clip(new_len, lo * rest, hi * rest)
    act = (target != new_len) & (wsum != 0.0) & (new_len >= 1e-12)
    safe = np.where(act, wsum * new_len, 1.0)
    return np.where(act, (new_len - target) / safe * f, 0.0)


def xpbd_frame(pos, prev, vel, inv_mass, anchors, a0, a1, si, sj, rest, compliance,
               color_offsets, substeps, h, gravity, damp, use_limits, lo, hi,
               collision) -> None:
    """Twin of ``xpbd_frame_kernel``; ``collision`` = (queries, sign, margins, f0, f1, n0, n1)
    as :meth:`CollisionSet.frame_args` gives."""
    free = inv_mass > 0
    inv_span = 1.0 / (substeps * h)
    g = np.asarray(gravity, dtype=np.float64)[:, None]
    slices = _colour_slices(color_offsets)
    wi, wj = inv_mass[si], inv_mass[sj]
    denom = wi + wj + compliance * (1.0 / (h * h))
    live = denom != 0.0
    coef_a = np.where(live, wi / np.where(live, denom, 1.0), 0.0)
    coef_b = np.where(live, wj / np.where(live, denom, 1.0), 0.0)
    for s in range(substeps):
        _set_anchors(pos, vel, anchors, a0, a1, (s + 1.0) / substeps, inv_span)
        prev[:, free] = pos[:, free]
        vel[:, free] += g * h
        pos[:, free] += vel[:, free] * h
        for sl in slices:
            i, j = si[sl], sj[sl]
            d = pos[:, i] - pos[:, j]
            length = np.sqrt((d * d).sum(axis=0))
            # zero rest length: the step is coef * d, also for coincident ends
            zero = rest[sl] == 0.0
            act = zero | (length >= 1e-12)
            safe = np.where(act & ~zero, length, 1.0)
            s_ = np.where(zero, 1.0, np.where(act, (length - rest[sl]) / safe, 0.0))
            a, b = coef_a[sl] * s_, coef_b[sl] * s_
            if use_limits:
                wi, wj = inv_mass[i], inv_mass[j]
                s2 = _limit_factor(length, 1.0 - (a + b), rest[sl], wi + wj, lo, hi)
                s2 = np.where(act & ~zero, s2, 0.0)
                a, b = a + wi * s2, b + wj * s2
            pos[:, i] -= a * d
            pos[:, j] += b * d
        separate(pos, vel, inv_mass, *collision, (s + 1.0) / substeps, False)
        vel[:, free] = (pos[:, free] - prev[:, free]) * (1.0 / h) * damp[free]


def spring_forces(pos, vel, si, sj, rest, k_spring, c_damp, limit_springs, lo, hi, k_limit):
    d = pos[:, si] - pos[:, sj]
    length = np.sqrt((d * d).sum(axis=0))
    ok = length >= 1e-12
    u = np.where(ok, d / np.where(ok, length, 1.0), 0.0)
    vrel = ((vel[:, si] - vel[:, sj]) * u).sum(axis=0)
    f = -k_spring * (length - rest) - c_damp * vrel
    if limit_springs:
        over = (length > hi * rest) & (rest > 0)
        under = (length < lo * rest) & ~over & (rest > 0)
        f = np.where(over, f - k_limit * (length - hi * rest), f)
        f = np.where(under, f - k_limit * (length - lo * rest), f)
    f = np.where(ok, f, 0.0)
    force = np.zeros_like(pos)
    for c in range(3):
        np.add.at(force[c], si, f * u[c])
        np.add.at(force[c], sj, -(f * u[c]))
    return force


def explicit_frame(pos, prev, vel, inv_mass, anchors, a0, a1, si, sj, rest, color_offsets,
                   substeps, dt, gravity, k_spring, c_damp, verlet, limit_springs,
                   project, loops, lo, hi, k_limit, collision) -> None:
    """Twin of ``explicit_frame_kernel``."""
    free = inv_mass > 0
    inv_span = 1.0 / (substeps * dt)
    g = np.asarray(gravity, dtype=np.float64)[:, None]
    for _ in range(substeps):
        _set_anchors(pos, vel, anchors, a0, a1, (_ + 1.0) / substeps, inv_span)
        force = spring_forces(pos, vel, si, sj, rest, k_spring, c_damp, limit_springs, lo, hi,
                              k_limit)
        acc = force[:, free] * inv_mass[free] + g
        if verlet:
            x = pos[:, free].copy()
            pos[:, free] = 2.0 * x - prev[:, free] + acc * dt * dt
            prev[:, free] = x
        else:
            vel[:, free] += acc * dt
            prev[:, free] = pos[:, free]
            pos[:, free] += vel[:, free] * dt
        if project:
            for _loop in range(loops):
                project_limits(pos, inv_mass, si, sj, rest, lo, hi, color_offsets)
        separate(pos, vel, inv_mass, *collision, (_ + 1.0) / substeps, not verlet)
        if verlet or project:  # projected Euler: velocity from the move (see the kernel)
            vel[:, free] = (pos[:, free] - prev[:, free]) / dt


# ------------------------------------------------------------------ the proxy (app.solver.proxy)


def embed(targets: np.ndarray, pos: np.ndarray, hull: np.ndarray, anchor_target: np.ndarray,
          idx: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Twin of ``proxy.embed_kernel`` (and, given skinned targets, of ``skin_embed_kernel``):
    the full hull carried by the proxy's displacement from its targets; returns (n, 3)."""
    disp = pos[:, hull] - anchor_target
    return targets.T + np.einsum("vj,cvj->vc", w, disp[:, idx])


def lip_project(out, anchor_targets, node_idx, node_w, node_off, tris, q_tri, q_bary, queries,
                sign, margins, nodes=None, normals=None) -> None:
    """Twin of ``proxy.lip_project_kernel`` (queries are distinct vertices; the scratch
    ``nodes`` / ``normals`` are not needed here)."""
    carried = (anchor_targets[:, node_idx] * node_w).sum(axis=2) + node_off
    foot, normal = surface_feet(carried, tris, q_tri, q_bary)
    n = normal * sign
    d = ((out[queries].T - foot) * n).sum(axis=0)
    out[queries] += (np.maximum(margins - d, 0.0) * n).T
