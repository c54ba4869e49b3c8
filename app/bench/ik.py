"""IK benchmark: our CCD and DLS against ikpy and pybullet on the same seeded chains/targets.

Standard case: a 10-link 3D chain (hinges alternating about z and y, random lengths and
limits), cold start from rest, targets drawn as FK of random poses within the limits (so
every target is reachable within limits), tolerance 1e-3 × reach.
"""

from __future__ import annotations

import contextlib
import ctypes
import json
import math
import os
import sys
import tempfile
import time

import numpy as np

from app.solver import ccd_kernels as K
from app.solver.ccd import Effector, Workspace, angle_tolerance, pack_effectors
from app.solver.chain import ChainArrays, synthetic_chain
from app.solver.fk import base_frame, frames

SUMMARY = "IK: CCD and DLS vs ikpy and pybullet (solves/s, sweeps, success, sweep scaling)"
SEED = 20080101
SWEEP_MEASURE = ("one CCD sweep (FK pass + one Welman update per DOF, 1 tip effector, from rest "
                 "toward a fixed reachable goal), timed as N sweeps inside one compiled call "
                 "(ccd_kernels.repeat_sweeps, the way ccd_solve calls the sweep each frame) "
                 "divided by N; best of 5 blocks; no Python dispatch included")
GOALS = {"ccd_vs_ikpy_speedup": 500.0, "sweep_10_us": 1.0, "sweep_t40_over_t10": 4.5,
         "ccd_success_rate": 0.99}


def make_case(n: int, seed: int = SEED, targets: int = 500
              ) -> tuple[ChainArrays, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed + n)
    lengths = rng.uniform(0.5, 1.5, n)
    axes = np.array([[0.0, 0.0, 1.0] if i % 2 == 0 else [0.0, 1.0, 0.0] for i in range(n)])
    lo = -rng.uniform(math.radians(45), math.radians(150), n)
    hi = rng.uniform(math.radians(45), math.radians(150), n)
    chain = synthetic_chain(lengths, axes, lo, hi)
    tip = np.array([lengths.sum(), 0.0, 0.0])
    goals = np.empty((targets, 3))
    for t in range(targets):
        R, P = frames(chain, rng.uniform(lo, hi))
        goals[t] = R[-1] @ (tip - chain.pivot_rest[-1]) + P[-1]
    return chain, goals, tip


class FastCCD:
    """Arrays prepared once; per solve only the goal changes (what a live frame does): the
    kernel called directly, the reference the public paths are measured against."""

    def __init__(self, chain: ChainArrays, tip: np.ndarray, max_sweeps: int = 200,
                 restarts: int = 6) -> None:
        self.c = chain
        self.pk = pack_effectors(chain, [Effector(chain.n - 1, tip, np.zeros(3))])
        self.ws = Workspace(chain.n, 1, max_sweeps, restarts)
        self.R0, self.p0 = base_frame(chain, None)
        self.base = np.eye(4)
        self.q = np.zeros(chain.n)
        self.max_sweeps = max_sweeps
        self.restarts = restarts
        self.damping = 1e-3 * chain.reach()
        self.otol = angle_tolerance(1e-3)

    def solve(self, goal: np.ndarray, tol: float) -> tuple[int, float]:
        c, pk, ws = self.c, self.pk, self.ws
        pk.goal[0] = goal
        self.q[:] = 0.0
        s, e = K.ccd_solve(*c.kernel_args, self.base, self.q, *pk.args, tol * tol, self.otol,
                           self.max_sweeps, 3, self.damping, self.restarts, 0, c.reach_radius,
                           *ws.solve_args)
        return int(s), math.sqrt(e)

    def dls(self, goal: np.ndarray, tol: float, damping: float, clamp: float,
            iters: int) -> tuple[int, float]:
        c, pk, ws = self.c, self.pk, self.ws
        pk.goal[0] = goal
        self.q[:] = 0.0
        it, e = K.dls_solve(c.parent, c.offset, c.pivot_rest, c.axis, c.kind, c.lo, c.hi,
                            c.max_step, c.joint_first, c.joint_count, c.cone_axis, c.cone_cos,
                            c.twist_lo, c.twist_hi, c.rest_dir, c.joint_reversed,
                            c.base_origin, self.base, self.q, pk.frame, pk.point, pk.axes,
                            pk.goal, pk.goal_axes, pk.w_o, pk.paths, tol * tol, self.otol,
                            iters, damping, clamp, *ws.dls_args)
        return int(it), math.sqrt(e)

    def sweep_time(self, goal: np.ndarray, repeats: int) -> float:
        c, pk, ws = self.c, self.pk, self.ws
        pk.goal[0] = goal
        q = np.zeros(c.n)
        args = (*c.kernel_args, self.R0, self.p0, q, *pk.args, *ws.sweep_args)
        q0 = np.zeros(c.n)
        K.repeat_sweeps(1, q0, *args)
        best = math.inf
        for _ in range(5):  # best of five blocks: the machines are shared and noisy
            t0 = time.perf_counter()
            K.repeat_sweeps(repeats, q0, *args)
            best = min(best, (time.perf_counter() - t0) / repeats)
        return best


def _stats(name: str, seconds: list[float], iters: list[int] | None, errors: list[float],
           tol: float) -> dict:
    """``iters=None``: the peer does not report its iteration count (JSON null, "n/a")."""
    s = np.asarray(seconds)
    return {"name": name, "solves_per_s": float(len(s) / s.sum()),
            "median_iters": None if iters is None else float(np.median(iters)),
            "p95_iters": None if iters is None else float(np.percentile(iters, 95)),
            "success_rate": float(np.mean(np.asarray(errors) <= tol)),
            "median_error": float(np.median(errors)), "mean_time_s": float(s.mean())}


def run_ccd(fast: FastCCD, goals: np.ndarray, tol: float) -> dict:
    fast.solve(goals[0], tol)  # compile / warm
    secs, its, errs = [], [], []
    for g in goals:
        t0 = time.perf_counter()
        s, e = fast.solve(g, tol)
        secs.append(time.perf_counter() - t0)
        its.append(s)
        errs.append(e)
    return _stats("ccd", secs, its, errs, tol)


def run_dls(fast: FastCCD, goals: np.ndarray, tol: float, reach: float) -> dict:
    args = (tol, 0.02 * reach, 0.2 * reach, 300)
    fast.dls(goals[0], *args)
    secs, its, errs = [], [], []
    for g in goals:
        t0 = time.perf_counter()
        it, e = fast.dls(g, *args)
        secs.append(time.perf_counter() - t0)
        its.append(it)
        errs.append(e)
    return _stats("dls", secs, its, errs, tol)


def run_ikpy(chain: ChainArrays, goals: np.ndarray, tol: float, tip: np.ndarray) -> dict:
    try:
        from ikpy.chain import Chain
        from ikpy.link import OriginLink, URDFLink
    except ImportError:
        return {"name": "ikpy", "missing": True}
    links = [OriginLink()]
    prev = np.zeros(3)
    for k in range(chain.n):
        links.append(URDFLink(name=f"j{k}", origin_translation=chain.pivot_rest[k] - prev,
                              origin_orientation=np.zeros(3), rotation=chain.axis[k],
                              bounds=(chain.lo[k], chain.hi[k])))
        prev = chain.pivot_rest[k]
    links.append(URDFLink(name="tip", origin_translation=tip - prev,
                          origin_orientation=np.zeros(3), joint_type="fixed"))
    mask = [False] + [True] * chain.n + [False]
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ik = Chain(links, active_links_mask=mask)
        secs, errs = [], []
        for g in goals:
            t0 = time.perf_counter()
            sol = ik.inverse_kinematics(g, initial_position=np.zeros(chain.n + 2))
            secs.append(time.perf_counter() - t0)
            errs.append(float(np.linalg.norm(ik.forward_kinematics(sol)[:3, 3] - g)))
    return _stats("ikpy", secs, None, errs, tol)


def _urdf(chain: ChainArrays, tip: np.ndarray) -> str:
    inertial = ('<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
                'ixz="0" iyz="0"/></inertial>')
    parts = ['<?xml version="1.0"?><robot name="chain">', f'<link name="l0">{inertial}</link>']
    prev = np.zeros(3)
    for k in range(chain.n):
        o, a = chain.pivot_rest[k] - prev, chain.axis[k]
        parts.append(f'<link name="l{k + 1}">{inertial}</link>')
        parts.append(f'<joint name="j{k}" type="revolute"><parent link="l{k}"/>'
                     f'<child link="l{k + 1}"/><origin xyz="{o[0]} {o[1]} {o[2]}"/>'
                     f'<axis xyz="{a[0]} {a[1]} {a[2]}"/><limit lower="{chain.lo[k]}" '
                     f'upper="{chain.hi[k]}" effort="1" velocity="1"/></joint>')
        prev = chain.pivot_rest[k]
    o = tip - prev
    parts.append(f'<link name="tip">{inertial}</link><joint name="jt" type="fixed">'
                 f'<parent link="l{chain.n}"/><child link="tip"/>'
                 f'<origin xyz="{o[0]} {o[1]} {o[2]}"/></joint></robot>')
    return "".join(parts)


@contextlib.contextmanager
def _stdout_fd_silenced():
    """pybullet's C code prints its build time straight to the process's file descriptors
    (at import and at connect; seen on fd 2 as well as fd 1); point fds 1 and 2 at /dev/null
    meanwhile so the text and --json output stay clean."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    try:
        with open(os.devnull, "w") as null:
            for fd in saved:
                os.dup2(null.fileno(), fd)
            yield
    finally:
        # the C library buffers printf when stdout is a pipe; flush it while the fds still
        # point at /dev/null, or the line comes out at exit
        ctypes.CDLL(None).fflush(None)
        for fd, old in saved.items():
            os.dup2(old, fd)
            os.close(old)


def _quiet_import_pybullet():
    with _stdout_fd_silenced():
        import pybullet
    return pybullet


def run_pybullet(chain: ChainArrays, goals: np.ndarray, tol: float, tip: np.ndarray) -> dict:
    try:
        pb = _quiet_import_pybullet()
    except ImportError:
        return {"name": "pybullet", "missing": True}
    with _stdout_fd_silenced():
        client = pb.connect(pb.DIRECT)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "chain.urdf")
            with open(path, "w") as fh:
                fh.write(_urdf(chain, tip))
            body = pb.loadURDF(path, useFixedBase=True, physicsClientId=client)
        n = chain.n
        lo, hi = list(chain.lo), list(chain.hi)
        ranges = list(chain.hi - chain.lo)
        secs, errs, fast_q = [], [], None
        for g in goals:
            for k in range(n):
                pb.resetJointState(body, k, 0.0, physicsClientId=client)
            t0 = time.perf_counter()
            sol = pb.calculateInverseKinematics(
                body, n, list(g), lowerLimits=lo, upperLimits=hi, jointRanges=ranges,
                restPoses=[0.0] * n, maxNumIterations=300, residualThreshold=tol * 0.5,
                physicsClientId=client)
            secs.append(time.perf_counter() - t0)
            fast_q = np.asarray(sol)
            R, P = frames(chain, fast_q)
            errs.append(float(np.linalg.norm(R[-1] @ (tip - chain.pivot_rest[-1]) + P[-1] - g)))
    finally:
        pb.disconnect(client)
    return _stats("pybullet", secs, None, errs, tol)


def run(as_json: bool) -> int:
    chain, goals, tip = make_case(10)
    reach = float(tip[0])
    tol = 1e-3 * reach
    fast = FastCCD(chain, tip)
    ccd = run_ccd(fast, goals, tol)
    dls = run_dls(fast, goals, tol, reach)
    ikpy = run_ikpy(chain, goals[:60], tol, tip)
    bullet = run_pybullet(chain, goals, tol, tip)
    sweeps = {}
    for n in (5, 10, 20, 40):
        c, g, t = make_case(n, targets=1)
        sweeps[n] = FastCCD(c, t).sweep_time(g[0], 20000 if n <= 10 else 5000)
    out = {
        "case": "10-link 3D hinge chain with limits, cold start, tol 1e-3 x reach",
        "targets": len(goals),
        "ccd_solves_per_s": ccd["solves_per_s"], "ccd_success_rate": ccd["success_rate"],
        "ccd": ccd, "dls": dls, "ikpy": ikpy, "pybullet": bullet,
        "ccd_vs_ikpy_speedup": (ikpy["mean_time_s"] / ccd["mean_time_s"]
                                if not ikpy.get("missing") else None),
        "dls_vs_pybullet_time_ratio": (dls["mean_time_s"] / bullet["mean_time_s"]
                                       if not bullet.get("missing") else None),
        "ccd_vs_pybullet_time_ratio": (ccd["mean_time_s"] / bullet["mean_time_s"]
                                       if not bullet.get("missing") else None),
        "sweep_us": {str(n): t * 1e6 for n, t in sweeps.items()},
        "sweep_measure": SWEEP_MEASURE,
        "sweep_t40_over_t10": sweeps[40] / sweeps[10],
    }
    goals_met = {
        "ccd_vs_ikpy_speedup >= 500": bool(out["ccd_vs_ikpy_speedup"]
                                           and out["ccd_vs_ikpy_speedup"] >= 500),
        "sweep(10) <= 1 us": sweeps[10] * 1e6 <= 1.0,
        "t40/t10 <= 4.5": out["sweep_t40_over_t10"] <= 4.5,
        "ccd success >= 99%": ccd["success_rate"] >= 0.99,
        "dls time <= pybullet (equal accuracy)": bool(
            out["dls_vs_pybullet_time_ratio"] is not None
            and out["dls_vs_pybullet_time_ratio"] <= 1.0
            and dls["success_rate"] >= bullet.get("success_rate", 1.0)),
    }
    out["goals_met"] = goals_met
    if as_json:
        print(json.dumps(out, indent=2))
        return 0
    print(out["case"], f"({len(goals)} targets; ikpy on {ikpy.get('solves_per_s') and 60})")
    print(f"{'solver':10s} {'solves/s':>12s} {'med it':>7s} {'p95 it':>7s} {'success':>8s} "
          f"{'med err':>10s}")
    for r in (ccd, dls, ikpy, bullet):
        if r.get("missing"):
            print(f"{r['name']:10s} MISSING (pip install '.[bench]')")
            continue
        med, p95 = (("n/a", "n/a") if r["median_iters"] is None else
                    (f"{r['median_iters']:.1f}", f"{r['p95_iters']:.1f}"))
        print(f"{r['name']:10s} {r['solves_per_s']:12.0f} {med:>7s} {p95:>7s} "
              f"{100 * r['success_rate']:7.1f}% {r['median_error']:10.2e}")
    for key in ("ccd_vs_ikpy_speedup", "dls_vs_pybullet_time_ratio",
                "ccd_vs_pybullet_time_ratio"):
        v = out[key]
        print(f"{key}: {'missing peer' if v is None else f'{v:.2f}'}")
    print(f"CCD sweep time — {SWEEP_MEASURE}:")
    print("  " + ", ".join(f"{n} links {t * 1e6:.3f} us" for n, t in
                                         sweeps.items()))
    print(f"t40/t10 = {out['sweep_t40_over_t10']:.2f}")
    for goal, ok in goals_met.items():
        print(f"  [{'met' if ok else 'NOT met'}] {goal}")
    return 0
