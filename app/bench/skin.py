"""``python -m app bench skin [--json]``: XPBD and Verlet skin sub-steps (numba and their numpy
references) against warp-lang on the CPU running the same coloured Gauss-Seidel XPBD, on the
same meshes, in one process; plus the whole frame pipeline for a 5k-vertex puppet.

XPBD runs in float32 (the default, :data:`app.solver.skin.XPBD_PRECISION`); the same kernel in
float64 is timed beside it as a peer (``*_f64_*`` keys and the ``f32_vs_f64`` ratios). The
machine is shared: every figure is also taken as the process's CPU time (``*_cpu`` keys,
what an idle machine's wall clock would show, less the cache lost to the neighbours), and
``load_1min`` is the load while the benchmark ran."""

from __future__ import annotations

import json
import os
import time

import numpy as np

from app.model.skin_parameters import SkinParameters, SkinSolver
from app.solver.skin import SpringSystem, build_puppet_skin, step_frame

SUMMARY = "physical skin: XPBD / Verlet ns per spring per substep vs warp CPU, frame pipeline"
GOAL_NS_20K = 6.5
GOAL_SPEEDUP = 1.5
GOAL_PIPELINE_MS = 4.0
GOAL_PIPELINE_60K_MS = 6.0
SUBSTEPS = 16


def _torus(vertex_target: int):
    """A triangulated torus with about ``vertex_target`` vertices, every vertex of degree 6
    (like a regular hull mesh, and few spring colours)."""
    rings = max(6, int(np.sqrt(vertex_target / 3)))
    segs = max(6, vertex_target // rings)
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, rings, endpoint=False),
                       np.linspace(0, 2 * np.pi, segs, endpoint=False), indexing="ij")
    big, small = 1.0, 0.35
    verts = np.column_stack([((big + small * np.cos(v)) * np.cos(u)).ravel(),
                             (small * np.sin(v)).ravel(),
                             ((big + small * np.cos(v)) * np.sin(u)).ravel()])
    r, s = np.meshgrid(np.arange(rings), np.arange(segs), indexing="ij")
    a = (r * segs + s).ravel()
    b = (r * segs + (s + 1) % segs).ravel()
    c = (((r + 1) % rings) * segs + s).ravel()
    d = (((r + 1) % rings) * segs + (s + 1) % segs).ravel()
    faces = np.vstack([np.column_stack([a, b, c]), np.column_stack([b, d, c])])
    centre = np.column_stack([big * np.cos(u).ravel(), np.zeros(a.size), big * np.sin(u).ravel()])
    normals = verts - centre
    return verts, faces.astype(np.int64), normals / np.linalg.norm(normals, axis=1, keepdims=True)


def _skin_for_springs(springs: int, params: SkinParameters):
    verts, faces, normals = _torus(max(36, springs // 5))  # 5 springs a vertex: 2 own, 3 edges
    return build_puppet_skin(verts, faces, 0.02 * normals, params)


def _targets(system: SpringSystem, frame: int) -> np.ndarray:
    a = system.anchor_target
    return a * (1.0 + 0.02 * np.sin(0.3 * frame))


def _time_ours(skin, params, backend: str, frames: int, precision=None,
               clock=time.perf_counter) -> float:
    system = skin.system.copy()
    if precision is not None:
        system.set_precision(precision)
    step_frame(system, _targets(system, 0), params, backend=backend)  # compile / warm up
    best = np.inf
    for rep in range(3):
        start = clock()
        for f in range(frames):
            step_frame(system, _targets(system, f + rep), params, backend=backend)
        best = min(best, (clock() - start) / frames)
    return best * 1e9 / (system.spring_count * params.substeps)


def _warp_module():
    try:
        import warp as wp
    except ImportError:
        return None
    wp.config.quiet = True
    wp.init()
    return wp


def _time_warp(wp, skin, params: SkinParameters, frames: int) -> float:
    """The same XPBD on warp (CPU): integrate, one kernel launch per spring colour (springs of
    a colour share no moving particle, so in parallel they give the Gauss-Seidel result), and
    the velocity update."""
    from app.bench._warp_xpbd import make_kernels

    integrate, project, finish, set_anchors = make_kernels(wp)
    s = skin.system.copy()
    dev = "cpu"
    pos = wp.array(np.ascontiguousarray(s.pos.T), dtype=wp.vec3d, device=dev)
    prev = wp.array(np.ascontiguousarray(s.prev.T), dtype=wp.vec3d, device=dev)
    vel = wp.array(np.ascontiguousarray(s.vel.T), dtype=wp.vec3d, device=dev)
    w = wp.array(s.inv_mass, dtype=wp.float64, device=dev)
    si = wp.array(s.spring_i.astype(np.int32), dtype=wp.int32, device=dev)
    sj = wp.array(s.spring_j.astype(np.int32), dtype=wp.int32, device=dev)
    rest = wp.array(s.rest, dtype=wp.float64, device=dev)
    comp = wp.array(s.compliance, dtype=wp.float64, device=dev)
    anchors = wp.array(s.anchors.astype(np.int32), dtype=wp.int32, device=dev)
    h = 1.0 / (params.simulation_rate_hz * params.substeps)
    damp = 0.99
    offsets = s.color_offsets.tolist()
    n, a_count = s.pos.shape[1], len(s.anchors)

    def frame(f: int) -> None:
        target = wp.array(np.ascontiguousarray(_targets(s, f).T), dtype=wp.vec3d, device=dev)
        for _ in range(params.substeps):
            wp.launch(set_anchors, dim=a_count, inputs=[pos, anchors, target], device=dev)
            wp.launch(integrate, dim=n, inputs=[pos, prev, vel, w, wp.float64(h)], device=dev)
            for c0, c1 in zip(offsets[:-1], offsets[1:], strict=True):
                wp.launch(project, dim=c1 - c0, inputs=[pos, w, si, sj, rest, comp,
                                                        wp.float64(1.0 / (h * h)), c0],
                          device=dev)
            wp.launch(finish, dim=n, inputs=[pos, prev, vel, w, wp.float64(1.0 / h),
                                             wp.float64(damp)], device=dev)
        wp.synchronize_device(dev)

    frame(0)  # compile / warm up
    best = np.inf
    for rep in range(3):
        start = time.perf_counter()
        for f in range(frames):
            frame(f + rep)
        best = min(best, (time.perf_counter() - start) / frames)
    return best * 1e9 / (s.spring_count * params.substeps)


def run(as_json: bool) -> int:
    results: dict[str, float | int | str | bool | None] = {}
    rows = []
    xpbd = SkinParameters(solver=SkinSolver.XPBD, substeps=SUBSTEPS, use_constraints=False)
    verlet = SkinParameters(solver=SkinSolver.VERLET, substeps=SUBSTEPS, use_constraints=False)
    wp = _warp_module()
    results["warp_available"] = wp is not None
    for label, springs in (("5k", 5_000), ("20k", 20_000), ("100k", 100_000)):
        skin = _skin_for_springs(springs, xpbd)
        frames = max(3, int(2e6 / (skin.system.spring_count * SUBSTEPS)))
        ours = _time_ours(skin, xpbd, "numba", frames)
        ours_cpu = _time_ours(skin, xpbd, "numba", frames, clock=time.thread_time)
        ours64 = _time_ours(skin, xpbd, "numba", frames, precision=np.float64)
        ours64_cpu = _time_ours(skin, xpbd, "numba", frames, precision=np.float64,
                                clock=time.thread_time)
        ours_v = _time_ours(skin, verlet, "numba", frames)
        ref = _time_ours(skin, xpbd, "numpy", max(1, frames // 10))
        ref_v = _time_ours(skin, verlet, "numpy", max(1, frames // 10))
        warp_ns = _time_warp(wp, skin, xpbd, frames) if wp is not None else None
        results[f"springs_{label}"] = skin.system.spring_count
        results[f"xpbd_ns_per_spring_{label}"] = ours
        results[f"xpbd_ns_per_spring_{label}_cpu"] = ours_cpu
        results[f"xpbd_f64_ns_per_spring_{label}"] = ours64
        results[f"xpbd_f64_ns_per_spring_{label}_cpu"] = ours64_cpu
        results[f"xpbd_f32_vs_f64_speedup_{label}"] = ours64_cpu / ours_cpu
        results[f"verlet_ns_per_spring_{label}"] = ours_v
        results[f"xpbd_numpy_ns_per_spring_{label}"] = ref
        results[f"verlet_numpy_ns_per_spring_{label}"] = ref_v
        results[f"warp_ns_per_spring_{label}"] = warp_ns
        results[f"xpbd_vs_warp_speedup_{label}"] = (warp_ns / ours) if warp_ns else None
        rows.append((label, skin.system.spring_count, ours, ours_v, ref, ref_v, warp_ns))
    results["xpbd_vs_warp_speedup"] = results["xpbd_vs_warp_speedup_20k"]
    ms, nverts = _frame_pipeline_ms()
    results["pipeline_ms_5k_16"] = ms
    results["pipeline_vertices"] = nverts
    results["pipeline_ms_5k_16_cpu"] = _frame_pipeline_ms(clock=time.thread_time)[0]
    ms64 = _frame_pipeline_ms(clock=time.thread_time, precision=np.float64)[0]
    results["pipeline_f64_ms_5k_16_cpu"] = ms64
    results["pipeline_f32_vs_f64_speedup_5k"] = ms64 / results["pipeline_ms_5k_16_cpu"]
    info: dict[str, int] = {}
    ms60, n60 = _frame_pipeline_ms(frames=20, subdivisions=2, info=info)
    results["pipeline_ms_60k_16"] = ms60
    results["pipeline_vertices_60k"] = n60
    # simulated on a proxy of this many vertices (app.solver.proxy), carried by embedding;
    # the ratio to the 5k pipeline timed in the same process reads the same under load
    results["pipeline_60k_proxy_vertices"] = info.get("proxy_vertices", 0)
    results["pipeline_60k_over_5k"] = ms60 / ms
    ms60_cpu = _frame_pipeline_ms(frames=20, subdivisions=2, clock=time.thread_time)[0]
    results["pipeline_ms_60k_16_cpu"] = ms60_cpu
    results["pipeline_60k_over_5k_cpu"] = ms60_cpu / results["pipeline_ms_5k_16_cpu"]
    results["goal_pipeline_60k_met"] = ms60 <= GOAL_PIPELINE_60K_MS
    results["goal_xpbd_ns_20k_met"] = results["xpbd_ns_per_spring_20k"] <= GOAL_NS_20K
    sp = results["xpbd_vs_warp_speedup"]
    results["goal_speedup_met"] = None if sp is None else sp >= GOAL_SPEEDUP
    results["goal_pipeline_met"] = ms <= GOAL_PIPELINE_MS
    results["load_1min"] = os.getloadavg()[0]
    if as_json:
        print(json.dumps(results, indent=2))
        return 0
    print(f"skin benchmark, {SUBSTEPS} substeps, ns per spring per substep (best of 3)")
    print(f"{'mesh':>5} {'springs':>8} {'xpbd':>8} {'verlet':>8} {'xpbd np':>9} "
          f"{'verlet np':>10} {'warp cpu':>9} {'vs warp':>8}")
    for label, count, a, b, c, d, e in rows:
        warp_txt = f"{e:9.2f}" if e is not None else "  missing"
        ratio = f"{e / a:7.2f}x" if e is not None else "     n/a"
        print(f"{label:>5} {count:8d} {a:8.2f} {b:8.2f} {c:9.2f} {d:10.2f} {warp_txt} {ratio}")
    if wp is None:
        print("warp-lang is not installed (pip install warp-lang): warp column missing")
    print(f"frame pipeline, {nverts} vertices, {SUBSTEPS} substeps: {ms:.2f} ms "
          f"(CPU {results['pipeline_ms_5k_16_cpu']:.2f} ms; float64 XPBD CPU {ms64:.2f} ms)")
    print("XPBD float32 vs float64 (CPU): " + ", ".join(
        f"{label} {results[f'xpbd_f32_vs_f64_speedup_{label}']:.2f}x" for label, *_ in rows)
          + f"; load {results['load_1min']:.2f}")
    print(f"frame pipeline, {n60} vertices, {SUBSTEPS} substeps: {ms60:.2f} ms "
          f"(goal <= {GOAL_PIPELINE_60K_MS} ms: {results['goal_pipeline_60k_met']}; "
          f"proxy of {results['pipeline_60k_proxy_vertices']} vertices, "
          f"{results['pipeline_60k_over_5k']:.2f}x the 5k pipeline)")
    print(f"goals: xpbd <= {GOAL_NS_20K} ns at 20k: {results['goal_xpbd_ns_20k_met']}; "
          f">= {GOAL_SPEEDUP}x warp: {results['goal_speedup_met']}; "
          f"pipeline <= {GOAL_PIPELINE_MS} ms: {results['goal_pipeline_met']}")
    return 0


def _subdivided(puppet, times: int):
    """The puppet with its hull split ``times`` times (every triangle into four at its edge
    midpoints): a modern asset's vertex count on the frog's rig. A new vertex takes the
    mean counterweight offset of its edge's ends and the inner point of the first end."""
    import dataclasses

    from app.model.puppet import Hull

    hull, layer = puppet.hull, puppet.inner_layer
    verts, faces = np.asarray(hull.vertices), np.asarray(hull.faces)
    offsets, labels = np.asarray(layer.outer_offsets), np.asarray(layer.vertex_to_inner)
    for _ in range(times):
        e = np.sort(np.vstack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
        edges, inverse = np.unique(e, axis=0, return_inverse=True)
        mid = len(verts) + inverse.reshape(3, -1).T  # (F, 3) midpoints of ab, bc, ca
        verts = np.vstack([verts, verts[edges].mean(axis=1)])
        offsets = np.vstack([offsets, offsets[edges].mean(axis=1)])
        labels = np.concatenate([labels, labels[edges[:, 0]]])
        a, b, c = faces.T
        ab, bc, ca = mid.T
        faces = np.vstack([np.column_stack(t) for t in
                           ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    normals = offsets / np.maximum(np.linalg.norm(offsets, axis=1, keepdims=True), 1e-12)
    out = dataclasses.replace(puppet)
    out.hull = Hull(vertices=verts, faces=faces.astype(np.int64), normals=normals)
    out.inner_layer = dataclasses.replace(layer, vertex_to_inner=labels, outer_offsets=offsets)
    return out


def _frame_pipeline_ms(frames: int = 40, subdivisions: int = 0, clock=time.perf_counter,
                       precision=None, info: dict[str, int] | None = None
                       ) -> tuple[float, int]:
    """The whole frame pipeline (pose → inner targets → 16 XPBD substeps with lip collision →
    hull) on the frog, the largest sample puppet (4.6k vertices; the count is reported), its
    hull ``subdivisions`` times split (2: 92k vertices, simulated on its proxy: the size of
    the proxy goes into ``info["proxy_vertices"]``)."""
    from pathlib import Path

    from app.model.io.puppet_xml import load_puppet
    from app.solver.pipeline import build_pipeline, run_frame

    frog = Path(__file__).resolve().parents[2] / "resources" / "puppets" / "frog.xml"
    puppet = load_puppet(frog)
    if subdivisions:
        puppet = _subdivided(puppet, subdivisions)
    pipe = build_pipeline(puppet, SkinParameters(substeps=SUBSTEPS))
    if precision is not None:
        pipe.skin.system.set_precision(precision)
    ids = np.array([3, 4, 5])
    pivot = np.array([0.0, 0.95, -0.14])

    def pose(f: int) -> np.ndarray:
        a = 0.3 * np.sin(0.1 * f)
        c, s = np.cos(a), np.sin(a)
        t = np.eye(4)
        t[1:3, 1:3] = [[c, -s], [s, c]]
        t[:3, 3] = pivot - t[:3, :3] @ pivot
        return np.repeat(t[None], 3, axis=0)

    if info is not None:
        info["proxy_vertices"] = pipe.proxy.vertex_count if pipe.proxy is not None else 0
    run_frame(pipe, ids, pose(0))
    best = np.inf
    for rep in range(3):
        start = clock()
        for f in range(frames):
            run_frame(pipe, ids, pose(f + rep))
        best = min(best, (clock() - start) / frames)
    return best * 1e3, pipe.vertex_count
