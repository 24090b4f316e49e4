"""The span a comparison judges: from the start to where the first of its runs left its model's
validity. What follows is outside what that model represents; a divergent tail (a zero-order
spin-up beam grows to 1e20 m) would otherwise decide every metric, finding and axis.

It reads runs as data: anything with ``t``, ``series`` and ``violation`` (a result file's
`runs.results.Result`, a model's `models.protocol.RunOutput`).
"""
from __future__ import annotations

import numpy as np


def invalid_from(run) -> float | None:
    """Where ``run`` left its model's validity.

    Parameters
    ----------
    run : Result or RunOutput
        A run with a ``violation`` (None, or a dict with its ``t``).

    Returns
    -------
    float or None
        The violation's t (s; a step fraction in a static analysis), None for a valid run.
    """
    violation = getattr(run, "violation", None)
    return None if violation is None else float(violation["t"])


def valid_until(*runs) -> float | None:
    """The first instant at which any of ``runs`` left its validity, or None where all stayed valid.

    Parameters
    ----------
    *runs
        Runs of one scene (the judged one, its reference).

    Returns
    -------
    float or None
        The earliest of their violations' t (s; a step fraction in a static analysis).
    """
    times = [t for t in map(invalid_from, runs) if t is not None]
    return min(times) if times else None


def valid_part(run, until: float | None) -> tuple[np.ndarray, dict]:
    """The part of a run that a comparison judges.

    Parameters
    ----------
    run : Result or RunOutput
        A run with ``t`` and ``series``.
    until : float or None
        The end of the judged span (`valid_until`); None for the whole run.

    Returns
    -------
    t : numpy.ndarray
        The times at or before ``until``.
    series : dict of str to numpy.ndarray
        Every series at those times.
    """
    t = np.asarray(run.t)
    if until is None:
        return t, run.series
    keep = t <= until
    return t[keep], {k: np.asarray(v)[keep] for k, v in run.series.items()}


def beyond(run, until: float | None, columns) -> dict | None:
    """What ``run`` does after ``until``, summarised for a reader: not judged, only described.

    Parameters
    ----------
    run : Result or RunOutput
        A run with t and series.
    until : float or None
        The end of the judged span.
    columns : sequence of str
        The compared columns.

    Returns
    -------
    dict or None
        None where nothing of the run lies after ``until``; else {"from", "to" (s), "column" (the
        column that grows most against its own largest |value| within the span), "ratio" (that
        growth, inf where the span's peak is zero), "peak" (its largest |value| after ``until``),
        "nonfinite_from" (the first t after ``until`` with a value that is not finite, or None)}.
    """
    t = np.asarray(run.t)
    if until is None or not len(t) or t[-1] <= until:
        return None
    inside, after = t <= until, t > until
    worst, nonfinite = None, None
    for col in columns:
        if col not in run.series:
            continue
        x = np.asarray(run.series[col], float)
        bad = after & ~np.isfinite(x)
        if bad.any():
            first = float(t[bad][0])
            nonfinite = first if nonfinite is None else min(nonfinite, first)
        tail = np.abs(x[after & np.isfinite(x)])
        if not tail.size:
            continue
        head = np.abs(x[inside & np.isfinite(x)])
        peak_in = float(head.max()) if head.size else 0.0
        peak = float(tail.max())
        ratio = peak / peak_in if peak_in > 0 else (np.inf if peak > 0 else 1.0)
        if worst is None or ratio > worst["ratio"]:
            worst = {"column": col, "ratio": ratio, "peak": peak}
    return {"from": float(until), "to": float(t[-1]), **(worst or {"column": None, "ratio": np.nan, "peak": np.nan}),
            "nonfinite_from": nonfinite}
