"""The glove as a multi-mouse (THESIS §6.2.1, mode A): each fingertip drives one effector —
the end of a chain, or several effectors of one chain — solved by CCD, up to five at once.

A 3D goal needs three DOF: the finger's bend turns RF_i (rotation point → the effector's rest
position) about the hand's lateral axis, the hand's yaw turns it about the forearm, and the
distance glove ↔ receiver stretches it (hand closer to the tower = shorter reach). An
effector whose link is flagged Keep end direction also gets an orientation goal: its rest
direction turned with the hand's yaw (eqs. 5.6, 5.18-5.20).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.control.connection_matrix import ConnectionMatrix, MatrixEntry, TargetKind
from app.control.hand_in_puppet import LATERAL_AXIS, YAW_AXIS, rotation_about
from app.model.puppet import Puppet
from app.solver.kinematics import Goal, JointState, Kinematics


@dataclass(frozen=True)
class MouseParams:
    """``sweep`` (rad): rotation of RF_i at openness ±1; ``yaw_gain``: hand yaw → goal yaw;
    ``distance_gain`` (1/m): relative stretch of RF_i per metre the hand moves away from its
    reference distance to the receiver; the stretch is clamped to ``stretch_limits``."""

    sweep: float = math.radians(50.0)
    yaw_gain: float = 1.0
    distance_gain: float = 2.0
    stretch_limits: tuple[float, float] = (0.5, 1.5)
    lateral_axis: tuple[float, float, float] = LATERAL_AXIS
    yaw_axis: tuple[float, float, float] = YAW_AXIS


@dataclass(frozen=True)
class MouseTarget:
    finger: int
    element: int
    rest: np.ndarray  # the effector's rest position (its end node)
    entry: MatrixEntry


class MultiMouse:
    """EFFECTOR entries of the connection matrix → goals → one CCD solve per frame."""

    def __init__(self, puppet: Puppet, matrix: ConnectionMatrix,
                 params: MouseParams | None = None) -> None:
        self.params = params or MouseParams()
        self.rig = puppet.rig
        self.pivot = np.asarray(puppet.hand.rotation_point, dtype=np.float64).copy()
        self.targets: list[MouseTarget] = []
        for e in matrix.targets(TargetKind.EFFECTOR):
            # an EFFECTOR's target is an element (a bone) id, never a link id: an entry that
            # names its connection must name one of that connection's elements
            if e.target in self.rig.bones and self._in_connection(e.target, e.connection):
                bone = self.rig.bones[e.target]
                self.targets.append(MouseTarget(e.finger, e.target, bone.end.copy(), e))
        self.lateral = np.asarray(self.params.lateral_axis, dtype=np.float64)
        self.yaw_axis = np.asarray(self.params.yaw_axis, dtype=np.float64)
        # the rig does not change during a performance: one Kinematics keeps its caches
        self.kinematics = Kinematics(self.rig)
        self.keeps_direction = {t.element for t in self.targets if any(
            link.keep_direction and link.child == t.element for link in self.rig.links.values())}

    def _in_connection(self, element: int, connection: int = -1) -> bool:
        if connection >= 0:
            return connection in self.rig.connections and \
                element in self.rig.connection_elements(connection)
        return any(element in self.rig.connection_elements(c) for c in self.rig.connections)

    @property
    def active(self) -> bool:
        return bool(self.targets)

    def stretch(self, distance: float | None, reference: float | None) -> float:
        if distance is None or reference is None:
            return 1.0
        lo, hi = self.params.stretch_limits
        return min(hi, max(lo, 1.0 + self.params.distance_gain * (distance - reference)))

    def goal(self, target: MouseTarget, u: float, yaw: float = 0.0, stretch: float = 1.0
             ) -> np.ndarray:
        """bend (openness u) + yaw + distance → the effector's 3D goal."""
        rf = (target.rest - self.pivot) * stretch  # RF_i, stretched by the hand's distance
        bend = rotation_about(np.zeros(3), self.lateral, -u * self.params.sweep)[:3, :3]
        turn = rotation_about(np.zeros(3), self.yaw_axis, self.params.yaw_gain * yaw)[:3, :3]
        return self.pivot + turn @ bend @ rf

    def goals(self, u: Sequence[float], yaw: float = 0.0, stretch: float = 1.0) -> list[Goal]:
        turn = rotation_about(np.zeros(3), self.yaw_axis, self.params.yaw_gain * yaw)[:3, :3]
        return [Goal(element_id=t.element, position=self.goal(t, float(u[t.finger]), yaw,
                                                              stretch),
                     orientation=turn if t.element in self.keeps_direction else None)
                for t in self.targets]

    def solve(self, state: JointState, goals: list[Goal]) -> tuple[JointState, dict[int, float]]:
        """CCD on every connection that has goals; the error per effector (distance left)."""
        if not goals:
            return state, {}
        new, positions = self.kinematics.solve(state, goals)
        errors = {g.element_id: float(np.linalg.norm(positions[g.element_id][1] - g.position))
                  for g in goals}
        return new, errors

    def effector_positions(self, state: JointState) -> dict[int, np.ndarray]:
        pos = self.kinematics.element_positions(state)
        return {t.element: pos[t.element][1] for t in self.targets if t.element in pos}
