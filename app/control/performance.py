"""The performance pipeline (ARCHITECTURE "One frame, one direction"), one fixed-rate frame at
a time:

    device sample ─► One Euro filter ─► calibration ─► connection matrix ─► control
      (hand-in-puppet angles, multi-mouse goals, expressions, whole-puppet motion)
      ─► solver (CCD on goal-driven chains) ─► skin pipeline ─► hull vertices ─► snapshot

:class:`Performance` is the one implementation: the studio's worker calls :meth:`step` at its
fixed rate with the newest sample from its device thread, and ``python -m app perform`` runs
:func:`perform` — the same code, synchronously. Deterministic: the same samples (timestamps
included) give the same hull vertices bit for bit, so a recorded take replays exactly.
Simulation time is frame index / rate; wall time only enters the latency figures.

Device loss: :meth:`step` takes ``frame=None`` plus how long the device has been gone; the
puppet holds its last pose for ``grace`` seconds, then fades to rest over ``fade`` seconds
(:func:`app.devices.calibration.hold_then_fade`), and resumes with the next sample.
"""

from __future__ import annotations

import copy
import gc
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from app.control.connection_matrix import ConnectionMatrix, MatrixEntry
from app.control.expressions import ExpressionBlender, ExpressionState
from app.control.hand_in_puppet import (
    HandInPuppet,
    HandParams,
    HandPose,
    eq61_shares,
    openness,
)
from app.control.metrics import (
    LipCrossingTest,
    LipIntersections,
    MouthGauge,
    aperture,
    correlation,
)
from app.control.multi_mouse import MouseParams, MultiMouse
from app.control.puppet_motion import MotionParams, PuppetMotion
from app.devices.base import GloveDevice
from app.devices.calibration import Calibrator, hold_then_fade
from app.devices.frame import DROPOUT_EXTRA, GloveFrame, Valid
from app.devices.one_euro import FilterSettings, GloveFilter, OneEuroParams
from app.devices.simulated import SimulatedGlove
from app.devices.takes import TakeRecorder
from app.model.glove_profile import GloveProfile
from app.model.puppet import Puppet
from app.solver.binding import connection_vertex_mask
from app.solver.pipeline import (
    HandRotation,
    SkinPipeline,
    remember_good_state,
    run_frame,
)
from app.solver.pipeline_cache import cached_pipeline
from app.solver.triangle_intersection import count_crossings

RATE_HZ = 120.0
# Bends for performing (DEVICES.md "Filtering": raise beta until fast moves stop lagging):
# talking at ~4 syllables/s lags ~17 ms with the device defaults (beta 2) and ~4 ms with
# these, while a still hand keeps under 40 % of its raw jitter (the defaults: ~30 %).
PERFORMANCE_BEND = OneEuroParams(min_cutoff=1.5, beta=8.0, d_cutoff=2.0)
WARMUP_FRAMES = 3  # compile / warm the skin kernels before the first timed frame
LIP_CHECK_HZ = 30.0  # perform's exact lip test runs on this many frames a second
FOLD_CHECK_HZ = 10.0  # ... and the whole hull's self-intersection count on this many


@dataclass(frozen=True)
class PerformanceConfig:
    """``collision``: the skin's lip collision (a separating surface between the jaws, about
    0.4 ms a frame on the frog) keeps the lips from passing through each other whatever the
    magnets allow; ``auto_rest``: when the
    calibration profile has no rest pose (all zero), the first sample is taken as the rest
    pose — the hand as it sits in the puppet when the performance starts."""

    rate_hz: float = RATE_HZ
    hand: HandParams | None = None  # None: the puppet's own hand settings (hand_params_for)
    mouse: MouseParams = field(default_factory=MouseParams)
    motion: MotionParams = field(default_factory=MotionParams)
    filters: FilterSettings = field(
        default_factory=lambda: FilterSettings(bends=(PERFORMANCE_BEND,) * 5))
    grace: float = 0.5
    fade: float = 1.0
    auto_rest: bool = True
    collision: bool = True
    backend: str = "numba"
    expression_blend: float = 0.25
    extra_entries: tuple[MatrixEntry, ...] = ()  # e.g. EFFECTOR entries for multi-mouse


@dataclass(frozen=True, eq=False)
class FrameSnapshot:
    """Everything the GUI draws for one frame (arrays are read-only copies)."""

    index: int
    t: float  # simulation time, s
    vertices: np.ndarray  # (n, 3) hull vertices in puppet space
    puppet_transform: np.ndarray  # 4x4 puppet → world (whole-puppet motion)
    element_ids: np.ndarray
    element_transforms: np.ndarray  # (E, 4, 4) rest-relative, for drawing bones
    hand: HandPose | None
    goals: dict[int, np.ndarray]  # multi-mouse: element id → goal
    effector_errors: dict[int, float]
    bends: tuple[float, ...]  # filtered, calibrated (after hold/fade)
    openness: tuple[float, ...]  # what drove the control (after expressions)
    aperture: float  # the glove's thumb–finger aperture (raw sample)
    mouth_angle: float  # rig: mean upper/lower opening, rad (0 without a mouth)
    expression: ExpressionState
    device: str  # "waiting" | "live" | "holding" | "fading" | "rest"
    lost_for: float
    latency_ms: float  # sample in hand → hull vertices out, wall time
    cpu_ms: float  # the same span in this thread's CPU time (immune to other processes)
    # frames so far whose skin blew up and was put back to its last good state (the status
    # bar says so when it grows)
    skin_recoveries: int = 0
    # filled by the live session (app.control.live_session): unit vertex normals of
    # ``vertices``, the Data Glove dock's readout, and which calibration drove the frame
    normals: np.ndarray | None = None
    glove: object | None = None  # app.control.live_session.GloveReadout
    calibration_version: int = 0

    @property
    def hull_vertices(self) -> np.ndarray:
        return self.vertices


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


class Performance:
    """One puppet performed from one stream of glove samples."""

    def __init__(self, puppet: Puppet, config: PerformanceConfig | None = None, *,
                 matrix: ConnectionMatrix | None = None, profile: GloveProfile | None = None,
                 pipeline: SkinPipeline | None = None) -> None:
        self.puppet = puppet
        self.config = config or PerformanceConfig()
        c = self.config
        # a view of this puppet's finger connections (the dock's view is re-aimed at the
        # performance's own copy of the puppet), plus the configured extra entries
        base = matrix if matrix is not None else ConnectionMatrix.of(puppet)
        matrix = base.rebound(puppet, c.extra_entries)
        self.matrix = matrix
        # a copy of the bind-time work when this puppet state was performed before (the
        # live view, then the export's bake): binding the frog takes seconds, a copy ms
        self.pipe = pipeline if pipeline is not None else cached_pipeline(
            puppet, collision=c.collision, backend=c.backend)
        self.filter = GloveFilter(c.filters)
        self.calibrator = Calibrator(profile if profile is not None else puppet.glove_profile)
        self.hand = HandInPuppet(puppet, c.hand, matrix)
        self.mouse = MultiMouse(puppet, matrix, c.mouse)
        self.motion = PuppetMotion(c.motion, pivot=self.hand.pivot)
        self.expressions = ExpressionBlender(puppet.expressions, c.expression_blend)
        self.dt = 1.0 / c.rate_hz
        rig = puppet.rig
        self.ids = np.array(sorted([*rig.bones, *rig.boxes]), dtype=np.int64)
        self._rows = {int(e): i for i, e in enumerate(self.ids)}
        self._rest_transforms = np.tile(np.eye(4), (len(self.ids), 1, 1))  # copied per tick
        self._hand_rows = {cid: [self._rows[e] for e in rig.connection_elements(cid)]
                           for cid in self.hand.connections}
        dense = self.pipe.weights.dense()
        weight = {}
        for cid in self.hand.connections:
            members = set(rig.connection_elements(cid))
            cols = [i for i, e in enumerate(self.pipe.weights.element_ids) if int(e) in members]
            weight[cid] = dense[:, cols].sum(axis=1)
        self.shares = eq61_shares(self.hand, self.pipe.inner_rest.T, weight)
        self._skin_start = self.pipe.skin.system.copy()  # reset() returns the skin here
        self._warm_up()
        self.reset()

    # -- state ---------------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to the start: filters, control state and the skin's state (in place), so a
        performance replayed after reset() gives the same vertices bit for bit."""
        system = self.pipe.skin.system
        for name, value in vars(self._skin_start).items():
            current = getattr(system, name)
            if isinstance(current, np.ndarray) and current.shape == value.shape:
                current[...] = value
            else:
                setattr(system, name, np.array(value, copy=True))
        remember_good_state(self.pipe)
        self.index = 0
        self.filter.reset()
        self.hand.reset()
        self.motion.reset()
        self.expressions.reset()
        # the multi-mouse's Kinematics: its cached chains, and a state it copies, not rebuilds
        self.state = self.mouse.kinematics.rest_state()
        self.rest: tuple[float, ...] | None = None
        if not (self.config.auto_rest and all(f.rest == 0.0 for f in
                                              self.calibrator.profile.fingers)):
            self.rest = self.calibrator.rest_norm()
        self._last: GloveFrame | None = None  # last filtered, calibrated sample
        self.last_filtered: GloveFrame | None = None  # last filtered sample (not calibrated)
        self._valid_bend: list[float | None] = [None] * 5  # last valid calibrated bends
        self._invalid_since: list[int | None] = [None] * 5  # frame index a finger went invalid
        self._last_raw: GloveFrame | None = None
        self._yaw_ref: float | None = None
        self._dist_ref: float | None = None
        self._transform = np.eye(4)
        self._dropout: tuple[float, int] | None = None  # (seconds unseen, at frame index)
        self.latest: FrameSnapshot | None = None

    def _warm_up(self) -> None:
        T = np.tile(np.eye(4), (len(self.ids), 1, 1))
        for _ in range(WARMUP_FRAMES):
            run_frame(self.pipe, self.ids, T)

    def trigger_expression(self, name: str) -> None:
        self.expressions.trigger(name)

    def release_expression(self) -> None:
        self.expressions.release()

    # -- one frame -----------------------------------------------------------------------------
    def step(self, frame: GloveFrame | None, lost_for: float = 0.0, *,
             received: float | None = None) -> FrameSnapshot:
        """Advance one fixed-rate frame. ``frame``: the newest raw sample, or None when there
        is none (``lost_for`` > 0: the device has been gone that long; 0: no new sample yet,
        hold). ``received``: time.perf_counter() when the sample was in hand (latency start;
        default now)."""
        start = time.perf_counter() if received is None else received
        cpu_start = time.thread_time()
        c = self.config
        status = "waiting"
        frame, lost_for = self._dropout_as_loss(frame, lost_for)
        if frame is not None:
            self._last_raw = frame
            filtered = self.filter.apply(frame)
            self.last_filtered = filtered
            # a sample calibrated upstream (e.g. a take of calibrated frames) is used as is
            cooked = filtered if filtered.calibrated else self.calibrator.apply(filtered)
            cooked = self._hold_invalid(cooked)
            if self.rest is None:
                self.rest = tuple(cooked.bend_norm)
            self._last = cooked
            status = "live"
        cooked = self._last
        fade_u = 0.0
        if cooked is not None and frame is None:
            if lost_for > 0:
                assert self.rest is not None
                cooked = hold_then_fade(cooked, self.rest, lost_for, c.grace, c.fade)
                fade_u = 0.0 if lost_for <= c.grace else min(
                    1.0, (lost_for - c.grace) / c.fade if c.fade > 0 else 1.0)
                status = "holding" if fade_u == 0 else ("rest" if fade_u >= 1 else "fading")
            else:
                status = "live"
        rest = self.rest if self.rest is not None else (0.0,) * 5
        bends = cooked.bend_norm if cooked is not None else rest
        u = self._openness(bends, rest)
        self.expressions.update(self.dt, cooked.buttons if cooked is not None else 0)
        u = self.expressions.apply(u)
        yaw, stretch = self._yaw_and_stretch(cooked, fade_u)
        pose = self.hand.step(u, self.dt, yaw) if self.hand.drives else None
        goals, errors = self._mouse(u, yaw, stretch)
        T, rotations = self._pose(pose)
        # a skin that blows up is put back to its last good state inside run_frame
        # (pipe.recoveries): no frame with NaN or runaway vertices is shown, recorded or exported
        vertices = run_frame(self.pipe, self.ids, T, rotations)
        latency = (time.perf_counter() - start) * 1000.0
        cpu = (time.thread_time() - cpu_start) * 1000.0
        if frame is not None or fade_u == 0:
            self._transform = self.motion.transform(cooked if frame is not None else None)
        puppet_t = self.motion.faded(self._transform, fade_u)
        snap = FrameSnapshot(
            index=self.index, t=self.index * self.dt, vertices=_readonly(vertices),
            puppet_transform=_readonly(puppet_t), element_ids=self.ids,
            element_transforms=_readonly(T), hand=pose, goals=goals, effector_errors=errors,
            bends=tuple(float(b) for b in bends), openness=tuple(u),
            aperture=aperture(self._last_raw) if self._last_raw is not None else 0.0,
            mouth_angle=self._mouth_angle(pose), expression=self.expressions.state,
            device=status, lost_for=float(lost_for), latency_ms=latency, cpu_ms=cpu,
            skin_recoveries=self.pipe.recoveries)
        self.index += 1
        self.latest = snap
        return snap

    def _hold_invalid(self, cooked: GloveFrame) -> GloveFrame:
        """A finger the device flags invalid holds its last valid bend for ``grace`` s, then
        fades to its rest over ``fade`` s — the per-finger form of a device dropout; before
        any valid value it sits at rest. Whatever number an invalid channel carries is
        never used."""
        if cooked.valid & Valid.BENDS == Valid.BENDS:
            if any(s is not None for s in self._invalid_since):
                self._invalid_since = [None] * 5
            self._valid_bend = list(cooked.bend_norm)
            return cooked
        c = self.config
        rest = self.rest if self.rest is not None else self.calibrator.rest_norm()
        bends = list(cooked.bend_norm)
        for i in range(5):
            if cooked.valid & Valid.finger(i):
                self._valid_bend[i] = bends[i]
                self._invalid_since[i] = None
                continue
            since = self._invalid_since[i]
            if since is None:
                since = self._invalid_since[i] = self.index
            last = self._valid_bend[i]
            if last is None:
                bends[i] = rest[i]
                continue
            gone = (self.index - since) * self.dt
            u = 0.0 if gone <= c.grace else (
                1.0 if c.fade <= 0 else min(1.0, (gone - c.grace) / c.fade))
            bends[i] = last + (rest[i] - last) * u
        return replace(cooked, bend_norm=tuple(bends))

    def _dropout_as_loss(self, frame: GloveFrame | None, lost_for: float
                         ) -> tuple[GloveFrame | None, float]:
        """A device that is there but sees no hand (a camera, DROPOUT_EXTRA) is treated like
        one that is gone: hold, then fade. Between its frames the dropout keeps counting."""
        seen = frame.extra(DROPOUT_EXTRA) if frame is not None else None
        if seen is not None:
            self._dropout = (seen, self.index)
            return None, max(lost_for, seen)
        if frame is not None:
            self._dropout = None
        elif self._dropout is not None and lost_for == 0:
            since, index = self._dropout
            lost_for = since + (self.index - index) * self.dt
        return frame, lost_for

    def _openness(self, bends: tuple[float, ...], rest: tuple[float, ...]) -> tuple[float, ...]:
        u = [0.0] * 5
        for d in self.hand.drives:
            u[d.finger] = openness(d.entry, bends[d.finger], rest[d.finger])
        for t in self.mouse.targets:
            u[t.finger] = openness(t.entry, bends[t.finger], rest[t.finger])
        return tuple(u)

    def _yaw_and_stretch(self, frame: GloveFrame | None, fade_u: float) -> tuple[float, float]:
        """The hand's yaw relative to the first sample, and its reach stretch from the
        distance to the receiver; both fade with the bends on device loss."""
        yaw, stretch = 0.0, 1.0
        if frame is None:
            return yaw, stretch
        ypr = frame.yaw_pitch_roll() if frame.valid & Valid.ORIENTATION else None
        if ypr is not None:
            if self._yaw_ref is None:
                self._yaw_ref = ypr[0]
            yaw = ypr[0] - self._yaw_ref
        if frame.position is not None and frame.valid & Valid.POSITION:
            distance = float(np.linalg.norm(frame.position))
            if self._dist_ref is None:
                self._dist_ref = distance
            stretch = self.mouse.stretch(distance, self._dist_ref)
        return yaw * (1 - fade_u), 1.0 + (stretch - 1.0) * (1 - fade_u)

    def _mouse(self, u, yaw, stretch) -> tuple[dict[int, np.ndarray], dict[int, float]]:
        if not self.mouse.active:
            return {}, {}
        goals = self.mouse.goals(u, yaw, stretch)
        self.state, errors = self.mouse.solve(self.state, goals)
        return {g.element_id: g.position for g in goals}, errors

    def _pose(self, pose: HandPose | None) -> tuple[np.ndarray, list[HandRotation]]:
        """Element transforms (hand-driven connections turn rigidly about the wrist; their
        links stay at rest, so every element of one gets the connection's transform) and the
        eq. 6.1 rotations carrying each finger's deviation from its connection's mean."""
        if self.mouse.active:
            _, T = self.mouse.kinematics.element_transforms(self.state)  # cached chains
        else:
            T = self._rest_transforms.copy()
        rotations: list[HandRotation] = []
        if pose is None:
            return T, rotations
        for cid, M in self.hand.connection_transforms(pose).items():
            T[self._hand_rows[cid]] = M
        axis = self.hand.axis(pose)
        for d in self.hand.drives:
            share = self.shares.shares.get(d.finger)
            if share is None:
                continue
            delta = pose.angle[d.finger] - pose.connection_angle[d.connection]
            if delta != 0.0:
                rotations.append(HandRotation(share, self.hand.pivot, axis, delta))
        return T, rotations

    def _mouth_angle(self, pose: HandPose | None) -> float:
        """Rig-level opening of the first mouth (upper minus lower, opening positive)."""
        if pose is None or len(self.hand.connections) < 2:
            return 0.0
        (a, da), (b, db) = sorted(self.hand.connections.items())[:2]
        sa = 1.0 if da[0].open_limit > 0 else -1.0
        sb = 1.0 if db[0].open_limit > 0 else -1.0
        return float(sa * pose.connection_angle[a] + sb * pose.connection_angle[b])

    # -- measuring -----------------------------------------------------------------------------
    def mouth_gauge(self) -> MouthGauge | None:
        """The hull-based mouth angle of the first lip pair (None without a mouth)."""
        if not self.pipe.lip_sides or len(self.hand.connections) < 2:
            return None
        (ca, da), (cb, db) = sorted(self.hand.connections.items())[:2]
        rest = self.pipe.rest_vertices

        def front(cid: int, drives) -> np.ndarray:
            mask = connection_vertex_mask(self.pipe.weights, self.puppet.rig, cid)
            near = np.min([np.linalg.norm(rest - d.fingertip, axis=1) for d in drives], axis=0)
            return mask & (near < self.hand.sigma)

        sign = 1.0 if db[0].open_limit > da[0].open_limit else -1.0
        return MouthGauge(rest, self.hand.pivot, self.hand.lateral, front(ca, da), front(cb, db),
                          sign)

    def lip_test(self) -> LipCrossingTest:
        return LipCrossingTest(self.pipe.rest_vertices, self.pipe.faces, self.pipe.lip_sides)


# -- headless --------------------------------------------------------------------------------
class ClockedSimulatedGlove(SimulatedGlove):
    """The simulated glove for headless runs: unpaced (as fast as the pipeline goes) and
    stamped with its script time n / rate instead of the wall clock, so filters see the
    nominal 120 Hz and two runs (or a run and its recorded take) are identical."""

    def __init__(self, script: str = "talk", rate: float = RATE_HZ, noise: float = 0.0) -> None:
        super().__init__(script=script, rate=rate, paced=False, noise=noise)
        self._count = 0

    def _open(self) -> None:
        super()._open()
        self._count = 0

    def _read(self, timeout: float):
        self._count += 1
        self._n = self._count
        return self.sample(self._count, self._count / self.rate)


@dataclass
class PerformanceReport:
    frames: int
    latency_p50_ms: float
    latency_p99_ms: float
    latency_max_ms: float
    cpu_p50_ms: float
    cpu_p99_ms: float
    mouth_open_corr: float
    lip_crossings: int  # checked frames in which a lip triangle passes through the other lip
    max_penetration: float
    mouth_open_max_deg: float
    rate_hz: float
    simulated_seconds: float
    wall_seconds: float
    device: str
    pacing: str
    losses: int
    held_frames: int
    record: str | None = None
    ended: str | None = None  # why the run stopped early: the take or video ended
    lip_intersections_max: int = 0  # most lip-through-lip triangle pairs in a checked frame
    self_intersections_rest: int = 0  # the hull's crossing triangle pairs at rest
    self_intersections_max: int = 0  # ... and the most in a checked frame
    skin_recoveries: int = 0  # frames whose skin was put back to its last good state
    vertices: list[np.ndarray] = field(default_factory=list, repr=False)

    def to_json(self) -> dict:
        """The figures as JSON values: a figure that is not a finite number becomes null
        (a literal NaN is not JSON, and a reader would choke on it)."""
        out = {k: v for k, v in self.__dict__.items() if k != "vertices"}
        for k, v in out.items():
            if isinstance(v, float):
                out[k] = round(v, 4) if math.isfinite(v) else None
        return out


def perform(puppet: Puppet, device: GloveDevice, seconds: float, *,
            config: PerformanceConfig | None = None, record: str | Path | None = None,
            measure: bool = True, keep_vertices: bool = False,
            reconnect_interval: float = 0.2, performance: Performance | None = None,
            on_snapshot: Callable[[FrameSnapshot], None] | None = None,
            live_out: object | None = None) -> PerformanceReport:
    """Run ``seconds`` of simulated time (rate × seconds frames) synchronously through the
    live session the studio runs (:class:`app.control.live_session.LiveSession`, read one
    sample per tick: none when the device is gone — hold, then fade; reopened every
    ``reconnect_interval`` s of simulated time), measuring off the latency path. A replayed
    take that ends stops the run. Never raises for device trouble."""
    from app.control.live_session import LiveSession, SteppedReader

    perf = performance or Performance(puppet, config)
    perf.reset()
    rate = perf.config.rate_hz
    frames = max(0, round(seconds * rate))
    recorder = TakeRecorder(device.info) if record is not None else None
    gauge = perf.mouth_gauge() if measure else None
    lips = perf.lip_test() if measure and perf.pipe.lip_sides else None
    exact_lips = (LipIntersections(perf.pipe.rest_vertices, perf.pipe.faces, perf.pipe.lip_sides)
                  if lips is not None else None)
    faces = perf.pipe.faces
    folds_at_rest = count_crossings(perf.pipe.rest_vertices, faces) if measure else 0
    # the exact tests cost milliseconds a frame: lips are checked at 30 Hz, the whole hull at
    # 10 Hz (as a viewer would see the frames; the latency path never pays for either)
    lip_every = max(1, round(rate / LIP_CHECK_HZ))
    fold_every = max(1, round(rate / FOLD_CHECK_HZ))
    latencies: list[float] = []
    cpu: list[float] = []
    apertures: list[float] = []
    angles: list[float] = []
    counts = {"crossings": 0, "held": 0, "lip_pairs": 0, "folds": 0, "seen": 0}
    worst = [0.0]
    pacing = "unpaced, simulated time" if not getattr(device, "paced", True) \
        else "paced by the device"
    kept: list[np.ndarray] = []

    def metrics(frame: GloveFrame | None, snap: FrameSnapshot) -> None:
        if frame is not None:
            if recorder is not None:
                recorder.add(frame)
        else:
            counts["held"] += 1
        latencies.append(snap.latency_ms)
        cpu.append(snap.cpu_ms)
        if on_snapshot is not None:
            on_snapshot(snap)
        if keep_vertices:
            kept.append(snap.vertices)
        if measure:
            apertures.append(snap.aperture)
            if gauge is not None:
                angles.append(gauge.angle(snap.vertices))
            if lips is not None:
                worst[0] = max(worst[0], lips.penetration(snap.vertices))
            seen = counts["seen"]
            counts["seen"] += 1
            if exact_lips is not None and seen % lip_every == 0:
                pairs = exact_lips.count(snap.vertices)
                counts["crossings"] += pairs > exact_lips.rest
                counts["lip_pairs"] = max(counts["lip_pairs"], pairs)
            if seen % fold_every == 0 and np.isfinite(snap.vertices).all():
                counts["folds"] = max(counts["folds"], count_crossings(snap.vertices, faces))

    reader = SteppedReader(device, rate, reconnect_interval)
    # the calibration is the performance's own (the puppet's profile, or the one given; a
    # replayed take's own when it carries one), and so is the filter;
    # headless, nothing draws the frames: no shading normals (they are for the views)
    session = LiveSession(puppet, device, reader=reader, performance=perf, taps=[metrics],
                          live_out=live_out, stop_at_end=True, normals=False)
    if recorder is not None:  # what the frames go through is saved with them
        recorder.filters = perf.filter.settings
        recorder.calibration = copy.deepcopy(perf.calibrator.profile)
    wall = time.perf_counter()
    gc_was = gc.isenabled()
    gc.disable()  # no collector pauses inside timed frames; nothing here makes cycles
    try:
        for _ in range(frames):
            if session.tick() is None:  # the take or video ended
                break
    finally:
        if gc_was:
            gc.enable()
        session.live_out = None  # the caller owns the sender
        session.close()
    saved = None
    if recorder is not None and record is not None and recorder.frames:
        saved = str(recorder.save(record))  # a device that sent nothing leaves no empty take
    lat = np.asarray(latencies) if latencies else np.zeros(1)
    cpu_ms = np.asarray(cpu) if cpu else np.zeros(1)
    return PerformanceReport(
        frames=len(latencies), latency_p50_ms=float(np.percentile(lat, 50)),
        latency_p99_ms=float(np.percentile(lat, 99)), latency_max_ms=float(lat.max()),
        cpu_p50_ms=float(np.percentile(cpu_ms, 50)), cpu_p99_ms=float(np.percentile(cpu_ms, 99)),
        mouth_open_corr=correlation(apertures, angles) if angles else 0.0,
        lip_crossings=int(counts["crossings"]), max_penetration=worst[0],
        mouth_open_max_deg=float(np.degrees(max(angles))) if angles else 0.0,
        rate_hz=rate, simulated_seconds=len(latencies) / rate,
        wall_seconds=time.perf_counter() - wall, device=device.info.spec, pacing=pacing,
        losses=reader.losses, held_frames=counts["held"], record=saved, ended=reader.ended,
        lip_intersections_max=counts["lip_pairs"], self_intersections_rest=folds_at_rest,
        self_intersections_max=counts["folds"], skin_recoveries=perf.pipe.recoveries,
        vertices=kept)
