"""Comparison metrics: plain functions over numpy arrays (time t in s, a series x in SI units).

A model series is judged against a reference series after both are put on one time grid
(`on_common_grid`); every other function takes arrays on a single grid. `compare_series`
gathers the metrics of MODEL.md section 4's columns into table rows with stable keys, and
`check_thresholds` tests rows against a scene's acceptance limits ("w_mid_1.max_rel": 0.1).

Conventions shared by all functions:
- time integrals and time means use the trapezoid rule over the samples given, so they are
  time-weighted whatever the spacing;
- a metric that cannot be formed (too few samples, a zero normaliser, no oscillation) is nan,
  never inf, so a table of many quantities always completes; exceptions (ValueError) are
  kept for misuse: arrays of unequal shapes, times that do not increase, a non-uniform grid
  given to a spectral or smoothed metric;
- differences are model minus reference.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from ..quantities import ENERGY_METRICS, ENERGY_QUANTITY, METRIC_KEYS, ROW_KEYS, split_acceptance_key
from ..quantities import kind as column_kind

# Two time grids are "the same" when every sample agrees to this fraction of the span:
# the models write t = i * dt, so equal grids agree to rounding, far below this.
SAME_GRID_TOLERANCE = 1e-9
# A grid is uniform when its steps agree to this fraction of the mean step (a grid built
# by accumulation t += dt drifts by ~1e-13 relative, a missing sample changes it by 1).
UNIFORM_GRID_TOLERANCE = 1e-6
# The spectrum is zero-padded to at least this many times the series length: it puts
# samples of the Hann main lobe close enough together that the log-parabola is accurate.
SPECTRUM_PADDING = 8




# ----------------------------------------------------------------------------- grids

def _first_finite_run(t: np.ndarray, x: np.ndarray) -> slice:
    """The first contiguous run of samples where both t and x are finite."""
    ok = np.isfinite(t) & np.isfinite(x)
    if not ok.any():
        return slice(0, 0)
    start = int(np.argmax(ok))
    bad_after = np.flatnonzero(~ok[start:])
    stop = start + int(bad_after[0]) if bad_after.size else len(t)
    return slice(start, stop)


def _as_series(t, x, what: str) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.ndim != 1 or x.shape != t.shape:
        raise ValueError(f"{what}: t and x must be 1-D arrays of one length, got shapes {t.shape} and {x.shape}")
    return t, x


def on_common_grid(t_ref, x_ref, t_model, x_model):
    """Both series on one time grid: returns (t, x_ref, x_model, how).

    Each series is first cut to its first contiguous run of finite samples (a failed run
    keeps its partial results; a NaN inside a series ends its usable part there). Then:

    - same grid: if the two input grids have the same length and agree sample by sample to
      within SAME_GRID_TOLERANCE * (reference span), the samples are used as they are, on
      the stretch where both are finite; `how` is "same grid" (with the restricted span
      appended if non-finite samples cut it).
    - otherwise the model series is interpolated linearly onto those reference times that
      lie inside the common finite span [max(starts), min(ends)] (no extrapolation); `how`
      says so, e.g. "model interpolated linearly onto the reference's 2001 times in [0, 2] s".
      Linear interpolation of a series sampled every h adds an error of at most
      h^2 max|x''| / 8 to the model series.

    If the spans do not overlap, the returned arrays are empty (every metric of them is nan)
    and `how` gives both spans. Times must increase strictly within the finite runs.
    """
    t_ref, x_ref = _as_series(t_ref, x_ref, "reference")
    t_model, x_model = _as_series(t_model, x_model, "model")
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
    """True if the steps of t agree to UNIFORM_GRID_TOLERANCE of the mean step (and increase)."""
    dt = np.diff(np.asarray(t, dtype=float))
    if dt.size == 0:
        return False
    mean = dt.mean()
    return bool(mean > 0 and np.all(np.abs(dt - mean) <= UNIFORM_GRID_TOLERANCE * mean))


def _require_uniform(t, what: str) -> float:
    t = np.asarray(t, dtype=float)
    if not is_uniform_grid(t):
        dt = np.diff(t)
        raise ValueError(f"{what} needs a uniform time grid; steps range from {dt.min():.6g} to {dt.max():.6g} s"
                         if dt.size else f"{what} needs at least two samples")
    return float(np.mean(np.diff(t)))


# ----------------------------------------------------------------------------- errors

def time_mean(t, x) -> float:
    """(1 / (t_end - t_0)) * integral of x dt by the trapezoid rule; nan for fewer than 2 samples."""
    t, x = _as_series(t, x, "time_mean")
    if len(t) < 2 or t[-1] <= t[0]:
        return math.nan
    return float(np.trapezoid(x, t) / (t[-1] - t[0]))


def max_abs_error(x_ref, x_model) -> float:
    """max over the samples of |x_model - x_ref| (same grid); nan for no samples."""
    d = np.asarray(x_model, dtype=float) - np.asarray(x_ref, dtype=float)
    return float(np.max(np.abs(d))) if d.size else math.nan


def rms_error(t, x_ref, x_model) -> float:
    """sqrt(time_mean((x_model - x_ref)^2)): time-weighted (trapezoid) RMS of the difference.

    Time weighting makes it independent of how densely a stretch is sampled; over whole
    periods of a uniformly sampled sine, the trapezoid rule is exact.
    """
    d = np.asarray(x_model, dtype=float) - np.asarray(x_ref, dtype=float)
    return math.sqrt(time_mean(t, d * d)) if len(d) >= 2 else math.nan


def relative_to_peak(error, x_ref) -> float:
    """error / max|x_ref|: an error as a fraction of the reference's peak magnitude.

    nan (not inf, not 0) when the reference peak is 0 or the reference is empty: e.g. the
    plastic strain of an elastic scene is identically 0, and no relative error is defined
    for it; judge such a quantity by its absolute error. nan errors stay nan.
    """
    x_ref = np.asarray(x_ref, dtype=float)
    peak = float(np.max(np.abs(x_ref))) if x_ref.size else 0.0
    if not peak > 0 or not math.isfinite(peak):
        return math.nan
    return float(error) / peak


def mean_error(t, x_ref, x_model) -> float:
    """time_mean(x_model) - time_mean(x_ref) (trapezoid time means over the common grid).

    This is the quantity behind "the mean deflection grows": a permanent sag shows as a
    growing |time mean|, not as a larger mean of |x|.
    """
    return time_mean(t, x_model) - time_mean(t, x_ref)


# ----------------------------------------------------------------------------- oscillation

def _trapezoid_weights(t: np.ndarray) -> np.ndarray:
    dt = np.diff(t)
    w = np.empty_like(t)
    w[0], w[-1] = dt[0] / 2, dt[-1] / 2
    w[1:-1] = (dt[:-1] + dt[1:]) / 2
    return w


def oscillation_amplitude(t, x, detrend_degree: int = 1) -> float:
    """Amplitude of the oscillation of x about its trend over the window [t_0, t_end].

    With the Hann weight h(t) = sin^2(pi (t - t_0) / L), L = t_end - t_0, times the trapezoid
    quadrature weights: fit a polynomial of degree `detrend_degree` to x by weighted least
    squares (the trend, i.e. the running mean over the window), and return

        amplitude = sqrt(2 * sum(w r^2) / sum(w)),   r = x - trend,

    i.e. sqrt(2) times the Hann-weighted RMS about the trend. For A sin(w t + phi) + trend this
    is A up to leakage of relative size ~ pi^2 / (w L ((w L)^2 - pi^2)) (tapering the window
    edges to zero is what makes a non-integer number of periods harmless). Needs several
    periods in the window. 0 if what is left is rounding (below 1e-12 max|x|); nan if x is not
    finite or there are too few samples.
    """
    t, x = _as_series(t, x, "oscillation_amplitude")
    if len(t) < detrend_degree + 3 or not np.all(np.isfinite(x)) or t[-1] <= t[0]:
        return math.nan
    s = (t - t[0]) / (t[-1] - t[0])
    w = np.sin(np.pi * s) ** 2 * _trapezoid_weights(t)
    basis = np.vander(2.0 * s - 1.0, detrend_degree + 1)      # centred, scaled: well conditioned
    sw = np.sqrt(w)
    coef, *_ = np.linalg.lstsq(basis * sw[:, None], x * sw, rcond=None)
    r = x - basis @ coef
    amplitude = math.sqrt(2.0 * float(np.sum(w * r * r)) / float(np.sum(w)))
    # what a fit leaves of an exact polynomial is rounding, ~1e-16 of the values: no oscillation
    return amplitude if amplitude > 1e-12 * float(np.max(np.abs(x))) else 0.0


def amplitude_decay_ratio(t, x, fraction: float = 0.25, detrend_degree: int = 1) -> float:
    """oscillation_amplitude over the last `fraction` of the run / that over the first `fraction`.

    Windows: [t_0, t_0 + f T] and [t_end - f T, t_end], T = t_end - t_0, f = fraction (0 < f <= 0.5).
    Both windows have the same length and the same Hann weight, so for an exponentially
    decaying oscillation x = A exp(-lambda t) sin(w t + phi) + c + b t the envelope's variation
    inside a window affects both amplitudes by the same factor and cancels in the ratio:

        ratio = exp(-lambda (t_c,last - t_c,first)) * (1 + delta),  t_c = window centres,

    where |delta| <= eps = |K(-2 lambda + 2 i w)| / K(-2 lambda) to first order, with
    K(s) = sinh(s L / 2) k^2 / (s (s^2 + k^2)), k = 2 pi / L, L = f T (the Hann window's
    transform at the doubled frequency); for lambda L small, eps ~ pi^2 / (w L ((w L)^2 - pi^2)).
    Example: 9.4 Hz, T = 2 s, quarters (L = 0.5 s): eps ~ 4e-4.
    A ratio below 1 is decay, above 1 growth; nan if the first window has no oscillation.
    """
    if not 0 < fraction <= 0.5:
        raise ValueError(f"fraction must be in (0, 0.5], got {fraction}")
    t, x = _as_series(t, x, "amplitude_decay_ratio")
    if len(t) < 2:
        return math.nan
    span = t[-1] - t[0]
    window = fraction * span
    tol = SAME_GRID_TOLERANCE * span
    first = t <= t[0] + window + tol
    last = t >= t[-1] - window - tol
    a_first = oscillation_amplitude(t[first], x[first], detrend_degree)
    a_last = oscillation_amplitude(t[last], x[last], detrend_degree)
    if not a_first > 0:
        return math.nan
    return a_last / a_first


def dominant_frequency(t, x, min_hz: float = 0.0) -> float:
    """Frequency (Hz) of the highest spectral peak of x at or above `min_hz`.

    Method: remove the least-squares line from x, multiply by a Hann window, FFT zero-padded
    to SPECTRUM_PADDING x (next power of two of the length); take the largest local maximum
    of the magnitude at a frequency >= min_hz (so neither DC nor a band edge can win), and
    refine it by a parabola through the log-magnitudes of that bin and its two neighbours.

    Accuracy for a pure sine plus offset and trend, worst case over phases (measured at 1 kHz
    over 2 s; bin width = 1 / (n dt), the unpadded resolution): 1.2e-2 bin with 3 periods in
    the record, 3e-3 with 4, 1.3e-3 with 5, 1e-4 with 10, 3e-5 from 20 periods on; with 2
    periods 0.18 bin. Below ~10 periods the limit is the leakage of the negative-frequency
    image, above it the log-parabola's own bias at this padding. A decaying sine's magnitude
    spectrum is symmetric about its (damped) frequency, so that is what is found, to an
    accuracy set by the periods within the decay time rather than within the record.

    The grid must be uniform (ValueError otherwise). nan if no local maximum is in band or x
    has no variation about its line (e.g. an identically zero plastic strain).
    Note: w_mid of a swinging pendulum carries the slow swing as well as the vibration;
    pass min_hz above the swing's frequency to get the vibration's, and a few bins above it:
    a strong slow component's Hann sidelobes (-31 dB at 2.5 bins, falling as the cube of
    the distance) are local maxima too and can outrank a weak vibration just above min_hz.
    """
    t, x = _as_series(t, x, "dominant_frequency")
    dt = _require_uniform(t, "dominant_frequency")
    n = len(t)
    if n < 8 or not np.all(np.isfinite(x)):
        return math.nan
    s = t - t[0]
    residual = x - np.polyval(np.polyfit(s, x, 1), s)
    if not np.max(np.abs(residual)) > 1e-12 * np.max(np.abs(x)):
        return math.nan
    n_fft = SPECTRUM_PADDING * (1 << int(math.ceil(math.log2(n))))
    magnitude = np.abs(np.fft.rfft(residual * np.hanning(n), n_fft))
    freqs = np.fft.rfftfreq(n_fft, dt)
    is_peak = np.zeros(magnitude.shape, dtype=bool)
    is_peak[1:-1] = (magnitude[1:-1] > magnitude[:-2]) & (magnitude[1:-1] >= magnitude[2:])
    candidates = np.flatnonzero(is_peak & (freqs >= min_hz))
    if candidates.size == 0:
        return math.nan
    k = int(candidates[np.argmax(magnitude[candidates])])
    a, b, c = np.log(np.maximum(magnitude[k - 1:k + 2], np.finfo(float).tiny))
    curvature = a - 2.0 * b + c
    offset = 0.5 * (a - c) / curvature if curvature < 0 else 0.0
    return float((k + offset) * (freqs[1] - freqs[0]))


# ----------------------------------------------------------------------------- timing

def peak_time(t, x) -> float:
    """The time of max |x| (the first sample attaining it); nan if x is identically 0.

    Resolution is the sampling interval. A plastic strain that grows in episodes and then
    stays reaches its max at the end of its last growth episode, which this returns.
    Shift = peak_time(model) - peak_time(reference).
    """
    t, x = _as_series(t, x, "peak_time")
    if not t.size:
        return math.nan
    a = np.abs(x)
    k = int(np.nanargmax(a)) if np.any(np.isfinite(a)) else 0
    return float(t[k]) if a[k] > 0 else math.nan


def fastest_growth_time(t, x) -> float:
    """The time of max |dx/dt|, dx/dt by np.gradient (second order inside, first at the ends).

    For plastic strain: the instant the fibre yields fastest. nan if x is constant.
    A single differentiation of an integrated history needs no smoothing.
    """
    t, x = _as_series(t, x, "fastest_growth_time")
    if len(t) < 2:
        return math.nan
    rate = np.abs(np.gradient(x, t))
    k = int(np.nanargmax(rate)) if np.any(np.isfinite(rate)) else 0
    return float(t[k]) if rate[k] > 0 else math.nan


def angular_acceleration(t, omega) -> np.ndarray:
    """d omega / dt by np.gradient with edge_order=2: second-order central differences inside
    (error h^2 omega''' / 6 on a uniform grid), second-order one-sided at both ends. No smoothing."""
    t, omega = _as_series(t, omega, "angular_acceleration")
    return np.gradient(omega, t, edge_order=2)


def fastest_change_times(t, alpha, count: int = 2, min_separation: float = 0.1,
                         smoothing_s: float = 0.01) -> np.ndarray:
    """Times (ascending) of the `count` largest local maxima of |d alpha / dt|, at least
    `min_separation` s apart.

    alpha is an angular acceleration, itself a derivative of the recorded omega, so d alpha / dt
    is a second derivative of the output: the beams' bending vibration (tens of Hz, real
    physics, not noise) gives it wiggles as large as the events looked for. So alpha is first
    smoothed by a Gaussian of standard deviation `smoothing_s` (0 disables it; needs a uniform
    grid), whose gain exp(-(2 pi f sigma)^2 / 2) at sigma = 10 ms is 0.96 at 2 Hz, 0.84 at 9.4
    Hz, < 0.05 above 40 Hz; a symmetric smoothing moves no isolated symmetric peak. Then
    |d alpha / dt| by np.gradient; local maxima are interior samples higher than the left
    neighbour and not lower than the right one (the ends of the record, where a one-sided
    derivative and the smoothing's edge handling are least reliable, never count); they are
    taken greedily from the highest, skipping any closer than min_separation to one taken.
    Returns fewer than `count` times if there are fewer maxima.
    To look in part of the run only, pass the slice of t and alpha.
    """
    t, alpha = _as_series(t, alpha, "fastest_change_times")
    if len(t) < 3:
        return np.empty(0)
    if smoothing_s > 0:
        dt = _require_uniform(t, "fastest_change_times with smoothing")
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


# ----------------------------------------------------------------------------- energy

ENERGY_PARTS = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_load")


@dataclass(frozen=True)
class EnergyBalance:
    """residual = max_t |E_total(t) - E_total(0)|; relative = residual / exchanged;
    exchanged = max_t |E_grav(t) - E_grav(0)|, or if gravity is absent or does no work, the
    largest max_t |E_k(t) - E_k(0)| over the parts of ENERGY_PARTS; exchanged_by names it."""
    residual: float
    exchanged: float
    relative: float
    exchanged_by: str


def energy_balance_residual(t, series: dict, include_numerical: bool = True) -> EnergyBalance:
    """Drift of the total energy, absolute and relative to the energy exchanged.

    E_total(t) = E_kin + E_grav + E_elastic + E_plastic [+ E_numerical] [+ E_load] [- W_ext],
    formed here from the parts (absent parts count as 0), not read from an E_total column:
      - E_plastic is the plastic work dissipated so far (>= 0, grows);
      - E_load is the POTENTIAL of the applied end loads, -F.r - M psi (modal_model/loads.py),
        i.e. minus the work the loads have done (for constant loads), so it is added; this
        is how modal_model/model.py forms its E_total = E_kin + E_grav + E_elastic +
        E_plastic + E_load (its E_numerical is 0);
      - E_numerical is an integrator's own dissipation closing the balance; the FE reference
        (fem_reference/energy.py) defines it as E_mech(0) + W_ext - E_mech, so its E_total =
        E_mech(0) + W_ext: constant without loads, growing by the loads' work with them.
        Give the work done ON the system by loads and clamps as series["W_ext"] to have it
        subtracted; include_numerical=False leaves E_numerical out, so that an FE run's
        residual shows its integrator's dissipation instead of zero.
    Energy datums (E_grav from the origin or from the initial state) do not matter: only
    changes from t = 0 enter.
    """
    t = np.asarray(t, dtype=float)
    parts = {k: np.asarray(series[k], dtype=float) for k in ENERGY_PARTS if k in series}
    total = np.zeros_like(t)
    for v in parts.values():
        total = total + v
    if include_numerical and "E_numerical" in series:
        total = total + np.asarray(series["E_numerical"], dtype=float)
    if "W_ext" in series:
        total = total - np.asarray(series["W_ext"], dtype=float)
    if total.size == 0:
        return EnergyBalance(math.nan, math.nan, math.nan, "none")
    residual = float(np.max(np.abs(total - total[0])))
    exchanged_by_part = {k: float(np.max(np.abs(v - v[0]))) for k, v in parts.items()}
    if exchanged_by_part.get("E_grav", 0.0) > 0:
        by = "E_grav"
    elif exchanged_by_part and max(exchanged_by_part.values()) > 0:
        by = max(exchanged_by_part, key=exchanged_by_part.get)
    else:
        return EnergyBalance(residual, 0.0, math.nan, "none")
    exchanged = exchanged_by_part[by]
    return EnergyBalance(residual, exchanged, residual / exchanged, by)


# ----------------------------------------------------------------------------- tables

def _difference(model_value, ref_value):
    return model_value - ref_value if model_value is not None and ref_value is not None else None


def compare_series(t_ref, ref: dict, t_model, model: dict, columns, *,
                   min_frequency_hz: float | None = None, curves: bool = False) -> list[dict]:
    """One row per column name: the metrics of the model's series against the reference's.

    Every row has all of ROW_KEYS; a metric that does not apply to the quantity is None,
    one that applies but cannot be formed is nan. On the common grid of `on_common_grid`
    (its `how` is the row's "grid"), all quantities get:
      max_abs = max|model - ref|, max_rel = max_abs / max|ref|,
      rms_abs = time-weighted RMS of model - ref, rms_rel = rms_abs / max|ref|
        (relative ones nan when max|ref| = 0),
      mean_ref, mean_model = trapezoid time means, mean_error = mean_model - mean_ref;
    oscillating quantities (theta, omega, w_mid, M_mid and extra-probe w/M columns) also:
      decay_ref, decay_model = amplitude_decay_ratio (last quarter / first quarter),
      freq_ref_hz, freq_model_hz = dominant_frequency at or above min_frequency_hz,
      freq_diff_hz = freq_model_hz - freq_ref_hz (frequency difference, model minus reference);
      min_frequency_hz defaults to 3 / (common span): a peak with fewer than three periods
      in the record is the slow swing, not a vibration, and is resolved to no better than
      1e-2 of a spectral bin anyway;
    plastic strains (eps_p_*) also:
      peak_time_ref, peak_time_model = time of max |eps_p|, peak_time_shift = model - ref,
      growth_time_ref, growth_time_model = time of max |d eps_p / dt|, growth_time_shift.
    curves: the series run over a load factor, not time (a static analysis): only the
    amplitude metrics and means along the curve apply.
    Columns missing from either dict get a row whose "notes" say so and whose metrics are nan.
    "notes" is a list of strings explaining nan values that are not self-evident.
    """
    rows = []
    for name in columns:
        row = {key: None for key in ROW_KEYS}
        row["quantity"] = name
        row["notes"] = []
        kind = "other" if curves else column_kind(name)
        applicable = ["max_abs", "max_rel", "rms_abs", "rms_rel", "mean_ref", "mean_model", "mean_error"]
        if kind == "oscillating":
            applicable += ["decay_ref", "decay_model", "freq_ref_hz", "freq_model_hz", "freq_diff_hz"]
        elif kind == "plastic":
            applicable += ["peak_time_ref", "peak_time_model", "peak_time_shift",
                           "growth_time_ref", "growth_time_model", "growth_time_shift"]
        missing = [side for side, d in (("reference", ref), ("model", model)) if name not in d]
        if missing:
            row.update({key: math.nan for key in applicable})
            row["grid"] = "not compared"
            row["notes"].append(f"column missing from the {' and '.join(missing)}")
            rows.append(row)
            continue
        t, xr, xm, how = on_common_grid(t_ref, ref[name], t_model, model[name])
        row["grid"] = how
        err_max = max_abs_error(xr, xm)
        err_rms = rms_error(t, xr, xm)
        row.update(max_abs=err_max, max_rel=relative_to_peak(err_max, xr),
                   rms_abs=err_rms, rms_rel=relative_to_peak(err_rms, xr),
                   mean_ref=time_mean(t, xr), mean_model=time_mean(t, xm))
        row["mean_error"] = row["mean_model"] - row["mean_ref"]
        if xr.size and not np.max(np.abs(xr)) > 0:
            row["notes"].append("reference is identically 0: relative errors undefined")
        if kind == "oscillating":
            row["decay_ref"] = amplitude_decay_ratio(t, xr)
            row["decay_model"] = amplitude_decay_ratio(t, xm)
            span = t[-1] - t[0] if t.size > 1 else 0.0
            f_min = min_frequency_hz if min_frequency_hz is not None else (3.0 / span if span > 0 else 0.0)
            try:
                row["freq_ref_hz"] = dominant_frequency(t, xr, f_min)
                row["freq_model_hz"] = dominant_frequency(t, xm, f_min)
            except ValueError as e:
                row["freq_ref_hz"] = row["freq_model_hz"] = math.nan
                row["notes"].append(str(e))
            row["freq_diff_hz"] = _difference(row["freq_model_hz"], row["freq_ref_hz"])
        elif kind == "plastic":
            row["peak_time_ref"], row["peak_time_model"] = peak_time(t, xr), peak_time(t, xm)
            row["peak_time_shift"] = _difference(row["peak_time_model"], row["peak_time_ref"])
            row["growth_time_ref"], row["growth_time_model"] = fastest_growth_time(t, xr), fastest_growth_time(t, xm)
            row["growth_time_shift"] = _difference(row["growth_time_model"], row["growth_time_ref"])
        for key in METRIC_KEYS:
            if row[key] is not None:
                row[key] = float(row[key])
        rows.append(row)
    return rows


def check_thresholds(rows: list[dict], thresholds: dict) -> list[dict]:
    """The acceptance limits that are not met, as dicts {quantity, metric, value, limit, reason}.

    A threshold key is "<quantity>.<metric>" (split at the last dot, so quantity names with
    dots, like w_at_0.25_1, work), e.g. {"w_mid_1.max_rel": 0.1}. Each limit is an upper bound
    on |value|: it is met iff |value| <= limit (so a signed metric such as peak_time_shift or
    freq_diff_hz is bounded in magnitude). It fails with a reason when the value exceeds the
    limit, is nan, is None (not computed for that quantity), the metric key is unknown, or no
    row has that quantity. An empty list means every limit is met.
    """
    by_quantity = {row["quantity"]: row for row in rows}
    failures = []
    for key, limit in thresholds.items():
        try:
            quantity, metric = split_acceptance_key(key)
        except ValueError as e:
            failures.append({"quantity": key, "metric": None, "value": None, "limit": float(limit),
                             "reason": str(e)})
            continue
        failure = {"quantity": quantity, "metric": metric, "value": None, "limit": float(limit)}
        known = ENERGY_METRICS if quantity == ENERGY_QUANTITY else METRIC_KEYS
        if metric not in known:
            failures.append({**failure, "reason": f"unknown metric {metric!r}; known: {', '.join(known)}"})
            continue
        row = by_quantity.get(quantity)
        if row is None:
            failures.append({**failure, "reason": f"no row for quantity {quantity!r}"})
            continue
        value = row.get(metric)
        failure["value"] = value
        if value is None:
            failures.append({**failure, "reason": f"{metric} is not computed for {quantity}"})
        elif not math.isfinite(value):
            failures.append({**failure, "reason": f"{metric} is {value} (cannot be checked against a limit)"})
        elif abs(value) > limit:
            failures.append({**failure, "reason": f"|{metric}| = {abs(value):.6g} > {limit:.6g}"})
    return failures
