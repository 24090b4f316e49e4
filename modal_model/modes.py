"""Assumed-mode families: shape functions and their first two derivatives.

Each family maps reference coordinates x in [0, l] to an array of shape
(len(x), n_modes) for the value and the first and second x-derivatives.
"""
from __future__ import annotations

import numpy as np

TRANSVERSE_FAMILIES = ("simply-supported", "cantilever")
AXIAL_FAMILIES = ("fixed-free",)


def simply_supported(x, length, n):
    """The simply supported beam's modes sin(k pi x / l), k = 1 .. n: the paper's transverse ones.

    Each vanishes at both ends, so the tip stays on the frame's x-axis.

    Parameters
    ----------
    x : numpy.ndarray
        Reference coordinates along the beam, shape (n_points,) (m), in [0, l].
    length : float
        The beam's length l (m).
    n : int
        The number of modes.

    Returns
    -------
    value, first, second : numpy.ndarray
        The modes, their first and their second x-derivatives at x, each of shape (n_points, n)
        (dimensionless, 1/m and 1/m^2).
    """
    k = np.arange(1, n + 1) * np.pi / length
    kx = np.outer(x, k)
    return np.sin(kx), np.cos(kx) * k, -np.sin(kx) * k**2


def fixed_free_rod(x, length, n):
    """The fixed-free rod's axial modes sin((2k - 1) pi x / (2 l)), k = 1 .. n.

    Parameters
    ----------
    x : numpy.ndarray
        Reference coordinates along the beam, shape (n_points,) (m), in [0, l].
    length : float
        The beam's length l (m).
    n : int
        The number of modes.

    Returns
    -------
    value, first, second : numpy.ndarray
        The modes, their first and their second x-derivatives at x, each of shape (n_points, n)
        (dimensionless, 1/m and 1/m^2).
    """
    k = (2 * np.arange(1, n + 1) - 1) * np.pi / (2 * length)
    kx = np.outer(x, k)
    return np.sin(kx), np.cos(kx) * k, -np.sin(kx) * k**2


def cantilever_roots(n):
    """The clamped-free beam's beta_k l, k = 1 .. n: the roots of 1 + cos(z) cosh(z) = 0.

    They are found to round-off. With z = (2k - 1) pi / 2 + d the equation reads
    sin d = (-1)^(k+1) / cosh z, a contraction in d (its derivative is about -1 / cosh z, at most
    0.3 in size): iterated from d = 0 until it stops changing, with 1 / cosh z written as
    2 e^-z / (1 + e^-2z) so that nothing overflows or cancels.

    Parameters
    ----------
    n : int
        The number of roots.

    Returns
    -------
    numpy.ndarray
        Shape (n,): the roots in increasing order (1.8751, 4.6941, 7.8548, ...), dimensionless.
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

    Parameters
    ----------
    x : numpy.ndarray
        Reference coordinates along the beam, shape (n_points,) (m), in [0, l].
    length : float
        The beam's length l (m).
    n : int
        The number of modes.

    Returns
    -------
    value, first, second : numpy.ndarray
        The modes, their first and their second x-derivatives at x, each of shape (n_points, n)
        (dimensionless, 1/m and 1/m^2).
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
    """The transverse modes of a family, by name.

    Parameters
    ----------
    family : {"simply-supported", "cantilever"}
        The family (``TRANSVERSE_FAMILIES``).
    x : array_like
        Reference coordinates along the beam, shape (n_points,) (m), in [0, l].
    length : float
        The beam's length l (m).
    n : int
        The number of modes.

    Returns
    -------
    value, first, second : numpy.ndarray
        The modes, their first and their second x-derivatives at x, each of shape (n_points, n)
        (dimensionless, 1/m and 1/m^2).

    Raises
    ------
    KeyError
        When ``family`` is not one of ``TRANSVERSE_FAMILIES``.
    """
    return _TRANSVERSE[family](np.asarray(x, float), length, n)


def axial(family, x, length, n):
    """The axial modes of a family, by name.

    Parameters
    ----------
    family : {"fixed-free"}
        The family (``AXIAL_FAMILIES``).
    x : array_like
        Reference coordinates along the beam, shape (n_points,) (m), in [0, l].
    length : float
        The beam's length l (m).
    n : int
        The number of modes.

    Returns
    -------
    value, first, second : numpy.ndarray
        The modes, their first and their second x-derivatives at x, each of shape (n_points, n)
        (dimensionless, 1/m and 1/m^2).

    Raises
    ------
    KeyError
        When ``family`` is not one of ``AXIAL_FAMILIES``.
    """
    return _AXIAL[family](np.asarray(x, float), length, n)
