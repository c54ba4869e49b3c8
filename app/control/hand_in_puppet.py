"""Hand in the puppet (THESIS §6.2.2, mode B): the virtual hand's rotation point (the wrist)
and fingertips F_i, the vectors RF_i, bend → rotation of the finger's connection about the
wrist, the hand's yaw as an optional second DOF, the bend's rate of change setting how fast the
part moves, eq. 6.1 smoothing across the connection, magnets that push back near their
stoppers and latex resistance (damping grows with deflection).

Units: a finger's *openness* u is −1..1 — 0 at the calibrated rest pose, 1 when the finger is
fully straightened from it (the hand opens), −1 fully bent (the hand closes harder). Angles
are radians about the hand's lateral axis, relative to rest, with the magnets' sign
convention (frog: upper lip opens negative = upward, lower lip positive = downward).

Which way a connection opens is read from its magnet: the stopper farther from rest is the
open end (frog upper lip −40°..+3° → opens negative), so one finger motion opens every jaw.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from app.control.connection_matrix import ConnectionMatrix, DriveMode, MatrixEntry, TargetKind
from app.model.puppet import Puppet
from app.model.rig import Magnet, Rig

LATERAL_AXIS = (1.0, 0.0, 0.0)  # the hand's knuckle line: jaws hinge about it (frog: world +X)
YAW_AXIS = (0.0, 1.0, 0.0)  # the forearm: the hand's yaw turns about it
DEFAULT_SIGMA_FRACTION = 0.35  # eq. 6.1 falloff as a fraction of the mean |RF_i|


@dataclass(frozen=True)
class HandParams:
    """``base_speed`` (rad/s): how fast a part glides to where the hand is while the fingers
    hold still; ``rate_gain``: the bend's rate of change adds rate_gain · |du/dt| · range rad/s
    to that (fast fingers → fast mouth, THESIS §6.2.2); ``latex`` (s): damping time constant
    at full deflection, growing with the square of the deflection, only while opening further
    (latex resists opening, springs back freely); ``yaw_gain``: the hand's yaw (rad) → yaw of
    the driven parts about the wrist (0 = off, the second DOF is optional); ``sigma``: eq. 6.1
    falloff length (None: a fraction of the hand's size)."""

    gain: float = 1.0
    base_speed: float = math.radians(120.0)
    rate_gain: float = 2.5
    latex: float = 0.02
    yaw_gain: float = 0.0
    yaw_limit: float = math.radians(35.0)
    sigma: float | None = None
    magnets: bool = True
    lateral_axis: tuple[float, float, float] = LATERAL_AXIS
    yaw_axis: tuple[float, float, float] = YAW_AXIS


def hand_params_for(puppet: Puppet, base: HandParams | None = None) -> HandParams:
    """``base`` (default HandParams()) with the puppet's own hand settings (the document's
    yaw gain, eq. 6.1 σ — 0 meaning automatic —, latex resistance and bend rate)."""
    c = puppet.hand_control
    return dataclasses.replace(base or HandParams(), yaw_gain=float(c.yaw_gain),
                               sigma=float(c.sigma) if c.sigma > 0 else None,
                               latex=float(c.latex), rate_gain=float(c.bend_rate))


@dataclass(frozen=True)
class FingerDrive:
    """One finger driving one connection: where its tip is, its stoppers, its matrix entry."""

    finger: int
    connection: int
    fingertip: np.ndarray
    lower: float
    upper: float
    strength: float
    reach: float
    entry: MatrixEntry

    @property
    def open_limit(self) -> float:
        """The stopper the part moves toward when the hand opens (the one farther from rest)."""
        return self.lower if abs(self.lower) > abs(self.upper) else self.upper

    @property
    def close_limit(self) -> float:
        return self.upper if abs(self.lower) > abs(self.upper) else self.lower


@dataclass(frozen=True)
class HandPose:
    """One control step's result: per finger (by finger index) the commanded angle θ, the
    angle after the magnets' push-back, the part's actual angle φ; per connection the mean
    angle of its fingers; the yaw ψ of the driven parts."""

    target: dict[int, float]
    magnet: dict[int, float]
    angle: dict[int, float]
    connection_angle: dict[int, float]
    yaw: float

    def push(self, finger: int) -> float:
        """How far the magnets pushed this finger's part back from where the hand asked."""
        return self.target[finger] - self.magnet[finger]


def _unit(v: Sequence[float]) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    return a / np.linalg.norm(a)


def rotation_about(pivot: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """4x4 rigid rotation by ``angle`` about the line (pivot, axis) (Rodrigues:
    R = I + sin(a) K + (1 - cos(a)) K², with K² = k kᵀ - I for the unit axis k). Written out
    in floats: it runs several times a control tick, where numpy's small-array calls cost
    more than the arithmetic."""
    x, y, z = (float(c) for c in axis)
    length = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / length, y / length, z / length
    s, c = math.sin(angle), 1.0 - math.cos(angle)
    r = ((1.0 + c * (x * x - 1.0), c * x * y - s * z, c * x * z + s * y),
         (c * x * y + s * z, 1.0 + c * (y * y - 1.0), c * y * z - s * x),
         (c * x * z - s * y, c * y * z + s * x, 1.0 + c * (z * z - 1.0)))
    px, py, pz = (float(c) for c in pivot)
    return np.array([(*row, p - (row[0] * px + row[1] * py + row[2] * pz))
                     for row, p in zip(r, (px, py, pz), strict=True)] + [(0.0, 0.0, 0.0, 1.0)])


def stopper(theta: float, lower: float, upper: float, strength: float, reach: float) -> float:
    """Magnets (THESIS §6.2.2, fig. 6.12): where the part settles when the hand asks for θ.

    Within ``reach`` of a stopper a repulsive push p·strength·p/reach (p = depth into the zone)
    balances the hand's drive θ − φ, like equal magnetic poles: φ = θ away from the stoppers
    (slope 1, smooth where the zone starts), slope 1 / (1 + 2·strength) at the stopper, never
    past it. The zones lie between rest (0) and each stopper, so rest stays rest."""
    theta = float(theta)
    for limit in (lower, upper):
        if limit == 0.0 or theta * limit <= 0.0:
            continue  # moving toward the other stopper
        sgn = 1.0 if limit > 0 else -1.0
        zone = min(reach, abs(limit))
        start = limit - sgn * zone
        x = (theta - start) * sgn  # how far the drive reaches into the zone
        if x <= 0.0:
            return theta
        if strength <= 0.0 or zone <= 0.0:
            return min(theta, limit) if sgn > 0 else max(theta, limit)
        k = strength / zone
        depth = (math.sqrt(1.0 + 4.0 * k * x) - 1.0) / (2.0 * k)  # p + k·p² = x
        return start + sgn * min(depth, zone)
    return theta


def openness(entry: MatrixEntry, bend: float, rest: float) -> float:
    """Calibrated bend → openness −1..1 per the connection matrix entry (gain, invert, mode).

    RELATIVE (the thesis: motion relative to the rest pose drives the puppet): straightening
    from rest to 0 is +1, bending from rest to 1 is −1. ABSOLUTE: a straight finger is fully
    open, a fist is rest. RATE entries are integrated by :class:`HandInPuppet`."""
    b = 1.0 - bend if entry.invert else bend
    r = 1.0 - rest if entry.invert else rest
    if entry.mode == DriveMode.ABSOLUTE:
        u = 1.0 - b
    else:
        d = r - b
        span = r if d > 0 else 1.0 - r
        u = 0.0 if span <= 1e-9 else d / span
    return max(-1.0, min(1.0, entry.gain * u))


def _magnet_of(rig: Rig, connection: int, fingertip: np.ndarray) -> Magnet:
    """The magnet of the connection's element nearest the fingertip (the one it pushes on)."""
    best: tuple[float, Magnet] | None = None
    for eid in rig.connection_elements(connection):
        element = rig.element(eid)
        if element.magnet is None:
            continue
        centre = element.midpoint if hasattr(element, "midpoint") else element.center
        d = float(np.linalg.norm(np.asarray(centre) - fingertip))
        if best is None or d < best[0]:
            best = (d, element.magnet)
    return best[1] if best is not None else Magnet()


def finger_drives(puppet: Puppet, matrix: ConnectionMatrix | None = None) -> list[FingerDrive]:
    """The hand-driven fingers: ELEMENT entries of the matrix (default: the puppet's finger
    objects, FINGER01..05) whose connection exists."""
    matrix = matrix.rebound(puppet) if matrix is not None else ConnectionMatrix.of(puppet)
    out = []
    for entry in matrix.targets(TargetKind.ELEMENT):
        if entry.connection not in puppet.rig.connections:
            continue
        tip = np.asarray(puppet.hand.fingertips[entry.finger], dtype=np.float64)
        m = _magnet_of(puppet.rig, entry.connection, tip)
        out.append(FingerDrive(entry.finger, entry.connection, tip, m.lower, m.upper,
                               m.strength, m.reach, entry))
    return out


@dataclass
class _FingerState:
    angle: float = 0.0
    last_u: float | None = None
    rate_u: float = 0.0  # integrator of RATE-mode entries


class HandInPuppet:
    """Per frame: five openness values (and the hand's yaw) → angles of the hand-driven parts,
    their rig transforms about the wrist, and the eq. 6.1 rotations for the skin."""

    def __init__(self, puppet: Puppet, params: HandParams | None = None,
                 matrix: ConnectionMatrix | None = None) -> None:
        self.params = params or hand_params_for(puppet)  # default: the puppet's settings
        self.pivot = np.asarray(puppet.hand.rotation_point, dtype=np.float64).copy()
        self.drives = finger_drives(puppet, matrix)
        self.connections: dict[int, list[FingerDrive]] = {}
        for d in self.drives:
            self.connections.setdefault(d.connection, []).append(d)
        self.lateral = _unit(self.params.lateral_axis)
        self.yaw_axis = _unit(self.params.yaw_axis)
        lever = [np.linalg.norm(d.fingertip - self.pivot) for d in self.drives]  # |RF_i|
        self.sigma = (self.params.sigma if self.params.sigma is not None
                      else DEFAULT_SIGMA_FRACTION * (float(np.mean(lever)) if lever else 1.0))
        self._state: dict[int, _FingerState] = {}
        self.reset()

    def reset(self) -> None:
        self._state = {d.finger: _FingerState() for d in self.drives}

    def finger_vector(self, finger: int) -> np.ndarray:
        """RF_i: rotation point → fingertip i (rest pose)."""
        for d in self.drives:
            if d.finger == finger:
                return d.fingertip - self.pivot
        raise KeyError(f"finger {finger} drives no part")

    # -- one step --------------------------------------------------------------------------
    def target_angle(self, drive: FingerDrive, u: float) -> float:
        """Openness → commanded angle: opening toward the open stopper, closing toward the
        other one, both scaled to reach their stopper at |u| = 1 (× gain)."""
        limit = drive.open_limit if u >= 0 else drive.close_limit
        return self.params.gain * abs(u) * limit

    def settle_angle(self, drive: FingerDrive, theta: float) -> float:
        if not self.params.magnets:
            return min(max(theta, drive.lower), drive.upper)
        return stopper(theta, drive.lower, drive.upper, drive.strength, drive.reach)

    def step(self, u: Sequence[float], dt: float, yaw: float = 0.0) -> HandPose:
        """Advance by ``dt`` seconds with openness ``u`` (five fingers, thumb..pinky)."""
        p = self.params
        targets, magnets, angles = {}, {}, {}
        for d in self.drives:
            s = self._state[d.finger]
            ui = float(u[d.finger])
            if d.entry.mode == DriveMode.RATE:
                # the bend's rate of change is the drive: integrate it (clamped to the range)
                if s.last_u is not None:
                    s.rate_u = max(-1.0, min(1.0, s.rate_u + (ui - s.last_u)))
                du, s.last_u = 0.0 if s.last_u is None else ui - s.last_u, ui
                ui = s.rate_u
            else:
                du = 0.0 if s.last_u is None else ui - s.last_u
                s.last_u = ui
            theta = self.target_angle(d, ui)
            goal = self.settle_angle(d, theta)
            s.angle = self._move(d, s.angle, goal, abs(du) / dt if dt > 0 else 0.0, dt)
            targets[d.finger], magnets[d.finger], angles[d.finger] = theta, goal, s.angle
        # the mean in floats (numpy's on a few values sums them in the same order)
        conn = {cid: sum(angles[d.finger] for d in ds) / len(ds)
                for cid, ds in self.connections.items()}
        psi = max(-p.yaw_limit, min(p.yaw_limit, p.yaw_gain * yaw))
        return HandPose(targets, magnets, angles, conn, psi)

    def _move(self, d: FingerDrive, angle: float, goal: float, rate: float, dt: float) -> float:
        """Rate modulation and latex resistance on the way from ``angle`` to ``goal``."""
        p = self.params
        step = goal - angle
        # rad/s: fast fingers, fast lips; |u| = 1 spans the open side, the wider one
        speed = p.base_speed + p.rate_gain * rate * max(abs(d.lower), abs(d.upper))
        step = max(-speed * dt, min(speed * dt, step))
        opening = angle * step > 0 or (angle == 0.0 and step != 0.0)
        if opening and p.latex > 0 and dt > 0:
            span = abs(d.upper if step > 0 else d.lower)
            deflection = min(1.0, abs(angle) / span) if span > 0 else 0.0
            tau = p.latex * deflection * deflection  # damping grows with deflection
            step *= dt / (dt + tau)
        return angle + step

    def hold(self, pose: HandPose) -> None:
        """Restore per-finger angles (e.g. after the GUI scrubbed a take)."""
        for finger, angle in pose.angle.items():
            self._state[finger].angle = angle

    # -- what the rig and the skin get ---------------------------------------------------------
    def axis(self, pose: HandPose) -> np.ndarray:
        """The hinge axis after the hand's yaw."""
        return rotation_about(np.zeros(3), self.yaw_axis, pose.yaw)[:3, :3] @ self.lateral

    def connection_transforms(self, pose: HandPose) -> dict[int, np.ndarray]:
        """Rest-relative 4x4 of each hand-driven connection: the mean finger angle about the
        lateral axis through the wrist, then the yaw about the forearm."""
        yaw = rotation_about(self.pivot, self.yaw_axis, pose.yaw)
        return {cid: yaw @ rotation_about(self.pivot, self.lateral, angle)
                for cid, angle in pose.connection_angle.items()}


@dataclass(eq=False)
class Eq61Shares:
    """Per hand-driven connection with several fingers: for each of its fingers the share of
    that finger's deviation from the connection's mean angle every hull vertex gets."""

    shares: dict[int, np.ndarray] = field(default_factory=dict)  # finger → (n,)


def eq61_shares(hand: HandInPuppet, rest_points: np.ndarray, connection_weight: dict[int,
                np.ndarray]) -> Eq61Shares:
    """eq. 6.1 (with the digest's σ fix): a finger's rotation reaches every point of its
    connection by exp(−d/σ), d = rest distance to the fingertip. With several fingers on one
    connection the weights are normalised across them (Shepard blend), so equal fingers turn
    the part rigidly by their common angle and no vertex ever passes the magnets' stoppers;
    then scaled by how much the vertex belongs to the connection (its skinning weight), so the
    blend fades out smoothly where the connection's skin ends (no staircase, fig. 6.7)."""
    pts = np.asarray(rest_points, dtype=np.float64)
    out = Eq61Shares()
    for cid, drives in hand.connections.items():
        if len(drives) < 2 or cid not in connection_weight:
            continue
        raw = np.stack([np.exp(-np.linalg.norm(pts - d.fingertip, axis=1) / hand.sigma)
                        for d in drives])
        raw /= np.maximum(raw.sum(axis=0, keepdims=True), 1e-300)
        for d, share in zip(drives, raw, strict=True):
            out.shares[d.finger] = share * connection_weight[cid]
    return out
