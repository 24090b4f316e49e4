"""The description of a rigid-bar system: bars, joints, loads, gravity, initial state.

Plain data. The field names are those of the flexible models' descriptions, so that a
scene translates to all three the same way; the elastic and plastic material data a
flexible beam carries are accepted and ignored (a rigid bar does not deform). Bars are
referred to by their index in ``System.beams``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Beam:
    """A rigid uniform bar of rectangular section.

    Parameters
    ----------
    length, width, height : float
        l, b, h (m).
    youngs_modulus : float, optional
        Young's modulus of the flexible models (Pa), kept so that one description serves all
        three models; the rigid model never reads it.
    density : float, optional
        rho (kg/m^3); the bar's mass is rho b h l.
    yield_stress, hardening_modulus : float, optional
        Plastic material data of the flexible models (Pa), likewise never read here.
    """
    length: float
    width: float
    height: float
    youngs_modulus: float = math.inf
    density: float = 7800.0
    yield_stress: float | None = None
    hardening_modulus: float = 0.0

    @property
    def mass_per_length(self) -> float:
        """Mass per unit length mu = rho b h (kg/m)."""
        return self.density * self.width * self.height

    @property
    def mass(self) -> float:
        """Mass m = rho b h l (kg)."""
        return self.mass_per_length * self.length


@dataclass(frozen=True)
class RotationHistory:
    """A prescribed angle theta(t) of a clamped bar.

    Parameters
    ----------
    kind : {"constant", "spin-up", "harmonic"}
        ``constant``: theta0. ``spin-up``: Kane's smooth spin-up, the rate rising from 0
        to ``omega`` over ``ramp_time`` as omega/T (t - T/(2 pi) sin(2 pi t/T)), then
        constant. ``harmonic``: theta0 + amplitude sin(2 pi frequency t).
    theta0 : float
        The angle at t = 0 (rad).
    omega : float
        The final rate of a spin-up (rad/s).
    ramp_time : float
        The spin-up's duration T (s).
    amplitude, frequency : float
        The harmonic's amplitude (rad) and frequency (Hz).
    """
    kind: str = "constant"
    theta0: float = 0.0
    omega: float = 0.0
    ramp_time: float = 1.0
    amplitude: float = 0.0
    frequency: float = 0.0

    KINDS = ("constant", "spin-up", "harmonic")

    def __post_init__(self):
        if self.kind not in self.KINDS:
            raise ValueError(f"rotation kind {self.kind!r} is not known; choose one of {', '.join(self.KINDS)}")
        if self.kind == "spin-up" and not self.ramp_time > 0.0:
            raise ValueError(f"a spin-up needs ramp_time > 0, not {self.ramp_time!r}")

    def __call__(self, t):
        """(theta, theta', theta'') at time ``t`` (a float, or an array of times)."""
        from .rotation import prescribed_angle
        return prescribed_angle(self.kind, self.theta0, self.omega, self.ramp_time, self.amplitude,
                                self.frequency, t)


@dataclass(frozen=True)
class Pin:
    """The bar's first end (x = 0) pinned to the ground at ``at``; its angle is free.

    Parameters
    ----------
    beam : int
        The bar's index in ``System.beams``.
    at : (float, float), optional
        The pin's global coordinates (m); the origin by default.
    """
    beam: int
    at: tuple = (0.0, 0.0)


@dataclass(frozen=True)
class Hinge:
    """The child's first end joined to the parent's tip (x = l) by a revolute joint.

    Parameters
    ----------
    parent : int
        Index in ``System.beams`` of the bar whose tip carries the hinge.
    child : int
        Index in ``System.beams`` of the bar whose first end hangs on it.
    """
    parent: int
    child: int


@dataclass(frozen=True)
class Clamp:
    """The bar's first end held at ``at``, its angle following ``rotation``.

    Parameters
    ----------
    beam : int
        The bar's index in ``System.beams``.
    at : (float, float), optional
        The clamped end's global coordinates (m); the origin by default.
    rotation : RotationHistory, optional
        The bar's prescribed absolute angle; a constant 0 rad by default.
    """
    beam: int
    at: tuple = (0.0, 0.0)
    rotation: RotationHistory = field(default_factory=RotationHistory)


@dataclass(frozen=True)
class EndLoad:
    """A force (global components, N) and a moment (N m) at a bar end.

    Both grow linearly from 0 to their full value over ``ramp_time``.

    Parameters
    ----------
    beam : int
        The loaded bar's index in ``System.beams``.
    end : {"tip", "root"}, optional
        The loaded end: the tip (x = l, the default) or the root (x = 0).
    force : (float, float), optional
        The force's global components (N); its direction stays fixed as the bar turns.
    moment : float, optional
        The moment about the out-of-plane axis, counter-clockwise positive (N m).
    ramp_time : float, optional
        The ramp's duration (s); 0 (the default) applies the load at once.

    Raises
    ------
    ValueError
        When ``end`` is neither "tip" nor "root".
    """
    beam: int
    end: str = "tip"
    force: tuple = (0.0, 0.0)
    moment: float = 0.0
    ramp_time: float = 0.0

    def __post_init__(self):
        if self.end not in ("tip", "root"):
            raise ValueError(f"a load's end is 'tip' or 'root', not {self.end!r}")

    def factor(self, t: float) -> float:
        """The ramp's share of the full load at time t, in [0, 1].

        Parameters
        ----------
        t : float
            Time (s).

        Returns
        -------
        float
            max(t, 0) / ramp_time up to the ramp's end, 1 from then on (and always 1 without a ramp).
        """
        if self.ramp_time <= 0.0 or t >= self.ramp_time:
            return 1.0
        return max(t, 0.0) / self.ramp_time


@dataclass(frozen=True)
class System:
    """Bars, the joints that hold their first ends, end loads, gravity and the initial state.

    Parameters
    ----------
    beams : tuple of Beam
        The bars; joints and loads refer to them by index.
    joints : tuple of Pin, Hinge or Clamp
        Exactly one joint holds each bar's first end; hinges form open chains or trees.
    loads : tuple of EndLoad, optional
        End forces and moments; none by default.
    gravity : (float, float)
        The acceleration of gravity, global components (m/s^2).
    initial_angles, initial_angular_velocities : tuple of float
        Per bar, absolute angles (rad) and rates (rad/s) at t = 0; empty means zeros. A
        clamped bar's entries are not read: its rotation history gives them.
    """
    beams: tuple
    joints: tuple
    loads: tuple = ()
    gravity: tuple = (0.0, -9.81)
    initial_angles: tuple = ()
    initial_angular_velocities: tuple = ()
