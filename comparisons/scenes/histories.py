"""Prescribed histories named in scene files, as plain Python callables for the models that take them."""
from __future__ import annotations

import math


def rotation_history(spec: dict):
    """The prescribed angle of a clamp's `rotation` table (docs/scenes.md) as a function of time.

    Parameters
    ----------
    spec : dict
        The checked table: ``kind`` ("constant", the default; "spin-up" with ``omega`` (rad/s)
        and ``ramp_time`` (s); or "harmonic" with ``amplitude`` (rad) and ``frequency`` (Hz)),
        and ``theta0``, the angle at t = 0 (rad, 0 by default).

    Returns
    -------
    callable
        ``theta(t) -> (theta, theta', theta'')``: the angle (rad), its rate (rad/s) and its
        acceleration (rad/s^2) at time t (s). A spin-up's rate rises smoothly from 0 to omega
        over ramp_time, then stays constant.
    """
    kind = spec.get("kind", "constant")
    theta0 = spec.get("theta0", 0.0)
    if kind == "spin-up":
        omega, T = spec["omega"], spec["ramp_time"]
        a = 2.0 * math.pi / T

        def spin_up(t):
            if t < T:
                return (theta0 + omega / T * (0.5 * t * t + (math.cos(a * t) - 1.0) / (a * a)),
                        omega / T * (t - math.sin(a * t) / a), omega / T * (1.0 - math.cos(a * t)))
            return theta0 + omega * (t - 0.5 * T), omega, 0.0
        return spin_up
    if kind == "harmonic":
        amp, w = spec["amplitude"], 2.0 * math.pi * spec["frequency"]
        return lambda t: (theta0 + amp * math.sin(w * t), amp * w * math.cos(w * t), -amp * w * w * math.sin(w * t))
    return lambda t: (theta0, 0.0, 0.0)
