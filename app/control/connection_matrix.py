"""The connection matrix (THESIS §6, Input → Connection Matrix): which finger drives which
element, with a gain, an inversion and a mode, read from the puppet's finger objects (their
only home: :class:`ConnectionMatrix` is a view of them). It only says *what* a finger drives
and turns a calibrated bend into a drive value; the control layer beside the solver does the
motion.

Targets: an ELEMENT is a link of a connection (hand in the puppet, 6.2.2: the finger rotates it
about the wrist); an EFFECTOR is a bone tip solved by CCD (glove as multi-mouse, 6.2.1).
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from app.devices.frame import FINGERS, GloveFrame, Valid
from app.model.hand import FingerObject
from app.model.puppet import Puppet
from app.model.rig import Rig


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


def finger_entries(objects: Sequence[FingerObject],
                   kind: TargetKind = TargetKind.ELEMENT) -> list[MatrixEntry]:
    """The thesis file's FINGER01..05 as entries: finger i drives ``related_link`` of
    ``related_conn`` when active, with its gain, inversion and drive mode, aimed at ``kind``
    (a mode the model does not know raises ValueError)."""
    return [MatrixEntry(o.finger, kind, o.related_link, o.related_conn, gain=float(o.gain),
                        invert=bool(o.invert), mode=DriveMode(o.mode), active=o.active)
            for o in objects if o.related_link >= 0]


def effector_entries(rig: Rig, entries: Sequence[MatrixEntry]) -> list[MatrixEntry]:
    """The connection matrix's rows as the multi-mouse uses them. A row names a link of a
    connection (what the Connection Matrix offers); as an effector it drags the element that
    link leads to — its child, a bone of the chosen chain — not the element whose id happens
    to equal the link's. Rows whose link is not in their connection drive nothing."""
    out = []
    for e in entries:
        connection = rig.connections.get(e.connection)
        if e.target not in rig.links or connection is None or e.target not in connection.links:
            continue
        out.append(dataclasses.replace(e, kind=TargetKind.EFFECTOR,
                                       target=rig.links[e.target].child))
    return out


class ConnectionMatrix:
    """Which finger drives what, as the performance reads it — a *view*, not a copy, of the
    puppet's finger connections (``Puppet.fingers``, FINGER01..05: the one place they are
    kept, saved with the puppet and edited in the Connection Matrix dock as undo steps).
    ``kind`` aims every finger at an element (hand in the puppet, 6.2.2) or an effector
    (glove as multi-mouse, 6.2.1); ``extra`` holds entries the document has no slot for
    (effector goals by bone, a test's own entries). Every read goes to the puppet, so an
    edit of its fingers is what the next performance built from the view sees.

    ``ConnectionMatrix(entries)`` without a puppet is a matrix of those entries alone."""

    def __init__(self, extra: Iterable[MatrixEntry] = (), *, puppet: Puppet | None = None,
                 kind: TargetKind = TargetKind.ELEMENT) -> None:
        self.puppet = puppet
        self.kind = kind
        self.extra: list[MatrixEntry] = list(extra)

    @staticmethod
    def of(puppet: Puppet, kind: TargetKind = TargetKind.ELEMENT,
           extra: Iterable[MatrixEntry] = ()) -> ConnectionMatrix:
        """The view of ``puppet``'s finger connections, aimed at ``kind``."""
        return ConnectionMatrix(extra, puppet=puppet, kind=kind)

    def rebound(self, puppet: Puppet, extra: Iterable[MatrixEntry] = ()) -> ConnectionMatrix:
        """The same view over another puppet (a thread's own copy of the document), with
        ``extra`` entries added; a matrix of entries alone stays one (plus ``extra``)."""
        more = [*self.extra]
        for entry in extra:
            more = [e for e in more if not _same_slot(e, entry)] + [entry]
        return ConnectionMatrix(more, puppet=puppet if self.puppet is not None else None,
                                kind=self.kind)

    @property
    def entries(self) -> list[MatrixEntry]:
        own = finger_entries(self.puppet.fingers, self.kind) if self.puppet is not None else []
        if self.puppet is not None and self.kind is TargetKind.EFFECTOR:
            own = effector_entries(self.puppet.rig, own)
        return own + [e for e in self.extra if not any(_same_slot(e, o) for o in own)]

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ConnectionMatrix) and self.entries == other.entries

    def __repr__(self) -> str:
        return f"ConnectionMatrix({self.entries!r})"

    def for_finger(self, finger: int) -> list[MatrixEntry]:
        return [e for e in self.entries if e.finger == finger and e.active]

    def targets(self, kind: TargetKind) -> list[MatrixEntry]:
        return [e for e in self.entries if e.kind == kind and e.active and e.target >= 0]

    def set(self, entry: MatrixEntry) -> None:
        """Add an extra entry, replacing one for the same finger and target (the puppet's
        own fingers are edited in the document, not here)."""
        self.extra = [e for e in self.extra if not _same_slot(e, entry)] + [entry]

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

    # -- to and from a file ----------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"entries": [
            {"finger": FINGERS[e.finger], "kind": e.kind.value, "target": e.target,
             "connection": e.connection, "gain": e.gain, "invert": e.invert,
             "mode": e.mode.value, "active": e.active} for e in self.entries]}

    @staticmethod
    def from_dict(data: dict) -> ConnectionMatrix:
        """A matrix of the entries written (no puppet). Raises ValueError naming the bad
        entry."""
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


def _same_slot(a: MatrixEntry, b: MatrixEntry) -> bool:
    return (a.finger == b.finger and a.kind == b.kind and a.target == b.target
            and a.connection == b.connection)
