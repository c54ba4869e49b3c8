"""Where a camera glove's pictures come from: a live camera (by index), a video file, or a
folder of images played as a sequence — all read with OpenCV on the device thread.

A source hands out :class:`Picture` s, each with its *media time* (seconds from the start of
the clip; for a live camera, since it was opened). Files can be played three ways:

- **paced**: in real time, as a camera would deliver them (the studio);
- **clocked**: one tick of ``1 / clock_rate`` simulated seconds per read, the newest picture
  whose media time has come (``python -m app perform``: deterministic, as fast as it goes);
- **every picture**: each in turn, at once (``python -m app track``).

Missing cameras, unreadable videos, empty folders and files that are no image raise
:class:`~app.devices.base.DeviceError` with one line naming the source and the problem.
"""

from __future__ import annotations

import os
import re
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from app.devices.base import DeviceError, DeviceLost
from app.devices.camera_backend import cv2_module

IMAGE_SUFFIXES = (".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp")
VIDEO_SUFFIXES = (".mp4", ".m4v", ".mov", ".avi", ".mkv", ".webm", ".mpg", ".mpeg", ".wmv")
SEQUENCE_FPS = 30.0  # an image folder is most often frames exported from a video
LIVE_SIZE = (640, 480)


@dataclass(frozen=True, slots=True)
class Picture:
    """One picture as OpenCV decoded it (BGR, uint8), its media time, its number in the
    source (0-based) and what it came from (a file path, or ``camera 0``)."""

    image: np.ndarray
    media_time: float
    index: int
    name: str


class PictureSource:
    """Base: ``open``, ``close``, ``next_picture`` (the next one in order, None at the end),
    ``due_picture`` (the newest whose media time has come, skipping older ones). ``live``:
    a real camera (it never ends; losing it is a device loss)."""

    live = False
    mirrored_by_default = False
    # pictures that follow on from each other (a video, a camera): the tracker follows the
    # hand from one to the next; separate photos are each searched afresh
    continuous = True
    name = "camera"

    def open(self) -> None: ...

    def close(self) -> None: ...

    def next_picture(self) -> Picture | None:
        raise NotImplementedError

    def due_picture(self, media_time: float) -> Picture | None:
        """The newest picture not later than ``media_time``; None when none is due yet or
        the source has ended (``ended`` says which)."""
        raise NotImplementedError

    def peek_time(self) -> float | None:
        """Media time of the next picture; None at the end."""
        raise NotImplementedError

    def wait_picture(self, timeout: float) -> Picture | None:
        """A live source: the newest picture not handed out yet, waiting up to ``timeout``."""
        raise NotImplementedError

    @property
    def ended(self) -> bool:
        return False

    @property
    def frame_interval(self) -> float:
        """Seconds between pictures (nominal)."""
        return 1.0 / 30.0


def natural_key(path: Path) -> list:
    """frame2 before frame10."""
    return [int(part) if part.isdigit() else part.lower()
            for part in re.split(r"(\d+)", path.name)]


def decode_image(path: Path) -> np.ndarray:
    """A picture file as a BGR array; DeviceError naming the file when it is none."""
    cv2 = cv2_module()
    try:
        data = np.fromfile(path, dtype=np.uint8)  # any path, whatever its characters
    except OSError as error:
        raise DeviceError(f"{path}: cannot be read ({error.strerror or error})") from None
    image = cv2.imdecode(data, cv2.IMREAD_COLOR) if data.size else None
    if image is None:
        raise DeviceError(f"{path}: not an image OpenCV can read")
    return image


class ImageSequence(PictureSource):
    """Images played in order (sorted naturally when they come from a folder), ``fps`` a
    second. Each is decoded when it is due, so a long sequence costs no memory up front.
    The images are treated as separate photos (each searched for the hand afresh): following
    the hand from one to the next goes wrong when they do not follow on."""

    continuous = False

    def __init__(self, paths: list[Path], fps: float = SEQUENCE_FPS, name: str = "",
                 loop: bool = False) -> None:
        if not paths:
            raise DeviceError(f"{name or 'camera'}: no images")
        if fps <= 0:
            raise DeviceError(f"{name or 'camera'}: the rate must be positive")
        self.paths = list(paths)
        self.fps = float(fps)
        self.name = name or str(self.paths[0])
        self.loop = loop
        self._next = 0
        self._laps = 0

    @classmethod
    def from_folder(cls, folder: Path, fps: float = SEQUENCE_FPS,
                    loop: bool = False) -> ImageSequence:
        try:
            entries = [p for p in folder.iterdir() if p.is_file()]
        except OSError as error:
            raise DeviceError(f"{folder}: cannot be read ({error.strerror or error})") from None
        images = sorted((p for p in entries if p.suffix.lower() in IMAGE_SUFFIXES),
                        key=natural_key)
        if not images:
            raise DeviceError(f"{folder}: no images in this folder "
                              f"({', '.join(IMAGE_SUFFIXES)})")
        return cls(images, fps, str(folder), loop)

    def open(self) -> None:
        decode_image(self.paths[0])  # fail at open, not at the first frame
        self._next = 0
        self._laps = 0

    @property
    def ended(self) -> bool:
        return not self.loop and self._next >= len(self.paths)

    @property
    def frame_interval(self) -> float:
        return 1.0 / self.fps

    def _media_time(self, n: int) -> float:
        return (self._laps * len(self.paths) + n) / self.fps

    def _take(self, n: int) -> Picture:
        path = self.paths[n]
        picture = Picture(decode_image(path), self._media_time(n), n, str(path))
        self._next = n + 1
        if self.loop and self._next >= len(self.paths):
            self._next = 0
            self._laps += 1
        return picture

    def next_picture(self) -> Picture | None:
        return None if self.ended else self._take(self._next)

    def peek_time(self) -> float | None:
        return None if self.ended else self._media_time(self._next)

    def due_picture(self, media_time: float) -> Picture | None:
        if self.ended or self._media_time(self._next) > media_time + 1e-9:
            return None
        # skip the pictures overtaken by the clock, without decoding them
        n = self._next
        while (n + 1 < len(self.paths) and self._media_time(n + 1) <= media_time + 1e-9):
            n += 1
        return self._take(n)


class VideoFile(PictureSource):
    """A video file through OpenCV's FFmpeg backend, at the rate it says it has."""

    def __init__(self, path: Path, loop: bool = False) -> None:
        self.path = path
        self.name = str(path)
        self.loop = loop
        self._capture = None
        self._fps = 30.0
        self._n = 0
        self._laps_time = 0.0
        self._pending: Picture | None = None
        self._ended = False

    def open(self) -> None:
        cv2 = cv2_module()
        if not self.path.is_file():
            raise DeviceError(f"{self.path}: no such video file")
        capture = cv2.VideoCapture(str(self.path))
        if not capture.isOpened():
            capture.release()
            raise DeviceError(f"{self.path}: not an image or a video OpenCV can read")
        ok, image = capture.read()
        if not ok or image is None:
            capture.release()
            raise DeviceError(f"{self.path}: the video has no readable frame")
        fps = float(capture.get(cv2.CAP_PROP_FPS) or 0.0)
        self._fps = fps if 1.0 <= fps <= 1000.0 else 30.0
        self._capture = capture
        self._n = 0
        self._laps_time = 0.0
        self._ended = False
        self._pending = Picture(image, 0.0, 0, self.name)

    def close(self) -> None:
        if self._capture is not None:
            self._capture.release()
            self._capture = None
        self._pending = None

    @property
    def ended(self) -> bool:
        return self._ended and self._pending is None

    @property
    def frame_interval(self) -> float:
        return 1.0 / self._fps

    def _grab(self) -> Picture | None:
        """The next decoded frame into ``_pending`` (None at the end)."""
        if self._pending is not None:
            return self._pending
        if self._capture is None or self._ended:
            return None
        ok, image = self._capture.read()
        if not ok or image is None:
            if self.loop and self._n > 0:
                self._laps_time += (self._n + 1) / self._fps
                self._capture.set(cv2_module().CAP_PROP_POS_FRAMES, 0)
                self._n = -1
                ok, image = self._capture.read()
            if not ok or image is None:
                self._ended = True
                return None
        self._n += 1
        self._pending = Picture(image, self._laps_time + self._n / self._fps, self._n,
                                self.name)
        return self._pending

    def next_picture(self) -> Picture | None:
        picture = self._grab()
        self._pending = None
        return picture

    def peek_time(self) -> float | None:
        picture = self._grab()
        return None if picture is None else picture.media_time

    def due_picture(self, media_time: float) -> Picture | None:
        picture = self._grab()
        if picture is None or picture.media_time > media_time + 1e-9:
            return None
        while True:  # the newest due frame: older ones are superseded, as from a camera
            self._pending = None
            following = self._grab()
            if following is None or following.media_time > media_time + 1e-9:
                return picture
            picture = following


def video_devices() -> list[int]:
    """Indexes of the video capture devices this system shows (Linux: ``/dev/videoN`` whose
    driver reports them as the first node of their camera; elsewhere unknown, [])."""
    base = Path("/sys/class/video4linux")
    if not sys.platform.startswith("linux") or not base.is_dir():
        return []
    found = []
    for node in base.iterdir():
        match = re.fullmatch(r"video(\d+)", node.name)
        if not match:
            continue
        try:  # a camera also shows metadata nodes; index 0 is the one that captures
            if (node / "index").read_text().strip() not in ("", "0"):
                continue
        except OSError:
            pass
        found.append(int(match.group(1)))
    return sorted(found)


def camera_name(index: int) -> str:
    try:
        return Path(f"/sys/class/video4linux/video{index}/name").read_text().strip()
    except OSError:
        return ""


class LiveCamera(PictureSource):
    """A camera by index, asked for 640×480. Mirrored by default, as a performer expects to
    see themself (and as the hand tracker's left/right labels assume). A grabber thread keeps
    only the newest picture, so a reader that is slower than the camera never works on old
    ones and a read can time out as the device interface promises."""

    live = True
    mirrored_by_default = True

    def __init__(self, index: int, size: tuple[int, int] = LIVE_SIZE) -> None:
        self.index = index
        self.size = size
        self.name = f"camera {index}"
        self._capture = None
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._cond = threading.Condition()
        self._newest: Picture | None = None
        self._failure = ""
        self._fps = 30.0

    def open(self) -> None:
        cv2 = cv2_module()
        if sys.platform.startswith("linux") and not os.path.exists(f"/dev/video{self.index}"):
            others = ", ".join(str(i) for i in video_devices()) or "none"
            raise DeviceLost(f"{self.name}: no such camera (cameras here: {others})")
        capture = cv2.VideoCapture(self.index)
        if not capture.isOpened():
            capture.release()
            raise DeviceLost(f"{self.name}: cannot be opened (in use by another program?)")
        capture.set(cv2.CAP_PROP_FRAME_WIDTH, self.size[0])
        capture.set(cv2.CAP_PROP_FRAME_HEIGHT, self.size[1])
        capture.set(cv2.CAP_PROP_BUFFERSIZE, 1)  # the newest picture, not a queue of old ones
        fps = float(capture.get(cv2.CAP_PROP_FPS) or 0.0)
        self._fps = fps if 1.0 <= fps <= 1000.0 else 30.0
        self.start_grabbing(capture)

    def start_grabbing(self, capture) -> None:
        """Read ``capture`` (anything with OpenCV's ``read``/``release``) on a thread."""
        self._capture = capture
        self._newest, self._failure = None, ""
        self._stop.clear()
        self._thread = threading.Thread(target=self._grab_loop, name=f"grab:{self.name}",
                                        daemon=True)
        self._thread.start()

    def _grab_loop(self) -> None:
        start, n = time.monotonic(), 0
        while not self._stop.is_set():
            ok, image = self._capture.read()  # blocks until the camera delivers (~1/fps)
            with self._cond:
                if not ok or image is None:
                    self._failure = (f"{self.name}: the camera stopped sending pictures "
                                     "(unplugged?)")
                    self._cond.notify_all()
                    return
                self._newest = Picture(image, time.monotonic() - start, n, self.name)
                n += 1
                self._cond.notify_all()

    def close(self) -> None:
        self._stop.set()
        thread, self._thread = self._thread, None
        if thread is not None:
            thread.join(2.0)
        if self._capture is not None:
            self._capture.release()
            self._capture = None

    @property
    def frame_interval(self) -> float:
        return 1.0 / self._fps

    def wait_picture(self, timeout: float) -> Picture | None:
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._newest is None and not self._failure:
                remaining = deadline - time.monotonic()
                if remaining <= 0 or self._thread is None:
                    break
                self._cond.wait(remaining)
            if self._newest is None and self._failure:
                raise DeviceLost(self._failure)
            if self._thread is None and self._newest is None:
                raise DeviceLost(f"{self.name} is not open")
            picture, self._newest = self._newest, None
            return picture

    def next_picture(self) -> Picture | None:
        return self.wait_picture(1.0)

    def due_picture(self, media_time: float) -> Picture | None:
        return self.wait_picture(0.0)  # a camera has no clock but its own

    def peek_time(self) -> float | None:
        return None


def source_for(target: str, fps: float | None = None, loop: bool = False) -> PictureSource:
    """``INDEX`` → a live camera, an existing folder → its images, an image file → that one
    picture, anything else → a video file. Raises DeviceError for what cannot be one."""
    target = target.strip()
    if target.isdigit():
        if fps is not None or loop:
            raise DeviceError(f"camera {target}: fps and loop apply to files, not a camera")
        return LiveCamera(int(target))
    path = Path(target).expanduser()
    if path.is_dir():
        return ImageSequence.from_folder(path, fps or SEQUENCE_FPS, loop)
    if not path.exists():
        raise DeviceError(f"{path}: no such file or folder")
    if path.suffix.lower() in IMAGE_SUFFIXES:
        return ImageSequence([path], fps or SEQUENCE_FPS, str(path), loop)
    if fps is not None:
        raise DeviceError(f"{path}: a video plays at its own rate (fps is for image folders)")
    return VideoFile(path, loop)
