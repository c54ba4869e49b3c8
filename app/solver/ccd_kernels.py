"""numba kernels of the kinematics hot path: forward kinematics, the CCD sweep with Welman's
objective (THESIS §5, eqs. 5.15-5.21), joint constraints, the error-test loop (fig. 5.15) with
a Levenberg–Marquardt polish and keep-best restarts, and damped least squares with the same
limits as CCD (ch. 4, Buss & Kim).

All scratch memory is passed in by the caller (``Workspace``), so nothing is allocated inside
an iteration loop; one sweep is O(n): one FK pass plus one constant-cost update per DOF on the
effector's path. Plain numpy references live in ``fk.py``, ``ccd.py``, ``constraints.py`` and
``jacobian.py``; ``tests/test_kernels_ik.py`` compares them.

Effectors (m of them) are given as: frame index, rest point, goal point, rest axes U0 and goal
axes Ug (3x3, columns), orientation weight w_o (0 = position only) and a CCD path: DOF indices
``paths[path_start[i]:path_start[i+1]]``, effector side first.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi

# Why ``_nrt=False``: with numba's runtime on, every call between compiled functions increfs
# and decrefs each array argument with an atomic instruction. ccd_sweep takes ~40 arrays and
# calls helpers that take ~10 more, so those atomics were ~0.8 µs of fixed cost per sweep,
# independent of the chain length (measured with perf: >60 % of the sweep in NRT_incref /
# NRT_decref). The kernels own no memory — every buffer comes from the caller's Workspace —
# so reference counting buys nothing here; turning the runtime off also makes any accidental
# allocation inside a kernel a compile error, which enforces the "no allocation" rule.
# ``error_model="numpy"`` drops the per-division zero checks (all divisions are guarded).
MIN_GAIN = 1e-7  # relative gain a sweep must bring to be accepted (see _descend)
KEEP_MARGIN = 1e-6  # relative gain a restart must bring to replace the best pose
LM_RANGE = 1e5  # how far the polish's damping may grow above the chain's base damping
SCREEN_SWEEPS = 12  # the short descent a random restart is screened by
POOL = 4  # screened restarts run down in full (the most promising ones)
LIMIT_ACTIVE = 1e-9  # how close to a cone rim or twist limit counts as touching it
SWEEP_GAIN = 1e-3  # a sweep must move the effector by this share of the tolerance (_gains)
POLISH_GAIN = 0.05  # a polish must do more: it costs several sweeps' time
FINISH_NEAR = 30.0  # a descent ending within this many tolerances of an oriented goal ...
FINISH_TURN = 1.0 - math.cos(0.3)  # ... and this turn of it is finished by plain DLS
FINISH_STEPS = 40
NEAR_FACTOR = 2  # restarts × this when every goal lies within the reach sphere
PATIENCE = 6  # basin hops in a row that find nothing better end the hopping
HOPS = 16  # basin hops at most
HOP = 0.1  # basin hopping: kick size, as a share of each DOF's range
POLISH_REST = 8  # sweeps without a polish after a slow sweep's polish did not help
NEWTON_FAR = 30.0  # a position-only polish this many tolerances from the goal is Newton's
NEWTON_TRIES = 12  # fourfold damping increases a Newton step may try
NEWTON_REJECTS = 3  # Newton steps in a row that do not lower the error end the polish
FLIPS = 24  # limit flips tried at most per solve
FLIP_SCREEN = 1.02  # a screened limit flip within this factor of the best error is run down


def _jit_options() -> dict:
    """``_nrt`` is a private numba option: should a numba release drop it, the kernels still
    compile (only the fixed per-call cost comes back) instead of the solver failing to load."""
    options = {"cache": False, "_nrt": False, "error_model": "numpy"}
    try:
        njit(**options)(lambda x: x + 1.0)(1.0)
    except Exception:  # an unknown option is reported differently across numba versions
        options.pop("_nrt")
    return {**options, "cache": True}


_JIT = _jit_options()


@njit(**_JIT, inline="always")
def _rot(ax, ay, az, c, s, M):
    """Rodrigues rotation matrix about the unit axis (ax, ay, az) into the 3x3 ``M``."""
    t = 1.0 - c
    M[0, 0] = c + ax * ax * t
    M[0, 1] = ax * ay * t - az * s
    M[0, 2] = ax * az * t + ay * s
    M[1, 0] = ay * ax * t + az * s
    M[1, 1] = c + ay * ay * t
    M[1, 2] = ay * az * t - ax * s
    M[2, 0] = az * ax * t - ay * s
    M[2, 1] = az * ay * t + ax * s
    M[2, 2] = c + az * az * t


@njit(**_JIT)
def fk_frames(parent, offset, axis, kind, q, R0, p0, R, P, M):
    """R[k], P[k]: rest-relative rotation and pivot position of every DOF frame (one pass in
    topological order). ``M`` is a 3x3 scratch."""
    n = parent.shape[0]
    for k in range(n):
        pa = parent[k]
        Rp = R0 if pa < 0 else R[pa]
        ox = Rp[0, 0] * offset[k, 0] + Rp[0, 1] * offset[k, 1] + Rp[0, 2] * offset[k, 2]
        oy = Rp[1, 0] * offset[k, 0] + Rp[1, 1] * offset[k, 1] + Rp[1, 2] * offset[k, 2]
        oz = Rp[2, 0] * offset[k, 0] + Rp[2, 1] * offset[k, 1] + Rp[2, 2] * offset[k, 2]
        if pa < 0:
            px, py, pz = p0[0], p0[1], p0[2]
        else:
            px, py, pz = P[pa, 0], P[pa, 1], P[pa, 2]
        if kind[k] == 0:
            P[k, 0] = px + ox
            P[k, 1] = py + oy
            P[k, 2] = pz + oz
            _rot(axis[k, 0], axis[k, 1], axis[k, 2], math.cos(q[k]), math.sin(q[k]), M)
            for i in range(3):
                for j in range(3):
                    R[k, i, j] = Rp[i, 0] * M[0, j] + Rp[i, 1] * M[1, j] + Rp[i, 2] * M[2, j]
        else:
            P[k, 0] = px + ox
            P[k, 1] = py + oy
            P[k, 2] = pz + oz
            for i in range(3):
                a = Rp[i, 0] * axis[k, 0] + Rp[i, 1] * axis[k, 1] + Rp[i, 2] * axis[k, 2]
                P[k, i] += a * q[k]
                for j in range(3):
                    R[k, i, j] = Rp[i, j]


@njit(**_JIT, inline="always")
def _interval_step(k1, k2, k3, a, b):
    """(θ, free): maximiser of Welman's g(θ) = k1(1 − cos θ) + k2 cos θ + k3 sin θ
    (eq. 5.15) on [a, b] (a ≤ 0 ≤ b), and whether it is the free maximiser (mod 2π).
    g = k1 + (k2 − k1) cos θ + k3 sin θ, so the free maximiser is atan2(k3, k2 − k1)
    (eq. 5.17 with the right branch); when it lies outside the interval the better end wins
    (g is a shifted cosine: one maximum per turn)."""
    A = k2 - k1
    if A == 0.0 and k3 == 0.0:
        return 0.0, False
    phi = math.atan2(k3, A)
    if b - a >= TWO_PI:
        return phi, True
    # the representative of phi in [a, a + 2π): phi is in [−π, π] and a in (−2π, 0], so a
    # couple of shifts replace a float modulo (fmod is a library call on the hot path)
    shifted = phi
    while shifted < a:
        shifted += TWO_PI
    while shifted - TWO_PI >= a:
        shifted -= TWO_PI
    if shifted <= b:
        return shifted, True
    ga = A * math.cos(a) + k3 * math.sin(a)
    gb = A * math.cos(b) + k3 * math.sin(b)
    return (a if ga > gb else b), False


@njit(**_JIT, inline="always")
def best_angle(k1, k2, k3, a, b):
    """Maximiser of Welman's g on [a, b] (see ``_interval_step``)."""
    return _interval_step(k1, k2, k3, a, b)[0]


@njit(**_JIT)
def _joint_rotation(first, count, axis, q, rev, M, T, out):
    """Relative rotation of a joint's child w.r.t. its parent from its stacked DOFs (in
    document direction: transposed when the chain is driven reversed)."""
    for i in range(3):
        for j in range(3):
            out[i, j] = 1.0 if i == j else 0.0
    for d in range(first, first + count):
        _rot(axis[d, 0], axis[d, 1], axis[d, 2], math.cos(q[d]), math.sin(q[d]), M)
        for i in range(3):
            for j in range(3):
                T[i, j] = out[i, 0] * M[0, j] + out[i, 1] * M[1, j] + out[i, 2] * M[2, j]
        for i in range(3):
            for j in range(3):
                out[i, j] = T[i, j]
    if rev:
        for i in range(3):
            for j in range(i + 1, 3):
                t = out[i, j]
                out[i, j] = out[j, i]
                out[j, i] = t


@njit(**_JIT, inline="always")
def _twist_angle(R, d0, d1, d2):
    """Twist of the rotation R about the unit direction d (swing-twist split): 2 atan2(v · d, w)
    of R's quaternion (w, v), wrapped into (-pi, pi]."""
    w = 0.5 * math.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2]))
    vx = 0.5 * math.copysign(math.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])),
                             R[2, 1] - R[1, 2])
    vy = 0.5 * math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])),
                             R[0, 2] - R[2, 0])
    vz = 0.5 * math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])),
                             R[1, 0] - R[0, 1])
    tw = 2.0 * math.atan2(vx * d0 + vy * d1 + vz * d2, w)
    return tw - TWO_PI if tw > math.pi else tw


@njit(**_JIT)
def joint_admissible(j, q, axis, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir,
                     jrev, M, T, Rj):
    """Cone (swing) and twist limits of joint j (THESIS §4, fig. 7.2) at DOF values q."""
    _joint_rotation(jf[j], jc[j], axis, q, jrev[j] == 1, M, T, Rj)
    d0, d1, d2 = rest_dir[j, 0], rest_dir[j, 1], rest_dir[j, 2]
    if cone_cos[j] > -1.5:
        dot = 0.0
        for i in range(3):
            dot += (Rj[i, 0] * d0 + Rj[i, 1] * d1 + Rj[i, 2] * d2) * cone_axis[j, i]
        if dot < cone_cos[j] - 1e-12:
            return False
    if twist_lo[j] > -math.pi or twist_hi[j] < math.pi:
        tw = _twist_angle(Rj, d0, d1, d2)
        if tw < twist_lo[j] - 1e-12 or tw > twist_hi[j] + 1e-12:
            return False
    return True


@njit(**_JIT)
def _perp_unit(ax, ay, az):
    """A unit vector perpendicular to the unit (ax, ay, az)."""
    if abs(ax) < 0.9:
        px, py, pz = 0.0, az, -ay          # a × x̂
    else:
        px, py, pz = -az, 0.0, ax          # a × ŷ
    nn = math.sqrt(px * px + py * py + pz * pz)
    return px / nn, py / nn, pz / nn


@njit(**_JIT)
def _swing_twist_clamp(j, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, R, M, T):
    """In place: R ← closest admissible rotation by the swing-twist split R = S · Rot(d, τ)
    about the rest direction d (mirrors ``constraints.swing_twist_clamp``): τ clamped to the
    twist range, the turned direction R d moved along its great circle through the cone axis
    onto the rim, S the shortest rotation from d to that direction."""
    d0, d1, d2 = rest_dir[j, 0], rest_dir[j, 1], rest_dir[j, 2]
    tau = min(max(_twist_angle(R, d0, d1, d2), twist_lo[j]), twist_hi[j])
    tx = R[0, 0] * d0 + R[0, 1] * d1 + R[0, 2] * d2
    ty = R[1, 0] * d0 + R[1, 1] * d1 + R[1, 2] * d2
    tz = R[2, 0] * d0 + R[2, 1] * d1 + R[2, 2] * d2
    cc = cone_cos[j]
    cx, cy, cz = cone_axis[j, 0], cone_axis[j, 1], cone_axis[j, 2]
    dot = tx * cx + ty * cy + tz * cz
    if cc > -1.5 and dot < cc:
        px, py, pz = tx - dot * cx, ty - dot * cy, tz - dot * cz
        nn = math.sqrt(px * px + py * py + pz * pz)
        if nn < 1e-12:
            ex, ey, ez = _perp_unit(cx, cy, cz)
            px, py, pz = cy * ez - cz * ey, cz * ex - cx * ez, cx * ey - cy * ex
            nn = math.sqrt(px * px + py * py + pz * pz)
        sn = math.sqrt(max(0.0, 1.0 - cc * cc))
        tx, ty, tz = cc * cx + sn * px / nn, cc * cy + sn * py / nn, cc * cz + sn * pz / nn
    ux, uy, uz = d1 * tz - d2 * ty, d2 * tx - d0 * tz, d0 * ty - d1 * tx
    sin_a = math.sqrt(ux * ux + uy * uy + uz * uz)
    cos_a = min(max(d0 * tx + d1 * ty + d2 * tz, -1.0), 1.0)
    if sin_a < 1e-12:
        if cos_a > 0.0:
            _rot(1.0, 0.0, 0.0, 1.0, 0.0, M)
        else:
            ex, ey, ez = _perp_unit(d0, d1, d2)
            _rot(ex, ey, ez, -1.0, 0.0, M)
    else:
        ang = math.atan2(sin_a, cos_a)
        _rot(ux / sin_a, uy / sin_a, uz / sin_a, math.cos(ang), math.sin(ang), M)
    _rot(d0, d1, d2, math.cos(tau), math.sin(tau), T)
    for i in range(3):
        for k in range(3):
            R[i, k] = M[i, 0] * T[0, k] + M[i, 1] * T[1, k] + M[i, 2] * T[2, k]


@njit(**_JIT)
def _euler_values(j, R, q, axis, lo, hi, jf, jrev, out):
    """Stored DOF values of a 3-DOF joint whose document-direction rotation is R
    (R = Rx(a) Ry(b) Rz(c) in its axes' frame; mirrors ``constraints.euler_values``)."""
    f = jf[j]
    rev = jrev[j] == 1
    b0 = f + 2 if rev else f
    b2 = f if rev else f + 2

    def proj(r, c):
        s = 0.0
        for i in range(3):
            rb = R[i, 0] * axis[c, 0] + R[i, 1] * axis[c, 1] + R[i, 2] * axis[c, 2]
            s += axis[r, i] * rb
        return s
    L02, L12, L22 = proj(b0, b2), proj(f + 1, b2), proj(b2, b2)
    L01, L00 = proj(b0, f + 1), proj(b0, b0)
    bb = math.asin(min(max(L02, -1.0), 1.0))
    aa, cc = math.atan2(-L12, L22), math.atan2(-L01, L00)
    best_v, best_d = 1e300, 1e300
    for sol in range(2):
        s0, s1, s2 = (aa, bb, cc) if sol == 0 else (aa + math.pi, math.pi - bb, cc + math.pi)
        s0 = (s0 + math.pi) % TWO_PI - math.pi
        s1 = (s1 + math.pi) % TWO_PI - math.pi
        s2 = (s2 + math.pi) % TWO_PI - math.pi
        if rev:
            s0, s1, s2 = -s2, -s1, -s0
        viol, dist = 0.0, 0.0
        for i in range(3):
            v = s0 if i == 0 else (s1 if i == 1 else s2)
            viol += max(0.0, lo[f + i] - v) + max(0.0, v - hi[f + i])
            dist += abs(v - q[f + i])
        if viol < best_v or (viol == best_v and dist < best_d):
            best_v, best_d = viol, dist
            out[0], out[1], out[2] = s0, s1, s2
    for i in range(3):
        out[i] = min(max(out[i], lo[f + i]), hi[f + i])


@njit(**_JIT)
def project_joint(j, q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi,
                  rest_dir, jrev, M, T, Rj, qtmp):
    """Pull joint j's DOFs back onto its cone/twist limits (THESIS §4, fig. 7.2). A 3-DOF
    ball joint: swing-twist clamp to the closest admissible rotation, turned back into its
    three angles. Fewer DOFs (or a clamp the per-axis ranges push back out): bisection along
    the straight line from the admissible point nearest rest (0 clamped into the angle
    ranges) to the current values. Returns True if q changed."""
    if cone_cos[j] < -1.5 and twist_lo[j] <= -math.pi and twist_hi[j] >= math.pi:
        return False
    if joint_admissible(j, q, axis, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi,
                        rest_dir, jrev, M, T, Rj):
        return False
    f, c = jf[j], jc[j]
    for d in range(f, f + c):
        qtmp[d - f] = q[d]
    if c == 3:
        # Rj holds the joint's rotation from the admissibility test just above
        _swing_twist_clamp(j, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, Rj, M, T)
        _euler_values(j, Rj, q, axis, lo, hi, jf, jrev, qtmp)
        for d in range(f, f + 3):
            q[d] = qtmp[d - f]
        if joint_admissible(j, q, axis, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi,
                            rest_dir, jrev, M, T, Rj):
            return True
    s_lo, s_hi = 0.0, 1.0
    for _ in range(40):
        s = 0.5 * (s_lo + s_hi)
        for d in range(f, f + c):
            q0 = min(max(0.0, lo[d]), hi[d])
            q[d] = q0 + s * (qtmp[d - f] - q0)
        if joint_admissible(j, q, axis, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi,
                            rest_dir, jrev, M, T, Rj):
            s_lo = s
        else:
            s_hi = s
    for d in range(f, f + c):
        q0 = min(max(0.0, lo[d]), hi[d])
        q[d] = q0 + s_lo * (qtmp[d - f] - q0)
    return True


@njit(**_JIT, inline="always")
def _effector(f, pt, U0, R0, p0, base_origin, pivot_rest, R, P, E, Ue):
    Rf = R0 if f < 0 else R[f]
    for i in range(3):
        if f < 0:
            E[i] = p0[i]
            org = base_origin
        else:
            E[i] = P[f, i]
            org = pivot_rest[f]
        for j in range(3):
            E[i] += Rf[i, j] * (pt[j] - org[j])
    for i in range(3):
        for c in range(3):
            Ue[i, c] = Rf[i, 0] * U0[0, c] + Rf[i, 1] * U0[1, c] + Rf[i, 2] * U0[2, c]


@njit(**_JIT, inline="always")
def _eff_error(E, Ue, G, Ug, wo, parts):
    """e_p + w_o e_o of one effector (eqs. 5.4-5.6). ``parts`` gathers what the stopping test
    needs: parts[0] += e_p; parts[1] = the largest 1 − cos θ over oriented effectors, θ the
    angle between goal and effector frames (trace(Ugᵀ Ue) = 1 + 2 cos θ)."""
    e = (G[0] - E[0]) ** 2 + (G[1] - E[1]) ** 2 + (G[2] - E[2]) ** 2
    parts[0] += e
    if wo > 0.0:
        trace = 0.0
        for c in range(3):  # eq. 5.6
            dot = Ue[0, c] * Ug[0, c] + Ue[1, c] * Ug[1, c] + Ue[2, c] * Ug[2, c]
            trace += dot
            e += wo * (dot - 1.0) * (dot - 1.0)
        miss = 0.5 * (3.0 - trace)
        if miss > parts[1]:
            parts[1] = miss
    return e


@njit(**_JIT, inline="always")
def _converged(parts, tol2, otol):
    """The error test of fig. 5.15, per part: position error below tol² and every oriented
    effector within the angle whose 1 − cos is ``otol``."""
    return parts[0] <= tol2 and parts[1] <= otol


@njit(**_JIT, inline="always")
def _rotate_about(E, Ue, px, py, pz, ax, ay, az, c, s, wo):
    """Rotate the tracked effector point (about pivot p) and axes by the same rotation."""
    t = 1.0 - c
    vx, vy, vz = E[0] - px, E[1] - py, E[2] - pz
    d = ax * vx + ay * vy + az * vz
    E[0] = px + vx * c + (ay * vz - az * vy) * s + ax * d * t
    E[1] = py + vy * c + (az * vx - ax * vz) * s + ay * d * t
    E[2] = pz + vz * c + (ax * vy - ay * vx) * s + az * d * t
    if wo > 0.0:
        for col in range(3):
            vx, vy, vz = Ue[0, col], Ue[1, col], Ue[2, col]
            d = ax * vx + ay * vy + az * vz
            Ue[0, col] = vx * c + (ay * vz - az * vy) * s + ax * d * t
            Ue[1, col] = vy * c + (az * vx - ax * vz) * s + ay * d * t
            Ue[2, col] = vz * c + (ax * vy - ay * vx) * s + az * d * t


@njit(**_JIT)
def ccd_sweep(parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
              cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin,
              R0, p0, q, eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start,
              R, P, M, T, Rj, Rk, qtmp, E, Ue, parts):
    """One CCD sweep per effector, effector side to base (fig. 5.14); returns the summed
    error e = e_p + e_o (eqs. 5.4-5.6) after the sweep (its parts in ``parts``)."""
    total = 0.0
    parts[0] = 0.0
    parts[1] = 0.0
    for m in range(eff_frame.shape[0]):
        fk_frames(parent, offset, axis, kind, q, R0, p0, R, P, M)
        _effector(eff_frame[m], eff_point[m], eff_U0[m], R0, p0, base_origin, pivot_rest,
                  R, P, E, Ue)
        G = goal_p[m]
        Ug = goal_U[m]
        wo = w_o[m]
        for idx in range(path_start[m], path_start[m + 1]):
            k = paths[idx]
            pa = parent[k]
            Rp = R0 if pa < 0 else R[pa]
            ax = Rp[0, 0] * axis[k, 0] + Rp[0, 1] * axis[k, 1] + Rp[0, 2] * axis[k, 2]
            ay = Rp[1, 0] * axis[k, 0] + Rp[1, 1] * axis[k, 1] + Rp[1, 2] * axis[k, 2]
            az = Rp[2, 0] * axis[k, 0] + Rp[2, 1] * axis[k, 1] + Rp[2, 2] * axis[k, 2]
            a = max(lo[k] - q[k], -max_step[k])
            b = min(hi[k] - q[k], max_step[k])
            if kind[k] == 1:  # slider: the 1-DOF optimum is the projection of E→G on a
                d = ax * (G[0] - E[0]) + ay * (G[1] - E[1]) + az * (G[2] - E[2])
                dq = eps[k] * min(max(d, a), b)
                q[k] += dq
                E[0] += ax * dq
                E[1] += ay * dq
                E[2] += az * dq
                continue
            px, py, pz = P[k, 0], P[k, 1], P[k, 2]
            iex, iey, iez = E[0] - px, E[1] - py, E[2] - pz      # P_ie
            igx, igy, igz = G[0] - px, G[1] - py, G[2] - pz      # P_ig
            ne = math.sqrt(iex * iex + iey * iey + iez * iez)
            ng = math.sqrt(igx * igx + igy * igy + igz * igz)
            big = max(ne, ng)
            xi = min(ne, ng) / big if big > 0.0 else 1.0
            wp = 0.5 * (1.0 + xi)                                 # eqs. 5.13, 5.14
            k1 = wp * (igx * ax + igy * ay + igz * az) * (iex * ax + iey * ay + iez * az)
            k2 = wp * (igx * iex + igy * iey + igz * iez)
            cx = iey * igz - iez * igy
            cy = iez * igx - iex * igz
            cz = iex * igy - iey * igx
            k3 = wp * (ax * cx + ay * cy + az * cz)
            if wo > 0.0:
                for col in range(3):                              # eqs. 5.18-5.20
                    ux, uy, uz = Ue[0, col], Ue[1, col], Ue[2, col]
                    gx, gy, gz = Ug[0, col], Ug[1, col], Ug[2, col]
                    k1 += wo * (gx * ax + gy * ay + gz * az) * (ux * ax + uy * ay + uz * az)
                    k2 += wo * (gx * ux + gy * uy + gz * uz)
                    k3 += wo * (ax * (uy * gz - uz * gy) + ay * (uz * gx - ux * gz)
                                + az * (ux * gy - uy * gx))
            th, free = _interval_step(k1, k2, k3, a, b)
            th *= eps[k]                                          # eq. 5.21
            if th != 0.0:
                q[k] += th
                if free and eps[k] == 1.0:
                    # θ = atan2(k3, A): its cosine and sine are A/r and k3/r, no trig needed
                    A = k2 - k1
                    r = math.sqrt(A * A + k3 * k3)
                    _rotate_about(E, Ue, px, py, pz, ax, ay, az, A / r, k3 / r, wo)
                else:
                    _rotate_about(E, Ue, px, py, pz, ax, ay, az, math.cos(th), math.sin(th),
                                  wo)
            j = joint[k]
            if k == jf[j] and (cone_cos[j] > -1.5 or twist_lo[j] > -math.pi
                               or twist_hi[j] < math.pi):
                # constraints of the whole joint before the next joint moves
                _joint_rotation(jf[j], jc[j], axis, q, False, M, T, Rk)
                if project_joint(j, q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo,
                                 twist_hi, rest_dir, jrev, M, T, Rj, qtmp):
                    _joint_rotation(jf[j], jc[j], axis, q, False, M, T, Rj)
                    _reattach(E, Ue, px, py, pz, Rp, Rk, Rj, M, T)
        total += _eff_error(E, Ue, G, Ug, wo, parts)
    return total


@njit(**_JIT)
def _reattach(E, Ue, px, py, pz, Rp, Rold, Rnew, M, T):
    """Move the tracked effector with a joint whose rotation changed from Rold to Rnew:
    world delta = Rp Rnew Rold^T Rp^T about the pivot."""
    for i in range(3):
        for j in range(3):
            M[i, j] = Rnew[i, 0] * Rold[j, 0] + Rnew[i, 1] * Rold[j, 1] + Rnew[i, 2] * Rold[j, 2]
    for i in range(3):
        for j in range(3):
            T[i, j] = Rp[i, 0] * M[0, j] + Rp[i, 1] * M[1, j] + Rp[i, 2] * M[2, j]
    for i in range(3):
        for j in range(3):
            M[i, j] = T[i, 0] * Rp[j, 0] + T[i, 1] * Rp[j, 1] + T[i, 2] * Rp[j, 2]
    vx, vy, vz = E[0] - px, E[1] - py, E[2] - pz
    E[0] = px + M[0, 0] * vx + M[0, 1] * vy + M[0, 2] * vz
    E[1] = py + M[1, 0] * vx + M[1, 1] * vy + M[1, 2] * vz
    E[2] = pz + M[2, 0] * vx + M[2, 1] * vy + M[2, 2] * vz
    for col in range(3):
        vx, vy, vz = Ue[0, col], Ue[1, col], Ue[2, col]
        for i in range(3):
            T[i, col] = M[i, 0] * vx + M[i, 1] * vy + M[i, 2] * vz
    for col in range(3):
        for i in range(3):
            Ue[i, col] = T[i, col]


@njit(**_JIT)
def total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q, eff_frame,
                eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E, Ue, parts):
    """Exact e = e_p + e_o at q (one FK pass), its parts in ``parts``."""
    fk_frames(parent, offset, axis, kind, q, R0, p0, R, P, M)
    total = 0.0
    parts[0] = 0.0
    parts[1] = 0.0
    for m in range(eff_frame.shape[0]):
        _effector(eff_frame[m], eff_point[m], eff_U0[m], R0, p0, base_origin, pivot_rest,
                  R, P, E, Ue)
        total += _eff_error(E, Ue, goal_p[m], goal_U[m], w_o[m], parts)
    return total


@njit(**_JIT)
def _solve_small(A, b, x, n):
    """Gaussian elimination with partial pivoting on the leading n x n block (in place)."""
    for c in range(n):
        piv = c
        for r in range(c + 1, n):
            if abs(A[r, c]) > abs(A[piv, c]):
                piv = r
        if piv != c:
            for k in range(n):
                t = A[c, k]
                A[c, k] = A[piv, k]
                A[piv, k] = t
            t = b[c]
            b[c] = b[piv]
            b[piv] = t
        d = A[c, c]
        if abs(d) < 1e-300:
            d = 1e-300
        for r in range(c + 1, n):
            f = A[r, c] / d
            for k in range(c, n):
                A[r, k] -= f * A[c, k]
            b[r] -= f * b[c]
    for c in range(n - 1, -1, -1):
        s = b[c]
        for k in range(c + 1, n):
            s -= A[c, k] * x[k]
        x[c] = s / (A[c, c] if abs(A[c, c]) > 1e-300 else 1e-300)



@njit(**_JIT)
def _limit_rows(j, q, step, axis, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir,
                jrev, M, T, Rj, cons):
    """The cone and twist limits of joint j that are active at q (its child on the cone's rim,
    its twist at a limit) and that ``step`` would push out: their gradients with respect to
    the joint's own DOFs, as rows of cons[j] (finite differences: only the joint's own
    rotation is involved). Returns how many."""
    f, c = jf[j], jc[j]
    limited_twist = twist_lo[j] > -math.pi or twist_hi[j] < math.pi
    if cone_cos[j] < -1.5 and not limited_twist:
        return 0
    dot0, tw0 = _cone_twist(j, q, axis, jf, jc, cone_axis, rest_dir, jrev, M, T, Rj)
    on_rim = cone_cos[j] > -1.5 and dot0 - cone_cos[j] < LIMIT_ACTIVE
    at_lo = limited_twist and tw0 - twist_lo[j] < LIMIT_ACTIVE
    at_hi = limited_twist and twist_hi[j] - tw0 < LIMIT_ACTIVE
    if not (on_rim or at_lo or at_hi):
        return 0
    h = 1e-6
    out_c, out_t = 0.0, 0.0
    for i in range(c):
        keep = q[f + i]
        q[f + i] = keep + h
        dot1, tw1 = _cone_twist(j, q, axis, jf, jc, cone_axis, rest_dir, jrev, M, T, Rj)
        q[f + i] = keep - h
        dot2, tw2 = _cone_twist(j, q, axis, jf, jc, cone_axis, rest_dir, jrev, M, T, Rj)
        q[f + i] = keep
        cons[j, 0, i] = (dot1 - dot2) / (2.0 * h)
        dt = tw1 - tw2
        if dt > math.pi:
            dt -= TWO_PI
        elif dt < -math.pi:
            dt += TWO_PI
        cons[j, 1, i] = dt / (2.0 * h)
        out_c += cons[j, 0, i] * step[f + i]
        out_t += cons[j, 1, i] * step[f + i]
    count = 0
    if on_rim and out_c < 0.0:
        count += 1
    if (at_lo and out_t < 0.0) or (at_hi and out_t > 0.0):
        if count == 0:
            for i in range(c):
                cons[j, 0, i] = cons[j, 1, i]
        count += 1
    return count


@njit(**_JIT)
def _cone_twist(j, q, axis, jf, jc, cone_axis, rest_dir, jrev, M, T, Rj):
    """(cos of the child's angle to the cone axis, twist) of joint j at q."""
    _joint_rotation(jf[j], jc[j], axis, q, jrev[j] == 1, M, T, Rj)
    d0, d1, d2 = rest_dir[j, 0], rest_dir[j, 1], rest_dir[j, 2]
    dot = 0.0
    for i in range(3):
        dot += (Rj[i, 0] * d0 + Rj[i, 1] * d1 + Rj[i, 2] * d2) * cone_axis[j, i]
    return dot, _twist_angle(Rj, d0, d1, d2)


@njit(**_JIT)
def _tangent_columns(J, rows, f, c, cons_j, count):
    """Project joint columns J[:, f:f+c] onto the null space of its ``count`` constraint
    rows (Gram–Schmidt first), so the step slides along the limits it touches."""
    for a in range(count):
        for b in range(a):
            dot = 0.0
            for i in range(c):
                dot += cons_j[a, i] * cons_j[b, i]
            for i in range(c):
                cons_j[a, i] -= dot * cons_j[b, i]
        nrm = 0.0
        for i in range(c):
            nrm += cons_j[a, i] * cons_j[a, i]
        nrm = math.sqrt(nrm)
        for i in range(c):
            cons_j[a, i] = cons_j[a, i] / nrm if nrm > 1e-12 else 0.0
    for r in range(rows):
        for a in range(count):
            dot = 0.0
            for i in range(c):
                dot += J[r, f + i] * cons_j[a, i]
            for i in range(c):
                J[r, f + i] -= dot * cons_j[a, i]


@njit(cache=True)
def _limits_bind(q, step, lo, hi, active, ncons, axis, jf, jc, cone_axis, cone_cos, twist_lo,
                 twist_hi, rest_dir, jrev, M, T, Rj, cons):
    """One round of the active set: a range end the step pushes against leaves the set, and
    each joint's cone / twist rows the step would break are written (``ncons``). True when
    anything changed, so the step is solved again with them."""
    changed = False
    for k in range(q.shape[0]):
        if active[k] == 1 and ((q[k] >= hi[k] and step[k] > 0.0)
                               or (q[k] <= lo[k] and step[k] < 0.0)):
            active[k] = 0
            changed = True
    for j in range(jf.shape[0]):
        ncons[j] = _limit_rows(j, q, step, axis, jf, jc, cone_axis, cone_cos, twist_lo,
                               twist_hi, rest_dir, jrev, M, T, Rj, cons)
        changed = changed or ncons[j] > 0
    return changed


@njit(cache=True)
def _take_step(q, step, lo, hi, max_step, active, axis, jf, jc, cone_axis, cone_cos, twist_lo,
               twist_hi, rest_dir, jrev, M, T, Rj, qtmp):
    """Apply the step to the free coordinates (each within its MAXSTEP and range), then
    project every joint back inside its cone and twist limits."""
    for k in range(q.shape[0]):
        if active[k] == 1:
            dq = min(max(step[k], -max_step[k]), max_step[k])
            q[k] = min(max(q[k] + dq, lo[k]), hi[k])
    _project_all(q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir,
                 jrev, M, T, Rj, qtmp)


@njit(**_JIT)
def dls_step(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc, cone_axis,
             cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q, eff_frame,
             eff_point, eff_U0, goal_p, goal_U, w_o, damping, clamp, R, P, M, T, Rj, E, Ue, J,
             A, rhs, y, active, mask, qtmp, step, cons, ncons):
    """One damped-least-squares step (Buss & Kim): Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e over the rows
    of all effectors — three position rows each, plus three orientation rows for an effector
    with w_o > 0 (error ½ Σ_j u_je × u_jg, columns a_k, both scaled by √w_o so the step
    weighs position against orientation as e does, eqs. 5.4-5.6). Each effector's error is
    clamped to length ``clamp``. Limits as an active set: if the step would push a DOF
    pinned at a range end outward, its column is removed, and if it would push a joint
    sitting on its cone's rim or at a twist limit outward, the joint's columns are projected
    onto the limits' tangent (``_limit_rows``, ``_tangent_columns``) — so the step slides
    along the limit instead of being clamped back to where it was — and the step is solved
    again. Δq is clamped to max_step and q to its ranges; then every joint is projected
    onto its cone and twist limits, exactly as the CCD sweep does. Geometric Jacobian columns
    a × (E − P_k) (eq. 4.7); only DOFs with ``mask`` = 1 move."""
    n = parent.shape[0]
    nm = eff_frame.shape[0]
    fk_frames(parent, offset, axis, kind, q, R0, p0, R, P, M)
    for c in range(n):
        active[c] = mask[c]
    for j in range(jf.shape[0]):
        ncons[j] = 0
    rows = 0
    for m in range(nm):
        rows += 6 if w_o[m] > 0.0 else 3
    for rnd in range(2):
        _dls_rows(parent, axis, kind, pivot_rest, base_origin, R0, p0, eff_frame, eff_point,
                  eff_U0, goal_p, goal_U, w_o, clamp, R, P, E, Ue, J, rhs, active, rows)
        for j in range(jf.shape[0]):
            if ncons[j] > 0:
                _tangent_columns(J, rows, jf[j], jc[j], cons[j], ncons[j])
        lam2 = damping * damping
        for r in range(rows):
            for c in range(rows):
                s = lam2 if r == c else 0.0
                for k in range(n):
                    s += J[r, k] * J[c, k]
                A[r, c] = s
        for r in range(rows):
            y[r] = rhs[r]
        _solve_small(A, y, rhs, rows)  # rhs now holds (J Jᵀ + λ²I)⁻¹ e
        for k in range(n):
            dq = 0.0
            if active[k] == 1:
                for r in range(rows):
                    dq += J[r, k] * rhs[r]
            step[k] = dq
        if rnd == 1:
            break
        if not _limits_bind(q, step, lo, hi, active, ncons, axis, jf, jc, cone_axis, cone_cos,
                            twist_lo, twist_hi, rest_dir, jrev, M, T, Rj, cons):
            break
    _take_step(q, step, lo, hi, max_step, active, axis, jf, jc, cone_axis, cone_cos, twist_lo,
               twist_hi, rest_dir, jrev, M, T, Rj, qtmp)


@njit(**_JIT)
def _dls_rows(parent, axis, kind, pivot_rest, base_origin, R0, p0, eff_frame, eff_point,
              eff_U0, goal_p, goal_U, w_o, clamp, R, P, E, Ue, J, rhs, active, rows):
    """The stacked DLS system at the current frames: Jacobian rows (active DOFs only) and
    the clamped errors (see ``dls_step``)."""
    n = parent.shape[0]
    for r in range(rows):
        for c in range(n):
            J[r, c] = 0.0
    r0 = 0
    for m in range(eff_frame.shape[0]):
        f = eff_frame[m]
        _effector(f, eff_point[m], eff_U0[m], R0, p0, base_origin, pivot_rest, R, P, E, Ue)
        ex, ey, ez = E[0], E[1], E[2]
        gx, gy, gz = goal_p[m, 0] - ex, goal_p[m, 1] - ey, goal_p[m, 2] - ez
        nrm = math.sqrt(gx * gx + gy * gy + gz * gz)
        if nrm > clamp:
            gx, gy, gz = gx * clamp / nrm, gy * clamp / nrm, gz * clamp / nrm
        rhs[r0], rhs[r0 + 1], rhs[r0 + 2] = gx, gy, gz
        oriented = w_o[m] > 0.0
        sw = math.sqrt(w_o[m]) if oriented else 0.0
        if oriented:
            wx, wy, wz = 0.0, 0.0, 0.0
            for col in range(3):
                ux, uy, uz = Ue[0, col], Ue[1, col], Ue[2, col]
                vx, vy, vz = goal_U[m, 0, col], goal_U[m, 1, col], goal_U[m, 2, col]
                wx += 0.5 * (uy * vz - uz * vy)
                wy += 0.5 * (uz * vx - ux * vz)
                wz += 0.5 * (ux * vy - uy * vx)
            wx, wy, wz = sw * wx, sw * wy, sw * wz
            nrm = math.sqrt(wx * wx + wy * wy + wz * wz)
            if nrm > clamp:
                wx, wy, wz = wx * clamp / nrm, wy * clamp / nrm, wz * clamp / nrm
            rhs[r0 + 3], rhs[r0 + 4], rhs[r0 + 5] = wx, wy, wz
        k = f
        while k >= 0:
            if active[k] == 1:
                pa = parent[k]
                Rp = R0 if pa < 0 else R[pa]
                ax = Rp[0, 0] * axis[k, 0] + Rp[0, 1] * axis[k, 1] + Rp[0, 2] * axis[k, 2]
                ay = Rp[1, 0] * axis[k, 0] + Rp[1, 1] * axis[k, 1] + Rp[1, 2] * axis[k, 2]
                az = Rp[2, 0] * axis[k, 0] + Rp[2, 1] * axis[k, 1] + Rp[2, 2] * axis[k, 2]
                if kind[k] == 1:
                    J[r0, k], J[r0 + 1, k], J[r0 + 2, k] = ax, ay, az
                else:
                    vx, vy, vz = ex - P[k, 0], ey - P[k, 1], ez - P[k, 2]
                    J[r0, k] = ay * vz - az * vy
                    J[r0 + 1, k] = az * vx - ax * vz
                    J[r0 + 2, k] = ax * vy - ay * vx
                    if oriented:
                        J[r0 + 3, k], J[r0 + 4, k], J[r0 + 5, k] = sw * ax, sw * ay, sw * az
            k = parent[k]
        r0 += 6 if oriented else 3


@njit(**_JIT)
def _project_all(q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir,
                 jrev, M, T, Rj, qtmp):
    """Cone/twist limits of every joint (after moves that are not CCD steps)."""
    for j in range(jf.shape[0]):
        project_joint(j, q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi,
                      rest_dir, jrev, M, T, Rj, qtmp)


@njit(**_JIT)
def base_pose(base, base_origin, R0, p0):
    """(R0, p0) of the base element from its 4x4 rest-relative transform: rotation, and the
    world position of the base frame's rest pivot (mirrors ``fk.base_frame``)."""
    for i in range(3):
        p0[i] = base[i, 3]
        for j in range(3):
            R0[i, j] = base[i, j]
            p0[i] += base[i, j] * base_origin[j]


@njit(**_JIT)
def _prepare(base, base_origin, R0, p0, q, lo, hi, paths, mask, axis, jf, jc, cone_axis,
             cone_cos, twist_lo, twist_hi, rest_dir, jrev, M, T, Rj, qtmp):
    """Before a solve: the base pose, the start pose within every limit (a warm start may
    come from an older rig state), and the mask of the DOFs the effectors' paths may move."""
    base_pose(base, base_origin, R0, p0)
    for k in range(q.shape[0]):
        q[k] = min(max(q[k], lo[k]), hi[k])
        mask[k] = 0
    for idx in range(paths.shape[0]):
        mask[paths[idx]] = 1
    _project_all(q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir,
                 jrev, M, T, Rj, qtmp)


@njit(**_JIT)
def _newton_system(parent, axis, kind, pivot_rest, base_origin, R0, p0, eff_frame, eff_point,
                   eff_U0, goal_p, R, P, E, Ue, H, active):
    """The Newton system of f = ½ Σ ||G − E||² at the current frames, in ``H`` (n, n + 9):
    H[:, :n] = ∇²f = Σ (JᵀJ − Σ_c e_c ∇²E_c), H[:, n] = −∇f = Σ Jᵀe, with e = G − E, over
    the active DOFs; columns n + 2.. hold each DOF's world axis a_k and Jacobian column J_k
    (column n + 1 is scratch; H[0, n + 8] keeps the damping between polishes, ``_polish``).
    For a serial path the second derivatives are closed form: rotating about DOF i (an
    ancestor of j, or j itself) turns the column J_j with everything after it, so
    ∂J_j/∂q_i = a_i × J_j (0 for a slider i). Beyond reach the e-term is what Gauss–Newton
    and DLS leave out — and why they only creep there (the residual never vanishes)."""
    n = parent.shape[0]
    for i in range(n):
        for c in range(n + 1):
            H[i, c] = 0.0
    for m in range(eff_frame.shape[0]):
        f = eff_frame[m]
        _effector(f, eff_point[m], eff_U0[m], R0, p0, base_origin, pivot_rest, R, P, E, Ue)
        ex, ey, ez = goal_p[m, 0] - E[0], goal_p[m, 1] - E[1], goal_p[m, 2] - E[2]
        k = f
        while k >= 0:
            if active[k] == 1:
                pa = parent[k]
                Rp = R0 if pa < 0 else R[pa]
                ax = Rp[0, 0] * axis[k, 0] + Rp[0, 1] * axis[k, 1] + Rp[0, 2] * axis[k, 2]
                ay = Rp[1, 0] * axis[k, 0] + Rp[1, 1] * axis[k, 1] + Rp[1, 2] * axis[k, 2]
                az = Rp[2, 0] * axis[k, 0] + Rp[2, 1] * axis[k, 1] + Rp[2, 2] * axis[k, 2]
                H[k, n + 2], H[k, n + 3], H[k, n + 4] = ax, ay, az
                if kind[k] == 1:
                    jx, jy, jz = ax, ay, az
                else:
                    vx, vy, vz = E[0] - P[k, 0], E[1] - P[k, 1], E[2] - P[k, 2]
                    jx, jy, jz = ay * vz - az * vy, az * vx - ax * vz, ax * vy - ay * vx
                H[k, n + 5], H[k, n + 6], H[k, n + 7] = jx, jy, jz
                H[k, n] += jx * ex + jy * ey + jz * ez
            k = parent[k]
        # pairs (i ancestor-or-self of j) on this effector's path
        j = f
        while j >= 0:
            if active[j] == 1:
                jx, jy, jz = H[j, n + 5], H[j, n + 6], H[j, n + 7]
                # e · (a_i × J_j) = a_i · (J_j × e)
                cx, cy, cz = jy * ez - jz * ey, jz * ex - jx * ez, jx * ey - jy * ex
                i = j
                while i >= 0:
                    if active[i] == 1:
                        h = H[i, n + 5] * jx + H[i, n + 6] * jy + H[i, n + 7] * jz
                        if kind[i] == 0:
                            h -= H[i, n + 2] * cx + H[i, n + 3] * cy + H[i, n + 4] * cz
                        H[i, j] += h
                    i = parent[i]
            j = parent[j]
    for i in range(n):  # the pairs filled H[i, j] with i ≤ j (ancestors first)
        for j in range(i + 1, n):
            H[j, i] = H[i, j]


@njit(**_JIT)
def _project_system(H, n, f, c, cons_j, count):
    """H[:, :n] ← P H P and H[:, n] ← P (−∇f) with P the projector off the ``count``
    constraint rows of one joint (on its DOFs f..f+c; orthonormalized first), so the step
    slides along the limits it touches: P H P + μI has the rows' directions as eigenvectors
    with a zero right-hand side there, so the step has no part along them."""
    _tangent_columns(H, 0, f, c, cons_j, count)  # Gram–Schmidt of the rows only
    for a in range(count):
        s = 0.0
        for r in range(n):  # v = H ĉ, its column n + 1
            v = 0.0
            for i in range(c):
                v += H[r, f + i] * cons_j[a, i]
            H[r, n + 1] = v
        for i in range(c):
            s += cons_j[a, i] * H[f + i, n + 1]
        for r in range(n):
            for i in range(c):
                H[r, f + i] -= H[r, n + 1] * cons_j[a, i]
        for r in range(n):  # symmetric half, then the ĉ ĉᵀ term
            for i in range(c):
                H[f + i, r] -= cons_j[a, i] * H[r, n + 1]
        for i in range(c):
            for i2 in range(c):
                H[f + i, f + i2] += s * cons_j[a, i] * cons_j[a, i2]
        g = 0.0
        for i in range(c):
            g += cons_j[a, i] * H[f + i, n]
        for i in range(c):
            H[f + i, n] -= g * cons_j[a, i]


@njit(**_JIT)
def _cholesky_solve(H, n, mu, x):
    """x = (H[:, :n] + μI)⁻¹ H[:, n] by Cholesky in place (lower triangle, the matrix read
    from the upper one); False when the damped matrix is not positive definite (a direction
    of negative curvature) — then H is restored for another μ (its diagonal was kept in
    column n + 1)."""
    for j in range(n):
        H[j, n + 1] = H[j, j]
    for j in range(n):
        s = H[j, n + 1] + mu
        for k in range(j):
            s -= H[j, k] * H[j, k]
        if not s > 0.0:
            for i in range(n):
                H[i, i] = H[i, n + 1]
                for k in range(i):
                    H[i, k] = H[k, i]
            return False
        d = math.sqrt(s)
        H[j, j] = d
        for i in range(j + 1, n):
            t = H[j, i]  # the upper triangle still holds the matrix
            for k in range(j):
                t -= H[i, k] * H[j, k]
            H[i, j] = t / d
    for i in range(n):
        t = H[i, n]
        for k in range(i):
            t -= H[i, k] * x[k]
        x[i] = t / H[i, i]
    for i in range(n - 1, -1, -1):
        t = x[i]
        for k in range(i + 1, n):
            t -= H[k, i] * x[k]
        x[i] = t / H[i, i]
    return True


@njit(**_JIT)
def newton_step(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc, cone_axis,
                cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q,
                eff_frame, eff_point, eff_U0, goal_p, mu, R, P, M, T, Rj, E, Ue, active, mask,
                qtmp, step, cons, ncons, H):
    """One damped Newton step on the position error f = ½ Σ ||G − E||² with the full
    Hessian (``_newton_system``): (∇²f + μI) Δq = −∇f, under the same limits and active set
    as ``dls_step`` (DOFs pinned at a range end and pushed outward drop out; joints on a cone
    rim or twist limit step along its tangent, ``_project_system``), then clamped to max_step
    and the ranges and projected onto the cones and twist limits. For goals out of reach,
    where the residual stays and Gauss–Newton's model is poor: Newton converges to the
    closest attainable pose in a few steps where CCD and DLS creep. μ ≤ 0 starts from
    1e-3 of the Hessian's largest diagonal entry; μ grows fourfold until H + μI is positive
    definite (up to ``NEWTON_TRIES`` times). Returns the μ used, or −1 (q unchanged) when
    none was found."""
    n = parent.shape[0]
    fk_frames(parent, offset, axis, kind, q, R0, p0, R, P, M)
    for c in range(n):
        active[c] = mask[c]
    for j in range(jf.shape[0]):
        ncons[j] = 0
    for rnd in range(2):
        _newton_system(parent, axis, kind, pivot_rest, base_origin, R0, p0, eff_frame,
                       eff_point, eff_U0, goal_p, R, P, E, Ue, H, active)
        for j in range(jf.shape[0]):
            if ncons[j] > 0:
                _project_system(H, n, jf[j], jc[j], cons[j], ncons[j])
        if mu <= 0.0:
            top = 0.0
            for k in range(n):
                top = max(top, H[k, k])
            mu = max(1e-3 * top, 1e-300)
        tries = 0
        while not _cholesky_solve(H, n, mu, step):
            tries += 1
            if tries >= NEWTON_TRIES:
                return -1.0
            mu *= 4.0
        for k in range(n):
            if active[k] == 0:
                step[k] = 0.0
        if rnd == 1:
            break
        if not _limits_bind(q, step, lo, hi, active, ncons, axis, jf, jc, cone_axis, cone_cos,
                            twist_lo, twist_hi, rest_dir, jrev, M, T, Rj, cons):
            break
    _take_step(q, step, lo, hi, max_step, active, axis, jf, jc, cone_axis, cone_cos, twist_lo,
               twist_hi, rest_dir, jrev, M, T, Rj, qtmp)
    return mu


@njit(**_JIT)
def _polish(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc, cone_axis,
            cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q, eff_frame,
            eff_point, eff_U0, goal_p, goal_U, w_o, iters, damping, e, tol2, R, P, M, T, Rj, E,
            Ue, J, A, rhs, y, active, mask, qtmp, parts, trial, step, cons, ncons, H):
    """Levenberg–Marquardt on the limited DLS step, from q with error e: up to ``iters``
    steps, each kept only if it lowers the exact error; the damping shrinks after a kept step
    (down to ``damping``) and grows after a rejected one. Near the goal that is Gauss–Newton;
    against the limits, or with the goal out of reach, it turns into short steps along the
    gradient that still descend — where single-axis CCD steps are stuck. Returns the error
    at q (the best pose met); ``parts`` are q's."""
    lam = damping
    fresh = True
    # far from a position-only goal (out of reach, most often) the step is Newton's with the
    # full Hessian; near it, or with an orientation goal, the DLS step (Gauss–Newton)
    newton = e > NEWTON_FAR * NEWTON_FAR * tol2
    n = q.shape[0]
    # Newton's damping starts where the last Newton polish of this solve left it (the first
    # step of a solve chooses it, ``newton_step``): it then seldom needs raising
    mu, mu_first = H[0, n + 8], -1.0
    rejected = 0
    for m in range(w_o.shape[0]):
        newton = newton and w_o[m] == 0.0
    for _ in range(iters):
        for k in range(q.shape[0]):
            trial[k] = q[k]
        if newton:
            mu = newton_step(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc,
                             cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev,
                             base_origin, R0, p0, q, eff_frame, eff_point, eff_U0, goal_p, mu,
                             R, P, M, T, Rj, E, Ue, active, mask, qtmp, step, cons, ncons, H)
            if mu < 0.0:  # no damping makes the Hessian positive definite: done
                break
            if mu_first < 0.0:
                mu_first = mu
        else:
            dls_step(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc,
                     cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0,
                     p0, q, eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, lam, 1e300, R,
                     P, M, T, Rj, E, Ue, J, A, rhs, y, active, mask, qtmp, step, cons, ncons)
        e_new = total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q,
                            eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E, Ue,
                            parts)
        if e_new < e:
            small = not _gains(e_new, e, tol2, POLISH_GAIN)
            e = e_new
            lam = max(0.3 * lam, damping)
            mu *= 0.3
            rejected = 0
            fresh = True
            if small:  # creeping: more of it is not worth its time
                break
        else:
            for k in range(q.shape[0]):
                q[k] = trial[k]
            fresh = False
            lam *= 4.0
            mu *= 4.0
            rejected += 1
            if lam > LM_RANGE * damping or (newton and rejected >= NEWTON_REJECTS):
                break  # (Newton failing again and again: the pose is a local best)
    if newton and mu_first > 0.0:
        H[0, n + 8] = mu
    if not fresh:  # the parts are the rejected step's
        e = total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q,
                        eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E, Ue,
                        parts)
    return e


@njit(**_JIT, inline="always")
def _gains(e, e_best, tol2, share):
    """Whether a new error e is a real gain over e_best: by more than a tiny fraction of it
    (rounding-level gains are no progress), and — for a goal out of reach, where CCD and
    the polish creep on by ever smaller steps — by more than the error of a distance change
    of ``share`` × the tolerance (e = d², so Δe ≈ 2 d Δd)."""
    return e < e_best * (1.0 - MIN_GAIN) and e_best - e > 2.0 * share * math.sqrt(
        tol2 * e_best)


@njit(**_JIT, inline="always")
def _recorded(e_run, e_global, own):
    """What the history shows during a restart's descent: the best accepted error, which the
    restart only lowers once it is clearly better (the acceptance rule of ``ccd_solve``); a
    screening descent (``own`` False) never does — its pose is only a candidate."""
    return e_run if own and e_run < e_global * (1.0 - KEEP_MARGIN) else e_global


@njit(**_JIT)
def _descend(parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
             cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q,
             eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start, tol2, otol,
             budget, polish_iters, polish_damping, hist_off, e_global, own, R, P, M, T, Rj, Rk,
             qtmp, E, Ue, best, J, A, rhs, y, active, history, mask, parts, trial, step, cons,
             ncons, H):
    """One descent from q: the error-test loop of fig. 5.15 around ``ccd_sweep`` — sweep while
    the error is above the tolerances and still falling; a sweep that does not lower the
    error is rejected (the best pose is kept), so the accepted error never grows. A slow sweep
    (gaining less than 3/4) is followed by a few DLS polish steps (``_polish``; after one
    that fails to help, CCD goes on alone for a few sweeps), a stall by a longer polish of all
    effectors together; either is kept only if it helps, and the descent ends when neither a
    sweep nor a polish gains. Ends with q at the
    best pose; returns (sweeps, its exact error, converged). history[hist_off + s] = the
    accepted error after sweep s (``_recorded``: ``e_global`` is the best of earlier
    descents)."""
    n = q.shape[0]
    e_best = total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q,
                         eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E, Ue,
                         parts)
    conv = _converged(parts, tol2, otol)
    for k in range(n):
        best[k] = q[k]
    sweeps = 0
    rest = 0  # sweeps left before a slow sweep is polished again (after a polish failed)
    # (the history bounds every descent too: nothing is ever written past its end)
    budget = min(budget, history.shape[0] - hist_off)
    while sweeps < budget and not conv:
        e = ccd_sweep(parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint,
                      jf, jc, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev,
                      base_origin, R0, p0, q, eff_frame, eff_point, eff_U0, goal_p, goal_U,
                      w_o, paths, path_start, R, P, M, T, Rj, Rk, qtmp, E, Ue, parts)
        sweeps += 1
        # a sweep counts only if it gains (``_gains``): a goal held against the limits then
        # leaves the pose bit-for-bit still instead of creeping on frame after frame
        if _gains(e, e_best, tol2, SWEEP_GAIN):
            slow = e > 0.25 * e_best
            e_best = e
            conv = _converged(parts, tol2, otol)
            for k in range(n):
                best[k] = q[k]
            rest = max(rest - 1, 0)
            if slow and polish_iters > 0 and rest == 0 and not conv:
                e = _polish(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc,
                            cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev,
                            base_origin, R0, p0, q, eff_frame, eff_point, eff_U0, goal_p,
                            goal_U, w_o, polish_iters, polish_damping, e_best, tol2, R, P, M,
                            T, Rj, E, Ue, J, A, rhs, y, active, mask, qtmp, parts, trial, step,
                            cons, ncons, H)
                if _gains(e, e_best, tol2, POLISH_GAIN):
                    e_best = e
                    conv = _converged(parts, tol2, otol)
                    for k in range(n):
                        best[k] = q[k]
                else:  # (out of reach, say): CCD alone for a while
                    rest = POLISH_REST
                    for k in range(n):
                        q[k] = best[k]
            history[hist_off + sweeps - 1] = _recorded(e_best, e_global, own)
            continue
        history[hist_off + sweeps - 1] = _recorded(e_best, e_global, own)
        for k in range(n):
            q[k] = best[k]
        if polish_iters > 0:
            # a stall (several effectors pulling against each other, a limit, an orientation
            # CCD approaches only slowly): a longer DLS polish; the descent ends only when
            # neither a sweep nor the polish gains any more
            e = _polish(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc,
                        cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin,
                        R0, p0, q, eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o,
                        8 * polish_iters, polish_damping, e_best, tol2, R, P, M, T, Rj, E, Ue,
                        J, A, rhs, y, active, mask, qtmp, parts, trial, step, cons, ncons, H)
            if _gains(e, e_best, tol2, POLISH_GAIN):
                e_best = e
                conv = _converged(parts, tol2, otol)
                for k in range(n):
                    best[k] = q[k]
                history[hist_off + sweeps - 1] = _recorded(e_best, e_global, own)
                continue
            for k in range(n):
                q[k] = best[k]
        break
    for k in range(n):
        q[k] = best[k]
    # the sweep tracks the effector incrementally; the exact error of the pose decides
    e_best = total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q,
                         eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E, Ue,
                         parts)
    conv = _converged(parts, tol2, otol)
    if not conv and polish_iters > 0 and parts[0] < FINISH_NEAR * FINISH_NEAR * tol2 and \
            0.0 < parts[1] < FINISH_TURN:
        # just short of the goal with an orientation: e weighs the last degrees of turn only
        # to the fourth order (eq. 5.6), so no step that lowers it is left; plain DLS, which
        # models them to the second, finishes (kept only if it meets the tolerances)
        for k in range(n):
            trial[k] = q[k]
        for _ in range(FINISH_STEPS):
            dls_step(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc,
                     cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0,
                     p0, q, eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, polish_damping,
                     1e300, R, P, M, T, Rj, E, Ue, J, A, rhs, y, active, mask, qtmp, step, cons,
                     ncons)
            e = total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q,
                            eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E, Ue,
                            parts)
            if _converged(parts, tol2, otol):
                return sweeps, e, True
        for k in range(n):
            q[k] = trial[k]
        e_best = total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q,
                             eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E,
                             Ue, parts)
    return sweeps, e_best, conv


@njit(**_JIT)
def _next_random(state):
    """xorshift64: the next state and a uniform number in [0, 1)."""
    state ^= state << np.uint64(13)
    state ^= state >> np.uint64(7)
    state ^= state << np.uint64(17)
    return state, float(state >> np.uint64(11)) / float(np.uint64(1) << np.uint64(53))


@njit(**_JIT)
def _pool_insert(pool, pool_e, q, e):
    """Keep q among the pool's poses if it is better than the worst one there."""
    worst = 0
    for i in range(pool_e.shape[0]):
        if pool_e[i] > pool_e[worst]:
            worst = i
    if e < pool_e[worst]:
        pool_e[worst] = e
        for k in range(q.shape[0]):
            pool[worst, k] = q[k]


@njit(**_JIT)
def _pool_best(pool_e):
    """Index of the pool's best pose, -1 when it is empty."""
    best = -1
    for i in range(pool_e.shape[0]):
        if pool_e[i] < 1e299 and (best < 0 or pool_e[i] < pool_e[best]):
            best = i
    return best


@njit(**_JIT)
def _flip(f, cnt, j, qbest, q, kind, lo, hi, axis, jf, jc, cone_axis, cone_cos, rest_dir, jrev,
          M, T, Rj):
    """q = qbest with joint j flipped (see ``ccd_solve``): a 1-DOF hinge at a range end moved
    to the other end, a joint on its cone's rim mirrored (its DOFs negated, the rotation
    turned back through rest). False when the joint is at neither (nothing to flip)."""
    for k in range(q.shape[0]):
        q[k] = qbest[k]
    if cnt == 1 and kind[f] == 0 and hi[f] - lo[f] < TWO_PI:
        if qbest[f] - lo[f] < LIMIT_ACTIVE:
            q[f] = hi[f]
            return True
        if hi[f] - qbest[f] < LIMIT_ACTIVE:
            q[f] = lo[f]
            return True
        return False
    if cone_cos[j] < -1.5:
        return False
    _joint_rotation(jf[j], jc[j], axis, qbest, jrev[j] == 1, M, T, Rj)
    dot = 0.0
    for i in range(3):
        dot += (Rj[i, 0] * rest_dir[j, 0] + Rj[i, 1] * rest_dir[j, 1]
                + Rj[i, 2] * rest_dir[j, 2]) * cone_axis[j, i]
    if dot - cone_cos[j] > 1e-6:
        return False
    for k in range(f, f + cnt):
        q[k] = min(max(-qbest[k], lo[k]), hi[k])
    return True


@njit(**_JIT)
def ccd_solve(parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
              cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, base, q,
              eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start,
              tol2, otol, max_sweeps, polish_iters, polish_damping, restarts, seed, reach,
              R0, p0, R, P, M, T, Rj, Rk, qtmp, E, Ue, best, gbest, start, J, A, rhs, y,
              active, history, mask, parts, trial, pool, pool_e, step, cons, ncons, H):
    """CCD from the start pose q (the base at the 4x4 ``base``), then — unless it converged
    — keep-best restarts: the rest pose, run down by ``_descend``; then ``restarts`` seeded
    random poses within the limits, each screened by a short descent, the ``POOL`` most
    promising of them run down in full; a restart is kept only if it ends clearly better
    (or converged). A goal out of reach thus gets the best pose the restarts find rather than
    the first local best, a stall gets a fresh start, and a warm start is never worse than a
    cold one: it runs the cold start's own candidates as well (the same rest pose and the
    same seeded poses).
    Only the effectors' path DOFs are moved or restarted. ``restarts = 0`` (a held goal) runs
    the one descent; with every goal within ``reach`` of the base pivot there are
    ``NEAR_FACTOR`` times as many (such a goal may well be reachable, and the restarts end as
    soon as one reaches it). Returns (sweeps, error); history[s] = best error after sweep s."""
    n = q.shape[0]
    _prepare(base, base_origin, R0, p0, q, lo, hi, paths, mask, axis, jf, jc, cone_axis,
             cone_cos, twist_lo, twist_hi, rest_dir, jrev, M, T, Rj, qtmp)
    H[0, n + 8] = 0.0  # the Newton polish's damping: chosen afresh per solve
    for k in range(n):
        start[k] = q[k]
    # goals within the reach sphere about the base may be reachable: a stall there is worth
    # more restarts (they end as soon as one reaches), a goal beyond it never converges
    for m in range(goal_p.shape[0]):
        dx, dy, dz = goal_p[m, 0] - p0[0], goal_p[m, 1] - p0[1], goal_p[m, 2] - p0[2]
        if dx * dx + dy * dy + dz * dz > reach * reach:
            break
    else:
        restarts *= NEAR_FACTOR
    sweeps, e_best, conv = _descend(
        parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
        cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q,
        eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start, tol2, otol,
        max_sweeps, polish_iters, polish_damping, 0, 1e300, True, R, P, M, T, Rj, Rk, qtmp, E, Ue,
        best, J, A, rhs, y, active, history, mask, parts, trial, step, cons, ncons, H)
    for k in range(n):
        gbest[k] = q[k]
    state = np.uint64(seed) * np.uint64(2654435761) + np.uint64(88172645463325252)
    for i in range(pool_e.shape[0]):
        pool_e[i] = 1e300
    r = 0
    while restarts > 0 and not conv and r <= restarts:
        # a random pose: uniform in the ranges, drawn toward rest by a random factor so the
        # poses do not all end up on the cone rims once projected
        state, shrink = _next_random(state)
        shrink = 0.2 + 0.8 * shrink
        for k in range(n):
            if mask[k] == 0:
                q[k] = start[k]  # DOFs no effector depends on stay where they were
            elif r == 0:  # the cold start: rest, clamped into the ranges
                q[k] = min(max(0.0, lo[k]), hi[k])
            else:
                a, b = lo[k], hi[k]
                if kind[k] == 0:
                    a, b = max(a, -math.pi), min(b, math.pi)
                state, u = _next_random(state)
                q[k] = min(max(shrink * (a + u * (b - a)), lo[k]), hi[k])
        r += 1
        _project_all(q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi,
                     rest_dir, jrev, M, T, Rj, qtmp)
        same = True
        for k in range(n):
            same = same and q[k] == start[k]
        if same:  # e.g. the warm start was the rest pose: that descent is done
            continue
        # the rest pose gets a whole descent; a random pose is screened by a short one and
        # only the most promising few are run down in full
        screen = r > 1 and pool_e.shape[0] > 0
        budget = SCREEN_SWEEPS if screen else max_sweeps
        polish = 1 if screen else polish_iters
        s, e, c = _descend(
            parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
            cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q,
            eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start, tol2, otol,
            budget, polish, polish_damping, sweeps, e_best, not screen, R, P, M, T, Rj, Rk, qtmp, E,
            Ue, best, J, A, rhs, y, active, history, mask, parts, trial, step, cons, ncons, H)
        sweeps += s
        if c or (not screen and e < e_best * (1.0 - KEEP_MARGIN)):
            e_best, conv = e, c
            for k in range(n):
                gbest[k] = q[k]
        elif screen:
            _pool_insert(pool, pool_e, q, e)
    while not conv:  # the screened poses, most promising first
        i = _pool_best(pool_e)
        if i < 0:
            break
        for k in range(n):
            q[k] = pool[i, k]
        pool_e[i] = 1e300
        s, e, c = _descend(
            parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
            cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q,
            eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start, tol2, otol,
            max_sweeps, polish_iters, polish_damping, sweeps, e_best, True, R, P, M, T, Rj, Rk,
            qtmp, E, Ue, best, J, A, rhs, y, active, history, mask, parts, trial, step, cons,
            ncons, H)
        sweeps += s
        # a restart must win clearly, so a held goal does not make the pose wander
        if c or e < e_best * (1.0 - KEEP_MARGIN):
            e_best, conv = e, c
            for k in range(n):
                gbest[k] = q[k]
    j = 0
    flips = 0
    while restarts > 0 and not conv and j < jf.shape[0] and flips < FLIPS:
        # limit flips: beyond reach, the local bests differ mostly in which side of its
        # limits a joint bends to; a hinge pinned at one end of its range is tried at the
        # other, a ball on its cone's rim mirrored, the rest of the best pose kept; each is
        # screened and run down in full only if it looks better
        f, cnt = jf[j], jc[j]
        j += 1
        if mask[f] == 0 or not _flip(f, cnt, j - 1, gbest, q, kind, lo, hi, axis, jf, jc,
                                     cone_axis, cone_cos, rest_dir, jrev, M, T, Rj):
            continue
        _project_all(q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi,
                     rest_dir, jrev, M, T, Rj, qtmp)
        s, e, c = _descend(
            parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
            cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q,
            eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start, tol2, otol,
            SCREEN_SWEEPS, 1, polish_damping, sweeps, e_best, False, R, P, M, T, Rj, Rk, qtmp, E,
            Ue, best, J, A, rhs, y, active, history, mask, parts, trial, step, cons, ncons, H)
        sweeps += s
        if not c and e < e_best * FLIP_SCREEN:  # promising: run it down in full
            s, e, c = _descend(
                parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
                cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0,
                q, eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start, tol2,
                otol, max_sweeps, polish_iters, polish_damping, sweeps, e_best, True, R, P, M, T,
                Rj, Rk, qtmp, E, Ue, best, J, A, rhs, y, active, history, mask, parts, trial, step,
                cons, ncons, H)
            sweeps += s
        if c or e < e_best * (1.0 - KEEP_MARGIN):
            e_best, conv = e, c
            for k in range(n):
                gbest[k] = q[k]
            j = 0  # a new best pose: its joints are flipped in turn again
        flips += 1
    hop = 0
    idle = 0
    while restarts > 0 and not conv and hop < min(restarts, HOPS) and idle < PATIENCE:
        # basin hopping: a kick of the best pose, screened like a restart; good basins lie
        # near each other on chains of cone-limited balls, where the error is rugged
        hop += 1
        state, size = _next_random(state)
        size = HOP * (0.25 + size)
        for k in range(n):
            q[k] = gbest[k]
            if mask[k] == 1:
                state, u = _next_random(state)
                q[k] = min(max(q[k] + size * (2.0 * u - 1.0) * min(hi[k] - lo[k], TWO_PI),
                               lo[k]), hi[k])
        _project_all(q, axis, lo, hi, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi,
                     rest_dir, jrev, M, T, Rj, qtmp)
        s, e, c = _descend(
            parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
            cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q,
            eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start, tol2, otol,
            SCREEN_SWEEPS, 1, polish_damping, sweeps, e_best, False, R, P, M, T, Rj, Rk, qtmp, E,
            Ue, best, J, A, rhs, y, active, history, mask, parts, trial, step, cons, ncons, H)
        sweeps += s
        if not c and e < e_best:  # promising: run it down in full
            s, e, c = _descend(
                parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint, jf, jc,
                cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0,
                q, eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, paths, path_start, tol2,
                otol, max_sweeps, polish_iters, polish_damping, sweeps, e_best, True, R, P, M, T,
                Rj, Rk, qtmp, E, Ue, best, J, A, rhs, y, active, history, mask, parts, trial, step,
                cons, ncons, H)
            sweeps += s
        if c or e < e_best * (1.0 - KEEP_MARGIN):
            e_best, conv = e, c
            idle = 0
            for k in range(n):
                gbest[k] = q[k]
        else:
            idle += 1
    for k in range(n):
        q[k] = gbest[k]
    return sweeps, e_best


@njit(**_JIT)
def dls_solve(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc, cone_axis,
              cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, base, q, eff_frame,
              eff_point, eff_U0, goal_p, goal_U, w_o, paths, tol2, otol, max_iters, damping,
              clamp, R0, p0, R, P, M, T, Rj, E, Ue, best, J, A, rhs, y, active, mask, qtmp,
              parts, step, cons, ncons):
    """Damped least squares iterated until the error test passes or ``max_iters``; every
    step keeps the ranges, cones and twist limits (``dls_step``). DLS is not monotone, so the
    best pose met is returned. Returns (iterations, error)."""
    n = q.shape[0]
    _prepare(base, base_origin, R0, p0, q, lo, hi, paths, mask, axis, jf, jc, cone_axis,
             cone_cos, twist_lo, twist_hi, rest_dir, jrev, M, T, Rj, qtmp)
    e_best = total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q,
                         eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E, Ue,
                         parts)
    conv = _converged(parts, tol2, otol)
    for k in range(n):
        best[k] = q[k]
    it = 0
    while not conv and it < max_iters:
        dls_step(parent, offset, pivot_rest, axis, kind, lo, hi, max_step, jf, jc, cone_axis,
                 cone_cos, twist_lo, twist_hi, rest_dir, jrev, base_origin, R0, p0, q,
                 eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, damping, clamp, R, P, M,
                 T, Rj, E, Ue, J, A, rhs, y, active, mask, qtmp, step, cons, ncons)
        it += 1
        e = total_error(parent, offset, pivot_rest, axis, kind, base_origin, R0, p0, q,
                        eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o, R, P, M, E, Ue,
                        parts)
        if e < e_best:
            e_best = e
            conv = _converged(parts, tol2, otol)
            for k in range(n):
                best[k] = q[k]
    for k in range(n):
        q[k] = best[k]
    return it, e_best


@njit(**_JIT)
def repeat_sweeps(repeats, q0, parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step,
                  joint, jf, jc, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev,
                  base_origin, R0, p0, q, eff_frame, eff_point, eff_U0, goal_p, goal_U, w_o,
                  paths, path_start, R, P, M, T, Rj, Rk, qtmp, E, Ue, parts):
    """``repeats`` sweeps from the same start pose inside compiled code, so the benchmark
    times the sweep itself rather than the Python→numba call."""
    e = 0.0
    for _ in range(repeats):
        for k in range(q.shape[0]):
            q[k] = q0[k]
        e += ccd_sweep(parent, offset, pivot_rest, axis, kind, lo, hi, eps, max_step, joint,
                       jf, jc, cone_axis, cone_cos, twist_lo, twist_hi, rest_dir, jrev,
                       base_origin, R0, p0, q, eff_frame, eff_point, eff_U0, goal_p, goal_U,
                       w_o, paths, path_start, R, P, M, T, Rj, Rk, qtmp, E, Ue, parts)
    return e
