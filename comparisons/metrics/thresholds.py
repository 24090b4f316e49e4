"""Acceptance keys, "<quantity>.<metric>" = limit: whether a key can be checked, and which limits
a comparison's rows do not meet."""
from __future__ import annotations

import math

from ..quantities import ENERGY_QUANTITY, split_acceptance_key
from .registry import ALIASES, canonical, known_metrics


def acceptance_problem(key: str, quantities) -> str | None:
    """Why an acceptance key cannot be checked against these compared quantities.

    Parameters
    ----------
    key : str
        "<quantity>.<metric>", e.g. "w_mid_1.max_rel" or "energy.judged_rel_residual" (or an
        old name of an energy metric, `registry.ALIASES`).
    quantities : sequence of str
        The columns the scene compares.

    Returns
    -------
    str or None
        The problem and what to write instead, or None for a key that can be checked.
    """
    try:
        quantity, metric = split_acceptance_key(key)
    except ValueError as e:
        return f"{e}; write for example \"w_mid_1.max_rel\" = 0.1"
    known = known_metrics(quantity)
    if quantity == ENERGY_QUANTITY:
        if canonical(quantity, metric) not in known:
            return (f"unknown energy metric {metric!r}; choose one of {', '.join(known)} (the old names "
                    f"{', '.join(ALIASES)} are accepted for them)")
        return None
    if quantity not in quantities:
        return (f"unknown quantity {quantity!r}; write \"<quantity>.<metric>\" with a quantity among "
                f"{', '.join(quantities)} or {ENERGY_QUANTITY}")
    if metric not in known:
        return f"unknown metric {metric!r}; choose one of {', '.join(known)}"
    return None


def check_thresholds(rows: list[dict], thresholds: dict) -> list[dict]:
    """The acceptance limits that are not met.

    A threshold key is "<quantity>.<metric>" (split at the last dot, so quantity names with
    dots, like w_at_0.25_1, work), e.g. {"w_mid_1.max_rel": 0.1}; an energy metric may be given
    by its old name (`registry.ALIASES`), and its failure names the metric as the registry does. Each limit is an upper bound
    on |value|: it is met iff |value| <= limit (so a signed metric such as peak_time_shift or
    freq_diff_hz is bounded in magnitude).

    Parameters
    ----------
    rows : list of dict
        A comparison's rows (`tables.compare_series`), and the row of quantity "energy".
    thresholds : dict of str to float
        Acceptance key -> limit.

    Returns
    -------
    list of dict
        One {quantity, metric, value, limit, reason} per limit not met: the value exceeds
        the limit, is nan, is None (not computed for that quantity), the metric is unknown,
        or no row has that quantity. Empty if every limit is met.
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
        metric = canonical(quantity, metric)
        failure = {"quantity": quantity, "metric": metric, "value": None, "limit": float(limit)}
        known = known_metrics(quantity)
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
