"""warp-lang (CPU) twin of the XPBD sub-step for the skin benchmark: the same coloured
Gauss-Seidel sweep, one launch per spring colour. Imported only when warp is installed."""

from __future__ import annotations


def make_kernels(wp):
    """Build the four kernels (warp must be imported and initialised by the caller)."""

    @wp.kernel
    def set_anchors(pos: wp.array(dtype=wp.vec3d), anchors: wp.array(dtype=wp.int32),
                    target: wp.array(dtype=wp.vec3d)):
        a = wp.tid()
        pos[anchors[a]] = target[a]

    @wp.kernel
    def integrate(pos: wp.array(dtype=wp.vec3d), prev: wp.array(dtype=wp.vec3d),
                  vel: wp.array(dtype=wp.vec3d), w: wp.array(dtype=wp.float64),
                  h: wp.float64):
        p = wp.tid()
        if w[p] > wp.float64(0.0):
            prev[p] = pos[p]
            pos[p] = pos[p] + vel[p] * h

    @wp.kernel
    def project(pos: wp.array(dtype=wp.vec3d), w: wp.array(dtype=wp.float64),
                si: wp.array(dtype=wp.int32), sj: wp.array(dtype=wp.int32),
                rest: wp.array(dtype=wp.float64), comp: wp.array(dtype=wp.float64),
                inv_h2: wp.float64, offset: wp.int32):
        k = wp.tid() + offset
        i = si[k]
        j = sj[k]
        d = pos[i] - pos[j]
        length = wp.length(d)
        denom = w[i] + w[j] + comp[k] * inv_h2
        if length > wp.float64(1e-12) and denom > wp.float64(0.0):
            s = (length - rest[k]) / (denom * length)
            pos[i] = pos[i] - d * (w[i] * s)
            pos[j] = pos[j] + d * (w[j] * s)

    @wp.kernel
    def finish(pos: wp.array(dtype=wp.vec3d), prev: wp.array(dtype=wp.vec3d),
               vel: wp.array(dtype=wp.vec3d), w: wp.array(dtype=wp.float64),
               inv_h: wp.float64, damp: wp.float64):
        p = wp.tid()
        if w[p] > wp.float64(0.0):
            vel[p] = (pos[p] - prev[p]) * (inv_h * damp)

    return integrate, project, finish, set_anchors
