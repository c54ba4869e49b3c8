"""Every field of the thesis's Skin Simulation window (THESIS §7, fig. 8.10) with its
defaults, plus the XPBD solver we add and make the default."""

from __future__ import annotations

import enum
from dataclasses import dataclass, fields


class SkinSolver(enum.Enum):
    XPBD = "xpbd"
    EULER = "euler"
    VERLET = "verlet"


class ConstraintMethod(enum.Enum):
    SPRINGS = "springs"  # "use springs": extra stiff springs push lengths back into range
    CIRCUMSTANCE = "circumstance"  # "use circumstance": positions are projected into range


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
        return out


SKIN_FIELD_NAMES = tuple(f.name for f in fields(SkinParameters))
