"""The one immutable glove sample every source produces (DEVICES.md, "The glove frame").

Finger order is always **thumb, index, middle, ring, pinky**; each device converts from its
native order. ``bend`` is the raw device value (range in ``bend_range``); ``bend_norm`` is 0 =
straight .. 1 = fully bent — the device's plain raw/range mapping until calibration replaces it
(``calibrated`` then says so). Quaternions are ``(w, x, y, z)``, unit length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import IntFlag

FINGERS = ("thumb", "index", "middle", "ring", "pinky")
N_FINGERS = 5
# An extra naming a tracking dropout: the device is there but sees no hand (a camera whose
# performer stepped out of the picture). Its value is the seconds since the hand was last
# seen; such a frame has no valid channel and the performance holds, then fades to rest.
DROPOUT_EXTRA = "dropout_s"

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


class Valid(IntFlag):
    """Per-channel validity: an LED dropout clears POSITION/ORIENTATION, never the bends."""

    NONE = 0
    THUMB = 1
    INDEX = 2
    MIDDLE = 4
    RING = 8
    PINKY = 16
    BENDS = 31
    POSITION = 32
    ORIENTATION = 64
    BUTTONS = 128
    ALL = 255

    @staticmethod
    def finger(i: int) -> Valid:
        return Valid(1 << i)


class Button(IntFlag):
    """One button namespace for every device. A..D are the P5's own bit values; the rest are
    LucidGloves' flags and MIDI pads; EXPRESSION_1..4 let a pad trigger Normal/Happy/Sad/Funny."""

    NONE = 0
    A = 1
    B = 2
    C = 4
    D = 8
    JOY_CLICK = 16
    TRIGGER = 32
    GRAB = 64
    PINCH = 128
    MENU = 256
    CALIBRATE = 512
    EXPRESSION_1 = 1024
    EXPRESSION_2 = 2048
    EXPRESSION_3 = 4096
    EXPRESSION_4 = 8192


@dataclass(frozen=True, slots=True)
class GloveFrame:
    """One sample. ``t`` is time.monotonic() seconds when it was read (a replayed take keeps
    the recorded ``t`` so filters reproduce the take bit for bit). ``extras`` carries named
    device-specific analog values (splay, per-joint curls, joystick) as (name, value) pairs."""

    t: float
    bend: tuple[float, ...]
    bend_norm: tuple[float, ...]
    bend_range: tuple[float, float] = (0.0, 1.0)
    position: Vec3 | None = None
    orientation: Quat | None = None
    buttons: int = 0
    valid: Valid = Valid.BENDS
    seq: int = 0
    source: str = ""
    calibrated: bool = False
    extras: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        if len(self.bend) != N_FINGERS or len(self.bend_norm) != N_FINGERS:
            raise ValueError("a GloveFrame needs exactly five bends, thumb..pinky")

    def is_valid(self, channel: Valid) -> bool:
        return (self.valid & channel) == channel

    def extra(self, name: str, default: float | None = None) -> float | None:
        for key, value in self.extras:
            if key == name:
                return value
        return default

    def pressed(self, button: Button) -> bool:
        return bool(self.buttons & button)

    def yaw_pitch_roll(self) -> Vec3 | None:
        """Orientation as (yaw about y, pitch about x, roll about z) in radians, or None."""
        if self.orientation is None:
            return None
        return quat_to_yaw_pitch_roll(self.orientation)

    def with_bend_norm(self, bend_norm: tuple[float, ...], calibrated: bool = True) -> GloveFrame:
        return replace(self, bend_norm=tuple(bend_norm), calibrated=calibrated)


def normalise_raw(values: tuple[float, ...], low: float, high: float) -> tuple[float, ...]:
    """Device-level raw → 0..1 mapping (before calibration), clamped."""
    span = high - low
    if span <= 0:
        return tuple(0.0 for _ in values)
    return tuple(min(1.0, max(0.0, (v - low) / span)) for v in values)


def quat_to_yaw_pitch_roll(q: Quat) -> Vec3:
    """Y-up convention: yaw about +y, pitch about +x, roll about +z (intrinsic Y-X-Z)."""
    w, x, y, z = q
    # Rotation matrix entries needed for the Y-X-Z decomposition.
    r02 = 2 * (x * z + w * y)
    r12 = 2 * (y * z - w * x)
    r22 = 1 - 2 * (x * x + y * y)
    r10 = 2 * (x * y + w * z)
    r11 = 1 - 2 * (x * x + z * z)
    pitch = math.asin(max(-1.0, min(1.0, -r12)))
    yaw = math.atan2(r02, r22)
    roll = math.atan2(r10, r11)
    return (yaw, pitch, roll)


def quat_from_yaw_pitch_roll(yaw: float, pitch: float, roll: float) -> Quat:
    """Inverse of :func:`quat_to_yaw_pitch_roll`: q = q_yaw · q_pitch · q_roll."""
    qy = (math.cos(yaw / 2), 0.0, math.sin(yaw / 2), 0.0)
    qx = (math.cos(pitch / 2), math.sin(pitch / 2), 0.0, 0.0)
    qz = (math.cos(roll / 2), 0.0, 0.0, math.sin(roll / 2))
    return quat_mul(quat_mul(qy, qx), qz)


def quat_mul(a: Quat, b: Quat) -> Quat:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )
