"""The description of a beam system: beams, joints, loads, gravity, initial state.

Plain data; nothing here computes. Beams are referred to by their index in
``System.beams``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Beam:
    length: float
    width: float
    height: float
    youngs_modulus: float
    density: float
    yield_stress: float | None = None      # None: elastic
    hardening_modulus: float = 0.0         # linear kinematic hardening; 0 is perfect plasticity

    @property
    def plastic(self) -> bool:
        return self.yield_stress is not None

    @property
    def area(self) -> float:
        return self.width * self.height

    @property
    def second_moment(self) -> float:
        return self.width * self.height**3 / 12.0

    @property
    def mass_per_length(self) -> float:
        return self.density * self.area


@dataclass(frozen=True)
class RotationHistory:
    """A prescribed angle theta(t) for a clamp.

    kinds and their parameters:
      constant: theta0
      spin-up:  theta0, omega, ramp_time   (Kane's smooth spin-up to omega, then constant rate)
      harmonic: theta0, amplitude, frequency (Hz): theta0 + amplitude sin(2 pi f t)
    """
    kind: str = "constant"
    theta0: float = 0.0
    omega: float = 0.0
    ramp_time: float = 1.0
    amplitude: float = 0.0
    frequency: float = 0.0

    KINDS = ("constant", "spin-up", "harmonic")

    def code(self) -> int:
        return self.KINDS.index(self.kind)

    def parameters(self) -> np.ndarray:
        return np.array([self.theta0, self.omega, self.ramp_time, self.amplitude, self.frequency])

    def __call__(self, t: float):
        from .joints import prescribed_angle
        return prescribed_angle(self.code(), self.parameters(), t)


@dataclass(frozen=True)
class Pin:
    """The beam's first end (x = 0) pinned to the ground at ``at``."""
    beam: int
    at: tuple = (0.0, 0.0)


@dataclass(frozen=True)
class Hinge:
    """The child's first end joined to the parent's tip (x = l) by a revolute joint."""
    parent: int
    child: int


@dataclass(frozen=True)
class Clamp:
    """The beam's first end held at ``at`` with its frame angle following ``rotation``."""
    beam: int
    at: tuple = (0.0, 0.0)
    rotation: RotationHistory = field(default_factory=RotationHistory)


@dataclass(frozen=True)
class EndLoad:
    """A force (global components) and a moment at a beam end, ramped linearly over ``ramp_time``."""
    beam: int
    end: str = "tip"                       # "tip" (x = l) or "root" (x = 0)
    force: tuple = (0.0, 0.0)
    moment: float = 0.0
    ramp_time: float = 0.0


@dataclass(frozen=True)
class System:
    beams: tuple
    joints: tuple
    loads: tuple = ()
    gravity: tuple = (0.0, -9.81)
    initial_angles: tuple = ()
    initial_angular_velocities: tuple = ()

    def root_joint(self, beam: int):
        for j in self.joints:
            if (j.child if isinstance(j, Hinge) else j.beam) == beam:
                return j
        raise ValueError(f"beam {beam} has no joint holding its first end")

    def order(self) -> list[int]:
        """Beams ordered so that every parent comes before its children."""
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
