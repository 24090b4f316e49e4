"""Stepping scipy's integrators with dense output on a fixed output grid.

This is the loop of ``scipy.integrate.solve_ivp`` with ``t_eval`` (the same solver object,
the same steps, each step's interpolant sampled at the grid times it covers), written out
so that a caller can be told of the progress between steps and can stop the run there.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import DOP853, RK45, Radau

METHODS = {"DOP853": DOP853, "RK45": RK45, "Radau": Radau}
REPORT_INTERVAL = 0.05          # simulated seconds between progress reports


@dataclass
class Integration:
    """What a run reached.

    Parameters
    ----------
    y : numpy.ndarray, shape (N, len(y0))
        The state at the first N grid times (all of them unless the run ended early).
    t : float
        The time reached.
    status : str
        "ok", "stopped" (by the progress callback) or the failure's text.
    steps, rhs_evaluations : int
        The integrator's accepted steps and its evaluations of the right-hand side.
    """
    y: np.ndarray
    t: float
    status: str
    steps: int
    rhs_evaluations: int


def integrate(f, y0, duration: float, t_grid, method: str, rtol: float, atol: float, progress=None) -> Integration:
    """Integrate y' = f(t, y) from 0 to ``duration`` and sample y at ``t_grid``.

    Parameters
    ----------
    f : callable
        f(t, y) -> y'.
    y0 : numpy.ndarray
        The state at t = 0.
    duration : float
        The end time (s).
    t_grid : numpy.ndarray
        Increasing output times from 0; the last may exceed ``duration`` by round-off.
    method : {"DOP853", "RK45", "Radau"}
        scipy.integrate's method.
    rtol, atol : float
        The integrator's relative and absolute error tolerances.
    progress : callable, optional
        progress(t, duration), called every ``REPORT_INTERVAL`` of simulated time and at the
        end; raising StopIteration stops the run (at the end it changes nothing).

    Returns
    -------
    Integration
        The state at the grid times reached, the time reached, how the run ended and its counts.
    """
    n_grid = len(t_grid)
    ys = np.empty((n_grid, len(y0)))
    ys[0] = y0
    taken = 1
    solver = METHODS[method](f, 0.0, np.array(y0, dtype=float), duration, rtol=rtol, atol=atol)
    status, steps = "ok", 0
    next_report = REPORT_INTERVAL
    while solver.status == "running":
        message = solver.step()
        if solver.status == "failed":
            status = str(message)
            break
        steps += 1
        if not np.all(np.isfinite(solver.y)):
            status = "the state is not finite"
            break
        t = solver.t
        end = n_grid if solver.status == "finished" else int(np.searchsorted(t_grid, t, side="right"))
        if end > taken:
            ys[taken:end] = solver.dense_output()(t_grid[taken:end]).T
            taken = end
        if progress is not None and (t >= next_report or solver.status == "finished"):
            next_report = (np.floor(t / REPORT_INTERVAL) + 1) * REPORT_INTERVAL
            try:
                progress(t, duration)
            except StopIteration:
                if solver.status != "finished":
                    status = "stopped"
                    break
    return Integration(ys[:taken], float(solver.t), status, steps, int(solver.nfev))
