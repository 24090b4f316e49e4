"""Energy bookkeeping.

E_grav is measured from the initial configuration. E_plastic is the plastic
work int sigma d eps_p done so far (the dissipation, plus for H > 0 the energy
stored by the back stress), summed per accepted step from the return map.
E_numerical is what closes the balance: E_numerical = E_mech(0) + W_ext - E_mech
with E_mech = E_kin + E_grav + E_elastic + E_plastic and W_ext the work of end
loads and of prescribed clamp rotations (trapezoidal rule per step). It is the
integrator's own dissipation (zero to round-off and the second order error of the
trapezoidal rule for rho_inf = 1), so E_total = E_mech + E_numerical = E_mech(0) + W_ext.
"""
from __future__ import annotations

import numpy as np


def kinetic(mass, v):
    return 0.5 * float(mass @ (v * v))


def gravitational(gravity_force, q, q0):
    return -float(gravity_force @ (q - q0))
