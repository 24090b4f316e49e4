"""Energy bookkeeping of a time history.

E_kin = 1/2 p_dot^T M(p) p_dot of the consistent inertia (plus rho I terms if
enabled); E_grav = V - V(t = 0) with V = -int mu g . r dx over the interpolated
centre line, i.e. measured from the initial configuration; E_elastic =
int 1/2 E (eps - eps_p)^2 dV from the fibres (or 1/2 (EA eps0^2 + EI kappa^2) for
elastic sections) at the Lobatto sections; E_plastic = int sigma d eps_p done so far
(backward Euler per accepted step, consistent with the return map: the
dissipation, plus for H > 0 the energy stored by the back stress).
E_numerical closes the balance: E_numerical = E_mech(0) + W_ext - E_mech with
E_mech = E_kin + E_grav + E_elastic + E_plastic and W_ext the work of end loads
and of prescribed clamp rotations (trapezoidal rule per step). It is the
integrator's own dissipation (for rho_inf = 1 only the O(dt^2) error of the
trapezoidal rule on the nonlinear terms), so E_total = E_mech + E_numerical =
E_mech(0) + W_ext.
"""
from __future__ import annotations

import numpy as np


def energy_series(E_kin, V, E_elastic, E_plastic, W_ext):
    """The energy columns of MODEL.md section 4 from the recorded raw quantities.

    Parameters
    ----------
    E_kin : ndarray, shape (n,)
        Kinetic energy at each output time (J).
    V : ndarray, shape (n,)
        Absolute gravitational potential -int mu g . r dx (J).
    E_elastic : ndarray, shape (n,)
        Elastic strain energy (J).
    E_plastic : ndarray, shape (n,)
        Plastic work done so far (J).
    W_ext : ndarray, shape (n,)
        Work of the end loads and prescribed clamp rotations so far (J).

    Returns
    -------
    dict of str to ndarray, shape (n,)
        E_kin, E_grav (from the initial configuration), E_elastic, E_plastic, E_numerical (what
        closes the balance) and E_total, in J.
    """
    E_grav = V - V[0]
    E_mech = E_kin + E_grav + E_elastic + E_plastic
    E_num = E_mech[0] + W_ext - E_mech
    return {"E_kin": np.array(E_kin), "E_grav": E_grav, "E_elastic": np.array(E_elastic),
            "E_plastic": np.array(E_plastic), "E_numerical": E_num, "E_total": E_mech + E_num}
