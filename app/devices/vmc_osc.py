"""OSC over UDP: the VMC protocol (Virtual Motion Capture; a receiver listens on 39539) and our
own ``/glove/...`` namespace (DEVICES.md, "OSC and the VMC protocol").

VMC sends one bundle per frame with ``/VMC/Ext/Bone/Pos (s)name p.xyz q.xyzw`` for VRM humanoid
bones; a finger's curl is the sum of its bones' rotation angles. Our namespace:
``/glove/bend f f f f f`` (thumb..pinky, 0..1), ``/glove/finger i f``, ``/glove/position f f f``
(metres), ``/glove/orientation f f f f`` (w x y z), ``/glove/buttons i``. Unknown addresses are
ignored; malformed packets or arguments are dropped and counted, never fatal.
"""

from __future__ import annotations

import contextlib
import math
import socket
import time

from pythonosc.osc_packet import OscPacket

from app.devices.base import DeviceInfo, DeviceLost, GloveDevice
from app.devices.frame import FINGERS, GloveFrame, Valid, normalise_raw

VMC_PORT = 39539
LOOPBACK = "127.0.0.1"  # the default: only programs on this computer can send
ANY_INTERFACE = "0.0.0.0"  # on request: a phone or a second computer on the network too
MAX_DATAGRAM = 65535
# What a sender may mean by a bend 0..1 (a little over- or undershoot is clamped); beyond is
# no bend at all, and ±1e308 must never reach the puppet. Positions in metres, components of
# an orientation quaternion: beyond these limits a message is damage, not a pose.
BEND_SLACK = 0.5
POSITION_LIMIT_M = 100.0
QUATERNION_LIMIT = 1e6
# Each finger has three VRM bones; a full curl is about 90° at each joint.
CURL_FULL_DEGREES = 270.0
_BONE_PARTS = {
    "thumb": ("ThumbMetacarpal", "ThumbProximal", "ThumbIntermediate", "ThumbDistal"),
    "index": ("IndexProximal", "IndexIntermediate", "IndexDistal"),
    "middle": ("MiddleProximal", "MiddleIntermediate", "MiddleDistal"),
    "ring": ("RingProximal", "RingIntermediate", "RingDistal"),
    "pinky": ("LittleProximal", "LittleIntermediate", "LittleDistal"),
}


def _numbers(params: list, count: int, limit: float = QUATERNION_LIMIT) -> list[float] | None:
    """``count`` finite numbers within ±``limit``, or None (bools and strings are not numbers
    here)."""
    if len(params) != count:
        return None
    out = []
    for p in params:
        if isinstance(p, bool) or not isinstance(p, int | float) or not math.isfinite(p) \
                or abs(p) > limit:
            return None
        out.append(float(p))
    return out


def _bends(params: list, count: int) -> list[float] | None:
    """``count`` bends 0..1: slight overshoot is clamped, anything else refused."""
    values = _numbers(params, count, 1.0 + BEND_SLACK)
    if values is None or min(values) < -BEND_SLACK:
        return None
    return [min(1.0, max(0.0, v)) for v in values]


def rotation_angle_degrees(qx: float, qy: float, qz: float, qw: float) -> float:
    """Magnitude of the rotation a (possibly unnormalised) quaternion describes."""
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if n <= 0:
        return 0.0
    return math.degrees(2.0 * math.acos(min(1.0, abs(qw) / n)))


class OscDecoder:
    """Datagrams → frames; keeps the latest value of every channel between packets."""

    def __init__(self, hand: str = "Right", source: str = "osc") -> None:
        self.source = source
        self.bones: dict[str, tuple[int, str]] = {}
        for f, finger in enumerate(FINGERS):
            for part in _BONE_PARTS[finger]:
                self.bones[f"{hand}{part}"] = (f, part)
        self._angles: dict[str, float] = {}
        self._bend = [0.0] * 5
        self._range = (0.0, 1.0)
        self._valid = Valid.NONE
        self._position: tuple[float, float, float] | None = None
        self._orientation: tuple[float, float, float, float] | None = None
        self._buttons = 0
        self.dropped = 0
        self.packets = 0

    def feed(self, dgram: bytes, t: float, seq: int = 0) -> GloveFrame | None:
        """One datagram (a VMC frame bundle or a single message). A frame comes out when the
        packet changed anything we track."""
        try:
            messages = [m.message for m in OscPacket(dgram).messages]
        except Exception:  # python-osc raises several types on garbage; all mean "drop it"
            self.dropped += 1
            return None
        self.packets += 1
        changed = False
        for message in messages:
            try:
                changed |= self._apply(message.address, list(message.params))
            except Exception:
                self.dropped += 1
        if not changed:
            return None
        return self.frame(t, seq)

    def _apply(self, address: str, params: list) -> bool:
        if address == "/VMC/Ext/Bone/Pos":
            if len(params) != 8 or not isinstance(params[0], str):
                raise ValueError("bad bone message")
            values = _numbers(params[1:], 7)
            if values is None:
                raise ValueError("bad bone values")
            bone = self.bones.get(params[0])
            if bone is None:
                return False  # other humanoid bones: not ours
            self._angles[params[0]] = rotation_angle_degrees(*values[3:])
            self._vmc_bends()
            self._valid |= Valid.finger(bone[0])
            return True
        if address == "/VMC/Ext/Root/Pos":
            if len(params) < 8 or not isinstance(params[0], str):
                raise ValueError("bad root message")
            values = _numbers(params[1:8], 7)
            if values is None or max(map(abs, values[:3])) > POSITION_LIMIT_M:
                raise ValueError("bad root values")
            self._position = (values[0], values[1], values[2])
            qx, qy, qz, qw = values[3:]
            self._orientation = _unit((qw, qx, qy, qz))
            self._valid |= Valid.POSITION | (Valid.ORIENTATION if self._orientation else 0)
            return True
        if address.startswith("/glove/"):
            return self._apply_glove(address[len("/glove/"):], params)
        return False  # unknown addresses are ignored (VMC spec)

    def _vmc_bends(self) -> None:
        totals = [0.0] * 5
        for name, angle in self._angles.items():
            totals[self.bones[name][0]] += angle
        self._bend = totals
        self._range = (0.0, CURL_FULL_DEGREES)

    def _apply_glove(self, what: str, params: list) -> bool:
        if what == "bend":
            values = _bends(params, 5)
            if values is None:
                raise ValueError("/glove/bend needs five bends 0..1")
            self._bend, self._range = values, (0.0, 1.0)
            self._angles.clear()
            self._valid |= Valid.BENDS
        elif what == "finger":
            if len(params) != 2 or not isinstance(params[0], int) or not 0 <= params[0] < 5:
                raise ValueError("/glove/finger needs a finger 0..4 and a value")
            value = _bends(params[1:], 1)
            if value is None:
                raise ValueError("/glove/finger value is not a bend 0..1")
            self._bend[params[0]] = value[0]
            self._range = (0.0, 1.0)
            self._valid |= Valid.finger(params[0])
        elif what == "position":
            values = _numbers(params, 3, POSITION_LIMIT_M)
            if values is None:
                raise ValueError(f"/glove/position needs three numbers within "
                                 f"±{POSITION_LIMIT_M:g} m")
            self._position = (values[0], values[1], values[2])
            self._valid |= Valid.POSITION
        elif what == "orientation":
            values = _numbers(params, 4)
            if values is None or _unit(tuple(values)) is None:
                raise ValueError("/glove/orientation needs a quaternion w x y z")
            self._orientation = _unit(tuple(values))
            self._valid |= Valid.ORIENTATION
        elif what == "buttons":
            if len(params) != 1 or isinstance(params[0], bool) or not isinstance(params[0], int):
                raise ValueError("/glove/buttons needs one integer")
            self._buttons = params[0] & 0xFFFFFFFF
            self._valid |= Valid.BUTTONS
        else:
            return False
        return True

    def frame(self, t: float, seq: int = 0) -> GloveFrame:
        bend = tuple(self._bend)
        return GloveFrame(t=t, bend=bend, bend_norm=normalise_raw(bend, *self._range),
                          bend_range=self._range, position=self._position,
                          orientation=self._orientation, buttons=self._buttons,
                          valid=self._valid, seq=seq, source=self.source)


def _unit(q: tuple) -> tuple[float, float, float, float] | None:
    n = math.sqrt(sum(c * c for c in q))
    if n < 1e-9:
        return None
    w, x, y, z = (c / n for c in q)
    return (w, x, y, z)


class OscGlove(GloveDevice):
    """Listens on UDP ``host:port`` (port 0 picks a free one; see ``bound_port``)."""

    kind = "osc"

    def __init__(self, host: str = LOOPBACK, port: int = VMC_PORT, hand: str = "Right") -> None:
        super().__init__()
        self.host = host
        self.port = port
        self.decoder = OscDecoder(hand, source=f"osc:{port}")
        self._socket: socket.socket | None = None
        self.bound_port = 0

    @property
    def info(self) -> DeviceInfo:
        where = "all interfaces" if self.host == ANY_INTERFACE else self.host
        spec = f"osc:{self.port}" if self.host == LOOPBACK else f"osc:{self.host}:{self.port}"
        return DeviceInfo("osc", f"osc:{self.port}",
                          f"OSC / VMC on UDP port {self.port} ({where})", spec)

    def _open(self) -> None:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.bind((self.host, self.port))
        except OSError as error:
            sock.close()
            raise DeviceLost(f"OSC: cannot listen on UDP {self.host}:{self.port} ({error})"
                             ) from error
        self._socket = sock
        self.bound_port = sock.getsockname()[1]

    def _close(self) -> None:
        sock, self._socket = self._socket, None
        if sock is not None:
            with contextlib.suppress(OSError):
                sock.close()

    def _read(self, timeout: float) -> GloveFrame | None:
        sock = self._socket
        if sock is None:
            raise DeviceLost("OSC: not listening")
        deadline = time.monotonic() + max(0.0, timeout)
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return None
            sock.settimeout(remaining)
            try:
                dgram, _ = sock.recvfrom(MAX_DATAGRAM)
            except TimeoutError:
                return None
            frame = self.decoder.feed(dgram, time.monotonic(), self._seq + 1)
            if frame is not None:
                self._next_seq()
                return frame
