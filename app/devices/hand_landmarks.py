"""Hand landmarks → glove channels: the 21 MediaPipe hand landmarks (DEVICES.md "Camera hand
tracking") become five bends, splay, and the hand's orientation and position. Plain numpy.

Landmarks come in *view coordinates*: x to the right, y up, z toward the camera, in pixels
(:func:`view_points` converts MediaPipe's normalised image landmarks). Indices: 0 wrist; thumb
1 CMC, 2 MCP, 3 IP, 4 tip; index 5 MCP, 6 PIP, 7 DIP, 8 tip; middle 9–12; ring 13–16; pinky
17–20.

Bends, device-normalised 0 (straight) .. 1 (fully bent), before any calibration:

- a long finger's bend is its total flexion, the sum of the angles between consecutive
  segments wrist→MCP→PIP→DIP→TIP, over :data:`FULL_FLEXION_DEG`. Measured on the photos in
  ``../shared/hands``: 10–40° extended, 160–290° curled. A finger whose joints add up to a
  half turn is folded onto the palm, so the measure saturates there — a tight fist and a
  finger held down by the thumb both read fully bent, as a glove's bend sensor saturates;
- the thumb flexes mostly at its CMC, where a photo shows little angle, so it has its own
  measure: how far its tip reaches from the little finger's MCP, in palm lengths (about 1.4–1.7
  spread away from the palm, 0.1–1.2 folded over it).

Every performer's hand differs: these are raw readings, calibrated like any glove's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.devices.frame import Quat, Vec3

N_LANDMARKS = 21
WRIST = 0
THUMB_TIP = 4
INDEX_MCP, MIDDLE_MCP, RING_MCP, PINKY_MCP = 5, 9, 13, 17
PALM = (WRIST, INDEX_MCP, MIDDLE_MCP, RING_MCP, PINKY_MCP)
# wrist→MCP→PIP→DIP→TIP of index, middle, ring, pinky (finger 1..4)
LONG_FINGER_CHAINS = tuple((WRIST, m, m + 1, m + 2, m + 3)
                           for m in (INDEX_MCP, MIDDLE_MCP, RING_MCP, PINKY_MCP))
THUMB_CHAIN = (WRIST, 1, 2, 3, THUMB_TIP)
FINGER_LANDMARKS = (THUMB_CHAIN[1:], *(chain[1:] for chain in LONG_FINGER_CHAINS))

FULL_FLEXION_DEG = 180.0
THUMB_REACH_SPREAD = 1.7  # palm lengths from tip to little-finger MCP: thumb wide open = 0
THUMB_REACH_FOLDED = 0.5  # ... tip at the little finger's base = 1
SPLAY_FULL_DEG = 30.0  # angle between neighbouring proximal phalanges read as splay ±1
PALM_LENGTH_M = 0.09  # wrist to middle-finger MCP of an adult hand, for the camera distance


@dataclass(frozen=True, slots=True)
class HandReading:
    """What one set of landmarks says. ``bend`` is device-normalised (0 straight .. 1 bent);
    ``flexion_deg`` the long fingers' raw flexion sums; ``thumb_reach`` in palm lengths;
    ``splay`` per finger −1..1 (thumb and index from the middle finger, ring and pinky too;
    the middle finger's own is 0); ``in_view`` per finger whether all its landmarks lie inside
    the image (a finger that leaves the picture is the tracker's guess, not a measurement)."""

    bend: tuple[float, ...]
    flexion_deg: tuple[float, ...]
    thumb_reach: float
    splay: tuple[float, ...]
    in_view: tuple[bool, ...]
    palm_centre: Vec3  # view coordinates, pixels
    palm_size: float  # pixels (wrist → middle MCP, with depth)
    orientation: Quat


def view_points(normalised: np.ndarray, width: int, height: int) -> np.ndarray:
    """MediaPipe landmarks (x, y in 0..1 of the image, y down; z relative depth on the x
    scale, negative toward the camera) → view coordinates in pixels (x right, y up, z toward
    the camera), so angles and lengths mean the same across the image's aspect."""
    p = np.asarray(normalised, dtype=np.float64).reshape(N_LANDMARKS, 3)
    return np.column_stack((p[:, 0] * width, -p[:, 1] * height, -p[:, 2] * width))


def in_image(normalised: np.ndarray) -> np.ndarray:
    """Per landmark: inside the picture (normalised x and y within 0..1)."""
    p = np.asarray(normalised, dtype=np.float64).reshape(N_LANDMARKS, 3)
    return (p[:, 0] >= 0) & (p[:, 0] <= 1) & (p[:, 1] >= 0) & (p[:, 1] <= 1)


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-12 else np.zeros_like(v)


def segment_angle(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """The angle (degrees) between segment a→b and segment b→c: 0 when they are in line."""
    u, v = _unit(b - a), _unit(c - b)
    return math.degrees(math.acos(max(-1.0, min(1.0, float(u @ v)))))


def flexion(points: np.ndarray, chain: tuple[int, ...]) -> float:
    """Total flexion of a finger: the sum of the angles between its consecutive segments."""
    return sum(segment_angle(points[chain[i]], points[chain[i + 1]], points[chain[i + 2]])
               for i in range(len(chain) - 2))


def palm_length(points: np.ndarray) -> float:
    return float(np.linalg.norm(points[MIDDLE_MCP] - points[WRIST]))


def thumb_reach(points: np.ndarray) -> float:
    """Thumb tip to little-finger MCP, in palm lengths (the thumb's own bend measure)."""
    size = palm_length(points)
    return float(np.linalg.norm(points[THUMB_TIP] - points[PINKY_MCP])) / size if size else 0.0


def _clamp01(x: float) -> float:
    return min(1.0, max(0.0, x))


def bends(points: np.ndarray) -> tuple[tuple[float, ...], tuple[float, ...], float]:
    """(device-normalised bends thumb..pinky, long-finger flexion sums in degrees, thumb
    reach in palm lengths) from view-coordinate landmarks."""
    flex = tuple(flexion(points, chain) for chain in LONG_FINGER_CHAINS)
    reach = thumb_reach(points)
    thumb = _clamp01((THUMB_REACH_SPREAD - reach) / (THUMB_REACH_SPREAD - THUMB_REACH_FOLDED))
    return (thumb, *(_clamp01(f / FULL_FLEXION_DEG) for f in flex)), flex, reach


def palm_frame(points: np.ndarray, right_handed_view: bool) -> np.ndarray:
    """3x3 rotation, columns = the hand's axes in view coordinates: x across the palm, y from
    the wrist toward the middle finger, z out of the palm. Upright with the palm toward the
    camera, it is the identity, so yaw, pitch and roll stay far from their singularities in
    the poses a performer uses. ``right_handed_view``: the landmarks look like a right hand
    (MediaPipe's own label, which assumes a mirrored view) — the palm's side depends on it."""
    up = _unit(points[MIDDLE_MCP] - points[WRIST])
    across = points[INDEX_MCP] - points[PINKY_MCP]
    out = _unit(np.cross(up, across) if right_handed_view else np.cross(across, up))
    if not out.any() or not up.any():
        return np.eye(3)
    x = np.cross(up, out)
    return np.column_stack((x, up, out))


def matrix_to_quat(m: np.ndarray) -> Quat:
    """Rotation matrix → unit quaternion (w, x, y, z), w ≥ 0 (Shepperd's branch choice for
    accuracy near 180°)."""
    trace = float(m[0, 0] + m[1, 1] + m[2, 2])
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s)
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = ((m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s)
    a = np.asarray(q, dtype=np.float64)
    a = a / np.linalg.norm(a)
    if a[0] < 0:
        a = -a
    return (float(a[0]), float(a[1]), float(a[2]), float(a[3]))


def splay(points: np.ndarray, frame: np.ndarray) -> tuple[float, ...]:
    """Abduction per finger, −1..1: the angle in the palm plane between a finger's proximal
    segment (MCP→PIP; the thumb's MCP→IP) and the middle finger's, over SPLAY_FULL_DEG,
    positive away from the middle finger. What a camera sees and a P5 cannot."""
    x, y = frame[:, 0], frame[:, 1]

    def heading(a: int, b: int) -> float:
        d = points[b] - points[a]
        return math.atan2(float(d @ x), float(d @ y))

    middle = heading(MIDDLE_MCP, MIDDLE_MCP + 1)
    # x runs across the palm toward the thumb on a left hand, away from it on a right one
    thumb_side = 1.0 if float((points[INDEX_MCP] - points[PINKY_MCP]) @ x) > 0 else -1.0
    sides = (thumb_side, thumb_side, 0.0, -thumb_side, -thumb_side)
    out = []
    for f, (a, b) in enumerate(((2, 3), (5, 6), (9, 10), (13, 14), (17, 18))):
        if f == 2:
            out.append(0.0)
            continue
        delta = math.degrees(heading(a, b) - middle)
        delta = (delta + 180.0) % 360.0 - 180.0
        out.append(max(-1.0, min(1.0, sides[f] * delta / SPLAY_FULL_DEG)))
    return tuple(out)


def read_hand(normalised: np.ndarray, width: int, height: int,
              right_handed_view: bool) -> HandReading:
    """Everything the glove frame needs from one hand's normalised image landmarks."""
    points = view_points(normalised, width, height)
    bend, flex, reach = bends(points)
    inside = in_image(normalised)
    frame = palm_frame(points, right_handed_view)
    centre = points[list(PALM)].mean(axis=0)
    return HandReading(
        bend=bend, flexion_deg=flex, thumb_reach=reach, splay=splay(points, frame),
        in_view=tuple(bool(inside[list(ids)].all()) for ids in FINGER_LANDMARKS),
        palm_centre=(float(centre[0]), float(centre[1]), float(centre[2])),
        palm_size=palm_length(points), orientation=matrix_to_quat(frame))


def focal_length_px(width: int, horizontal_fov_deg: float) -> float:
    """Pinhole focal length in pixels for an image ``width`` wide seen over the given field."""
    return 0.5 * width / math.tan(math.radians(horizontal_fov_deg) / 2.0)


def hand_position(reading: HandReading, width: int, height: int,
                  horizontal_fov_deg: float) -> Vec3 | None:
    """The palm centre in metres relative to the camera, x right, y up, z toward the camera
    (so it is negative: the hand is in front of it). The distance comes from the palm's size
    in the picture: an adult palm (PALM_LENGTH_M) that looks L pixels long is f·PALM/L away."""
    if reading.palm_size <= 1e-6:
        return None
    f = focal_length_px(width, horizontal_fov_deg)
    distance = f * PALM_LENGTH_M / reading.palm_size
    cx, cy = 0.5 * width, -0.5 * height
    x = (reading.palm_centre[0] - cx) * distance / f
    y = (reading.palm_centre[1] - cy) * distance / f
    return (float(x), float(y), float(-distance))

