"""Every field of the thesis's Skin Simulation window (THESIS §7, fig. 8.10) with its
defaults, plus the XPBD solver we add and make the default."""

from __future__ import annotations

import enum
from dataclasses import dataclass, fields

from app.model.ranges import range_problems, ranged


class SkinSolver(enum.Enum):
    XPBD = "xpbd"
    EULER = "euler"
    VERLET = "verlet"


class ConstraintMethod(enum.Enum):
    SPRINGS = "springs"  # "use springs": extra stiff springs push lengths back into range
    CIRCUMSTANCE = "circumstance"  # "use circumstance": positions are projected into range


MAX_EXTRA_LAYERS = 8  # each layer adds one particle per hull vertex; more is never needed


@dataclass(frozen=True)
class SkinLayer:
    """One extra shell of masses under (or over) the skin, a fat or muscle layer (beyond the
    thesis; the solver's :class:`app.solver.skin.SpringLayer`). One particle per hull vertex
    at ``depth`` times the vertex's counterweight offset (negative: under the skin), hung on
    the hull (first layer) or on the layer before, by a spring ``softness`` times more
    compliant than the bone springs; it weighs ``mass`` hull-vertex masses and loses
    ``damping`` of its velocity per 0.1 s. Frozen, so a layer list can be one undo value."""

    name: str = "fat"
    depth: float = ranged(-0.5, -5.0, 5.0)
    softness: float = ranged(0.5, 0.0, 100.0, low_open=True)
    mass: float = ranged(4.0, 0.0, 100.0, low_open=True)
    damping: float = ranged(0.1, 0.0, 1.0)

    def problems(self) -> list[str]:
        """Human sentences for unusable values, each naming the layer."""
        return [f"layer '{self.name}': {sentence}" for sentence in range_problems(self)]


@dataclass
class SkinParameters:
    solver: SkinSolver = SkinSolver.XPBD
    # The ranges are what the Skin Simulation dock offers; beyond them the explicit solvers
    # blow up at once and the sub-step / loop counts make a frame take minutes.
    timestep: float = ranged(0.2, 0.0, 5.0, low_open=True)
    spring_velocity_damping: float = ranged(0.3, 0.0, 1.0)
    spring_constant: float = ranged(0.7, 0.0, 100.0)
    bone_spring_length: float = ranged(0.3, 0.0, 10.0)
    use_constraints: bool = True
    constraint_method: ConstraintMethod = ConstraintMethod.SPRINGS
    # relative to rest length: a spring may shrink to the minimum and stretch to the maximum
    minimum_spring_length: float = ranged(0.2, 0.0, 1.0, low_open=True)
    maximum_spring_length: float = ranged(1.5, 1.0, 10.0)
    constraint_loops: int = ranged(2, 0, 50)
    apply_gravity: bool = False
    gravity: float = ranged(9.81, 0.0, 100.0)
    # XPBD (beyond the thesis): compliance = inverse stiffness, fixed-rate sub-steps.
    compliance: float = ranged(1e-6, 0.0, 1.0)
    substeps: int = ranged(16, 1, 256)
    simulation_rate_hz: float = ranged(120.0, 10.0, 1000.0, label="simulation rate (Hz)")
    # extra fat / muscle shells (beyond the thesis): the first hangs on the hull, each next
    # one on the one before; a tuple of frozen layers, so the whole list is one undo value
    extra_layers: tuple[SkinLayer, ...] = ()

    def problems(self) -> list[str]:
        """Human sentences for out-of-range values; empty when every value is usable."""
        out = range_problems(self)
        if len(self.extra_layers) > MAX_EXTRA_LAYERS:
            out.append(f"at most {MAX_EXTRA_LAYERS} extra layers, not {len(self.extra_layers)}")
        for layer in self.extra_layers:
            out.extend(layer.problems())
        return out


SKIN_FIELD_NAMES = tuple(f.name for f in fields(SkinParameters) if f.name != "extra_layers")
"""The scalar fields (one SKINSIMULATION attribute, one dock editor each)."""
