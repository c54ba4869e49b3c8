"""numba kernels of the physical skin (THESIS §2, §7): linear blend skinning of the inner layer,
one whole frame of XPBD or explicit (Euler / Verlet) spring-mass sub-steps, and the lip
collision projection.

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
def _closest_on_triangle(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz, out):
    """Closest point of triangle abc to p (Ericson's region test); out = (qx, qy, qz, u, v, w)
    with barycentrics u, v, w of a, b, c."""
    abx = bx - ax
    aby = by - ay
    abz = bz - az
    acx = cx - ax
    acy = cy - ay
    acz = cz - az
    apx = px - ax
    apy = py - ay
    apz = pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        u, v, w = 1.0, 0.0, 0.0
    else:
        bpx = px - bx
        bpy = py - by
        bpz = pz - bz
        d3 = abx * bpx + aby * bpy + abz * bpz
        d4 = acx * bpx + acy * bpy + acz * bpz
        cpx = px - cx
        cpy = py - cy
        cpz = pz - cz
        d5 = abx * cpx + aby * cpy + abz * cpz
        d6 = acx * cpx + acy * cpy + acz * cpz
        vc = d1 * d4 - d3 * d2
        vb = d5 * d2 - d1 * d6
        va = d3 * d6 - d5 * d4
        if d3 >= 0.0 and d4 <= d3:
            u, v, w = 0.0, 1.0, 0.0
        elif d6 >= 0.0 and d5 <= d6:
            u, v, w = 0.0, 0.0, 1.0
        elif vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
            t = d1 / (d1 - d3)
            u, v, w = 1.0 - t, t, 0.0
        elif vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
            t = d2 / (d2 - d6)
            u, v, w = 1.0 - t, 0.0, t
        elif va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
            t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
            u, v, w = 0.0, 1.0 - t, t
        else:
            denom = va + vb + vc
            v = vb / denom
            w = vc / denom
            u = 1.0 - v - w
    out[0] = u * ax + v * bx + w * cx
    out[1] = u * ay + v * by + w * cy
    out[2] = u * az + v * bz + w * cz
    out[3] = u
    out[4] = v
    out[5] = w


@njit(cache=True)
def _cell_key(ix, iy, iz, mask):
    h = (ix * 73856093) ^ (iy * 19349663) ^ (iz * 83492791)
    return h & mask


@njit(cache=True)
def collide_kernel(pos, inv_mass, queries, qcode, margins, tris, tcode, radius, bucket_start,
                   bucket_fill, entries, scratch):
    """Lip collision (THESIS §6.2.2): every query particle p (one lip's hull vertices) keeps at
    least margins[q] in front of the other lip's surface ``tris`` (particle triples, outward
    winding); a query with code c only meets triangles with code c ^ 1 (the other lip of its
    pair). Candidates come from a spatial hash of the triangles' boxes grown by ``radius``;
    a pair counts when p lies within ``radius`` of the triangle's closest point and less than
    its margin in front of (or behind) the triangle's plane; then p moves out along the normal
    and the triangle back, shared by inverse mass (a PBD point-triangle constraint).

    Buffers: bucket_start, bucket_fill (H + 1,) with H a power of two, entries (8 T,),
    scratch (8,). Ties between equally near triangles go to the lower triangle index."""
    ntri = tris.shape[0]
    if ntri == 0 or queries.shape[0] == 0:
        return
    nb = bucket_start.shape[0] - 1
    mask = nb - 1
    # cell size: at least the largest grown triangle box, so each box spans <= 2 cells per axis
    cell = 0.0
    for t in range(ntri):
        for c in range(3):
            lo = min(pos[c, tris[t, 0]], pos[c, tris[t, 1]], pos[c, tris[t, 2]])
            hi = max(pos[c, tris[t, 0]], pos[c, tris[t, 1]], pos[c, tris[t, 2]])
            cell = max(cell, hi - lo + 2.0 * radius)
    cell *= 1.0000001
    inv_cell = 1.0 / cell
    for b in range(nb + 1):
        bucket_start[b] = 0
    for pass_ in range(2):  # pass 0 counts, pass 1 fills (counting sort)
        if pass_ == 1:
            acc = 0
            for b in range(nb):
                cnt = bucket_start[b]
                bucket_start[b] = acc
                bucket_fill[b] = acc
                acc += cnt
            bucket_start[nb] = acc
        for t in range(ntri):
            ia = tris[t, 0]
            ib = tris[t, 1]
            ic = tris[t, 2]
            x0 = int(math.floor((min(pos[0, ia], pos[0, ib], pos[0, ic]) - radius) * inv_cell))
            y0 = int(math.floor((min(pos[1, ia], pos[1, ib], pos[1, ic]) - radius) * inv_cell))
            z0 = int(math.floor((min(pos[2, ia], pos[2, ib], pos[2, ic]) - radius) * inv_cell))
            x1 = int(math.floor((max(pos[0, ia], pos[0, ib], pos[0, ic]) + radius) * inv_cell))
            y1 = int(math.floor((max(pos[1, ia], pos[1, ib], pos[1, ic]) + radius) * inv_cell))
            z1 = int(math.floor((max(pos[2, ia], pos[2, ib], pos[2, ic]) + radius) * inv_cell))
            for ix in range(x0, min(x1, x0 + 1) + 1):
                for iy in range(y0, min(y1, y0 + 1) + 1):
                    for iz in range(z0, min(z1, z0 + 1) + 1):
                        key = _cell_key(ix, iy, iz, mask)
                        if pass_ == 0:
                            bucket_start[key] += 1
                        else:
                            entries[bucket_fill[key]] = t
                            bucket_fill[key] += 1
    for q in range(queries.shape[0]):
        p = queries[q]
        px = pos[0, p]
        py = pos[1, p]
        pz = pos[2, p]
        key = _cell_key(int(math.floor(px * inv_cell)), int(math.floor(py * inv_cell)),
                        int(math.floor(pz * inv_cell)), mask)
        best = -1
        best_d = radius * radius
        for e in range(bucket_start[key], bucket_start[key + 1]):
            t = entries[e]
            if tcode[t] != (qcode[q] ^ 1):
                continue
            ia = tris[t, 0]
            ib = tris[t, 1]
            ic = tris[t, 2]
            _closest_on_triangle(px, py, pz, pos[0, ia], pos[1, ia], pos[2, ia],
                                 pos[0, ib], pos[1, ib], pos[2, ib],
                                 pos[0, ic], pos[1, ic], pos[2, ic], scratch)
            dx = px - scratch[0]
            dy = py - scratch[1]
            dz = pz - scratch[2]
            d = dx * dx + dy * dy + dz * dz
            if d < best_d or (d == best_d and best >= 0 and t < best):
                best_d = d
                best = t
        if best < 0:
            continue
        _push_out(pos, inv_mass, p, tris[best, 0], tris[best, 1], tris[best, 2], margins[q],
                  scratch)


@njit(cache=True)
def _push_out(pos, inv_mass, p, ia, ib, ic, margin, scratch):
    px = pos[0, p]
    py = pos[1, p]
    pz = pos[2, p]
    _closest_on_triangle(px, py, pz, pos[0, ia], pos[1, ia], pos[2, ia],
                         pos[0, ib], pos[1, ib], pos[2, ib],
                         pos[0, ic], pos[1, ic], pos[2, ic], scratch)
    e1x = pos[0, ib] - pos[0, ia]
    e1y = pos[1, ib] - pos[1, ia]
    e1z = pos[2, ib] - pos[2, ia]
    e2x = pos[0, ic] - pos[0, ia]
    e2y = pos[1, ic] - pos[1, ia]
    e2z = pos[2, ic] - pos[2, ia]
    nx = e1y * e2z - e1z * e2y
    ny = e1z * e2x - e1x * e2z
    nz = e1x * e2y - e1y * e2x
    nl = math.sqrt(nx * nx + ny * ny + nz * nz)
    if nl < 1e-300:
        return
    nx /= nl
    ny /= nl
    nz /= nl
    s = (px - scratch[0]) * nx + (py - scratch[1]) * ny + (pz - scratch[2]) * nz
    if s >= margin:
        return
    u = scratch[3]
    v = scratch[4]
    w = scratch[5]
    wp = inv_mass[p]
    wsum = wp + u * u * inv_mass[ia] + v * v * inv_mass[ib] + w * w * inv_mass[ic]
    if wsum == 0.0:
        return
    lam = (margin - s) / wsum
    pos[0, p] += wp * lam * nx
    pos[1, p] += wp * lam * ny
    pos[2, p] += wp * lam * nz
    _move(pos, ia, inv_mass[ia] * u * lam, nx, ny, nz)
    _move(pos, ib, inv_mass[ib] * v * lam, nx, ny, nz)
    _move(pos, ic, inv_mass[ic] * w * lam, nx, ny, nz)


@njit(cache=True)
def _move(pos, k, f, nx, ny, nz):
    pos[0, k] -= f * nx
    pos[1, k] -= f * ny
    pos[2, k] -= f * nz


# ---------------------------------------------------------------------------------- XPBD


@njit(cache=True)
def xpbd_frame_kernel(pos, prev, vel, inv_mass, anchors, a0, a1, si, sj, rest, compliance,
                      substeps, h, gx, gy, gz, damp, use_limits, lo, hi,
                      col_queries, col_qcode, col_margins, col_tris, col_tcode, col_radius,
                      bucket_start, bucket_fill, entries, scratch):
    """One display frame of XPBD (Macklin et al. 2016, small-steps variant): ``substeps``
    sub-steps of length h, each: predict, one Gauss-Seidel sweep over the springs (sorted by
    colour) with the compliance term alpha / h^2, optional length limits, lip collision,
    velocity from the position change times the damping factor ``damp``."""
    n = pos.shape[1]
    inv_span = 1.0 / (substeps * h)
    for s in range(substeps):
        _set_anchors(pos, vel, anchors, a0, a1, (s + 1.0) / substeps, inv_span)
        for p in range(n):
            if inv_mass[p] == 0.0:
                continue
            for c in range(3):
                prev[c, p] = pos[c, p]
            vel[0, p] += gx * h
            vel[1, p] += gy * h
            vel[2, p] += gz * h
            for c in range(3):
                pos[c, p] += vel[c, p] * h
        inv_h2 = 1.0 / (h * h)
        for k in range(si.shape[0]):
            i = si[k]
            j = sj[k]
            wi = inv_mass[i]
            wj = inv_mass[j]
            dx = pos[0, i] - pos[0, j]
            dy = pos[1, i] - pos[1, j]
            dz = pos[2, i] - pos[2, j]
            length = math.sqrt(dx * dx + dy * dy + dz * dz)
            denom = wi + wj + compliance[k] * inv_h2
            if length < 1e-12 or denom == 0.0:
                continue
            s_ = (length - rest[k]) / (denom * length)  # -dlambda / length
            pos[0, i] -= wi * s_ * dx
            pos[1, i] -= wi * s_ * dy
            pos[2, i] -= wi * s_ * dz
            pos[0, j] += wj * s_ * dx
            pos[1, j] += wj * s_ * dy
            pos[2, j] += wj * s_ * dz
        if use_limits:
            _project_limits(pos, inv_mass, si, sj, rest, lo, hi)
        collide_kernel(pos, inv_mass, col_queries, col_qcode, col_margins, col_tris, col_tcode,
                       col_radius, bucket_start, bucket_fill, entries, scratch)
        inv_h = 1.0 / h
        for p in range(n):
            if inv_mass[p] == 0.0:
                continue
            for c in range(3):
                vel[c, p] = (pos[c, p] - prev[c, p]) * inv_h * damp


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
                          col_queries, col_qcode, col_margins, col_tris, col_tcode,
                          col_radius, bucket_start, bucket_fill, entries, scratch):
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
        collide_kernel(pos, inv_mass, col_queries, col_qcode, col_margins, col_tris, col_tcode,
                       col_radius, bucket_start, bucket_fill, entries, scratch)
        if verlet:
            for p in range(n):
                if inv_mass[p] == 0.0:
                    continue
                for c in range(3):
                    vel[c, p] = (pos[c, p] - prev[c, p]) / dt
