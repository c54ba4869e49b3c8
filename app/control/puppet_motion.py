"""The whole puppet follows the glove (THESIS §6): the glove's position moves it through
space, its orientation turns it — both relative to where the hand was when following began,
scaled, optional. The result is one rigid model transform for the puppet: the skin simulates
in the puppet's own frame and the viewport draws it with this transform on top, so the mouth
and the travelling puppet combine (a talking puppet that walks and turns its head)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.control.hand_in_puppet import rotation_about
from app.devices.frame import GloveFrame, Valid


@dataclass(frozen=True)
class MotionParams:
    """``enabled`` False keeps the puppet where it is. ``translation_scale``: puppet units
    per metre of glove motion; ``rotation_scale``: fraction of the glove's yaw/pitch/roll the
    puppet turns by; ``pivot``: the point it turns about (None: the hand's rotation point)."""

    enabled: bool = False
    translation_scale: float = 2.0
    rotation_scale: float = 0.6
    pivot: tuple[float, float, float] | None = None


class PuppetMotion:
    def __init__(self, params: MotionParams | None = None,
                 pivot: np.ndarray | None = None) -> None:
        self.params = params or MotionParams()
        p = self.params.pivot if self.params.pivot is not None else pivot
        self.pivot = np.zeros(3) if p is None else np.asarray(p, dtype=np.float64)
        self.reset()

    def reset(self) -> None:
        """The next valid sample becomes the reference (the puppet stays put there)."""
        self._ref_position: np.ndarray | None = None
        self._ref_ypr: np.ndarray | None = None
        self._offset = np.zeros(3)
        self._turn = np.eye(4)

    def transform(self, frame: GloveFrame | None) -> np.ndarray:
        """4x4 puppet → world. A channel missing from a frame (an LED dropout) holds its last
        value, so the puppet never jumps back to the reference."""
        if not self.params.enabled:
            return np.eye(4)
        if frame is not None and frame.position is not None and frame.valid & Valid.POSITION:
            pos = np.asarray(frame.position, dtype=np.float64)
            if self._ref_position is None:
                self._ref_position = pos
            self._offset = self.params.translation_scale * (pos - self._ref_position)
        ypr = (frame.yaw_pitch_roll() if frame is not None and frame.valid & Valid.ORIENTATION
               else None)
        if ypr is not None:
            a = np.asarray(ypr, dtype=np.float64)
            if self._ref_ypr is None:
                self._ref_ypr = a
            yaw, pitch, roll = self.params.rotation_scale * (a - self._ref_ypr)
            self._turn = (rotation_about(self.pivot, np.array([0.0, 1.0, 0.0]), yaw)
                          @ rotation_about(self.pivot, np.array([1.0, 0.0, 0.0]), pitch)
                          @ rotation_about(self.pivot, np.array([0.0, 0.0, 1.0]), roll))
        out = self._turn.copy()
        out[:3, 3] += self._offset
        return out

    def faded(self, transform: np.ndarray, u: float) -> np.ndarray:
        """Blend a transform toward identity by u (0 = as is, 1 = rest) — device loss."""
        if u <= 0:
            return transform
        return blend_rigid(transform, np.eye(4), u)


def blend_rigid(a: np.ndarray, b: np.ndarray, u: float) -> np.ndarray:
    """Rigid blend of two 4x4 transforms (slerp of rotation, lerp of translation)."""
    from scipy.spatial.transform import Rotation, Slerp

    rots = Rotation.from_matrix(np.stack([a[:3, :3], b[:3, :3]]))
    out = np.eye(4)
    out[:3, :3] = Slerp([0.0, 1.0], rots)([u]).as_matrix()[0]
    out[:3, 3] = (1 - u) * a[:3, 3] + u * b[:3, 3]
    return out
