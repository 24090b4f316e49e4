"""Explicit Runge-Kutta methods held as data, for the one compiled driver in ``integrators.py``.

A method is its stage times c, its stage rows (the last one gives the new state, and that stage
is first-same-as-last: its slope is the next step's first), an error row, and dense-output
polynomials. Each row is written in exact rational form,

    y + (h * factor) * (sum of weight_j k_j, in the listed order) / divisor,

and the driver evaluates it in exactly that order. That order is part of the method here:
yield is a threshold, and the elasto-plastic scenes carry a change of one unit in the last place
of a stage to 6e-4 of the plastic strain's peak over 2 s, so a method's rows must round the same
way every time to give the same answers.

Dense output: y(t + s h) = y + h sum_j k_j sum_p dense[j, p] s^(p + 1).
"""
from __future__ import annotations

from collections import namedtuple
from fractions import Fraction as F

import numpy as np

RungeKutta = namedtuple("RungeKutta", [
    "c",              # (stages,) stage times as fractions of h
    "row_stages",     # (stages, terms) which slopes each row sums, in order (-1: unused)
    "row_weights",    # (stages, terms)
    "row_factor",     # (stages,)
    "row_divisor",    # (stages,)
    "error_stages",   # (terms,) the error estimate's row, same form
    "error_weights",
    "error_factor",   # (1,)
    "error_divisor",  # (1,)
    "dense",          # (stages, degree)
])
RungeKutta.__doc__ = """An explicit Runge-Kutta method with its error estimate and dense output, as arrays.

Each row gives y + (h * factor) * (sum of weight_j k_j, in the listed order) / divisor.

Parameters
----------
c : numpy.ndarray
    Shape (stages,): the stage times as fractions of h.
row_stages : numpy.ndarray
    Shape (stages, terms), int: which slopes each stage's row sums, in order; -1 pads.
row_weights : numpy.ndarray
    Shape (stages, terms): the weights of those slopes.
row_factor : numpy.ndarray
    Shape (stages,): each row's factor of h.
row_divisor : numpy.ndarray
    Shape (stages,): each row's divisor.
error_stages : numpy.ndarray
    Shape (terms,), int: the slopes of the error estimate's row; -1 pads.
error_weights : numpy.ndarray
    Shape (terms,): their weights.
error_factor : numpy.ndarray
    Shape (1,): the error row's factor of h.
error_divisor : numpy.ndarray
    Shape (1,): the error row's divisor.
dense : numpy.ndarray
    Shape (stages, degree): y(t + s h) = y + h sum_j k_j sum_p dense[j, p] s^(p + 1).
"""


def _row(terms, i, width):
    """(stages, weights) of a row's terms, padded with stage -1; i: the row's own stage (None: the error row)."""
    stages, weights = -np.ones(width, np.int64), np.zeros(width)
    for q, (j, w) in enumerate(terms):
        if i is not None and j >= i:
            raise ValueError(f"row {i} of an explicit method sums slope {j}")
        stages[q], weights[q] = j, w
    return stages, weights


def _method(c, rows, error, dense) -> RungeKutta:
    """rows[i], error: (factor, [(stage, weight), ...], divisor); row 0 (the first stage) is empty."""
    width = max(len(r[1]) for r in rows + [error])
    stages, weights = (np.array(a) for a in zip(*(_row(terms, i, width) for i, (_, terms, _) in enumerate(rows))))
    factor = np.array([f for f, _, _ in rows], float)
    divisor = np.array([d for _, _, d in rows], float)
    f, terms, d = error
    e_stages, e_weights = _row(terms, None, width)
    return RungeKutta(np.asarray(c, float), stages, weights, factor, divisor, e_stages, e_weights,
                      np.array([f], float), np.array([d], float), np.asarray(dense, float))


def _polynomial_rows(terms_by_power, s) -> np.ndarray:
    """Dense coefficients from {power: {stage: coefficient}} as exact fractions."""
    degree = max(terms_by_power)
    P = np.zeros((s, degree))
    for power, terms in terms_by_power.items():
        for j, coefficient in terms.items():
            P[j, power - 1] = float(coefficient)
    return P


def _combine(*pairs) -> dict:
    """sum of scale * vector over (scale, {stage: coefficient}) pairs, exactly."""
    out: dict = {}
    for scale, vector in pairs:
        for j, v in vector.items():
            out[j] = out.get(j, F(0)) + scale * v
    return {j: v for j, v in out.items() if v != 0}


def _dopri5() -> RungeKutta:
    """Dormand & Prince (1980) 5(4), FSAL, with the dense output of Hairer, Norsett & Wanner's DOPRI5."""
    a = {1: [(0, F(1, 5))],
         2: [(0, F(3, 40)), (1, F(9, 40))],
         3: [(0, F(44, 45)), (1, F(-56, 15)), (2, F(32, 9))],
         4: [(0, F(19372, 6561)), (1, F(-25360, 2187)), (2, F(64448, 6561)), (3, F(-212, 729))],
         5: [(0, F(9017, 3168)), (1, F(-355, 33)), (2, F(46732, 5247)), (3, F(49, 176)), (4, F(-5103, 18656))],
         6: [(0, F(35, 384)), (2, F(500, 1113)), (3, F(125, 192)), (4, F(-2187, 6784)), (5, F(11, 84))]}
    # the second stage's single coefficient scales h, as a factor
    rows = [(1.0, [], 1.0), (float(a[1][0][1]), [(0, 1.0)], 1.0)]
    rows += [(1.0, [(j, float(w)) for j, w in a[i]], 1.0) for i in range(2, 7)]
    e = [(0, F(71, 57600)), (2, F(-71, 16695)), (3, F(71, 1920)), (4, F(-17253, 339200)), (5, F(22, 525)),
         (6, F(-1, 40))]
    error = (1.0, [(j, float(w)) for j, w in e], 1.0)
    # Hairer's form y + s r2 + s (1 - s) r3 + s^2 (1 - s) r4 + s^2 (1 - s)^2 r5 as powers of s
    b = dict(a[6])
    e0, e6 = {0: F(1)}, {6: F(1)}
    D = {0: F(-12715105075, 11282082432), 2: F(87487479700, 32700410799), 3: F(-10690763975, 1880347072),
         4: F(701980252875, 199316789632), 5: F(-1453857185, 822651844), 6: F(69997945, 29380423)}
    r2, r3 = b, _combine((1, e0), (-1, b))
    r4 = _combine((1, b), (-1, e6), (-1, r3))
    r5 = D
    dense = _polynomial_rows({1: _combine((1, r2), (1, r3)),
                              2: _combine((-1, r3), (1, r4), (1, r5)),
                              3: _combine((-1, r4), (-2, r5)),
                              4: r5}, 7)
    return _method([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1], rows, error, dense)


def _rk4() -> RungeKutta:
    """Classical Runge-Kutta 4 with an embedded third-order estimate from its FSAL stage.

    y_hat = y + h (k1/6 + k2/3 + k3/3 + k5/6), k5 = f(t + h, y_new), satisfies the four order-3
    conditions, so y_new - y_hat = h (k4 - k5) / 6 is the local error of a third-order method,
    O(h^4), and costs nothing: k5 is the next step's k1. Dense output: the cubic Hermite
    interpolant of the values and slopes at both ends, whose error h^4 |y''''| / 384 is of the order
    of the local error the controller allows.
    """
    rows = [(1.0, [], 1.0), (0.5, [(0, 1.0)], 1.0), (0.5, [(1, 1.0)], 1.0), (1.0, [(2, 1.0)], 1.0),
            # (k1 + 2 (k2 + k3) + k4) / 6: scaling by 2 is exact, so 2 k2 + 2 k3 rounds as 2 (k2 + k3)
            (1.0, [(1, 2.0), (2, 2.0), (0, 1.0), (3, 1.0)], 6.0)]
    error = (1 / 6, [(3, 1.0), (4, -1.0)], 1.0)
    b = {0: F(1, 6), 1: F(1, 3), 2: F(1, 3), 3: F(1, 6)}
    # y + (3 s^2 - 2 s^3) (y_new - y) + h (s - 2 s^2 + s^3) k1 + h (s^3 - s^2) k5
    dense = _polynomial_rows({1: {0: F(1)},
                              2: _combine((3, b), (-2, {0: F(1)}), (-1, {4: F(1)})),
                              3: _combine((-2, b), (1, {0: F(1)}), (1, {4: F(1)}))}, 5)
    return _method([0, 0.5, 0.5, 1, 1], rows, error, dense)


DOPRI5 = _dopri5()
RK4 = _rk4()
METHODS = {"dopri5": DOPRI5, "rk4": RK4}
