"""Every metric of a comparison, once: its name, how it is computed, where it applies, how a
table heads it, its unit and what it means.

The rows of a comparison (`tables`), the acceptance keys (`thresholds`), the report's metric
table, ``beamval compare``'s table, a study's columns and ``--target`` and the documentation's metric
table all read this registry: a new metric is one entry here.

A series metric is computed from a `SeriesPair` (one compared column, model and reference on
their common grid); a balance metric from one model's `energy.EnergyBalance`, under the
pseudo-quantity "energy" of the acceptance keys.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..quantities import ENERGY_QUANTITY
from .errors import max_abs_error, relative_to_peak, rms_error, time_mean
from .events import fastest_growth_time, peak_time
from .oscillation import amplitude_decay_ratio, dominant_frequency

# where a metric applies: the kinds of compared column (quantities.kind), or a model's energy balance
EVERY_COLUMN = ("oscillating", "plastic", "energy", "other")
OSCILLATING = ("oscillating",)
PLASTIC = ("plastic",)
BALANCE = ("balance",)
# and in which analyses: a static analysis runs over a load factor, not time
BOTH = ("dynamic", "static")
DYNAMIC = ("dynamic",)


@dataclass
class SeriesPair:
    """One compared column, model and reference on their common grid: what a series metric reads.

    Parameters
    ----------
    t, ref, model : numpy.ndarray
        The common times (s) and both series on them.
    min_frequency_hz : float or None, optional
        The lowest frequency a dominant frequency may have; None for 3 / (common span).
    values : dict of str to float, optional
        The metrics of this column computed so far, for the metrics derived from them.
    notes : list of str, optional
        Why a value is nan, where that is not self-evident.
    """
    t: np.ndarray
    ref: np.ndarray
    model: np.ndarray
    min_frequency_hz: float | None = None
    values: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    @property
    def frequency_floor(self) -> float:
        """The lowest frequency a dominant frequency may have (Hz): min_frequency_hz, or 3 / (common span).

        A peak with fewer than three periods in the record is the slow swing, not a vibration,
        and is resolved to no better than 1e-2 of a spectral bin anyway; 0 for a record of one time.
        """
        if self.min_frequency_hz is not None:
            return self.min_frequency_hz
        span = self.t[-1] - self.t[0] if self.t.size > 1 else 0.0
        return 3.0 / span if span > 0 else 0.0

    def note(self, text: str):
        """Note why a value is nan, once.

        Parameters
        ----------
        text : str
            The reason.
        """
        if text not in self.notes:
            self.notes.append(text)


@dataclass(frozen=True)
class Metric:
    """One metric.

    Parameters
    ----------
    name : str
        Its key in a comparison's rows, in acceptance keys ("w_mid_1.max_rel") and study columns.
    function : callable
        SeriesPair -> float for a series metric, EnergyBalance -> float for a balance metric.
    kinds : tuple of str
        The kinds of column it applies to (`quantities.kind`), or BALANCE.
    analyses : tuple of str
        The analyses it applies to, "dynamic" and/or "static".
    header : str
        The head of its column in the report's metric table; ``{judged}`` and ``{reference}`` in it
        stand for the names of what made the two runs (`compare.Comparison.names`).
    unit : str
        Its unit; "as the quantity" for the compared column's own unit, "-" for a ratio.
    doc : str
        What it is, in one line.
    on_page, in_terminal, in_study : bool, optional
        Whether the report's metric table, ``beamval compare``'s table and a study's table
        (and so its ``--target``) show it.
    role : str or None, optional
        For a balance metric, whose balance it reads: "judged" (the result judged, whichever
        model or imported code made it) or "reference" (what it is judged against).
    """
    name: str
    function: Callable
    kinds: tuple
    analyses: tuple
    header: str
    unit: str
    doc: str
    on_page: bool = True
    in_terminal: bool = False
    in_study: bool = False
    role: str | None = None

    def applies(self, kind: str, static: bool) -> bool:
        """Whether it applies to a column of this kind in a static (or dynamic) analysis.

        Parameters
        ----------
        kind : str
            The column's kind (`quantities.kind`), or "balance".
        static : bool
            A static analysis rather than a dynamic one.

        Returns
        -------
        bool
            True where both its kinds and its analyses hold them.
        """
        return kind in self.kinds and ("static" if static else "dynamic") in self.analyses


def _difference(model_value, ref_value):
    return model_value - ref_value if model_value is not None and ref_value is not None else None


def _minus(model_metric: str, ref_metric: str) -> Callable:
    """The value of one metric of the row minus that of another (None if either is None)."""
    return lambda p: _difference(p.values[model_metric], p.values[ref_metric])


def _frequency(side: str) -> Callable:
    def frequency(p: SeriesPair) -> float:
        try:
            return dominant_frequency(p.t, getattr(p, side), p.frequency_floor)
        except ValueError as e:          # a non-uniform grid: the table still completes
            p.note(str(e))
            return math.nan
    return frequency


def _balance(attribute: str) -> Callable:
    return lambda balance: getattr(balance, attribute)


SERIES_METRICS = (
    Metric("max_abs", lambda p: max_abs_error(p.ref, p.model), EVERY_COLUMN, BOTH, "max |err|", "as the quantity",
           "max |model − reference| over the common grid", in_terminal=True),
    Metric("max_rel", lambda p: relative_to_peak(p.values["max_abs"], p.ref), EVERY_COLUMN, BOTH,
           "max |err| / peak", "-", "max_abs over the reference's peak |value| (nan when that peak is 0)",
           in_terminal=True, in_study=True),
    Metric("rms_abs", lambda p: rms_error(p.t, p.ref, p.model), EVERY_COLUMN, BOTH, "RMS err", "as the quantity",
           "time-weighted (trapezoid) RMS of model − reference"),
    Metric("rms_rel", lambda p: relative_to_peak(p.values["rms_abs"], p.ref), EVERY_COLUMN, BOTH, "RMS / peak", "-",
           "rms_abs over the reference's peak |value| (nan when that peak is 0)", in_terminal=True, in_study=True),
    Metric("mean_ref", lambda p: time_mean(p.t, p.ref), EVERY_COLUMN, BOTH, "mean {reference}", "as the quantity",
           "the reference's time mean (trapezoid)", in_terminal=True),
    Metric("mean_model", lambda p: time_mean(p.t, p.model), EVERY_COLUMN, BOTH, "mean {judged}", "as the quantity",
           "the model's time mean (trapezoid)", in_terminal=True),
    Metric("mean_error", lambda p: p.values["mean_model"] - p.values["mean_ref"], EVERY_COLUMN, BOTH, "mean err",
           "as the quantity", "mean_model − mean_ref (the paper's \"mean deflection grows\")"),
    Metric("decay_ref", lambda p: amplitude_decay_ratio(p.t, p.ref), OSCILLATING, DYNAMIC, "decay {reference}", "-",
           "the reference's vibration amplitude in the last quarter of the run over the first "
           "(√2 × Hann-weighted RMS about a linear fit)", in_terminal=True),
    Metric("decay_model", lambda p: amplitude_decay_ratio(p.t, p.model), OSCILLATING, DYNAMIC, "decay {judged}", "-",
           "the model's amplitude in the last quarter over the first", in_terminal=True),
    Metric("freq_ref_hz", _frequency("ref"), OSCILLATING, DYNAMIC, "f {reference} (Hz)", "Hz",
           "the reference's dominant frequency above half the lowest first bending frequency of the scene's "
           "beams, or 3 / span (Hann window, padded FFT, parabolic peak)", in_terminal=True),
    Metric("freq_model_hz", _frequency("model"), OSCILLATING, DYNAMIC, "f {judged} (Hz)", "Hz",
           "the model's dominant frequency, alike", in_terminal=True),
    Metric("freq_diff_hz", _minus("freq_model_hz", "freq_ref_hz"), OSCILLATING, DYNAMIC, "Δf (Hz)", "Hz",
           "freq_model_hz − freq_ref_hz"),
    Metric("peak_time_ref", lambda p: peak_time(p.t, p.ref), PLASTIC, DYNAMIC, "peak t {reference}", "s",
           "the time of the reference's largest |value|"),
    Metric("peak_time_model", lambda p: peak_time(p.t, p.model), PLASTIC, DYNAMIC, "peak t {judged}", "s",
           "the time of the model's largest |value|"),
    Metric("peak_time_shift", _minus("peak_time_model", "peak_time_ref"), PLASTIC, DYNAMIC, "peak shift (s)", "s",
           "peak_time_model − peak_time_ref", in_terminal=True),
    Metric("growth_time_ref", lambda p: fastest_growth_time(p.t, p.ref), PLASTIC, DYNAMIC, "growth t {reference}", "s",
           "the time of the reference's fastest growth, max |d/dt|", on_page=False),
    Metric("growth_time_model", lambda p: fastest_growth_time(p.t, p.model), PLASTIC, DYNAMIC, "growth t {judged}", "s",
           "the time of the model's fastest growth", on_page=False),
    Metric("growth_time_shift", _minus("growth_time_model", "growth_time_ref"), PLASTIC, DYNAMIC, "growth shift (s)",
           "s", "growth_time_model − growth_time_ref", on_page=False),
)

# whose balance a balance metric reads: a comparison keys its balances by these roles
# (compare.Comparison.energy), whatever made the two runs
JUDGED, REFERENCE = "judged", "reference"

BALANCE_METRICS = (
    Metric("judged_abs_residual", _balance("residual"), BALANCE, DYNAMIC, "judged energy residual (J)", "J",
           "the judged result's max |E_total(t) − E_total(0)|, E_total summed from its parts without E_numerical "
           "(alias: modal_abs_residual)", on_page=False, role=JUDGED),
    Metric("judged_rel_residual", _balance("relative"), BALANCE, DYNAMIC, "judged energy residual (rel.)", "-",
           "judged_abs_residual over the energy exchanged (the change of E_grav, or of the part that changes most) "
           "(alias: modal_rel_residual)", on_page=False, role=JUDGED),
    Metric("reference_abs_residual", _balance("residual"), BALANCE, DYNAMIC, "reference energy residual (J)", "J",
           "the reference's, alike: for the FE reference, without E_numerical it is the integrator's dissipation "
           "(alias: fem_abs_residual)", on_page=False, role=REFERENCE),
    Metric("reference_rel_residual", _balance("relative"), BALANCE, DYNAMIC, "reference energy residual (rel.)", "-",
           "reference_abs_residual over the energy the reference exchanges (alias: fem_rel_residual)",
           on_page=False, role=REFERENCE),
)

# the balance metrics' names from before they were named by role, still accepted in acceptance keys
ALIASES = {"modal_abs_residual": "judged_abs_residual", "modal_rel_residual": "judged_rel_residual",
           "fem_abs_residual": "reference_abs_residual", "fem_rel_residual": "reference_rel_residual"}

METRICS = SERIES_METRICS + BALANCE_METRICS
PAGE_METRICS = tuple(m for m in METRICS if m.on_page)
TERMINAL_METRICS = tuple(m for m in METRICS if m.in_terminal)
STUDY_METRICS = tuple(m for m in METRICS if m.in_study)


def names(metrics=METRICS) -> tuple[str, ...]:
    """The names of these metrics, in the registry's order.

    Parameters
    ----------
    metrics : sequence of Metric, optional
        The metrics; every one by default.

    Returns
    -------
    tuple of str
        Their names.
    """
    return tuple(m.name for m in metrics)


def metric(name: str) -> Metric:
    """The metric of this name.

    Parameters
    ----------
    name : str
        A metric's name (not an alias).

    Returns
    -------
    Metric
        The registry's entry.

    Raises
    ------
    KeyError
        If no metric has it.
    """
    for m in METRICS:
        if m.name == name:
            return m
    raise KeyError(name)


def canonical(quantity: str, metric: str) -> str:
    """A metric's name as the registry has it.

    An alias of the pseudo-quantity "energy" (`ALIASES`) is replaced by the name it stands for;
    any other name is returned as it is.

    Parameters
    ----------
    quantity : str
        The acceptance key's quantity.
    metric : str
        Its metric, as written.

    Returns
    -------
    str
        The metric's name in the registry.
    """
    return ALIASES.get(metric, metric) if quantity == ENERGY_QUANTITY else metric


def series_metrics(kind: str, static: bool) -> tuple[Metric, ...]:
    """The series metrics that apply to a column of this kind (`quantities.kind`).

    Parameters
    ----------
    kind : str
        The column's kind.
    static : bool
        A static analysis rather than a dynamic one.

    Returns
    -------
    tuple of Metric
        In the registry's order.
    """
    return tuple(m for m in SERIES_METRICS if m.applies(kind, static))


def known_metrics(quantity: str) -> tuple[str, ...]:
    """The metric names an acceptance key may give for this quantity.

    Parameters
    ----------
    quantity : str
        The acceptance key's quantity: the pseudo-quantity "energy", or a column.

    Returns
    -------
    tuple of str
        The balance metrics' names for "energy", the series metrics' for a column (aliases not included).
    """
    return names(BALANCE_METRICS if quantity == ENERGY_QUANTITY else SERIES_METRICS)


_WHERE = {EVERY_COLUMN: "every quantity", OSCILLATING: "angles, angular velocities, deflections, moments",
          PLASTIC: "plastic strains",
          BALANCE: f"the judged result's or the reference's energy balance (quantity `{ENERGY_QUANTITY}`)"}


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def markdown_table() -> str:
    """The table of every metric (docs/commands.md): name, where it applies, unit, meaning.

    Returns
    -------
    str
        A Markdown table, a row per metric in the registry's order.
    """
    rows = ["| metric | applies to | unit | meaning |", "|---|---|---|---|"]
    for m in METRICS:
        where = _WHERE[m.kinds] + ("" if "static" in m.analyses else ", dynamic analyses")
        rows.append(f"| `{m.name}` | {_cell(where)} | {_cell(m.unit)} | {_cell(m.doc)} |")
    return "\n".join(rows)
