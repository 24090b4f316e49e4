"""What a modal run will cost, estimated before it runs: steps, right-hand sides and wall time.

A run's cost is its number of steps times what a step costs. The step is the tightest of three
limits:

- the stability of the explicit method on the imaginary axis at the stiffest frequency it
  integrates, ``|h omega| = STABILITY[integrator]`` (as the controllers run them, see
  ``integrators.py``); Radau has no such limit;
- the accuracy the tolerances ask for (``accuracy_step``): the system's vibrations (the modes of
  its linearised equations at the start, ``vibration``) have the amplitudes a sudden load gives
  them, and a method whose local error grows like h^q leaves an error of about
  ``ACCURACY * (h omega)^q`` of each per step, which its controller holds to atol and rtol in its
  root-mean-square norm over the state;
- the scene's ``max_step``.

The cost of a step is what its right-hand sides, its commit and the output samples cost on
*this* system, measured on the built model, not looked up by size, and through the kernels the
run itself calls, so that the estimate loads no compiled code the run would not load anyway (a
kernel called from Python is loaded from numba's cache at its first call in a process, 0.04 to
0.08 s each for the model's, measured here, besides numba's own start-up at the first). An explicit
method is timed by the run's own driver (``integrators.begin``, ``integrators.advance``) on the
estimate's copy of the model, at fixed steps (``_driver_costs``): a batch of accepted steps, a
batch of rejected ones and a step with output samples due. Radau steps in Python (scipy): its
right-hand side, commit and samples are timed as Radau calls them, through Python, and its own
machinery (Newton iterations, LU factorisations, step control) by stepping scipy's Radau on a
linear system of the same size.

The constants were fitted on the bundled scenes and the edge cases of the option tables;
``benchmarks/cost_estimate.py`` prints estimate against measurement for them. The aim is a
factor of 3, not a forecast. What the estimate cannot see coming: vibration that the run
excites later than its start (a prescribed motion that starts smoothly from rest, a load that
ramps: the estimate then falls back on the stability limit, or on the tolerances' limit for
the elasto-plastic beams' yield events, ``YIELD_AXIAL_VELOCITY``), and a run that fails early.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from .entry import commit, contiguous_rhs, sample
from .options import ModalOptions
from .outputs import row_width
from .system import Pin, System

# |h omega| on the imaginary axis at which each explicit method's controller settles when the
# stiffest frequency sets the step. RK4's stability boundary there is 2.83; DOPRI5's polynomial is
# weakly unstable beyond about 1 and its error estimate holds it there. Measured on the paper's
# single pendulum with dynamic axial modes: 2.74 to 2.83 for RK4, 1.07 to 1.13 for DOPRI5. omega is
# the system's stiffest frequency: the stiffest mode's own sqrt(K_ii / M_ii), or the stiffest of the
# coupled ones where higher (beam 2 of the double pendulum raises beam 1's third axial frequency
# from 4.08e4 to 4.75e4 rad/s).
STABILITY = {"rk4": 2.8, "dopri5": 1.1}
# right-hand sides per attempted step (the first-same-as-last stage is the next step's first)
STAGES = {"rk4": 4, "dopri5": 6}
# q: the local error that the method's error estimate measures grows like h^q
ERROR_POWER = {"rk4": 4, "dopri5": 5, "radau": 4}
# the error per step, as a multiple of (h omega)^q times the amplitude, that each controller
# settles at (fitted on the paper's single and double pendulums with quasi-static axial modes,
# 1 to 40 transverse modes, atol 1e-12 to 1e-4, rtol 1e-9 to 1e-4, both velocity_atol: the
# estimated steps are 0.74 to 1.13 of the measured ones for DOPRI5 and RK4, 0.87 to 1.35 for Radau)
ACCURACY = {"rk4": 0.02, "dopri5": 0.002, "radau": 0.012}
# rejected steps per accepted one: at the stability limit the controllers overshoot and retry
# (RK4 about 0.15, DOPRI5 0.25 to 0.3); where accuracy sets the step, fewer are rejected
REJECTED = {("rk4", "stability"): 0.15, ("dopri5", "stability"): 0.3,
            ("rk4", "accuracy"): 0.05, ("dopri5", "accuracy"): 0.08}
# the axial vibration, in m/s, that the fibre grid's yield events keep exciting in an elasto-plastic
# beam with dynamic axial modes: fitted on the paper's elasto-plastic pendulums with a uniform atol
# (RK4 and Radau then resolve it at h omega of about 0.8, where the scene's tolerances give 2.8);
# at a tenth and a hundredth of the yield stress the steps changed by less than a factor of 2
YIELD_AXIAL_VELOCITY = 4.5e-7
# a freely swinging frame: its typical angle (rad) and its typical rate as a fraction of
# sqrt(|g| E1 / J11), for the rtol share of the angle's and its rate's tolerance
SWING = 1.0
SWING_RATE = 0.5
FIRST_STEP = 1e-5          # s: the explicit driver's first step (or the output interval, if shorter)
GROWTH = 10.0              # the controllers grow a step at most tenfold
# Radau (scipy) per accepted step, measured on the paper's scenes: right-hand sides of its Newton
# iterations (elastic 7.3, elasto-plastic 6 to 9), and Jacobians (n + 1 right-hand sides each, by
# finite differences), which yield events make it recompute: 0.002 a step elastic, 0.03 to 0.4
RADAU_RHS_PER_STEP = 7.3
RADAU_JACOBIANS_PER_STEP = {False: 0.002, True: 0.2}
# scipy's Radau per step on the modal model, against the same on a linear system of its size: more
# Newton iterations, and the stepper's own Python per step (fitted on the paper's scenes: 2.0 to 2.3)
RADAU_MACHINERY = 2.0
# the timing batches of the explicit driver (_driver_costs): a fixed step short enough that its error
# is accepted at rtol = 1, atol = 1 and that the state hardly moves; the first step of the rejected
# batch, which every attempt then shrinks (by at most 5, or 10 where the error is not finite) while
# tolerances of REJECT_TOLERANCE reject it; and at most REJECTED_PER_CALL attempts per call, which
# keeps the last of them above the driver's round-off limit (1e-14 s)
TIMING_STEP = 1e-9
REJECT_STEP = 1e-6
REJECT_TOLERANCE = 1e-100
REJECTED_PER_CALL = 8
# simulate's build, against the estimate's own just before it: the second build of large arrays in a
# process is quicker (the memory is already the process's); measured 0.4 to 0.7 for builds above 0.1 s
REBUILD = 0.6


@dataclass(frozen=True)
class Mode:
    """One integrated mode: its beam, family, number within the family and frequency on a fixed frame.

    Parameters
    ----------
    beam : int
        The beam's index, from 0.
    family : {"axial", "transverse"}
        The mode's family.
    number : int
        Its number within the family, from 1.
    omega : float
        Its frequency sqrt(K_ii / M_ii) on a fixed frame (rad/s); for an augmented basis, the
        coordinate's frequency of the reduced (K, M) problem (``bases.coordinate_frequencies``).
    index : int
        Its coordinate in the first half of the integrated state.
    slot : int
        Its place in the beam's modal vector p (axial modes first).
    """
    beam: int
    family: str                # "axial" or "transverse"
    number: int
    omega: float               # rad/s
    index: int                 # its coordinate in the first half of the integrated state
    slot: int                  # its place in the beam's modal vector p (axial modes first)

    def describe(self) -> str:
        """The mode in words: "axial mode 3 of beam 1, omega = 4.08e+04 rad/s".

        Returns
        -------
        str
            Its family, number, beam (from 1) and frequency.
        """
        return f"{self.family} mode {self.number} of beam {self.beam + 1}, omega = {self.omega:.3g} rad/s"

    @property
    def option(self) -> str:
        """The option whose count adds this mode."""
        return f"{self.family}_modes"


@dataclass(frozen=True)
class CostEstimate:
    """A modal run's cost, estimated before it runs (``estimate``).

    Parameters
    ----------
    steps : int
        Accepted steps.
    rejected_steps : int
        Rejected steps allowed for (none where ``max_step`` sets the step).
    rhs_evaluations : int
        Right-hand-side evaluations: stages per attempted step, accepted and rejected, plus the
        first; for Radau, its Newton iterations' and its Jacobians'.
    seconds_per_rhs : float
        Wall time of one right-hand side of this system, in s. For the explicit methods, a rejected
        step's wall time in the run's driver divided by the right-hand sides it takes
        (``STAGES``): it includes the step's share of the stage combinations and of the error
        norm. Where no step could be rejected (a state whose error estimate is exactly zero), an
        accepted step's wall time divided by its right-hand sides, commit included. For Radau,
        one right-hand side called from Python as scipy calls it.
    seconds : float
        Estimated wall time of the run, in s: the right-hand sides, each accepted step's commit,
        the output samples, Radau's own machinery, and the model's set-up.
    limited_by : str
        What sets the step: ``"stability"``, ``"accuracy"`` or ``"max_step"``.
    stiffest : str
        The stiffest integrated mode, e.g. ``"axial mode 40 of beam 1, omega = 6.44e+05 rad/s"``.
    step : float
        The typical step, in s.
    integrator : str
        The integrator the estimate is for.
    stiffest_mode, limiting_mode : Mode or None
        The stiffest integrated mode, and the mode that sets the step (the stiffest one at the
        stability limit; the one with the largest share of the error where accuracy sets it).
    seconds_per_step : float
        Wall time of an accepted step besides its right-hand sides, in s: for the explicit
        methods, an accepted step's wall time in the driver less a rejected one's (its commit and
        the copy of its state; 0 where no step could be rejected, see ``seconds_per_rhs``); for
        Radau, its commit called from Python and scipy's work per step.
    seconds_per_sample : float
        Measured wall time of one output sample, in s (for the explicit methods, inside the
        driver, its dense output included).
    setup_seconds : float
        Building the model, in s (timed: the estimate builds it too). The estimate calls every
        compiled kernel the run calls, so the run that follows it in the same process loads
        none (``details["kernels_loaded"]``: what the estimate's first calls of them took).
    samples : int
        Output samples.
    took : float
        Wall time of the estimate itself, in s.
    details : dict, optional
        What the figures were made from: the step ``limits`` by name (s), ``omega_max`` and
        ``omega_stiffest_mode`` (rad/s), ``kernels_loaded`` (s), and the explicit driver's
        timings (``driver``) or Radau's Jacobian count (``jacobians``).
    """
    steps: int
    rejected_steps: int
    rhs_evaluations: int
    seconds_per_rhs: float
    seconds: float
    limited_by: str
    stiffest: str
    step: float
    integrator: str
    stiffest_mode: Mode | None = None
    limiting_mode: Mode | None = None
    seconds_per_step: float = 0.0
    seconds_per_sample: float = 0.0
    setup_seconds: float = 0.0
    samples: int = 0
    took: float = 0.0
    details: dict = field(default_factory=dict)

    @property
    def mode(self) -> Mode | None:
        """The mode that sets the step, else the stiffest one."""
        return self.limiting_mode or self.stiffest_mode

    def why(self) -> str:
        """What limits the step, e.g. "the stability of RK4 at axial mode 40 of beam 1, omega = ...".

        Returns
        -------
        str
            "max_step = ... s", or the limit and integrator with the mode that sets the step and,
            where the coupled frequency is above that mode's own, the coupled one.
        """
        name = "Radau" if self.integrator == "radau" else self.integrator.upper()
        if self.limited_by == "max_step":
            return f"max_step = {self.step:g} s"
        where = f"the {self.limited_by} of {name}"
        if not self.mode:
            return where
        coupled = self.details.get("omega_max", 0.0)
        # the step's frequency, where the system's coupling puts it above the mode's own
        extra = f" (coupled: {coupled:.3g} rad/s)" if self.limited_by == "stability" and \
            coupled > 1.001 * self.mode.omega else ""
        return f"{where} at {self.mode.describe()}{extra}"

    def describe(self) -> str:
        """One line: steps, wall time and what limits them.

        Returns
        -------
        str
            "estimated ... steps, about ... (limited by ...)".
        """
        return f"estimated {self.steps:.2g} steps, about {duration_text(self.seconds)} (limited by {self.why()})"

    def as_stats(self) -> dict:
        """The figures a result file keeps beside its measured ones.

        Returns
        -------
        dict
            estimated_wall_time (s), estimated_steps, estimated_rhs_evaluations,
            estimate_limited_by (``why``) and estimate_took (s).
        """
        return {"estimated_wall_time": float(self.seconds), "estimated_steps": int(self.steps),
                "estimated_rhs_evaluations": int(self.rhs_evaluations), "estimate_limited_by": self.why(),
                "estimate_took": float(self.took)}


def duration_text(seconds: float) -> str:
    """A wall time as people say it: 0.4 s, 40 s, 12 min, 3.2 h, 5.1 days.

    Parameters
    ----------
    seconds : float
        The wall time (s).

    Returns
    -------
    str
        Seconds below 2 min, minutes below 2 h, hours below 3 days, days beyond.
    """
    if seconds < 10:
        return f"{seconds:.2g} s"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 3 * 86400:
        return f"{seconds / 3600:.2g} h"
    return f"{seconds / 86400:.2g} days"


def integrated_modes(data, lay) -> list[Mode]:
    """Every mode the integrator integrates, with its frequency on a fixed frame.

    Quasi-static and rigid axial modes are not integrated. The frequency is sqrt(K_ii / M_ii)
    from the beam's stiffness K and modal mass W11 + W22, or for an augmented basis that of the
    reduced (K, M) problem (``bases.coordinate_frequencies``).

    Parameters
    ----------
    data : records.ModelData
        The model's records as ``model.build`` returns them (``Records.data``).
    lay : model.Layout
        Where each beam's coordinates sit.

    Returns
    -------
    list of Mode
        Beam by beam, each beam's modes in the order of its modal vector.
    """
    from .bases import coordinate_frequencies
    bd = data.beams
    out = []
    for b in range(bd.length.shape[0]):
        # an augmented basis's shapes are not modes: the frequencies of its reduced (K, M) problem
        omega = coordinate_frequencies(bd.K[b], bd.W_sum[b], lay.n_axial, lay.n_added > 0)
        for m, k in enumerate(bd.p_index[b]):
            if k >= lay.n_dyn:
                continue
            axial = m < lay.n_axial
            out.append(Mode(b, "axial" if axial else "transverse", m + 1 if axial else m - lay.n_axial + 1,
                            float(omega[m]), int(k), m))
    return out


def _timed(fn, *args) -> float:
    t0 = time.perf_counter()
    fn(*args)
    return time.perf_counter() - t0


def _driver_costs(ctx, driver, width: int, budget: float = 0.003) -> dict:
    """What the explicit driver's steps cost on this model, timed by the run's own driver
    (``integrators.advance``) on the estimate's copy of it: s per accepted step (its right-hand
    sides, stage combinations, error norm and commit), per rejected step (the same without the
    commit), per output sample (with its dense output), and the s its first call took.

    ``driver`` is (method, controller, controller state, solver state, stats) after
    ``integrators.begin``. Every batch is at fixed steps: TIMING_STEP with rtol = 1 and atol = 1,
    which accept every step, or from REJECT_STEP down with tolerances of REJECT_TOLERANCE, which
    reject every one; no output sample is due except in the samples' batch, one step with
    samples in it. Each is the fastest of a few calls of about ``budget`` s, less the call's own
    overhead (a call of no steps). The steps commit on the estimate's model, which is thrown
    away. ``rejected`` is None where no step could be rejected (an error estimate of exactly zero).
    """
    from . import integrators
    method, ctl, ctl_state, state, stats = driver
    n = state.y.shape[0]
    no_times, no_rows = np.empty(0), np.empty((0, width))
    accept, reject = np.ones(n), np.full(n, REJECT_TOLERANCE)

    def call(steps, h, rtol, atol, t_samples=no_times, rows=no_rows):
        """(s, [accepted, rejected] steps taken, samples taken) of one call of at most ``steps`` steps."""
        state.h[0] = h
        before = stats.copy()
        t0 = time.perf_counter()
        _, taken = integrators.advance(ctx, method, ctl, ctl_state, state, math.inf, math.inf, t_samples, 0, rows,
                                       rtol, atol, h, steps, stats)
        return time.perf_counter() - t0, stats[:2] - before[:2], taken

    first = call(0, TIMING_STEP, 1.0, accept)[0]     # loads the driver where this process has not called it
    overhead = min(call(0, TIMING_STEP, 1.0, accept)[0] for _ in range(5))

    def fastest(calls, *args, **kwargs):
        runs = [call(*args, **kwargs) for _ in range(calls)]
        return min(runs, key=lambda r: r[0])

    once = max(call(1, TIMING_STEP, 1.0, accept)[0] - overhead, 1e-7)
    calls = 3 if once < 10 * budget else 1
    steps = int(min(max(budget / once, 1), 1000))
    spent, taken, _ = fastest(calls, steps, TIMING_STEP, 1.0, accept)
    accepted = max(spent - overhead, 0.0) / max(int(taken.sum()), 1)
    attempts = int(min(max(budget / once, 1), REJECTED_PER_CALL))
    spent, taken, _ = fastest(max(calls, int(min(10 * budget / (attempts * once), 20))), attempts, REJECT_STEP,
                              REJECT_TOLERANCE, reject)
    rejected = max(spent - overhead, 0.0) / int(taken[1]) if taken[0] == 0 and taken[1] > 0 else None
    # samples due inside the next step, each at its own time: each solves its own state
    m = int(min(max(budget / (max(rejected or accepted, 1e-7) / 4), 2), 1000))
    rows = np.zeros((m, width))

    def with_samples():
        t = float(state.t[0])
        return call(1, TIMING_STEP, 1.0, accept, t + TIMING_STEP * np.arange(1, m + 1) / (m + 1), rows)
    runs = [with_samples() for _ in range(calls)]
    kept = [r for r in runs if r[2] == m and r[1][0] == 1]
    spent = min(r[0] for r in kept) if kept else math.nan
    per_sample = max(spent - overhead - accepted, 0.0) / m if kept else 0.0
    return {"accepted": accepted, "rejected": rejected, "sample": per_sample, "first_call": first,
            "overhead": overhead}


def _python_rhs_cost(ctx, y, calls: int = 5) -> tuple[float, float]:
    """A right-hand side as Radau calls it: from Python, into a new array (integrators.RadauStepper);
    and the s its first call with a strided state took. scipy's finite-difference Jacobian passes
    the columns of an array, which the run's right-hand side copies into one contiguous layout."""
    def fun(t, state):
        out = np.empty_like(state)
        contiguous_rhs(t, state, ctx, out)
        return out
    fun(0.0, y)
    columns = np.tile(y[:, None], (1, 2))
    strided = _timed(fun, 0.0, columns[:, 0])
    return min(_timed(fun, 0.0, y) for _ in range(calls)), strided


def _radau_step_cost(n: int, steps: int = 30) -> float:
    """scipy's Radau per step on this machine, besides the right-hand sides: stepped on n / 2
    undamped oscillators (its Newton iterations, LU factorisations and step control at this size)."""
    from scipy.integrate import Radau
    k = max(1, n // 2)
    omega = np.linspace(1.0, 10.0, k)
    calls = [0]

    def fun(t, y):
        calls[0] += 1
        out = np.empty(2 * k)
        out[:k] = y[k:]
        out[k:] = -omega**2 * y[:k]
        return out
    y0 = np.concatenate([np.ones(k), np.zeros(k)])
    solver = Radau(fun, 0.0, y0, t_bound=1e9, rtol=1e-7, atol=1e-9)
    for _ in range(3):
        solver.step()
    calls[0] = 0
    t0 = time.perf_counter()
    for _ in range(steps):
        solver.step()
    spent = time.perf_counter() - t0
    y = y0.copy()
    per_call = min(_timed(fun, 0.0, y) for _ in range(5))
    return max(spent - calls[0] * per_call, 0.0) / steps


def vibration(arrays, lay, modes, acc, yielding=()):
    """How the run's vibration sits in its state: its frequencies, amplitudes and nearest modes.

    The vibrations are the modes of the linearised system at the start, K phi = omega^2 M phi,
    with M the reduced mass matrix of the integrated coordinates there (``arrays.work.Mred``,
    left by a right-hand side at the initial state) and K the beams' modal stiffness; their rigid
    motions (omega = 0) are left out. A load that comes at once (a release, a start at speed)
    sets each vibrating about its static deflection with amplitude |eta''_k| / omega_k^2, where
    eta''_k is its share of the accelerations ``acc`` at the start. A vibration moves every
    coordinate its shape holds, not only its own mode's: through the mass matrix a transverse
    vibration also turns the frame, and the other modes of the beam with it. Where a beam's grid
    yields (``yielding``), its dynamic axial modes also vibrate with ``YIELD_AXIAL_VELOCITY``.

    Parameters
    ----------
    arrays : model.Records
        The model's records, their work record left by a right-hand side at the initial state.
    lay : model.Layout
        Where each beam's coordinates sit.
    modes : list of Mode
        The integrated modes (``integrated_modes``).
    acc : numpy.ndarray
        Shape (n_dyn,): the integrated coordinates' accelerations at the start; entries that
        are not finite count as zero.
    yielding : collection of int, optional
        The beams whose grid yields.

    Returns
    -------
    omega : numpy.ndarray
        Shape (m,): the vibrations' frequencies (rad/s).
    amplitude : numpy.ndarray
        Shape (n_dyn, m): every integrated coordinate's displacement amplitude in every vibration.
    made_of : list of Mode
        Per vibration, the mode nearest it in frequency.
    """
    nd = lay.n_dyn
    Mred = np.array(arrays.work.Mred[:nd, :nd])
    M = np.tril(Mred) + np.tril(Mred, -1).T
    K = np.zeros((nd, nd))
    bd = arrays.data.beams
    for b in range(bd.length.shape[0]):
        slots = [m for m, k in enumerate(bd.p_index[b]) if k < nd]
        idx = bd.p_index[b][slots]
        K[np.ix_(idx, idx)] = bd.K[b][np.ix_(slots, slots)]
    # K phi = omega^2 M phi through M's Cholesky factor (numpy's: no scipy to import for an estimate)
    L_inv = np.linalg.inv(np.linalg.cholesky(M))
    w2, v = np.linalg.eigh(L_inv @ K @ L_inv.T)
    phi = L_inv.T @ v                          # M-orthonormal
    elastic = w2 > 1e-9 * max(w2.max(), 1e-300)
    omega, phi = np.sqrt(w2[elastic]), phi[:, elastic]
    eta = np.abs(phi.T @ (M @ np.where(np.isfinite(acc), acc, 0.0))) / omega**2
    amplitude = np.abs(phi) * eta
    # a vibration is named after the mode nearest it in frequency (its shape spreads over the frame
    # angle and the low modes too, in a truncated basis the more so the higher it is)
    own = np.array([md.omega for md in modes])
    made_of = [modes[int(np.argmin(np.abs(np.log(own / w))))] for w in omega]
    extra = [md for md in modes if md.family == "axial" and md.beam in yielding]
    if extra:
        columns = np.zeros((nd, len(extra)))
        for c, md in enumerate(extra):
            columns[md.index, c] = YIELD_AXIAL_VELOCITY / md.omega
        omega = np.concatenate([omega, [md.omega for md in extra]])
        amplitude = np.hstack([amplitude, columns])
        made_of += extra
    return omega, amplitude, made_of


def accuracy_step(system: System, arrays, lay, modes, vibrations, opts: ModalOptions):
    """The step at which the error norm of the run's vibrations meets the tolerances.

    Parameters
    ----------
    system : System
        The system (its gravity and initial rates give the frame angles' typical rates).
    arrays : model.Records
        The model's records.
    lay : model.Layout
        Where each beam's coordinates sit.
    modes : list of Mode
        The integrated modes (``integrated_modes``).
    vibrations : tuple
        (omega, amplitude, made_of) as ``vibration`` returns them.
    opts : ModalOptions
        The integrator and its tolerances.

    Returns
    -------
    step : float
        The step (s), to 1e-4 relative; inf when nothing vibrates.
    mode : Mode or None
        The mode named for the vibration with the largest share of the error; None when nothing vibrates.

    Notes
    -----
    A method of error power q leaves an error of about ACCURACY (h omega_k)^q times each
    vibration's amplitude in each coordinate per step, and its controller keeps the root mean
    square over the state of error / (atol + rtol |y|) near one. |y| is the vibration's own
    amplitude for a modal coordinate, SWING for a free frame angle and SWING_RATE sqrt(|g| E1 / J11)
    (or the initial rate, if larger) for its rate; the velocities' atol follows
    ``velocity_atol``, the angles' is always the uniform atol.
    """
    omega, amplitude, made_of = vibrations
    if not len(omega) or not np.any(amplitude > 0.0):
        return math.inf, None
    nd = lay.n_dyn
    bd = arrays.data.beams
    g = float(np.hypot(*system.gravity))
    rates = system.initial_angular_velocities or (0.0,) * len(system.beams)
    typical, typical_rate = np.zeros(nd), np.zeros(nd)
    for b in range(len(system.beams)):
        k = bd.theta_index[b]
        if k >= 0:
            typical[k] = SWING
            typical_rate[k] = max(abs(rates[b]), SWING_RATE * math.sqrt(g * bd.E1[b] / bd.J11[b]))
    atol_v = np.full(nd, opts.atol)
    for md in modes:
        if opts.velocity_atol == "mode-frequency":
            atol_v[md.index] = opts.atol * md.omega
    A = amplitude.sum(axis=1)
    tol = opts.atol + opts.rtol * np.maximum(typical, A)
    tol_v = atol_v + opts.rtol * np.maximum(typical_rate, (amplitude * omega).sum(axis=1))
    # per vibration: sum over the coordinates of (amplitude / tolerance)^2, displacement and velocity
    weight = ((amplitude / tol[:, None]) ** 2).sum(axis=0) + ((amplitude * omega / tol_v[:, None]) ** 2).sum(axis=0)
    q, c = ERROR_POWER[opts.integrator], ACCURACY[opts.integrator]
    n_state = 2 * nd

    def shares(h):
        return weight * (c * (h * omega) ** q) ** 2

    lo, hi = 1e-15, 1e4                       # the squared norm grows like h^(2q): bisection on log h
    while hi / lo > 1.0001:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if shares(mid).sum() < n_state else (lo, mid)
    return lo, made_of[int(np.argmax(shares(lo)))]


def _steps_over(length: float, h: float) -> int:
    """Steps of size h over an interval, the last one stretched by up to 1 % to land on its end
    (``integrators._step_towards``)."""
    return max(1, math.ceil(length / h - 1.01 - 1e-9) + 1)


def _ramp(h: float, h0: float) -> int:
    """Steps spent growing from the first step h0 to h (at most tenfold a step)."""
    return 0 if h <= h0 else math.ceil(math.log(h / h0) / math.log(GROWTH) - 1e-9)


def _records_loaded() -> bool:
    from . import records
    return bool(records._as_structs.overloads)


def estimate(system: System, duration: float, output_interval: float, options: ModalOptions | None = None,
             probes=(0.5,), snapshot_times=()) -> CostEstimate:
    """Estimate what ``simulate`` with these arguments will cost, without running it.

    Parameters
    ----------
    system : System
        The beams, joints, loads and initial state.
    duration : float
        Simulated time, in s.
    output_interval : float
        Time between output samples, in s.
    options : ModalOptions, optional
        The model's options (default ``ModalOptions()``).
    probes : tuple of float, optional
        Probe points as fractions of the length, as ``simulate`` takes them.
    snapshot_times : sequence of float, optional
        The instants ``simulate`` lands on for pictures (each shortens a step).

    Returns
    -------
    CostEstimate
        Steps, right-hand sides, the measured cost of one, the wall time, and what limits the step.

    Notes
    -----
    The model is built as ``simulate`` builds it, and its kernels are timed on it for some
    hundredths of a second through the calls the run makes (for an explicit method, its driver,
    for a few microseconds of simulated time; for Radau, the right-hand side, commit and samples
    from Python), so that the estimate loads no compiled code that the run does not load too;
    nothing is integrated on the run's own model. The step is the tightest of the explicit
    method's stability at the system's stiffest frequency (``STABILITY``), the tolerances' accuracy
    (``accuracy_step``) and ``max_step``; steps are counted from the first step (``FIRST_STEP``)
    up, over each interval between the landings (the pictures' instants and the end), as the
    driver takes them, plus the rejected steps its controller is seen to take (``REJECTED``).
    With ``rtol = 1`` and a ``max_step`` below the first step, that is exactly the driver's count.
    Radau's steps come from the same accuracy model (fitted for it), its right-hand sides per step
    from its measured behaviour (``RADAU_*``), and its cost per step from scipy's Radau stepped on
    a linear system of the same size; the right-hand side is then timed as Radau calls it.
    """
    from . import integrators
    from .invariants import gauss_legendre
    from .model import build, initial_state

    began = time.perf_counter()
    opts = options or ModalOptions()
    probes = tuple(sorted(set((0.5,) + tuple(probes))))
    method = opts.integrator
    if not _records_loaded():
        # the first build of a process also loads the records' compiled constructor: paid here, on a
        # one-beam system, so that the build timed below costs what simulate's will
        build(System(beams=system.beams[:1], joints=(Pin(0),)), ModalOptions(axial="rigid", transverse_modes=1))
    if method == "radau":
        from scipy.integrate import Radau  # noqa: F401  (imported here, its import is no part of the run)
    gauss_legendre(opts.quadrature_points)     # kept by the build: simulate's finds it computed
    t0 = time.perf_counter()
    ctx, arrays, lay, _ = build(system, opts, probes)
    built = time.perf_counter() - t0
    y = initial_state(system, lay)
    row = np.zeros(row_width(len(system.beams), len(probes)))
    loads = time.perf_counter()
    commit(0.0, y, ctx)                        # the quasi-static axial state at rest, as simulate starts
    # the accelerations at the start (and the reduced mass matrix they leave in the work record), by the
    # call the run makes first: the driver's first slope, or a right-hand side from Python for Radau
    if method == "radau":
        acc = np.empty_like(y)
        contiguous_rhs(0.0, y, ctx, acc)
    else:
        *kit, state = integrators.explicit_integrator(method, 0.0, y, TIMING_STEP)
        driver = (*kit, state, np.zeros(3, np.int64))
        integrators.begin(ctx, state, driver[-1])
        acc = state.k[0].copy()
    loads = time.perf_counter() - loads
    acc = acc[lay.n_dyn:]

    modes = integrated_modes(arrays.data, lay)
    stiffest = max(modes, key=lambda md: md.omega, default=None)
    bd = arrays.data.beams
    yielding = {b for b in range(len(system.beams)) if bd.plastic[b]}
    vibrations = vibration(arrays, lay, modes, acc, yielding)     # before the timing moves the work record
    # the system's own stiffest frequency: a beam's modes on a fixed frame, or the coupled ones where
    # higher (the beam hinged to a tip raises its parent's axial frequencies, a free frame angle the
    # transverse ones)
    omega_max = max([stiffest.omega if stiffest else 0.0] + list(vibrations[0]))
    h_accuracy, limiting = accuracy_step(system, arrays, lay, modes, vibrations, opts)
    limits = {"accuracy": h_accuracy}
    if method in STABILITY and omega_max > 0.0:
        limits["stability"] = STABILITY[method] / omega_max
    if opts.max_step > 0.0:
        limits["max_step"] = opts.max_step
    limited_by = min(limits, key=limits.get)
    h = min(min(limits.values()), duration)
    if not math.isfinite(limits[limited_by]):
        limited_by = "accuracy"               # nothing limits the step: one step per landing
    at = limiting if limited_by == "accuracy" else stiffest if limited_by == "stability" else None

    landings = sorted({float(ts) for ts in snapshot_times if 0.0 < ts < duration} | {float(duration)})
    starts = [0.0] + landings[:-1]
    steps = sum(_steps_over(b - a, h) for a, b in zip(starts, landings))
    samples = int(math.floor(duration / output_interval + 1e-9)) + 1
    # the run calls the kernels the estimate calls (and has loaded): its set-up is its build
    setup = REBUILD * built
    details = {"limits": limits, "omega_max": omega_max, "omega_stiffest_mode": stiffest.omega if stiffest else 0.0}
    if method == "radau":
        n = 2 * lay.n_dyn
        rejected = 0                           # scipy's retries are inside its steps, and its counts
        per_rhs, first_strided = _python_rhs_cost(ctx, y)
        loads += first_strided
        # the stepper calls commit and sample from Python, like the right-hand side
        per_step = RADAU_MACHINERY * _radau_step_cost(n) + min(_timed(commit, 0.0, y, ctx) for _ in range(3))
        loads += _timed(sample, 0.0, y, ctx, row)          # its first call in the process
        per_sample = min(_timed(sample, 0.0, y, ctx, row) for _ in range(3))
        jacobians = 1 + round(steps * RADAU_JACOBIANS_PER_STEP[bool(yielding)])
        n_rhs = round(steps * RADAU_RHS_PER_STEP) + jacobians * (n + 1)
        details["jacobians"] = jacobians
    else:
        costs = _driver_costs(ctx, driver, row.shape[0])
        loads += costs["first_call"]
        # a rejected step is its right-hand sides (with their share of the stage combinations and the
        # error norm); an accepted one adds its commit. Without a rejected step to time, the accepted
        # step's whole cost is shared among its right-hand sides.
        attempt = costs["rejected"] if costs["rejected"] is not None else costs["accepted"]
        per_rhs = attempt / STAGES[method]
        per_step = max(costs["accepted"] - attempt, 0.0)
        per_sample = costs["sample"]
        details["driver"] = costs
        steps += _ramp(h, min(FIRST_STEP, output_interval))
        rejected = 0 if limited_by == "max_step" else round(steps * REJECTED[method, limited_by])
        n_rhs = (steps + rejected) * STAGES[method] + 1
    details["kernels_loaded"] = loads
    seconds = setup + n_rhs * per_rhs + steps * per_step + samples * per_sample
    return CostEstimate(steps=int(steps), rejected_steps=int(rejected), rhs_evaluations=int(n_rhs),
                        seconds_per_rhs=per_rhs, seconds=seconds, limited_by=limited_by,
                        stiffest=stiffest.describe() if stiffest else "", step=h, integrator=method,
                        stiffest_mode=stiffest, limiting_mode=at, seconds_per_step=per_step,
                        seconds_per_sample=per_sample, setup_seconds=setup, samples=samples,
                        took=time.perf_counter() - began, details=details)


@dataclass(frozen=True)
class Choice:
    """A cheaper set of options: the option changed, its new value, and that run's estimate.

    Parameters
    ----------
    key : str
        The option changed.
    value : object
        Its new value.
    estimate : CostEstimate
        The run's estimate with it.
    """
    key: str
    value: object
    estimate: CostEstimate

    def describe(self) -> str:
        """The choice in words, as a scene would write it: 'axial = "quasi-static" (about 4 s)'.

        Returns
        -------
        str
            The option, its value in TOML form and the estimated wall time.
        """
        value = f'"{self.value}"' if isinstance(self.value, str) else (
            f"[{', '.join(map(str, self.value))}]" if isinstance(self.value, tuple) else f"{self.value}")
        return f"{self.key} = {value} (about {duration_text(self.estimate.seconds)})"


def cheaper_choices(system: System, duration: float, output_interval: float, options: ModalOptions,
                    probes=(0.5,), snapshot_times=(), current: CostEstimate | None = None) -> list[Choice]:
    """What else the run could be asked to do, each estimated, cheapest first.

    The candidates are quasi-static axial modes, Radau, fewer modes of the family of the mode
    that sets the step, the paper's grid, fewer quadrature points and no max_step: those that
    apply, that the options allow together, and that the estimate finds cheaper.

    Parameters
    ----------
    system : System
        The system.
    duration : float
        Simulated time (s).
    output_interval : float
        Time between output samples (s).
    options : ModalOptions
        The run's options.
    probes : tuple of float, optional
        Probe points as fractions of the length.
    snapshot_times : sequence of float, optional
        The instants the run lands on for pictures.
    current : CostEstimate or None, optional
        The run's own estimate, if already made; made here otherwise.

    Returns
    -------
    list of Choice
        The cheaper choices, cheapest first; empty when none is cheaper.
    """
    current = current or estimate(system, duration, output_interval, options, probes, snapshot_times)
    mode = current.mode
    defaults = ModalOptions()
    wanted: list[tuple[str, object]] = []
    if options.axial == "dynamic":
        wanted.append(("axial", "quasi-static"))
    if options.integrator != "radau":
        wanted.append(("integrator", "radau"))
    if mode is not None:
        count = getattr(options, mode.option)
        if count > defaults.axial_modes:
            wanted.append((mode.option, defaults.axial_modes))
    if options.plasticity == "fibre-grid" and any(b.plastic for b in system.beams) and \
            options.grid[0] * options.grid[1] > defaults.grid[0] * defaults.grid[1]:
        wanted.append(("grid", defaults.grid))
    if options.stiffening == "full" and options.quadrature_points > defaults.quadrature_points:
        wanted.append(("quadrature_points", defaults.quadrature_points))
    if current.limited_by == "max_step":
        wanted.append(("max_step", 0.0))
    out = []
    for key, value in wanted:
        try:
            changed = replace(options, **{key: value})
        except ValueError:                    # OptionError: a combination the options do not allow
            continue
        est = estimate(system, duration, output_interval, changed, probes, snapshot_times)
        if est.seconds < current.seconds:
            out.append(Choice(key, value, est))
    return sorted(out, key=lambda c: c.estimate.seconds)


def responsible(current: CostEstimate, options: ModalOptions, choices: list[Choice]) -> tuple[str, object]:
    """The option that makes the run cost what it does.

    That is max_step where it sets the step; the grid or the quadrature points where cutting
    them back saves more than fewer modes would; otherwise the count of the family of the mode
    that sets the step.

    Parameters
    ----------
    current : CostEstimate
        The run's estimate.
    options : ModalOptions
        The run's options.
    choices : list of Choice
        The cheaper choices (``cheaper_choices``).

    Returns
    -------
    key : str
        The option's name.
    value : object
        Its value in ``options``.
    """
    if current.limited_by == "max_step":
        return "max_step", options.max_step
    by_key = {c.key: c for c in choices}
    mode_key = current.mode.option if current.mode else "transverse_modes"
    cost_keys = [k for k in ("grid", "quadrature_points") if k in by_key]
    if cost_keys:
        best = min(cost_keys, key=lambda k: by_key[k].estimate.seconds)
        if mode_key not in by_key or by_key[best].estimate.seconds < by_key[mode_key].estimate.seconds:
            return best, getattr(options, best)
    return mode_key, getattr(options, mode_key)
