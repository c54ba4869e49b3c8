"""The physical skin (THESIS §2, §7): a spring-mass system stepped at a fixed rate.

Per hull vertex v three particles (interleaved, so one vertex's data sits together in memory):

* ``3v``     the **inner mass point**: kinematic (inverse mass 0), carried by the inner layer.
  The inner-layer point v hangs on moves rigidly with its blend of element transforms; the
  inner mass point is that rigid frame evaluated at v's rest position, so the bone spring
  keeps its direction, not only its length. (A spring of fixed length to the bare inner point
  lets the hull slide round it and fold: a 30° curl of the frog's lower lip folded faces by
  150° that way.)
* ``3v + 1`` the **hull vertex** the audience sees;
* ``3v + 2`` the **outer counterweight**, outside the hull along the normal.

Springs: *bone springs* inner mass point → hull vertex (rest length 0), *counterweight
springs* hull → outer, and *structural springs* along the hull's edges. Every rest length is
taken from the rest pose, so the rest pose is an equilibrium.

With XPBD the artist's ``compliance`` is the softness of the **attachment** (bone and
counterweight springs); the structural springs are ``STRUCTURAL_SOFTNESS`` times softer but
never stiffer than ``STRUCTURAL_COMPLIANCE_FLOOR``, and the bone springs are swept last in
every Gauss-Seidel sweep (a colour of their own). So a lower compliance always pulls the hull
closer to the rig (0: exactly onto it after every sub-step). Before, the edges stiffened with
the attachment and, swept after it, pushed the hull off its target: the offset was not
monotonic in the compliance (issue 13).

Solvers (``SkinParameters.solver``, selectable at run time):

* **XPBD** (default, beyond the thesis): unconditionally stable at any stiffness and timestep.
  Real time: a frame lasts ``1 / simulation_rate_hz`` seconds, split into ``substeps``
  sub-steps with one Gauss-Seidel sweep each; ``compliance`` is inverse stiffness (m/N, unit
  particle masses); ``spring_velocity_damping`` is the fraction of velocity lost per
  ``DAMPING_REFERENCE_S`` of simulated time, so damping does not depend on the sub-step count.
* **Euler** (semi-implicit) and **Verlet**: the thesis's explicit solvers in its own units:
  ``EXPLICIT_STEPS_PER_FRAME`` steps of ``timestep`` per frame (the sub-step count is
  XPBD's: the dock shows it with XPBD's settings) with ``spring_constant`` and
  ``spring_velocity_damping`` (damping along each spring). Minimum / maximum spring length by
  extra stiff springs ("use springs") or by position projection repeated ``constraint_loops``
  times ("use circumstance").

**Rigid pieces** (``SkinParameters.rigid_pieces``, issue 13): a separate small shell of the
hull (an eye, a button, a tooth: :func:`rigid_pieces`) is no skin. Its hull vertices and
counterweights are kinematic (inverse mass 0, anchors after the inner mass points), moved
every frame by one rigid transform per piece, the best fit (Kabsch) of where the inner layer
carries its vertices (:meth:`PuppetSkin.anchor_targets`): no spring, gravity or lip collision
pushes them, so a piece never deforms or sinks. The body's vertices next to a piece still
hang on it by their edge springs.

``bone_spring_length`` (thesis window, not explained there) scales the counterweights'
distance from the hull: 0.3 (the default) puts them at the inner layer's ``outer_offsets``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from app.model.skin_parameters import ConstraintMethod, SkinParameters, SkinSolver
from app.solver import skin_kernels as K
from app.solver import skin_reference as R
from app.solver.weights import rigid_parts

DAMPING_REFERENCE_S = 0.1  # XPBD: spring_velocity_damping is the velocity lost per this time
LIMIT_STIFFNESS_FACTOR = 4.0  # "use springs": limit springs are this times the spring constant
DEFAULT_BONE_SPRING_LENGTH = 0.3
MASS_DEGREE = 6.0  # hull vertex mass = max(1, edges / MASS_DEGREE)
STRUCTURAL_SOFTNESS = 10.0  # hull-edge springs are this much more compliant than the others
# ... but never stiffer than this (m/N): what the default compliance 1e-6 gives them, so the
# default look is unchanged and a stiffer attachment does not stiffen the edges against it
STRUCTURAL_COMPLIANCE_FLOOR = 1e-5
BACKENDS = ("numba", "numpy")
# XPBD's sub-steps run in float32 (issue 13: 20k springs at <= 6.5 ns a spring and sub-step);
# SpringSystem.set_precision(np.float64) gives the numpy reference's arithmetic instead
XPBD_PRECISION = np.float32


@njit(cache=True)
def _greedy_colours(si, sj, moving_i, moving_j):
    """Colour springs so no two of one colour share a moving particle (lowest free colour,
    springs in input order); kinematic particles never conflict because nothing writes them."""
    n = 0
    for k in range(si.shape[0]):
        n = max(n, si[k] + 1, sj[k] + 1)
    used = np.zeros(n, dtype=np.int64)  # bit c set: particle already in colour c
    colour = np.empty(si.shape[0], dtype=np.int64)
    for k in range(si.shape[0]):
        taken = 0
        if moving_i[k]:
            taken |= used[si[k]]
        if moving_j[k]:
            taken |= used[sj[k]]
        c = 0
        while taken & (1 << c):
            c += 1
        if c >= 63:
            raise ValueError("too many spring colours")
        colour[k] = c
        if moving_i[k]:
            used[si[k]] |= 1 << c
        if moving_j[k]:
            used[sj[k]] |= 1 << c
    return colour


@dataclass(eq=False)
class CollisionSet:
    """The lip collision as a **separating surface** between the jaws (see
    :mod:`app.solver.collision`): a small triangulated surface whose nodes are carried by the
    inner mass points of both lips (a fixed linear blend of anchor targets), and the hull
    particles kept on their own side of it.

    Surface: ``node_idx`` / ``node_w`` (G, K) anchors and weights of each node, ``node_off``
    (3, G) its constant offset (so the rest anchors give the rest node), ``tris`` (T, 3) node
    triples oriented so the normal points to the side with sign +1. Queries: hull particles
    ``queries`` (Q,), their side ``sign`` (+1 / -1), clearance ``margins``, and where on the
    surface they stand: ``q_tri`` (Q,) and barycentrics ``q_bary`` (Q, 3), fixed at rest."""

    queries: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    sign: np.ndarray = field(default_factory=lambda: np.zeros(0))
    margins: np.ndarray = field(default_factory=lambda: np.zeros(0))
    node_idx: np.ndarray = field(default_factory=lambda: np.zeros((0, 1), np.int64))
    node_w: np.ndarray = field(default_factory=lambda: np.zeros((0, 1)))
    node_off: np.ndarray = field(default_factory=lambda: np.zeros((3, 0)))
    tris: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.int64))
    q_tri: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    q_bary: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

    @property
    def empty(self) -> bool:
        return len(self.queries) == 0 or len(self.tris) == 0

    def nodes(self, anchor_targets: np.ndarray) -> np.ndarray:
        """(3, G) surface nodes for anchors at ``anchor_targets`` (3, A)."""
        return (anchor_targets[:, self.node_idx] * self.node_w).sum(axis=2) + self.node_off

    def for_moving(self, inv_mass: np.ndarray) -> CollisionSet:
        """This set without the queries on kinematic particles (a rigid piece's vertices:
        nothing but their piece's transform moves them)."""
        keep = np.asarray(inv_mass)[self.queries] > 0
        if keep.all():
            return self
        return dataclasses.replace(self, queries=self.queries[keep], sign=self.sign[keep],
                                   margins=self.margins[keep], q_tri=self.q_tri[keep],
                                   q_bary=self.q_bary[keep])

    def feet(self, anchor_targets: np.ndarray,
             backend: str = "numba") -> tuple[np.ndarray, np.ndarray]:
        """(3, Q) foot points and unit normals (pointing to side +1) of the queries on the
        surface carried by ``anchor_targets``; normals are interpolated from area-weighted
        node normals, so the field is smooth across the surface's own triangles."""
        if backend == "numpy":
            return R.surface_feet(self.nodes(anchor_targets), self.tris, self.q_tri,
                                  self.q_bary)
        g, q = self.node_idx.shape[0], len(self.q_tri)
        foot, n = np.empty((3, q)), np.empty((3, q))
        K.surface_feet_kernel(np.ascontiguousarray(anchor_targets, dtype=np.float64),
                              self.node_idx, self.node_w, self.node_off, self.tris,
                              self.q_tri, self.q_bary, np.empty((3, g)), np.empty((3, g)),
                              foot, n)
        return foot, n

    def frame_args(self, a0: np.ndarray, a1: np.ndarray, backend: str = "numba") -> tuple:
        """Kernel arguments for a frame whose anchors go from ``a0`` to ``a1``: the surface
        moves linearly between its two poses over the sub-steps, like the anchors do."""
        if self.empty:
            return _NO_FEET
        last = getattr(self, "_last", None)  # last frame's end pose is this frame's start
        if last is not None and np.array_equal(last[0], a0):
            f0, n0 = last[1], last[2]
        else:
            f0, n0 = self.feet(a0, backend)
        f1, n1 = (f0, n0) if a1 is a0 else self.feet(a1, backend)
        self._last = (np.array(a1, copy=True), f1, n1)
        return (self.queries, self.sign, self.margins, f0, f1, n0, n1)


_NO_FEET = (np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros((3, 0)),
            np.zeros((3, 0)), np.zeros((3, 0)), np.zeros((3, 0)))


@dataclass(eq=False)
class SpringSystem:
    """Particles and springs, structure of arrays (positions (3, N) float64). Springs are
    stored sorted by colour (``color_offsets``), which the sweeps rely on. XPBD's sub-steps
    run on the ``packed_*`` copy (float32 offsets from the frame's start, one row per
    particle; :func:`app.solver.skin_kernels.xpbd_frame_kernel`): the state between frames
    is always the float64 one."""

    pos: np.ndarray
    prev: np.ndarray
    vel: np.ndarray
    inv_mass: np.ndarray
    anchors: np.ndarray  # (A,) kinematic particles driven by targets
    # particle indices are uint32: unsigned, so numba's indexing skips the negative-index
    # wrap-around test, and half the bytes of int64 (about 0.5 ns per spring and sub-step)
    spring_i: np.ndarray
    spring_j: np.ndarray
    rest: np.ndarray
    compliance: np.ndarray
    color_offsets: np.ndarray
    anchor_target: np.ndarray  # (3, A) where the anchors were at the end of the last frame
    force: np.ndarray  # scratch for the explicit solvers
    free: np.ndarray  # (F,) particles with inverse mass > 0, ascending
    zero_ends: np.ndarray  # (C,) colour c's zero-rest springs are [offsets[c], zero_ends[c])
    coef_a: np.ndarray  # (S,) XPBD step factors for the sub-step length coef_h[0]
    coef_b: np.ndarray
    coef_h: np.ndarray  # (1,) the sub-step length coef_a / coef_b belong to (0: none yet)
    # XPBD velocity damping per particle (fraction lost per DAMPING_REFERENCE_S; < 0: the
    # parameters' spring_velocity_damping), and the per-sub-step factors for damp_key
    damping: np.ndarray = None  # type: ignore[assignment]
    damp: np.ndarray = None  # type: ignore[assignment]
    damp_key: np.ndarray = field(default_factory=lambda: np.full(2, -1.0))
    # explicit solvers: (1,) the sub-step length the last frame ran at (0: none yet), so
    # Verlet's implicit velocity survives a change of it
    explicit_h: np.ndarray = field(default_factory=lambda: np.zeros(1))
    # (1,) Gershgorin bound of the mass-weighted stiffness (and damping) matrix per unit spring
    # constant: the fastest the free particles can oscillate (< 0: not worked out yet)
    unit_rate: np.ndarray = field(default_factory=lambda: np.full(1, -1.0))
    # XPBD's packed state (see skin_kernels.xpbd_frame_kernel): slot p holds particle
    # order[p] (the moving particles first, ascending, then the kinematic ones); slot_of is
    # the inverse; springs by slot, their rest length and step factors, end masses, the
    # damping factors by slot, and the packed positions / previous positions. Its float type
    # (float32 by default: XPBD_PRECISION) is the kernel's.
    order: np.ndarray = None  # type: ignore[assignment]
    slot_of: np.ndarray = None  # type: ignore[assignment]
    anchor_slots: np.ndarray = None  # type: ignore[assignment]
    packed_springs: np.ndarray = None  # type: ignore[assignment]  # (S,) i + 2**32 j
    # (S, 8): the ends' offset at the frame's start (3, then 0), rest, coef_a, coef_b, 0
    packed_row: np.ndarray = None  # type: ignore[assignment]
    packed_mass: np.ndarray = None  # type: ignore[assignment]  # (S, 2) inverse masses
    packed_damp: np.ndarray = None  # type: ignore[assignment]  # (F,)
    packed_x: np.ndarray = None  # type: ignore[assignment]  # (N, 4)
    packed_prev: np.ndarray = None  # type: ignore[assignment]  # (F, 4)

    def __post_init__(self) -> None:
        n = self.pos.shape[1]
        if self.damping is None:
            self.damping = np.full(n, -1.0)
        if self.damp is None:
            self.damp = np.ones(n)
        if self.order is None:
            self.order = np.concatenate([np.flatnonzero(self.inv_mass > 0),
                                         np.flatnonzero(self.inv_mass <= 0)]).astype(np.uint32)
            self.slot_of = np.empty(n, np.uint32)
            self.slot_of[self.order] = np.arange(n, dtype=np.uint32)
            self.anchor_slots = self.slot_of[self.anchors]
            self.packed_springs = (self.slot_of[self.spring_i].astype(np.uint64)
                                   | self.slot_of[self.spring_j].astype(np.uint64) << 32)
        if self.packed_x is None:
            self.set_precision(XPBD_PRECISION)

    @property
    def precision(self) -> np.dtype:
        """The float type XPBD's sub-steps run in (the state between frames is float64)."""
        return self.packed_x.dtype

    def set_precision(self, dtype: type | np.dtype) -> None:
        """Run XPBD's sub-steps in float32 (fast; positions to ~1e-7 of their size) or
        float64 (the numpy reference's arithmetic, to rounding)."""
        dtype = np.dtype(dtype)
        if dtype not in (np.float32, np.float64):
            raise ValueError(f"XPBD runs in float32 or float64, not {dtype}")
        n, s, f = self.pos.shape[1], self.spring_count, len(self.free)
        self.packed_row = np.zeros((s, 8), dtype)
        self.packed_row[:, 4] = self.rest
        self.packed_mass = np.ascontiguousarray(
            np.column_stack([self.inv_mass[self.spring_i], self.inv_mass[self.spring_j]]),
            dtype)
        self.packed_damp = np.ones(f, dtype)
        self.packed_x = np.zeros((n, 4), dtype)
        self.packed_prev = np.zeros((f, 4), dtype)
        self.coef_h[0] = 0.0  # step factors and damping are worked out again, in this type
        self.damp_key[:] = -1.0

    def stiffness_rate(self) -> float:
        """An upper bound of the largest eigenvalue of M^-1/2 K M^-1/2 for spring constant 1:
        the Gershgorin row sums sum_s (w_p + sqrt(w_p w_q)) over the springs s = (p, q) at p.
        The same bound holds for the damping matrix with damping constant 1."""
        if self.unit_rate[0] < 0.0:
            w = self.inv_mass
            i = self.spring_i.astype(np.int64)
            j = self.spring_j.astype(np.int64)
            both = np.sqrt(w[i] * w[j])
            n = len(w)
            rows = np.bincount(i, w[i] + both, n) + np.bincount(j, w[j] + both, n)
            self.unit_rate[0] = float(rows.max(initial=0.0))
        return float(self.unit_rate[0])

    @classmethod
    def build(cls, positions: np.ndarray, inv_mass: np.ndarray, springs: np.ndarray,
              compliance: float | np.ndarray, anchors: np.ndarray | None = None,
              rest: np.ndarray | None = None,
              sweep_last: np.ndarray | None = None) -> SpringSystem:
        """Positions (N, 3), inverse masses (N,) (0 = kinematic), springs (S, 2) particle
        pairs; rest lengths default to the distances in ``positions``. Springs flagged in
        ``sweep_last`` (S,) get colours after all the others, so every sweep ends with them:
        what they enforce holds exactly when they are rigid."""
        pts = np.ascontiguousarray(np.asarray(positions, dtype=np.float64).T)
        if pts.shape[1] >= 2**32:
            raise ValueError("a spring system holds fewer than 2**32 particles")
        inv_mass = np.ascontiguousarray(inv_mass, dtype=np.float64)
        springs = np.asarray(springs, dtype=np.int64).reshape(-1, 2)
        si, sj = springs[:, 0].copy(), springs[:, 1].copy()
        if rest is None:
            rest = np.linalg.norm(pts[:, si] - pts[:, sj], axis=0)
        comp = np.broadcast_to(np.asarray(compliance, dtype=np.float64), si.shape).copy()
        rest = np.asarray(rest, dtype=np.float64)
        colour = _greedy_colours(si, sj, inv_mass[si] > 0, inv_mass[sj] > 0)
        if sweep_last is not None and np.any(sweep_last):
            last = np.asarray(sweep_last, dtype=bool)
            first = ~last
            colour[first] = _greedy_colours(si[first], sj[first], inv_mass[si[first]] > 0,
                                            inv_mass[sj[first]] > 0)
            colour[last] = colour[first].max(initial=-1) + 1 + _greedy_colours(
                si[last], sj[last], inv_mass[si[last]] > 0, inv_mass[sj[last]] > 0)
        # within a colour no two springs share a moving particle, so their order there does
        # not change the sweep's result: zero-rest springs first (they skip the sqrt), then by
        # packed slot (moving particles first, see __post_init__) for memory locality
        slot = np.empty(len(inv_mass), np.int64)
        slot[np.concatenate([np.flatnonzero(inv_mass > 0), np.flatnonzero(inv_mass <= 0)])] = (
            np.arange(len(inv_mass)))
        order = np.lexsort((np.minimum(slot[si], slot[sj]), rest > 0, colour))
        colour_ids = np.arange(colour.max(initial=-1) + 2)
        offsets = np.searchsorted(colour[order], colour_ids)
        zero_ends = offsets[:-1] + np.bincount(colour[rest == 0], minlength=len(colour_ids) - 1)
        anchors = (np.flatnonzero(inv_mass == 0) if anchors is None
                   else np.asarray(anchors, dtype=np.int64))
        return cls(pos=pts, prev=pts.copy(), vel=np.zeros_like(pts), inv_mass=inv_mass,
                   anchors=np.ascontiguousarray(anchors),
                   spring_i=np.ascontiguousarray(si[order], np.uint32),
                   spring_j=np.ascontiguousarray(sj[order], np.uint32),
                   rest=np.ascontiguousarray(rest[order]),
                   compliance=comp[order], color_offsets=offsets.astype(np.int64),
                   anchor_target=np.ascontiguousarray(pts[:, anchors]),
                   force=np.zeros_like(pts),
                   free=np.flatnonzero(inv_mass > 0).astype(np.uint32),
                   zero_ends=np.ascontiguousarray(zero_ends[:len(offsets) - 1], np.int64),
                   coef_a=np.zeros(len(si)), coef_b=np.zeros(len(si)), coef_h=np.zeros(1))

    @property
    def spring_count(self) -> int:
        return int(self.spring_i.shape[0])

    def lengths(self) -> np.ndarray:
        d = self.pos[:, self.spring_i] - self.pos[:, self.spring_j]
        return np.sqrt((d * d).sum(axis=0))

    def xpbd_coefficients(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        """The per-spring XPBD step factors for sub-step length h, computed when h changes
        (inverse masses and compliances are fixed when the system is built)."""
        if self.coef_h[0] != h:
            K.xpbd_coefficients(self.inv_mass[self.spring_i], self.inv_mass[self.spring_j],
                                self.compliance, h, self.coef_a, self.coef_b)
            self.packed_row[:, 5] = self.coef_a
            self.packed_row[:, 6] = self.coef_b
            self.coef_h[0] = h
        return self.coef_a, self.coef_b

    def damping_factors(self, h: float, default: float) -> np.ndarray:
        """(N,) velocity factors per sub-step of length h: (1 - damping) ** (h / ref)."""
        if self.damp_key[0] != h or self.damp_key[1] != default:
            d = np.where(self.damping < 0.0, default, self.damping)
            self.damp[:] = (1.0 - d) ** (h / DAMPING_REFERENCE_S)
            self.packed_damp[:] = self.damp[self.order[:len(self.packed_damp)]]
            self.damp_key[:] = (h, default)
        return self.damp

    def copy(self) -> SpringSystem:
        return SpringSystem(**{k: np.array(v, copy=True) for k, v in vars(self).items()})


STABILITY_MARGIN = 0.9  # explicit sub-steps are this fraction of the stability limit
MAX_EXPLICIT_PIECES = 4096  # beyond this a thesis timestep is not cut further
# The explicit solvers take at most this many spring updates a frame (steps times springs,
# and never fewer than MIN_EXPLICIT_STEPS steps): a frame's cost stays bounded whatever the
# dock says (spring constant 100 and timestep 5 cost ~9 s a frame on the frog before).
# Beyond it the frame simulates less of the thesis's time than asked (the skin moves in slow
# motion: stiff springs still follow the rig, as the anchors reach their target every frame),
# and :func:`explicit_plan` says so, for the dock's warning.
MAX_EXPLICIT_SPRING_STEPS = 2_000_000
# thesis timesteps per frame of the explicit solvers (the XPBD sub-step default: the same
# look as when they took the sub-step count; a single step of the shortest timestep left the
# skin metres behind a talking jaw)
EXPLICIT_STEPS_PER_FRAME = 16
MIN_EXPLICIT_STEPS = 8


def explicit_pieces(system: SpringSystem, params: SkinParameters) -> int:
    """Into how many equal pieces each thesis timestep is cut so the explicit solver stays
    stable: semi-implicit Euler on x'' = -w^2 x - g x' is stable while h^2 w^2 + 2 h g < 4
    (the eigenvalues of its step matrix stay inside the unit circle), and position Verlet
    with its lagged velocity damping needs the same. w^2 and g are bounded by the system's
    Gershgorin rate times the spring constant (plus the limit springs' when "use springs" can
    engage them) and the damping. The artist's timestep and sub-steps stay what they set:
    the simulated time per frame is unchanged, only cut finer."""
    rate = system.stiffness_rate()
    if rate <= 0.0:
        return 1
    k = params.spring_constant
    if params.use_constraints and params.constraint_method is ConstraintMethod.SPRINGS:
        k = k * (1.0 + LIMIT_STIFFNESS_FACTOR)
    omega2 = k * rate
    gamma = params.spring_velocity_damping * rate
    if omega2 > 0.0:
        h_limit = (math.sqrt(gamma * gamma + 4.0 * omega2) - gamma) / omega2
    elif gamma > 0.0:
        h_limit = 2.0 / gamma
    else:
        return 1
    pieces = math.ceil(params.timestep / (STABILITY_MARGIN * h_limit))
    return int(min(max(pieces, 1), MAX_EXPLICIT_PIECES))


@dataclass(frozen=True)
class ExplicitPlan:
    """How a frame of the explicit solvers runs: ``steps`` steps of length ``h`` (thesis
    time); ``wanted`` steps were needed for the artist's timestep and sub-steps, more than
    the system can afford (:func:`explicit_step_cap`) when ``capped``."""

    steps: int
    h: float
    wanted: int

    @property
    def capped(self) -> bool:
        return self.wanted > self.steps

    @property
    def speed(self) -> float:
        """The share of the asked-for thesis time a frame simulates (1: all of it)."""
        return self.steps / self.wanted


def explicit_step_cap(system: SpringSystem) -> int:
    """The most explicit steps a frame of this system takes (deterministic: from its size)."""
    return max(MIN_EXPLICIT_STEPS, MAX_EXPLICIT_SPRING_STEPS // max(system.spring_count, 1))


def explicit_plan(system: SpringSystem, params: SkinParameters) -> ExplicitPlan:
    """The stable step length (:func:`explicit_pieces`) and how many of them a frame takes,
    at most :func:`explicit_step_cap`."""
    pieces = explicit_pieces(system, params)
    wanted = EXPLICIT_STEPS_PER_FRAME * pieces
    return ExplicitPlan(steps=min(wanted, explicit_step_cap(system)),
                        h=params.timestep / pieces, wanted=wanted)


def explicit_gravity(params: SkinParameters) -> float:
    """Gravity in the explicit solvers' units. The artist gives it in units per second
    squared (as for XPBD); a frame of ``1 / simulation_rate_hz`` seconds spans
    ``EXPLICIT_STEPS_PER_FRAME * timestep`` thesis time units, so one thesis unit lasts
    1 / (rate * steps * timestep) s and the acceleration scales by that squared. (Taken as
    is, in thesis units, 9.81 against the default spring constant 0.7 pulled the skin 14
    model units down.)"""
    unit_s = 1.0 / (params.simulation_rate_hz * EXPLICIT_STEPS_PER_FRAME * params.timestep)
    return params.gravity * unit_s * unit_s


def _rescale_verlet_history(system: SpringSystem, h: float) -> None:
    """Position Verlet keeps its velocity as x - x_prev over the last step; when the step
    length changes, x_prev moves so that velocity is kept."""
    old = system.explicit_h[0]
    if old > 0.0 and old != h:
        moving = system.inv_mass > 0.0
        system.prev[:, moving] = system.pos[:, moving] - (
            system.pos[:, moving] - system.prev[:, moving]) * (h / old)
    system.explicit_h[0] = h


def step_frame(system: SpringSystem, targets: np.ndarray | None, params: SkinParameters,
               collision: CollisionSet | None = None, backend: str = "numba",
               gravity_direction: tuple[float, float, float] = (0.0, -1.0, 0.0)
               ) -> ExplicitPlan | None:
    """Advance one fixed-rate frame (``params.substeps`` sub-steps); ``targets`` (3, A) are the
    anchors' positions at the end of the frame (None: they stay). Deterministic. Returns the
    explicit solvers' plan of the frame (None for XPBD)."""
    if backend not in BACKENDS:
        raise ValueError(f"unknown skin backend {backend!r}; choose one of {BACKENDS}")
    a0 = system.anchor_target
    a1 = a0 if targets is None else np.ascontiguousarray(targets, dtype=np.float64)
    g = np.asarray(gravity_direction, dtype=np.float64) * (
        0.0 if not params.apply_gravity else params.gravity
        if params.solver is SkinSolver.XPBD else explicit_gravity(params))
    surface = collision.frame_args(a0, a1, backend) if collision is not None else _NO_FEET
    lo, hi = params.minimum_spring_length, params.maximum_spring_length
    substeps = int(params.substeps)
    if params.solver is SkinSolver.XPBD:
        h = 1.0 / (params.simulation_rate_hz * substeps)
        damp = system.damping_factors(h, params.spring_velocity_damping)
        if backend == "numba":
            system.xpbd_coefficients(h)
            queries, sign, margins, f0, f1, n0, n1 = surface
            if len(queries):  # the kernel works on slots and offsets from the frame's start
                start = system.pos[:, queries]
                col = (system.slot_of[queries], sign, margins, f0 - start, f1 - start, n0, n1)
            else:
                col = (np.zeros(0, np.uint32), *surface[1:])
            gh = (g[0] * h, g[1] * h, g[2] * h)
            consts = np.array([h, 1.0 / h, *gh, lo, hi, 1e-24, 1.0, *gh, 0.0],
                              dtype=system.precision)
            K.xpbd_frame_kernel(system.pos, system.prev, system.vel, system.order,
                                len(system.free), system.anchors, system.anchor_slots, a0, a1,
                                system.spring_i, system.spring_j, system.packed_springs,
                                system.packed_row, system.packed_mass,
                                system.zero_ends, system.color_offsets, substeps, h, consts,
                                damp, system.packed_damp, params.use_constraints, *col,
                                system.packed_x, system.packed_prev)
        else:
            R.xpbd_frame(system.pos, system.prev, system.vel, system.inv_mass, system.anchors,
                         a0, a1, system.spring_i, system.spring_j, system.rest,
                         system.compliance, system.color_offsets, substeps, h, g, damp,
                         params.use_constraints, lo, hi, surface)
    else:
        verlet = params.solver is SkinSolver.VERLET
        by_springs = params.use_constraints and (
            params.constraint_method is ConstraintMethod.SPRINGS)
        by_projection = params.use_constraints and not by_springs
        k = params.spring_constant
        k_limit = LIMIT_STIFFNESS_FACTOR * k
        c = params.spring_velocity_damping
        plan = explicit_plan(system, params)
        steps, h = plan.steps, plan.h
        if verlet:
            _rescale_verlet_history(system, h)
        if backend == "numba":
            K.explicit_frame_kernel(system.pos, system.prev, system.vel, system.inv_mass,
                                    system.anchors, a0, a1, system.spring_i, system.spring_j,
                                    system.rest, steps, h, g[0], g[1], g[2],
                                    k, c, verlet, by_springs, by_projection,
                                    int(params.constraint_loops), lo, hi, k_limit,
                                    system.force, *surface)
        else:
            R.explicit_frame(system.pos, system.prev, system.vel, system.inv_mass,
                             system.anchors, a0, a1, system.spring_i, system.spring_j,
                             system.rest, system.color_offsets, steps, h, g,
                             k, c, verlet, by_springs, by_projection,
                             int(params.constraint_loops), lo, hi, k_limit, surface)
    system.anchor_target = np.array(a1, copy=True)
    return None if params.solver is SkinSolver.XPBD else plan


# ------------------------------------------------------------------------------ puppet skin


# a separate shell is a rigid piece while it holds at most this share of the hull's vertices
# (an eye, a button, a tooth); a bigger one (a hat, a second body half) stays skin
RIGID_PIECE_FRACTION = 0.2


def rigid_pieces(faces: np.ndarray, vertex_count: int,
                 fraction: float = RIGID_PIECE_FRACTION) -> list[np.ndarray]:
    """The hull's separate small shells (:func:`app.solver.weights.rigid_parts`: never the
    largest, the body) of at most ``fraction`` of its vertices, each its vertex indices."""
    limit = fraction * vertex_count
    taken = np.zeros(vertex_count, dtype=bool)
    out = []
    for piece in rigid_parts(faces, vertex_count):
        piece = piece[~taken[piece]]  # a vertex two pieces touch goes with the bigger
        if 3 <= len(piece) <= limit:
            taken[piece] = True
            out.append(piece)
    return out


@dataclass(eq=False)
class RigidPieces:
    """Rigid pieces of a hull: ``vertices`` lists the pieces' vertices piece after piece,
    ``starts`` where each piece begins in it, ``rest`` (3, R) those vertices at rest."""

    vertices: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    starts: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    rest: np.ndarray = field(default_factory=lambda: np.zeros((3, 0)))

    @classmethod
    def of(cls, rest_vertices: np.ndarray, pieces: Sequence[np.ndarray]) -> RigidPieces:
        if not len(pieces):
            return cls()
        vertices = np.concatenate([np.asarray(p, np.int64) for p in pieces])
        if len(np.unique(vertices)) != len(vertices):
            raise ValueError("rigid pieces must not share vertices")
        starts = np.cumsum([0] + [len(p) for p in pieces[:-1]]).astype(np.int64)
        rest = np.ascontiguousarray(np.asarray(rest_vertices, np.float64)[vertices].T)
        return cls(vertices=vertices, starts=starts, rest=rest)

    def __len__(self) -> int:
        return len(self.vertices)

    def moved(self, targets: np.ndarray, carried: np.ndarray | None = None) -> np.ndarray:
        """Each piece moved by the rigid transform that best fits its rest vertices to
        ``targets`` (3, R) (:func:`piece_transforms`), applied to ``carried`` (3, k R):
        points that move with the vertices, k per vertex in the same order (default: the
        rest vertices themselves)."""
        carried = self.rest if carried is None else carried
        rot, shift = piece_transforms(self.rest, targets, self.starts)
        out = np.empty_like(carried)
        r = len(self.vertices)
        ends = np.append(self.starts, r)
        for k in range(carried.shape[1] // r):  # a few pieces: one small product each
            for p in range(len(self.starts)):
                lo, hi = k * r + ends[p], k * r + ends[p + 1]
                out[:, lo:hi] = rot[p] @ carried[:, lo:hi] + shift[p][:, None]
        return out


@dataclass(eq=False)
class PuppetSkin:
    """The skin of one hull: its spring system and which particle is what. The anchors are
    the n inner mass points, then the rigid pieces' hull particles, then their
    counterweights (``carried_rest`` (3, 2R): those particles at rest)."""

    system: SpringSystem
    hull: np.ndarray  # (n,) particle of hull vertex v (= 3v + 1)
    inner: np.ndarray  # (n,) inner mass point of v (= 3v)
    outer: np.ndarray  # (n,) counterweight of v (= 3v + 2)
    pieces: RigidPieces = field(default_factory=RigidPieces)
    carried_rest: np.ndarray = field(default_factory=lambda: np.zeros((3, 0)))

    def hull_vertices(self) -> np.ndarray:
        """(n, 3) current hull vertex positions (a copy)."""
        return np.ascontiguousarray(self.system.pos[:, self.hull].T)

    def anchor_targets(self, inner_targets: np.ndarray) -> np.ndarray:
        """(3, A) every anchor's target for the inner mass points' targets (3, n): these,
        then each rigid piece's particles moved by the piece's best-fit rigid transform."""
        if not len(self.pieces):
            return inner_targets
        moved = self.pieces.moved(inner_targets[:, self.pieces.vertices], self.carried_rest)
        return np.ascontiguousarray(np.hstack([inner_targets, moved]))


def piece_transforms(rest: np.ndarray, moved: np.ndarray, starts: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Per piece (points ``starts[k]`` up to the next start, columns of ``rest`` / ``moved``
    (3, R)) the rotation (P, 3, 3) and translation (P, 3) that map its rest points closest
    to the moved ones in least squares (Kabsch: R = V diag(1, 1, det) U^T from the SVD of
    the centred cross-covariance, so never a reflection)."""
    counts = np.diff(np.append(starts, rest.shape[1]))
    c_rest = np.add.reduceat(rest, starts, axis=1) / counts
    c_moved = np.add.reduceat(moved, starts, axis=1) / counts
    a = rest - np.repeat(c_rest, counts, axis=1)
    # sum a (b - c_b)^T = sum a b^T: the centred rest points sum to zero
    cov = np.add.reduceat(a.T[:, :, None] * moved.T[:, None, :], starts, axis=0)
    u, _, vt = np.linalg.svd(cov)
    # det(V U^T) = det(V) det(U); a reflection flips V's last column (vt's last row)
    vt[:, 2, :] *= np.sign(np.linalg.det(u) * np.linalg.det(vt))[:, None]
    rot = np.swapaxes(u @ vt, 1, 2)  # (U V^T)^T = V U^T
    shift = c_moved.T - (rot @ c_rest.T[:, :, None])[:, :, 0]
    return rot, shift


def hull_edges(faces: np.ndarray) -> np.ndarray:
    """Unique undirected edges (E, 2) of a triangle mesh, sorted."""
    f = np.asarray(faces, dtype=np.int64)
    e = np.vstack([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0)


@dataclass(frozen=True)
class SpringLayer:
    """An extra shell of masses (fat, muscle) on the same base (issue 4): one particle per
    hull vertex at ``depth`` times the vertex's counterweight offset from the hull (negative:
    under the skin), hung on the hull vertex (the first layer) or on the layer before it, by
    a spring ``softness`` times more compliant than the bone springs. It carries ``mass`` hull
    vertex masses and loses ``damping`` of its velocity per ``DAMPING_REFERENCE_S`` (None: the
    skin's own damping). A heavy, soft, lightly damped layer lags a fast move and swings the
    hull past its goal before it settles: fat that wobbles.

    Stiffness and damping are per layer with XPBD; the explicit solvers (one spring constant,
    damping along every spring) use the layer's extra masses and springs with their own
    spring constant and damping."""

    depth: float = -0.5
    softness: float = 0.5
    mass: float = 4.0
    damping: float | None = 0.1

    def problems(self) -> list[str]:
        out = []
        if self.softness <= 0:
            out.append(f"layer softness must be positive, not {self.softness}")
        if self.mass <= 0:
            out.append(f"layer mass must be positive, not {self.mass}")
        if self.damping is not None and not 0 <= self.damping <= 1:
            out.append(f"layer damping must be 0..1, not {self.damping}")
        return out


def build_puppet_skin(rest_vertices: np.ndarray, faces: np.ndarray,
                      outer_offsets: np.ndarray, params: SkinParameters,
                      layers: Sequence[SpringLayer] = (),
                      pieces: Sequence[np.ndarray] | None = None) -> PuppetSkin:
    """Skin of a hull at rest; ``outer_offsets[v]`` is v's counterweight's rest offset.
    ``layers``: extra shells (:class:`SpringLayer`); their particles come after the 3n of
    the base, so the base's particle numbering does not change. ``pieces``: the vertex sets
    that move rigidly (None: :func:`rigid_pieces` when ``params.rigid_pieces``, else
    none)."""
    for layer in layers:
        problems = layer.problems()
        if problems:
            raise ValueError("spring layer: " + "; ".join(problems))
    verts = np.asarray(rest_vertices, dtype=np.float64)
    n = len(verts)
    scale = params.bone_spring_length / DEFAULT_BONE_SPRING_LENGTH
    positions = np.empty((3 * n, 3))
    positions[0::3] = verts
    positions[1::3] = verts
    positions[2::3] = verts + scale * np.asarray(outer_offsets, dtype=np.float64)
    edges = hull_edges(faces)
    # lumped masses: a vertex with many edges (the pole of a revolved sleeve) gets heavier, so
    # the explicit solvers' stability limit (sum of k / m) does not depend on the mesh
    degree = np.bincount(edges.ravel(), minlength=n)
    inv_mass = np.ones(3 * n)
    inv_mass[0::3] = 0.0
    inv_mass[1::3] = 1.0 / np.maximum(1.0, degree / MASS_DEGREE)
    ids = np.arange(n, dtype=np.int64)
    inner, hull, outer = 3 * ids, 3 * ids + 1, 3 * ids + 2
    own = np.stack([np.column_stack([inner, hull]), np.column_stack([hull, outer])],
                   axis=1).reshape(-1, 2)  # a vertex's own springs next to each other
    structural = np.column_stack([hull[edges[:, 0]], hull[edges[:, 1]]])
    springs = np.vstack([own, structural])
    compliance = np.full(len(springs), params.compliance)  # the attachment: the artist's
    compliance[len(own):] = max(STRUCTURAL_COMPLIANCE_FLOOR,
                                STRUCTURAL_SOFTNESS * params.compliance)
    damping = np.full(3 * n, -1.0)
    if layers:
        offsets = scale * np.asarray(outer_offsets, dtype=np.float64)
        extra_pos, extra_w, extra_d, extra_s, extra_c = [], [], [], [], []
        base = hull
        for k, layer in enumerate(layers):
            mine = 3 * n + k * n + ids
            extra_pos.append(verts + layer.depth * offsets)
            extra_w.append(np.full(n, 1.0 / layer.mass) * inv_mass[hull])
            extra_d.append(np.full(n, -1.0 if layer.damping is None else layer.damping))
            extra_s.append(np.column_stack([base, mine]))
            extra_c.append(np.full(n, params.compliance * layer.softness))
            base = mine
        positions = np.vstack([positions, *extra_pos])
        inv_mass = np.concatenate([inv_mass, *extra_w])
        damping = np.concatenate([damping, *extra_d])
        springs = np.vstack([springs, *extra_s])
        compliance = np.concatenate([compliance, *extra_c])
    bone = np.zeros(len(springs), dtype=bool)
    bone[0:len(own):2] = True
    if pieces is None:
        pieces = rigid_pieces(faces, n) if params.rigid_pieces else []
    rigid = RigidPieces.of(verts, pieces)
    kinematic = np.concatenate([hull[rigid.vertices], outer[rigid.vertices]])
    inv_mass[kinematic] = 0.0
    # a spring between two kinematic particles does nothing: left out
    moving = (inv_mass[springs[:, 0]] > 0) | (inv_mass[springs[:, 1]] > 0)
    system = SpringSystem.build(positions, inv_mass, springs[moving], compliance[moving],
                                anchors=np.concatenate([inner, kinematic]),
                                sweep_last=bone[moving])
    system.damping[:] = damping
    return PuppetSkin(system=system, hull=hull, inner=inner, outer=outer, pieces=rigid,
                      carried_rest=np.ascontiguousarray(positions[kinematic].T))
