"""Helpers for the camera tests: hands built from known joint angles (in view coordinates and
as MediaPipe's normalised landmarks), and a stand-in for the MediaPipe tracker and picture
sources, so the camera glove's logic is tested without a camera or a model."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from app.devices.camera_backend import SeenHand, available
from app.devices.camera_sources import Picture, PictureSource

W, H = 640, 480
MCPS = {5: (-20.0, 78.0), 9: (0.0, 82.0), 13: (16.0, 79.0), 17: (30.0, 72.0)}
PHALANGES = (30.0, 20.0, 16.0)


def right_hand(curl_deg: float = 0.0, thumb: str = "spread") -> np.ndarray:
    """A right hand in view coordinates (pixels, x right, y up, z toward the camera), upright
    with the palm toward the camera as a mirror shows it: the index on the left. Each long
    finger bends ``curl_deg`` at each of its three joints, toward the camera (the palm side)."""
    p = np.zeros((21, 3))
    for mcp, (x, y) in MCPS.items():
        p[mcp] = (x, y, 0.0)
        along = np.array([x, y, 0.0]) / math.hypot(x, y)  # the finger goes on from the palm
        angle = math.radians(curl_deg)  # the MCP joint bends too
        for k, length in enumerate(PHALANGES):
            direction = math.cos(angle) * along + math.sin(angle) * np.array([0.0, 0.0, 1.0])
            p[mcp + k + 1] = p[mcp + k] + length * direction
            angle += math.radians(curl_deg)
    p[1] = (-22.0, 18.0, 0.0)
    p[2] = (-38.0, 34.0, 0.0)
    if thumb == "spread":
        p[3], p[4] = (-62.0, 42.0, 0.0), (-84.0, 46.0, 0.0)
    else:  # folded across the palm to the little finger's base
        p[3], p[4] = (-20.0, 50.0, 12.0), (18.0, 62.0, 14.0)
    return p


def normalised(view: np.ndarray, centre=(320.0, 240.0)) -> np.ndarray:
    """View coordinates → MediaPipe's normalised landmarks, the wrist at ``centre``."""
    x = (view[:, 0] + centre[0]) / W
    y = (centre[1] - view[:, 1]) / H
    z = -view[:, 2] / W
    return np.column_stack((x, y, z))


def rotate_about_y(view: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    r = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return view @ r.T


def camera_or_skip() -> None:
    """The camera extra is installed (CI installs it: there a missing one fails)."""
    if available():
        return
    message = 'the camera extra is not installed (.venv/bin/pip install -e ".[camera]")'
    if os.environ.get("CI"):
        pytest.fail(message)
    pytest.skip(message)


def coded_image(code: int, size=(W, H)) -> np.ndarray:
    """A plain picture whose first pixel says which scripted hands the fake tracker sees."""
    image = np.full((size[1], size[0], 3), 90, dtype=np.uint8)
    image[0, 0] = (code, code, code)
    return image


class ScriptedTracker:
    """Stands in for HandTracker: the hands it 'finds' depend on the picture's code."""

    def __init__(self, script: dict[int, list[SeenHand]]) -> None:
        self.script = script
        self.seen: list[np.ndarray] = []
        self.closed = False

    def find(self, rgb: np.ndarray) -> list[SeenHand]:
        self.seen.append(rgb)
        return list(self.script.get(_code(rgb), []))

    def close(self) -> None:
        self.closed = True


def _code(rgb: np.ndarray) -> int:
    """The code pixel, wherever a mirror put it (first or last column of row 0)."""
    first, last = int(rgb[0, 0, 0]), int(rgb[0, -1, 0])
    return first if first != 90 else last


class MemoryPictures(PictureSource):
    """Pictures in memory at ``fps``, played like a file."""

    def __init__(self, codes: list[int], fps: float = 30.0) -> None:
        self.codes, self.fps = list(codes), fps
        self.name = "memory"
        self._next = 0

    def open(self) -> None:
        self._next = 0

    @property
    def ended(self) -> bool:
        return self._next >= len(self.codes)

    @property
    def frame_interval(self) -> float:
        return 1.0 / self.fps

    def _take(self, n: int) -> Picture:
        self._next = n + 1
        return Picture(coded_image(self.codes[n]), n / self.fps, n, "memory")

    def next_picture(self) -> Picture | None:
        return None if self.ended else self._take(self._next)

    def peek_time(self) -> float | None:
        return None if self.ended else self._next / self.fps

    def due_picture(self, media_time: float) -> Picture | None:
        if self.ended or self._next / self.fps > media_time + 1e-9:
            return None
        n = self._next
        while n + 1 < len(self.codes) and (n + 1) / self.fps <= media_time + 1e-9:
            n += 1
        return self._take(n)


def seen(view: np.ndarray, label: str = "right", score: float = 0.95, centre=(320.0, 240.0)
         ) -> SeenHand:
    return SeenHand(normalised(view, centre), label, score)
