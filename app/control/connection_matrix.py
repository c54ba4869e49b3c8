"""The connection matrix (THESIS §6, Input → Connection Matrix): which finger drives which
element, with a gain, an inversion and a mode. It only says *what* a finger drives and turns a
calibrated bend into a drive value; the control layer beside the solver does the motion.

Targets: an ELEMENT is a link of a connection (hand in the puppet, 6.2.2: the finger rotates it
about the wrist); an EFFECTOR is a bone tip solved by CCD (glove as multi-mouse, 6.2.1).
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass, field

from app.devices.frame import FINGERS, GloveFrame, Valid
from app.model.hand import FingerObject


class TargetKind(enum.Enum):
    ELEMENT = "element"
    EFFECTOR = "effector"


class DriveMode(enum.Enum):
    ABSOLUTE = "absolute"  # the bend sets the position in the element's range
    RELATIVE = "relative"  # motion relative to the rest pose drives it (THESIS §6 calibration)
    RATE = "rate"  # the bend's rate of change sets how fast it moves


@dataclass(frozen=True, slots=True)
class MatrixEntry:
    """``target`` is a link index (ELEMENT, with its ``connection``) or a bone index
    (EFFECTOR); -1 = nothing."""

    finger: int
    kind: TargetKind = TargetKind.ELEMENT
    target: int = -1
    connection: int = -1
    gain: float = 1.0
    invert: bool = False
    mode: DriveMode = DriveMode.RELATIVE
    active: bool = True

    def __post_init__(self) -> None:
        if not 0 <= self.finger < 5:
            raise ValueError("finger must be 0 (thumb) .. 4 (pinky)")

    def drive(self, bend: float, rest: float = 0.0) -> float:
        """Calibrated bend (0..1) → drive value: relative to rest in RELATIVE mode, inverted
        (1 − b) when set, times the gain."""
        b = 1.0 - bend if self.invert else bend
        r = 1.0 - rest if self.invert else rest
        value = b - r if self.mode == DriveMode.RELATIVE else b
        return self.gain * value


@dataclass
class ConnectionMatrix:
    entries: list[MatrixEntry] = field(default_factory=list)

    def for_finger(self, finger: int) -> list[MatrixEntry]:
        return [e for e in self.entries if e.finger == finger and e.active]

    def targets(self, kind: TargetKind) -> list[MatrixEntry]:
        return [e for e in self.entries if e.kind == kind and e.active and e.target >= 0]

    def set(self, entry: MatrixEntry) -> None:
        """Add an entry, replacing one for the same finger and target."""
        self.entries = [e for e in self.entries
                        if not (e.finger == entry.finger and e.kind == entry.kind
                                and e.target == entry.target and e.connection == entry.connection)]
        self.entries.append(entry)

    def remove_finger(self, finger: int) -> None:
        self.entries = [e for e in self.entries if e.finger != finger]

    def drives(self, frame: GloveFrame, rest: Sequence[float] = (0.0,) * 5
               ) -> list[tuple[MatrixEntry, float]]:
        """(entry, drive value) for every active, targeted entry whose finger is valid in this
        frame (RATE entries get the plain bend; the control layer differentiates it)."""
        out = []
        for e in self.entries:
            if not e.active or e.target < 0 or not frame.valid & Valid.finger(e.finger):
                continue
            out.append((e, e.drive(frame.bend_norm[e.finger], rest[e.finger])))
        return out

    # -- to and from the document ---------------------------------------------------------------
    @staticmethod
    def from_finger_objects(objects: Sequence[FingerObject]) -> ConnectionMatrix:
        """The thesis file's FINGER01..05: finger i drives ``related_link`` of
        ``related_conn`` when active, with its gain, inversion and drive mode (a mode the
        model does not know raises ValueError)."""
        return ConnectionMatrix([
            MatrixEntry(o.finger, TargetKind.ELEMENT, o.related_link, o.related_conn,
                        gain=float(o.gain), invert=bool(o.invert), mode=DriveMode(o.mode),
                        active=o.active)
            for o in objects if o.related_link >= 0
        ])

    def to_finger_objects(self) -> list[FingerObject]:
        """Back to FINGER01..05 (the first ELEMENT entry per finger; others have no slot)."""
        out = [FingerObject(finger=i) for i in range(5)]
        for e in self.entries:
            if e.kind == TargetKind.ELEMENT and out[e.finger].related_link < 0:
                out[e.finger] = FingerObject(e.finger, e.target, e.connection, e.active,
                                             gain=e.gain, invert=e.invert, mode=e.mode.value)
        return out

    def to_dict(self) -> dict:
        return {"entries": [
            {"finger": FINGERS[e.finger], "kind": e.kind.value, "target": e.target,
             "connection": e.connection, "gain": e.gain, "invert": e.invert,
             "mode": e.mode.value, "active": e.active} for e in self.entries]}

    @staticmethod
    def from_dict(data: dict) -> ConnectionMatrix:
        """Raises ValueError naming the bad entry."""
        out = []
        for n, d in enumerate(data.get("entries", []), start=1):
            try:
                out.append(MatrixEntry(
                    FINGERS.index(d["finger"]), TargetKind(d.get("kind", "element")),
                    int(d.get("target", -1)), int(d.get("connection", -1)),
                    float(d.get("gain", 1.0)), bool(d.get("invert", False)),
                    DriveMode(d.get("mode", "relative")), bool(d.get("active", True))))
            except (KeyError, ValueError, TypeError) as error:
                raise ValueError(f"connection matrix entry {n}: {error}") from None
        return ConnectionMatrix(out)
