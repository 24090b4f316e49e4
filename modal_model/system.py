"""The description of a beam system: beams, joints, loads, gravity, initial state.

Plain data; nothing here computes. Beams are referred to by their index in
``System.beams``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Beam:
    """A uniform flexible beam of rectangular section, elastic or elasto-plastic.

    Parameters
    ----------
    length, width, height : float
        l, b, h (m); the section is b wide and h high (bending is about the width's axis).
    youngs_modulus : float
        E (Pa).
    density : float
        rho (kg/m^3).
    yield_stress : float or None, optional
        sigma_y (Pa) of the fibres' return map; None (the default) makes the beam elastic.
    hardening_modulus : float, optional
        The modulus of linear kinematic hardening (Pa); 0 (the default) is perfect plasticity.
    """
    length: float
    width: float
    height: float
    youngs_modulus: float
    density: float
    yield_stress: float | None = None      # None: elastic
    hardening_modulus: float = 0.0         # linear kinematic hardening; 0 is perfect plasticity

    @property
    def plastic(self) -> bool:
        """Whether the beam can yield (it has a yield stress)."""
        return self.yield_stress is not None

    @property
    def area(self) -> float:
        """Section area S = b h (m^2)."""
        return self.width * self.height

    @property
    def second_moment(self) -> float:
        """Second moment of area I = b h^3 / 12 about the bending axis (m^4)."""
        return self.width * self.height**3 / 12.0

    @property
    def mass_per_length(self) -> float:
        """Mass per unit length mu = rho S (kg/m)."""
        return self.density * self.area


@dataclass(frozen=True)
class RotationHistory:
    """A prescribed angle theta(t) for a clamp.

    Calling it at a time t (s) gives (theta, theta', theta'') in rad, rad/s and rad/s^2.

    Parameters
    ----------
    kind : {"constant", "spin-up", "harmonic"}, optional
        ``constant`` (the default): theta0. ``spin-up``: Kane's smooth spin-up, the rate rising
        from 0 to ``omega`` over ``ramp_time`` as omega/T (t - T/(2 pi) sin(2 pi t/T)), then
        constant. ``harmonic``: theta0 + amplitude sin(2 pi frequency t).
    theta0 : float, optional
        The angle at t = 0 (rad).
    omega : float, optional
        The final rate of a spin-up (rad/s).
    ramp_time : float, optional
        The spin-up's duration T (s).
    amplitude : float, optional
        The harmonic's amplitude (rad).
    frequency : float, optional
        The harmonic's frequency (Hz).
    """
    kind: str = "constant"
    theta0: float = 0.0
    omega: float = 0.0
    ramp_time: float = 1.0
    amplitude: float = 0.0
    frequency: float = 0.0

    KINDS = ("constant", "spin-up", "harmonic")

    def code(self) -> int:
        """The kind's number for the compiled kernels: its index in ``KINDS``.

        Returns
        -------
        int
            0 for constant, 1 for spin-up, 2 for harmonic (``joints.CONSTANT``, ``SPIN_UP``, ``HARMONIC``).

        Raises
        ------
        ValueError
            When ``kind`` is not one of ``KINDS``.
        """
        return self.KINDS.index(self.kind)

    def parameters(self) -> np.ndarray:
        """The history's numbers laid out for the compiled kernels.

        Returns
        -------
        numpy.ndarray
            Shape (5,): [theta0 (rad), omega (rad/s), ramp_time (s), amplitude (rad), frequency (Hz)].
        """
        return np.array([self.theta0, self.omega, self.ramp_time, self.amplitude, self.frequency])

    def __call__(self, t: float):
        from .joints import prescribed_angle
        return prescribed_angle(self.code(), self.parameters(), t)


@dataclass(frozen=True)
class Pin:
    """The beam's first end (x = 0) pinned to the ground at ``at``; its frame angle is free.

    Parameters
    ----------
    beam : int
        The beam's index in ``System.beams``.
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
        Index in ``System.beams`` of the beam whose tip carries the hinge.
    child : int
        Index in ``System.beams`` of the beam whose first end hangs on it.
    """
    parent: int
    child: int


@dataclass(frozen=True)
class Clamp:
    """The beam's first end held at ``at`` with its frame angle following ``rotation``.

    Parameters
    ----------
    beam : int
        The beam's index in ``System.beams``.
    at : (float, float), optional
        The clamped end's global coordinates (m); the origin by default.
    rotation : RotationHistory, optional
        The frame's prescribed absolute angle; a constant 0 rad by default.
    """
    beam: int
    at: tuple = (0.0, 0.0)
    rotation: RotationHistory = field(default_factory=RotationHistory)


@dataclass(frozen=True)
class EndLoad:
    """A force (global components) and a moment at a beam end, ramped linearly over ``ramp_time``.

    Parameters
    ----------
    beam : int
        The loaded beam's index in ``System.beams``.
    end : {"tip", "root"}, optional
        The loaded end: the tip (x = l, the default) or the root (x = 0).
    force : (float, float), optional
        The force's global components (N); its direction stays fixed as the beam turns.
    moment : float, optional
        The moment about the out-of-plane axis, counter-clockwise positive (N m); it does work
        on the section's rotation, the frame angle plus the deflection's slope there.
    ramp_time : float, optional
        The time over which force and moment grow linearly from 0 to their full value (s);
        0 (the default) applies them at once.
    """
    beam: int
    end: str = "tip"                       # "tip" (x = l) or "root" (x = 0)
    force: tuple = (0.0, 0.0)
    moment: float = 0.0
    ramp_time: float = 0.0


@dataclass(frozen=True)
class System:
    """Beams, the joints that hold their first ends, end loads, gravity and the initial state.

    Parameters
    ----------
    beams : tuple of Beam
        The beams; joints and loads refer to them by index.
    joints : tuple of Pin, Hinge or Clamp
        Exactly one joint holds each beam's first end; hinges form open chains or trees.
    loads : tuple of EndLoad, optional
        End forces and moments; none by default.
    gravity : (float, float), optional
        The acceleration of gravity, global components (m/s^2); 9.81 m/s^2 along -y by default.
    initial_angles : tuple of float, optional
        Per beam, the frame angle at t = 0 (rad); empty means zeros. A clamped beam's entry is
        not read: its rotation history gives it.
    initial_angular_velocities : tuple of float, optional
        Per beam, the frame's rate at t = 0 (rad/s); empty means zeros, and a clamped beam's
        entry is likewise not read.
    """
    beams: tuple
    joints: tuple
    loads: tuple = ()
    gravity: tuple = (0.0, -9.81)
    initial_angles: tuple = ()
    initial_angular_velocities: tuple = ()

    def root_joint(self, beam: int):
        """The joint that holds a beam's first end.

        Parameters
        ----------
        beam : int
            The beam's index in ``beams``.

        Returns
        -------
        Pin, Hinge or Clamp
            The first joint of ``joints`` that holds it: a pin or clamp of that beam, or a hinge
            whose child it is.

        Raises
        ------
        ValueError
            When no joint holds the beam's first end.
        """
        for j in self.joints:
            if (j.child if isinstance(j, Hinge) else j.beam) == beam:
                return j
        raise ValueError(f"beam {beam} has no joint holding its first end")

    def order(self) -> list[int]:
        """Beams ordered so that every parent comes before its children.

        Returns
        -------
        list of int
            Every beam's index once, each hinge's parent before its child.

        Raises
        ------
        ValueError
            When a beam has no joint holding its first end, or when hinges close a loop.
        """
        done: list[int] = []
        pending = list(range(len(self.beams)))
        while pending:
            progressed = False
            for b in list(pending):
                j = self.root_joint(b)
                if not isinstance(j, Hinge) or j.parent in done:
                    done.append(b)
                    pending.remove(b)
                    progressed = True
            if not progressed:
                raise ValueError(f"beams {pending} form a closed loop; only open chains and trees are supported")
        return done
