"""The step-size controller of the explicit driver: Hairer's PI (Gustafsson) controller, its
parameters and its state kept apart from the method and the solver state."""
from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

PIController = namedtuple("PIController", ["beta", "exponent", "safety", "max_shrink", "max_growth"])
# error_ratio: the last accepted step's error (Hairer's facold); rejected: the last attempt was rejected
ControllerState = namedtuple("ControllerState", ["error_ratio", "rejected"])


def pi_controller(error_order: int, beta: float) -> PIController:
    """For an error estimate of order error_order (local error O(h^(error_order + 1)))."""
    # facc1 = 5 bounds the shrink, facc2 = 0.1 the growth (h_new = h / fac, fac in [0.1, 5])
    return PIController(beta, 1.0 / (error_order + 1) - 0.75 * beta, 0.9, 5.0, 0.1)


def controller_state() -> ControllerState:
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
