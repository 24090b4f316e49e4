"""Plain-data description of a planar beam system and of the solver options.

Nothing here knows about files or scenes: a harness builds these objects and
hands them to :func:`fem_reference.simulate` or :func:`fem_reference.static_solve`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Optional, Sequence


@dataclass
class Beam:
    """Straight prismatic beam with a rectangular b x h section.

    yield_stress None means elastic. Hardening is linear kinematic (Prager):
    |sigma - H eps_p| <= sigma_y; H = 0 is perfect plasticity.
    """
    length: float
    width: float
    height: float
    youngs_modulus: float
    density: float
    yield_stress: Optional[float] = None
    hardening_modulus: float = 0.0

    @property
    def area(self) -> float:
        return self.width * self.height

    @property
    def second_moment(self) -> float:
        return self.width * self.height ** 3 / 12.0

    @property
    def mass_per_length(self) -> float:
        return self.density * self.area


@dataclass
class Pin:
    """Root end (material x = 0) of `beam` pinned to ground at `at`."""
    beam: int
    at: Sequence[float] = (0.0, 0.0)


@dataclass
class Hinge:
    """Child's root shares its translations with the parent's tip; rotations stay independent."""
    parent: int
    child: int


@dataclass
class Clamp:
    """Root translations fixed at `at`; the root node's absolute tangent angle follows
    rotation(t) -> (theta, dtheta_dt, d2theta_dt2). rotation None holds the initial angle.
    The beam's initial angle and angular velocity (System.initial_angles/...velocities)
    should match rotation(0); a mismatch starts the beam bent at its root."""
    beam: int
    at: Sequence[float] = (0.0, 0.0)
    rotation: Optional[Callable[[float], tuple]] = None


@dataclass
class EndLoad:
    """Force (global components) and moment at a beam end, ramped linearly 0 -> full over ramp_time."""
    beam: int
    end: str = "tip"
    force: Sequence[float] = (0.0, 0.0)
    moment: float = 0.0
    ramp_time: float = 0.0

    def factor(self, t: float) -> float:
        if self.ramp_time <= 0.0:
            return 1.0
        return min(max(t / self.ramp_time, 0.0), 1.0)


@dataclass
class System:
    beams: list
    joints: list = field(default_factory=list)
    loads: list = field(default_factory=list)
    gravity: Sequence[float] = (0.0, -9.81)
    initial_angles: Optional[Sequence[float]] = None
    initial_angular_velocities: Optional[Sequence[float]] = None


@dataclass
class FEOptions:
    """Resolution and solver settings.

    fibre_layers: fibres through the height. An even count is laid out as
    fibre_layers/2 equal layers with a 2-point Gauss rule each, which makes the
    elastic section stiffness and the fully plastic moment exact; an odd count
    uses midpoint layers.
    section_points: Gauss-Lobatto points per element (ends included).
    rho_inf: spectral radius at infinite frequency of the generalised-alpha
    scheme; 0.9 damps the stiff axial and rotary modes that the sudden release
    excites while keeping second order accuracy; 1.0 is non-dissipative.
    rotary_inertia: add the section's rotary inertia rho I, lumped per node
    (Rayleigh beam). Off by default: the Euler-Bernoulli model of MODEL.md has none.
    mass: "consistent" is the corotational consistent inertia of the element's own
    linear-axial / cubic-transverse field (see inertia.py); "lumped" is the constant
    row-sum lumped mass in global coordinates, kept as an independent formulation that
    must converge to the same answer (its chain rotary inertia is O(h^2) wrong).
    """
    elements_per_beam: int = 20
    fibre_layers: int = 20
    section_points: int = 3
    dt: float = 1e-4
    rho_inf: float = 0.9
    newton_rtol: float = 1e-10   # residual below atol + rtol * (heaviest nodal weight or load): converged
    newton_atol: float = 1e-12
    newton_dtol: float = 1e-11     # Newton correction (m, rad) below dtol * longest beam length: converged
    max_newton: int = 25
    max_step_cuts: int = 8
    plasticity: bool = True
    rotary_inertia: bool = False
    mass: str = "consistent"      # or "lumped" (needs rotary_inertia=True): for convergence studies
    keep_snapshots: bool = True

    @classmethod
    def reference_resolution(cls, **overrides) -> "FEOptions":
        """The resolution whose w_mid, M_mid and probe plastic strains of the paper's
        single pendulum lie within 1% of peak of a run with twice the elements and half
        the step (tests/test_fem_refinement.py). The plain defaults (20 elements,
        dt = 1e-4 s) are the benchmark resolution: angles and deflections are converged
        there, the midspan moment and plastic strain only to a few percent, because the
        high bending modes the sudden release excites carry them."""
        return cls(**{**dict(elements_per_beam=40, dt=1.25e-5), **overrides})


@dataclass
class FEResult:
    t: object
    series: dict
    stats: dict
    status: str = "ok"
    t_fail: Optional[float] = None
    metadata: dict = field(default_factory=dict)
    snapshots: Optional[dict] = None
    extra: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class SimulationError(RuntimeError):
    """Raised only on request; carries the partial result as `.result`."""

    def __init__(self, message: str, result: FEResult):
        super().__init__(message)
        self.result = result
