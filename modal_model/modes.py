"""Assumed-mode families: shape functions and their first two derivatives.

Each family maps reference coordinates x in [0, l] to an array of shape
(len(x), n_modes) for the value and the first and second x-derivatives.
"""
from __future__ import annotations

import numpy as np

TRANSVERSE_FAMILIES = ("simply-supported", "cantilever")
AXIAL_FAMILIES = ("fixed-free",)


def simply_supported(x, length, n):
    """sin(k pi x / l): the paper's transverse modes; the tip stays on the frame axis."""
    k = np.arange(1, n + 1) * np.pi / length
    kx = np.outer(x, k)
    return np.sin(kx), np.cos(kx) * k, -np.sin(kx) * k**2


def fixed_free_rod(x, length, n):
    """sin((2k - 1) pi x / (2 l)): the fixed-free rod's axial modes."""
    k = (2 * np.arange(1, n + 1) - 1) * np.pi / (2 * length)
    kx = np.outer(x, k)
    return np.sin(kx), np.cos(kx) * k, -np.sin(kx) * k**2


# beta_k l of the clamped-free beam, k = 1 .. 40 (options.MAX_MODES): the roots of 1 + cos z cosh z = 0,
# as scipy.optimize.brentq finds them (cos z + 1 / cosh z, bracketed by (2k - 1) pi / 2 -+ 0.5, its
# default xtol of 2e-12), so that every mode shape is the one earlier results were computed with;
# tabulated, because importing scipy.optimize costs a run 0.3 to 1 s. (A root polished to the last
# bit differs from these by up to 414 ulps, k = 3.) tests/test_modal_limits.py solves them again.
CANTILEVER_ROOTS = (
    1.8751040687119611, 4.69409113297415, 7.854757438237245, 10.995540734875467,
    14.13716839104647, 17.278759532088237, 20.42035225104125, 23.561944901806317,
    26.703537555518178, 29.845130209102777, 32.98672286269284, 36.12831551628262,
    39.269908169872416, 42.411500823462205, 45.553093477052, 48.69468613064179,
    51.83627878423159, 54.977871437821385, 58.119464091411174, 61.26105674500097,
    64.40264939859077, 67.54424205218055, 70.68583470577035, 73.82742735936014,
    76.96902001294994, 80.11061266653972, 83.25220532012952, 86.39379797371932,
    89.53539062730911, 92.6769832808989, 95.81857593448869, 98.96016858807849,
    102.10176124166829, 105.24335389525807, 108.38494654884786, 111.52653920243766,
    114.66813185602746, 117.80972450961724, 120.95131716320704, 124.09290981679683,
)


def cantilever_roots(n):
    """beta_k l of the clamped-free beam, k = 1 .. n (at most 40): roots of 1 + cos(z) cosh(z) = 0."""
    if n > len(CANTILEVER_ROOTS):
        raise ValueError(f"{n} clamped-free modes asked; {len(CANTILEVER_ROOTS)} are tabulated")
    return np.array(CANTILEVER_ROOTS[:n])


def cantilever(x, length, n):
    """Clamped-free eigenfunctions, normalised to tip value 2 (the classical (-1)^(k+1) 2 up to sign).

    Written with exp(-beta x) so that cosh - sinh cancellation does not lose digits
    for the higher modes.
    """
    beta = cantilever_roots(n) / length
    bl = beta * length
    sigma = (np.sinh(bl) - np.sin(bl)) / (np.cosh(bl) + np.cos(bl))
    bx = np.outer(x, beta)
    e = np.exp(-bx)
    # cosh - sigma sinh = ((1 - sigma) e^{bx} + (1 + sigma) e^{-bx}) / 2, and (1 - sigma) e^{bl} stays O(1)
    one_minus_sigma = 1.0 - sigma
    grow = one_minus_sigma * np.exp(bx)
    ch_s = 0.5 * (grow + (1.0 + sigma) * e)          # cosh - sigma sinh
    sh_s = 0.5 * (grow - (1.0 + sigma) * e)          # sinh - sigma cosh
    value = ch_s - np.cos(bx) + sigma * np.sin(bx)
    d1 = beta * (sh_s + np.sin(bx) + sigma * np.cos(bx))
    d2 = beta**2 * (ch_s + np.cos(bx) - sigma * np.sin(bx))
    return value, d1, d2


_TRANSVERSE = {"simply-supported": simply_supported, "cantilever": cantilever}
_AXIAL = {"fixed-free": fixed_free_rod}


def transverse(family, x, length, n):
    return _TRANSVERSE[family](np.asarray(x, float), length, n)


def axial(family, x, length, n):
    return _AXIAL[family](np.asarray(x, float), length, n)
