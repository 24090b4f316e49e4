"""When things happen in a run: a series' peak, its fastest growth, the fastest changes of
an angular acceleration.

Times are those of samples, so their resolution is the sampling interval; a series that is
constant has no such time (nan).
"""
from __future__ import annotations

import math

import numpy as np

from .grids import as_series, require_uniform


def peak_time(t, x) -> float:
    """The time of max |x|, the first sample attaining it.

    A plastic strain that grows in episodes and then stays reaches its max at the end of
    its last growth episode, which this returns.

    Parameters
    ----------
    t, x : array_like
        Times (s) and a series.

    Returns
    -------
    float
        The time (s); nan if x is identically 0 or empty.
    """
    t, x = as_series(t, x, "peak_time")
    if not t.size:
        return math.nan
    a = np.abs(x)
    k = int(np.nanargmax(a)) if np.any(np.isfinite(a)) else 0
    return float(t[k]) if a[k] > 0 else math.nan


def fastest_growth_time(t, x) -> float:
    """The time of max |dx/dt|, dx/dt by np.gradient (second order inside, first at the ends).

    For plastic strain: the instant the fibre yields fastest. A single differentiation of an
    integrated history needs no smoothing.

    Parameters
    ----------
    t, x : array_like
        Times (s) and a series.

    Returns
    -------
    float
        The time (s); nan if x is constant or has fewer than 2 samples.
    """
    t, x = as_series(t, x, "fastest_growth_time")
    if len(t) < 2:
        return math.nan
    rate = np.abs(np.gradient(x, t))
    k = int(np.nanargmax(rate)) if np.any(np.isfinite(rate)) else 0
    return float(t[k]) if rate[k] > 0 else math.nan


def angular_acceleration(t, omega) -> np.ndarray:
    """The angular acceleration d omega / dt, without smoothing.

    Parameters
    ----------
    t, omega : array_like
        Times (s) and an angular velocity (rad/s).

    Returns
    -------
    numpy.ndarray
        The angular acceleration (rad/s^2) at every sample: np.gradient with edge_order=2,
        second-order central differences inside (error h^2 omega''' / 6 on a uniform grid),
        second-order one-sided at both ends.
    """
    t, omega = as_series(t, omega, "angular_acceleration")
    return np.gradient(omega, t, edge_order=2)


def fastest_change_times(t, alpha, count: int = 2, min_separation: float = 0.1,
                         smoothing_s: float = 0.01) -> np.ndarray:
    """The times of the `count` largest local maxima of |d alpha / dt|, `min_separation` s apart.

    alpha is an angular acceleration, itself a derivative of the recorded omega, so d alpha / dt
    is a second derivative of the output: the beams' bending vibration (tens of Hz, real
    physics, not noise) gives it wiggles as large as the events looked for. So alpha is first
    smoothed by a Gaussian of standard deviation `smoothing_s`, whose gain
    exp(-(2 pi f sigma)^2 / 2) at sigma = 10 ms is 0.96 at 2 Hz, 0.84 at 9.4 Hz, < 0.05 above
    40 Hz; a symmetric smoothing moves no isolated symmetric peak. Then |d alpha / dt| by
    np.gradient; local maxima are interior samples higher than the left neighbour and not lower
    than the right one (the ends of the record, where a one-sided derivative and the smoothing's
    edge handling are least reliable, never count); they are taken greedily from the highest,
    skipping any closer than min_separation to one taken.

    Parameters
    ----------
    t, alpha : array_like
        Times (s) and an angular acceleration; to look in part of the run only, pass the
        slice of both.
    count : int
        How many times to return at most.
    min_separation : float
        The least distance (s) between two returned times.
    smoothing_s : float
        The Gaussian's standard deviation (s); 0 disables the smoothing, which needs a
        uniform grid.

    Returns
    -------
    numpy.ndarray
        The times (s), ascending; fewer than `count` if there are fewer maxima.

    Raises
    ------
    ValueError
        If smoothing is asked for on a non-uniform grid.
    """
    t, alpha = as_series(t, alpha, "fastest_change_times")
    if len(t) < 3:
        return np.empty(0)
    if smoothing_s > 0:
        # imported here: the other metrics need numpy only, and a run that checks a scene's
        # acceptance keys against the registry should not pay for scipy.ndimage
        from scipy.ndimage import gaussian_filter1d
        dt = require_uniform(t, "fastest_change_times with smoothing")
        alpha = gaussian_filter1d(alpha, smoothing_s / dt, mode="nearest")
    rate = np.abs(np.gradient(alpha, t))
    inner = (rate[1:-1] > rate[:-2]) & (rate[1:-1] >= rate[2:])
    peaks = np.flatnonzero(inner) + 1
    chosen: list[float] = []
    for k in peaks[np.argsort(rate[peaks], kind="stable")[::-1]]:
        if len(chosen) == count:
            break
        if all(abs(t[k] - tc) >= min_separation for tc in chosen):
            chosen.append(float(t[k]))
    return np.sort(np.array(chosen))
