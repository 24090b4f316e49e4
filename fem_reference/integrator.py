"""Generalised-alpha time integration (Chung & Hulbert 1993) in the form of
Arnold & Bruls (2007): the equations of motion hold exactly at t_{n+1},

    M qdd_{n+1} + f_int(q_{n+1}) = f_ext(t_{n+1}),
    (1 - am) a_{n+1} + am a_n = (1 - af) qdd_{n+1} + af qdd_n,
    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1},
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1},

so outputs (moments, energies) are read at states that satisfy the equations
and the plastic history is committed from such a state. Second order for every
rho_inf in [0, 1]; rho_inf = 1 is the trapezoidal rule (no dissipation).

The integrator knows nothing of beams. It calls three compiled hooks of the
problem, bound by the import below (numba cannot cache functions that receive
other functions as arguments, and a cache miss costs ~20 s of compilation per
process): `residual(data, q, v, qdd, c, want_matrix, f, band)` writes f = inertia
+ internal - configuration-dependent loads (all DOFs) and, if asked, adds
M + c K over the free DOFs into a band matrix; `accept(data, q, v)` commits
history after a converged step; `record(data, q, v, qdd, t, work)` stores outputs.
The integrator subtracts the nodal loads and iterates Newton on the true acceleration. The matrix is formed and factored
at the first iteration of a step and reused while the residual falls at least
tenfold per iteration (it changes little within a step); otherwise it is rebuilt.
"""
from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass

import numpy as np
from numba import njit

from .banded import band_factor, band_substitute
from .outputs import record_outputs as record
from .problem import beam_accept as accept
from .problem import beam_residual as residual


@dataclass
class AlphaParameters:
    """The generalised-alpha scheme's parameters (Chung & Hulbert 1993).

    Parameters
    ----------
    alpha_m, alpha_f : float
        The weights of the previous step in the pseudo acceleration's recurrence.
    gamma, beta : float
        Newmark's parameters of the update of velocities and positions.
    """
    alpha_m: float
    alpha_f: float
    gamma: float
    beta: float

    @classmethod
    def from_rho_inf(cls, rho_inf: float) -> "AlphaParameters":
        """The second-order scheme of spectral radius `rho_inf` at infinite frequency.

        Parameters
        ----------
        rho_inf : float
            In [0, 1]: 1 dissipates nothing (the trapezoidal rule), 0 damps the highest
            frequencies out in one step.

        Returns
        -------
        AlphaParameters
            alpha_m = (2 rho - 1) / (rho + 1), alpha_f = rho / (rho + 1), gamma = 1/2 - alpha_m +
            alpha_f, beta = (gamma + 1/2)^2 / 4.

        Raises
        ------
        ValueError
            When rho_inf is outside [0, 1].
        """
        if not 0.0 <= rho_inf <= 1.0:
            raise ValueError("rho_inf must lie in [0, 1]")
        am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
        af = rho_inf / (rho_inf + 1.0)
        gamma = 0.5 - am + af
        beta = 0.25 * (gamma + 0.5) ** 2
        return cls(am, af, gamma, beta)

    def scheme(self) -> "Scheme":
        """The parameters as the compiled stepping takes them.

        Returns
        -------
        Scheme
            The same four numbers.
        """
        return Scheme(self.alpha_m, self.alpha_f, self.gamma, self.beta)


# the records of the compiled stepping: each a namedtuple of arrays or numbers, typed by dtypes and
# dimension counts alone, so one compile serves every element, fibre and beam count
Scheme = namedtuple("Scheme", ["alpha_m", "alpha_f", "gamma", "beta"])
NewtonSettings = namedtuple("NewtonSettings", ["residual_tol", "increment_tol", "max_iterations"])
# q, v, qdd (the true acceleration, which satisfies the equations of motion), a (the pseudo acceleration)
State = namedtuple("State", ["q", "v", "qdd", "a"])
# nodal loads base + sum factors[s, l] patterns[l] and the prescribed DOFs' values, rates and second
# rates prescribed[s, 0..2, k], at the end of each step s
StepLoads = namedtuple("StepLoads", ["base", "patterns", "factors", "prescribed_dofs", "prescribed"])
# band: the iteration matrix; f_res: the residual of all DOFs; rhs: the free DOFs' right-hand side;
# power_prev: the generalised forces doing external work at the current state
NewtonWork = namedtuple("NewtonWork", ["band", "f_res", "rhs", "f_ext", "power_new", "power_prev"])
Counters = namedtuple("Counters", ["steps", "newton_iterations", "max_newton_in_step", "external_work",
                                   "last_residual"])
Scheme.__doc__ = """The generalised-alpha parameters, as the compiled stepping reads them.

Parameters
----------
alpha_m, alpha_f, gamma, beta : float
    As in ``AlphaParameters``.
"""
NewtonSettings.__doc__ = """When a step's Newton iteration has converged, and when it gives up.

Parameters
----------
residual_tol : float
    Converged when the largest residual of the free DOFs is below it (N, N m).
increment_tol : float
    Converged when the correction asked for moves no DOF by more (m, rad).
max_iterations : int
    Iterations before the step counts as not converged.
"""
State.__doc__ = """The state of the stepping, every array over all DOFs.

Parameters
----------
q : ndarray, shape (ndof,)
    Node positions (m) and tangent angles (rad).
v : ndarray, shape (ndof,)
    Their rates (m/s, rad/s).
qdd : ndarray, shape (ndof,)
    The true acceleration, which satisfies the equations of motion (m/s^2, rad/s^2).
a : ndarray, shape (ndof,)
    The scheme's pseudo acceleration.
"""
StepLoads.__doc__ = """The loads and prescribed motion at the end of each step of a compiled call.

The nodal loads of step s are base + sum_l factors[s, l] patterns[l].

Parameters
----------
base : ndarray, shape (ndof,)
    The constant nodal loads (N, N m).
patterns : ndarray, shape (n_loads, ndof)
    Each end load's nodal pattern at full size.
factors : ndarray, shape (n_steps, n_loads)
    Each load's ramp factor at the end of each step.
prescribed_dofs : ndarray of int64, shape (k,)
    The clamped rotation DOFs.
prescribed : ndarray, shape (n_steps, 3, k)
    Their angle (rad), rate (rad/s) and acceleration (rad/s^2) at the end of each step.
"""
NewtonWork.__doc__ = """The Newton iteration's work arrays, kept between steps.

Parameters
----------
band : ndarray, shape (n_free, 2 bw + 1)
    The iteration matrix M + c K over the free DOFs, factored in place.
f_res : ndarray, shape (ndof,)
    The residual of all DOFs (N, N m).
rhs : ndarray, shape (n_free,)
    The free DOFs' right-hand side.
f_ext : ndarray, shape (ndof,)
    The nodal loads of the step.
power_new, power_prev : ndarray, shape (ndof,)
    The generalised forces doing external work at the step's end and at its start (loads at free
    DOFs, the residual force at prescribed ones), for the trapezoidal external work.
"""
Counters.__doc__ = """Counts of the compiled stepping, each a one-element array advanced in place.

Parameters
----------
steps : ndarray of int64, shape (1,)
    Steps completed.
newton_iterations : ndarray of int64, shape (1,)
    Newton iterations in all.
max_newton_in_step : ndarray of int64, shape (1,)
    The most iterations a converged step took.
external_work : ndarray, shape (1,)
    Work of the end loads and prescribed clamp rotations so far (J).
last_residual : ndarray, shape (1,)
    The residual norm of the last Newton iteration (N, N m).
"""


def counters() -> Counters:
    """Each counter a one-element array, advanced in place by the compiled stepping.

    Returns
    -------
    Counters
        All counters at zero.
    """
    return Counters(np.zeros(1, np.int64), np.zeros(1, np.int64), np.zeros(1, np.int64), np.zeros(1), np.zeros(1))


def newton_work(band, n_dof, n_free) -> NewtonWork:
    """The Newton iteration's work arrays, zeroed, around the model's band matrix.

    Parameters
    ----------
    band : ndarray, shape (n_free, 2 bw + 1)
        The band matrix to assemble and factor in.
    n_dof : int
        The number of DOFs.
    n_free : int
        The number of free DOFs.

    Returns
    -------
    NewtonWork
        The arrays.
    """
    return NewtonWork(band, np.zeros(n_dof), np.zeros(n_free), np.zeros(n_dof), np.zeros(n_dof), np.zeros(n_dof))


@njit(cache=True)
def newton_step(data, free, scheme, newton, h, start, end, f_ext, presc_dofs, presc_q, presc_v, presc_a, work):
    """One step of size h from the State ``start``, its result in the State ``end``.

    Converged when the residual is below newton.residual_tol, or when the correction
    the residual asks for moves no DOF by more than newton.increment_tol: the state
    just evaluated is then accepted as is, so the trial history left by the residual
    belongs to it. Returns (status, iterations, residual norm); status 1 ok, 0 no
    convergence, -1 singular matrix or non-finite residual.
    """
    q_n, v_n, qdd_n, a_n = start.q, start.v, start.qdd, start.a
    q, v, qdd, a = end.q, end.v, end.qdd, end.a
    am, af, gamma, beta = scheme.alpha_m, scheme.alpha_f, scheme.gamma, scheme.beta
    res_tol, dtol, max_newton = newton.residual_tol, newton.increment_tol, newton.max_iterations
    f_res, band, rhs = work.f_res, work.band, work.rhs
    bw = data[0].bw
    n = q_n.size
    nfree = free.size
    a_fac = (1.0 - af) / (1.0 - am)
    c = h * h * beta * a_fac
    for i in range(n):
        qdd[i] = qdd_n[i]
    rn = np.inf
    rn_prev = np.inf
    factored = False
    for it in range(1, max_newton + 1):
        for i in range(n):
            a[i] = (af * qdd_n[i] - am * a_n[i]) / (1.0 - am) + a_fac * qdd[i]
            q[i] = q_n[i] + h * v_n[i] + h * h * ((0.5 - beta) * a_n[i] + beta * a[i])
            v[i] = v_n[i] + h * ((1.0 - gamma) * a_n[i] + gamma * a[i])
        for k in range(presc_dofs.size):
            d = presc_dofs[k]
            q[d] = presc_q[k]
            v[d] = presc_v[k]
            qdd[d] = presc_a[k]
            a[d] = presc_a[k]
        build = not factored
        if build:
            band[:, :] = 0.0
        residual(data, q, v, qdd, c, build, f_res, band)
        rn = 0.0
        for i in range(nfree):
            d = free[i]
            r = f_res[d] - f_ext[d]
            rhs[i] = r
            if not np.isfinite(r):
                return -1, it, np.inf
            if abs(r) > rn:
                rn = abs(r)
        if rn <= res_tol:
            return 1, it, rn
        if build:
            if not band_factor(band, bw):
                return -1, it, rn
            factored = True
        elif rn > 0.1 * rn_prev:
            # slow contraction (e.g. fibres changed state): rebuild the matrix now
            band[:, :] = 0.0
            residual(data, q, v, qdd, c, True, f_res, band)
            if not band_factor(band, bw):
                return -1, it, rn
        rn_prev = rn
        band_substitute(band, bw, rhs)
        dmax = 0.0
        for i in range(nfree):
            if abs(rhs[i]) > dmax:
                dmax = abs(rhs[i])
        if c * dmax <= dtol:
            return 1, it, rn
        for i in range(nfree):
            qdd[free[i]] -= rhs[i]
    return 0, max_newton, rn


@njit(cache=True)
def integrate_steps(data, free, scheme, newton, current, trial, loads, t0, h, first, n_steps, record_every,
                    step_offset, work, counters):
    """Steps first, ..., first + n_steps - 1 of size h of a block that starts at t0, from the State
    ``current``, advanced in place (``trial`` is scratch): step s ends at t0 + (s + 1) h, with the
    loads of loads.factors[s - first] and loads.prescribed[s - first], so that the calls a block is
    cut into change nothing.

    After each converged step `accept(data, q, v)` commits the problem's history, and every
    record_every steps (counted from step_offset, the block's first step; 0: never) `record(data,
    q, v, qdd, t, external_work)` stores outputs. The external work of each step, the trapezoidal
    rule on the generalised forces (nodal loads on free DOFs; on prescribed DOFs the residual
    force, i.e. load plus reaction), accumulates in counters.external_work.
    Returns the number of steps completed (< n_steps when Newton failed).
    """
    n = current.q.size
    q, v, qdd, a = current.q, current.v, current.qdd, current.a
    f_ext, power_new, power_prev, f_res = work.f_ext, work.power_new, work.power_prev, work.f_res
    presc_dofs = loads.prescribed_dofs
    nl = loads.patterns.shape[0]
    for s in range(first, first + n_steps):
        j = s - first
        for i in range(n):
            f_ext[i] = loads.base[i]
        for l in range(nl):
            fac = loads.factors[j, l]
            for i in range(n):
                f_ext[i] += fac * loads.patterns[l, i]
        code, its, rn = newton_step(data, free, scheme, newton, h, current, trial, f_ext, presc_dofs,
                                    loads.prescribed[j, 0], loads.prescribed[j, 1], loads.prescribed[j, 2], work)
        counters.newton_iterations[0] += its
        counters.last_residual[0] = rn
        if code != 1:
            return j
        if its > counters.max_newton_in_step[0]:
            counters.max_newton_in_step[0] = its
        accept(data, trial.q, trial.v)
        for i in range(n):
            power_new[i] = f_ext[i]
        for k in range(presc_dofs.size):
            power_new[presc_dofs[k]] = f_res[presc_dofs[k]]
        w = 0.0
        for i in range(n):
            w += 0.5 * (power_prev[i] + power_new[i]) * (trial.q[i] - q[i])
            power_prev[i] = power_new[i]
        counters.external_work[0] += w
        for i in range(n):
            q[i] = trial.q[i]
            v[i] = trial.v[i]
            qdd[i] = trial.qdd[i]
            a[i] = trial.a[i]
        counters.steps[0] += 1
        if record_every > 0 and (step_offset + s + 1) % record_every == 0:
            record(data, q, v, qdd, t0 + (s + 1) * h, counters.external_work[0])
    return n_steps
