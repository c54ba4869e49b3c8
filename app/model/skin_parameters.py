"""Every field of the thesis's Skin Simulation window (THESIS §7, fig. 8.10) with its
defaults, plus the XPBD solver we add and make the default."""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass, fields

from app.model.ranges import Range, range_problems, ranged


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
    # The ranges are what the Skin Simulation dock offers and what the solvers can take: at
    # every value in them (ends included) each solver stays finite and keeps the hull within 5 %
    # of the puppet's size of the rig's target (tests/test_skin_ranges.py). The explicit
    # solvers (16 timesteps a frame) follow the rig within a frame when sqrt(spring constant)
    # * 16 * timestep is about 1 or more, hence the lower ends; the upper ends bound a
    # frame's cost (the explicit steps are capped besides, see app.solver.skin.explicit_plan).
    timestep: float = ranged(0.2, 0.2, 2.0)
    spring_velocity_damping: float = ranged(0.3, 0.2, 0.9)
    spring_constant: float = ranged(0.7, 0.5, 20.0)
    bone_spring_length: float = ranged(0.3, 0.0, 1.0)
    use_constraints: bool = True
    constraint_method: ConstraintMethod = ConstraintMethod.SPRINGS
    # relative to rest length: a spring may shrink to the minimum and stretch to the maximum
    minimum_spring_length: float = ranged(0.2, 0.0, 1.0, low_open=True)
    maximum_spring_length: float = ranged(1.5, 1.0, 10.0)
    constraint_loops: int = ranged(2, 0, 10)
    apply_gravity: bool = False
    # units per second squared for every solver (about 1 g at most: more pulls a soft skin
    # off the rig by more than 5 % of the puppet)
    gravity: float = ranged(9.81, 0.0, 10.0)
    # XPBD (beyond the thesis): compliance = inverse stiffness of the attachment, fixed-rate
    # sub-steps; the rate is the performance's frame rate give or take (a physics rate far
    # from it runs the skin in slow or fast motion)
    compliance: float = ranged(1e-6, 0.0, 1e-4)
    substeps: int = ranged(16, 4, 64)
    simulation_rate_hz: float = ranged(120.0, 30.0, 120.0, label="simulation rate (Hz)")
    # how far the element weights blend across part borders, as a fraction of the hull's
    # bounding diagonal (the inner layer's smooth blend, app.solver.binding)
    blend_width: float = ranged(0.15, 0.05, 0.5)
    # separate small pieces of the hull (eyes, buttons, teeth modelled as their own shells,
    # app.solver.skin.rigid_pieces) move rigidly with their element instead of as skin
    rigid_pieces: bool = True
    # free-form deformation lattices at the joints between bones (THESIS §9, fig. 9.3)
    use_ffd: bool = False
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


@dataclass(frozen=True)
class SkinPreset:
    """A named material for artists: the XPBD values it sets (the rest stays as it is).
    ``compliance`` is the attachment's softness, ``damping`` the velocity lost per 0.1 s."""

    name: str
    compliance: float
    damping: float
    substeps: int

    def applied(self, params: SkinParameters) -> SkinParameters:
        return dataclasses.replace(params, solver=SkinSolver.XPBD, compliance=self.compliance,
                                   spring_velocity_damping=self.damping,
                                   substeps=self.substeps)

    def matches(self, params: SkinParameters) -> bool:
        return (params.solver is SkinSolver.XPBD and params.compliance == self.compliance
                and params.spring_velocity_damping == self.damping
                and params.substeps == self.substeps)


# softest to stiffest along the compliance range; each is inside the declared ranges
SKIN_PRESETS = (
    SkinPreset("Stiff foam", compliance=1e-7, damping=0.5, substeps=16),
    SkinPreset("Soft foam", compliance=1e-6, damping=0.3, substeps=16),  # the defaults
    SkinPreset("Latex", compliance=1e-5, damping=0.2, substeps=16),
    SkinPreset("Jelly", compliance=1e-4, damping=0.2, substeps=24),
)


def matching_preset(params: SkinParameters) -> SkinPreset | None:
    return next((p for p in SKIN_PRESETS if p.matches(params)), None)


# The ranges the studio offered before they were narrowed to what the solvers can take
# (a040831, blend width 52234fa): a file saved then may hold any value in them, and still
# opens, the value clamped into today's range with a warning (app.model.io.puppet_xml). A
# value beyond these was never written by the studio and stays refused.
LEGACY_SKIN_RANGES: dict[str, Range] = {
    "timestep": Range(0.0, 5.0, low_open=True),
    "spring_velocity_damping": Range(0.0, 1.0),
    "spring_constant": Range(0.0, 100.0),
    "bone_spring_length": Range(0.0, 10.0),
    "constraint_loops": Range(0, 50),
    "gravity": Range(0.0, 100.0),
    "compliance": Range(0.0, 1.0),
    "substeps": Range(1, 256),
    "simulation_rate_hz": Range(10.0, 1000.0),
    "blend_width": Range(0.02, 0.5),
}


SKIN_FIELD_NAMES = tuple(f.name for f in fields(SkinParameters) if f.name != "extra_layers")
"""The scalar fields (one SKINSIMULATION attribute, one dock editor each)."""
