"""Time integrators, kept apart from the equations they integrate.

The equations are three functions: ``rhs(t, y, ctx, out)``, ``commit(t, y, ctx)``
(called once per accepted step: this is where plastic history is committed) and
``sample(t, y, ctx, row)`` (called at every output time with the dense-output
state, before the step that contains it is committed).

- ``advance``: one compiled driver for every explicit Runge-Kutta method of
  ``tableaux.py`` (the method is data), with the step-size controller of
  ``step_control.py`` and the solver state of ``SolverState``. It calls the three
  functions by name, as module globals: numba caches a compiled function on disk only
  when its callees are globals (a function passed as an argument is a run-time
  address), and the cache is what turns a compile into a load.
  Methods: DOPRI5 (Dormand-Prince 5(4)) and RK4 (classical, with an embedded
  third-order estimate, 4 right-hand sides per step instead of DOPRI5's 6). RK4's point
  is stability, not accuracy: with dynamic axial modes (omega up to ~4e4 rad/s) an
  explicit step is held at the stability limit on the imaginary axis, which is
  |h omega| = 2.83 for RK4 against about 1 for DOPRI5 as its controller runs it
  (DOPRI5's polynomial is weakly unstable there, |R(1.5i)| = 1.003). RK4 damps the
  unresolved axial vibration (|R(2.5i)| = 0.51): numerical dissipation, not physics.
  Where the axial vibration is driven instead (yield events keep exciting it in the
  elastic-plastic scenes) it must be resolved to atol: in m/s with a uniform atol,
  which costs RK4 as many right-hand sides as it saves, or in amplitude with
  ``velocity_atol = "mode-frequency"``, which brings the step back to the stability
  limit (DOPRI5 may not take that option with dynamic axial modes: on its weakly
  unstable stretch of the axis the vibration would grow). With quasi-static axial
  modes nothing is stability-limited and DOPRI5 is the cheaper of the two.
- ``RadauStepper``: scipy's implicit Radau IIA (order 5), for stiff settings such as
  dynamic axial modes with large tolerances; one Python call per step, so it takes
  the three functions as arguments.
"""
from collections import namedtuple

import numpy as np
from numba import njit

from .equations import rhs
from .outputs import commit, sample
from .records import borrowed
from .step_control import after_accepted, after_rejected, controller_state, pi_controller
from .tableaux import METHODS

OK, STEP_TOO_SMALL, TOO_MANY_STEPS, NOT_FINITE = 0, 1, 2, 3
STATUS_TEXT = {
    OK: "ok",
    STEP_TOO_SMALL: "step size fell below the round-off limit",
    TOO_MANY_STEPS: "step count exceeded the limit",
    NOT_FINITE: "the right-hand side is not finite (singular mass matrix or blow-up)",
}

# PI controllers in Hairer's parametrisation. For RK4 a larger beta rejects fewer steps at the stability
# limit (beta 0.04: 27 % of steps rejected, 0.08: 17 %), but it also lowers the error the controller
# settles at, safe^(1 / (exponent - beta)), which shrinks accuracy-limited steps (beta 0.1: 22 % more
# steps in the elastic-plastic scenes).
CONTROLLERS = {"dopri5": pi_controller(error_order=4, beta=0.04), "rk4": pi_controller(error_order=3, beta=0.08)}

# t, h: the time reached and the next step to try; k[0] = f(t, y) (first-same-as-last)
SolverState = namedtuple("SolverState", ["t", "h", "y", "k", "y_stage", "y_new", "y_dense", "dense_weights", "error",
                                         "zeros"])
SolverState.__doc__ = """The explicit driver's state between calls, arrays that ``advance`` updates in place.

Parameters
----------
t : numpy.ndarray
    Shape (1,): the time reached (s).
h : numpy.ndarray
    Shape (1,): the next step to try (s).
y : numpy.ndarray
    Shape (n,): the state at ``t``, [dynamic coordinates, their rates].
k : numpy.ndarray
    Shape (stages, n): the stages' slopes; k[0] = f(t, y) (first-same-as-last).
y_stage : numpy.ndarray
    Shape (n,): a stage's state, scratch.
y_new : numpy.ndarray
    Shape (n,): the step's new state, scratch.
y_dense : numpy.ndarray
    Shape (n,): a dense-output state at an output time, scratch.
dense_weights : numpy.ndarray
    Shape (stages,): the dense-output weights of the slopes at one output time, scratch.
error : numpy.ndarray
    Shape (n,): the step's error estimate, scratch.
zeros : numpy.ndarray
    Shape (n,): zeros, the base the error row is combined on.
"""


def solver_state(method, t0: float, y0: np.ndarray, h0: float) -> SolverState:
    """A fresh solver state for a method, at the start of a run.

    Parameters
    ----------
    method : tableaux.RungeKutta
        The method, whose stage count sizes ``k``.
    t0 : float
        The start time (s).
    y0 : numpy.ndarray
        The initial state, shape (n,); copied.
    h0 : float
        The first step to try (s).

    Returns
    -------
    SolverState
        New arrays; the first slope k[0] is zero until ``begin`` evaluates it.
    """
    n, s = y0.shape[0], method.c.shape[0]
    return SolverState(np.array([t0]), np.array([h0]), y0.copy(), np.zeros((s, n)), np.zeros(n), np.zeros(n),
                       np.zeros(n), np.zeros(s), np.zeros(n), np.zeros(n))


def explicit_integrator(name: str, t0: float, y0: np.ndarray, h0: float):
    """Everything the explicit driver needs for a method, by its option name.

    Parameters
    ----------
    name : {"dopri5", "rk4"}
        The method's name (the ``integrator`` option).
    t0 : float
        The start time (s).
    y0 : numpy.ndarray
        The initial state, shape (n,).
    h0 : float
        The first step to try (s).

    Returns
    -------
    method : tableaux.RungeKutta
        The method's tableau.
    controller : step_control.PIController
        Its step-size controller (``CONTROLLERS``).
    controller_state : step_control.ControllerState
        A fresh state for the controller.
    state : SolverState
        A fresh solver state at (t0, y0).

    Raises
    ------
    KeyError
        When ``name`` is not one of ``tableaux.METHODS``.
    """
    method = METHODS[name]
    return method, CONTROLLERS[name], controller_state(), solver_state(method, t0, y0, h0)


@njit(cache=True)
def begin(ctx, state, stats):
    """The first slope, f(t0, y0)."""
    y, k = borrowed((state.y, state.k))      # typed as advance passes them: one compiled rhs for both
    rhs(state.t[0], y, ctx, k[0])
    stats[2] += 1


@njit(cache=True, inline="always")
def _step_towards(t, h, t_end, h_max):
    """The step to try from t, and whether it lands on t_end (stretched by up to 1% to do so)."""
    h = min(h, h_max)
    last = t + 1.01 * h >= t_end
    return (t_end - t if last else h), last


@njit(cache=True, inline="always")
def _combine(y, k, stages, weights, factor, divisor, h, out):
    """out = y + (h factor) (sum of weights k[stages], in the listed order) / divisor, component-wise,
    slope by slope over contiguous rows of k (a row has at least one slope)."""
    terms = 0
    while terms < stages.shape[0] and stages[terms] >= 0:
        terms += 1
    n = out.shape[0]
    last = terms - 1
    if last > 0:
        j, w = stages[0], weights[0]
        for m in range(n):
            out[m] = w * k[j, m]
        for q in range(1, last):
            j, w = stages[q], weights[q]
            for m in range(n):
                out[m] += w * k[j, m]
    hf = h * factor
    j, w = stages[last], weights[last]
    for m in range(n):                       # the branches are the same for every m: hoisted by LLVM
        acc = w * k[j, m] if last == 0 else out[m] + w * k[j, m]
        out[m] = y[m] + (hf * acc if divisor == 1.0 else hf * acc / divisor)    # x / 1 is x


@njit(cache=True)
def _sample_due(ctx, method, state, t, h, t_new, t_samples, i_sample, rows):
    """Dense output at the output times in (t, t_new], before the step is committed."""
    y, k, y_dense, weights, dense = borrowed((state.y, state.k, state.y_dense, state.dense_weights, method.dense))
    s, degree = dense.shape
    n = y.shape[0]
    while i_sample < t_samples.shape[0] and t_samples[i_sample] <= t_new:
        theta = (t_samples[i_sample] - t) / h
        for j in range(s):
            w = 0.0
            power = theta
            for p in range(degree):
                w += dense[j, p] * power
                power *= theta
            weights[j] = w
        for m in range(n):
            acc = 0.0
            for j in range(s):
                acc += weights[j] * k[j, m]
            y_dense[m] = y[m] + h * acc
        sample(t_samples[i_sample], y_dense, ctx, rows[i_sample])
        i_sample += 1
    return i_sample


@njit(cache=True)
def advance(ctx, method, ctl, ctl_state, state, t_pause, t_end, t_samples, i_sample, rows,
            rtol, atol, h_max, max_steps, stats):
    """Step until the first accepted step that reaches t_pause; only t_end is landed on exactly,
    so pausing (for progress) does not change the steps taken. Returns (status, i_sample).

    Samples the output times up to the time reached (``sample``), commits every accepted step
    (``commit``). atol: one absolute tolerance per component of y. stats: [accepted, rejected,
    rhs evaluations], accumulated in place. ``state`` and ``ctl_state`` carry everything from
    one call to the next.
    """
    # borrowed for the call: the stages' views of them then update no reference counts
    y, k, y_new, y_stage, error, zeros, atol = borrowed((state.y, state.k, state.y_new, state.y_stage, state.error,
                                                         state.zeros, atol))
    c, row_stages, row_weights, row_factor, row_divisor, error_stages, error_weights = borrowed((
        method.c, method.row_stages, method.row_weights, method.row_factor, method.row_divisor, method.error_stages,
        method.error_weights))
    error_factor, error_divisor = method.error_factor[0], method.error_divisor[0]
    n = y.shape[0]
    s = c.shape[0]
    last_stage = s - 1
    t, h = state.t[0], state.h[0]
    while i_sample < t_samples.shape[0] and t_samples[i_sample] <= t:
        sample(t_samples[i_sample], y, ctx, rows[i_sample])
        i_sample += 1
    steps = 0
    while t < t_pause:
        if steps >= max_steps:
            state.t[0], state.h[0] = t, h
            return TOO_MANY_STEPS, i_sample
        h, last = _step_towards(t, h, t_end, h_max)
        if h <= 1e-14 * max(1.0, abs(t)):
            state.t[0], state.h[0] = t, h
            return STEP_TOO_SMALL, i_sample
        for i in range(1, s):
            target = y_new if i == last_stage else y_stage
            _combine(y, k, row_stages[i], row_weights[i], row_factor[i], row_divisor[i], h, target)
            rhs(t + c[i] * h, target, ctx, k[i])
        stats[2] += s - 1
        steps += 1
        _combine(zeros, k, error_stages, error_weights, error_factor, error_divisor, h, error)
        err = 0.0
        for m in range(n):
            sk = atol[m] + rtol * max(abs(y[m]), abs(y_new[m]))
            e = error[m] / sk
            err += e * e
        err = np.sqrt(err / n)
        if not np.isfinite(err) and h < 1e-12:
            state.t[0], state.h[0] = t, h
            return NOT_FINITE, i_sample
        if not err <= 1.0:
            h = after_rejected(ctl, ctl_state, err, h)
            stats[1] += 1
            continue
        h_next = after_accepted(ctl, ctl_state, err, h)
        t_new = t_end if last else t + h
        if i_sample < t_samples.shape[0] and t_samples[i_sample] <= t_new:
            i_sample = _sample_due(ctx, method, state, t, h, t_new, t_samples, i_sample, rows)
        commit(t_new, y_new, ctx)
        stats[0] += 1
        for m in range(n):
            y[m] = y_new[m]
            k[0, m] = k[last_stage, m]
        t = t_new
        h = h_next
    state.t[0], state.h[0] = t, h
    return OK, i_sample


class RadauStepper:
    """Scipy's Radau IIA stepped one accepted step at a time, with the same callbacks.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, y, ctx, out)``: writes y' into ``out``.
    on_accept : callable
        ``on_accept(t, y, ctx)``: called once per accepted step (commits plastic history).
    on_sample : callable
        ``on_sample(t, y, ctx, row)``: writes the output row of the state y at time t.
    ctx : tuple
        The kernels' context, passed to all three.
    t : float
        The start time (s).
    y : numpy.ndarray
        The initial state, shape (n,); copied.
    t_end : float
        The end of the run (s), which scipy's solver does not step past.
    rtol : float
        The relative tolerance.
    atol : float or numpy.ndarray
        The absolute tolerance, one or one per component of y.
    h_max : float
        The largest step (s); infinite for none.
    """

    def __init__(self, rhs, on_accept, on_sample, ctx, t, y, t_end, rtol, atol, h_max):
        from scipy.integrate import Radau

        self._rhs, self._accept, self._sample, self._ctx = rhs, on_accept, on_sample, ctx
        self._buf = np.empty_like(y)
        self.n_rhs = 0

        def fun(time, state):
            out = np.empty_like(state)
            rhs(time, state, ctx, out)
            self.n_rhs += 1
            return out

        self.solver = Radau(fun, t, y.copy(), t_bound=t_end, rtol=rtol, atol=atol,
                            max_step=h_max if np.isfinite(h_max) else np.inf)

    def advance(self, t_stop, y, t_samples, i_sample, rows, stats, max_steps):
        """Step until the first accepted step that reaches ``t_stop``, sampling and committing on the way.

        Parameters
        ----------
        t_stop : float
            The time to reach (s); the step that passes it is taken whole.
        y : numpy.ndarray
            Shape (n,): receives the state reached.
        t_samples : numpy.ndarray
            The output times (s), increasing.
        i_sample : int
            The first output time not sampled yet.
        rows : numpy.ndarray
            Shape (len(t_samples), row width): the output rows, filled by ``on_sample`` from the
            solver's dense output.
        stats : numpy.ndarray
            [accepted, rejected, rhs evaluations], updated in place (scipy does not report its
            rejected steps: that entry is left alone).
        max_steps : int
            The most steps this call may take.

        Returns
        -------
        status : int
            ``OK``, ``TOO_MANY_STEPS``, ``STEP_TOO_SMALL`` or ``NOT_FINITE`` (``STATUS_TEXT``).
        t : float
            The time reached (s); for a right-hand side that is not finite, the last good one.
        h : float
            The next step scipy would try (s); 0 after a failure.
        i_sample : int
            The first output time not sampled yet.

        Raises
        ------
        ValueError
            A ValueError of scipy's other than a Jacobian that is not finite.
        """
        s = self.solver
        while i_sample < len(t_samples) and t_samples[i_sample] <= s.t:
            self._sample(t_samples[i_sample], s.y.copy(), self._ctx, rows[i_sample])
            i_sample += 1
        steps = 0
        while s.t < t_stop:
            if steps >= max_steps:
                stats[2] = self.n_rhs
                return TOO_MANY_STEPS, s.t, s.step_size or 0.0, i_sample
            t_old = s.t
            try:
                message = s.step()
            except (ValueError, np.linalg.LinAlgError) as e:
                # scipy's LU of a Jacobian that is not finite ("array must not contain infs or NaNs")
                if isinstance(e, ValueError) and "infs or NaNs" not in str(e):
                    raise
                stats[2] = self.n_rhs
                return NOT_FINITE, t_old, 0.0, i_sample
            steps += 1
            stats[2] = self.n_rhs
            if s.status == "failed":
                y[:] = s.y
                return STEP_TOO_SMALL if "small" in str(message) else NOT_FINITE, s.t, 0.0, i_sample
            if not np.all(np.isfinite(s.y)):
                return NOT_FINITE, t_old, 0.0, i_sample
            if i_sample < len(t_samples) and t_samples[i_sample] <= s.t:
                dense = s.dense_output()
                while i_sample < len(t_samples) and t_samples[i_sample] <= s.t:
                    self._sample(t_samples[i_sample], dense(t_samples[i_sample]), self._ctx, rows[i_sample])
                    i_sample += 1
            self._accept(s.t, s.y.copy(), self._ctx)
            stats[0] += 1
        stats[2] = self.n_rhs
        y[:] = s.y
        return OK, s.t, s.step_size, i_sample
