"""Fibre layout of a rectangular section and its closed-form elastic stiffness."""
from __future__ import annotations

import numpy as np


def fibre_layout(width: float, height: float, n_fibres: int):
    """Fibre heights y_j and areas A_j through the height of a b x h rectangle.

    Even n: n/2 equal layers with two Gauss points each, exact for cubics in y,
    so sum A y^2 = b h^3/12 exactly (elastic stiffness equals the closed form)
    and, as no layer straddles y = 0, sum A |y| = b h^2/4 (the fully plastic
    moment is exact). Odd n: midpoint layers (sum A y^2 low by a factor 1 - 1/n^2).

    Parameters
    ----------
    width : float
        Section width b (m).
    height : float
        Section height h (m).
    n_fibres : int
        Number of fibres through the height.

    Returns
    -------
    y : ndarray, shape (n_fibres,)
        The fibres' heights from the centroid, increasing (m).
    area : ndarray, shape (n_fibres,)
        Each fibre's area, b h / n_fibres (m^2).

    Raises
    ------
    ValueError
        When n_fibres is below 1.
    """
    if n_fibres < 1:
        raise ValueError("need at least one fibre")
    if n_fibres % 2 == 0:
        n_layers = n_fibres // 2
        edges = np.linspace(-0.5 * height, 0.5 * height, n_layers + 1)
        mid = 0.5 * (edges[1:] + edges[:-1])
        half = 0.5 * (edges[1:] - edges[:-1]) / np.sqrt(3.0)
        y = np.sort(np.concatenate((mid - half, mid + half)))
        area = np.full(n_fibres, width * height / n_fibres)
    else:
        edges = np.linspace(-0.5 * height, 0.5 * height, n_fibres + 1)
        y = 0.5 * (edges[1:] + edges[:-1])
        area = np.full(n_fibres, width * height / n_fibres)
    return y, area


def plastic_moment(width, height, yield_stress):
    """The fully plastic moment of a b x h rectangle, sigma_y b h^2 / 4.

    Parameters
    ----------
    width : float
        Section width b (m).
    height : float
        Section height h (m).
    yield_stress : float
        Yield stress sigma_y (Pa).

    Returns
    -------
    float
        The moment (N m).
    """
    return yield_stress * width * height ** 2 / 4.0


def yield_moment(width, height, yield_stress):
    """The moment at first yield of a b x h rectangle, sigma_y b h^2 / 6.

    Parameters
    ----------
    width : float
        Section width b (m).
    height : float
        Section height h (m).
    yield_stress : float
        Yield stress sigma_y (Pa).

    Returns
    -------
    float
        The moment (N m).
    """
    return yield_stress * width * height ** 2 / 6.0
