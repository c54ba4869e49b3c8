"""The webcam as a glove: ``camera[:INDEX | :VIDEO_FILE | :IMAGE_DIR][?OPTIONS]``.

Each picture (``camera_sources``) goes through MediaPipe's hand tracker (``camera_backend``)
and the landmark reading (``hand_landmarks``) to one :class:`GloveFrame`: five bends, splay,
the hand's orientation and position, on the device thread like every glove's reads. Then the
same pipeline as any glove: One Euro filter, calibration (rest pose and range), connection
matrix.

- **Which hand**: ``hand=left|right|any``. With both hands in view the chosen one drives; with
  one hand in view that one does (a lone hand's label is unreliable: the tracker reads a
  thumbs-up right hand as a left one). ``any`` keeps to the hand it followed last.
- **Left and right** are read as in a mirror view: a live camera is mirrored (``flip=1``, the
  default for cameras) so the preview is what a performer expects; files are taken as they
  are (``flip=1`` mirrors them too).
- **Confidence**: a finger that leaves the picture is invalid — its bend is held, not zeroed
  (the filter then holds it too). When the hand leaves the picture, frames keep coming with
  no valid channel and ``DROPOUT_EXTRA`` (seconds since the hand was seen): the performance
  holds, then fades to rest, exactly as for an unplugged glove.
- **Ends**: a camera that disappears is a device loss (hold, fade, reopen when it is back); a
  file that ends finishes the device (status FINISHED), unless ``loop=1``.

Options: ``hand``, ``model=lite|full`` (the tracker's two models), ``flip=0|1``, ``fps=N``
(image folders; default 30), ``loop=0|1`` (files), ``fov=DEGREES`` (the camera's horizontal
field of view, for the distance; default 60), ``confidence=0..1`` (detection threshold).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from urllib.parse import parse_qsl

import numpy as np

from app.devices.base import DeviceError, DeviceInfo, GloveDevice
from app.devices.camera_backend import (
    INSTALL_HINT,
    MISSING,
    HandTracker,
    SeenHand,
    available,
    cv2_module,
)
from app.devices.camera_sources import (
    Picture,
    PictureSource,
    camera_name,
    source_for,
    video_devices,
)
from app.devices.frame import DROPOUT_EXTRA, FINGERS, GloveFrame, Valid
from app.devices.hand_landmarks import HandReading, hand_position, read_hand

HANDS = ("any", "left", "right")
DEFAULT_FOV_DEG = 60.0  # a typical laptop webcam's horizontal field of view
PREVIEW_WIDTH = 320
LABEL_SWITCH_PICTURES = 5  # pictures in a row that must disagree before left/right flips
# the skeleton drawn over the preview: palm outline, then each finger from its base
HAND_BONES = ((0, 1), (1, 2), (2, 3), (3, 4), (0, 5), (5, 9), (9, 13), (13, 17), (0, 17),
              *((m + i, m + i + 1) for m in (5, 9, 13, 17) for i in range(3)))


# -- choosing and reading a hand --------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class TrackedPicture:
    """One picture after tracking: the RGB picture the tracker saw (mirrored when flipped),
    every hand found, which one drives (index or None) and its reading."""

    picture: Picture
    rgb: np.ndarray
    hands: tuple[SeenHand, ...]
    chosen: int | None
    reading: HandReading | None

    @property
    def hand(self) -> SeenHand | None:
        return None if self.chosen is None else self.hands[self.chosen]


class HandReader:
    """Picture → tracked hand, shared by the camera glove and ``python -m app track``."""

    def __init__(self, tracker: HandTracker, hand: str = "any", flip: bool = False) -> None:
        if hand not in HANDS:
            raise DeviceError(f"camera: hand must be one of {', '.join(HANDS)}, not {hand!r}")
        self.tracker = tracker
        self.hand = hand
        self.flip = flip
        self._last_centre: np.ndarray | None = None
        self._label: str | None = None
        self._disagree = 0

    def reset(self) -> None:
        self._last_centre = None
        self._label, self._disagree = None, 0

    def _steady_label(self, label: str) -> str:
        """The followed hand's left/right, steadied: the tracker's label can flicker for a
        frame or two in poses it finds ambiguous (a thumbs-up), and a flipped label turns the
        palm's side, so the hand's orientation, by half a turn. In a video the label changes
        only after LABEL_SWITCH_PICTURES pictures agree; separate photos take it as it is."""
        if not getattr(self.tracker, "video", True):
            return label
        if self._label is None or label == self._label:
            self._label, self._disagree = label, 0
        else:
            self._disagree += 1
            if self._disagree >= LABEL_SWITCH_PICTURES:
                self._label, self._disagree = label, 0
        return self._label

    def read(self, picture: Picture) -> TrackedPicture:
        cv2 = cv2_module()
        image = cv2.flip(picture.image, 1) if self.flip else picture.image
        rgb = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
        hands = tuple(self.tracker.find(rgb))
        chosen = self._choose(hands)
        reading = None
        if chosen is None:
            self._label, self._disagree = None, 0  # the next hand may be the other one
        else:
            h, w = rgb.shape[:2]
            seen = hands[chosen]
            label = self._steady_label(seen.label)
            if label != seen.label:
                seen = SeenHand(seen.landmarks, label, seen.score)
                hands = (*hands[:chosen], seen, *hands[chosen + 1:])
            reading = read_hand(seen.landmarks, w, h, right_handed_view=label == "right")
            self._last_centre = seen.landmarks[:, :2].mean(axis=0)
        return TrackedPicture(picture, rgb, hands, chosen, reading)

    def _choose(self, hands: tuple[SeenHand, ...]) -> int | None:
        if not hands:
            return None
        pool = [i for i, h in enumerate(hands) if self.hand in ("any", h.label)]
        pool = pool or list(range(len(hands)))
        if self._last_centre is not None and len(pool) > 1:
            return min(pool, key=lambda i: float(np.linalg.norm(
                hands[i].landmarks[:, :2].mean(axis=0) - self._last_centre)))
        return max(pool, key=lambda i: hands[i].score)


def reading_extras(hand: SeenHand, reading: HandReading) -> tuple[tuple[str, float], ...]:
    """The analog values a camera sees beyond the five bends (named as LucidGloves' splay)."""
    extras = [("hand_right", 1.0 if hand.label == "right" else 0.0),
              ("confidence", hand.score), ("thumb_reach", reading.thumb_reach)]
    extras += [(f"flexion_{FINGERS[i + 1]}_deg", v) for i, v in enumerate(reading.flexion_deg)]
    extras += [(f"splay_{name}", v) for name, v in zip(FINGERS, reading.splay, strict=True)]
    return tuple(extras)


# -- the preview ------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class PreviewPicture:
    """What the Data Glove dock shows: a small RGB copy of what the tracker saw with the
    landmarks drawn in (the driving hand green, others grey), and which hand drives."""

    rgb: np.ndarray  # (h, w, 3) uint8, contiguous
    label: str | None  # the driving hand, "left" | "right"; None: no hand
    score: float
    hands: int
    seq: int


class CameraPreview:
    """Newest-only hand-over from the device thread to the GUI: the device draws a preview
    only while ``wanted`` is set (the dock is showing it), so nobody pays for it otherwise."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._latest: PreviewPicture | None = None
        self.wanted = False

    def put(self, preview: PreviewPicture) -> None:
        with self._lock:
            self._latest = preview

    def latest(self) -> PreviewPicture | None:
        with self._lock:
            return self._latest


def draw_preview(tracked: TrackedPicture, seq: int, width: int = PREVIEW_WIDTH
                 ) -> PreviewPicture:
    cv2 = cv2_module()
    h, w = tracked.rgb.shape[:2]
    scale = width / float(w)
    small = cv2.resize(tracked.rgb, (width, max(1, round(h * scale))),
                       interpolation=cv2.INTER_AREA)
    sh, sw = small.shape[:2]
    for i, hand in enumerate(tracked.hands):
        colour = (46, 200, 90) if i == tracked.chosen else (170, 170, 170)
        pts = [(int(round(x * sw)), int(round(y * sh))) for x, y, _ in hand.landmarks]
        for a, b in HAND_BONES:
            cv2.line(small, pts[a], pts[b], colour, 2, cv2.LINE_AA)
        for p in pts:
            cv2.circle(small, p, 3, (230, 60, 60), -1, cv2.LINE_AA)
    hand = tracked.hand
    return PreviewPicture(np.ascontiguousarray(small), None if hand is None else hand.label,
                          0.0 if hand is None else hand.score, len(tracked.hands), seq)


# -- the device -------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class CameraOptions:
    target: str = "0"
    hand: str = "any"
    model: str = "lite"
    flip: bool | None = None  # None: mirror live cameras, not files
    fps: float | None = None
    loop: bool = False
    fov: float = DEFAULT_FOV_DEG
    confidence: float = 0.5


def _flag(key: str, value: str) -> bool:
    if value.lower() in ("1", "yes", "true", "on"):
        return True
    if value.lower() in ("0", "no", "false", "off"):
        return False
    raise DeviceError(f"camera: {key} must be 0 or 1, not {value!r}")


def _number(key: str, value: str, low: float, high: float) -> float:
    try:
        number = float(value)
    except ValueError:
        raise DeviceError(f"camera: {key} must be a number, not {value!r}") from None
    if not low <= number <= high:
        raise DeviceError(f"camera: {key} must be between {low:g} and {high:g}")
    return number


def parse_camera_spec(arg: str) -> CameraOptions:
    """``INDEX|PATH[?key=value&...]`` (the part after ``camera:``) → options."""
    target, _, query = arg.partition("?")
    options: dict = {"target": target.strip() or "0"}
    for key, value in parse_qsl(query, keep_blank_values=True, strict_parsing=False):
        key = key.strip().lower()
        if key == "hand":
            if value.lower() not in HANDS:
                raise DeviceError(f"camera: hand must be one of {', '.join(HANDS)}")
            options["hand"] = value.lower()
        elif key == "model":
            options["model"] = value.lower()
        elif key == "flip":
            options["flip"] = _flag(key, value)
        elif key == "loop":
            options["loop"] = _flag(key, value)
        elif key == "fps":
            options["fps"] = _number(key, value, 0.01, 1000.0)
        elif key == "fov":
            options["fov"] = _number(key, value, 10.0, 170.0)
        elif key == "confidence":
            options["confidence"] = _number(key, value, 0.0, 1.0)
        else:
            raise DeviceError(f"camera: unknown option {key!r} (hand, model, flip, fps, loop, "
                              "fov, confidence)")
    if options.get("model", "lite") not in ("lite", "full"):
        raise DeviceError("camera: model must be lite or full")
    return CameraOptions(**options)


class CameraGlove(GloveDevice):
    """A camera, video or image folder as a glove. ``paced`` plays files in real time;
    ``clock_rate`` (headless runs) instead advances a simulated clock by 1/clock_rate per
    read and stamps frames with their media time, so a run is deterministic. ``source`` and
    ``tracker_factory`` let tests put in their own."""

    kind = "camera"

    def __init__(self, options: CameraOptions | None = None, *, paced: bool = True,
                 clock_rate: float | None = None, source: PictureSource | None = None,
                 tracker_factory: Callable[[CameraOptions], HandTracker] | None = None) -> None:
        super().__init__()
        self.options = options or CameraOptions()
        if clock_rate is not None and clock_rate <= 0:
            raise DeviceError("camera: the clock rate must be positive")
        self._paced = paced
        self.clock_rate = clock_rate
        self._source = source
        self._tracker_factory = tracker_factory
        self.preview = CameraPreview()
        self._tracker: HandTracker | None = None
        self._reader: HandReader | None = None
        self._start = 0.0
        self._ticks = 0
        self._last_media = 0.0
        self._held_bend = [0.0] * 5
        self._held_pose: tuple = (None, None)
        self._last_seen: float | None = None
        self._lost_at: float | None = None
        self.pictures = 0
        self.last_tracked: TrackedPicture | None = None

    # -- what it is ----------------------------------------------------------------------------
    @property
    def source(self) -> PictureSource:
        if self._source is None:
            o = self.options
            self._source = source_for(o.target, o.fps, o.loop)
        return self._source

    @property
    def info(self) -> DeviceInfo:
        target = self.options.target
        if target.isdigit():
            label = camera_name(int(target))
            name = f"Camera {target}" + (f": {label}" if label else "") + " (hand tracking)"
        else:
            name = f"Camera from {target} (hand tracking)"
        return DeviceInfo("camera", f"camera:{target}", name, f"camera:{target}")

    @property
    def paced(self) -> bool:
        """Pictures come in real time: a camera always, files unless clocked or unpaced."""
        return self.source.live or (self._paced and self.clock_rate is None)

    @property
    def mirrored(self) -> bool:
        flip = self.options.flip
        return self.source.mirrored_by_default if flip is None else flip

    @property
    def ended_message(self) -> str:
        """The sentence a user reads when a file has played to its end."""
        what = "video" if self.source.continuous else "image sequence"
        length = self._last_media + self.source.frame_interval
        return (f"{self.source.name}: the {what} ended after {length:.1f} s "
                f"({self.pictures} pictures tracked)")

    # -- open / close ------------------------------------------------------------------------
    def _open(self) -> None:
        if self._tracker_factory is None and not available():
            raise DeviceError(f"camera: {MISSING}")
        source = self.source
        source.open()
        try:
            if self._tracker is None:  # the model loads once; a reopened camera keeps it
                # following any hand, MediaPipe looks for one: with room for a second it runs
                # its palm detector on every picture (about twice the cost) in case one comes
                factory = self._tracker_factory or (lambda o: HandTracker(
                    o.model, video=self.source.continuous, min_confidence=o.confidence,
                    max_hands=1 if o.hand == "any" else 2))
                self._tracker = factory(self.options)
            self._reader = HandReader(self._tracker, self.options.hand, self.mirrored)
        except Exception:
            source.close()
            raise
        self._start = time.monotonic()
        self._ticks = 0
        self._last_media = 0.0
        self._last_seen = None
        self._lost_at = self._start if self.clock_rate is None else 0.0

    def _close(self) -> None:
        if self._source is not None:
            self._source.close()

    def release(self) -> None:
        """Close and free the tracker's model (the device cannot be reopened cheaply)."""
        self.close()
        if self._tracker is not None:
            self._tracker.close()
            self._tracker = None

    # -- reading -------------------------------------------------------------------------------
    def _next_picture(self, timeout: float) -> Picture | None:
        source = self.source
        if source.live:
            return source.wait_picture(timeout)
        if self.clock_rate is not None:  # read n happens at simulated time n / rate
            self._ticks += 1
            return source.due_picture(self._clock())
        if not self._paced:
            return source.next_picture()
        coming = source.peek_time()
        if coming is None:
            return None
        wait = self._start + coming - time.monotonic()
        if wait > timeout:
            time.sleep(max(0.0, timeout))
            return None
        if wait > 0:
            time.sleep(wait)
        return source.due_picture(time.monotonic() - self._start)

    def _read(self, timeout: float) -> GloveFrame | None:
        picture = self._next_picture(timeout)
        if picture is None:
            if self.source.ended and self._last_shown_out():
                self._mark_finished()
                if self.clock_rate is None:
                    time.sleep(max(0.0, min(timeout, 0.01)))
            elif self.source.ended and self.clock_rate is None:
                time.sleep(max(0.0, min(timeout, self.source.frame_interval)))
            return None
        assert self._reader is not None
        self._last_media = picture.media_time
        tracked = self._reader.read(picture)
        t = picture.media_time if self.clock_rate is not None else time.monotonic()
        self.pictures += 1
        self.last_tracked = tracked
        frame = self._frame(tracked, t)
        if self.preview.wanted:
            self.preview.put(draw_preview(tracked, self.pictures))
        return frame

    def _clock(self) -> float:
        """Simulated time of the current read (clocked playback)."""
        assert self.clock_rate is not None
        return (self._ticks - 1) / self.clock_rate

    def _last_shown_out(self) -> bool:
        """A file ends when its last picture has had its time on screen (one frame
        interval), not the moment it appears."""
        if not self._paced and self.clock_rate is None:
            return True
        shown_until = self._last_media + self.source.frame_interval
        if self.clock_rate is not None:
            return self._clock() + 1e-9 >= shown_until
        return time.monotonic() - self._start >= shown_until

    def _frame(self, tracked: TrackedPicture, t: float) -> GloveFrame:
        reading, hand = tracked.reading, tracked.hand
        seq = self._next_seq()
        source = f"camera:{self.options.target}"
        if reading is None or hand is None:
            lost_since = self._last_seen if self._last_seen is not None else self._lost_at
            gone = max(0.0, t - (lost_since if lost_since is not None else t))
            position, orientation = self._held_pose
            bend = tuple(self._held_bend)
            return GloveFrame(t=t, bend=bend, bend_norm=bend, position=position,
                              orientation=orientation, valid=Valid.NONE, seq=seq,
                              source=source, extras=((DROPOUT_EXTRA, gone),))
        self._last_seen = t
        valid = Valid.POSITION | Valid.ORIENTATION
        for i, inside in enumerate(reading.in_view):
            if inside:  # a finger out of the picture keeps its last measured bend
                self._held_bend[i] = reading.bend[i]
                valid |= Valid.finger(i)
        h, w = tracked.rgb.shape[:2]
        position = hand_position(reading, w, h, self.options.fov)
        if position is None:
            valid &= ~Valid.POSITION
        self._held_pose = (position, reading.orientation)
        bend = tuple(self._held_bend)
        return GloveFrame(t=t, bend=bend, bend_norm=bend, position=position,
                          orientation=reading.orientation, valid=valid, seq=seq,
                          source=source, extras=reading_extras(hand, reading))


# -- spec and discovery -----------------------------------------------------------------------
def open_camera(arg: str, clock_rate: float | None = None) -> CameraGlove:
    """The device for ``camera:ARG`` (built, not opened). Raises DeviceError for a bad spec,
    a missing back end, or a file or folder that cannot be a source."""
    options = parse_camera_spec(arg)
    if not available():
        raise DeviceError(f"camera: {MISSING}")
    glove = CameraGlove(options, clock_rate=clock_rate)
    _ = glove.source  # a missing file, an empty folder: say so now
    return glove


def discover() -> list[DeviceInfo]:
    """Cameras on this computer; without the camera extra one entry that says how to get it."""
    if not available():
        return [DeviceInfo("camera", "camera:unavailable",
                           f"Camera hand tracking — install: {INSTALL_HINT}", "camera")]
    out = []
    for index in video_devices():
        label = camera_name(index)
        out.append(DeviceInfo("camera", f"camera:{index}",
                              f"Camera {index}" + (f": {label}" if label else "")
                              + " (hand tracking)", f"camera:{index}"))
    return out

