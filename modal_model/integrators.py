"""Time integrators, kept apart from the equations they integrate.

The equations are three functions: ``rhs(t, y, ctx, out)``, ``commit(t, y, ctx)``
(called once per accepted step: this is where plastic history is committed) and
``sample(t, y, ctx, row)`` (called at every output time with the dense-output
state, before the step that contains it is committed).

- ``dopri5_advance``: Dormand-Prince 5(4) with Hairer's stabilised step-size
  controller and 4th-order dense output, compiled whole with numba so the cost per
  step is that of the right-hand side. It calls the three functions by name, as
  module globals: numba caches a compiled function on disk only when its callees
  are globals (a function passed as an argument is a run-time address), and the
  cache is what turns a 10-30 s compile into a 0.5 s load.
- ``rk4_advance``: classical Runge-Kutta 4 with an embedded third-order estimate from
  the first-same-as-last stage, so 4 right-hand sides per step instead of DOPRI5's 6.
  The point is stability, not accuracy: with dynamic axial modes (omega up to ~4e4
  rad/s) an explicit step is held at the stability limit on the imaginary axis, which
  is |h omega| = 2.83 for RK4 against about 1 for DOPRI5 as its controller runs it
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
import numpy as np
from numba import njit

from .equations import rhs
from .outputs import commit, sample

OK, STEP_TOO_SMALL, TOO_MANY_STEPS, NOT_FINITE = 0, 1, 2, 3
STATUS_TEXT = {
    OK: "ok",
    STEP_TOO_SMALL: "step size fell below the round-off limit",
    TOO_MANY_STEPS: "step count exceeded the limit",
    NOT_FINITE: "the right-hand side is not finite (singular mass matrix or blow-up)",
}

# Dormand & Prince (1980) coefficients; dense output of Hairer, Norsett & Wanner, DOPRI5.
C2, C3, C4, C5 = 1 / 5, 3 / 10, 4 / 5, 8 / 9
A21 = 1 / 5
A31, A32 = 3 / 40, 9 / 40
A41, A42, A43 = 44 / 45, -56 / 15, 32 / 9
A51, A52, A53, A54 = 19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729
A61, A62, A63, A64, A65 = 9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656
A71, A73, A74, A75, A76 = 35 / 384, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84
E1, E3, E4, E5, E6, E7 = 71 / 57600, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40
D1, D3, D4, D5 = -12715105075 / 11282082432, 87487479700 / 32700410799, -10690763975 / 1880347072, \
    701980252875 / 199316789632
D6, D7 = -1453857185 / 822651844, 69997945 / 29380423


@njit(cache=True)
def _step_towards(t, h, t_end, h_max):
    """The step to try from t, and whether it lands on t_end (stretched by up to 1% to do so)."""
    h = min(h, h_max)
    last = t + 1.01 * h >= t_end
    return (t_end - t if last else h), last


@njit(cache=True)
def _next_step_size(err, h, facold, rejected_before, beta, expo1, safe, facc1, facc2):
    """After an accepted step: Hairer's PI (Gustafsson) controller; no growth right after a rejection.
    Returns (h_next, facold for the next step)."""
    fac = max(facc2, min(facc1, err ** expo1 / facold ** beta / safe))
    h_next = h / fac
    if rejected_before:
        h_next = min(h_next, h)
    return h_next, max(err, 1e-4)


@njit(cache=True)
def _resume(ctx, t, y, k1, memory, start, t_samples, i_sample, rows, stats):
    """Where a driver's call begins: the samples due at t, and, on the first call, k1 = f(t, y) and
    the controller's memory. Returns (i_sample, the controller's last error ratio)."""
    while i_sample < t_samples.shape[0] and t_samples[i_sample] <= t:
        sample(t_samples[i_sample], y, ctx, rows[i_sample])
        i_sample += 1
    if start:
        rhs(t, y, ctx, k1)
        stats[2] += 1
        memory[0] = 1e-4
    return i_sample, memory[0]


@njit(cache=True)
def dopri5_advance(ctx, t, y, h, t_pause, t_end, k1, memory, start, t_samples, i_sample, rows,
                   rtol, atol, h_max, max_steps, stats):
    """Step from t until the first accepted step that reaches t_pause (y updated in place); only
    t_end is landed on exactly, so pausing (for progress) does not change the steps taken.
    Returns (status, t, h, i_sample).

    Carried from call to call: k1 = f(t, y) (first-same-as-last) and memory[0], the step-size
    controller's last error ratio; ``start``: initialise both.
    atol: one absolute tolerance per component of y. stats: [accepted, rejected, rhs evaluations]
    accumulated in place.
    """
    n = y.shape[0]
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    k5 = np.empty(n)
    k6 = np.empty(n)
    k7 = np.empty(n)
    yt = np.empty(n)
    ynew = np.empty(n)
    r1 = np.empty(n)
    r2 = np.empty(n)
    r3 = np.empty(n)
    r4 = np.empty(n)
    r5 = np.empty(n)
    ys = np.empty(n)
    beta, safe, facc1, facc2 = 0.04, 0.9, 5.0, 0.1
    expo1 = 0.2 - 0.75 * beta
    i_sample, facold = _resume(ctx, t, y, k1, memory, start, t_samples, i_sample, rows, stats)
    steps = 0
    reject = False
    while t < t_pause:
        if steps >= max_steps:
            return TOO_MANY_STEPS, t, h, i_sample
        h, last = _step_towards(t, h, t_end, h_max)
        if h <= 1e-14 * max(1.0, abs(t)):
            return STEP_TOO_SMALL, t, h, i_sample
        for i in range(n):
            yt[i] = y[i] + h * A21 * k1[i]
        rhs(t + C2 * h, yt, ctx, k2)
        for i in range(n):
            yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i])
        rhs(t + C3 * h, yt, ctx, k3)
        for i in range(n):
            yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i])
        rhs(t + C4 * h, yt, ctx, k4)
        for i in range(n):
            yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i])
        rhs(t + C5 * h, yt, ctx, k5)
        for i in range(n):
            yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i])
        rhs(t + h, yt, ctx, k6)
        for i in range(n):
            ynew[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i])
        rhs(t + h, ynew, ctx, k7)
        stats[2] += 6
        steps += 1
        err = 0.0
        for i in range(n):
            sk = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
            e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]) / sk
            err += e * e
        err = np.sqrt(err / n)
        if not np.isfinite(err):
            if h < 1e-12:
                return NOT_FINITE, t, h, i_sample
            h *= 0.1
            reject = True
            stats[1] += 1
            continue
        if err <= 1.0:
            hnew, facold = _next_step_size(err, h, facold, reject, beta, expo1, safe, facc1, facc2)
            memory[0] = facold
            reject = False
            t_new = t_end if last else t + h
            # dense output over [t, t + h], evaluated before the step's history is committed
            if i_sample < t_samples.shape[0] and t_samples[i_sample] <= t_new:
                for i in range(n):
                    ydiff = ynew[i] - y[i]
                    bspl = h * k1[i] - ydiff
                    r1[i] = y[i]
                    r2[i] = ydiff
                    r3[i] = bspl
                    r4[i] = ydiff - h * k7[i] - bspl
                    r5[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i])
                while i_sample < t_samples.shape[0] and t_samples[i_sample] <= t_new:
                    s = (t_samples[i_sample] - t) / h
                    s1 = 1.0 - s
                    for i in range(n):
                        ys[i] = r1[i] + s * (r2[i] + s1 * (r3[i] + s * (r4[i] + s1 * r5[i])))
                    sample(t_samples[i_sample], ys, ctx, rows[i_sample])
                    i_sample += 1
            commit(t_new, ynew, ctx)
            stats[0] += 1
            for i in range(n):
                y[i] = ynew[i]
                k1[i] = k7[i]
            t = t_new
            h = hnew
        else:
            h = h / min(facc1, err ** expo1 / safe)
            reject = True
            stats[1] += 1
    return OK, t, h, i_sample


# Embedded estimate of rk4_advance: y_hat = y + h (k1/6 + k2/3 + k3/3 + k5/6), k5 = f(t + h, y_new),
# satisfies the four order-3 conditions, so y_new - y_hat = h (k4 - k5) / 6 is the local error of
# a third-order method, O(h^4), and costs nothing: k5 is the next step's k1.
RK4_ERROR_WEIGHT = 1 / 6


@njit(cache=True)
def rk4_advance(ctx, t, y, h, t_pause, t_end, k1, memory, start, t_samples, i_sample, rows,
                rtol, atol, h_max, max_steps, stats):
    """Same contract as ``dopri5_advance``."""
    n = y.shape[0]
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    k5 = np.empty(n)
    yt = np.empty(n)
    ynew = np.empty(n)
    ys = np.empty(n)
    # PI controller in Hairer's parametrisation, exponent 1/4 for an O(h^4) estimate. A larger beta
    # rejects fewer steps at the stability limit (beta 0.04: 27 % of steps rejected, 0.08: 17 %), but it
    # also lowers the error the controller settles at, safe^(1 / (expo1 - beta)), which shrinks
    # accuracy-limited steps (beta 0.1: 22 % more steps in the elastic-plastic scenes).
    beta, safe, facc1, facc2 = 0.08, 0.9, 5.0, 0.1
    expo1 = 0.25 - 0.75 * beta
    i_sample, facold = _resume(ctx, t, y, k1, memory, start, t_samples, i_sample, rows, stats)
    steps = 0
    reject = False
    while t < t_pause:
        if steps >= max_steps:
            return TOO_MANY_STEPS, t, h, i_sample
        h, last = _step_towards(t, h, t_end, h_max)
        if h <= 1e-14 * max(1.0, abs(t)):
            return STEP_TOO_SMALL, t, h, i_sample
        half = 0.5 * h
        for i in range(n):
            yt[i] = y[i] + half * k1[i]
        rhs(t + half, yt, ctx, k2)
        for i in range(n):
            yt[i] = y[i] + half * k2[i]
        rhs(t + half, yt, ctx, k3)
        for i in range(n):
            yt[i] = y[i] + h * k3[i]
        rhs(t + h, yt, ctx, k4)
        for i in range(n):
            ynew[i] = y[i] + h * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) / 6.0
        rhs(t + h, ynew, ctx, k5)
        stats[2] += 4
        steps += 1
        err = 0.0
        for i in range(n):
            sk = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
            e = h * RK4_ERROR_WEIGHT * (k4[i] - k5[i]) / sk
            err += e * e
        err = np.sqrt(err / n)
        if not np.isfinite(err):
            if h < 1e-12:
                return NOT_FINITE, t, h, i_sample
            h *= 0.1
            reject = True
            stats[1] += 1
            continue
        if err <= 1.0:
            hnew, facold = _next_step_size(err, h, facold, reject, beta, expo1, safe, facc1, facc2)
            memory[0] = facold
            reject = False
            t_new = t_end if last else t + h
            # cubic Hermite dense output from the values and slopes (k1, k5) at both ends, evaluated
            # before the step's history is committed; its error h^4 |y''''| / 384 is of the order
            # of the local error the controller allows
            while i_sample < t_samples.shape[0] and t_samples[i_sample] <= t_new:
                s = (t_samples[i_sample] - t) / h
                s2 = s * s
                w_new = 3.0 * s2 - 2.0 * s2 * s
                w_k1 = h * (s - 2.0 * s2 + s2 * s)
                w_k5 = h * (s2 * s - s2)
                for i in range(n):
                    ys[i] = y[i] + w_new * (ynew[i] - y[i]) + w_k1 * k1[i] + w_k5 * k5[i]
                sample(t_samples[i_sample], ys, ctx, rows[i_sample])
                i_sample += 1
            commit(t_new, ynew, ctx)
            stats[0] += 1
            for i in range(n):
                y[i] = ynew[i]
                k1[i] = k5[i]
            t = t_new
            h = hnew
        else:
            h = h / min(facc1, err ** expo1 / safe)
            reject = True
            stats[1] += 1
    return OK, t, h, i_sample


class RadauStepper:
    """scipy's Radau IIA stepped one accepted step at a time, with the same callbacks."""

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
        s = self.solver
        while i_sample < len(t_samples) and t_samples[i_sample] <= s.t:
            self._sample(t_samples[i_sample], s.y.copy(), self._ctx, rows[i_sample])
            i_sample += 1
        steps = 0
        while s.t < t_stop:
            if steps >= max_steps:
                return TOO_MANY_STEPS, s.t, s.step_size or 0.0, i_sample
            t_old = s.t
            message = s.step()
            steps += 1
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
