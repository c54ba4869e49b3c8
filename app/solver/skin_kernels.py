"""numba kernels of the physical skin (THESIS §2, §7): linear blend skinning of the inner layer,
one whole frame of XPBD or explicit (Euler / Verlet) spring-mass sub-steps, and the lip
collision projection onto a separating surface.

Data layout: structure of arrays, float64, positions as (3, N) so x, y and z are each
contiguous. Kernels never allocate: every scratch buffer is passed in. Every loop runs in a
fixed order (springs sorted by colour, particles by index), so the same input gives the same
bits. Each kernel has a plain numpy twin in :mod:`app.solver.skin_reference` that the tests
compare against.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# ---------------------------------------------------------------------------------- skinning


@njit(cache=True)
def lbs_kernel(rest: np.ndarray, idx: np.ndarray, w: np.ndarray, mats: np.ndarray,
               out: np.ndarray) -> None:
    """out[:, v] = sum_k w[v, k] * mats[idx[v, k]] @ (rest[:, v], 1)  (linear blend skinning).

    ``mats`` is (E, 3, 4): the rigid transforms of the elements plus identity rows."""
    n = rest.shape[1]
    m = idx.shape[1]
    for v in range(n):
        px = rest[0, v]
        py = rest[1, v]
        pz = rest[2, v]
        ox = 0.0
        oy = 0.0
        oz = 0.0
        for k in range(m):
            wk = w[v, k]
            if wk == 0.0:
                continue
            t = idx[v, k]
            ox += wk * (mats[t, 0, 0] * px + mats[t, 0, 1] * py + mats[t, 0, 2] * pz
                        + mats[t, 0, 3])
            oy += wk * (mats[t, 1, 0] * px + mats[t, 1, 1] * py + mats[t, 1, 2] * pz
                        + mats[t, 1, 3])
            oz += wk * (mats[t, 2, 0] * px + mats[t, 2, 1] * py + mats[t, 2, 2] * pz
                        + mats[t, 2, 3])
        out[0, v] = ox
        out[1, v] = oy
        out[2, v] = oz


# ---------------------------------------------------------------------------------- helpers


@njit(cache=True)
def _set_anchors(pos, vel, anchors, a0, a1, t, inv_span):
    """Kinematic inner mass points: linear path from last frame's target to this frame's, so
    the rig's motion reaches the skin spread evenly over the sub-steps."""
    for a in range(anchors.shape[0]):
        p = anchors[a]
        for c in range(3):
            pos[c, p] = a0[c, a] + (a1[c, a] - a0[c, a]) * t
            vel[c, p] = (a1[c, a] - a0[c, a]) * inv_span


@njit(cache=True)
def _project_limits(pos, inv_mass, si, sj, rest, lo, hi):
    """"Use circumstance": move both ends so every spring length lies in [lo, hi] * rest."""
    for k in range(si.shape[0]):
        i = si[k]
        j = sj[k]
        wi = inv_mass[i]
        wj = inv_mass[j]
        wsum = wi + wj
        if wsum == 0.0 or rest[k] == 0.0:  # zero-length (attachment) springs have no limits
            continue
        dx = pos[0, i] - pos[0, j]
        dy = pos[1, i] - pos[1, j]
        dz = pos[2, i] - pos[2, j]
        length = math.sqrt(dx * dx + dy * dy + dz * dz)
        if length < 1e-12:
            continue
        lmin = lo * rest[k]
        lmax = hi * rest[k]
        if length > lmax:
            target = lmax
        elif length < lmin:
            target = lmin
        else:
            continue
        s = (length - target) / (wsum * length)
        pos[0, i] -= wi * s * dx
        pos[1, i] -= wi * s * dy
        pos[2, i] -= wi * s * dz
        pos[0, j] += wj * s * dx
        pos[1, j] += wj * s * dy
        pos[2, j] += wj * s * dz


@njit(cache=True)
def separate_kernel(pos, vel, inv_mass, queries, sign, margins, f0, f1, n0, n1, t,
                    fix_velocity):
    """Lip collision (THESIS §6.2.2) against the separating surface between the jaws: query q
    (a hull particle of one lip) stays at least margins[q] on its own side (``sign``) of the
    surface's tangent plane at its foot point. Foot and normal go linearly from (f0, n0) to
    (f1, n1) over the frame (t in [0, 1]), as the anchors carrying the surface do. Only the
    lip vertex moves (the surface is kinematic), along the normal: a PBD half-space
    projection, so any depth is undone in one sub-step. With ``fix_velocity`` (semi-implicit
    Euler, whose velocity is not derived from positions) the velocity into the surface is
    removed too."""
    for q in range(queries.shape[0]):
        p = queries[q]
        if inv_mass[p] == 0.0:
            continue
        nx = n0[0, q] + (n1[0, q] - n0[0, q]) * t
        ny = n0[1, q] + (n1[1, q] - n0[1, q]) * t
        nz = n0[2, q] + (n1[2, q] - n0[2, q]) * t
        nl = math.sqrt(nx * nx + ny * ny + nz * nz)
        if nl < 1e-300:
            continue
        sg = sign[q] / nl  # the normal of this side, unnormalised length folded in
        nx *= sg
        ny *= sg
        nz *= sg
        fx = f0[0, q] + (f1[0, q] - f0[0, q]) * t
        fy = f0[1, q] + (f1[1, q] - f0[1, q]) * t
        fz = f0[2, q] + (f1[2, q] - f0[2, q]) * t
        d = (pos[0, p] - fx) * nx + (pos[1, p] - fy) * ny + (pos[2, p] - fz) * nz
        if d >= margins[q]:
            continue
        push = margins[q] - d
        pos[0, p] += push * nx
        pos[1, p] += push * ny
        pos[2, p] += push * nz
        if fix_velocity:
            vn = vel[0, p] * nx + vel[1, p] * ny + vel[2, p] * nz
            if vn < 0.0:
                vel[0, p] -= vn * nx
                vel[1, p] -= vn * ny
                vel[2, p] -= vn * nz


@njit(cache=True)
def surface_feet_kernel(anchor_targets, node_idx, node_w, node_off, tris, q_tri, q_bary,
                        nodes, normals, foot, n_out):
    """The separating surface carried by ``anchor_targets`` (3, A): its nodes (a fixed blend
    of anchors plus an offset), area-weighted node normals, and each query's foot point and
    unit normal, interpolated with its rest barycentrics. ``nodes`` / ``normals`` (3, G) are
    scratch; ``foot`` / ``n_out`` (3, Q) receive the result."""
    g = node_idx.shape[0]
    for v in range(g):
        for c in range(3):
            acc = 0.0
            for k in range(node_idx.shape[1]):
                acc += anchor_targets[c, node_idx[v, k]] * node_w[v, k]
            nodes[c, v] = acc + node_off[c, v]
            normals[c, v] = 0.0
    for t in range(tris.shape[0]):
        a = tris[t, 0]
        b = tris[t, 1]
        d = tris[t, 2]
        ux = nodes[0, b] - nodes[0, a]
        uy = nodes[1, b] - nodes[1, a]
        uz = nodes[2, b] - nodes[2, a]
        vx = nodes[0, d] - nodes[0, a]
        vy = nodes[1, d] - nodes[1, a]
        vz = nodes[2, d] - nodes[2, a]
        fx = uy * vz - uz * vy  # length = 2 area: area weighting
        fy = uz * vx - ux * vz
        fz = ux * vy - uy * vx
        for corner in (a, b, d):
            normals[0, corner] += fx
            normals[1, corner] += fy
            normals[2, corner] += fz
    for v in range(g):
        nl = math.sqrt(normals[0, v] ** 2 + normals[1, v] ** 2 + normals[2, v] ** 2)
        nl = max(nl, 1e-300)
        for c in range(3):
            normals[c, v] /= nl
    for q in range(q_tri.shape[0]):
        t = q_tri[q]
        for c in range(3):
            fo = 0.0
            no = 0.0
            for k in range(3):
                fo += nodes[c, tris[t, k]] * q_bary[q, k]
                no += normals[c, tris[t, k]] * q_bary[q, k]
            foot[c, q] = fo
            n_out[c, q] = no
        nl = math.sqrt(n_out[0, q] ** 2 + n_out[1, q] ** 2 + n_out[2, q] ** 2)
        nl = max(nl, 1e-300)
        for c in range(3):
            n_out[c, q] /= nl


# ---------------------------------------------------------------------------------- XPBD


@njit(cache=True)
def xpbd_coefficients(wi, wj, compliance, h, coef_a, coef_b):
    """Per-spring XPBD step factors for sub-step length h: coef_a = wi / (wi + wj + alpha/h^2)
    and coef_b likewise for j (Macklin et al. 2016, eq. 18 with lambda reset per sub-step).
    Computed once per sub-step length, so the sweep does no division for them."""
    inv_h2 = 1.0 / (h * h)
    for k in range(wi.shape[0]):
        d = wi[k] + wj[k] + compliance[k] * inv_h2
        if d == 0.0:  # both ends kinematic: the spring does nothing
            coef_a[k] = 0.0
            coef_b[k] = 0.0
        else:
            coef_a[k] = wi[k] / d
            coef_b[k] = wj[k] / d


@njit(cache=True)
def _limit_factor(length, f, rest_k, wsum, lo, hi):
    """Extra step (times d) that brings a spring whose length after its XPBD step is
    length * f back into [lo, hi] * rest ("use circumstance"), divided by the mass sum's
    share; 0 when it is within them."""
    new_len = length * f
    lmax = hi * rest_k
    lmin = lo * rest_k
    if new_len > lmax:
        target = lmax
    elif new_len < lmin:
        target = lmin
    else:
        return 0.0
    if wsum == 0.0 or new_len < 1e-12:
        return 0.0
    return (new_len - target) / (wsum * new_len) * f


@njit(cache=True)
def xpbd_sweep(pos, inv_mass, si, sj, rest, coef_a, coef_b, zero_ends, color_offsets,
               use_limits, lo, hi):
    """One Gauss-Seidel sweep over the springs, colour by colour. Each colour starts with its
    zero-rest-length springs (the bone springs), whose correction needs no length at all:
    C = |d|, grad C = d / |d|, so the step is coef * d, with no sqrt and no division.

    With ``use_limits`` each spring's length is also kept in [lo, hi] * rest right after its
    own step (a step moves both ends along d, so the new length is length * f and needs no
    second sqrt); the check is chosen per loop, not per spring."""
    for c in range(color_offsets.shape[0] - 1):
        for k in range(color_offsets[c], zero_ends[c]):
            i = si[k]
            j = sj[k]
            dx = pos[0, i] - pos[0, j]
            dy = pos[1, i] - pos[1, j]
            dz = pos[2, i] - pos[2, j]
            a = coef_a[k]
            b = coef_b[k]
            pos[0, i] -= a * dx
            pos[1, i] -= a * dy
            pos[2, i] -= a * dz
            pos[0, j] += b * dx
            pos[1, j] += b * dy
            pos[2, j] += b * dz
        if use_limits:
            for k in range(zero_ends[c], color_offsets[c + 1]):
                i = si[k]
                j = sj[k]
                dx = pos[0, i] - pos[0, j]
                dy = pos[1, i] - pos[1, j]
                dz = pos[2, i] - pos[2, j]
                length = math.sqrt(dx * dx + dy * dy + dz * dz)
                if length < 1e-12:  # coincident ends: no direction to push along
                    continue
                s_ = (length - rest[k]) / length
                a = coef_a[k] * s_
                b = coef_b[k] * s_
                f = 1.0 - (a + b)  # the new length over the old
                new_len = length * f
                if new_len > hi * rest[k] or new_len < lo * rest[k]:  # rare: read masses
                    wi = inv_mass[i]
                    wj = inv_mass[j]
                    s2 = _limit_factor(length, f, rest[k], wi + wj, lo, hi)
                    a += wi * s2
                    b += wj * s2
                pos[0, i] -= a * dx
                pos[1, i] -= a * dy
                pos[2, i] -= a * dz
                pos[0, j] += b * dx
                pos[1, j] += b * dy
                pos[2, j] += b * dz
        else:
            for k in range(zero_ends[c], color_offsets[c + 1]):
                i = si[k]
                j = sj[k]
                dx = pos[0, i] - pos[0, j]
                dy = pos[1, i] - pos[1, j]
                dz = pos[2, i] - pos[2, j]
                length = math.sqrt(dx * dx + dy * dy + dz * dz)
                if length < 1e-12:  # coincident ends: no direction to push along
                    continue
                s_ = (length - rest[k]) / length  # -dlambda / (w length), masses in coef
                a = coef_a[k] * s_
                b = coef_b[k] * s_
                pos[0, i] -= a * dx
                pos[1, i] -= a * dy
                pos[2, i] -= a * dz
                pos[0, j] += b * dx
                pos[1, j] += b * dy
                pos[2, j] += b * dz


@njit(cache=True)
def xpbd_frame_kernel(pos, prev, vel, inv_mass, free, anchors, a0, a1, si, sj, rest,
                      coef_a, coef_b, zero_ends, color_offsets, substeps, h, gx, gy, gz, damp,
                      use_limits, lo, hi,
                      col_queries, col_sign, col_margins, col_f0, col_f1, col_n0, col_n1):
    """One display frame of XPBD (Macklin et al. 2016, small-steps variant): ``substeps``
    sub-steps of length h, each: predict, one Gauss-Seidel sweep over the springs (sorted by
    colour) with the compliance term alpha / h^2 folded into ``coef_a`` / ``coef_b``
    (:func:`xpbd_coefficients`) and the optional length limits applied spring by spring,
    lip collision (separating surface),
    velocity from the position change times the particle's damping factor ``damp`` (N,).

    The velocity update of one sub-step and the prediction of the next are one pass over the
    ``free`` particles (same arithmetic, same order as doing them apart), so positions are
    read once per sub-step; the anchors' velocity is the same in every sub-step and set once."""
    inv_span = 1.0 / (substeps * h)
    inv_h = 1.0 / h
    ghx = gx * h
    ghy = gy * h
    ghz = gz * h
    for a in range(anchors.shape[0]):
        p = anchors[a]
        for c in range(3):
            vel[c, p] = (a1[c, a] - a0[c, a]) * inv_span
    for s in range(substeps):
        t = (s + 1.0) / substeps
        for a in range(anchors.shape[0]):
            p = anchors[a]
            for c in range(3):
                pos[c, p] = a0[c, a] + (a1[c, a] - a0[c, a]) * t
        if s == 0:
            for q in range(free.shape[0]):
                p = free[q]
                x = pos[0, p]
                y = pos[1, p]
                z = pos[2, p]
                prev[0, p] = x
                prev[1, p] = y
                prev[2, p] = z
                pos[0, p] = x + (vel[0, p] + ghx) * h
                pos[1, p] = y + (vel[1, p] + ghy) * h
                pos[2, p] = z + (vel[2, p] + ghz) * h
        else:
            for q in range(free.shape[0]):
                p = free[q]
                x = pos[0, p]
                y = pos[1, p]
                z = pos[2, p]
                vx = (x - prev[0, p]) * inv_h * damp[p] + ghx
                vy = (y - prev[1, p]) * inv_h * damp[p] + ghy
                vz = (z - prev[2, p]) * inv_h * damp[p] + ghz
                prev[0, p] = x
                prev[1, p] = y
                prev[2, p] = z
                pos[0, p] = x + vx * h
                pos[1, p] = y + vy * h
                pos[2, p] = z + vz * h
        xpbd_sweep(pos, inv_mass, si, sj, rest, coef_a, coef_b, zero_ends, color_offsets,
                   use_limits, lo, hi)
        separate_kernel(pos, vel, inv_mass, col_queries, col_sign, col_margins, col_f0, col_f1,
                        col_n0, col_n1, t, False)
    for q in range(free.shape[0]):
        p = free[q]
        for c in range(3):
            vel[c, p] = (pos[c, p] - prev[c, p]) * inv_h * damp[p]


# ---------------------------------------------------------------------------------- explicit


@njit(cache=True)
def _verlet(pos, prev, p, c, a, dt):
    x = pos[c, p]
    pos[c, p] = 2.0 * x - prev[c, p] + a * dt * dt
    prev[c, p] = x


@njit(cache=True)
def spring_forces_kernel(pos, vel, si, sj, rest, k_spring, c_damp, limit_springs, lo, hi,
                         k_limit, force):
    """Hooke springs with damping along the spring (THESIS §7: spring constant, spring velocity
    damping); with "use springs" an extra stiff spring pushes lengths back into [lo, hi]."""
    force[:, :] = 0.0
    for k in range(si.shape[0]):
        i = si[k]
        j = sj[k]
        dx = pos[0, i] - pos[0, j]
        dy = pos[1, i] - pos[1, j]
        dz = pos[2, i] - pos[2, j]
        length = math.sqrt(dx * dx + dy * dy + dz * dz)
        if length < 1e-12:
            continue
        ux = dx / length
        uy = dy / length
        uz = dz / length
        vrel = ((vel[0, i] - vel[0, j]) * ux + (vel[1, i] - vel[1, j]) * uy
                + (vel[2, i] - vel[2, j]) * uz)
        f = -k_spring * (length - rest[k]) - c_damp * vrel
        if limit_springs and rest[k] > 0.0:
            if length > hi * rest[k]:
                f -= k_limit * (length - hi * rest[k])
            elif length < lo * rest[k]:
                f -= k_limit * (length - lo * rest[k])
        force[0, i] += f * ux
        force[1, i] += f * uy
        force[2, i] += f * uz
        force[0, j] -= f * ux
        force[1, j] -= f * uy
        force[2, j] -= f * uz


@njit(cache=True)
def explicit_frame_kernel(pos, prev, vel, inv_mass, anchors, a0, a1, si, sj, rest, substeps,
                          dt, gx, gy, gz, k_spring, c_damp, verlet, limit_springs,
                          project_limits, loops, lo, hi, k_limit, force,
                          col_queries, col_sign, col_margins, col_f0, col_f1, col_n0, col_n1):
    """The thesis's explicit solvers (THESIS §7), ``substeps`` steps of the thesis timestep dt:
    semi-implicit Euler (v += a dt; x += v dt) or position Verlet
    (x' = 2x - x_prev + a dt^2), then ``loops`` rounds of "use circumstance" projection."""
    n = pos.shape[1]
    inv_span = 1.0 / (substeps * dt)
    for s in range(substeps):
        _set_anchors(pos, vel, anchors, a0, a1, (s + 1.0) / substeps, inv_span)
        spring_forces_kernel(pos, vel, si, sj, rest, k_spring, c_damp, limit_springs, lo, hi,
                             k_limit, force)
        for p in range(n):
            w = inv_mass[p]
            if w == 0.0:
                continue
            ax = force[0, p] * w + gx
            ay = force[1, p] * w + gy
            az = force[2, p] * w + gz
            if verlet:
                _verlet(pos, prev, p, 0, ax, dt)
                _verlet(pos, prev, p, 1, ay, dt)
                _verlet(pos, prev, p, 2, az, dt)
            else:
                vel[0, p] += ax * dt
                vel[1, p] += ay * dt
                vel[2, p] += az * dt
                for c in range(3):
                    prev[c, p] = pos[c, p]
                    pos[c, p] += vel[c, p] * dt
        if project_limits:
            for _ in range(loops):
                _project_limits(pos, inv_mass, si, sj, rest, lo, hi)
        separate_kernel(pos, vel, inv_mass, col_queries, col_sign, col_margins, col_f0, col_f1,
                        col_n0, col_n1, (s + 1.0) / substeps, not verlet)
        # a projected Euler step takes its velocity from the move, as position-based dynamics
        # does: keeping the unprojected velocity feeds energy back every step and blows up
        if verlet or project_limits:
            for p in range(n):
                if inv_mass[p] == 0.0:
                    continue
                for c in range(3):
                    vel[c, p] = (pos[c, p] - prev[c, p]) / dt
