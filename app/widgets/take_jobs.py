"""The studio's take machinery off the GUI thread: recording inside the live frame worker, and
background jobs (re-simulating a take for playback, baking one for export).

Recording: :class:`SessionRecorder` sends the live session StartRecording / StopRecording
commands; the session steps the armed :class:`TakeRecording` in place of its performance on
the worker thread, and the finished take comes back through the command's future (no Python
object travels through a queued signal, PYSIDE-3124).

Jobs: :class:`BackgroundJob` is a plain ``threading.Thread`` the GUI polls (progress, result,
error) with a cancel flag; it never touches Qt. ``stop()`` joins it, so none is left running.
"""

from __future__ import annotations

import copy
import dataclasses
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from app.control.live_session import LiveSession, StartRecording, StopRecording
from app.model.events import DocumentEvents
from app.model.puppet import Puppet
from app.takes.bake import Bake, BakeCache, Cancelled
from app.takes.take import PerformanceTake, TakeRecording

DISPLAY_HZ = 60.0  # playback keeps frames at most this often (memory: a frog tick is 55 kB)


def puppet_for_thread(puppet: Puppet) -> Puppet:
    """A puppet another thread may simulate while the GUI edits the original: its own rig,
    hand, fingers, skin and profile (hull and inner layer are only read)."""
    return dataclasses.replace(
        puppet, rig=copy.deepcopy(puppet.rig), hand=copy.deepcopy(puppet.hand),
        fingers=copy.deepcopy(puppet.fingers), skin=copy.deepcopy(puppet.skin),
        glove_profile=copy.deepcopy(puppet.glove_profile), events=DocumentEvents())


# -- recording on the worker thread ---------------------------------------------------------
RECORD_WAIT = 5.0  # s the GUI waits for the worker to start or stop a recording


class SessionRecorder:
    """Records takes from a running live session by commands: the recording is built and
    stepped on the worker thread, and the finished take comes back through the command's
    future, so no object of the worker is swapped or proxied from the GUI thread."""

    def __init__(self, session: LiveSession) -> None:
        self.session = session

    def begin(self, **options) -> TakeRecording:
        """Start a recording (the performance restarts from rest). ValueError when the
        options are refused (no such channel, a bad speed)."""
        # the countdown runs on the wall clock: "3 s" are three real seconds, however fast
        # the worker manages to tick
        options.setdefault("clock", time.monotonic)
        command = self.session.submit(
            StartRecording(lambda performance: TakeRecording(performance, **options)))
        try:
            recording = command.done.result(timeout=RECORD_WAIT)
        except TimeoutError:
            raise ValueError("the performance is not running") from None
        assert isinstance(recording, TakeRecording)
        return recording

    def finish(self) -> PerformanceTake | None:
        """Stop and return the take (None when nothing was recording or no tick was kept)."""
        command = self.session.submit(StopRecording())
        try:
            take = command.done.result(timeout=RECORD_WAIT)
        except TimeoutError:
            return None
        return take if take is not None and take.ticks > 0 else None


# -- background jobs -------------------------------------------------------------------------
class BackgroundJob:
    """Runs ``work(job)`` on a thread. ``work`` reports with :meth:`report` (which raises
    :class:`Cancelled` once :meth:`cancel` was called) and returns the result."""

    def __init__(self, work: Callable[[BackgroundJob], object], name: str = "take job") -> None:
        self._work = work
        self._cancel = threading.Event()
        self._lock = threading.Lock()
        self._progress = (0, 1)
        self.stage = ""
        self.result: object = None
        self.error: BaseException | None = None
        self.cancelled = False
        # something the work hands over before it ends (the video export's BakeStream,
        # rendered from while the bake goes on): see hand_over / wait_handed
        self.handed: object = None
        self._handed = threading.Event()
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)

    def start(self) -> BackgroundJob:
        self._thread.start()
        return self

    def _run(self) -> None:
        try:
            self.result = self._work(self)
        except Cancelled:
            self.cancelled = True
        except Exception as error:  # shown to the user by the GUI, never a silent death
            self.error = error
        finally:
            self._handed.set()  # nothing more will be handed over

    def hand_over(self, value: object) -> None:
        """Give the GUI ``value`` while the work goes on."""
        self.handed = value
        self._handed.set()

    @property
    def handed_over(self) -> bool:
        """Something was handed over — or the work has ended (then ``handed`` may be None)."""
        return self._handed.is_set()

    def report(self, done: int, total: int, stage: str | None = None) -> bool:
        with self._lock:
            self._progress = (int(done), max(1, int(total)))
            if stage is not None:
                self.stage = stage
        if self._cancel.is_set():
            raise Cancelled("cancelled")
        return False

    def progress(self) -> tuple[int, int]:
        with self._lock:
            return self._progress

    @property
    def running(self) -> bool:
        return self._thread.is_alive()

    @property
    def done(self) -> bool:
        return self._thread.ident is not None and not self._thread.is_alive()

    def cancel(self) -> None:
        self._cancel.set()

    @property
    def cancel_requested(self) -> bool:
        return self._cancel.is_set()

    def stop(self, timeout: float = 30.0) -> bool:
        """Cancel and wait for the thread; True when it has ended."""
        self.cancel()
        if self._thread.ident is not None:
            self._thread.join(timeout)
        return not self._thread.is_alive()


@dataclass
class PlaybackFrames:
    """Baked hull frames of one take for the timeline (every ``stride``-th tick), filled by a
    job while the GUI shows them; ``complete`` once every frame is there (then it may be
    cached and shown again without re-simulating)."""

    rate: float
    ticks: int
    stride: int
    frames: list[np.ndarray] = dataclasses.field(default_factory=list)
    complete: bool = False
    key: str = ""

    def ready_ticks(self) -> int:
        return self.ticks if self.complete else min(self.ticks, len(self.frames) * self.stride)

    def frame(self, tick: int) -> np.ndarray | None:
        i = tick // self.stride
        frames = self.frames
        return frames[i] if i < len(frames) else None

    @property
    def nbytes(self) -> int:
        return sum(f.nbytes for f in self.frames)


def playback_cache(budget: int = 512 << 20) -> BakeCache:
    """Baked playback frames by simulation key (about 33 MB per 10 s of the frog)."""
    return BakeCache(budget, size=lambda frames: frames.nbytes)  # type: ignore[attr-defined]


def simulate_for_playback(make_take: Callable[[], PerformanceTake],
                          make_performance: Callable[[float], object],
                          cache: BakeCache | None = None,
                          key_of: Callable[[PerformanceTake], str] | None = None) -> tuple[
                              PlaybackFrames, BackgroundJob]:
    """Start baking the take ``make_take()`` gives (on the job's thread) into
    :class:`PlaybackFrames`; returns (frames, job). With a ``cache`` and ``key_of(take)``
    (:func:`app.takes.bake.simulation_key`), a take baked before under the same key comes
    back complete at once, and nothing is simulated: a bake is made once."""
    from app.takes.bake import resimulate

    holder: dict[str, PlaybackFrames] = {}
    ready = threading.Event()

    def work(job: BackgroundJob) -> PlaybackFrames:
        try:
            take = make_take()
            key = key_of(take) if cache is not None and key_of is not None else ""
            kept = cache.get(key) if key and cache is not None else None
            frames = kept if isinstance(kept, PlaybackFrames) else PlaybackFrames(
                take.rate, take.ticks, max(1, int(take.rate // DISPLAY_HZ)), key=key)
            holder["frames"] = frames
        finally:
            ready.set()
        if frames.complete:
            job.report(take.ticks, take.ticks, "baked")
            return frames
        performance = make_performance(take.rate)
        for tick, snap in enumerate(resimulate(performance.puppet, take, performance.config,
                                               performance)):
            if tick % frames.stride == 0:
                frames.frames.append(np.array(snap.vertices, dtype=np.float32))
            job.report(tick + 1, take.ticks, "simulating")
        frames.complete = True
        if key and cache is not None:
            cache.put(key, frames)
        return frames

    job = BackgroundJob(work, "take playback").start()
    ready.wait()
    if "frames" not in holder:  # composing the take failed: the job holds the error
        job.stop()
        raise job.error if job.error is not None else ValueError("the take cannot be played")
    return holder["frames"], job


# -- export ------------------------------------------------------------------------------------
EXPORT_FORMATS = {"glb": ".glb", "bvh": ".bvh", "mp4": ".mp4", "png": ".png"}
BAKE_SHARE = 0.7  # of the progress bar: re-simulation; the rest is writing


@dataclass(frozen=True)
class ExportOptions:
    path: Path
    kind: str  # "glb" | "bvh" | "mp4" | "png"
    fps: float = 30.0
    size: tuple[int, int] = (640, 360)
    # 4: edges smoothed by multisampling, as the main view draws them; 0: none — about 3x
    # less rendering work without a graphics card (Mesa's software renderer), stepped edges
    samples: int = 4


def target_path(options: ExportOptions) -> Path:
    """What ends up on disk: the file, or the PNG sequence's folder."""
    if options.kind == "png":
        return options.path.with_suffix("") if options.path.suffix.lower() == ".png" \
            else options.path
    return options.path


def _bake_bytes(bake: object) -> int:
    assert isinstance(bake, Bake)
    return int(bake.vertices.nbytes + bake.transforms.nbytes)


# Bakes for export by simulation key and frame rate: exporting the same take again (GLB,
# then MP4) simulates nothing; an edit the simulation sees gives another key.
EXPORT_BAKES = BakeCache(256 << 20, size=_bake_bytes)


def bake_and_write(puppet: Puppet, make_take: Callable[[], PerformanceTake],
                   options: ExportOptions, cache: BakeCache | None = EXPORT_BAKES
                   ) -> BackgroundJob:
    """Bake (or take the bake from ``cache``) and (GLB / BVH) write on a thread. Video is
    rendered with OpenGL, which belongs to the GUI thread: for MP4 / PNG the job hands over
    (:meth:`BackgroundJob.hand_over`) a :class:`~app.takes.bake.BakeStream` as soon as the
    bake starts — the GUI renders each frame as it comes — or the cached :class:`Bake`; its
    result is the finished bake. A bake is read, never changed, by the exporters."""
    from app.takes.bake import BakeStream, bake_take, simulation_key

    def work(job: BackgroundJob) -> Bake | Path:
        take = make_take()
        steps = 1000

        def baking(done: int, total: int) -> bool:
            return job.report(int(BAKE_SHARE * steps * done / max(1, total)), steps,
                              "simulating")

        def writing(done: int, total: int) -> bool:
            share = BAKE_SHARE + (1 - BAKE_SHARE) * done / max(1, total)
            return job.report(int(steps * share), steps, "writing")

        key = simulation_key(puppet, take, "export", float(options.fps))
        kept = cache.get(key) if cache is not None else None
        video = options.kind in ("mp4", "png")
        if isinstance(kept, Bake):
            bake = kept
            job.report(int(BAKE_SHARE * steps), steps, "simulating")
            if video:
                job.hand_over(bake)
        elif video:
            stream = BakeStream(puppet, take, options.fps)
            job.hand_over(stream)
            bake = stream.run(progress=lambda done, total: job.report(done, total,
                                                                      "simulating"))
        else:
            bake = bake_take(puppet, take, options.fps, progress=baking)
        if kept is None and cache is not None:
            cache.put(key, bake)
        if options.kind == "glb":
            from app.takes.export_glb import export_glb

            export_glb(options.path, puppet, bake, writing)
            return options.path
        if options.kind == "bvh":
            from app.takes.export_bvh import export_bvh

            export_bvh(options.path, puppet, bake, writing)
            return options.path
        return bake

    return BackgroundJob(work, "take export").start()
