"""A rigid-bar run and a rigid-bar static solve: a System in, a RigidResult out."""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .chain import build_chain
from .dynamics import all_angles, angular_accelerations, load_factors, state_derivative
from .integration import REPORT_INTERVAL, integrate
from .options import RigidOptions
from .outputs import columns
from .statics import equilibrium_angles
from .system import System


@dataclass
class RigidResult:
    """A run's or a static solve's answer.

    Parameters
    ----------
    t : numpy.ndarray
        Output times (s); a static solve's step fractions 0, 1/load_steps, ..., 1.
    series : dict of str -> numpy.ndarray
        The columns of ``outputs.column_names`` at ``t`` (a static solve adds ``load_factor``).
    status : str
        "ok", or why the run ended early.
    t_fail : float or None
        Where the run ended early (s, or the step fraction of a static solve).
    validity : str
        "valid": a rigid bar has no validity limit of its own; a failed run says from when
        its answer is missing.
    violation : dict or None
        The same as data: {"t", "reason"} for a failed run, None otherwise.
    stats : dict
        wall_time, rhs_evaluations, steps, wall_per_simulated_second.
    metadata : dict
        The options as a dict, the probes, the model.
    """
    t: np.ndarray
    series: dict
    status: str = "ok"
    t_fail: float | None = None
    validity: str = "valid"
    violation: dict | None = None
    stats: dict = field(default_factory=dict)
    metadata: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """Whether the run or solve reached its end (``status == "ok"``)."""
        return self.status == "ok"


def _probes(probes) -> tuple:
    """The probes, midspan always among them, sorted, each a fraction of the length in [0, 1]."""
    chosen = tuple(sorted({0.5, *(float(p) for p in probes)}))
    if any(not 0.0 <= p <= 1.0 for p in chosen):
        raise ValueError(f"probes are fractions of a bar's length in [0, 1], not {list(chosen)}")
    return chosen


def _initial_free(system: System, chain, rates: bool = False) -> np.ndarray:
    given = system.initial_angular_velocities if rates else system.initial_angles
    values = tuple(given) or (0.0,) * chain.n
    if len(values) != chain.n:
        raise ValueError(f"initial_{'angular_velocities' if rates else 'angles'} has {len(values)} entries for "
                         f"{chain.n} bars")
    return np.array([float(values[b]) for b in chain.free])


def simulate(system: System, duration: float, output_interval: float, options: RigidOptions | None = None,
             probes=(0.5,), progress=None) -> RigidResult:
    """The motion of rigid bars from their initial angles and rates.

    Parameters
    ----------
    system : System
        The bars, joints, loads, gravity and initial state.
    duration : float
        Simulated time (s).
    output_interval : float
        The output grid t = k output_interval, k = 0, 1, ... up to ``duration`` (s).
    options : RigidOptions, optional
        The integrator and its tolerances; ``RigidOptions()`` when None.
    probes : sequence of float
        x / l of the sections whose moment is reported (0.5 always).
    progress : callable, optional
        progress(t, duration), every 0.05 s of simulated time and at the end; one that
        raises StopIteration stops the run: the result holds the samples up to that t,
        with status "stopped at t = ... s: stopped" and t_fail = t.

    Returns
    -------
    RigidResult
        The MODEL.md section 4 columns on the output grid (zero deformations, the moments the
        sections carry), the status, validity and statistics. A run the integrator cannot
        finish ends where it failed, with status "failed at t = ... s: <why>".

    Raises
    ------
    ValueError
        When duration or output_interval is not finite and positive, a probe is outside
        [0, 1], or the initial state has the wrong number of entries.
    """
    opts = options or RigidOptions()
    if not (duration > 0.0 and output_interval > 0.0 and np.isfinite(duration) and np.isfinite(output_interval)):
        raise ValueError(f"duration and output_interval must be finite and positive, not {duration!r} and "
                         f"{output_interval!r}")
    probes = _probes(probes)
    wall0 = time.perf_counter()
    chain = build_chain(system)
    nf = len(chain.free)
    y0 = np.concatenate([_initial_free(system, chain), _initial_free(system, chain, rates=True)])
    t_grid = np.arange(int(np.floor(duration / output_interval + 1e-9)) + 1) * output_interval
    if nf:
        run = integrate(state_derivative(chain), y0, duration, t_grid, opts.integrator, opts.rtol, opts.atol,
                        progress)
        ys, t_reached, how, steps, evaluations = run.y, run.t, run.status, run.steps, run.rhs_evaluations
    else:                              # every angle prescribed: nothing to integrate
        ys, t_reached, how, steps, evaluations = np.empty((len(t_grid), 0)), float(duration), "ok", 0, 0
        if progress is not None:
            for t in np.append(np.arange(REPORT_INTERVAL, duration, REPORT_INTERVAL), duration):
                try:
                    progress(float(t), duration)
                except StopIteration:
                    if t < duration:
                        t_reached, how = float(t), "stopped"
                        ys = ys[:int(np.searchsorted(t_grid, t, side="right"))]
                        break
    t = t_grid[:len(ys)]
    theta, omega, alpha_clamped = all_angles(chain, t, ys[:, :nf], ys[:, nf:])
    lam = load_factors(chain, t)
    alpha = angular_accelerations(chain, theta, omega, alpha_clamped, chain.gravity, lam)
    series = columns(chain, probes, theta, omega, alpha, chain.gravity, lam)
    wall = time.perf_counter() - wall0
    if how == "ok":
        status, t_fail, validity = "ok", None, "valid"
    elif how == "stopped":
        status, t_fail, validity = f"stopped at t = {t_reached:.6g} s: stopped", t_reached, "valid"
    else:
        status, t_fail = f"failed at t = {t_reached:.6g} s: {how}", t_reached
        validity = f"invalid from t = {t_reached:.6g} s: {how}"
    violation = {"t": float(t_reached), "reason": how} if how not in ("ok", "stopped") else None
    return RigidResult(
        t=t.copy(), series=series, status=status, t_fail=t_fail, validity=validity, violation=violation,
        stats={"wall_time": wall, "rhs_evaluations": evaluations, "steps": steps,
               "wall_per_simulated_second": wall / max(t_reached, 1e-300)},
        metadata={"model": "rigid", "options": opts.as_dict(), "probes": list(probes),
                  "coordinates": nf, "E_grav datum": "global origin",
                  "E_numerical": "not tracked (0): the explicit integrators have no designed dissipation"})


def solve_static(system: System, options: RigidOptions | None = None, load_steps: int = 20, probes=(0.5,),
                 progress=None) -> RigidResult:
    """Static equilibrium under gravity and the end loads, both scaled by a load factor 0 .. 1.

    The loads' ramps do not apply. A clamped bar holds its rotation history's angle at
    t = 0; a free angle takes its stable equilibrium nearest to its initial angle
    (``statics``), which does not depend on the load factor (gravity and loads grow
    together and a rigid bar does not deform); the moments grow with it. Step 0 (load
    factor 0) is the unloaded initial configuration.

    Parameters
    ----------
    system : System
        The bars, joints, loads, gravity and initial angles.
    options : RigidOptions, optional
        Recorded only: statics integrates nothing.
    load_steps : int
        Equal steps of the load factor.
    probes : sequence of float
        x / l of the sections whose moment is reported (0.5 always).
    progress : callable, optional
        progress(s, 1) after every step s; StopIteration stops the solve there, with status
        "stopped at t = s (step fraction): stopped" and t_fail = s.

    Returns
    -------
    RigidResult
        t holds the step fractions; the series add ``load_factor``.

    Raises
    ------
    ValueError
        When a free bar has no static equilibrium (statics.NoEquilibrium).
    """
    opts = options or RigidOptions()
    if isinstance(load_steps, bool) or not isinstance(load_steps, int) or load_steps < 1:
        raise ValueError(f"load_steps must be a whole number >= 1, not {load_steps!r}")
    probes = _probes(probes)
    wall0 = time.perf_counter()
    chain = build_chain(system)
    q0 = _initial_free(system, chain)
    q_eq = equilibrium_angles(chain, q0)
    fractions = np.arange(load_steps + 1) / load_steps
    status, t_fail = "ok", None
    if progress is not None:
        for k, s in enumerate(fractions[1:], start=1):
            try:
                progress(float(s), 1.0)
            except StopIteration:
                if k < load_steps:
                    status, t_fail = f"stopped at t = {s:.6g} (step fraction): stopped", float(s)
                    fractions = fractions[:k + 1]
                    break
    q = np.where(fractions[:, None] > 0.0, q_eq[None, :], q0[None, :])
    still = np.zeros_like(q)
    theta, omega, alpha_clamped = all_angles(chain, np.zeros(len(fractions)), q, still)
    omega[:] = 0.0
    alpha = np.zeros_like(theta)
    gravity = fractions[:, None] * chain.gravity
    lam = np.repeat(fractions[:, None], len(chain.load_beam), axis=1)
    series = columns(chain, probes, theta, omega, alpha, gravity, lam)
    series["load_factor"] = fractions.copy()
    wall = time.perf_counter() - wall0
    return RigidResult(
        t=fractions.copy(), series=series, status=status, t_fail=t_fail, validity="valid",
        stats={"wall_time": wall, "rhs_evaluations": 0, "steps": len(fractions) - 1,
               "wall_per_simulated_second": float("nan")},
        metadata={"model": "rigid", "analysis": "static", "abscissa": "load_factor", "options": opts.as_dict(),
                  "probes": list(probes), "coordinates": len(chain.free), "E_grav datum": "global origin"})
