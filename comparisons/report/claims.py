"""The paper's claims (MODEL.md section 1), each evaluated on both models' comparisons, over the
span where both runs of a comparison are valid (`metrics.spans`), as the metrics are."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..metrics import compare
from ..metrics.errors import time_mean
from ..metrics.oscillation import amplitude_decay_ratio, dominant_frequency
from ..metrics.registry import JUDGED as JUDGED_ROLE, REFERENCE as REFERENCE_ROLE
from ..metrics.spans import valid_part
from ..registry import compared_pair

JUDGED, REFERENCE = compared_pair()      # the model judged, and its reference

PAIRS = (("paper_single_elastic", "paper_single_epp"), ("paper_double_elastic", "paper_double_epp"))


def run_of(comparison, model: str):
    """The result of ``model`` in a comparison: the judged one or its reference.

    Parameters
    ----------
    comparison : ComparedResults
        A comparison, with ``judged`` and ``reference`` results.
    model : str
        The judged model's name (``JUDGED``), or any other for the reference.

    Returns
    -------
    Result
        The judged result for ``JUDGED``, the reference otherwise.
    """
    return comparison.judged if model == JUDGED else comparison.reference


def judged_run(comparison, model: str):
    """The part of ``model``'s run that a claim may read: t and series up to the comparison's ``valid_until``.

    Parameters
    ----------
    comparison : ComparedResults
        A comparison.
    model : str
        The judged model's name (``JUDGED``), or any other for the reference.

    Returns
    -------
    types.SimpleNamespace
        ``t`` and ``series`` up to ``valid_until``; all of the run where both runs stayed valid.
    """
    t, series = valid_part(run_of(comparison, model), getattr(comparison, "valid_until", None))
    return SimpleNamespace(t=t, series=series)


def paper_claims(pages: list) -> list[dict]:
    """Each claim of MODEL.md section 1, evaluated on each model; rows of the index's claims table.

    A claim that a rigid body can make (the angular acceleration's fast changes) is evaluated on
    the results beside the pair too, under their names; the others concern deformation and
    plasticity, which a rigid body has not. A claim is evaluated only where the report holds the
    scenes it needs (an elastic scene and its elasto-plastic twin, ``PAIRS``).

    Parameters
    ----------
    pages : list of ScenePage
        The report's scene pages that hold a comparison.

    Returns
    -------
    list of dict
        Per claim: "claim" (its text) and, per model's name, (holds, the figures it was judged on).
    """
    found = {p.scene.name: p.comparison for p in pages}
    beside = {p.scene.name: {n: c for n, c in (p.beside or {}).items() if not isinstance(c, str)} for p in pages}
    claims = []
    for elastic, plastic in PAIRS:
        if elastic not in found or plastic not in found:
            continue
        ce, cp = found[elastic], found[plastic]
        for q in ("w_mid_1", "M_mid_1"):
            per = {}
            for m in (JUDGED, REFERENCE):
                a = abs(time_mean(judged_run(ce, m).t, judged_run(ce, m).series[q]))
                b = abs(time_mean(judged_run(cp, m).t, judged_run(cp, m).series[q]))
                per[m] = (b > a, f"|mean| {a:.3g} → {b:.3g}")
            claims.append({"claim": f"{plastic}: |mean({q})| grows with plasticity", **per})
        per = {}
        for m in (JUDGED, REFERENCE):
            de = amplitude_decay_ratio(judged_run(ce, m).t, judged_run(ce, m).series["w_mid_1"])
            dp = amplitude_decay_ratio(judged_run(cp, m).t, judged_run(cp, m).series["w_mid_1"])
            per[m] = (dp < de, f"decay ratio {de:.3g} → {dp:.3g}")
        claims.append({"claim": f"{plastic}: the w_mid_1 vibration amplitude decays with plasticity", **per})
        per = {}
        floor = compare.vibration_floor_hz(cp.scene)
        for m in (JUDGED, REFERENCE):
            fe = dominant_frequency(judged_run(ce, m).t, judged_run(ce, m).series["w_mid_1"], min_hz=floor)
            fp = dominant_frequency(judged_run(cp, m).t, judged_run(cp, m).series["w_mid_1"], min_hz=floor)
            change = (fp - fe) / fe
            per[m] = (abs(change) < 0.05, f"{fe:.4g} Hz → {fp:.4g} Hz ({100 * change:+.2g}%)")
        claims.append({"claim": f"{plastic}: plasticity barely changes the w_mid_1 frequency (< 5%)", **per})
    if "paper_double_epp" in found:
        c = found["paper_double_epp"]
        for fibre in ("bot", "top"):
            per = {}
            for m in (JUDGED, REFERENCE):
                r = judged_run(c, m)
                inner = float(np.max(np.abs(r.series[f"eps_p_{fibre}_1"])))
                outer = float(np.max(np.abs(r.series[f"eps_p_{fibre}_2"])))
                per[m] = (inner > outer, f"inner {inner:.3g}, outer {outer:.3g}")
            claims.append({"claim": f"paper_double_epp: inner midspan plastic strain ({fibre} fibre) exceeds "
                                    f"the outer beam's", **per})
        per = {}
        runs = [(JUDGED, c.fast_changes.get(JUDGED_ROLE, [])), (REFERENCE, c.fast_changes.get(REFERENCE_ROLE, []))]
        runs += [(name, other.fast_changes.get(JUDGED_ROLE, []))
                 for name, other in beside["paper_double_epp"].items()]
        for m, times in runs:
            ts = sorted(times)
            near = all(min(abs(t - p) for t in ts) < 0.05 for p in compare.PAPER_FAST_CHANGE_TIMES) if ts else False
            per[m] = (near, "fastest at " + ", ".join(f"{t:.3f}" for t in ts) + " s")
        claims.append({"claim": "paper_double_epp: the outer beam's angular acceleration changes fastest near "
                                "0.6 s and 0.91 s (within 0.05 s)", **per})
        per = {}
        for m in (JUDGED, REFERENCE):
            r = judged_run(c, m)
            shares = [growth_near(r.t, r.series[f"eps_p_{f}_{i}"], compare.PAPER_FAST_CHANGE_TIMES, 0.05)
                      for i in (1, 2) for f in ("bot", "top")]
            shares = [s for s in shares if s is not None]
            yields_at_both = bool(shares) and all(min(s) > 0.01 for s in shares)
            per[m] = (yields_at_both, "share of each midspan fibre's plastic strain change within 0.05 s of "
                      "0.6 s / 0.91 s: " + "; ".join(f"{100 * a:.0f}% / {100 * b:.0f}%" for a, b in shares))
        claims.append({"claim": "paper_double_epp: the midspan fibres yield near those instants (more than 1% of "
                                "each one's plastic strain change within 0.05 s of each)", **per})
    return claims


def growth_near(t, x, instants, window: float):
    """Per instant, the share of the total variation of x that happens within ``window`` of it.

    Parameters
    ----------
    t : numpy.ndarray
        The times (s).
    x : array_like
        A fibre's plastic strain history at those times.
    instants : sequence of float
        The instants (s).
    window : float
        The half width of the window about each (s).

    Returns
    -------
    list of float or None
        Per instant, the share in [0, 1] (by the midpoints of the sample intervals); None for a
        fibre that never yields.
    """
    dx = np.abs(np.diff(np.asarray(x, float)))
    total = dx.sum()
    if total == 0:
        return None
    mid = 0.5 * (t[1:] + t[:-1])
    return [float(dx[np.abs(mid - s) <= window].sum() / total) for s in instants]
