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


def cantilever_roots(n):
    """beta_k l of the clamped-free beam, k = 1 .. n: the roots of 1 + cos(z) cosh(z) = 0, to round-off.

    With z = (2k - 1) pi / 2 + d the equation reads sin d = (-1)^(k+1) / cosh z, a contraction in d
    (its derivative is about -1 / cosh z, at most 0.3 in size): iterated from d = 0 until it stops
    changing, with 1 / cosh z written as 2 e^-z / (1 + e^-2z) so that nothing overflows or cancels.
    """
    k = np.arange(1, n + 1)
    centre = (2 * k - 1) * (np.pi / 2)
    sign = np.where(k % 2 == 1, 1.0, -1.0)
    d = np.zeros(n)
    for _ in range(200):
        decay = np.exp(-(centre + d))
        d_next = np.arcsin(sign * 2.0 * decay / (1.0 + decay * decay))
        if np.array_equal(d_next, d):
            break
        d = d_next
    return centre + d


def cantilever(x, length, n):
    """Clamped-free eigenfunctions, normalised to tip value 2 (the classical (-1)^(k+1) 2 up to sign).

    phi = cosh bx - cos bx - sigma (sinh bx - sin bx), sigma = (sinh bl - sin bl) / (cosh bl + cos bl).
    sigma tends to 1 like 1 - 2 (-1)^(k+1) e^-bl, so neither 1 - sigma nor cosh bx - sigma sinh bx
    may be formed by subtraction. They are written through
    g = (1 - sigma) e^bl = 2 (e^-bl + cos bl + sin bl) / (1 + e^-2bl + 2 e^-bl cos bl),
    an O(1) number without cancellation (|sin bl| is close to 1 at every root), as
    cosh bx - sigma sinh bx = (g e^-b(l - x) + (1 + sigma) e^-bx) / 2: every exponential decays.
    """
    bl = cantilever_roots(n)
    beta = bl / length
    decay_l = np.exp(-bl)
    g = 2.0 * (decay_l + np.cos(bl) + np.sin(bl)) / (1.0 + decay_l * decay_l + 2.0 * decay_l * np.cos(bl))
    one_minus_sigma = g * decay_l
    sigma = 1.0 - one_minus_sigma
    bx = np.outer(x, beta)
    grow = g * np.exp(np.outer(x - length, beta))     # (1 - sigma) e^bx
    decay = (2.0 - one_minus_sigma) * np.exp(-bx)     # (1 + sigma) e^-bx
    ch_s = 0.5 * (grow + decay)                       # cosh - sigma sinh
    sh_s = 0.5 * (grow - decay)                       # sinh - sigma cosh
    cos_bx, sin_bx = np.cos(bx), np.sin(bx)
    value = ch_s - cos_bx + sigma * sin_bx
    d1 = beta * (sh_s + sin_bx + sigma * cos_bx)
    d2 = beta**2 * (ch_s + cos_bx - sigma * sin_bx)
    return value, d1, d2


_TRANSVERSE = {"simply-supported": simply_supported, "cantilever": cantilever}
_AXIAL = {"fixed-free": fixed_free_rod}


def transverse(family, x, length, n):
    return _TRANSVERSE[family](np.asarray(x, float), length, n)


def axial(family, x, length, n):
    return _AXIAL[family](np.asarray(x, float), length, n)
