"""Two result files' runs compared: the metrics of their series, with the results themselves,
which a page shows beside them (status, validity, statistics, options, snapshots)."""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .. import registry
from ..metrics.compare import Comparison, compare_scene
from ..metrics.spans import beyond, valid_part, valid_until
from ..runs.results import Result
from ..scenes.reader import Scene


@dataclass(kw_only=True)
class ComparedResults(Comparison):
    """A `Comparison` and the two results it was computed from.

    Parameters
    ----------
    scene : Scene
        The scene both runs simulate.
    columns : list of str
        The compared columns.
    rows : list of dict
        Their metrics over the judged span (`tables.compare_series`).
    grid : str
        How the two time grids were made one.
    energy : dict of str to EnergyBalance
        Each run's energy balance by its role, ``registry.JUDGED`` and ``registry.REFERENCE``;
        empty for a static analysis.
    fast_changes : dict of str to list of float, optional
        By role, the times (s) the outer beam's angular acceleration changes fastest.
    failures : list of dict, optional
        The acceptance limits not met.
    names : dict of str to str, optional
        By role, the name of what ran it (a model's, or an imported result's).
    judged : Result
        The judged run's result.
    reference : Result
        The reference's result.
    valid_until : float or None
        Where the first of the two left its model's validity: the metrics judge the series up to
        there only (what follows is outside what the model represents, and a divergent tail would
        otherwise decide every figure). None where both stayed valid.
    """
    judged: Result
    reference: Result
    valid_until: float | None = None


def compare_results(scene: Scene, judged: Result, reference: Result) -> ComparedResults:
    """`metrics.compare.compare_scene` of two results the caller has read, over the span where both are valid.

    The span is up to where the first of them left its validity (`metrics.spans`).

    Parameters
    ----------
    scene : Scene
        The scene both results simulate (their provenance checked by the caller).
    judged, reference : Result
        The judged run and the reference.

    Returns
    -------
    ComparedResults
        The comparison of their valid parts, with both results and ``valid_until``.
    """
    until = valid_until(judged, reference)
    cmp = compare_scene(scene, *valid_part(judged, until), *valid_part(reference, until),
                        names=(judged.model, reference.model))
    return ComparedResults(**{f.name: getattr(cmp, f.name) for f in fields(cmp)}, judged=judged, reference=reference,
                           valid_until=until)


def judged_span(c: ComparedResults) -> str:
    """Over which span the metrics were taken, in words, for a metric table.

    Parameters
    ----------
    c : ComparedResults
        The comparison.

    Returns
    -------
    str
        "over t from 0 to T s, the whole common run", or "... only, where the <model> left its
        validity (of T s run)".
    """
    static = c.scene.analysis.static
    unit = "" if static else " s"
    var = "step fraction" if static else "t"
    ends = [float(r.t[-1]) for r in (c.judged, c.reference) if len(r.t)]
    end = min(ends) if ends else 0.0
    if c.valid_until is None:
        return f"over {var} from 0 to {end:.4g}{unit}, the whole common run"
    who = [title for title, r in _titled(c) if r.violation is not None and float(r.violation["t"]) == c.valid_until]
    return (f"over {var} from 0 to {min(c.valid_until, end):.4g}{unit} only, where the "
            f"{' and the '.join(who) or 'first run'} left its validity (of {end:.4g}{unit} run)")


def beyond_validity(c: ComparedResults) -> list[str]:
    """What each run does after the judged span, in sentences that say it is not judged.

    Parameters
    ----------
    c : ComparedResults
        The comparison.

    Returns
    -------
    list of str
        One "Beyond validity (t > ...), not judged: ..." sentence per run (`metrics.spans.beyond`:
        the column that grows most against its valid part, and where the series stop being
        finite); empty where both stayed valid.
    """
    if c.valid_until is None:
        return []
    static = c.scene.analysis.static
    unit = "" if static else " s"
    var = "step fraction" if static else "t"
    out = []
    for title, r in _titled(c):
        b = beyond(r, c.valid_until, c.columns)
        if b is None:
            out.append(f"Beyond validity ({var} > {c.valid_until:.4g}{unit}): the {title} computed nothing further.")
            continue
        own = r.violation is not None and float(r.violation["t"]) <= c.valid_until
        title += "" if own else " (itself still valid there)"
        text = f"Beyond validity ({var} > {b['from']:.4g}{unit} to {b['to']:.4g}{unit}), not judged: "
        if b["column"] is None:
            text += f"the {title}: its series are not finite."
        else:
            growth = ("grows from zero" if not np.isfinite(b["ratio"]) else f"reaches {b['ratio']:.3g} times its "
                      f"largest |value| up to there")
            text += f"the {title}: {b['column']} {growth} (|{b['column']}| up to {b['peak']:.3g})"
            text += (f"; its series are not finite from {var} = {b['nonfinite_from']:.4g}{unit}."
                     if b["nonfinite_from"] is not None else ".")
        out.append(text)
    return out


def _titled(c: ComparedResults) -> list[tuple[str, object]]:
    """(how a page names it, the run) of the judged run and the reference, in that order."""
    return [(registry.title(getattr(r, "model", None) or default), r)
            for default, r in zip(registry.compared_pair(), (c.judged, c.reference))]
