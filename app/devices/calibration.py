"""Calibration (THESIS §6, Input → Data Glove): the rest pose, per-finger range and inversion
turn a device-normalised bend into 0 (straight) .. 1 (fully bent) of what this wearer reaches.

Two ways to find the range: explicit capture (hold the hand open, then make a fist —
inversion is detected from which end is which) and continuous tracking as in LucidGloves (the
range grows to whatever the fingers reach while tracking is on). Output is clamped to 0..1.
Profiles (``app.model.glove_profile.GloveProfile``) are saved per device identity in the user's
config directory — ``PUPPET_STUDIO_CONFIG_DIR`` overrides it — and import/export as JSON.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path

from app.devices.frame import FINGERS, GloveFrame, Valid
from app.model.errors import PuppetFileError
from app.model.glove_profile import FingerCalibration, GloveProfile
from app.model.io.atomic import atomic_write_bytes

CONFIG_ENV = "PUPPET_STUDIO_CONFIG_DIR"
PROFILE_FORMAT = "puppet-studio-glove-profile"
PROFILE_VERSION = 1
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


# -- profiles on disk -------------------------------------------------------------------------
def config_dir() -> Path:
    """The user's config directory for Puppet Studio (``PUPPET_STUDIO_CONFIG_DIR`` wins)."""
    override = os.environ.get(CONFIG_ENV)
    if override:
        return Path(override)
    import platformdirs

    return Path(platformdirs.user_config_dir("puppet-studio", appauthor=False))


def profile_to_json(profile: GloveProfile) -> bytes:
    data = {
        "format": PROFILE_FORMAT, "version": PROFILE_VERSION, "device": profile.device,
        "fingers": [{"finger": FINGERS[i], "rest": f.rest, "minimum": f.minimum,
                     "maximum": f.maximum, "inverted": f.inverted}
                    for i, f in enumerate(profile.fingers)],
    }
    return (json.dumps(data, indent=2) + "\n").encode("utf-8")


def profile_from_json(data: bytes, path: str | Path) -> GloveProfile:
    def bad(message: str) -> PuppetFileError:
        return PuppetFileError(path, f"not a usable glove profile: {message}")

    try:
        doc = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as error:
        raise bad(f"it is not JSON ({error})") from None
    if not isinstance(doc, dict) or doc.get("format") != PROFILE_FORMAT:
        raise bad("it is not a Puppet Studio glove profile")
    version = doc.get("version")
    if not isinstance(version, int) or version > PROFILE_VERSION:
        raise bad(f"format version {version!r} is not one this studio reads")
    fingers = doc.get("fingers")
    if not isinstance(fingers, list) or len(fingers) != 5:
        raise bad("it needs exactly five fingers, thumb..pinky")
    out = []
    for i, entry in enumerate(fingers):
        if not isinstance(entry, dict):
            raise bad(f"finger {i + 1} is not an object")
        values = {}
        for key in ("rest", "minimum", "maximum"):
            v = entry.get(key)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise bad(f"{FINGERS[i]}: {key} must be a number")
            values[key] = float(v)
        if values["minimum"] > values["maximum"]:
            raise bad(f"{FINGERS[i]}: minimum is above maximum")
        inverted = entry.get("inverted", False)
        if not isinstance(inverted, bool):
            raise bad(f"{FINGERS[i]}: inverted must be true or false")
        out.append(FingerCalibration(inverted=inverted, **values))
    device = doc.get("device", "")
    return GloveProfile(device=device if isinstance(device, str) else "", fingers=out)


def export_profile(profile: GloveProfile, path: str | Path) -> Path:
    return atomic_write_bytes(path, profile_to_json(profile), keep_backup=False)


def import_profile(path: str | Path) -> GloveProfile:
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        raise PuppetFileError(path, f"cannot read the glove profile ({error.strerror or error})"
                              ) from None
    return profile_from_json(data, path)


class ProfileStore:
    """One JSON file per device identity under ``<config dir>/gloves``."""

    def __init__(self, directory: str | Path | None = None) -> None:
        self.directory = Path(directory) if directory else config_dir() / "gloves"

    def path_for(self, identity: str) -> Path:
        # Readable and unique: a slug of the identity plus a short hash of it.
        slug = re.sub(r"[^A-Za-z0-9._-]+", "_", identity).strip("._")[:60] or "glove"
        digest = hashlib.sha1(identity.encode("utf-8")).hexdigest()[:8]
        return self.directory / f"{slug}-{digest}.json"

    def save(self, profile: GloveProfile) -> Path:
        if not profile.device:
            raise ValueError("a profile needs its device identity to be saved")
        self.directory.mkdir(parents=True, exist_ok=True)
        return atomic_write_bytes(self.path_for(profile.device), profile_to_json(profile))

    def load(self, identity: str) -> GloveProfile | None:
        """The saved profile, None when there is none; PuppetFileError when it is damaged."""
        path = self.path_for(identity)
        if not path.exists():
            return None
        profile = import_profile(path)
        profile.device = identity
        return profile

    def identities(self) -> list[str]:
        out = []
        for path in sorted(self.directory.glob("*.json")):
            try:
                out.append(import_profile(path).device)
            except PuppetFileError:
                continue
        return out
