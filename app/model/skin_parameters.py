"""Every field of the thesis's Skin Simulation window (THESIS §7, fig. 8.10) with its
defaults, plus the XPBD solver we add and make the default."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, fields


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
    depth: float = -0.5
    softness: float = 0.5
    mass: float = 4.0
    damping: float = 0.1

    def problems(self) -> list[str]:
        """Human sentences for unusable values, each naming the layer."""
        who = f"layer '{self.name}'"
        numbers = {"depth": self.depth, "softness": self.softness, "mass": self.mass,
                   "damping": self.damping}
        out = [f"{who}: {what} must be a finite number, not {value}"
               for what, value in numbers.items() if not math.isfinite(value)]
        if out:
            return out  # the range checks below would only repeat the NaN
        if self.softness <= 0:
            out.append(f"{who}: softness must be positive, not {self.softness}")
        if self.mass <= 0:
            out.append(f"{who}: mass must be positive, not {self.mass}")
        if not 0 <= self.damping <= 1:
            out.append(f"{who}: damping must be 0..1, not {self.damping}")
        return out


@dataclass
class SkinParameters:
    solver: SkinSolver = SkinSolver.XPBD
    timestep: float = 0.2
    spring_velocity_damping: float = 0.3
    spring_constant: float = 0.7
    bone_spring_length: float = 0.3
    use_constraints: bool = True
    constraint_method: ConstraintMethod = ConstraintMethod.SPRINGS
    minimum_spring_length: float = 0.2  # relative to rest length
    maximum_spring_length: float = 1.5  # relative to rest length
    constraint_loops: int = 2
    apply_gravity: bool = False
    gravity: float = 9.81
    # XPBD (beyond the thesis): compliance = inverse stiffness, fixed-rate sub-steps.
    compliance: float = 1e-6
    substeps: int = 16
    simulation_rate_hz: float = 120.0
    # extra fat / muscle shells (beyond the thesis): the first hangs on the hull, each next
    # one on the one before; a tuple of frozen layers, so the whole list is one undo value
    extra_layers: tuple[SkinLayer, ...] = ()

    def problems(self) -> list[str]:
        """Human sentences for out-of-range values; empty when every value is usable."""
        out = []
        if self.timestep <= 0:
            out.append(f"timestep must be positive, not {self.timestep}")
        if not 0 <= self.spring_velocity_damping <= 1:
            out.append(f"spring velocity damping must be 0..1, not {self.spring_velocity_damping}")
        if self.spring_constant < 0:
            out.append(f"spring constant must not be negative, not {self.spring_constant}")
        if not 0 < self.minimum_spring_length <= 1 <= self.maximum_spring_length:
            out.append("spring lengths need 0 < minimum ≤ 1 ≤ maximum, not "
                       f"{self.minimum_spring_length}..{self.maximum_spring_length}")
        if self.constraint_loops < 0:
            out.append(f"constraint loops must not be negative, not {self.constraint_loops}")
        if self.compliance < 0:
            out.append(f"compliance must not be negative, not {self.compliance}")
        if self.substeps < 1:
            out.append(f"substeps must be at least 1, not {self.substeps}")
        if self.simulation_rate_hz <= 0:
            out.append(f"simulation rate must be positive, not {self.simulation_rate_hz}")
        if len(self.extra_layers) > MAX_EXTRA_LAYERS:
            out.append(f"at most {MAX_EXTRA_LAYERS} extra layers, not {len(self.extra_layers)}")
        for layer in self.extra_layers:
            out.extend(layer.problems())
        return out


SKIN_FIELD_NAMES = tuple(f.name for f in fields(SkinParameters) if f.name != "extra_layers")
"""The scalar fields (one SKINSIMULATION attribute, one dock editor each)."""
