"""Plain-data description of a planar beam system and of the solver options.

Nothing here knows about files or scenes: a harness builds these objects and
hands them to :func:`fem_reference.simulate` or :func:`fem_reference.static_solve`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Optional, Sequence

from .options import FEOptions, OptionError  # noqa: F401  (part of the problem description)


@dataclass
class Beam:
    """Straight prismatic beam with a rectangular b x h section.

    Hardening is linear kinematic (Prager): |sigma - H eps_p| <= sigma_y; H = 0 is perfect
    plasticity.

    Parameters
    ----------
    length : float
        Length l of the beam's reference axis (m).
    width : float
        Section width b, out of the plane (m).
    height : float
        Section height h, in the plane of motion (m).
    youngs_modulus : float
        Young's modulus E (Pa).
    density : float
        Mass density rho (kg/m^3).
    yield_stress : float or None, optional
        Uniaxial yield stress sigma_y (Pa); None (the default) makes the beam elastic.
    hardening_modulus : float, optional
        Linear kinematic hardening modulus H (Pa); 0 (the default) is perfect plasticity.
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
        """Section area b h (m^2)."""
        return self.width * self.height

    @property
    def second_moment(self) -> float:
        """Second moment of area b h^3 / 12 about the section's neutral axis (m^4)."""
        return self.width * self.height ** 3 / 12.0

    @property
    def mass_per_length(self) -> float:
        """Mass per unit length rho b h (kg/m)."""
        return self.density * self.area


@dataclass
class Pin:
    """Root end (material x = 0) of `beam` pinned to ground at `at`.

    Parameters
    ----------
    beam : int
        Index of the beam in ``System.beams``.
    at : sequence of 2 float, optional
        Global coordinates (x, y) of the pin (m); the origin by default.
    """
    beam: int
    at: Sequence[float] = (0.0, 0.0)


@dataclass
class Hinge:
    """Child's root shares its translations with the parent's tip; rotations stay independent.

    Parameters
    ----------
    parent : int
        Index in ``System.beams`` of the beam whose tip carries the hinge.
    child : int
        Index in ``System.beams`` of the beam whose root hangs on it.
    """
    parent: int
    child: int


@dataclass
class Clamp:
    """Root translations fixed at `at`, the root node's absolute tangent angle prescribed.

    The beam's initial angle and angular velocity (``System.initial_angles`` and
    ``System.initial_angular_velocities``) should match ``rotation(0)``; a mismatch starts the
    beam bent at its root.

    Parameters
    ----------
    beam : int
        Index of the beam in ``System.beams``.
    at : sequence of 2 float, optional
        Global coordinates (x, y) of the clamped root (m); the origin by default.
    rotation : callable or None, optional
        ``rotation(t) -> (theta, dtheta_dt, d2theta_dt2)``: the root's absolute tangent angle
        (rad), angular velocity (rad/s) and angular acceleration (rad/s^2) at time t (s).
        None (the default) holds the initial angle.
    """
    beam: int
    at: Sequence[float] = (0.0, 0.0)
    rotation: Optional[Callable[[float], tuple]] = None


@dataclass
class EndLoad:
    """Force (global components) and moment at a beam end, ramped linearly 0 -> full over ramp_time.

    Parameters
    ----------
    beam : int
        Index of the loaded beam in ``System.beams``.
    end : {"tip", "root"}, optional
        The loaded end: the tip (material x = l, the default) or the root (x = 0).
    force : sequence of 2 float, optional
        Force (Fx, Fy) in global components (N); it keeps its direction as the beam turns.
    moment : float, optional
        Moment about the out-of-plane axis, counter-clockwise positive (N m).
    ramp_time : float, optional
        Time over which the load grows linearly from zero to full (s); 0 (the default) applies
        it whole from t = 0.
    """
    beam: int
    end: str = "tip"
    force: Sequence[float] = (0.0, 0.0)
    moment: float = 0.0
    ramp_time: float = 0.0

    def factor(self, t: float) -> float:
        """Fraction of the full load applied at time `t`.

        Parameters
        ----------
        t : float
            Time (s).

        Returns
        -------
        float
            t / ramp_time clipped to [0, 1]; 1 when ``ramp_time`` is not positive.
        """
        if self.ramp_time <= 0.0:
            return 1.0
        return min(max(t / self.ramp_time, 0.0), 1.0)


@dataclass
class System:
    """A planar beam system: beams, the joints that hold them, loads, gravity and initial state.

    A beam no joint holds floats free, its root starting at the origin. The initial state is
    rigid: straight beams at their initial angles, with the velocities of the rigid chain.

    Parameters
    ----------
    beams : list of Beam
        The beams; joints and loads refer to them by index.
    joints : list of Pin, Hinge or Clamp, optional
        At most one joint holds each beam's root.
    loads : list of EndLoad, optional
        End forces and moments.
    gravity : sequence of 2 float, optional
        Gravitational acceleration (gx, gy) (m/s^2); (0, -9.81) by default.
    initial_angles : sequence of float or None, optional
        Each beam's initial absolute angle from the global x axis, one per beam (rad); None
        (the default) is zero for all.
    initial_angular_velocities : sequence of float or None, optional
        Each beam's initial absolute angular velocity, one per beam (rad/s); None (the
        default) is zero for all.
    """
    beams: list
    joints: list = field(default_factory=list)
    loads: list = field(default_factory=list)
    gravity: Sequence[float] = (0.0, -9.81)
    initial_angles: Optional[Sequence[float]] = None
    initial_angular_velocities: Optional[Sequence[float]] = None


@dataclass
class FEResult:
    """A time history computed by :func:`fem_reference.simulate`.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Output times (s), from 0 to the end of the run (or the last converged step).
    series : dict of str to ndarray, shape (n,)
        The MODEL.md section 4 columns (``theta_i``, ``omega_i``, ``w_mid_i``, ``M_mid_i``,
        ``eps_p_bot_i``, ``eps_p_top_i`` per beam, the energies), SI units, one value per time.
    stats : dict
        Solver statistics: steps, Newton iterations, step cuts and rejected steps, wall time
        (s) and wall time per simulated second.
    status : str, optional
        "ok", or why and when the run ended early ("failed at t = ... s: ...", "stopped at
        t = ... s by the caller").
    t_fail : float or None, optional
        Time at which the run failed or was stopped (s); None for a complete run.
    metadata : dict, optional
        What was computed and how: formulation, section, mass, integrator, energy, the
        resolution (elements per beam, dt), convergence notes, probes, validity.
    snapshots : dict or None, optional
        Beam shapes at every output time when ``FEOptions.keep_snapshots``: node coordinates
        (m), node rotations (rad), plastic strains per section and fibre, cells, section
        coordinates, and ``plastic``: whether any beam can yield; None otherwise.
    extra : dict, optional
        Further series: the external work ``W_ext`` (J) and the absolute gravitational
        potential ``V_grav_absolute`` (J).
    validity : str, optional
        "valid", or from when the answer is not one ("invalid from t = ... s: <why>"), naming
        the first stated limit exceeded or the failure.
    violation : dict or None, optional
        The same as data: t, quantity, value, limit; or t, reason for a failure. None when valid.
    """
    t: object
    series: dict
    stats: dict
    status: str = "ok"
    t_fail: Optional[float] = None
    metadata: dict = field(default_factory=dict)
    snapshots: Optional[dict] = None
    extra: dict = field(default_factory=dict)
    validity: str = "valid"          # or which stated limit was first exceeded, when (validity.py)
    violation: Optional[dict] = None  # the same as data: t, quantity, value, limit; or t, reason for a failure

    @property
    def ok(self) -> bool:
        """Whether the run reached its end (``status == "ok"``)."""
        return self.status == "ok"


class SimulationError(RuntimeError):
    """Raised only on request; carries the partial result as `.result`.

    Parameters
    ----------
    message : str
        Why the run failed (the result's status).
    result : FEResult
        Everything computed up to the last converged step.
    """

    def __init__(self, message: str, result: FEResult):
        super().__init__(message)
        self.result = result
