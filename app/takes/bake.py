"""Bake: re-simulate a take into what the exporters write — per-frame hull vertices and element
transforms at the export frame rate, plus the blend values (mouth aperture, finger bends).

A bake is plain arrays (no Qt, no device objects), so GLB / BVH / video / VMC all read the
same thing. The skin is stepped at the performance's own fixed rate (its springs need the
sub-steps); only every k-th state is kept when the export rate is lower.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

from app.model.puppet import Puppet

Progress = Callable[[int, int], bool | None]  # (done, total) → False/None = go on, True = cancel


class Cancelled(Exception):
    """An export or bake was cancelled by its progress callback; nothing was written."""


@dataclass(eq=False)
class Bake:
    """``vertices[f]`` is the hull at time ``f / fps`` in the puppet's own frame;
    ``transforms[f, e]`` the rest-relative 4x4 of element ``element_ids[e]`` (the contract of
    ``element_transforms``); ``model[f]`` the whole-puppet motion drawn on top (the skin
    simulates in the puppet's frame); ``blends`` maps a name ("mouth", "thumb", …) to an (F,)
    array of values in 0..1."""

    fps: float
    element_ids: np.ndarray  # (E,) int64
    transforms: np.ndarray  # (F, E, 4, 4) float64
    vertices: np.ndarray  # (F, n, 3) float32
    faces: np.ndarray  # (m, 3) int64
    rest_vertices: np.ndarray  # (n, 3) float64
    blends: dict[str, np.ndarray] = field(default_factory=dict)
    name: str = "puppet"
    model: np.ndarray | None = None  # (F, 4, 4) whole-puppet motion, puppet → world

    def __post_init__(self) -> None:
        if self.model is None:
            self.model = np.tile(np.eye(4), (len(self.vertices), 1, 1))
        if len(self.model) != len(self.vertices):
            raise ValueError(f"{len(self.model)} model transforms for {len(self.vertices)} frames")
        if self.fps <= 0 or not math.isfinite(self.fps):
            raise ValueError("a bake needs a positive frame rate")
        f = len(self.vertices)
        if self.transforms.shape[:2] != (f, len(self.element_ids)):
            raise ValueError(f"{f} hull frames but transforms of shape {self.transforms.shape}")
        for key, values in self.blends.items():
            if len(values) != f:
                raise ValueError(f"blend {key!r} has {len(values)} values for {f} frames")

    @property
    def frame_count(self) -> int:
        return int(len(self.vertices))

    @property
    def duration(self) -> float:
        """Seconds the frames cover: each frame is shown for 1 / fps (video semantics)."""
        return self.frame_count / self.fps

    def times(self) -> np.ndarray:
        return np.arange(self.frame_count, dtype=np.float64) / self.fps

    def wait(self, frame: int, timeout: float | None = None) -> Bake:
        """A finished bake has every frame (the same call as :meth:`BakeStream.wait`)."""
        return self


def check_cancel(progress: Progress | None, done: int, total: int) -> None:
    if progress is not None and progress(done, total) is True:
        raise Cancelled("cancelled")


def export_steps(rate: float, fps: float, ticks: int) -> list[int]:
    """Indices of the performance ticks (at ``rate`` Hz) shown at export time f / fps: the
    last tick at or before that time, so a 120 Hz take at 30 fps keeps every 4th tick."""
    if fps <= 0 or rate <= 0:
        raise ValueError("rates must be positive")
    duration = ticks / rate
    count = max(1, int(math.floor(duration * fps + 1e-9)))
    return [min(ticks - 1, int(math.floor(f * rate / fps + 1e-9))) for f in range(count)]


# -- takes -----------------------------------------------------------------------------------
BLEND_NAMES = ("thumb", "index", "middle", "ring", "pinky")


def resimulate(puppet: Puppet, take, config=None, performance=None) -> Iterator:
    """FrameSnapshots of ``take`` replayed through a fresh Performance (the one the studio and
    ``perform`` use): the recorded frames fed tick by tick with their recorded hold/loss,
    through the filter and calibration they were recorded through (when the take says), so
    the hull comes out as it did live."""
    import copy
    from dataclasses import replace

    from app.control.performance import Performance, PerformanceConfig

    if config is None:
        config = PerformanceConfig(rate_hz=take.rate)
    if abs(config.rate_hz - take.rate) > 1e-9:
        raise ValueError(f"the take ticks at {take.rate} Hz, the performance at "
                         f"{config.rate_hz} Hz")
    if take.filters is not None:
        config = replace(config, filters=take.filters)
    profile = copy.deepcopy(take.calibration) if take.calibration is not None else None
    if performance is not None:
        perf = performance
        perf.filter.configure(config.filters)
        if profile is not None:
            perf.calibrator.profile = profile
    else:
        perf = Performance(puppet, config, profile=profile)
    perf.reset()
    for k in range(-take.preroll, take.ticks):
        snap = perf.step(take.frame_at(k), float(take.lost_for[k + take.preroll]))
        if k >= 0:
            yield snap


def fill_inputs(puppet: Puppet, take, config=None) -> None:
    """Re-simulate and store the solver inputs (after slow-motion recording or layering)."""
    from app.takes.take import snapshot_inputs

    rows, mats, ids = [], [], None
    for snap in resimulate(puppet, take, config):
        rows.append(snapshot_inputs(snap))
        mats.append(np.array(snap.element_transforms))
        ids = snap.element_ids
    take.inputs = np.asarray(rows)
    take.element_transforms = np.asarray(mats)
    if ids is not None:
        take.element_ids = np.asarray(ids, dtype=np.int64)


class BakeStream:
    """A bake being made: :meth:`run` (on one thread) re-simulates the take and fills the
    frames in order, while another thread takes each frame as soon as it is there
    (:meth:`wait`) — the video export renders frame k while the skin simulates the frames
    after it. ``frame_count`` and ``fps`` are known up front; the :class:`Bake` itself
    exists once the first frame is in (its later frames are zeros until baked)."""

    def __init__(self, puppet: Puppet, take, fps: float = 30.0, config=None) -> None:
        import threading

        if puppet.hull is None:
            raise ValueError("the puppet has no hull to bake")
        if take.ticks == 0:
            raise ValueError("the take has no frames to bake")
        self.puppet, self.take, self.config = puppet, take, config
        self.fps = float(fps)
        self._keep = export_steps(take.rate, fps, take.ticks)
        self.frame_count = len(self._keep)
        self.bake: Bake | None = None
        self.ready = 0  # frames baked so far
        self.error: BaseException | None = None
        self.seconds = 0.0  # wall time run() took (the bake's cost), once finished
        self.cpu_seconds = 0.0  # its thread's CPU time (what other processes do not stretch)
        self._changed = threading.Condition()
        self._thread: threading.Thread | None = None

    @property
    def duration(self) -> float:
        return self.frame_count / self.fps

    def run(self, progress: Progress | None = None) -> Bake:
        import time

        start, cpu = time.perf_counter(), time.thread_time()
        try:
            bake = self._fill(progress)
        except BaseException as error:
            with self._changed:
                self.error = error
                self._changed.notify_all()
            raise
        self.seconds = time.perf_counter() - start
        self.cpu_seconds = time.thread_time() - cpu
        return bake

    def start(self, progress: Progress | None = None) -> BakeStream:
        """Run on a thread of its own (its error is raised by :meth:`wait`)."""
        import threading

        def work() -> None:
            with contextlib.suppress(BaseException):  # kept in self.error for wait()
                self.run(progress)

        self._thread = threading.Thread(target=work, name="bake", daemon=True)
        self._thread.start()
        return self

    def join(self, timeout: float | None = None) -> None:
        if self._thread is not None:
            self._thread.join(timeout)

    def wait(self, frame: int, timeout: float | None = None) -> Bake | None:
        """The bake once ``frame`` is in it; None when ``timeout`` seconds passed first.
        Raises what stopped the bake (an error, :class:`Cancelled`) if it stopped before."""
        if not 0 <= frame < self.frame_count:
            raise IndexError(f"frame {frame} of {self.frame_count}")
        with self._changed:
            if not self._changed.wait_for(lambda: self.ready > frame or self.error is not None,
                                          timeout):
                return None
            if self.ready > frame:
                return self.bake
            raise self.error  # type: ignore[misc]

    def _fill(self, progress: Progress | None) -> Bake:
        puppet, take, keep = self.puppet, self.take, self._keep
        wanted: dict[int, list[int]] = {}
        for f, tick in enumerate(keep):
            wanted.setdefault(tick, []).append(f)
        last = max(keep)
        frames = self.frame_count
        bake: Bake | None = None
        for tick, snap in enumerate(resimulate(puppet, take, self.config)):
            if tick in wanted:
                if bake is None:
                    ids = np.asarray(snap.element_ids, dtype=np.int64).copy()
                    bake = Bake(
                        fps=self.fps, element_ids=ids,
                        transforms=np.tile(np.eye(4), (frames, len(ids), 1, 1)),
                        vertices=np.zeros((frames, *snap.vertices.shape), dtype=np.float32),
                        faces=np.asarray(puppet.hull.faces, dtype=np.int64),
                        rest_vertices=np.asarray(puppet.hull.vertices, dtype=np.float64),
                        blends={name: np.zeros(frames) for name in ("mouth", *BLEND_NAMES)},
                        name=puppet.name or "puppet", model=np.tile(np.eye(4), (frames, 1, 1)))
                for f in wanted[tick]:
                    bake.vertices[f] = snap.vertices
                    bake.transforms[f] = snap.element_transforms
                    bake.model[f] = snap.puppet_transform
                    # blend values clipped to 0..1 as they come
                    bake.blends["mouth"][f] = min(max(snap.aperture, 0.0), 1.0)
                    for i, name in enumerate(BLEND_NAMES):
                        bake.blends[name][f] = min(max(snap.openness[i], 0.0), 1.0)
                with self._changed:
                    self.bake = bake
                    self.ready = wanted[tick][-1] + 1
                    self._changed.notify_all()
            check_cancel(progress, tick + 1, last + 1)
            if tick >= last:
                break
        assert bake is not None
        return bake


def bake_take(puppet: Puppet, take, fps: float = 30.0, config=None,
              progress: Progress | None = None) -> Bake:
    """Re-simulate ``take`` and keep the frames shown at ``fps`` (the skin still steps at the
    take's own rate). Blend values: ``mouth`` (the glove's aperture), one per finger (its
    openness), clipped to 0..1."""
    return BakeStream(puppet, take, fps, config).run(progress)


# -- baking once -------------------------------------------------------------------------------
def simulation_key(puppet: Puppet, take, *extra: object) -> str:
    """A fingerprint of everything that decides the hull a take re-simulates to: the take's
    frames, schedule, losses, rate, pre-roll and what it was recorded through; the puppet's
    hull, inner layer, rig, hand, finger connections, calibration, skin parameters and
    expressions; and ``extra`` (the hand-model switch, the rate). Its name, where it sits on
    the timeline, the puppet's name or file are left out, so changing those re-bakes
    nothing, while any change the simulation would notice gives another key."""
    import hashlib
    import pickle

    hull, inner = puppet.hull, puppet.inner_layer
    state = (
        take.rate, take.preroll, take.frames, take.filters, take.calibration,
        np.asarray(take.schedule).tobytes(), np.asarray(take.lost_for).tobytes(),
        None if hull is None else (hull.vertices.tobytes(), hull.faces.tobytes()),
        None if inner is None else (inner.points.tobytes(), inner.vertex_to_inner.tobytes(),
                                    inner.outer_offsets.tobytes()),
        puppet.rig, puppet.hand, puppet.fingers, puppet.glove_profile, puppet.skin,
        puppet.expressions, extra)
    return hashlib.sha256(pickle.dumps(state, protocol=5)).hexdigest()


class BakeCache:
    """Finished bakes by :func:`simulation_key`, the least recently used dropped beyond
    ``budget`` bytes (``size(value)`` says how many a value holds). Thread-safe: a job puts,
    the GUI looks."""

    def __init__(self, budget: int = 512 << 20,
                 size: Callable[[object], int] = lambda value: 0) -> None:
        import threading
        from collections import OrderedDict

        self.budget = budget
        self._size = size
        self._items: OrderedDict[str, object] = OrderedDict()
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def get(self, key: str) -> object | None:
        with self._lock:
            value = self._items.get(key)
            if value is None:
                self.misses += 1
                return None
            self._items.move_to_end(key)
            self.hits += 1
            return value

    def put(self, key: str, value: object) -> None:
        with self._lock:
            self._items[key] = value
            self._items.move_to_end(key)
            while len(self._items) > 1 and self._total() > self.budget:
                self._items.popitem(last=False)

    def _total(self) -> int:
        return sum(self._size(v) for v in self._items.values())

    def bytes(self) -> int:
        with self._lock:
            return self._total()

    def __len__(self) -> int:
        return len(self._items)

    def clear(self) -> None:
        with self._lock:
            self._items.clear()
