"""Video and PNG-sequence export of a baked take: frames rendered offscreen with the main
view's look (``app.widgets.offscreen_render``, OpenGL through Qt) and written by the Qt-free
writers in ``app.takes.export_video``.

The look is the main view's (:func:`view_look`): its camera — where it looks from, how near,
its field of view; a video narrower than the view widens the field so it still shows all the
view shows — and its floor grid when the view shows it. The command line uses the main view's
start look (:func:`start_look`: the camera the view opens the puppet with, the floor). Only a
look without a camera frames the whole take (and so waits for the whole bake first).
"""

from __future__ import annotations

import contextlib
import copy
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from app.takes.bake import Bake, BakeStream, Progress, check_cancel
from app.takes.export_video import write_mp4, write_png_sequence
from app.widgets.camera import OrbitCamera
from app.widgets.offscreen_render import OffscreenRenderer, floor_grid, take_bounds


@dataclass
class ViewLook:
    """What the video copies from a view: its camera (None: frame the take), the aspect it
    was seen at, and whether the floor grid shows."""

    camera: OrbitCamera | None = None
    aspect: float = 16 / 9
    floor: bool = True


def view_look(viewport) -> ViewLook:
    """A snapshot of ``viewport``'s look (a PuppetViewport: the main view)."""
    width, height = max(1, viewport.width()), max(1, viewport.height())
    return ViewLook(camera=copy.deepcopy(viewport.camera), aspect=width / height,
                    floor=bool(viewport.floor_visible))


def video_camera(look: ViewLook, aspect: float) -> OrbitCamera | None:
    """The view's camera for a video of ``aspect``: the same eye, target and vertical field —
    widened when the video is narrower than the view, so the sides the view shows stay in."""
    if look.camera is None:
        return None
    camera = copy.deepcopy(look.camera)
    if aspect < look.aspect:
        half = math.atan(math.tan(camera.fov_y / 2.0) * look.aspect / aspect)
        camera.fov_y = min(2.0 * half, math.radians(170.0))
    return camera


def start_look(puppet, aspect: float = 16 / 9) -> ViewLook:
    """The main view's look when it has just opened ``puppet``: framed on the hull at
    ``aspect``, the floor shown (what the studio's export copies before the user turns the
    view)."""
    camera = OrbitCamera()
    if puppet.hull is not None:
        camera.frame(puppet.hull.bounds, aspect)
    return ViewLook(camera=camera, aspect=aspect, floor=True)


WAIT_S = 0.05  # while a frame is still being baked: how often progress (and Cancel) is heard
# While the bake runs on another thread, Python hands the GIL over every SWITCH_S (default
# 5 ms) at most: each GL call the renderer makes releases it, and getting it back could wait
# that long — a frame's ~25 calls stalled by the bake's Python. A short interval interleaves
# the two threads finely (the numba kernels themselves run without the GIL).
SWITCH_S = 0.0005


def export_video(path: str | Path, puppet, bake: Bake | BakeStream,
                 size: tuple[int, int] = (640, 360), progress: Progress | None = None,
                 look: ViewLook | None = None, samples: int = 4,
                 timings: dict[str, float] | None = None) -> Path:
    """Render ``bake`` offscreen at ``size`` with ``look`` (the main view's; by default the
    main view's starting look) and write ``path``: ``.mp4`` → H.264 video at the bake's fps; a
    folder name or ``.png`` → PNG sequence (``NAME.png`` → folder ``NAME/``).

    ``bake`` may still be being made (a :class:`BakeStream` running on another thread):
    each frame is rendered as soon as it is baked, so the simulation, the drawing and the
    encoding (ffmpeg, its own process) run at once. Only without a view's camera, which
    frames the whole take, are all frames waited for first. ``timings`` (when given) gets
    "render" (seconds drawing and reading back), "encode" (ffmpeg's CPU seconds, MP4) and
    "bake_wait" (seconds waiting for frames still being simulated), "render_cpu" (this
    thread's CPU seconds drawing)."""
    target = Path(path)
    mp4 = target.suffix.lower() == ".mp4"
    if mp4 and (size[0] % 2 or size[1] % 2):
        raise ValueError(f"MP4 needs an even width and height, not {size[0]}x{size[1]}")
    if puppet.hull is None:
        raise ValueError("the puppet has no hull to render")
    look = look or ViewLook()
    waiter = _Waiter(bake, progress)
    switch = sys.getswitchinterval()
    if isinstance(bake, BakeStream):
        sys.setswitchinterval(min(switch, SWITCH_S))
    try:
        return _export(target, mp4, puppet, waiter, size, progress, look, samples, timings)
    finally:
        sys.setswitchinterval(switch)


# While a bake streams in, the skin's re-simulation on its one thread is the export's
# longest part: the renderer's Mesa threads and ffmpeg run at this much lower priority
# (nice), so on a machine with few cores they take what the bake leaves instead of
# sharing a core with it (they keep up: drawing and encoding a frame take less than baking it)
YIELD_NICE = 10


def rasterizer_threads() -> set[int]:
    """Thread ids of this process's Mesa rasterizer threads (llvmpipe's; Linux only)."""
    try:
        tasks = os.listdir("/proc/self/task")
    except OSError:
        return set()
    found = set()
    for tid in tasks:
        with contextlib.suppress(OSError):
            if Path(f"/proc/self/task/{tid}/comm").read_text().startswith("llvmpipe"):
                found.add(int(tid))
    return found


def yield_to_the_bake(threads: set[int]) -> None:
    """Lower the priority of ``threads`` by YIELD_NICE (where the platform can)."""
    for tid in threads:
        with contextlib.suppress(OSError, AttributeError):
            os.setpriority(os.PRIO_PROCESS, tid,
                           min(19, os.getpriority(os.PRIO_PROCESS, tid) + YIELD_NICE))


class _Waiter:
    """Frames of a bake (finished or streaming in) and the seconds spent waiting for them."""

    def __init__(self, bake: Bake | BakeStream, progress: Progress | None) -> None:
        self.bake, self.progress = bake, progress
        self.streaming = isinstance(bake, BakeStream)
        self.frame_count, self.fps = bake.frame_count, bake.fps
        self.waited = 0.0

    def __call__(self, f: int) -> Bake:
        start = time.perf_counter()
        try:
            while (done := self.bake.wait(f, WAIT_S)) is None:
                # the window repaints, Cancel is heard
                check_cancel(self.progress, f, self.frame_count)
            return done
        finally:
            self.waited += time.perf_counter() - start


def _export(target: Path, mp4: bool, puppet, baked: _Waiter, size: tuple[int, int],
            progress: Progress | None, look: ViewLook, samples: int,
            timings: dict[str, float] | None) -> Path:
    frames = baked.frame_count
    drawing = 0.0  # CPU seconds of this thread in the renderer (Mesa's own threads not in)
    verts = np.asarray(puppet.hull.vertices, dtype=np.float64)
    floor = floor_grid(np.array([verts.min(axis=0), verts.max(axis=0)])) if look.floor \
        else None
    camera = video_camera(look, size[0] / size[1])
    before = rasterizer_threads()
    with OffscreenRenderer(puppet.hull, *size, samples=samples, camera=camera,
                           floor=floor) as renderer:
        if baked.streaming:
            yield_to_the_bake(rasterizer_threads() - before)  # this context's own
        if camera is None:
            whole = baked(frames - 1)
            renderer.frame_bounds(take_bounds(whole.vertices, whole.model,
                                              stride=max(1, frames // 60)))

        def render(f: int, raw: bool = False):
            nonlocal drawing
            b = baked(f)
            cpu = time.thread_time()
            draw = renderer.render_raw if raw else renderer.render
            image = draw(b.vertices[f], b.model[f])
            drawing += time.thread_time() - cpu
            return image

        spent: dict[str, float] = {}
        before = baked.waited  # waiting inside render() is no drawing
        if mp4:
            # the frame is laid over the background on the encoder's thread
            out = write_mp4(target, frames, baked.fps, lambda f: render(f, raw=True),
                            progress, timings=spent, finish=renderer.finish, size=size,
                            nice=YIELD_NICE if baked.streaming else 0)
        else:
            folder = target.with_suffix("") if target.suffix.lower() == ".png" else target
            start = time.perf_counter()
            out = write_png_sequence(folder, frames, render, progress)
            spent["render"] = time.perf_counter() - start
    if timings is not None:
        waited = baked.waited
        timings["bake_wait"] = timings.get("bake_wait", 0.0) + waited
        timings["render"] = timings.get("render", 0.0) + max(
            0.0, spent.get("render", 0.0) - (waited - before))
        timings["encode"] = timings.get("encode", 0.0) + spent.get("encode", 0.0)
        timings["render_cpu"] = timings.get("render_cpu", 0.0) + drawing
    return out
