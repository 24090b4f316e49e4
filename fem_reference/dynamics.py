"""simulate(): generalised-alpha with Newton, step cuts, outputs and energies."""
from __future__ import annotations

import time

import numpy as np

from .api import FEOptions, FEResult, SimulationError, System
from .validity import conserves_energy, first_violation, first_violation_record
from .assembly import Model
from .banded import band_solve
from .energy import energy_series
from .problem import beam_residual
from .integrator import (AlphaParameters, NewtonSettings, State, StepLoads, counters as new_counters,
                         integrate_steps, newton_work)
from .outputs import beam_columns, column_names, make_probe_data, normalise_probes, record_outputs
from .pacing import Pacer, Reports, timed

BLOCK = 2000       # steps of a block: each step's time is counted from its block's start


class BeamProblem:
    """Loads, prescribed motion and the compiled residual of the beam model.

    Parameters
    ----------
    model : Model
        The assembled discrete model (``assembly.Model``).
    probe_data : object
        The output recorder's buffers (``outputs.make_probe_data``).
    """

    def __init__(self, model: Model, probe_data):
        self.model = model
        self.free = model.free
        self.pdata = (model.element_data(), model.idata, probe_data)
        self._t_ext = None
        self._f_ext = None
        # force scale for the residual test: the weight of the heaviest node, or the loads
        scale = float(np.max(np.abs(model.gravity_force)))
        for _, pat in model.load_patterns:
            scale = max(scale, float(np.max(np.abs(pat))))
        self.scale = scale if scale > 0 else 1.0

    def f_ext(self, t):
        """Nodal end loads at t (gravity is in the residual, consistent with the element).

        Parameters
        ----------
        t : float
            Time (s); the last one asked for is cached.

        Returns
        -------
        ndarray, shape (ndof,)
            The end loads' nodal forces (N) and moments (N m), their ramps applied.
        """
        if t != self._t_ext:
            self._f_ext = self.model.external_force(t, gravity_factor=0.0)
            self._t_ext = t
        return self._f_ext

    def impose(self, t, q, v, qdd):
        """Set the clamped rotation DOFs to their prescribed angle, rate and acceleration at `t`, in place.

        Parameters
        ----------
        t : float
            Time (s).
        q, v, qdd : ndarray, shape (ndof,)
            Positions (m, rad), rates and accelerations, written at the prescribed DOFs.
        """
        for dof, th, dth, ddth in self.model.prescribed_motion(t):
            q[dof], v[dof], qdd[dof] = th, dth, ddth

    def full_residual(self, q, v, qdd, t):
        """The equations' residual at every DOF: inertia - gravity + internal force - end loads.

        Parameters
        ----------
        q, v, qdd : ndarray, shape (ndof,)
            Positions (m, rad), rates (m/s, rad/s) and accelerations (m/s^2, rad/s^2).
        t : float
            Time (s), for the end loads.

        Returns
        -------
        ndarray, shape (ndof,)
            The residual (N, N m); at the fixed DOFs, the reactions.
        """
        f = np.zeros_like(q)
        beam_residual(self.pdata, q, v, qdd, 0.0, True, f, self.model.band)
        return f - self.f_ext(t)


def initial_acceleration(problem, q, v, t):
    """The consistent initial acceleration a0 = M^-1 (F_ext - F_int - velocity terms).

    Parameters
    ----------
    problem : BeamProblem
        The problem.
    q, v : ndarray, shape (ndof,)
        The initial positions (m, rad) and rates (m/s, rad/s); the prescribed DOFs of ``q`` and
        ``v`` are set from their history.
    t : float
        The initial time (s).

    Returns
    -------
    ndarray, shape (ndof,)
        The accelerations: solved at the free DOFs, prescribed at the clamped ones, 0 elsewhere.

    Raises
    ------
    ValueError
        When the mass matrix is singular.
    """
    m = problem.model
    qdd = np.zeros_like(q)
    problem.impose(t, q, v, qdd)
    f = np.zeros_like(q)
    m.band[:] = 0.0
    beam_residual(problem.pdata, q, v, qdd, 0.0, True, f, m.band)
    rhs = (problem.f_ext(t) - f)[problem.free]
    if not band_solve(m.band, m.bw, rhs):
        raise ValueError("singular mass matrix")
    qdd[problem.free] = rhs
    return qdd


def simulate(system: System, duration: float, output_interval: float, options: FEOptions = None,
             progress=None, raise_on_failure: bool = False, probes=(0.5,)) -> FEResult:
    """Time history of the system from its rigid initial state.

    Steps of options.dt run in compiled chunks that also record the outputs every
    output_interval (rounded to whole steps). A step whose Newton iteration fails is
    retried as 2, 4, ... sub-steps (up to max_step_cuts halvings). A failure that
    persists ends the run: the result keeps everything up to the last converged
    step and its status says when and why (raise_on_failure=True raises
    SimulationError carrying that result as .result instead).

    progress(t, t_end) is called after every block of steps (``BLOCK`` steps, or one output
    interval if longer) and, within a block, after any compiled call that ends a quarter second
    or more after the last report: the calls are sized by their measured cost per step
    (``pacing``), so that one comes back to Python within about a quarter second however costly
    its steps (a step's time is counted from its block's start, so the calls change nothing in
    the answer). One that raises StopIteration (scipy.optimize's convention for a callback that
    ends a minimisation) stops the run there: the result holds everything up to that t, as for a
    failure, with status "stopped at t = ... s by the caller" and t_fail = t (raise_on_failure
    does not raise for it). Raised at the end of the run, it changes nothing.

    A run that fails has a validity that says so, "invalid from t = ... s: <the reason>", unless
    one of the stated limits (validity.py) was exceeded before, which its validity names instead.

    Parameters
    ----------
    system : System
        The beams, joints, loads, gravity and initial state.
    duration : float
        Simulated time (s), rounded to whole steps of ``options.dt``.
    output_interval : float
        Time between recorded samples (s), rounded to whole steps of ``options.dt``.
    options : FEOptions, optional
        Resolution and solver settings; ``FEOptions()`` when None.
    progress : callable, optional
        ``progress(t, t_end)`` with the simulated time reached and the run's end (s), as above.
    raise_on_failure : bool, optional
        Raise SimulationError when Newton fails for good instead of returning the partial result.
    probes : sequence of float, optional
        Positions along each beam, as fractions of its length, where w, M and the probe-fibre
        plastic strains are recorded; 0.5 is always recorded under the MODEL.md names, others
        as ``w_at_x_i``, ``M_at_x_i``, ...

    Returns
    -------
    FEResult
        The series at every output time, the solver's statistics, the snapshots (with
        ``options.keep_snapshots``), the status and the validity.

    Raises
    ------
    SimulationError
        With ``raise_on_failure``, when a step fails after every halving; ``.result`` holds the
        partial result.
    """
    options = options or FEOptions()
    wall0 = time.perf_counter()
    model = Model(system, options)
    params = AlphaParameters.from_rho_inf(options.rho_inf)
    nb = len(system.beams)
    dt = float(options.dt)
    n_steps = max(1, int(round(duration / dt)))
    stride = max(1, int(round(output_interval / dt)))
    n_out = n_steps // stride + 3
    probe_x = normalise_probes(probes)
    probes = make_probe_data(model, n_out, options.keep_snapshots, probe_x)
    problem = BeamProblem(model, probes)
    length_scale = max(b.length for b in system.beams)
    scheme = params.scheme()
    newton = NewtonSettings(options.newton_atol + options.newton_rtol * problem.scale,
                            options.newton_dtol * length_scale, int(options.max_newton))

    q = model.q0.copy()
    v = model.v0.copy()
    qdd = initial_acceleration(problem, q, v, 0.0)
    a = qdd.copy()
    f_res = problem.full_residual(q, v, qdd, 0.0) + problem.f_ext(0.0)
    model.evaluate(q, want_tangent=False)       # section buffers of the t = 0 state

    presc_dofs = np.array([dof for dof, _ in model.prescribed], dtype=np.int64)
    patterns = np.array([pat for _, pat in model.load_patterns]).reshape(-1, model.ndof)
    f_ext_base = np.zeros(model.ndof)
    current = State(q, v, qdd, a)
    trial = State(np.empty_like(q), np.empty_like(v), np.empty_like(qdd), np.empty_like(a))
    work = newton_work(model.band, model.ndof, model.free.size)
    work.f_res[:] = f_res
    work.power_prev[:] = problem.f_ext(0.0)
    work.power_prev[presc_dofs] = f_res[presc_dofs]
    counters = new_counters()

    def step_inputs(t_ends):
        factors = np.array([[load.factor(t) for load, _ in model.load_patterns] for t in t_ends])
        factors = factors.reshape(len(t_ends), len(model.load_patterns))
        presc = np.zeros((len(t_ends), 3, presc_dofs.size))
        if presc_dofs.size:
            for s_, t in enumerate(t_ends):
                for k, (_, th, dth, ddth) in enumerate(model.prescribed_motion(t)):
                    presc[s_, :, k] = th, dth, ddth
        return factors, presc

    pacer = Pacer(BLOCK) if progress is not None else None
    reports = Reports()

    def run(t_start, h, count, record_every, step_offset):
        """Steps 0, ..., count - 1 of size h of a block that starts at t_start, in compiled calls
        sized by the pacer (one without a progress callback), with a report between them when due.
        Returns the steps completed (< count when Newton failed); raises _Stopped when a report
        stops the run."""
        done = 0
        while done < count:
            n = count - done if pacer is None else pacer.steps(count - done)
            t_ends = t_start + h * np.arange(done + 1, done + n + 1)
            factors, presc = step_inputs(t_ends)
            loads = StepLoads(f_ext_base, patterns, factors, presc_dofs, presc)
            completed, seconds = timed(integrate_steps, problem.pdata, model.free, scheme, newton, current, trial,
                                       loads, t_start, h, done, n, record_every, step_offset, work, counters)
            if pacer is not None:
                pacer.took(completed + (completed < n), seconds)     # a failed step costs its attempts too
            done += completed
            if completed < n:
                break
            if done < count and progress is not None and reports.due():
                try:
                    progress(t_start + done * h, n_steps * dt)
                except StopIteration:
                    raise _Stopped(done, t_start + done * h) from None
                finally:
                    reports.made()
        return done

    def record(t):
        record_outputs(problem.pdata, q, v, qdd, t, counters.external_work[0])

    record(0.0)
    stats = {"step_cuts": 0, "rejected_steps": 0}
    status, t_fail = "ok", None
    failed = False
    n_done = 0                       # steps of size dt completed
    t_now = 0.0
    block = max(stride, (BLOCK // stride) * stride)
    stopped = False
    while n_done < n_steps:
        chunk = min(block, n_steps - n_done)
        try:
            done = run(n_done * dt, dt, chunk, stride, n_done)
        except _Stopped as e:
            n_done += e.steps
            t_now = n_done * dt
            stopped = True
            break
        n_done += done
        t_now = n_done * dt
        if done < chunk:
            stats["rejected_steps"] += 1
            try:
                ok = _retry_with_cuts(run, n_done, dt, options.max_step_cuts, stats)
            except _Stopped as e:
                t_now = e.time
                stopped = True
                break
            if ok is not True:
                t_now = ok
                status = (f"failed at t = {t_now:.6g} s: Newton did not converge after "
                          f"{options.max_step_cuts} step halvings (last residual {counters.last_residual[0]:.3e})")
                t_fail = t_now
                failed = True
                break
            n_done += 1
            t_now = n_done * dt
            if n_done % stride == 0:
                record(t_now)
        # after every block as well as when due within one
        if progress is not None and n_done < n_steps:
            try:
                progress(t_now, n_steps * dt)
            except StopIteration:
                stopped = True
                break
            finally:
                reports.made()
    if stopped:
        status, t_fail = f"stopped at t = {t_now:.6g} s by the caller", t_now
    if failed:
        # the failed attempt left its trial state in the section buffers: re-evaluate the
        # last converged state (from the committed history) before recording it
        model.evaluate(q, want_tangent=False)
    if failed or t_now != n_done * dt or n_done % stride != 0:
        record(t_now)        # the last converged state ends the series
    if progress is not None and status == "ok":
        try:
            progress(t_now, n_steps * dt)
        except StopIteration:
            pass             # nothing is left to stop
    wall = time.perf_counter() - wall0

    k = int(probes.count[0])
    rows = probes.rows[:k]
    names = column_names(nb, probe_x)
    n_beam_cols = beam_columns(len(probe_x)) * nb
    series = {name: rows[:, 1 + j].copy() for j, name in enumerate(names[:n_beam_cols])}
    c = 1 + n_beam_cols
    E_kin, V, E_el, E_pl, W_ext = (rows[:, c + i] for i in range(5))
    series.update(energy_series(E_kin, V, E_el, E_pl, W_ext))
    stats["steps"] = int(counters.steps[0])
    stats["newton_iterations"] = int(counters.newton_iterations[0])
    stats["max_newton_in_step"] = int(counters.max_newton_in_step[0])
    stats["wall_time"] = wall
    stats["simulated_time"] = t_now
    stats["wall_per_simulated_second"] = wall / t_now if t_now > 0 else float("nan")
    stats["newton_per_step"] = stats["newton_iterations"] / max(stats["steps"], 1)
    metadata = describe(model, options, params)
    metadata["probes"] = list(probe_x)
    snapshots = None
    if options.keep_snapshots:
        qs = probes.snap_q[:k]
        snapshots = {
            "t": rows[:, 0].copy(),
            "points": np.stack([qs[:, nd[:, :2]] for nd in model.node_dofs], axis=1),
            "node_rotations": np.stack([qs[:, nd[:, 2]] for nd in model.node_dofs], axis=1),
            "eps_p_sections": probes.snap_eps_max[:k].copy(),
            "eps_p_top_fibre": probes.snap_eps_top[:k].copy(),
            "eps_p_bot_fibre": probes.snap_eps_bot[:k].copy(),
            "cells": [np.column_stack((np.arange(model.n_el_beam), np.arange(1, model.n_el_beam + 1)))
                      for _ in range(nb)],
            "section_x": model.sec_x.copy(),
            "element_beam": model.elem_beam.copy(),
            "plastic": bool(np.any(model.elem_fibres)),
        }
    extra = {"W_ext": W_ext.copy(), "V_grav_absolute": V.copy()}
    conserving = conserves_energy(system, duration)
    judged = {**series, "W_ext": W_ext}
    validity = first_violation(rows[:, 0], judged, conserving)
    violation = first_violation_record(rows[:, 0], judged, conserving)
    if failed and validity == "valid":
        # a run that failed before any stated limit was exceeded: no valid answer beyond t_fail
        validity = f"invalid from t = {t_fail:.6g} s: {status.partition(': ')[2]}"
        violation = {"t": float(t_fail), "reason": status.partition(': ')[2]}
    metadata["validity"] = validity
    result = FEResult(t=rows[:, 0].copy(), series=series, stats=stats, status=status, t_fail=t_fail,
                      metadata=metadata, snapshots=snapshots, extra=extra, validity=validity, violation=violation)
    if failed and raise_on_failure:
        raise SimulationError(status, result)
    return result


class _Stopped(Exception):
    """A progress report stopped the run within a block, ``steps`` steps of it done, at ``time``."""

    def __init__(self, steps: int, time: float):
        super().__init__(steps, time)
        self.steps, self.time = steps, time


def _retry_with_cuts(run, n_done, dt, max_cuts, stats):
    """Covers the step [n_done dt, (n_done + 1) dt] with ever smaller sub-steps.
    Returns True, or the time reached when even dt / 2^max_cuts fails."""
    t_start = n_done * dt
    t_now = t_start
    t_end = t_start + dt
    for level in range(1, max_cuts + 1):
        stats["step_cuts"] += 1
        h = dt / 2 ** level
        pieces = int(round((t_end - t_now) / h))
        if pieces < 1:
            return True
        done = run(t_now, h, pieces, 0, 0)
        t_now += done * h
        if done == pieces:
            return True
        stats["rejected_steps"] += 1
    return t_now


def describe(model, options, params):
    """What a run computed and how, in words, for its metadata.

    Parameters
    ----------
    model : Model
        The assembled discrete model.
    options : FEOptions
        The run's options.
    params : AlphaParameters
        The generalised-alpha scheme's parameters.

    Returns
    -------
    dict
        formulation, section, section_points, mass, integrator, energy, elements_per_beam, dt
        and the convergence notes that apply to the system.
    """
    any_plastic = bool(np.any(model.elem_fibres))
    any_perfect = any(b.yield_stress is not None and b.hardening_modulus == 0.0 for b in model.system.beams)
    notes = ["Angles and deflections converge fast under mesh and step refinement; the midspan "
             "moment and the probe plastic strains converge slowly (about first order in dt at "
             "these resolutions) because the high bending modes excited by the sudden release carry "
             "them: FEOptions.reference_resolution() is within 1% of peak of a run with twice the "
             "elements and half the step for the paper's single pendulum."]
    if any_plastic and any_perfect and len(model.system.beams) > 1:
        notes.append("With perfect plasticity (H = 0) the plastic zone of the double pendulum's inner "
                     "beam near midspan does not converge under mesh refinement: the moment saturates at "
                     "the section's plastic moment, curvature concentrates in the elements there, and "
                     "successive refinements (10/20/40/80 elements) keep changing the midspan plastic "
                     "strain by about a quarter of its peak, while angles, deflections and moments "
                     "converge (their successive changes halve or better). A small hardening modulus "
                     "(Beam.hardening_modulus) regularises it.")
    elif any_plastic and not any_perfect:
        notes.append("Linear kinematic hardening (H > 0) regularises plastic hinges: plastic strains "
                     "converge under mesh refinement.")
    notes = " ".join(notes)
    return {
        "formulation": "planar corotational Euler-Bernoulli beam (Crisfield; Battini & Pacoste), "
                       "chord angle tracked incrementally, linear local element with Hermite curvature",
        "section": ("fibres: %d through the height (%s), return map of linear kinematic hardening"
                    % (options.fibre_layers, "2-point Gauss in %d layers" % (options.fibre_layers // 2)
                       if options.fibre_layers % 2 == 0 else "midpoint layers")) if any_plastic
                   else "closed-form elastic section (EA, EI)",
        "section_points": "%d Gauss-Lobatto points per element" % options.section_points,
        "mass": ("corotational consistent inertia (after Le, Battini & Hjiaj 2011): the element's "
                 "linear axial / cubic transverse field in the chord frame, exact d'Alembert force incl. "
                 "gyroscopic terms; rigid-body inertia exact, bending inertia cubic-consistent; gravity "
                 "consistent with the same field"
                 if options.mass == "consistent" else
                 "row-sum lumped translational mass and nodal weights in global coordinates (constant)")
                + (", plus lumped section rotary inertia rho I" if options.rotary_inertia
                   else "; no section rotary inertia (Euler-Bernoulli)"),
        "integrator": "generalised-alpha (Chung-Hulbert, Arnold-Bruls form), rho_inf = %g, "
                      "alpha_m = %.6g, alpha_f = %.6g, gamma = %.6g, beta = %.6g; a0 = M^-1 (F_ext - F_int)"
                      % (options.rho_inf, params.alpha_m, params.alpha_f, params.gamma, params.beta),
        "energy": "E_grav from the initial configuration; E_plastic = int sigma d eps_p so far; "
                  "E_numerical closes the balance with the work of end loads and clamp rotations",
        "elements_per_beam": options.elements_per_beam,
        "dt": options.dt,
        "convergence_notes": notes,
    }
