"""Prescribed angle histories of clamped bars, as numpy functions of time.

One formula per kind (``system.RotationHistory`` documents them); ``t`` may be a float or
an array of times, and the three results have its shape.
"""
from __future__ import annotations

import numpy as np

KINDS = ("constant", "spin-up", "harmonic")


def prescribed_angle(kind: str, theta0: float, omega: float, ramp_time: float, amplitude: float,
                     frequency: float, t):
    """The angle, its rate and its acceleration of a rotation history at ``t``.

    Parameters
    ----------
    kind : {"constant", "spin-up", "harmonic"}
        The history's formula.
    theta0, omega, ramp_time, amplitude, frequency : float
        The history's parameters (see ``system.RotationHistory``).
    t : float or numpy.ndarray
        Times (s).

    Returns
    -------
    theta, theta_dot, theta_ddot : numpy.ndarray
        The angle (rad), rate (rad/s) and acceleration (rad/s^2), each of the shape of ``t``.

    Raises
    ------
    ValueError
        For a kind not known.
    """
    t = np.asarray(t, dtype=float)
    if kind == "spin-up":
        T = ramp_time
        a = 2.0 * np.pi / T
        during = t < T
        tr = np.where(during, t, T)            # the ramp's formulas, held at their end value after it
        theta = np.where(during, theta0 + omega / T * (0.5 * tr * tr - (1.0 - np.cos(a * tr)) / (a * a)),
                         theta0 + omega * (t - 0.5 * T))
        rate = np.where(during, omega / T * (tr - np.sin(a * tr) / a), omega)
        accel = np.where(during, omega / T * (1.0 - np.cos(a * tr)), 0.0)
        return theta, rate, accel
    if kind == "harmonic":
        a = 2.0 * np.pi * frequency
        s, c = np.sin(a * t), np.cos(a * t)
        return theta0 + amplitude * s, amplitude * a * c, -amplitude * a * a * s
    if kind == "constant":
        zero = np.zeros_like(t)
        return theta0 + zero, zero, zero.copy()
    raise ValueError(f"rotation kind {kind!r} is not known; choose one of {', '.join(KINDS)}")
