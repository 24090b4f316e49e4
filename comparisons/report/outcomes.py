"""A hard case's outcome against the one its scene declares (``[scene] expect``): whether it
behaved as its comment says, which is what the hard-cases table shows and ``report --hard`` exits on.

A case that is meant to leave its model's validity (the zero-order spin-up beam, massive
plasticity) is as expected when it is flagged before any run fails and meets its bounds up to the
flag; a case meant to stay valid, when both runs end valid and meet their bounds.
"""
from __future__ import annotations

from dataclasses import dataclass

from .. import registry
from ..metrics.spans import invalid_from


@dataclass(frozen=True)
class Outcome:
    """What a case did, beside what it declared.

    Parameters
    ----------
    observed : str
        "valid" (both runs ended ok and valid), "flagged" (a run left its validity, and every run
        that stopped had said so first), "stopped unflagged" (a run stopped without a flag) or
        "failed" (no comparison: a run or the comparison failed).
    bounds_met : bool
        Every acceptance bound met, over the span where both runs are valid.
    expected : str or None
        The scene's ``expect``; None where it declares none.
    why : str
        The outcome in words, with what was wrong where it is unexpected.
    """
    observed: str
    bounds_met: bool
    expected: str | None
    why: str

    @property
    def as_expected(self) -> bool:
        """Whether the case declares an outcome, did what it declares, and met every bound."""
        return self.expected is not None and self.observed == self.expected and self.bounds_met


def stated_flag(run) -> float | None:
    """Where ``run`` exceeded one of its model's stated limits.

    Parameters
    ----------
    run : Result or RunOutput
        A run with a ``violation``.

    Returns
    -------
    float or None
        The violation's t; None for a valid run, and for a violation that only records a failure
        (a "reason", no quantity): that is the failure itself, not a flag before it.
    """
    v = getattr(run, "violation", None)
    return float(v["t"]) if v is not None and v.get("quantity") else None


def observed(judged, reference, static: bool = False) -> tuple[str, str]:
    """What two runs of one scene did.

    Parameters
    ----------
    judged, reference : Result or RunOutput
        The runs, with ``status``, ``t``, ``violation`` and, where known, ``model``.
    static : bool, optional
        Whether their t is a static analysis's step fraction rather than a time.

    Returns
    -------
    observed : str
        "valid", "flagged" or "stopped unflagged" (`Outcome.observed`).
    words : str
        The same for a reader: who was flagged when, or who stopped unflagged.
    """
    unit = " (step fraction)" if static else " s"
    names = [getattr(r, "model", None) or m for r, m in zip((judged, reference), registry.compared_pair())]
    runs = list(zip(names, (judged, reference)))
    for name, r in runs:
        if r.status != "ok":
            flag = stated_flag(r)
            reached = float(r.t[-1]) if len(r.t) else 0.0
            if flag is None or flag > reached:
                return "stopped unflagged", f"{registry.title(name)} stopped ({r.status}) without leaving its validity first"
    flagged = [f"{registry.title(name)} flagged at {invalid_from(r):.4g}{unit}" for name, r in runs
               if invalid_from(r) is not None]
    if flagged:
        return "flagged", "; ".join(flagged)
    return "valid", "both ran to the end, valid"


def outcome_of(scene, comparison, problem: str = "") -> Outcome:
    """A scene's outcome against the one it declares.

    Parameters
    ----------
    scene : comparisons.scenes.reader.Scene
        The scene, with its ``expect``.
    comparison : ComparedResults or None
        Its comparison, None where there is none.
    problem : str, optional
        Why there is none.

    Returns
    -------
    Outcome
        What the case did ("failed" without a comparison), whether it met its bounds, what it
        declares, and why in words.
    """
    expected = getattr(scene, "expect", None)
    if comparison is None:
        return Outcome("failed", False, expected, f"no comparison: {problem}")
    seen, words = observed(comparison.judged, comparison.reference, scene.analysis.static)
    met = comparison.passed
    why = words + ("" if met else f"; {len(comparison.failures)} bound(s) not met up to the first flag"
                   if comparison.valid_until is not None else f"; {len(comparison.failures)} bound(s) not met")
    if expected is None:
        why += "; the scene declares no expected outcome"
    elif seen != expected:
        why += f"; expected {expected}"
    return Outcome(seen, met, expected, why)
