"""The report's plots: modal model and FE reference on the same axes, and their discrepancy.

Each function returns PNG bytes, so a page can embed the figure and needs no other file.
"""
from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..chart_style import BESIDE_STYLE, JUDGED_STYLE, REFERENCE_STYLE  # noqa: E402
from ..registry import compared_pair, title as model_title  # noqa: E402

JUDGED, REFERENCE = compared_pair()      # the model judged, and its reference

# margins in inches, fixed: matplotlib's constrained layout measures every label of every figure
# and took half of a report page's drawing time
MARGINS = dict(left=1.0, right=0.15, bottom=0.48, top=0.3)   # room for ticks as wide as "-0.0005"
RIGHT_AXIS_MARGIN = 0.75


def _axes(height: float, ncols: int = 1, right_axis: bool = False, sharey: bool = False):
    """A 7-inch-wide figure of ``ncols`` axes, with room for the labels (and a right axis's)."""
    width = 7.0
    # a title at a fixed height: placed automatically, every draw measures the axes' tick labels to
    # clear a top axis, which no figure here has (an eighth of a page's drawing time)
    with plt.rc_context({"axes.titley": 1.0}):
        fig, axes = plt.subplots(1, ncols, figsize=(width, height), sharey=sharey)
    right = RIGHT_AXIS_MARGIN if right_axis else MARGINS["right"]
    fig.subplots_adjust(left=MARGINS["left"] / width, right=1 - right / width, bottom=MARGINS["bottom"] / height,
                        top=1 - MARGINS["top"] / height, wspace=0.12 if sharey else 0.3)
    return fig, axes


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=96)
    plt.close(fig)
    return buf.getvalue()


def overlay(t_ref, x_ref, t_judged, x_judged, title: str, unit: str, marks=(), xlabel: str = "t (s)",
            invalid_from: float | None = None, beside=(), names: tuple[str, str] | None = None) -> bytes:
    """The reference's and the judged run's series of one quantity, with other results thin beside them.

    Parameters
    ----------
    t_ref, x_ref : array_like
        The reference's times and series; x_ref None to leave it out.
    t_judged, x_judged : array_like
        The judged run's; x_judged None to leave it out.
    title : str
        The axes' title.
    unit : str
        The y-axis label (the quantity's unit).
    marks : sequence of float, optional
        Instants drawn as thin vertical lines (the paper's, say), those within the runs.
    xlabel : str, optional
        The x-axis label.
    invalid_from : float or None, optional
        Where a model left its validity (s); what follows is shaded and the y-axis fitted to
        what comes before. None for no shading.
    beside : sequence of tuple, optional
        (label, t, x) of other results (the rigid limit, imported results).
    names : (str, str), optional
        The legend's names of the reference and of the judged run; the registry's compared
        pair's titles if not given.

    Returns
    -------
    bytes
        The figure as PNG (96 dpi).
    """
    fig, ax = _axes(2.8)
    colours = ("tab:blue", "tab:green", "tab:purple", "tab:brown")
    for k, (name, t, x) in enumerate(beside):
        ax.plot(t, x, **{**BESIDE_STYLE, "color": colours[k % len(colours)]}, label=name)
    reference_name, judged_name = names or (model_title(REFERENCE), model_title(JUDGED))
    if x_ref is not None:
        ax.plot(t_ref, x_ref, **REFERENCE_STYLE, label=reference_name)
    if x_judged is not None:
        ax.plot(t_judged, x_judged, **JUDGED_STYLE, label=judged_name)
    t_end = max(np.max(t_ref) if x_ref is not None else 0.0, np.max(t_judged) if x_judged is not None else 0.0)
    for m in marks:
        if m <= t_end:
            ax.axvline(m, color="tab:blue", lw=0.6, alpha=0.6)
    _shade_beyond(ax, invalid_from, [(t_ref, x_ref), (t_judged, x_judged)])
    ax.set(xlabel=xlabel, ylabel=unit, title=title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return _png(fig)


def elastic_and_plastic(entries, title: str, unit: str, invalid_from: float | None = None) -> bytes:
    """The paper's comparison: an elastic and an elasto-plastic run of one system, both models.

    Parameters
    ----------
    entries : sequence of tuple
        (label, t, x, model, plastic): a curve, ``model`` the reference's name (drawn solid) or
        the judged model's (dashed), ``plastic`` whether it is the elasto-plastic run (orange).
    title : str
        The axes' title.
    unit : str
        The y-axis label.
    invalid_from : float or None, optional
        Where a run of either left its validity (s); what follows is shaded and the y-axis fitted to
        what comes before. None for no shading.

    Returns
    -------
    bytes
        The figure as PNG (96 dpi).
    """
    fig, ax = _axes(2.8)
    colours = {False: "tab:blue", True: "tab:orange"}
    for name, t, x, model, plastic in entries:
        ax.plot(t, x, color=colours[plastic], lw=1.2 if model == REFERENCE else 0.9,
                ls="-" if model == REFERENCE else "--", label=name)
    _shade_beyond(ax, invalid_from, [(t, x) for _, t, x, _, _ in entries])
    ax.set(xlabel="t (s)", ylabel=unit, title=title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=7, ncol=2)
    return _png(fig)


def _scale_to_valid(ax, until: float, curves) -> None:
    """The y-axis fitted to the samples up to ``until``: what follows a model's validity may diverge
    by orders of magnitude, and would flatten the valid part into a line."""
    values = [np.asarray(x)[np.asarray(t) <= until] for t, x in curves if x is not None]
    values = np.concatenate([v[np.isfinite(v)] for v in values]) if values else np.array([])
    if values.size:
        low, high = float(values.min()), float(values.max())
        pad = 0.05 * (high - low) or 0.05 * max(abs(high), 1e-300)
        ax.set_ylim(low - pad, high + pad)


def discrepancy(t, difference, title: str, unit: str, peak: float, xlabel: str = "t (s)",
                invalid_from: float | None = None, names: tuple[str, str] | None = None) -> bytes:
    """The discrepancy judged - reference on the common grid, with a right axis in percent of the reference's peak.

    Parameters
    ----------
    t : array_like
        The common grid.
    difference : array_like
        Judged minus reference on it.
    title : str
        The quantity, for the title "discrepancy: <title>".
    unit : str
        Its unit.
    peak : float
        The reference's peak |value|; no percent axis where it is 0.
    xlabel : str, optional
        The x-axis label.
    invalid_from : float or None, optional
        Where a model left its validity (s); what follows is shaded and the y-axis fitted to
        what comes before. None for no shading.
    names : (str, str), optional
        The names of the reference and of the judged run, for the axis labels; the registry's
        compared pair's if not given.

    Returns
    -------
    bytes
        The figure as PNG (96 dpi).
    """
    fig, ax = _axes(2.2, right_axis=True)
    ax.plot(t, difference, color="tab:purple", lw=0.9)
    _shade_beyond(ax, invalid_from, [(t, difference)])
    ax.axhline(0.0, color="grey", lw=0.5)
    reference_name, judged_name = names or (REFERENCE, JUDGED)
    ax.set(xlabel=xlabel, ylabel=f"{judged_name} - {reference_name} ({unit})", title=f"discrepancy: {title}")
    ax.grid(alpha=0.3)
    if peak > 0:
        right = ax.secondary_yaxis("right", functions=(lambda v: 100 * v / peak, lambda p: p * peak / 100))
        right.set_ylabel(f"% of {reference_name} peak")
    return _png(fig)


def load_deflection(curves: dict, title: str, invalid_from: float | None = None) -> bytes:
    """Load factor against a tip's displacement (x and y from the unloaded state), both models side by side.

    Parameters
    ----------
    curves : dict
        A run's title to (dx, dy, load factor, step fraction), arrays over the steps (m, m, -, -):
        the reference's first, drawn solid, then the judged run's.
    title : str
        The figure's title, for both axes.
    invalid_from : float or None, optional
        The step fraction where a model left its validity: the steps after it are drawn faint
        and the axes fitted to the steps before. None for none.

    Returns
    -------
    bytes
        The figure as PNG (96 dpi).
    """
    fig, axes = _axes(2.8, ncols=2, sharey=True)
    kept = {0: [], 1: [], "lam": []}
    for style, (name, (dx, dy, lam, s)) in zip((REFERENCE_STYLE, JUDGED_STYLE), curves.items()):
        st = {**style, "label": name}
        valid = np.ones(len(s), bool) if invalid_from is None else np.asarray(s) <= invalid_from
        for k, d in enumerate((dx, dy)):
            axes[k].plot(np.asarray(d)[valid], np.asarray(lam)[valid], marker=".", ms=3, **st)
            if not valid.all():
                axes[k].plot(np.asarray(d)[~valid], np.asarray(lam)[~valid], marker=".", ms=3,
                             **{**st, "alpha": 0.25, "label": f"{name}, beyond validity"})
            kept[k].append(np.asarray(d)[valid])
        kept["lam"].append(np.asarray(lam)[valid])
    if invalid_from is not None:
        for key, setter in ((0, axes[0].set_xlim), (1, axes[1].set_xlim), ("lam", axes[0].set_ylim)):
            v = np.concatenate(kept[key]) if kept[key] else np.array([])
            v = v[np.isfinite(v)]
            if v.size:
                pad = 0.05 * (v.max() - v.min()) or 0.05 * max(abs(v.max()), 1e-300)
                setter(v.min() - pad, v.max() + pad)
    axes[0].set(xlabel="tip displacement x (m)", ylabel="load factor", title=f"{title}: x")
    axes[1].set(xlabel="tip displacement y (m)", title=f"{title}: y")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[1].legend(loc="best", fontsize=8)
    return _png(fig)


def _shade_beyond(ax, invalid_from: float | None, curves) -> None:
    """After ``invalid_from`` (a model left its validity) shaded, and the y-axis fitted to the
    samples before it; ``curves`` are the (t, x) drawn."""
    ends = [np.max(t) for t, x in curves if x is not None and len(t)]
    if invalid_from is None or not ends or invalid_from >= max(ends):
        return
    ax.axvspan(invalid_from, max(ends), color="tab:orange", alpha=0.15, lw=0, label="beyond a model's validity")
    _scale_to_valid(ax, invalid_from, curves)


def energy_balance(curves: dict, invalid_from: float | None = None) -> bytes:
    """Each model's energy balance residual E_total(t) - E_total(0), on one axis.

    Parameters
    ----------
    curves : dict
        A run's title to (t, residual) arrays (s, J): the reference's first, drawn solid, then the
        judged run's.
    invalid_from : float or None, optional
        Where a model left its validity (s); what follows is shaded and the y-axis fitted to
        what comes before. None for no shading.

    Returns
    -------
    bytes
        The figure as PNG (96 dpi).
    """
    fig, ax = _axes(2.4)
    for style, (name, (t, r)) in zip((REFERENCE_STYLE, JUDGED_STYLE), curves.items()):
        ax.plot(t, r, **style, label=name)
    _shade_beyond(ax, invalid_from, list(curves.values()))
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.set(xlabel="t (s)", ylabel="J", title="energy balance residual E_total(t) - E_total(0)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return _png(fig)


def energies(t, series: dict, title: str, invalid_from: float | None = None) -> bytes:
    """The energy terms of one model, to see where the energy goes.

    Parameters
    ----------
    t : array_like
        The run's times (s).
    series : dict
        Its series; those of E_kin, E_grav, E_elastic, E_plastic and E_total it holds are drawn (J).
    title : str
        The axes' title.
    invalid_from : float or None, optional
        Where a model left its validity (s); what follows is shaded and the y-axis fitted to
        what comes before. None for no shading.

    Returns
    -------
    bytes
        The figure as PNG (96 dpi).
    """
    fig, ax = _axes(2.6)
    drawn = []
    for k in ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_total"):
        if k in series:
            ax.plot(t, series[k], lw=1.0, label=k)
            drawn.append((t, series[k]))
    _shade_beyond(ax, invalid_from, drawn)
    ax.set(xlabel="t (s)", ylabel="J", title=title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8, ncol=5)
    return _png(fig)
