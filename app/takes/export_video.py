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
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np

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


def write_mp4(path: str | Path, frames: int, fps: float, render: Render,
              progress: Progress | None = None, quality: int = 8) -> Path:
    import imageio.v2 as imageio

    target = Path(path)
    temp = target.with_name(f".{target.stem}.{os.getpid()}.partial{target.suffix}")
    writer = imageio.get_writer(temp, format="FFMPEG", mode="I", fps=fps, codec="libx264",
                                quality=quality, pixelformat="yuv420p", macro_block_size=1,
                                ffmpeg_log_level="error")
    ok = False
    try:
        for f in range(frames):
            image = render(f)
            if image.shape[0] % 2 or image.shape[1] % 2:
                raise ValueError("MP4 needs an even width and height")
            writer.append_data(image)
            check_cancel(progress, f + 1, frames)
        writer.close()
        os.replace(temp, target)
        ok = True
    finally:
        if not ok:
            with contextlib.suppress(Exception):
                writer.close()
            temp.unlink(missing_ok=True)
    return target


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


__all__ = ["Cancelled", "parse_size", "write_mp4", "write_png_sequence"]
