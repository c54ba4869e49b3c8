"""Video export of a baked take: MP4 (H.264 through imageio-ffmpeg) or a PNG sequence, from
frames rendered offscreen (``app.widgets.offscreen_render``) — or from any ``render(f)``
function giving (H, W, 3) uint8 frames, so this module itself needs no Qt.

MP4: yuv420p needs even sizes, so odd widths/heights are refused up front. The file is made
under a temporary name and moved into place only when complete; a PNG sequence goes to a
temporary folder renamed at the end. Cancel (the progress callback returns True) leaves
nothing behind.
"""

from __future__ import annotations

import contextlib
import os
import queue
import shutil
import threading
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numba import njit

from app.takes.bake import Cancelled, Progress, check_cancel

Render = Callable[[int], np.ndarray]


def parse_size(text: str) -> tuple[int, int]:
    """"WxH" → (W, H); raises ValueError with a readable message."""
    w, sep, h = text.lower().partition("x")
    try:
        size = (int(w), int(h))
    except ValueError:
        size = (0, 0)
    if not sep or size[0] <= 0 or size[1] <= 0:
        raise ValueError(f"size {text!r} should look like 640x360")
    return size


# H.264 settings: "veryfast" costs about half of x264's default "medium" per frame for a
# file ~20 % larger; "animation" suits large flat areas (the gradient, the clay). CRF 18 is
# visually lossless for such content (imageio's quality=8 meant CRF 10: ~2x the bits).
PRESET = "veryfast"
TUNE = "animation"
CRF = 18
# x264 on one thread: its frame threads cost ~10 % more CPU for the same bits, and a frame
# takes ~4 ms — far ahead of the frames it is fed, on cores the bake and the renderer need
THREADS = 1
QUEUE = 4  # frames waiting for ffmpeg: rendering goes on while the encoder catches up


class _Encoder:
    """ffmpeg (libx264) fed through its stdin pipe from a thread of its own: the pipe write
    (which blocks while ffmpeg is busy) releases the GIL, so the next frame is rendered while
    ffmpeg — another process, with threads of its own — encodes this one."""

    def __init__(self, path: Path, size: tuple[int, int], fps: float,
                 finish: Callable[[object], np.ndarray] | None = None, nice: int = 0) -> None:
        import imageio_ffmpeg

        self._finish = finish
        self._frames = imageio_ffmpeg.write_frames(
            str(path), size, pix_fmt_in="rgb24", pix_fmt_out="yuv420p", fps=fps,
            codec="libx264", quality=None, macro_block_size=1, ffmpeg_log_level="error",
            output_params=["-preset", PRESET, "-tune", TUNE, "-crf", str(CRF),
                           "-threads", str(THREADS)])
        self._queue: queue.Queue[object] = queue.Queue(maxsize=QUEUE)
        self.error: BaseException | None = None
        self._started = threading.Event()
        self._thread = threading.Thread(target=self._feed, args=(nice,), name="mp4 encoder",
                                        daemon=True)
        self._thread.start()
        self._started.wait()
        if self.error is not None:
            raise self.error

    def _feed(self, nice: int) -> None:
        try:
            if nice:  # this thread, and ffmpeg started from it, at a lower priority
                with contextlib.suppress(OSError, AttributeError):
                    os.setpriority(os.PRIO_PROCESS, 0, min(19, os.getpriority(
                        os.PRIO_PROCESS, 0) + nice))
            self._frames.send(None)  # starts ffmpeg
        except BaseException as error:  # noqa: BLE001 - handed to the caller
            self.error = error
            return
        finally:
            self._started.set()
        while True:
            frame = self._queue.get()
            if frame is None:
                return
            if self.error is None:
                try:
                    self._frames.send(frame if self._finish is None else self._finish(frame))
                except BaseException as error:  # noqa: BLE001 - handed to the caller
                    self.error = error

    def put(self, frame) -> None:
        """Queue ``frame``: an (H, W, 3) picture, or what ``finish`` makes one of."""
        if self.error is not None:
            raise self.error
        self._queue.put(np.ascontiguousarray(frame) if self._finish is None else frame)

    def close(self) -> None:
        """Wait for every frame to be written and ffmpeg to finish the file."""
        self._queue.put(None)
        self._thread.join()
        self._frames.close()
        if self.error is not None:
            raise self.error


def write_mp4(path: str | Path, frames: int, fps: float, render: Callable[[int], object],
              progress: Progress | None = None,
              timings: dict[str, float] | None = None,
              finish: Callable[[object], np.ndarray] | None = None,
              size: tuple[int, int] | None = None, nice: int = 0) -> Path:
    """Render ``frames`` frames and encode them as H.264 (yuv420p) at ``fps``. ``finish``
    (when given) turns what ``render`` gives into the (H, W, 3) frame of ``size`` (W, H) on
    the encoder's thread, beside the rendering of the next one. ``timings`` (when given)
    gets "render" — seconds spent in ``render`` — and "encode" — the CPU seconds ffmpeg
    took (its own process). ``nice``: how much lower the encoding's priority is (ffmpeg and
    the thread feeding it), to leave the cores to other work first."""
    target = Path(path)
    temp = target.with_name(f".{target.stem}.{os.getpid()}.partial{target.suffix}")
    children = _children_cpu()
    encoder: _Encoder | None = None
    ok = False
    rendering = 0.0
    try:
        for f in range(frames):
            start = time.perf_counter()
            image = render(f)
            rendering += time.perf_counter() - start
            if encoder is None:
                shape = size or (image.shape[1], image.shape[0])  # type: ignore[attr-defined]
                if shape[0] % 2 or shape[1] % 2:
                    raise ValueError("MP4 needs an even width and height")
                encoder = _Encoder(temp, shape, fps, finish, nice)
            encoder.put(image)
            check_cancel(progress, f + 1, frames)
        if encoder is None:
            raise ValueError("an MP4 needs at least one frame")
        encoder.close()
        os.replace(temp, target)
        ok = True
    finally:
        if not ok:
            if encoder is not None:
                with contextlib.suppress(BaseException):
                    encoder.close()
            temp.unlink(missing_ok=True)
    if timings is not None:
        timings["render"] = timings.get("render", 0.0) + rendering
        timings["encode"] = timings.get("encode", 0.0) + _children_cpu() - children
    return target


def _children_cpu() -> float:
    """CPU seconds of this process's finished child processes (ffmpeg, once it has quit)."""
    try:
        import resource
    except ImportError:  # not on this platform: no encode figure
        return 0.0
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


# -- per-frame helpers of the offscreen renderer (numba, GIL released: a bake thread runs on) --
@njit(cache=True, nogil=True)
def _area_normals_kernel(vertices: np.ndarray, faces: np.ndarray, out: np.ndarray) -> None:
    n = vertices.shape[0]
    acc = np.zeros((n, 3))
    for t in range(faces.shape[0]):
        a, b, c = faces[t, 0], faces[t, 1], faces[t, 2]
        ux = np.float64(vertices[b, 0]) - vertices[a, 0]
        uy = np.float64(vertices[b, 1]) - vertices[a, 1]
        uz = np.float64(vertices[b, 2]) - vertices[a, 2]
        wx = np.float64(vertices[c, 0]) - vertices[a, 0]
        wy = np.float64(vertices[c, 1]) - vertices[a, 1]
        wz = np.float64(vertices[c, 2]) - vertices[a, 2]
        nx = uy * wz - uz * wy  # |n| = 2 * area: area weighting
        ny = uz * wx - ux * wz
        nz = ux * wy - uy * wx
        for corner in (a, b, c):
            acc[corner, 0] += nx
            acc[corner, 1] += ny
            acc[corner, 2] += nz
    for i in range(n):
        length = np.sqrt(acc[i, 0] ** 2 + acc[i, 1] ** 2 + acc[i, 2] ** 2)
        if length > 1e-30:
            out[i, 0] = acc[i, 0] / length
            out[i, 1] = acc[i, 1] / length
            out[i, 2] = acc[i, 2] / length
        else:  # a vertex on no face
            out[i, 0], out[i, 1], out[i, 2] = 0.0, 1.0, 0.0


def shading_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(n, 3) float32 area-weighted unit vertex normals — the main view's shading normals
    (numpy reference: ``app.control.live_session.area_normals``), ~20x faster."""
    v = np.ascontiguousarray(vertices, dtype=np.float32)
    out = np.empty_like(v)
    _area_normals_kernel(v, np.ascontiguousarray(faces, dtype=np.int64), out)
    return out


@njit(cache=True, nogil=True)
def _over_kernel(rgba: np.ndarray, background: np.ndarray, out: np.ndarray) -> None:
    h = rgba.shape[0]
    for y in range(h):
        src = h - 1 - y  # GL rows run bottom-up
        for x in range(rgba.shape[1]):
            keep = 255 - np.int32(rgba[src, x, 3])
            for k in range(3):
                # round(keep * bg / 255) without a division (exact for 0..255 * 255)
                t = keep * np.int32(background[y, x, k]) + 128
                value = np.int32(rgba[src, x, k]) + ((t + (t >> 8)) >> 8)
                out[y, x, k] = min(value, 255)


def over_background(rgba: np.ndarray, background: np.ndarray) -> np.ndarray:
    """The picture of a premultiplied, bottom-up (H, W, 4) ``rgba`` frame (as glReadPixels
    gives it) laid over a top-down (H, W, 3) ``background``: rgb + (1 - alpha) * background.
    Resolving multisampled coverage into alpha and laying it over the background afterwards
    gives what drawing over the background gives, to rounding — without drawing the
    background into every frame."""
    out = np.empty(background.shape, dtype=np.uint8)
    _over_kernel(np.ascontiguousarray(rgba, dtype=np.uint8),
                 np.ascontiguousarray(background, dtype=np.uint8), out)
    return out


def over_background_reference(rgba: np.ndarray, background: np.ndarray) -> np.ndarray:
    """numpy reference of :func:`over_background`."""
    top_down = np.asarray(rgba, dtype=np.int32)[::-1]
    keep = 255 - top_down[:, :, 3:4]
    value = top_down[:, :, :3] + (2 * keep * np.asarray(background, dtype=np.int32) + 255) // 510
    return np.minimum(value, 255).astype(np.uint8)


def write_png_sequence(folder: str | Path, frames: int, render: Render,
                       progress: Progress | None = None, prefix: str = "frame_") -> Path:
    """``folder/frame_0000.png`` … (the folder must not exist yet or be empty)."""
    from PIL import Image

    target = Path(folder)
    if target.exists() and any(target.iterdir()):
        raise ValueError(f"{target} is not empty; choose a new folder for the PNG sequence")
    temp = target.with_name(f".{target.name}.{os.getpid()}.partial")
    shutil.rmtree(temp, ignore_errors=True)
    temp.mkdir(parents=True)
    try:
        digits = max(4, len(str(frames - 1)))
        for f in range(frames):
            Image.fromarray(render(f)).save(temp / f"{prefix}{f:0{digits}d}.png")
            check_cancel(progress, f + 1, frames)
        if target.exists():
            target.rmdir()
        os.replace(temp, target)
    except BaseException:
        shutil.rmtree(temp, ignore_errors=True)
        raise
    return target


__all__ = ["Cancelled", "over_background", "parse_size", "shading_normals", "write_mp4",
           "write_png_sequence"]
