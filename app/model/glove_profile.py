"""A glove calibration profile stored with the puppet: per finger the rest bend, the usable
range and whether the sensor reads inverted (THESIS §6, Input → Data Glove)."""

from __future__ import annotations

from dataclasses import dataclass, field

from app.model.ranges import ranged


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
