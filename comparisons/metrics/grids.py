"""Two series on one time grid, and the checks every metric makes of its arrays.

A model series is judged against a reference series once both are on one grid
(`on_common_grid`); every other metric takes arrays on a single grid.
"""
from __future__ import annotations

import numpy as np

# Two time grids are "the same" when every sample agrees to this fraction of the span:
# the models write t = i * dt, so equal grids agree to rounding, far below this.
SAME_GRID_TOLERANCE = 1e-9
# A grid is uniform when its steps agree to this fraction of the mean step (a grid built
# by accumulation t += dt drifts by ~1e-13 relative, a missing sample changes it by 1).
UNIFORM_GRID_TOLERANCE = 1e-6


def as_series(t, x, what: str) -> tuple[np.ndarray, np.ndarray]:
    """Times and values as float arrays of one length.

    Parameters
    ----------
    t, x : array_like
        Times (s) and the values of a series at them.
    what : str
        The caller's name, for the message.

    Returns
    -------
    t, x : numpy.ndarray
        1-D float arrays.

    Raises
    ------
    ValueError
        If either is not 1-D or their shapes differ.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.ndim != 1 or x.shape != t.shape:
        raise ValueError(f"{what}: t and x must be 1-D arrays of one length, got shapes {t.shape} and {x.shape}")
    return t, x


def _first_finite_run(t: np.ndarray, x: np.ndarray) -> slice:
    """The first contiguous run of samples where both t and x are finite."""
    ok = np.isfinite(t) & np.isfinite(x)
    if not ok.any():
        return slice(0, 0)
    start = int(np.argmax(ok))
    bad_after = np.flatnonzero(~ok[start:])
    stop = start + int(bad_after[0]) if bad_after.size else len(t)
    return slice(start, stop)


def on_common_grid(t_ref, x_ref, t_model, x_model):
    """Both series on one time grid.

    Each series is first cut to its first contiguous run of finite samples (a failed run
    keeps its partial results; a NaN inside a series ends its usable part there). Then:

    - same grid: if the two input grids have the same length and agree sample by sample to
      within SAME_GRID_TOLERANCE * (reference span), the samples are used as they are, on
      the stretch where both are finite; `how` is "same grid" (with the restricted span
      appended if non-finite samples cut it).
    - otherwise the model series is interpolated linearly onto those reference times that
      lie inside the common finite span [max(starts), min(ends)] (no extrapolation); `how`
      says so, e.g. "model interpolated linearly onto the reference's 2001 times in [0, 2] s".

    Parameters
    ----------
    t_ref, x_ref : array_like
        The reference's times (s) and series.
    t_model, x_model : array_like
        The model's times (s) and series.

    Returns
    -------
    t, x_ref, x_model : numpy.ndarray
        The common times and both series on them (new arrays); empty if the spans do not
        overlap, so that every metric of them is nan.
    how : str
        How the grid was made, or why it is empty (then naming both spans).

    Raises
    ------
    ValueError
        If times do not increase strictly within the finite runs.

    Notes
    -----
    Linear interpolation of a series sampled every h adds an error of at most
    h^2 max|x''| / 8 to the model series.
    """
    t_ref, x_ref = as_series(t_ref, x_ref, "reference")
    t_model, x_model = as_series(t_model, x_model, "model")
    run_ref, run_model = _first_finite_run(t_ref, x_ref), _first_finite_run(t_model, x_model)
    for name, t, run in (("reference", t_ref, run_ref), ("model", t_model, run_model)):
        if np.any(np.diff(t[run]) <= 0):
            raise ValueError(f"{name} times must increase strictly")
    finite_t = t_ref[np.isfinite(t_ref)]
    span = float(finite_t[-1] - finite_t[0]) if finite_t.size > 1 else 0.0
    tol = SAME_GRID_TOLERANCE * (span if span > 0 else 1.0)

    empty = np.empty(0)
    if run_ref.stop <= run_ref.start or run_model.stop <= run_model.start:
        return empty, empty, empty.copy(), "no common time span: a series has no finite samples"

    with np.errstate(invalid="ignore"):
        same = len(t_ref) == len(t_model) and bool(np.all(np.abs(t_ref - t_model)[
            max(run_ref.start, run_model.start):min(run_ref.stop, run_model.stop)] < tol))
    if same:
        common = slice(max(run_ref.start, run_model.start), min(run_ref.stop, run_model.stop))
        if common.stop <= common.start:
            return empty, empty, empty.copy(), "same grid, but no sample is finite in both series"
        t = t_ref[common]
        how = "same grid"
        if common.start > 0 or common.stop < len(t_ref):
            how += f", restricted by non-finite samples to the {len(t)} times in [{t[0]:g}, {t[-1]:g}] s"
        return t.copy(), x_ref[common].copy(), x_model[common].copy(), how

    tr, xr = t_ref[run_ref], x_ref[run_ref]
    tm, xm = t_model[run_model], x_model[run_model]
    lo, hi = max(tr[0], tm[0]), min(tr[-1], tm[-1])
    if hi < lo - tol:
        return empty, empty, empty.copy(), (f"no common time span: reference [{tr[0]:g}, {tr[-1]:g}] s, "
                                            f"model [{tm[0]:g}, {tm[-1]:g}] s")
    inside = (tr >= lo - tol) & (tr <= hi + tol)
    t = tr[inside]
    # np.interp holds the end values outside [tm[0], tm[-1]]: only the tolerance overhang uses that
    x_model_on_t = np.interp(t, tm, xm)
    how = f"model interpolated linearly onto the reference's {len(t)} times in [{lo:g}, {hi:g}] s"
    return t.copy(), xr[inside].copy(), x_model_on_t, how


def is_uniform_grid(t) -> bool:
    """Whether the steps of t agree to UNIFORM_GRID_TOLERANCE of the mean step.

    Parameters
    ----------
    t : array_like
        Times (s).

    Returns
    -------
    bool
        True for at least two samples, increasing, evenly spaced.
    """
    dt = np.diff(np.asarray(t, dtype=float))
    if dt.size == 0:
        return False
    mean = dt.mean()
    return bool(mean > 0 and np.all(np.abs(dt - mean) <= UNIFORM_GRID_TOLERANCE * mean))


def require_uniform(t, what: str) -> float:
    """The step of a uniform grid.

    Parameters
    ----------
    t : array_like
        Times (s).
    what : str
        The metric that needs the uniform grid, for the message.

    Returns
    -------
    float
        The mean step (s).

    Raises
    ------
    ValueError
        If the grid is not uniform, naming the smallest and largest steps.
    """
    t = np.asarray(t, dtype=float)
    if not is_uniform_grid(t):
        dt = np.diff(t)
        raise ValueError(f"{what} needs a uniform time grid; steps range from {dt.min():.6g} to {dt.max():.6g} s"
                         if dt.size else f"{what} needs at least two samples")
    return float(np.mean(np.diff(t)))
