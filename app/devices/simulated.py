"""A simulated glove: scripted motions (``talk``, ``open-close``, ``wave``, ``idle``) and
settable sliders (keyboard/mouse in the studio). It is the default device when nothing is
plugged in, so the studio performs out of the box. Deterministic: sample n of a script is a
pure function of n / rate, so two runs give the same bends."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable

import numpy as np

from app.devices.base import DeviceError, DeviceInfo, GloveDevice
from app.devices.frame import GloveFrame, Quat, Valid, Vec3, quat_from_yaw_pitch_roll

RATE_HZ = 120.0
REST_BEND = 0.35  # a relaxed hand inside a puppet is half closed


def _talk(t: float) -> float:
    """Mouth aperture 0..1: syllables at ~4 Hz under a slower phrase envelope with pauses."""
    syllable = 0.5 - 0.5 * math.cos(2 * math.pi * 4.0 * t)
    phrase = 0.55 + 0.45 * math.sin(2 * math.pi * 0.37 * t)
    pause = 0.0 if (t % 3.1) > 2.6 else 1.0  # a breath between phrases: mouth closes
    return syllable * phrase * pause


def _script_talk(t: float) -> tuple[list[float], Vec3, Quat]:
    """Four fingers (upper lip) and thumb (lower lip) open together: the hand opens by the
    aperture, so every finger straightens from a closed grip."""
    a = _talk(t)
    bends = [0.85 * (1.0 - a)] * 5
    yaw = 0.15 * math.sin(2 * math.pi * 0.2 * t)
    return bends, (0.0, 0.02 * math.sin(2 * math.pi * 0.5 * t), 0.6), \
        quat_from_yaw_pitch_roll(yaw, 0.0, 0.0)


def _script_open_close(t: float) -> tuple[list[float], Vec3, Quat]:
    """The whole hand opens wide and shuts again every 2 s, starting shut: the hand sits in
    the puppet closed, as the mouth is modelled, so the first sample (the rest pose a
    performance takes when the glove has none) is the closed mouth and opening opens it."""
    b = 0.5 + 0.5 * math.cos(2 * math.pi * 0.5 * t)
    return [b] * 5, (0.0, 0.0, 0.6), (1.0, 0.0, 0.0, 0.0)


def _script_wave(t: float) -> tuple[list[float], Vec3, Quat]:
    """A travelling wave across the fingers while the hand sways."""
    bends = [0.5 - 0.5 * math.cos(2 * math.pi * 1.0 * t - 0.6 * i) for i in range(5)]
    yaw = 0.5 * math.sin(2 * math.pi * 0.5 * t)
    x = 0.1 * math.sin(2 * math.pi * 0.5 * t)
    return bends, (x, 0.0, 0.6), quat_from_yaw_pitch_roll(yaw, 0.0, 0.1 * math.sin(t))


def _script_idle(t: float) -> tuple[list[float], Vec3, Quat]:
    """Resting hand: slow breathing and a little tremor (incommensurate sines, no RNG)."""
    bends = [REST_BEND + 0.02 * math.sin(2 * math.pi * 0.25 * t + i)
             + 0.004 * math.sin(2 * math.pi * 7.3 * t + 2.1 * i) for i in range(5)]
    return bends, (0.0, 0.005 * math.sin(2 * math.pi * 0.25 * t), 0.6), (1.0, 0.0, 0.0, 0.0)


def _script_sliders(t: float) -> tuple[list[float], Vec3, Quat]:
    return [0.0] * 5, (0.0, 0.0, 0.6), (1.0, 0.0, 0.0, 0.0)


SCRIPTS: dict[str, Callable[[float], tuple[list[float], Vec3, Quat]]] = {
    "talk": _script_talk,
    "open-close": _script_open_close,
    "wave": _script_wave,
    "idle": _script_idle,
    "sliders": _script_sliders,
}


def talk_aperture(t: float) -> float:
    """The mouth aperture the ``talk`` script performs at script time t (for checks)."""
    return _talk(t)


class SimulatedGlove(GloveDevice):
    """``paced`` sleeps so samples come at ``rate`` Hz in real time; unpaced returns at once
    (headless runs, benchmarks). Either way sample n uses script time n / rate."""

    kind = "simulated"

    def __init__(self, script: str = "talk", rate: float = RATE_HZ, paced: bool = True,
                 noise: float = 0.0) -> None:
        super().__init__()
        if not 0.0 <= noise <= 0.5:
            raise DeviceError("simulated glove: noise must be between 0 and 0.5")
        # sensor jitter (normalised bend units, standard deviation), seeded by the sample
        # number so a noisy run is still reproducible
        self.noise = float(noise)
        if script not in SCRIPTS:
            raise DeviceError(f"simulated glove: no script {script!r}; choose one of "
                              f"{', '.join(SCRIPTS)}")
        if rate <= 0:
            raise DeviceError("simulated glove: the rate must be positive")
        self.script = script
        self.rate = rate
        self.paced = paced
        self._sliders: list[float | None] = [None] * 5
        self._buttons = 0
        self._slider_lock = threading.Lock()
        self._n = 0
        self._t0 = 0.0

    @property
    def info(self) -> DeviceInfo:
        spec = f"simulated:{self.script}" + (f"?noise={self.noise:g}" if self.noise else "")
        return DeviceInfo("simulated", "simulated", f"Simulated glove ({self.script})", spec)

    # -- sliders (thread-safe: the GUI sets them while the worker reads) ----------------------
    def set_slider(self, finger: int, value: float | None) -> None:
        """Hold finger (0 thumb .. 4 pinky) at ``value`` (0..1), overriding the script; None
        gives it back to the script."""
        if not 0 <= finger < 5:
            raise ValueError("finger must be 0 (thumb) .. 4 (pinky)")
        with self._slider_lock:
            self._sliders[finger] = None if value is None else min(1.0, max(0.0, float(value)))

    def set_buttons(self, buttons: int) -> None:
        with self._slider_lock:
            self._buttons = int(buttons)

    def set_script(self, script: str) -> None:
        if script not in SCRIPTS:
            raise DeviceError(f"simulated glove: no script {script!r}")
        self.script = script

    def script_time(self, n: int | None = None) -> float:
        """Script time of sample n (default: the last one read)."""
        return (self._n if n is None else n) / self.rate

    # -- device --------------------------------------------------------------------------------
    def _open(self) -> None:
        self._n = 0
        self._t0 = time.monotonic()

    def _close(self) -> None:
        pass

    def _read(self, timeout: float) -> GloveFrame | None:
        n = self._n + 1
        if self.paced:
            due = self._t0 + n / self.rate
            wait = due - time.monotonic()
            if wait > timeout:
                time.sleep(max(0.0, timeout))
                return None
            if wait > 0:
                time.sleep(wait)
            elif wait < -0.25:  # fell far behind (debugger, suspended): do not burst-catch up
                self._t0 = time.monotonic() - n / self.rate
        self._n = n
        return self.sample(n, time.monotonic())

    def sample(self, n: int, t: float) -> GloveFrame:
        bends, position, orientation = SCRIPTS[self.script](n / self.rate)
        with self._slider_lock:
            for i, value in enumerate(self._sliders):
                if value is not None:
                    bends[i] = value
            buttons = self._buttons
        if self.noise > 0:
            jitter = np.random.default_rng(n).normal(0.0, self.noise, 5)
            bends = [b + float(j) for b, j in zip(bends, jitter, strict=True)]
        bend = tuple(min(1.0, max(0.0, b)) for b in bends)
        return GloveFrame(t=t, bend=bend, bend_norm=bend, bend_range=(0.0, 1.0),
                          position=position, orientation=orientation, buttons=buttons,
                          valid=Valid.ALL, seq=n, source=f"simulated:{self.script}")
