"""numba kernels of the physical skin (THESIS §2, §7): linear blend skinning of the inner layer,
one whole frame of XPBD or explicit (Euler / Verlet) spring-mass sub-steps, and the lip
collision projection onto a separating surface.

Data layout: structure of arrays, float64, positions as (3, N) so x, y and z are each
contiguous. XPBD's sub-steps run on a packed copy of the state instead (one particle's x, y,
z, 0 in one 16-byte row, float32 by default, holding offsets from the frame's starting
positions: see :func:`xpbd_frame_kernel`). Kernels never allocate: every scratch buffer is
passed in. Every loop runs in a fixed order (springs sorted by colour, particles by index),
so the same input gives the same bits. Each kernel has a plain numpy twin in
:mod:`app.solver.skin_reference` that the tests compare against.
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

# fused multiply-add only: no reassociation, no assumptions about NaN (a diverged frame must
# stay visibly non-finite for the pipeline's recovery), the same bits every run
CONTRACT = {"contract"}

# ---------------------------------------------------------------------------------- skinning


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
def _set_anchors(pos, vel, anchors, a0, a1, t, inv_span):
    """Kinematic inner mass points: linear path from last frame's target to this frame's, so
    the rig's motion reaches the skin spread evenly over the sub-steps."""
    for a in range(anchors.shape[0]):
        p = anchors[a]
        for c in range(3):
            pos[c, p] = a0[c, a] + (a1[c, a] - a0[c, a]) * t
            vel[c, p] = (a1[c, a] - a0[c, a]) * inv_span


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
def _limit_factor(length, f, rest_k, wsum, lo, hi):
    """Extra step (times d) that brings a spring whose length after its XPBD step is
    length * f back into [lo, hi] * rest ("use circumstance"), divided by the mass sum's
    share; 0 when it is within them. In the arguments' float type (0 is written f - f)."""
    new_len = length * f
    lmax = hi * rest_k
    lmin = lo * rest_k
    if new_len > lmax:
        target = lmax
    elif new_len < lmin:
        target = lmin
    else:
        return f - f
    if wsum == 0.0 or new_len < 1e-12:
        return f - f
    return (new_len - target) / (wsum * new_len) * f


def _row_vectors(context, builder, signature, args):
    """IR helpers for the spring intrinsics: 4-lane vector pointers to particle rows of the
    packed positions (P, 4) and to the two halves of a spring row (S, 8)."""
    x_arr = context.make_array(signature.args[0])(context, builder, args[0])
    r_arr = context.make_array(signature.args[1])(context, builder, args[1])
    ft = context.get_value_type(signature.args[0].dtype)
    v4 = ir.VectorType(ft, 4)
    i64 = ir.IntType(64)

    def row(data, index, width):
        if index.type.width < 64:
            index = builder.zext(index, i64)
        ptr = builder.gep(data, [builder.mul(index, ir.Constant(i64, width))], inbounds=True)
        return builder.bitcast(ptr, v4.as_pointer())

    def lane(v, n):
        return builder.extract_element(v, ir.Constant(ir.IntType(32), n))

    def splat(value):
        one = builder.insert_element(ir.Constant(v4, ir.Undefined), value,
                                     ir.Constant(ir.IntType(32), 0))
        return builder.shuffle_vector(one, ir.Constant(v4, ir.Undefined),
                                      ir.Constant(ir.VectorType(ir.IntType(32), 4), [0] * 4))

    k, i, j = args[2], args[3], args[4]
    pi, pj = row(x_arr.data, i, 4), row(x_arr.data, j, 4)
    pe = row(r_arr.data, k, 8)
    pc = builder.bitcast(builder.gep(builder.bitcast(pe, ft.as_pointer()),
                                     [ir.Constant(i64, 4)], inbounds=True), v4.as_pointer())
    align = 4 if isinstance(ft, ir.FloatType) else 8  # a float's: rows need not be aligned
    xi, xj = builder.load(pi, align=align), builder.load(pj, align=align)
    # d = x_i - x_j with the frame's starting offset of the spring's ends (lane 3 is 0)
    d = builder.fadd(builder.fsub(xi, xj), builder.load(pe, align=align))
    coef = builder.load(pc, align=align)  # rest, coef_a, coef_b, 0
    return ft, lane, splat, pi, pj, xi, xj, d, coef, align


def _store_step(builder, splat, pi, pj, xi, xj, d, a, b, align):
    builder.store(builder.fsub(xi, builder.fmul(splat(a), d)), pi, align=align)
    builder.store(builder.fadd(xj, builder.fmul(splat(b), d)), pj, align=align)


@intrinsic
def _zero_spring(typingctx, x, row, k, i, j):
    """A zero-rest-length spring's XPBD step (see :func:`xpbd_sweep`), both particle rows
    loaded and stored as one 4-lane vector each."""
    sig = types.void(x, row, k, i, j)

    def codegen(context, builder, signature, args):
        ft, lane, splat, pi, pj, xi, xj, d, coef, align = _row_vectors(context, builder,
                                                                       signature, args)
        _store_step(builder, splat, pi, pj, xi, xj, d, lane(coef, 1), lane(coef, 2), align)
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _rest_spring(typingctx, x, row, k, i, j, tiny, lo, hi, check):
    """A spring's XPBD step with its length (see :func:`xpbd_sweep`) as 4-lane vectors.
    Coincident ends (squared length < tiny) take no step. With ``check`` the step is not
    taken and False returned when it might leave [lo, hi] * rest: the caller's scalar limit
    path then does it (and finds the limit idle when it is)."""
    sig = types.boolean(x, row, k, i, j, tiny, lo, hi, check)

    def codegen(context, builder, signature, args):
        ft, lane, splat, pi, pj, xi, xj, d, coef, align = _row_vectors(context, builder,
                                                                       signature, args)
        tiny_v, lo_v, hi_v, check_v = args[5], args[6], args[7], args[8]
        sq = builder.fmul(d, d)
        l2 = builder.fadd(builder.fadd(lane(sq, 0), lane(sq, 1)), lane(sq, 2))
        length = builder.call(builder.module.declare_intrinsic("llvm.sqrt", [ft]), [l2])
        rest = lane(coef, 0)
        s_ = builder.fdiv(builder.fsub(length, rest), length)
        s_ = builder.select(builder.fcmp_ordered("<", l2, tiny_v), ir.Constant(ft, 0.0), s_)
        a = builder.fmul(lane(coef, 1), s_)
        b = builder.fmul(lane(coef, 2), s_)
        # the step's new length is length - (coef_a + coef_b)(length - rest), between the
        # length and the rest length (coef_a + coef_b <= 1), so it can leave [lo, hi] * rest
        # only when the length is outside already: tested on the squared length, off the
        # sqrt's and the division's path; the scalar path then decides exactly
        hi_r = builder.fmul(hi_v, rest)
        lo_r = builder.fmul(lo_v, rest)
        out = builder.or_(builder.fcmp_ordered(">", l2, builder.fmul(hi_r, hi_r)),
                          builder.fcmp_ordered("<", l2, builder.fmul(lo_r, lo_r)))
        out = builder.and_(builder.and_(out, check_v),
                           builder.fcmp_ordered(">=", l2, tiny_v))
        with builder.if_then(builder.not_(out), likely=True):
            _store_step(builder, splat, pi, pj, xi, xj, d, a, b, align)
        return builder.not_(out)

    return sig, codegen


@intrinsic
def _predict_row(typingctx, x, xp, g, p, dm, hh):
    """One free slot's velocity update and prediction as 4-lane vectors:
    v = (x - xp) dm + g h;  xp = x;  x += v h  (``g`` (4,): g h, 0)."""
    sig = types.void(x, xp, g, p, dm, hh)

    def codegen(context, builder, signature, args):
        ft = context.get_value_type(signature.args[0].dtype)
        v4 = ir.VectorType(ft, 4)
        i64 = ir.IntType(64)
        align = 4 if isinstance(ft, ir.FloatType) else 8
        index = args[3] if args[3].type.width == 64 else builder.zext(args[3], i64)
        off = builder.mul(index, ir.Constant(i64, 4))

        def at(arr_ty, value, offset):
            arr = context.make_array(arr_ty)(context, builder, value)
            return builder.bitcast(builder.gep(arr.data, [offset], inbounds=True),
                                   v4.as_pointer())

        px, pp = at(signature.args[0], args[0], off), at(signature.args[1], args[1], off)
        gv = builder.load(at(signature.args[2], args[2], ir.Constant(i64, 0)), align=align)

        def splat(value):
            one = builder.insert_element(ir.Constant(v4, ir.Undefined), value,
                                         ir.Constant(ir.IntType(32), 0))
            return builder.shuffle_vector(one, ir.Constant(v4, ir.Undefined),
                                          ir.Constant(ir.VectorType(ir.IntType(32), 4), [0] * 4))

        now = builder.load(px, align=align)
        before = builder.load(pp, align=align)
        v = builder.fadd(builder.fmul(builder.fsub(now, before), splat(args[4])), gv)
        builder.store(now, pp, align=align)
        builder.store(builder.fadd(now, builder.fmul(v, splat(args[5]))), px, align=align)
        return context.get_dummy_value()

    return sig, codegen


@njit(cache=True, nogil=True, fastmath=CONTRACT)
def _limited_spring(x, row, wij, k, i, j, tiny, one, lo, hi):
    """The scalar step of a spring whose XPBD step would leave [lo, hi] * rest: the step
    plus the limit's ("use circumstance"), one move along d (so the new length is length * f
    and needs no second sqrt)."""
    dx = x[i, 0] - x[j, 0] + row[k, 0]
    dy = x[i, 1] - x[j, 1] + row[k, 1]
    dz = x[i, 2] - x[j, 2] + row[k, 2]
    l2 = dx * dx + dy * dy + dz * dz
    if l2 < tiny:
        return
    length = math.sqrt(l2)
    rest_k = row[k, 4]
    s_ = (length - rest_k) / length
    a = row[k, 5] * s_
    b = row[k, 6] * s_
    f = one - (a + b)
    wi = wij[k, 0]
    wj = wij[k, 1]
    s2 = _limit_factor(length, f, rest_k, wi + wj, lo, hi)
    a += wi * s2
    b += wj * s2
    x[i, 0] -= a * dx
    x[i, 1] -= a * dy
    x[i, 2] -= a * dz
    x[j, 0] += b * dx
    x[j, 1] += b * dy
    x[j, 2] += b * dz


@njit(cache=True, nogil=True, fastmath=CONTRACT)
def xpbd_sweep(x, ij, row, wij, zero_ends, color_offsets, use_limits, lo, hi, tiny, one):
    """One Gauss-Seidel sweep over the springs, colour by colour, on the packed offsets ``x``
    (P, 4) (see :func:`xpbd_frame_kernel`). Each colour starts with its zero-rest-length
    springs (the bone springs), whose correction needs no length at all: C = |d|,
    grad C = d / |d|, so the step is coef * d, with no sqrt and no division.

    ``ij`` (S, 2) are the springs' packed particle slots; ``row`` (S, 8) per spring: the
    offset between its ends at the frame's start (3 + a 0), its rest length, its XPBD step
    factors (:func:`xpbd_coefficients`) and a 0; ``wij`` (S, 2) the inverse masses of its ends
    (read only when a length limit engages). With ``use_limits`` each spring's length is
    also kept in [lo, hi] * rest right after its own step.

    A spring loads and stores each end as one 4-lane vector (two loads and two stores
    instead of six each): on this machine the loads in flight, not the sqrt, bound the
    sweep. The loop counters are unsigned and the slots uint32, so numba drops the
    negative-index wrap-around."""
    for c in range(color_offsets.shape[0] - 1):
        k0 = np.uint64(color_offsets[c])
        k1 = np.uint64(zero_ends[c])
        k2 = np.uint64(color_offsets[c + 1])
        for k in range(k0, k1):
            _zero_spring(x, row, k, ij[k, 0], ij[k, 1])
        if use_limits:
            for k in range(k1, k2):
                i = ij[k, 0]
                j = ij[k, 1]
                if not _rest_spring(x, row, k, i, j, tiny, lo, hi, True):  # rare
                    _limited_spring(x, row, wij, k, i, j, tiny, one, lo, hi)
        else:
            for k in range(k1, k2):
                _rest_spring(x, row, k, ij[k, 0], ij[k, 1], tiny, lo, hi, False)


@njit(cache=True, nogil=True)
def _separate_packed(x, n_free, slots, sign, margins, f0, f1, n0, n1, t):
    """``separate_kernel`` on the packed offsets (slots instead of particles, the feet
    ``f0`` / ``f1`` as offsets from the query's position at the frame's start, no velocity
    fix: XPBD takes its velocity from the move). Foot, normal and depth in float64."""
    for q in range(slots.shape[0]):
        p = slots[q]
        if p >= n_free:  # kinematic: never pushed
            continue
        nx = n0[0, q] + (n1[0, q] - n0[0, q]) * t
        ny = n0[1, q] + (n1[1, q] - n0[1, q]) * t
        nz = n0[2, q] + (n1[2, q] - n0[2, q]) * t
        nl = math.sqrt(nx * nx + ny * ny + nz * nz)
        if nl < 1e-300:
            continue
        sg = sign[q] / nl
        nx *= sg
        ny *= sg
        nz *= sg
        fx = f0[0, q] + (f1[0, q] - f0[0, q]) * t
        fy = f0[1, q] + (f1[1, q] - f0[1, q]) * t
        fz = f0[2, q] + (f1[2, q] - f0[2, q]) * t
        d = (x[p, 0] - fx) * nx + (x[p, 1] - fy) * ny + (x[p, 2] - fz) * nz
        if d >= margins[q]:
            continue
        push = margins[q] - d
        x[p, 0] += push * nx
        x[p, 1] += push * ny
        x[p, 2] += push * nz


@njit(cache=True, nogil=True, fastmath=CONTRACT)
def xpbd_frame_kernel(pos, prev, vel, order, n_free, anchors, anchor_slots, a0, a1, si, sj,
                      ij, row, wij, zero_ends, color_offsets, substeps, h, consts, damp,
                      damp_packed, use_limits, col_slots, col_sign, col_margins, col_f0,
                      col_f1, col_n0, col_n1, x, xp):
    """One display frame of XPBD (Macklin et al. 2016, small-steps variant): ``substeps``
    sub-steps of length h, each: predict, one Gauss-Seidel sweep over the springs (sorted by
    colour) with the compliance term alpha / h^2 folded into the step factors
    (:func:`xpbd_coefficients`) and the optional length limits applied spring by spring,
    lip collision (separating surface), velocity from the position change times the
    particle's damping factor.

    The sub-steps run on a **packed** copy of the state: ``x`` (P, 4) / ``xp`` (F, 4) hold
    each particle's offset from its position at the frame's start (``pos``, float64, left
    as it is until the end) now and one sub-step ago, in the dtype of ``x``, ``row`` and
    ``consts`` (float32 normally). Slot p holds particle ``order[p]``, the ``n_free``
    moving particles first, so one particle's x, y, z share a cache line and the predict
    pass is a plain run over the first F slots. Offsets, not positions: a sub-step's moves
    (g h^2 is 4e-5 at 16 sub-steps) are small beside the puppet's coordinates, and float32
    positions lost them (a hanging chain at y = 10 did not sag at all); an offset keeps
    them to ~1e-7 of the frame's motion. Each spring's end-to-end vector at the frame's start
    is worked out once in float64 (``row[:, :3]`` from ``si`` / ``sj``).

    The frame ends by writing ``pos``, ``prev`` and ``vel`` (float64: start + offset; the
    velocity from the offsets, ``damp`` (N,) float64); the anchors end exactly on ``a1``.
    ``consts`` = (h, 1 / h, g_x h, g_y h, g_z h, lo, hi, tiny, 1, g_x h, g_y h, g_z h, 0)
    in x's dtype,
    ``damp_packed`` (F,) the damping factors by slot; the lip collision's queries are slots
    and its feet offsets from the queries' starting positions (see ``_separate_packed``).

    The velocity update of one sub-step and the prediction of the next are one pass over the
    free slots (same arithmetic, same order as doing them apart)."""
    hh = consts[0]
    inv_h = consts[1]
    ghx = consts[2]
    ghy = consts[3]
    ghz = consts[4]
    lo = consts[5]
    hi = consts[6]
    tiny = consts[7]
    one = consts[8]
    g4 = consts[9:13]  # g h, 0
    nf = np.uint64(n_free)
    for k in range(np.uint64(si.shape[0])):
        i = si[k]
        j = sj[k]
        row[k, 0] = pos[0, i] - pos[0, j]
        row[k, 1] = pos[1, i] - pos[1, j]
        row[k, 2] = pos[2, i] - pos[2, j]
    x[:, :] = 0.0
    for p in range(nf):
        q = order[p]
        xp[p, 0] = vel[0, q]
        xp[p, 1] = vel[1, q]
        xp[p, 2] = vel[2, q]
    for s in range(substeps):
        t = (s + 1.0) / substeps
        for a in range(anchor_slots.shape[0]):
            p = anchor_slots[a]
            q = anchors[a]
            x[p, 0] = a0[0, a] + (a1[0, a] - a0[0, a]) * t - pos[0, q]
            x[p, 1] = a0[1, a] + (a1[1, a] - a0[1, a]) * t - pos[1, q]
            x[p, 2] = a0[2, a] + (a1[2, a] - a0[2, a]) * t - pos[2, q]
        if s == 0:  # xp holds the frame's starting velocity, x the zero offsets
            for p in range(nf):
                vx = xp[p, 0] + ghx
                vy = xp[p, 1] + ghy
                vz = xp[p, 2] + ghz
                xp[p, 0] = x[p, 0]
                xp[p, 1] = x[p, 1]
                xp[p, 2] = x[p, 2]
                x[p, 0] += vx * hh
                x[p, 1] += vy * hh
                x[p, 2] += vz * hh
        else:
            for p in range(nf):
                _predict_row(x, xp, g4, p, damp_packed[p] * inv_h, hh)
        xpbd_sweep(x, ij, row, wij, zero_ends, color_offsets, use_limits, lo, hi, tiny, one)
        _separate_packed(x, n_free, col_slots, col_sign, col_margins, col_f0,
                         col_f1, col_n0, col_n1, t)
    inv_h64 = 1.0 / h
    for p in range(nf):
        q = order[p]
        for c in range(3):
            now = np.float64(x[p, c])
            before = np.float64(xp[p, c])
            start = pos[c, q]
            pos[c, q] = start + now
            prev[c, q] = start + before
            vel[c, q] = (now - before) * inv_h64 * damp[q]
    inv_span = 1.0 / (substeps * h)
    for a in range(anchors.shape[0]):
        p = anchors[a]
        for c in range(3):
            pos[c, p] = a0[c, a] + (a1[c, a] - a0[c, a]) * 1.0
            vel[c, p] = (a1[c, a] - a0[c, a]) * inv_span


# ---------------------------------------------------------------------------------- explicit


@njit(cache=True, nogil=True)
def _verlet(pos, prev, p, c, a, dt):
    x = pos[c, p]
    pos[c, p] = 2.0 * x - prev[c, p] + a * dt * dt
    prev[c, p] = x


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
def max_offset(pos, centre):
    """max |pos[c, p] - centre[c]| over all particles (the blow-up test after a frame,
    without the temporaries of numpy's); inf when any coordinate is NaN."""
    m = 0.0
    for c in range(pos.shape[0]):
        for p in range(pos.shape[1]):
            d = abs(pos[c, p] - centre[c])
            if d > m:
                m = d
            elif d != d:
                return np.inf
    return m
