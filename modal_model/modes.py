"""Assumed-mode families: shape functions and their first two derivatives.

Each family maps reference coordinates x in [0, l] to an array of shape
(len(x), n_modes) for the value and the first and second x-derivatives.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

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


def cantilever_roots(n):
    """beta_k l of the clamped-free beam: roots of 1 + cos(z) cosh(z) = 0."""
    # cos z cosh z + 1 = 0 rewritten as cos z + 1/cosh z = 0 stays well scaled for large z.
    f = lambda z: np.cos(z) + 1.0 / np.cosh(z)
    # the roots alternate about (2k - 1) pi / 2, within 0.31 of it
    centres = (2 * np.arange(1, n + 1) - 1) * np.pi / 2
    return np.array([brentq(f, c - 0.5, c + 0.5) for c in centres])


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
