"""IK benchmark: the path the studio runs (``Kinematics.solve`` on a rig built of bones and
links, one ``Goal``) as the headline, measured side by side in one run with the kernel it
calls, with ``solve_ccd``, our DLS, and the peers ikpy and pybullet, on the same seeded
chains and targets.

Standard case: a 10-link 3D chain of bones along +x, each link a hinge whose axis is aimed
at world z or y in turn (``Link.axis_orientation``), random lengths and limits; cold start
from rest; targets drawn as FK of random poses within the limits (so every target is
reachable within limits); tolerance 1e-3 × reach. Also measured: limit violations of DLS
and the pseudo-inverse on a chain of cone- and twist-limited ball joints, the gap to the
best pose of many starts for goals beyond reach, warm against cold starts, and the sweep
time for chains of hinges and of ball joints.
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

from app.bench._ik_chains import (
    admissible_pose,
    ball_chain_rig,
    hinge_chain_rig,
    random_chain_rig,
    tip_pose,
)
from app.solver import ccd_kernels as K
from app.solver.ccd import Effector, Workspace, angle_tolerance, pack_effectors, solve_ccd
from app.solver.chain import ChainArrays
from app.solver.constraints import limits_respected
from app.solver.fk import base_frame, frames
from app.solver.jacobian import pinv_step, solve_dls
from app.solver.kinematics import RESTARTS, Goal, Kinematics

SUMMARY = ("IK: the studio's Kinematics.solve vs its kernel, solve_ccd, DLS, ikpy and pybullet "
           "(solves/s, success, limits, beyond reach, sweep scaling)")
SEED = 20080101
SWEEP_MEASURE = ("one CCD sweep (FK pass + one Welman update per DOF, cone/twist projection of "
                 "ball joints, 1 tip effector, from rest toward a fixed goal), timed as N sweeps "
                 "inside one compiled call (ccd_kernels.repeat_sweeps, the way ccd_solve calls "
                 "the sweep) divided by N; best of 5 blocks; no Python dispatch included")
GOALS = {"kinematics_vs_ikpy_speedup": 500.0, "sweep_10_us": 1.0, "sweep_t40_over_t10": 4.5,
         "success_rate": 0.99, "kinematics_over_kernel": 1.5, "dls_limit_violations": 0,
         "unreachable_gap_max_over_reach": 1e-3}


class Case:
    """A chain rigged through the document, its Kinematics, the tip element and targets."""

    def __init__(self, rig, targets: np.ndarray | None = None) -> None:
        self.rig = rig
        self.kin = Kinematics(rig)
        self.chain = self.kin.chains[1]
        self.tip_id = max(rig.bones)
        self.tip = self.chain.element_end[-1].copy()
        self.reach = self.chain.reach()
        self.tol = 1e-3 * self.reach
        self.goals = targets


def standard_lengths(n: int, seed: int = SEED) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed + n)
    lengths = rng.uniform(0.5, 1.5, n)
    lo = -rng.uniform(math.radians(45), math.radians(150), n)
    hi = rng.uniform(math.radians(45), math.radians(150), n)
    return lengths, lo, hi


def make_case(n: int, seed: int = SEED, targets: int = 500) -> Case:
    """The standard chain of n hinges (axes z, y, z, ...) with reachable targets."""
    lengths, lo, hi = standard_lengths(n, seed)
    axes = np.array([[0.0, 0.0, 1.0] if i % 2 == 0 else [0.0, 1.0, 0.0] for i in range(n)])
    case = Case(hinge_chain_rig(lengths, axes, lo, hi))
    rng = np.random.default_rng(seed + 1000 + n)
    case.goals = np.array([tip_pose(case.chain, rng.uniform(case.chain.lo, case.chain.hi))[0]
                           for _ in range(targets)])
    return case


def ball_case(n: int, seed: int = SEED) -> Case:
    """n ball joints along +x, cones of 35..80° about their bones, twist ±(20..60)°."""
    rng = np.random.default_rng(seed + 2000 + n)
    rig = ball_chain_rig(rng.uniform(0.5, 1.5, n), np.radians(rng.uniform(35, 80, n)),
                         np.radians(rng.uniform(20, 60, n)))
    case = Case(rig)
    case.goals = np.array([tip_pose(case.chain, admissible_pose(case.chain, rng))[0]
                           for _ in range(20)])
    return case


class FastCCD:
    """Arrays prepared once; per solve only the goal changes (what a live frame does): the
    kernel called directly, the reference the public paths are measured against."""

    def __init__(self, chain: ChainArrays, tip: np.ndarray, max_sweeps: int = 200,
                 restarts: int = RESTARTS) -> None:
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


def run_paths(case: Case) -> dict:
    """The kernel, ``solve_ccd`` and ``Kinematics.solve`` on the same targets, one after the
    other for each target (so the machine's load falls on all three alike), each cold from
    rest. Times are per solve; Kinematics is timed with and without reading the effector's
    position back (what a live session does with it)."""
    fast = FastCCD(case.chain, case.tip)
    kin, chain, tol = case.kin, case.chain, case.tol
    rest = kin.rest_state()
    eff = [Effector(chain.n - 1, case.tip, case.goals[0])]
    zeros = np.zeros(chain.n)
    for g in case.goals[:3]:  # compile / warm every path
        fast.solve(g, tol)
        solve_ccd(chain, zeros, eff, tol)
        kin.solve(rest, [Goal(case.tip_id, g)])
    rows: dict[str, list] = {k: [] for k in ("kernel", "solve_ccd", "kinematics", "read")}
    its: list[int] = []
    errs: dict[str, list] = {k: [] for k in rows}
    for g in case.goals:
        t0 = time.perf_counter()
        s, e = fast.solve(g, tol)
        t1 = time.perf_counter()
        eff[0].goal = g
        res = solve_ccd(chain, zeros, eff, tol)
        t2 = time.perf_counter()
        goal = [Goal(case.tip_id, g)]
        _, _ = kin.solve(rest, goal)
        t3 = time.perf_counter()
        _, pos = kin.solve(rest, goal)
        end = pos[case.tip_id][1]
        t4 = time.perf_counter()
        for key, dt, err in (("kernel", t1 - t0, e), ("solve_ccd", t2 - t1, res.position_error),
                             ("kinematics", t3 - t2, float(np.linalg.norm(end - g))),
                             ("read", t4 - t3, float(np.linalg.norm(end - g)))):
            rows[key].append(dt)
            errs[key].append(err)
        its.append(s)
    out = {key: _stats(key, rows[key], its if key == "kernel" else None, errs[key], tol)
           for key in rows}
    for stats, secs in ((out[k], rows[k]) for k in rows):
        stats["median_us"] = float(np.median(secs) * 1e6)
    return out


def run_warm(case: Case) -> dict:
    """Kinematics.solve warm — each target from the pose the previous one left — against the
    cold solves (from rest) of the same targets: the number of targets each misses."""
    kin, tol = case.kin, case.tol
    state = kin.rest_state()
    warm = cold = 0
    for g in case.goals:
        goal = [Goal(case.tip_id, g)]
        state, pos = kin.solve(state, goal)
        warm += float(np.linalg.norm(pos[case.tip_id][1] - g)) > tol
        _, pos = kin.solve(kin.rest_state(), goal)
        cold += float(np.linalg.norm(pos[case.tip_id][1] - g)) > tol
    return {"warm_failures": int(warm), "cold_failures": int(cold)}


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


def limit_violations(cases: list[Case], rng: np.random.Generator) -> dict:
    """DLS, the pseudo-inverse and CCD on chains of cone- and twist-limited ball joints and of
    hinges, from random starts (inside and outside the limits) toward reachable and random
    goals: how many answers leave a range, a cone or a twist limit."""
    counts = {"dls": 0, "pinv": 0, "ccd": 0, "solves": 0}
    for case in cases:
        chain, reach = case.chain, case.reach
        for g in case.goals:
            far = chain.base_origin + rng.normal(size=3) * reach
            for goal in (g, far):
                eff = [Effector(chain.n - 1, case.tip, goal)]
                start = rng.uniform(-math.pi, math.pi, chain.n)
                d = solve_dls(chain, start, eff, case.tol, 0.02 * reach, 0.2 * reach, 100)
                q = start
                for _ in range(10):
                    q = pinv_step(chain, q, eff[0])
                c = solve_ccd(chain, start, eff, case.tol, restarts=2)
                counts["dls"] += not limits_respected(chain, d.q)
                counts["pinv"] += not limits_respected(chain, q)
                counts["ccd"] += not limits_respected(chain, c.q)
                counts["solves"] += 1
    return counts


def unreachable_gaps(case: Case, rng: np.random.Generator, targets: int = 16,
                     starts: int = 64, times: list[float] | None = None) -> list[float]:
    """Goals 1.05..1.6 × reach from the base: (Kinematics.solve's distance − the best of
    ``starts`` long descents from random poses within the limits) / reach, per goal; the
    cold solves' times (s) are appended to ``times``."""
    chain, kin = case.chain, case.kin
    gaps = []
    for _ in range(targets):
        d = rng.normal(size=3)
        goal = chain.base_origin + d / np.linalg.norm(d) * case.reach * rng.uniform(1.05, 1.6)
        t0 = time.perf_counter()
        _, pos = kin.solve(kin.rest_state(), [Goal(case.tip_id, goal)])
        if times is not None:
            times.append(time.perf_counter() - t0)
        ours = float(np.linalg.norm(pos[case.tip_id][1] - goal))
        eff = [Effector(chain.n - 1, case.tip, goal)]
        best = min(solve_ccd(chain, admissible_pose(chain, rng), eff, case.tol, restarts=0,
                             max_sweeps=400).position_error for _ in range(starts))
        gaps.append((ours - best) / case.reach)
    return gaps


def random_chain_stats(rng: np.random.Generator, chains: int = 12) -> dict:
    """Chains the benchmark did not pick (3..8 joints, hinges about random axes and cone-
    limited balls): cold success on 20 reachable targets each, and the beyond-reach gap."""
    hits = total = 0
    gaps: list[float] = []
    for _ in range(chains):
        case = Case(random_chain_rig(rng, int(rng.integers(3, 9))))
        for _ in range(20):
            g = tip_pose(case.chain, admissible_pose(case.chain, rng))[0]
            _, pos = case.kin.solve(case.kin.rest_state(), [Goal(case.tip_id, g)])
            hits += float(np.linalg.norm(pos[case.tip_id][1] - g)) <= case.tol
            total += 1
        gaps += unreachable_gaps(case, rng, targets=2, starts=32)
    return {"chains": chains, "cold_success_rate": hits / total,
            "unreachable_gap_max_over_reach": float(max(gaps)),
            "unreachable_gap_over_1e-3": int(sum(g > 1e-3 for g in gaps)),
            "unreachable_goals": len(gaps)}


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


def sweep_times(make) -> dict[str, float]:
    out = {}
    for n in (5, 10, 20, 40):
        case = make(n)
        fast = FastCCD(case.chain, case.tip)
        out[str(n)] = fast.sweep_time(case.goals[0], 20000 if n <= 10 else 5000) * 1e6
    return out


def run(as_json: bool) -> int:
    case = make_case(10)
    rng = np.random.default_rng(SEED)
    paths = run_paths(case)
    kin, kernel = paths["kinematics"], paths["kernel"]
    fast = FastCCD(case.chain, case.tip)
    dls = run_dls(fast, case.goals, case.tol, case.reach)
    ikpy = run_ikpy(case.chain, case.goals[:60], case.tol, case.tip)
    bullet = run_pybullet(case.chain, case.goals, case.tol, case.tip)
    warm = run_warm(make_case(10, targets=200))
    balls = ball_case(10)
    violations = limit_violations([balls, make_case(10, targets=20)], rng)
    hinge_times: list[float] = []
    ball_times: list[float] = []
    gaps = unreachable_gaps(case, rng, times=hinge_times)
    ball_gaps = unreachable_gaps(balls, rng, targets=8, times=ball_times)
    random_chains = random_chain_stats(rng)
    sweeps = {"hinge": sweep_times(lambda n: make_case(n, targets=1)),
              "ball": sweep_times(ball_case)}
    out = {
        "case": "10-link 3D hinge chain rigged as bones and links (axes aimed at z, y, ...), "
                "with limits, cold start from rest, tol 1e-3 x reach",
        "headline": "Kinematics.solve: the path the studio runs (document rig, Goal, state)",
        "targets": len(case.goals),
        "solves_per_s": kin["solves_per_s"], "success_rate": kin["success_rate"],
        "kinematics_solve_us_median": kin["median_us"],
        "kinematics_solve_and_read_us_median": paths["read"]["median_us"],
        "kernel_us_median": kernel["median_us"],
        "solve_ccd_us_median": paths["solve_ccd"]["median_us"],
        "kinematics_over_kernel": kin["median_us"] / kernel["median_us"],
        "solve_ccd_over_kernel": paths["solve_ccd"]["median_us"] / kernel["median_us"],
        "kinematics": kin, "kernel": kernel, "solve_ccd": paths["solve_ccd"], "dls": dls,
        "ikpy": ikpy, "pybullet": bullet, **warm,
        "kinematics_vs_ikpy_speedup": (ikpy["mean_time_s"] / kin["mean_time_s"]
                                       if not ikpy.get("missing") else None),
        "kinematics_vs_pybullet_time_ratio": (kin["mean_time_s"] / bullet["mean_time_s"]
                                              if not bullet.get("missing") else None),
        "dls_vs_pybullet_time_ratio": (dls["mean_time_s"] / bullet["mean_time_s"]
                                       if not bullet.get("missing") else None),
        "dls_limit_violations": violations["dls"] + violations["pinv"],
        "limit_checks": violations,
        "unreachable_gap_max_over_reach": float(max(gaps)),
        "unreachable_gap_max_over_reach_balls": float(max(ball_gaps)),
        "unreachable_solve_ms": {
            kind: {"median": float(np.median(t) * 1e3), "max": float(np.max(t) * 1e3)}
            for kind, t in (("hinge", hinge_times), ("ball", ball_times))},
        "random_chains": random_chains,
        "sweep_us": sweeps,
        "sweep_measure": SWEEP_MEASURE,
        "sweep_t40_over_t10": sweeps["hinge"]["40"] / sweeps["hinge"]["10"],
        "sweep_ball_t40_over_t10": sweeps["ball"]["40"] / sweeps["ball"]["10"],
    }
    goals_met: dict[str, bool | None] = {
        **peer_goals(out, dls, bullet),
        "Kinematics.solve <= 1.5 x kernel": out["kinematics_over_kernel"] <= 1.5,
        "solve_ccd <= 1.5 x kernel": out["solve_ccd_over_kernel"] <= 1.5,
        "sweep(10 hinges) <= 1 us": sweeps["hinge"]["10"] <= 1.0,
        "t40/t10 <= 4.5": out["sweep_t40_over_t10"] <= 4.5,
        "success >= 99%": kin["success_rate"] >= 0.99,
        "warm failures <= cold failures": warm["warm_failures"] <= warm["cold_failures"],
        "DLS and pseudo-inverse keep every limit": out["dls_limit_violations"] == 0,
        "beyond reach within 1e-3 reach of 64 starts": out["unreachable_gap_max_over_reach"]
        <= 1e-3,
    }
    out["goals_met"] = goals_met
    if as_json:
        print(json.dumps(out, indent=2))
        return 0
    _print(out, [kin, kernel, paths["solve_ccd"], dls, ikpy, bullet], goals_met)
    return 0


PEERS_INSTALL = '.venv/bin/pip install -e ".[bench]"'


def peer_goals(out: dict, dls: dict, bullet: dict) -> dict[str, bool | None]:
    """The goals measured against ikpy and pybullet: None (not measured) without the peer —
    a goal never measured is neither met nor missed."""
    speedup = out["kinematics_vs_ikpy_speedup"]
    ratio = out["dls_vs_pybullet_time_ratio"]
    return {
        "kinematics vs ikpy >= 500x": None if speedup is None else bool(speedup >= 500),
        "dls time <= pybullet (equal accuracy)": None if ratio is None else bool(
            ratio <= 1.0 and dls["success_rate"] >= bullet.get("success_rate", 1.0)),
    }


def goal_lines(goals_met: dict[str, bool | None]) -> list[str]:
    """``[met]``, ``[NOT met]`` or ``[not measured]`` per goal, and how to get the peers
    when a goal was not measured for want of them."""
    lines = [f"  [{'not measured' if ok is None else 'met' if ok else 'NOT met'}] {goal}"
             for goal, ok in goals_met.items()]
    if any(ok is None for ok in goals_met.values()):
        lines.append(f"  not measured: the peer libraries (ikpy, pybullet) are not installed; "
                     f"install them with {PEERS_INSTALL}")
    return lines


def _print(out: dict, rows: list[dict], goals_met: dict[str, bool | None]) -> None:
    print(out["case"], f"({out['targets']} targets)")
    print(f"headline: {out['headline']}")
    print(f"{'solver':11s} {'solves/s':>10s} {'median us':>10s} {'med it':>7s} "
          f"{'success':>8s} {'med err':>10s}")
    for r in rows:
        if r.get("missing"):
            print(f"{r['name']:11s} not installed, not measured ({PEERS_INSTALL})")
            continue
        med = "n/a" if r["median_iters"] is None else f"{r['median_iters']:.1f}"
        us = f"{r['median_us']:.1f}" if "median_us" in r else "-"
        print(f"{r['name']:11s} {r['solves_per_s']:10.0f} {us:>10s} {med:>7s} "
              f"{100 * r['success_rate']:7.1f}% {r['median_error']:10.2e}")
    for key in ("kinematics_over_kernel", "solve_ccd_over_kernel", "kinematics_vs_ikpy_speedup",
                "kinematics_vs_pybullet_time_ratio", "dls_vs_pybullet_time_ratio",
                "warm_failures", "cold_failures", "dls_limit_violations",
                "unreachable_gap_max_over_reach", "unreachable_gap_max_over_reach_balls"):
        v = out[key]
        print(f"{key}: {'not measured (peer not installed)' if v is None else f'{v:.4g}'}")
    print("cold solves beyond reach (ms): " + ", ".join(
        f"{kind} median {t['median']:.1f} max {t['max']:.1f}"
        for kind, t in out["unreachable_solve_ms"].items()))
    print(f"random chains: {out['random_chains']}")
    print(f"CCD sweep time — {SWEEP_MEASURE}:")
    for kind, times in out["sweep_us"].items():
        print(f"  {kind}: " + ", ".join(f"{n} links {t:.3f} us" for n, t in times.items()))
    print(f"t40/t10 = {out['sweep_t40_over_t10']:.2f} (hinges), "
          f"{out['sweep_ball_t40_over_t10']:.2f} (balls)")
    for line in goal_lines(goals_met):
        print(line)
