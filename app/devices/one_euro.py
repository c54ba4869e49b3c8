"""One Euro filter (Casiez, Roussel, Vogel, CHI 2012; DEVICES.md "Filtering"): a low-pass
whose cutoff rises with speed, so still hands stop jittering and fast moves do not lag.

    fc = min_cutoff + beta·|dx̂|,   tau = 1 / (2π·fc),   alpha = 1 / (1 + tau/Te)

with the derivative dx̂ smoothed at its own cutoff ``d_cutoff``. One filter per channel:
each finger, the position (a 3-vector, speed = its norm) and the orientation (slerp toward the
new quaternion by alpha, speed = angular speed). Bends are filtered in device-normalised
units (``bend_norm``) so one ``beta`` means the same on every glove; ``bend`` stays raw.

Lag: exponential smoothing with this alpha lags a steady ramp by exactly tau, so the lag a
channel adds right now is 1 / (2π·fc) — shown to the user next to the settings.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from app.devices.frame import FINGERS, GloveFrame, Quat, Valid

RESET_AFTER = 0.5  # s without a valid sample: start afresh instead of sweeping from stale


@dataclass(frozen=True, slots=True)
class OneEuroParams:
    min_cutoff: float = 1.0  # Hz; lower = less jitter at rest, more lag at rest
    beta: float = 0.0  # 1/unit; higher = less lag when moving fast
    d_cutoff: float = 1.0  # Hz, for the derivative

    def __post_init__(self) -> None:
        if self.min_cutoff <= 0 or self.d_cutoff <= 0 or self.beta < 0:
            raise ValueError("One Euro: cutoffs must be positive and beta not negative")

    def cutoff(self, speed: float) -> float:
        return self.min_cutoff + self.beta * abs(speed)

    def lag(self, speed: float = 0.0) -> float:
        """Seconds of lag added at this speed (at rest: the most it ever adds)."""
        return 1.0 / (2.0 * math.pi * self.cutoff(speed))


def smoothing_alpha(cutoff: float, dt: float) -> float:
    tau = 1.0 / (2.0 * math.pi * cutoff)
    return 1.0 / (1.0 + tau / dt)


class OneEuroFilter:
    """A scalar or vector channel."""

    def __init__(self, params: OneEuroParams = OneEuroParams()) -> None:
        self.params = params
        self.reset()

    def reset(self) -> None:
        self._x: np.ndarray | None = None
        self._dx: np.ndarray | None = None
        self._t = 0.0
        self._cutoff = self.params.min_cutoff

    @property
    def lag(self) -> float:
        """The lag this channel adds at its current speed, seconds."""
        return 1.0 / (2.0 * math.pi * self._cutoff)

    @property
    def last_time(self) -> float | None:
        return None if self._x is None else self._t

    def __call__(self, x: float | Sequence[float] | np.ndarray, t: float) -> np.ndarray:
        value = np.asarray(x, dtype=float)
        if self._x is None:
            self._x, self._dx, self._t = value.copy(), np.zeros_like(value), t
            return value.copy()
        dt = t - self._t
        if dt <= 0:  # a duplicate timestamp: nothing new to smooth
            return self._x.copy()
        dx = (value - self._x) / dt
        self._dx = self._dx + smoothing_alpha(self.params.d_cutoff, dt) * (dx - self._dx)
        self._cutoff = self.params.cutoff(float(np.linalg.norm(self._dx)))
        self._x = self._x + smoothing_alpha(self._cutoff, dt) * (value - self._x)
        self._t = t
        return self._x.copy()


def slerp(a: Quat, b: Quat, u: float) -> Quat:
    """Shortest-path spherical interpolation between unit quaternions (w, x, y, z)."""
    qa, qb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    dot = float(qa @ qb)
    if dot < 0:  # q and −q are the same rotation: take the short way
        qb, dot = -qb, -dot
    if dot > 0.9995:
        q = qa + u * (qb - qa)
    else:
        theta = math.acos(min(1.0, dot))
        q = (math.sin((1 - u) * theta) * qa + math.sin(u * theta) * qb) / math.sin(theta)
    q = q / np.linalg.norm(q)
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


def quat_angle(a: Quat, b: Quat) -> float:
    """Angle (rad) of the rotation between two unit quaternions."""
    dot = abs(float(np.dot(a, b)))
    return 2.0 * math.acos(min(1.0, dot))


class QuaternionOneEuroFilter:
    """Orientation: speed is the angular speed (rad/s); the step is a slerp by alpha."""

    def __init__(self, params: OneEuroParams = OneEuroParams()) -> None:
        self.params = params
        self.reset()

    def reset(self) -> None:
        self._q: Quat | None = None
        self._speed = 0.0
        self._t = 0.0
        self._cutoff = self.params.min_cutoff

    @property
    def lag(self) -> float:
        return 1.0 / (2.0 * math.pi * self._cutoff)

    @property
    def last_time(self) -> float | None:
        return None if self._q is None else self._t

    def __call__(self, q: Quat, t: float) -> Quat:
        if self._q is None:
            self._q, self._t = tuple(q), t
            return self._q
        dt = t - self._t
        if dt <= 0:
            return self._q
        speed = quat_angle(self._q, q) / dt
        self._speed += smoothing_alpha(self.params.d_cutoff, dt) * (speed - self._speed)
        self._cutoff = self.params.cutoff(self._speed)
        self._q = slerp(self._q, q, smoothing_alpha(self._cutoff, dt))
        self._t = t
        return self._q


# Defaults tuned as DEVICES.md suggests: low min_cutoff for still hands, beta for fast moves.
# Units: bends in 0..1 per second, position in metres per second, orientation in rad/s.
DEFAULT_BEND = OneEuroParams(min_cutoff=1.5, beta=2.0, d_cutoff=1.0)
DEFAULT_POSITION = OneEuroParams(min_cutoff=1.0, beta=5.0, d_cutoff=1.0)
DEFAULT_ORIENTATION = OneEuroParams(min_cutoff=1.0, beta=0.5, d_cutoff=1.0)


@dataclass(frozen=True)
class FilterSettings:
    """Per-channel parameters; ``enabled`` False passes frames through untouched."""

    bends: tuple[OneEuroParams, ...] = field(default_factory=lambda: (DEFAULT_BEND,) * 5)
    position: OneEuroParams = DEFAULT_POSITION
    orientation: OneEuroParams = DEFAULT_ORIENTATION
    enabled: bool = True

    def __post_init__(self) -> None:
        if len(self.bends) != 5:
            raise ValueError("FilterSettings needs parameters for five fingers")

    def max_lag(self) -> dict[str, float]:
        """Lag at rest per channel (the most each one adds), seconds."""
        lags = {name: p.lag() for name, p in zip(FINGERS, self.bends, strict=True)}
        lags["position"] = self.position.lag()
        lags["orientation"] = self.orientation.lag()
        return lags

    def to_dict(self) -> dict:
        def one(p: OneEuroParams) -> dict:
            return {"min_cutoff": p.min_cutoff, "beta": p.beta, "d_cutoff": p.d_cutoff}

        return {"enabled": self.enabled, "bends": [one(p) for p in self.bends],
                "position": one(self.position), "orientation": one(self.orientation)}

    @staticmethod
    def from_dict(data: dict) -> FilterSettings:
        def one(d: dict) -> OneEuroParams:
            return OneEuroParams(float(d["min_cutoff"]), float(d["beta"]), float(d["d_cutoff"]))

        return FilterSettings(tuple(one(d) for d in data["bends"]), one(data["position"]),
                              one(data["orientation"]), bool(data.get("enabled", True)))


class GloveFilter:
    """Filters whole frames, channel by channel. An invalid channel is held (not updated);
    one that comes back after RESET_AFTER seconds starts afresh."""

    def __init__(self, settings: FilterSettings | None = None) -> None:
        self.settings = settings or FilterSettings()
        self._build()

    def _build(self) -> None:
        self._bends = [OneEuroFilter(p) for p in self.settings.bends]
        self._position = OneEuroFilter(self.settings.position)
        self._orientation = QuaternionOneEuroFilter(self.settings.orientation)

    def configure(self, settings: FilterSettings) -> None:
        """New parameters take effect at once (the state restarts from the next sample)."""
        self.settings = settings
        self._build()

    def reset(self) -> None:
        self._build()

    def lag(self) -> dict[str, float]:
        """The lag each channel adds right now, seconds (0 when filtering is off)."""
        if not self.settings.enabled:
            return dict.fromkeys((*FINGERS, "position", "orientation"), 0.0)
        lags = {name: f.lag for name, f in zip(FINGERS, self._bends, strict=True)}
        lags["position"] = self._position.lag
        lags["orientation"] = self._orientation.lag
        return lags

    def apply(self, frame: GloveFrame) -> GloveFrame:
        if not self.settings.enabled:
            return frame
        t = frame.t
        norms = list(frame.bend_norm)
        for i, f in enumerate(self._bends):
            if frame.valid & Valid.finger(i):
                _restart_if_stale(f, t)
                norms[i] = float(min(1.0, max(0.0, f(norms[i], t))))
        position = frame.position
        if position is not None and frame.valid & Valid.POSITION:
            _restart_if_stale(self._position, t)
            p = self._position(position, t)
            position = (float(p[0]), float(p[1]), float(p[2]))
        orientation = frame.orientation
        if orientation is not None and frame.valid & Valid.ORIENTATION:
            _restart_if_stale(self._orientation, t)
            orientation = self._orientation(orientation, t)
        return replace(frame, bend_norm=tuple(norms), position=position, orientation=orientation)


def _restart_if_stale(f: OneEuroFilter | QuaternionOneEuroFilter, t: float) -> None:
    last = f.last_time
    if last is not None and t - last > RESET_AFTER:
        f.reset()
