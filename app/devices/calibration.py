"""Calibration (THESIS §6, Input → Data Glove): the rest pose, per-finger range and inversion
turn a device-normalised bend into 0 (straight) .. 1 (fully bent) of what this wearer reaches.

Two ways to find the range: explicit capture (hold the hand open, then make a fist —
inversion is detected from which end is which) and continuous tracking as in LucidGloves (the
range grows to whatever the fingers reach while tracking is on). Output is clamped to 0..1.
Profiles (:class:`app.model.glove_profile.GloveProfile`), their JSON file and the per-device
store in the user's config directory live in :mod:`app.model.glove_profile`, their one home.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from app.devices.frame import FINGERS, GloveFrame, Valid
from app.model.glove_profile import GloveProfile

MIN_SPAN = 0.02  # a captured range smaller than this is a mistake (hand did not move)


class CalibrationError(ValueError):
    """A capture that cannot be used (no valid samples, the hand did not move)."""


def _frames(frames: GloveFrame | Iterable[GloveFrame]) -> list[GloveFrame]:
    return [frames] if isinstance(frames, GloveFrame) else list(frames)


def _mean_per_finger(frames: list[GloveFrame]) -> list[float | None]:
    """Mean device-normalised bend of each finger over the frames where it is valid."""
    out: list[float | None] = []
    for i in range(5):
        values = [f.bend_norm[i] for f in frames if f.valid & Valid.finger(i)]
        out.append(sum(values) / len(values) if values else None)
    return out


class Calibrator:
    def __init__(self, profile: GloveProfile | None = None) -> None:
        self.profile = profile or GloveProfile()
        self.tracking = False
        self._tracked: list[bool] = [False] * 5

    # -- applying --------------------------------------------------------------------------------
    def apply(self, frame: GloveFrame) -> GloveFrame:
        """A frame whose ``bend_norm`` is calibrated (clamped, inverted where set)."""
        if frame.calibrated:
            raise ValueError("this frame is already calibrated")
        if self.tracking:
            self._track(frame)
        fingers = self.profile.fingers
        norm = tuple(fingers[i].normalise(frame.bend_norm[i]) for i in range(5))
        return frame.with_bend_norm(norm, calibrated=True)

    def rest_norm(self) -> tuple[float, ...]:
        """The rest pose in calibrated units: motion relative to it drives the puppet."""
        return tuple(f.normalise(f.rest) for f in self.profile.fingers)

    def relative(self, frame: GloveFrame) -> tuple[float, ...]:
        """Calibrated bend minus the rest pose, −1..1 (needs a calibrated frame)."""
        if not frame.calibrated:
            raise ValueError("relative() needs a calibrated frame")
        return tuple(b - r for b, r in zip(frame.bend_norm, self.rest_norm(), strict=True))

    # -- capturing -------------------------------------------------------------------------------
    def capture_rest(self, frames: GloveFrame | Iterable[GloveFrame]) -> None:
        """The relaxed hand inside the puppet (averaged over the frames given)."""
        means = _mean_per_finger(_frames(frames))
        if all(m is None for m in means):
            raise CalibrationError("no valid bend in the rest-pose capture")
        for finger, mean in zip(self.profile.fingers, means, strict=True):
            if mean is not None:
                finger.rest = mean

    def capture_range(self, open_hand: GloveFrame | Iterable[GloveFrame],
                      fist: GloveFrame | Iterable[GloveFrame]) -> list[str]:
        """Explicit range capture: the open hand is 0, the fist is 1. A finger whose sensor
        reads higher open than closed is marked inverted. Returns the fingers skipped because
        they did not move (their calibration is kept)."""
        opened = _mean_per_finger(_frames(open_hand))
        closed = _mean_per_finger(_frames(fist))
        skipped = []
        for i, finger in enumerate(self.profile.fingers):
            a, b = opened[i], closed[i]
            if a is None or b is None or abs(a - b) < MIN_SPAN:
                skipped.append(FINGERS[i])
                continue
            finger.minimum, finger.maximum = min(a, b), max(a, b)
            finger.inverted = a > b
        return skipped

    def start_tracking(self) -> None:
        """Continuous mode: each finger's range restarts at its next sample and grows."""
        self.tracking = True
        self._tracked = [False] * 5

    def stop_tracking(self) -> None:
        self.tracking = False

    def _track(self, frame: GloveFrame) -> None:
        for i, finger in enumerate(self.profile.fingers):
            if not frame.valid & Valid.finger(i):
                continue
            value = frame.bend_norm[i]
            if not self._tracked[i]:
                finger.minimum = finger.maximum = value
                self._tracked[i] = True
            else:
                finger.minimum = min(finger.minimum, value)
                finger.maximum = max(finger.maximum, value)

    def set_inverted(self, finger: int, inverted: bool) -> None:
        self.profile.fingers[finger].inverted = inverted

    def reset(self) -> None:
        device = self.profile.device
        self.profile = GloveProfile(device=device)
        self.tracking = False


def hold_then_fade(last: GloveFrame, rest: tuple[float, ...], lost_for: float,
                   grace: float = 0.5, fade: float = 1.0) -> GloveFrame:
    """While a device is lost: hold the last calibrated pose for ``grace`` seconds, then blend
    the bends linearly to ``rest`` over ``fade`` seconds (the puppet relaxes, no snap)."""
    if lost_for <= grace:
        return last
    u = 1.0 if fade <= 0 else min(1.0, (lost_for - grace) / fade)
    bends = tuple(b + (r - b) * u for b, r in zip(last.bend_norm, rest, strict=True))
    return replace(last, bend_norm=bends)
