"""Video and PNG-sequence export of a baked take: frames rendered offscreen with the main
view's look (``app.widgets.offscreen_render``, OpenGL through Qt) and written by the Qt-free
writers in ``app.takes.export_video``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.takes.bake import Bake, Progress
from app.takes.export_video import write_mp4, write_png_sequence
from app.widgets.offscreen_render import OffscreenRenderer, take_bounds


def export_video(path: str | Path, puppet, bake: Bake, size: tuple[int, int] = (640, 360),
                 progress: Progress | None = None) -> Path:
    """Render ``bake`` offscreen at ``size`` and write ``path``: ``.mp4`` → H.264 video at the
    bake's fps; a folder name or ``.png`` → PNG sequence (``NAME.png`` → folder ``NAME/``)."""
    target = Path(path)
    mp4 = target.suffix.lower() == ".mp4"
    if mp4 and (size[0] % 2 or size[1] % 2):
        raise ValueError(f"MP4 needs an even width and height, not {size[0]}x{size[1]}")
    if puppet.hull is None:
        raise ValueError("the puppet has no hull to render")
    with OffscreenRenderer(puppet.hull, *size) as renderer:
        renderer.frame_bounds(take_bounds(bake.vertices, bake.model,
                                          stride=max(1, bake.frame_count // 60)))

        def render(f: int) -> np.ndarray:
            return renderer.render(bake.vertices[f], bake.model[f])

        if mp4:
            return write_mp4(target, bake.frame_count, bake.fps, render, progress)
        folder = target.with_suffix("") if target.suffix.lower() == ".png" else target
        return write_png_sequence(folder, bake.frame_count, render, progress)
