"""The driver registry: which device a spec opens and what is plugged in. The drivers import
``app.devices.base`` (the device interface); only this module knows the drivers, so there is
no import circle between the interface and its implementations.

Each driver kind has one opener ``(arg) -> GloveDevice`` in :data:`OPENERS` (aliases share
one); ``open_device("kind:arg")`` looks it up.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable

from app.devices.base import DeviceError, DeviceInfo, GloveDevice


def discover() -> list[DeviceInfo]:
    """What is plugged in now: P5 gloves (HID), serial ports that may be LucidGloves, MIDI
    inputs, and the simulated glove last (always there). Never raises: a missing backend just
    contributes nothing."""
    from app.devices import camera, lucidgloves, midi, p5, simulated

    found: list[DeviceInfo] = []
    for finder in (p5.discover, lucidgloves.discover, midi.discover, camera.discover):
        with contextlib.suppress(Exception):
            found.extend(finder())
    found.append(simulated.SimulatedGlove().info)
    return found


def default_device() -> GloveDevice:
    """The first real glove plugged in, else the simulated glove (so the studio performs out of
    the box). Serial ports are not guessed as gloves: they must be chosen explicitly."""
    for info in discover():
        if info.kind in ("p5",):
            return open_device(info.spec)
    return open_device("simulated")


def _simulated(arg: str) -> GloveDevice:
    from app.devices.simulated import SimulatedGlove

    script, _, query = arg.partition("?")  # simulated:idle?noise=0.03
    noise = 0.0
    for option in filter(None, query.split("&")):
        key, _, text = option.partition("=")
        if key != "noise":
            raise DeviceError(f"simulated glove: unknown option {key!r} (noise=SD)")
        try:
            noise = float(text)
        except ValueError:
            raise DeviceError(f"simulated glove: noise must be a number, not {text!r}") \
                from None
    return SimulatedGlove(script=script or "talk", noise=noise)


def _p5(arg: str) -> GloveDevice:
    from app.devices.p5 import P5Glove

    return P5Glove(serial=arg or None)


def _lucidgloves(arg: str) -> GloveDevice:
    from app.devices.lucidgloves import LucidGlove

    if not arg:
        raise DeviceError("lucidgloves needs a serial port, e.g. lucidgloves:/dev/ttyUSB0")
    return LucidGlove(arg)


def _osc(arg: str) -> GloveDevice:
    from app.devices.vmc_osc import OscGlove

    # osc[:PORT] listens on loopback; osc:HOST:PORT binds HOST (0.0.0.0: every interface)
    host, _, port_text = arg.rpartition(":")
    try:
        port = int(port_text) if port_text else None
    except ValueError:
        raise DeviceError(f"osc: port must be a number, not {port_text!r}") from None
    if port is not None and not 0 <= port <= 65535:
        raise DeviceError(f"osc: port {port} is not between 0 and 65535")
    kw: dict = {} if port is None else {"port": port}
    return OscGlove(host=host, **kw) if host else OscGlove(**kw)


def _midi(arg: str) -> GloveDevice:
    from app.devices.midi import MidiGlove, mapping_from_query

    name, _, query = arg.partition("?")
    return MidiGlove(port_name=name or None, mapping=mapping_from_query(query))


def _take(arg: str) -> GloveDevice:
    from app.devices.takes import ReplayGlove

    if not arg:
        raise DeviceError("take needs a file, e.g. take:performance.take")
    return ReplayGlove(arg)


def _camera(arg: str) -> GloveDevice:
    from app.devices.camera import open_camera

    return open_camera(arg)


OPENERS: dict[str, Callable[[str], GloveDevice]] = {
    "simulated": _simulated,
    "p5": _p5,
    "lucidgloves": _lucidgloves, "serial": _lucidgloves, "opengloves": _lucidgloves,
    "osc": _osc, "vmc": _osc,
    "midi": _midi,
    "take": _take,
    "camera": _camera,
}


def open_device(spec: str) -> GloveDevice:

    """Build (not open) a device from a spec string:
    ``simulated[:SCRIPT][?noise=SD]``, ``p5[:SERIAL]``, ``lucidgloves:PORT``,
    ``osc[:[BIND_ADDRESS:]PORT]``, ``midi[:PORT NAME][?cc=T,I,M,R,P]``, ``take:PATH``,
    ``camera[:INDEX|:VIDEO|:IMAGE_DIR][?OPTIONS]``.
    Raises DeviceError on an unknown spec."""
    kind, _, arg = spec.partition(":")
    opener = OPENERS.get(kind.strip().lower())
    if opener is None:
        raise DeviceError(
            f"unknown device {spec!r}; use simulated, p5, lucidgloves:PORT, osc[:PORT], midi, "
            "take:PATH or camera[:INDEX|:FILE|:FOLDER]"
        )
    return opener(arg)
