"""Generalised-alpha time integration (Chung & Hulbert 1993) in the form of
Arnold & Bruls (2007): the equations of motion hold exactly at t_{n+1},

    M qdd_{n+1} + f_int(q_{n+1}) = f_ext(t_{n+1}),
    (1 - am) a_{n+1} + am a_n = (1 - af) qdd_{n+1} + af qdd_n,
    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1},
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1},

so outputs (moments, energies) are evaluated at equilibrium states and the
plastic history is committed from a state that satisfies the equations. Second
order for any rho_inf in [0, 1]; rho_inf = 1 is the trapezoidal rule.

The integrator knows nothing of beams: it talks to a `problem` with
    problem.mass (diagonal, all DOFs), problem.free (DOFs solved for),
    problem.residual(q, qdd, t, c) -> residual on free DOFs, leaving M + c K factorisable,
    problem.solve(rhs) -> correction (False on a singular matrix),
    problem.impose(t, q, v, qdd) (prescribed DOFs), problem.scale (force scale for tolerances).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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


def step(problem, state: State, h: float, params: AlphaParameters, rtol: float, atol: float,
         max_newton: int, increment_tol: float):
    """One step from `state`; returns (new_state, converged, iterations, residual_norm)."""
    am, af, gamma, beta = params.alpha_m, params.alpha_f, params.gamma, params.beta
    t1 = state.t + h
    free = problem.free
    q_base = state.q + h * state.v + h * h * (0.5 - beta) * state.a
    v_base = state.v + h * (1.0 - gamma) * state.a
    a_const = (af * state.qdd - am * state.a) / (1.0 - am)
    a_fac = (1.0 - af) / (1.0 - am)
    c = h * h * beta * a_fac
    qdd = state.qdd.copy()
    q = np.empty_like(state.q)
    v = np.empty_like(state.v)
    a = np.empty_like(state.a)
    rnorm = np.inf
    final_pass = False
    for it in range(1, max_newton + 1):
        np.add(a_const, a_fac * qdd, out=a)
        np.add(q_base, (h * h * beta) * a, out=q)
        np.add(v_base, (h * gamma) * a, out=v)
        problem.impose(t1, q, v, qdd)
        r = problem.residual(q, qdd, t1, c)
        if not np.all(np.isfinite(r)):
            return state, False, it, np.inf
        rnorm = float(np.max(np.abs(r)))
        if final_pass or rnorm <= atol + rtol * problem.scale:
            return State(t1, q, v, qdd, a), True, it, rnorm
        dqdd = problem.solve(r)
        if dqdd is None:
            return state, False, it, rnorm
        qdd[free] -= dqdd
        # a correction at round-off level: take it and accept after re-evaluating
        if c * float(np.max(np.abs(dqdd))) <= increment_tol:
            final_pass = True
    return state, False, max_newton, rnorm
