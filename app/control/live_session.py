"""The live session (ARCHITECTURE "One frame, one direction"): one puppet performed from one
device, for the studio and for ``python -m app perform`` alike.

    reader ─► one One Euro filter per channel ─► calibration ─► Performance ─► taps
                                                                (recorder, VMC/OSC out, metrics)

The session owns every stage. Its only inputs are *commands* (the dataclasses below), queued
from any thread by :meth:`LiveSession.submit` and drained at the top of each :meth:`tick`, so
nothing another thread does ever lands in the middle of a frame; its only output is the
newest :class:`~app.control.performance.FrameSnapshot` (hull vertices, normals, the glove
readout for the Data Glove dock). What a dock sets is therefore what the puppet does: the
filter the dock configures *is* the filter in front of the puppet.

Qt-free: the studio's ``app.widgets.worker`` is only the thread and timer around
:meth:`tick`, and the tests drive a session by commands without a window.

Readers: :class:`ThreadedReader` (a device on its own thread, newest sample per tick — live
hardware in the studio) and :class:`SteppedReader` (one blocking read per tick on the
session's simulated clock — headless runs and replayed takes, so a take gives the same hull
vertices bit for bit wherever it is performed).
"""

from __future__ import annotations

import contextlib
import copy
import threading
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import Future
from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np

from app.control.connection_matrix import ConnectionMatrix
from app.control.performance import FrameSnapshot, Performance, PerformanceConfig
from app.control.puppet_motion import MotionParams, PuppetMotion
from app.devices.base import DeviceStatus, GloveDevice
from app.devices.calibration import CalibrationError
from app.devices.frame import GloveFrame
from app.devices.one_euro import FilterSettings
from app.devices.takes import ReplayGlove
from app.devices.worker import DeviceWorker
from app.model.errors import PuppetFileError
from app.model.glove_profile import GloveProfile, ProfileStore
from app.model.puppet import Puppet
from app.model.skin_parameters import SkinParameters

CAPTURE_SECONDS = 0.5  # how much recent input a "capture rest" averages over
RECONNECT_INTERVAL = 0.2  # s of session time between attempts to reopen a lost device


@dataclass(frozen=True, slots=True)
class GloveReadout:
    """What the Data Glove dock shows for one frame: per finger the filtered device bend
    (before calibration), the calibrated one, and the calibration (rest, range)."""

    identity: str
    status: DeviceStatus
    raw: tuple[float, ...]
    calibrated: tuple[float, ...]
    rest: tuple[float, ...]
    minimum: tuple[float, ...]
    maximum: tuple[float, ...]
    filter_lag: float  # seconds the filter in front of the puppet adds right now


# -- commands --------------------------------------------------------------------------------
@dataclass(eq=False)
class Command:
    """A request to the session. ``done`` resolves when the tick has carried it out (its
    result, or the error that refused it, e.g. a CalibrationError)."""

    done: Future = field(default_factory=Future, init=False, repr=False)


@dataclass(eq=False)
class SetFilter(Command):
    settings: FilterSettings


@dataclass(eq=False)
class SetSkinParams(Command):
    skin: SkinParameters


@dataclass(eq=False)
class CaptureRest(Command):
    """The relaxed hand: the average of the last CAPTURE_SECONDS of filtered input."""


@dataclass(eq=False)
class StartRange(Command):
    """Range capture by tracking: open and close the hand fully until StopRange."""


@dataclass(eq=False)
class StopRange(Command):
    pass


@dataclass(eq=False)
class SetProfile(Command):
    """Use this calibration (a saved, imported or reset profile)."""

    profile: GloveProfile


@dataclass(eq=False)
class ApplyExpression(Command):
    name: str


@dataclass(eq=False)
class ReleaseExpression(Command):
    """Back to the live glove (the blend takes ``expression_blend`` seconds)."""


class Recording(Protocol):
    """What a recorder tap does (``app.takes.take.TakeRecording``): it steps the performance
    in its place while armed, and hands over the take when stopped."""

    def step(self, frame: GloveFrame | None, lost_for: float = 0.0, **kw) -> FrameSnapshot: ...

    def stop(self): ...


@dataclass(eq=False)
class StartRecording(Command):
    """``make(performance)`` builds the recording (the takes layer sits above control, so
    the caller brings it); ``done`` resolves to it."""

    make: Callable[[Performance], Recording]


@dataclass(eq=False)
class StopRecording(Command):
    """``done`` resolves to what the recording's ``stop()`` returned (None: none ran)."""


@dataclass(eq=False)
class SetLiveOut(Command):
    """A sender with ``send_snapshot(snap)`` and ``close()`` (app.devices.vmc_out.VmcSender),
    or None to stop streaming. The previous sender is closed."""

    sender: object | None


@dataclass(eq=False)
class SetMotion(Command):
    """Whole-puppet motion (the glove's position and orientation move the whole puppet)."""

    params: MotionParams


@dataclass(eq=False)
class SwapPuppet(Command):
    """Perform another puppet (or the same one edited); the calibration is kept."""

    puppet: Puppet
    matrix: ConnectionMatrix | None = None


@dataclass(eq=False)
class SwapDevice(Command):
    """Read another device; the calibration is kept (it belongs to the wearer's hand)."""

    device: GloveDevice


# -- readers ---------------------------------------------------------------------------------
class Reader(Protocol):
    device: GloveDevice

    def poll(self, t: float) -> tuple[GloveFrame | None, float]:
        """(the newest sample, None when none is new; seconds the device has been gone)."""
        ...

    @property
    def status(self) -> DeviceStatus: ...

    def close(self) -> None: ...


class ThreadedReader:
    """The device read on its own thread (:class:`DeviceWorker`, hot-plug included); each tick
    takes the newest sample. Loss time is wall time, since the device lives in it."""

    def __init__(self, device: GloveDevice) -> None:
        self.device = device
        self.worker = DeviceWorker(device).start()
        self._seen = 0

    def poll(self, t: float) -> tuple[GloveFrame | None, float]:
        count, frame = self.worker.frame_count, self.worker.latest()
        new = frame if count != self._seen else None
        self._seen = count
        since = self.worker.lost_since
        return new, 0.0 if since is None else time.monotonic() - since

    @property
    def status(self) -> DeviceStatus:
        return self.worker.status

    def close(self) -> None:
        self.worker.stop()
        with contextlib.suppress(Exception):
            self.device.close()


class SteppedReader:
    """One read per tick on the session's clock ``t``: an unpaced device (simulated, a take)
    gives exactly one sample per tick, so runs are reproducible; a lost device is reopened
    every ``reconnect_interval`` s of session time and never raises."""

    def __init__(self, device: GloveDevice, rate_hz: float,
                 reconnect_interval: float = RECONNECT_INTERVAL) -> None:
        self.device = device
        self.dt = 1.0 / rate_hz
        self.reconnect_interval = reconnect_interval
        self.losses = 0
        self.ended: str | None = None  # a take or video that ran out says so here
        self._lost_since: float | None = None
        self._next_try = 0.0
        self._status = DeviceStatus.CLOSED

    def poll(self, t: float) -> tuple[GloveFrame | None, float]:
        device = self.device
        frame = None
        if not device.is_open and t >= self._next_try:
            self._next_try = t + self.reconnect_interval
            with contextlib.suppress(Exception):  # not there (yet): hold, retry later
                device.open()
        if device.is_open:
            try:
                frame = device.read(timeout=self.dt)
            except Exception:  # unplugged mid-read
                frame = None
                self.losses += 1
                self._lost_since = t if self._lost_since is None else self._lost_since
                self._status = DeviceStatus.LOST
            if frame is None and device.status == DeviceStatus.FINISHED:
                self.ended = getattr(device, "ended_message", "") or f"{device.info.name} ended"
                self._status = DeviceStatus.FINISHED
        elif self._lost_since is None:
            self._lost_since = t
            self._status = DeviceStatus.LOST
        if frame is not None:
            self._lost_since = None
            self._status = DeviceStatus.LIVE
        lost = 0.0 if self._lost_since is None else t - self._lost_since + self.dt
        return frame, lost

    @property
    def status(self) -> DeviceStatus:
        return self._status

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.device.close()


def recorded_conditions(device: GloveDevice
                        ) -> tuple[FilterSettings | None, GloveProfile | None]:
    """The filter settings and calibration a replayed take was recorded through (copies;
    None where the device is no take or the take does not say)."""
    if not isinstance(device, ReplayGlove):
        return None, None
    try:
        take = device.take
    except PuppetFileError:  # opening it will say so
        return None, None
    return take.filters, copy.deepcopy(take.calibration)


def reader_for(device: GloveDevice, rate_hz: float) -> Reader:
    """Stepped for devices that are not paced by hardware (simulated unpaced, takes); the
    device's own thread otherwise."""
    if getattr(device, "stepped", False) or not getattr(device, "paced", True):
        return SteppedReader(device, rate_hz)
    return ThreadedReader(device)


Tap = Callable[[GloveFrame | None, FrameSnapshot], None]


class GloveOnly:
    """The filter and calibration of a performance without the puppet — a rig that cannot be
    performed still shows the glove in the Data Glove dock. Steps like a Performance; its
    snapshots have no vertices."""

    def __init__(self, config: PerformanceConfig, profile: GloveProfile) -> None:
        from app.control.expressions import ExpressionState
        from app.devices.calibration import Calibrator
        from app.devices.one_euro import GloveFilter

        self.config = config
        self.dt = 1.0 / config.rate_hz
        self.filter = GloveFilter(config.filters)
        self.calibrator = Calibrator(profile)
        self.pipe = None
        self.index = 0
        self.rest: tuple[float, ...] | None = None
        self.last_filtered: GloveFrame | None = None
        self._last: GloveFrame | None = None
        self._still = ExpressionState(None, 0.0)

    def reset(self) -> None:
        self.index = 0
        self.filter.reset()

    def trigger_expression(self, name: str) -> None:
        pass

    def release_expression(self) -> None:
        pass

    def step(self, frame: GloveFrame | None, lost_for: float = 0.0, *,
             received: float | None = None) -> FrameSnapshot:
        if frame is not None:
            self.last_filtered = self.filter.apply(frame)
            self._last = self.calibrator.apply(self.last_filtered)
        bends = self._last.bend_norm if self._last is not None else (0.0,) * 5
        empty = np.zeros((0, 3))
        snap = FrameSnapshot(
            index=self.index, t=self.index * self.dt, vertices=empty,
            puppet_transform=np.eye(4), element_ids=np.zeros(0, np.int64),
            element_transforms=np.zeros((0, 4, 4)), hand=None, goals={}, effector_errors={},
            bends=tuple(bends), openness=(0.0,) * 5, aperture=0.0, mouth_angle=0.0,
            expression=self._still, device="live" if self._last is not None else "waiting",
            lost_for=float(lost_for), latency_ms=0.0, cpu_ms=0.0)
        self.index += 1
        return snap


# -- the session -----------------------------------------------------------------------------
class LiveSession:
    """One puppet performed from one device. ``tick()`` runs one fixed-rate frame (call it
    from one thread only); ``submit()`` may be called from any thread.

    ``profile_store``: where captured calibrations are also saved, per device identity
    (None: only in the puppet). ``reader``: how the device is read (default
    :func:`reader_for`). ``taps``: callables ``tap(raw_frame_or_None, snapshot)`` run after
    every frame (metrics, a raw-frame recorder)."""

    def __init__(self, puppet: Puppet, device: GloveDevice, *,
                 config: PerformanceConfig | None = None,
                 matrix: ConnectionMatrix | None = None,
                 filter_settings: FilterSettings | None = None,
                 profile_store: ProfileStore | None = None,
                 reader: Reader | None = None, live_out: object | None = None,
                 taps: list[Tap] | None = None, normals: bool = True,
                 performance: Performance | None = None, stop_at_end: bool = False,
                 glove_only: bool = False) -> None:
        self.profile_store = profile_store
        self.messages: deque[str] = deque(maxlen=20)  # refusals and warnings the GUI may show
        config = config or PerformanceConfig()
        # a replayed take is performed through the filter and calibration it was recorded
        # through, so it gives the hull it gave live (and the one playback and bake give)
        recorded_filters, recorded_profile = recorded_conditions(device)
        if recorded_filters is not None:
            filter_settings = recorded_filters
        if filter_settings is not None:
            config = replace(config, filters=filter_settings)
        self.performance: Performance | GloveOnly
        if performance is not None:
            self.performance = performance
        elif glove_only:
            self.performance = GloveOnly(
                config, recorded_profile or self._starting_profile(puppet, device))
        else:
            self.performance = Performance(
                puppet, config, matrix=matrix,
                profile=recorded_profile or self._starting_profile(puppet, device))
        self.puppet = puppet
        if performance is not None and filter_settings is not None:
            performance.filter.configure(filter_settings)  # its calibration is kept as is
        if performance is not None and recorded_profile is not None:
            performance.calibrator.profile = recorded_profile
            performance.reset()  # the rest pose is the recorded calibration's
        self.reader = reader if reader is not None else reader_for(device, self.rate_hz)
        self.live_out = live_out
        self.live_out_error: str | None = None
        self.taps: list[Tap] = list(taps or [])
        self.with_normals = normals
        self.stop_at_end = stop_at_end
        self.recording: Recording | None = None
        self._commands: deque[Command] = deque()
        self._lock = threading.Lock()
        self._recent: deque[GloveFrame] = deque()
        self.latest: FrameSnapshot | None = None
        self.calibration_version = 0  # bumped whenever the calibration changes
        self.profile_copy = copy.deepcopy(self.performance.calibrator.profile)
        self.closed = False

    @property
    def rate_hz(self) -> float:
        return self.performance.config.rate_hz

    @property
    def device(self) -> GloveDevice:
        return self.reader.device

    @property
    def identity(self) -> str:
        return self.reader.device.identity

    def _starting_profile(self, puppet: Puppet, device: GloveDevice) -> GloveProfile:
        """The calibration saved for this device, else the one stored in the puppet."""
        identity = device.identity
        if self.profile_store is not None:
            try:
                kept = self.profile_store.load(identity)
            except PuppetFileError as error:
                kept = None
                self.messages.append(str(error))
            if kept is not None:
                return kept
        profile = copy.deepcopy(puppet.glove_profile)
        profile.device = identity
        return profile

    # -- inputs --------------------------------------------------------------------------------
    def submit(self, command: Command) -> Command:
        """Queue a command for the top of the next tick (any thread)."""
        with self._lock:
            self._commands.append(command)
        return command

    def drain(self) -> None:
        """Carry out the queued commands (the top of every tick; callable directly when no
        thread is ticking the session)."""
        while True:
            with self._lock:
                if not self._commands:
                    return
                command = self._commands.popleft()
            try:
                result = self._run(command)
            except (CalibrationError, ValueError, KeyError, OSError) as error:
                self.messages.append(str(error))
                command.done.set_exception(error)
            else:
                command.done.set_result(result)

    def _run(self, command: Command) -> object:
        perf = self.performance
        match command:
            case SetFilter(settings=settings):
                perf.filter.configure(settings)
            case SetSkinParams(skin=skin):
                if perf.pipe is not None:
                    perf.pipe.params = copy.deepcopy(skin)
            case CaptureRest():
                perf.calibrator.capture_rest(list(self._recent))
                self._calibration_changed()
            case StartRange():
                perf.calibrator.start_tracking()
            case StopRange():
                perf.calibrator.stop_tracking()
                self._calibration_changed()
            case SetProfile(profile=profile):
                profile = copy.deepcopy(profile)
                profile.device = self.identity
                perf.calibrator.profile = profile
                self._calibration_changed(store=False)
            case ApplyExpression(name=name):
                perf.trigger_expression(name)
            case ReleaseExpression():
                perf.release_expression()
            case StartRecording(make=make):
                if not isinstance(perf, Performance):
                    raise ValueError("this puppet cannot be performed, so nothing is recorded")
                self.recording = make(perf)
                return self.recording
            case StopRecording():
                recording, self.recording = self.recording, None
                return None if recording is None else recording.stop()
            case SetLiveOut(sender=sender):
                previous, self.live_out = self.live_out, sender
                self.live_out_error = None
                if previous is not None and previous is not sender:
                    with contextlib.suppress(OSError):
                        previous.close()  # type: ignore[attr-defined]
            case SetMotion(params=params):
                perf.config = replace(perf.config, motion=params)
                if isinstance(perf, Performance):
                    perf.motion = PuppetMotion(params, pivot=perf.hand.pivot)
            case SwapPuppet(puppet=puppet, matrix=matrix):
                profile = perf.calibrator.profile
                settings = perf.filter.settings
                self.performance = Performance(puppet, replace(perf.config, filters=settings),
                                               matrix=matrix, profile=profile)
                self.puppet = puppet
                self.recording = None
                self._calibration_changed(store=False)
            case SwapDevice(device=device):
                self.reader.close()
                self.reader = reader_for(device, self.rate_hz)
                recorded_filters, recorded_profile = recorded_conditions(device)
                if recorded_filters is not None:
                    perf.filter.configure(recorded_filters)
                perf.filter.reset()
                self._recent.clear()
                if recorded_profile is not None:
                    perf.calibrator.profile = recorded_profile
                    perf.rest = perf.calibrator.rest_norm()
                perf.calibrator.profile.device = device.identity
            case _:
                raise ValueError(f"unknown command {type(command).__name__}")
        return None

    def _calibration_changed(self, store: bool = True) -> None:
        """The performance re-reads the rest pose; the calibration goes into the puppet
        (GLOVEPROFILE) and, for captures, into the device's saved profile."""
        perf = self.performance
        profile = perf.calibrator.profile
        if not profile.device:
            profile.device = self.identity
        perf.rest = perf.calibrator.rest_norm()
        self.puppet.glove_profile = copy.deepcopy(profile)
        if store and self.profile_store is not None:
            self.profile_store.save(profile)
        self.profile_copy = copy.deepcopy(profile)
        self.calibration_version += 1

    # -- one frame -------------------------------------------------------------------------------
    def tick(self) -> FrameSnapshot | None:
        """Commands, then one frame: newest sample → filter → calibration → performance →
        taps. Returns (and keeps as :attr:`latest`) the snapshot; None when ``stop_at_end``
        and the take or video has ended (nothing was performed)."""
        self.drain()
        perf = self.performance
        t = perf.index * perf.dt
        frame, lost_for = self.reader.poll(t)
        if frame is None and self.stop_at_end and getattr(self.reader, "ended", None):
            return None
        received = time.perf_counter()
        stepper = self.recording if self.recording is not None else perf
        snap = stepper.step(frame, lost_for, received=received)
        filtered = perf.last_filtered
        if frame is not None and filtered is not None:
            self._recent.append(filtered)
            while self._recent and filtered.t - self._recent[0].t > CAPTURE_SECONDS:
                self._recent.popleft()
        normals = (area_normals(snap.vertices, perf.pipe.faces)
                   if self.with_normals and perf.pipe is not None else None)
        snap = replace(snap, normals=None if normals is None else _readonly(normals),
                       glove=self._readout(snap), calibration_version=self.calibration_version)
        self._send_live(snap)
        for tap in self.taps:
            tap(frame, snap)
        self.latest = snap
        return snap

    def _readout(self, snap: FrameSnapshot) -> GloveReadout:
        perf = self.performance
        fingers = perf.calibrator.profile.fingers
        filtered = perf.last_filtered
        raw = filtered.bend_norm if filtered is not None else (0.0,) * 5
        lag = max(perf.filter.lag().values(), default=0.0)
        return GloveReadout(self.identity, self.reader.status, tuple(raw), snap.bends,
                            tuple(f.rest for f in fingers), tuple(f.minimum for f in fingers),
                            tuple(f.maximum for f in fingers), lag)

    def _send_live(self, snap: FrameSnapshot) -> None:
        sender = self.live_out
        if sender is None:
            return
        try:
            sender.send_snapshot(snap)  # type: ignore[attr-defined]
        except OSError as error:  # receiver gone, network down: stop streaming, keep performing
            self.live_out = None
            self.live_out_error = f"{type(error).__name__}: {error}"

    def close(self) -> None:
        """Stop reading and streaming (a recording still armed is dropped)."""
        if self.closed:
            return
        self.closed = True
        if self.live_out is not None:
            with contextlib.suppress(OSError):
                self.live_out.close()  # type: ignore[attr-defined]
        self.reader.close()


def area_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals — the shading normals the views draw (a vertex on no
    face gets +Y). One bincount per axis instead of np.add.at: a few times faster, which
    matters at 120 frames a second on the worker thread."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    tri = v[f]
    face_normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])  # |n| = 2·area
    corners = f.T.reshape(-1)
    weights = np.tile(face_normals, (3, 1))
    normals = np.column_stack([np.bincount(corners, weights[:, k], minlength=len(v))
                               for k in range(3)])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    unit = np.divide(normals, length, out=np.zeros_like(normals), where=length > 1e-30)
    unit[length[:, 0] <= 1e-30] = (0.0, 1.0, 0.0)
    return unit


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a
