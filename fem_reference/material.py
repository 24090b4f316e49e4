"""Uniaxial return map: linear kinematic (Prager) hardening, H = 0 is perfect plasticity.

sigma = E (eps - eps_p), yield function |sigma - H eps_p| <= sigma_y. The trial
relative stress xi = E (eps - eps_p_n) - H eps_p_n; a plastic step adds
(|xi| - sigma_y)/(E + H) along sign(xi), and the algorithmic tangent is
E H / (E + H) (it equals the continuum one for this linear model).
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def return_map(eps, eps_p_n, E, H, sigma_y):
    """Returns (sigma, eps_p, tangent) for one fibre."""
    xi = E * (eps - eps_p_n) - H * eps_p_n
    f = abs(xi) - sigma_y
    if f <= 0.0:
        return E * (eps - eps_p_n), eps_p_n, E
    dgamma = f / (E + H)
    eps_p = eps_p_n + dgamma if xi > 0.0 else eps_p_n - dgamma
    return E * (eps - eps_p), eps_p, E * H / (E + H)


def return_map_array(eps, eps_p_n, E, H, sigma_y):
    """The return map over arrays of fibres, in numpy: the tests' independent check of the compiled one.

    Parameters
    ----------
    eps : array_like
        Total strains.
    eps_p_n : array_like
        Committed plastic strains, of the shape of `eps`.
    E : float
        Young's modulus (Pa).
    H : float
        Linear kinematic hardening modulus (Pa); 0 is perfect plasticity.
    sigma_y : float
        Yield stress (Pa).

    Returns
    -------
    sigma : ndarray
        Stresses (Pa).
    eps_p : ndarray
        Updated plastic strains.
    tangent : ndarray
        Algorithmic tangent d sigma / d eps (Pa): E where elastic, E H / (E + H) where plastic.
    """
    eps = np.asarray(eps, float)
    eps_p_n = np.asarray(eps_p_n, float)
    xi = E * (eps - eps_p_n) - H * eps_p_n
    f = np.abs(xi) - sigma_y
    plastic = f > 0.0
    eps_p = np.where(plastic, eps_p_n + np.sign(xi) * np.maximum(f, 0.0) / (E + H), eps_p_n)
    tangent = np.where(plastic, E * H / (E + H), E)
    return E * (eps - eps_p), eps_p, tangent
