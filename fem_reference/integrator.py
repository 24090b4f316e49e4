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

from dataclasses import dataclass

import numpy as np
from numba import njit

from .banded import band_factor, band_substitute
from .outputs import record_outputs as record
from .problem import beam_accept as accept
from .problem import beam_residual as residual


@dataclass
class AlphaParameters:
    alpha_m: float
    alpha_f: float
    gamma: float
    beta: float

    @classmethod
    def from_rho_inf(cls, rho_inf: float) -> "AlphaParameters":
        if not 0.0 <= rho_inf <= 1.0:
            raise ValueError("rho_inf must lie in [0, 1]")
        am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
        af = rho_inf / (rho_inf + 1.0)
        gamma = 0.5 - am + af
        beta = 0.25 * (gamma + 0.5) ** 2
        return cls(am, af, gamma, beta)


@dataclass
class State:
    t: float
    q: np.ndarray
    v: np.ndarray
    qdd: np.ndarray   # true acceleration (satisfies the equations of motion)
    a: np.ndarray     # generalised-alpha pseudo acceleration

    def copy(self):
        return State(self.t, self.q.copy(), self.v.copy(), self.qdd.copy(), self.a.copy())


@njit(cache=True)
def newton_step(data, free, q_n, v_n, qdd_n, a_n, h, am, af, gamma, beta,
                f_ext, presc_dofs, presc_q, presc_v, presc_a, res_tol, dtol, max_newton,
                q, v, qdd, a, f_res, band, bw, rhs):
    """One step from (q_n, v_n, qdd_n, a_n), result in (q, v, qdd, a).

    Converged when the residual is below res_tol, or when the correction the
    residual asks for moves no DOF by more than dtol: the state just evaluated is
    then accepted as is, so the trial history left by `evaluate` belongs to it.
    Returns (status, iterations, residual norm); status 1 ok, 0 no convergence,
    -1 singular matrix or non-finite residual.
    """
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
def integrate_steps(data, free, q, v, qdd, a, t0, h, n_steps, record_every,
                    step_offset,
                    am, af, gamma, beta, f_ext_base, load_patterns, load_factors, presc_dofs, presc,
                    res_tol, dtol, max_newton, f_res, band, bw, power_prev, counters):
    """n_steps steps of size h from (q, v, qdd, a), advanced in place.

    load_factors[s, l] scales load_patterns[l] at the end of step s, presc[s, 0..2, k]
    are the prescribed values, rates and second rates at the end of step s. After each
    converged step `accept(data, q, v)` commits the problem's history, and every
    record_every steps (counted from step_offset; 0: never) `record(data, q, v, qdd, t, external_work)` stores outputs. power_prev holds
    the generalised forces doing external work at the current state (nodal loads on free
    DOFs, the residual force i.e. load plus reaction on prescribed DOFs); the trapezoidal
    work of each step is added into counters[3].
    counters: [0] steps done, [1] Newton iterations, [2] max iterations in a step,
    [3] external work, [4] last residual norm.
    Returns the number of steps completed (< n_steps when Newton failed).
    """
    n = q.size
    q1 = np.empty(n)
    v1 = np.empty(n)
    qdd1 = np.empty(n)
    a1 = np.empty(n)
    f_ext = np.empty(n)
    power_new = np.empty(n)
    rhs = np.empty(free.size)
    nl = load_patterns.shape[0]
    for s in range(n_steps):
        for i in range(n):
            f_ext[i] = f_ext_base[i]
        for l in range(nl):
            fac = load_factors[s, l]
            for i in range(n):
                f_ext[i] += fac * load_patterns[l, i]
        code, its, rn = newton_step(data, free, q, v, qdd, a, h, am, af, gamma, beta,
                                    f_ext, presc_dofs, presc[s, 0], presc[s, 1], presc[s, 2],
                                    res_tol, dtol, max_newton, q1, v1, qdd1, a1, f_res, band, bw,
                                    rhs)
        counters[1] += its
        counters[4] = rn
        if code != 1:
            return s
        if its > counters[2]:
            counters[2] = its
        accept(data, q1, v1)
        # external work: trapezoidal rule on the generalised forces
        for i in range(n):
            power_new[i] = f_ext[i]
        for k in range(presc_dofs.size):
            power_new[presc_dofs[k]] = f_res[presc_dofs[k]]
        w = 0.0
        for i in range(n):
            w += 0.5 * (power_prev[i] + power_new[i]) * (q1[i] - q[i])
            power_prev[i] = power_new[i]
        counters[3] += w
        for i in range(n):
            q[i] = q1[i]
            v[i] = v1[i]
            qdd[i] = qdd1[i]
            a[i] = a1[i]
        counters[0] += 1
        if record_every > 0 and (step_offset + s + 1) % record_every == 0:
            record(data, q, v, qdd, t0 + (s + 1) * h, counters[3])
    return n_steps
