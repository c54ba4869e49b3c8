"""The virtual hand inside the puppet (THESIS §6.2.2): a rotation point (the wrist), five
fingertips F01..F05 where each finger's curve meets its bone, the curves themselves, and the
finger objects that say which finger drives which link / connection."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from app.model.geometry import Vec3
from app.model.ranges import ranged

FINGER_NAMES = ("thumb", "index", "middle", "ring", "pinky")
# How a finger's bend drives its element (the connection matrix's DriveMode values, THESIS §6):
# kept as plain strings here because the model must not import the device layer.
FINGER_MODES = ("absolute", "relative", "rate")


def _zeros3() -> Vec3:
    return np.zeros(3)


@dataclass(eq=False)
class HandModel:
    """Rotation point and fingertips in puppet space; ``curves[i]`` are the control points of
    the spline-like curve from the rotation point to fingertip i (may be empty: a straight
    line is drawn)."""

    rotation_point: Vec3 = field(default_factory=_zeros3)
    fingertips: np.ndarray = field(default_factory=lambda: np.zeros((5, 3)))
    curves: list[np.ndarray] = field(default_factory=lambda: [np.zeros((0, 3))] * 5)

    def finger_vector(self, finger: int) -> Vec3:
        """RF_i: rotation point → fingertip i."""
        return self.fingertips[finger] - self.rotation_point

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, HandModel)
            and np.array_equal(self.rotation_point, other.rotation_point)
            and np.array_equal(self.fingertips, other.fingertips)
            and len(self.curves) == len(other.curves)
            and all(np.array_equal(a, b) for a, b in zip(self.curves, other.curves, strict=True))
        )


@dataclass
class FingerObject:
    """FINGER01..05 of the thesis file: finger i drives ``related_link`` of
    ``related_conn`` (-1 = nothing) when ``active``, scaled by ``gain``, bent the other way
    when ``invert``, in drive ``mode`` (one of :data:`FINGER_MODES`). The defaults are what a
    thesis file without these attributes means."""

    finger: int
    related_link: int = -1
    related_conn: int = -1
    active: bool = False
    gain: float = ranged(1.0, -5.0, 5.0)
    invert: bool = False
    mode: str = "relative"


def default_finger_objects() -> list[FingerObject]:
    return [FingerObject(finger=i) for i in range(5)]


# eq. 6.1's falloff σ is a length in puppet units; 0 asks for the automatic one
SIGMA_LIMIT = 1e6


@dataclass
class HandControl:
    """How the hand in the puppet moves the parts it drives (THESIS §6.2.2, 9.2), saved with
    the puppet (HANDOBJECT's YAWGAIN, SIGMA, LATEX, BENDRATE) and set where the Connection
    Matrix is. The defaults are what a file without them means.

    ``yaw_gain``: the hand's yaw → yaw of the driven parts about the wrist, the optional
    second DOF (0 = off); ``sigma``: eq. 6.1's falloff q_i = q_0 · exp(−d_i / σ) in puppet
    units (0 = automatic, a fraction of the hand's size); ``latex``: latex resistance, the
    damping time constant in seconds at full deflection (it grows with the deflection, only
    while opening further); ``bend_rate``: how much the bend's rate of change speeds the part
    up (fast fingers, fast mouth)."""

    yaw_gain: float = ranged(0.0, -5.0, 5.0)
    sigma: float = ranged(0.0, 0.0, SIGMA_LIMIT)
    latex: float = ranged(0.02, 0.0, 1.0)
    bend_rate: float = ranged(2.5, 0.0, 20.0)
