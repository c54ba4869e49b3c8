"""A glove calibration profile stored with the puppet: per finger the rest bend, the usable
range and whether the sensor reads inverted (THESIS §6, Input → Data Glove).

The one home of glove profiles: the profile itself, its JSON file (import/export, and the
``calibration`` a take records) and the store that keeps one per device identity in the
user's config directory (``PUPPET_STUDIO_CONFIG_DIR`` overrides it). The puppet file's
GLOVEPROFILE section is part of the puppet's format (:mod:`app.model.io.puppet_xml`)."""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from app.model.errors import PuppetFileError
from app.model.hand import FINGER_NAMES as FINGERS
from app.model.io.atomic import atomic_write_bytes
from app.model.ranges import ranged

CONFIG_ENV = "PUPPET_STUDIO_CONFIG_DIR"
PROFILE_FORMAT = "puppet-studio-glove-profile"
PROFILE_VERSION = 1


@dataclass
class FingerCalibration:
    """Normalised bends 0 (straight) .. 1 (fully bent). ``rest`` is the relaxed hand inside the
    puppet; motion relative to it drives the puppet; ``minimum``/``maximum`` bound the range
    the wearer actually reaches."""

    rest: float = ranged(0.0, 0.0, 1.0)
    minimum: float = ranged(0.0, 0.0, 1.0)
    maximum: float = ranged(1.0, 0.0, 1.0)  # above ``minimum``: an empty range moves nothing
    inverted: bool = False

    def normalise(self, bend: float) -> float:
        """Map a raw normalised bend into 0..1 of this finger's calibrated range."""
        span = self.maximum - self.minimum
        value = 0.0 if span <= 0 else (bend - self.minimum) / span
        value = min(1.0, max(0.0, value))
        return 1.0 - value if self.inverted else value


@dataclass
class GloveProfile:
    device: str = ""
    fingers: list[FingerCalibration] = field(
        default_factory=lambda: [FingerCalibration() for _ in range(5)]
    )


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
