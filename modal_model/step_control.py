"""The step-size controller of the explicit driver: Hairer's PI (Gustafsson) controller, its
parameters and its state kept apart from the method and the solver state."""
from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

PIController = namedtuple("PIController", ["beta", "exponent", "safety", "max_shrink", "max_growth"])
# error_ratio: the last accepted step's error (Hairer's facold); rejected: the last attempt was rejected
ControllerState = namedtuple("ControllerState", ["error_ratio", "rejected"])

PIController.__doc__ = """The PI controller's parameters (Hairer's DOPRI5 step-size control).

After an accepted step of error ratio err the next step is h / fac, with
fac = err^exponent / err_last^beta / safety held within [max_growth, max_shrink]; after a
rejected one, h / min(max_shrink, err^exponent / safety).

Parameters
----------
beta : float
    The exponent of the last accepted step's error ratio (Hairer's beta; 0 is the plain I controller).
exponent : float
    The exponent of the current error ratio, 1 / (order + 1) - 0.75 beta.
safety : float
    The safety factor (0.9).
max_shrink : float
    The largest divisor of h: a step shrinks at most this many times (5).
max_growth : float
    The smallest divisor of h: a step grows at most 1 / max_growth times (0.1, tenfold).
"""

ControllerState.__doc__ = """The controller's state between steps, arrays of one entry that the kernels update in place.

Parameters
----------
error_ratio : numpy.ndarray
    Shape (1,): the last accepted step's error ratio (Hairer's facold), at least 1e-4.
rejected : numpy.ndarray
    Shape (1,), bool: whether the last attempt was rejected (the next accepted step may not grow).
"""


def pi_controller(error_order: int, beta: float) -> PIController:
    """The PI controller for an error estimate of a given order.

    Parameters
    ----------
    error_order : int
        The order of the error estimate: its local error is O(h^(error_order + 1)).
    beta : float
        The weight of the last accepted step's error ratio (0.04 for DOPRI5, as in Hairer's code; 0.08 for RK4).

    Returns
    -------
    PIController
        Hairer's constants: safety 0.9, a step shrinking at most 5 times and growing at most 10 times.
    """
    # facc1 = 5 bounds the shrink, facc2 = 0.1 the growth (h_new = h / fac, fac in [0.1, 5])
    return PIController(beta, 1.0 / (error_order + 1) - 0.75 * beta, 0.9, 5.0, 0.1)


def controller_state() -> ControllerState:
    """A fresh controller state: a last error ratio of 1e-4 and no rejection.

    Returns
    -------
    ControllerState
        New arrays, for one run.
    """
    return ControllerState(np.array([1e-4]), np.zeros(1, np.bool_))


@njit(cache=True, inline="always")
def after_accepted(ctl, state, err, h):
    """The next step after an accepted one of size h with error ratio err; no growth right after a rejection."""
    fac = max(ctl.max_growth, min(ctl.max_shrink, err ** ctl.exponent / state.error_ratio[0] ** ctl.beta / ctl.safety))
    h_next = h / fac
    if state.rejected[0]:
        h_next = min(h_next, h)
    state.error_ratio[0] = max(err, 1e-4)
    state.rejected[0] = False
    return h_next


@njit(cache=True, inline="always")
def after_rejected(ctl, state, err, h):
    """The retry after a step of size h was rejected with error ratio err (> 1, or not finite)."""
    state.rejected[0] = True
    if not np.isfinite(err):
        return 0.1 * h
    return h / min(ctl.max_shrink, err ** ctl.exponent / ctl.safety)
