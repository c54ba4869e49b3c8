"""The devices a headless run reads (``python -m app perform``, the studio's take replay):
each gives one sample per tick on the performance's simulated clock, so a run is
reproducible and a take gives the same hull vertices wherever it is performed.

It sits in the takes layer because a ``take:`` may be a performance take (PSPERF,
:mod:`app.takes.take`) as well as a device take (PSTAKE).
"""

from __future__ import annotations

from app.control.performance import RATE_HZ, ClockedSimulatedGlove
from app.devices.base import DeviceError, GloveDevice
from app.devices.registry import open_device
from app.model.errors import PuppetFileError
from app.takes.take import replay_device


def headless_device(spec: str, script: str | None = None) -> GloveDevice:
    """``simulated[:SCRIPT]`` → :class:`ClockedSimulatedGlove` (``script`` overrides);
    ``take:PATH`` → an unpaced replay of a take of either format (its schedule, filter and
    calibration as recorded); ``camera:VIDEO`` → the video on the simulated clock; anything
    else → :func:`open_device` (live, paced by the hardware). Raises DeviceError, naming the
    file when a take cannot be read."""
    kind, _, arg = spec.partition(":")
    kind = kind.strip().lower()
    if kind == "simulated":
        from app.devices.simulated import SCRIPTS

        name = script or arg or "talk"
        if name not in SCRIPTS:
            raise DeviceError(f"simulated glove: no script {name!r}; choose one of "
                              f"{', '.join(SCRIPTS)}")
        return ClockedSimulatedGlove(name)
    if script:
        raise DeviceError("--script only applies to the simulated glove")
    if kind == "take":
        if not arg:
            raise DeviceError("take needs a file, e.g. take:performance.take")
        try:
            return replay_device(arg)
        except PuppetFileError as error:
            raise DeviceError(str(error)) from None
    if kind == "camera":  # a video or image folder plays on the simulated clock
        from app.devices.camera import open_camera

        return open_camera(arg, clock_rate=RATE_HZ)
    return open_device(spec)
