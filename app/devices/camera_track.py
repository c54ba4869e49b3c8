"""``python -m app track [--calibrate OPEN_IMAGE CLOSED_IMAGE] SOURCE... [--json]``: what the
camera glove reads from pictures, without a puppet — a way to check a set-up.

For every image, every frame of a video, every image in a folder (or ``--frames`` pictures
from a camera given by its index): the five bends thumb..pinky (null where there is no hand,
or for a finger outside the picture), which hand it is and its pose. ``--calibrate`` takes
the range from a photo of the open hand (0) and one of the fist (1), as the Data Glove dock's
range capture does; without it the bends are the camera's raw reading.

Every source is checked before any is tracked: a missing camera, an unreadable video, an
empty folder, a file that is no picture → one line naming it on stderr, exit 2.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Iterator
from dataclasses import dataclass, replace

from app.devices.base import DeviceError, DeviceStatus
from app.devices.calibration import Calibrator
from app.devices.camera import CameraGlove, CameraOptions, TrackedPicture
from app.devices.camera_backend import MISSING, HandTracker, available, quiet_native_stderr
from app.devices.camera_sources import decode_image, source_for
from app.devices.frame import FINGERS, GloveFrame, Valid

EXIT_OK = 0
EXIT_BAD_INPUT = 2
CAMERA_FRAMES = 30


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.description = ("Track the hand in pictures and print what the camera glove reads: "
                          "five bends (thumb, index, middle, ring, pinky) and the hand's pose.")
    parser.add_argument("sources", nargs="+", metavar="SOURCE",
                        help="an image, a video, a folder of images, or a camera index")
    parser.add_argument("--calibrate", nargs=2, metavar=("OPEN_IMAGE", "CLOSED_IMAGE"),
                        help="calibrate: the open hand reads 0, the fist 1")
    parser.add_argument("--model", choices=("lite", "full"), default="lite",
                        help="the tracker's model (default lite, as the camera glove)")
    parser.add_argument("--hand", choices=("any", "left", "right"), default="any",
                        help="which hand drives when both are in the picture")
    parser.add_argument("--flip", action="store_true",
                        help="mirror the pictures first (a view not taken as a mirror)")
    parser.add_argument("--frames", type=int, default=CAMERA_FRAMES,
                        help=f"pictures to read from a camera (default {CAMERA_FRAMES})")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


@dataclass(frozen=True, slots=True)
class TrackedFrame:
    """One picture's reading, as printed."""

    source: str
    frame: int
    bends: tuple[float | None, ...]
    raw: tuple[float | None, ...]
    handedness: str | None
    confidence: float | None
    position: tuple[float, ...] | None
    orientation: tuple[float, ...] | None
    hands: int

    def to_json(self) -> dict:
        def rounded(values):
            return None if values is None else [None if v is None else round(v, 4)
                                                for v in values]

        ypr = None
        if self.orientation is not None:
            ypr = [round(math.degrees(a), 2) for a in GloveFrame(
                0.0, (0.0,) * 5, (0.0,) * 5, orientation=self.orientation).yaw_pitch_roll()]
        return {
            "source": self.source, "frame": self.frame, "bends": rounded(self.bends),
            "raw_bends": rounded(self.raw), "handedness": self.handedness,
            "confidence": None if self.confidence is None else round(self.confidence, 4),
            "position_m": rounded(self.position),
            "distance_m": None if self.position is None else round(math.dist(
                self.position, (0.0, 0.0, 0.0)), 4),
            "orientation": rounded(self.orientation), "yaw_pitch_roll_deg": ypr,
            "hands": self.hands,
        }


class Tracking:
    """One tracker per kind of source (photos are searched afresh, videos followed), shared
    by every source so the models load once."""

    def __init__(self, model: str, hand: str, flip: bool, frames: int) -> None:
        self.options = CameraOptions(hand=hand, model=model, flip=flip)
        self.frames = frames
        self._trackers: dict[bool, HandTracker] = {}

    def _tracker(self, video: bool) -> HandTracker:
        if video not in self._trackers:
            self._trackers[video] = HandTracker(self.options.model, video=video)
        return self._trackers[video]

    def glove(self, target: str) -> CameraGlove:
        """A camera glove over one source (checked, not opened)."""
        options = replace(self.options, target=target)
        glove = CameraGlove(options, paced=False,
                            tracker_factory=lambda _o: self._tracker(glove.source.continuous))
        _ = glove.source
        return glove

    def frames_of(self, glove: CameraGlove) -> Iterator[tuple[GloveFrame, TrackedPicture]]:
        glove.open()
        try:
            count = 0
            while not (glove.source.live and count >= self.frames):
                frame = glove.read(timeout=2.0)
                if frame is None:
                    if glove.status == DeviceStatus.FINISHED:
                        return
                    continue
                count += 1
                assert glove.last_tracked is not None
                yield frame, glove.last_tracked
        finally:
            glove.close()

    def close(self) -> None:
        for tracker in self._trackers.values():
            tracker.close()


def check_source(target: str) -> None:
    """Open the source once (a camera, a video's first frame) and decode every image of a
    folder, so a bad one is reported before anything is printed. Raises DeviceError."""
    source = source_for(target)
    source.open()
    try:
        for path in getattr(source, "paths", ())[1:]:
            decode_image(path)
    finally:
        source.close()


def _calibrate(tracking: Tracking, open_image: str, closed_image: str) -> Calibrator:
    captured = []
    for path in (open_image, closed_image):
        glove = tracking.glove(path)
        if glove.source.continuous or len(getattr(glove.source, "paths", ())) != 1:
            raise DeviceError(f"{path}: calibration takes one photo (an image file)")
        frames = [f for f, _ in tracking.frames_of(glove) if f.valid & Valid.BENDS]
        if not frames:
            raise DeviceError(f"{path}: no hand found to calibrate with")
        captured.append(frames)
    calibrator = Calibrator()
    skipped = calibrator.capture_range(captured[0], captured[1])
    if len(skipped) == len(FINGERS):
        raise DeviceError(f"{open_image}, {closed_image}: the hand is the same in both photos")
    for finger in skipped:
        print(f"{closed_image}: the {finger} does not move between the two photos; "
              "its range is left as it was", file=sys.stderr)
    return calibrator


def _row(source: str, frame: GloveFrame, tracked: TrackedPicture,
         calibrator: Calibrator | None) -> TrackedFrame:
    hand = tracked.hand
    if hand is None:
        none = (None,) * len(FINGERS)
        return TrackedFrame(source, tracked.picture.index, none, none, None, None, None, None,
                            len(tracked.hands))
    shown = calibrator.apply(frame) if calibrator is not None else frame
    seen = [bool(frame.valid & Valid.finger(i)) for i in range(len(FINGERS))]
    bends = tuple(b if ok else None for b, ok in zip(shown.bend_norm, seen, strict=True))
    raw = tuple(b if ok else None for b, ok in zip(frame.bend_norm, seen, strict=True))
    return TrackedFrame(source, tracked.picture.index, bends, raw, hand.label, hand.score,
                        frame.position, frame.orientation, len(tracked.hands))


def _say(row: TrackedFrame) -> str:
    where = f"{row.source}" + (f" #{row.frame}" if row.frame else "")
    if row.handedness is None:
        return f"{where}: no hand"
    bends = " ".join(f"{name} {'  -- ' if b is None else f'{b:.2f}'}"
                     for name, b in zip(FINGERS, row.bends, strict=True))
    pose = row.to_json()
    yaw, pitch, roll = pose["yaw_pitch_roll_deg"]
    return (f"{where}: {row.handedness} hand ({row.confidence:.2f}) {bends} | yaw {yaw:.0f}° "
            f"pitch {pitch:.0f}° roll {roll:.0f}° | {pose['distance_m']:.2f} m")


def run(options: argparse.Namespace) -> int:
    """The ``track`` command; never a traceback for a bad source."""
    if not available():
        print(f"track: {MISSING}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if options.frames < 1:
        print("track: --frames must be at least 1", file=sys.stderr)
        return EXIT_BAD_INPUT
    tracking = Tracking(options.model, options.hand, options.flip, options.frames)
    rows: list[TrackedFrame] = []
    try:
        with quiet_native_stderr():
            for target in options.sources:  # every source is checked before any is tracked
                check_source(target)
            calibrator = None if not options.calibrate else _calibrate(tracking,
                                                                       *options.calibrate)
            for target in options.sources:
                glove = tracking.glove(target)
                for frame, tracked in tracking.frames_of(glove):
                    row = _row(target, frame, tracked, calibrator)
                    rows.append(row)
                    if not options.json:
                        print(_say(row), flush=True)
    except DeviceError as error:
        print(str(error), file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # the reader went away (| head): stop quietly
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - nothing more may reach the pipe
        return EXIT_OK
    finally:
        tracking.close()
    if options.json:
        out = {"frames": [r.to_json() for r in rows], "model": options.model,
               "calibrated": calibrator is not None}
        if calibrator is not None:
            out["calibration"] = [
                {"finger": FINGERS[i], "open": f.maximum if f.inverted else f.minimum,
                 "closed": f.minimum if f.inverted else f.maximum}
                for i, f in enumerate(calibrator.profile.fingers)]
        print(json.dumps(out))
    return EXIT_OK

