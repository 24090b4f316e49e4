"""``study.html``: what accuracy costs, self-contained like the report's pages.

Error against wall time per quantity with both models' points on one chart and the Pareto front;
error against the mode count and the grid; the cheapest configuration reaching 1 %, 5 % and 10 %;
the FE levels' convergence with the observed order; the paper's figure 6 where the study holds
its two runs; findings in words.
"""
from __future__ import annotations

import io
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import html_pages as html  # noqa: E402
from .. import registry  # noqa: E402
from ..chart_style import JUDGED_STYLE, REFERENCE_STYLE, label  # noqa: E402
from ..metrics.compare import compare_scene  # noqa: E402
from ..metrics.spans import valid_part, valid_until  # noqa: E402
from ..runs.results import read_result  # noqa: E402
from .design import Point  # noqa: E402
from .study import PARETO_METRIC, TARGETS, Study, finite  # noqa: E402
from ..registry import compared_pair  # noqa: E402

JUDGED, REFERENCE = compared_pair()      # the model judged, and its reference

PALETTE = ("tab:red", "black", "tab:blue", "tab:green", "tab:purple", "tab:brown", "tab:olive")


def colour(model: str) -> str:
    """A model's colour on the charts, by its place among the installed models.

    Parameters
    ----------
    model : str
        The model's name.

    Returns
    -------
    str
        A matplotlib colour of ``PALETTE``; grey for a model not installed.
    """
    names = registry.names()
    return PALETTE[names.index(model) % len(PALETTE)] if model in names else "tab:gray"


def models_in(study: Study) -> list[str]:
    """The models the study ran points of, in the registry's order.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    list of str
        Installed models first, in the registry's order, then any others, sorted.
    """
    present = {r["model"] for r in study.rows}
    return [m for m in registry.names() if m in present] + sorted(present - set(registry.names()))
MAIN = ("w_mid", "M_mid", "eps_p_bot", "theta")


def main_quantities(study: Study) -> list[str]:
    """The quantities the charts show: midspan deflection, moment, plastic strain and angle of each beam.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    list of str
        The study's quantities of those kinds (``MAIN``), in its order.
    """
    return [q for q in study.quantities if q.rpartition("_")[0] in MAIN]


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=96)
    plt.close(fig)
    return buf.getvalue()


def cost_chart(study: Study, quantity: str) -> bytes:
    """Error against wall time on one quantity, every model's points and each model's Pareto front.

    The front's points are named; the targets and the reference's own error (its floor) are
    drawn within the axes.

    Parameters
    ----------
    study : Study
        The study.
    quantity : str
        The compared column.

    Returns
    -------
    bytes
        The chart as PNG.
    """
    col = f"{quantity}.{PARETO_METRIC}"
    fig, ax = plt.subplots(figsize=(7.0, 3.2), layout="constrained")
    shown = []
    for model in models_in(study):
        rows = [r for r in study.rows if r["model"] == model and finite(r.get(col)) and r[col] > 0]
        if not rows:
            continue
        shown += [r[col] for r in rows]
        ax.scatter([r["wall_s"] for r in rows], [r[col] for r in rows], s=18, color=colour(model),
                   label=f"{model} points", zorder=3)
        front = sorted((r for r in rows if r.get(f"pareto.{quantity}")), key=lambda r: r["wall_s"])
        if front:
            ax.plot([r["wall_s"] for r in front], [r[col] for r in front], color=colour(model), lw=0.8,
                    ls="--", label=f"{model} Pareto front")
            for r in front:
                ax.annotate(point_name(r), (r["wall_s"], r[col]), textcoords="offset points", xytext=(4, 4),
                            fontsize=6, color=colour(model))
    floor = study.floor.get(quantity)
    if floor and floor > 0:
        ax.axhline(floor, color="grey", lw=1.0, ls=":", label=f"reference's own error (floor) {floor:.2g}")
        shown.append(floor)
    for t in TARGETS:
        ax.axhline(t, color="tab:blue", lw=0.4, alpha=0.5)
    _fit_log_axis(ax, shown)
    ax.set(xscale="log", yscale="log", xlabel="wall time (s)", ylabel=f"{PARETO_METRIC} against the reference",
           title=f"{label(quantity, len(study.scene.beams))[0]}: error against cost")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="best")
    return _png(fig)


def point_name(row: dict) -> str:
    """A point's label without its model ("transverse_modes = 6"), as the charts name it.

    Parameters
    ----------
    row : dict
        The point's row.

    Returns
    -------
    str
        The label after "<model>: ", or the whole label where it has no model.
    """
    return row["label"].partition(": ")[2] or row["label"]


def _fit_log_axis(ax, values) -> None:
    """A log y-axis spanning every value drawn (points and the floor alike), with a margin: a
    horizontal line does not widen matplotlib's limits on its own, so a floor below the points
    would fall outside the axes."""
    values = [v for v in values if finite(v) and v > 0]
    if values:
        ax.set_ylim(min(values) / 2, max(values) * 2)


def factor_chart(study: Study, option: str, quantities) -> bytes | None:
    """Error against one swept modal option, over the points that differ from the scene only in it.

    Each quantity's floor (the reference's own error) is a dotted line of its colour, within the axes.

    Parameters
    ----------
    study : Study
        The study.
    option : str
        The option; a grid is placed by its cell count n1 x n2.
    quantities : sequence of str
        The compared columns drawn.

    Returns
    -------
    bytes or None
        The chart as PNG; None where fewer than two such points ran.
    """
    rows = [r for r in study.rows if r["model"] == JUDGED and option in r
            and sum(k in r for k in SWEPT_OPTIONS) == 1]
    if len(rows) < 2:
        return None
    def position(v):
        return v[0] * v[1] if isinstance(v, tuple) else v
    rows.sort(key=lambda r: position(r[option]))
    fig, ax = plt.subplots(figsize=(7.0, 3.0), layout="constrained")
    x = [position(r[option]) for r in rows]
    shown = []
    for q in quantities:
        y = [r.get(f"{q}.{PARETO_METRIC}") for r in rows]
        name = label(q, len(study.scene.beams))[0]
        line, = ax.plot(x, [v if finite(v) and v > 0 else np.nan for v in y], marker="o", ms=3, lw=1.0, label=name)
        shown += y
        floor = study.floor.get(q)
        if floor and floor > 0:
            ax.axhline(floor, color=line.get_color(), lw=0.8, ls=":", label=f"floor, {name}")
            shown.append(floor)
    _fit_log_axis(ax, shown)
    ax.set(xlabel=option + (" (cells n1 x n2)" if option == "grid" else ""), ylabel=PARETO_METRIC, yscale="log",
           title=f"error against {option} (dotted: the reference's own error)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return _png(fig)


# every option a point can set: a row holds a key of these only for the options its point sweeps
SWEPT_OPTIONS = tuple(dict.fromkeys(k for m in registry.names() for k in registry.get(m).options()))


def cheapest_table(study: Study) -> str:
    """The cheapest configuration of each model reaching each target on each main quantity.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    str
        An HTML table: per quantity and model, the point and its wall time per target, "none",
        or "reference not converged" where the reference does not resolve the quantity.
    """
    rows = []
    for q in main_quantities(study):
        for model in models_in(study):
            cells = []
            for t in TARGETS:
                best = study.cheapest(q, PARETO_METRIC, t, model)
                cells.append("reference not converged" if q in study.unresolved else
                             f"{best['label'].partition(': ')[2]} ({best['wall_s']:.3g} s)" if best else "none")
            rows.append([q, model] + cells)
    return html.table(["quantity", "model"] + [f"{100 * t:.0f} %" for t in TARGETS], rows, text_columns=5)


def convergence_table(study: Study) -> str:
    """The FE levels' convergence: each level's change from the previous one, and the observed order.

    The levels are the points that refine elements and step together; the order comes from two
    successive changes, p = log2(|x_k - x_(k-1)| / |x_(k+1) - x_k|), which needs no reference.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    str
        HTML: a table of the changes and orders, or a paragraph where the study holds fewer than
        three FE levels.
    """
    fem = sorted((p for p in study.paths if isinstance(p, Point) and p.model == REFERENCE and "dt" in p.options),
                 key=lambda p: -p.options["dt"])
    if len(fem) < 3:
        return "<p>The study holds fewer than three FE levels; run <code>beamval study fem</code> for them.</p>"
    results = [read_result(study.paths[p]) for p in fem]
    changes = {q: [] for q in main_quantities(study)}
    for coarse, fine in zip(results, results[1:]):
        until = valid_until(coarse, fine)
        rows = {r["quantity"]: r for r in compare_scene(study.scene, *valid_part(coarse, until),
                                                          *valid_part(fine, until)).rows}
        for q in changes:
            changes[q].append(rows[q][PARETO_METRIC] if q in rows else math.nan)
    out_rows = []
    for q, d in changes.items():
        orders = [""] + [f"{math.log2(a / b):.2f}" if finite(a) and finite(b) and a > 0 and b > 0 else ""
                         for a, b in zip(d, d[1:])]
        out_rows.append([q] + [f"{e:.3g}" + (f" (order {o})" if o else "") for e, o in zip(d, orders)])
    head = ["quantity"] + [f"{p.options['elements_per_beam']} el, dt {p.options['dt']:.3g} against the level before"
                           for p in fem[1:]]
    return ("<p>RMS change / peak between successive levels; a second-order scheme halves it four times a "
            "level. A change that does not fall says the quantity does not converge there.</p>"
            + html.table(head, out_rows, text_columns=len(head)))


def findings(study: Study) -> list[str]:
    """The study's answers in words: per main quantity, the cheapest modal configuration within the tightest target.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    list of str
        Per quantity, the cheapest modal point within the tightest target it reaches and how the
        FE reference compares there, or that the reference does not resolve it, or that no point
        comes within the loosest target; then each failed point.
    """
    out = []
    for q in main_quantities(study):
        name = label(q, len(study.scene.beams))[0]
        if q in study.unresolved:
            out.append(f"{name}: the reference itself moves by {100 * study.floor[q]:.2g} % under one refinement: it is "
                       "not converged there (with perfect plasticity the yielding zone does not converge under "
                       "refinement), so no error on it below that is meaningful, and no target is judged on it.")
            continue
        for t in TARGETS:
            modal = study.cheapest(q, PARETO_METRIC, t, JUDGED)
            fem = study.cheapest(q, PARETO_METRIC, t, REFERENCE)
            if modal:
                text = f"{name} within {100 * t:.0f} % (RMS): cheapest modal configuration {modal['label'].partition(': ')[2]} in {modal['wall_s']:.3g} s"
                if fem:
                    text += (f"; the FE reference reaches it at {fem['label'].partition(': ')[2]} in {fem['wall_s']:.3g} s, so the "
                             + ("modal model is cheaper" if modal["wall_s"] < fem["wall_s"] else "FE reference is cheaper"))
                out.append(text + ".")
                break
        else:
            out.append(f"{name}: no swept configuration comes within {100 * TARGETS[-1]:.0f} %.")
    for f in study.failures:
        out.append(f"A point failed: {f}")
    return out


def figure_6(study: Study, results: dict) -> str:
    """The paper's figure 6: the midspan deflection with 1 and with 3 transverse modes, and the reference.

    Parameters
    ----------
    study : Study
        The study.
    results : dict
        The results of 1 and 3 transverse modes, keyed 1 and 3, and the reference's, keyed "reference".

    Returns
    -------
    str
        The figure's HTML; empty where one of the three is missing.
    """
    if not all(k in results for k in (1, 3, "reference")):
        return ""
    fig, ax = plt.subplots(figsize=(7.0, 2.8), layout="constrained")
    ref = results["reference"]
    ax.plot(ref.t, ref.series["w_mid_1"], **REFERENCE_STYLE, label=registry.title(ref.model))
    for n, style in ((1, dict(color="tab:orange", lw=0.9, ls="-.")), (3, JUDGED_STYLE)):
        r = results[n]
        ax.plot(r.t, r.series["w_mid_1"], **{**style, "label": f"modal, {n} transverse mode{'s' if n > 1 else ''}"})
    ax.set(xlabel="t (s)", ylabel="m", title="midspan deflection, 1 against 3 transverse modes (the paper's figure 6)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return "<h2>1 against 3 transverse modes</h2>" + html.image(_png(fig), "figure 6")


def _span(row: dict) -> str:
    """Over which span a point was judged, for the table of every point."""
    until = row.get("judged_until")
    return "the whole run" if until is None else f"t ≤ {until:.4g} s (a run left its validity)"


def page(study: Study, figure6_results: dict | None = None) -> str:
    """``study.html``: findings, the reference's floor, the cheapest configurations, the charts and every point.

    Parameters
    ----------
    study : Study
        The study.
    figure6_results : dict or None, optional
        The results for the paper's figure 6 (``figure_6``); None to leave it out.

    Returns
    -------
    str
        The page's HTML, whole.
    """
    s = study.scene
    parts = [f"<h1>What accuracy costs: {html.esc(s.title)}</h1>",
             f"<p>{len(study.rows)} configurations against the FE reference "
             f"({html.esc(study.reference.label if study.reference else 'a given result file')}, "
             f"{study.reference_wall_s:.3g} s). Errors are {PARETO_METRIC} (RMS over the run / the reference's peak); "
             "wall times are each run's own, kernels warm.</p>"]
    parts.append("<h2>Findings</h2>" + "".join(f'<p class="finding">{html.esc(f)}</p>' for f in findings(study)))
    parts.append("<h2>The reference's own error</h2><p>Against one refinement beyond it (twice the elements, half "
                 "the step): errors below this floor are not resolved.</p>"
                 + html.table(["quantity", "floor (rms_rel)", "resolved"],
                              [[q, study.floor.get(q), "no" if q in study.unresolved else "yes"]
                               for q in study.quantities], text_columns=1))
    parts.append("<h2>Cheapest configuration reaching 1 %, 5 % and 10 %</h2>" + cheapest_table(study))
    parts.append("<h2>Error against cost</h2>" + "".join(
        html.image(cost_chart(study, q), f"{q}: error against wall time") for q in main_quantities(study)))
    for option in ("transverse_modes", "grid"):
        chart = factor_chart(study, option, main_quantities(study))
        if chart:
            parts.append(f"<h2>Error against {option}</h2>" + html.image(chart, f"error against {option}"))
    parts.append("<h2>The FE levels' convergence</h2>" + convergence_table(study))
    if figure6_results:
        parts.append(figure_6(study, figure6_results))
    table_rows = [[r["label"], r["status"], _span(r), r["wall_s"]]
                  + [r.get(f"{q}.{PARETO_METRIC}") for q in main_quantities(study)]
                  + ["yes" if r["pareto"] else ""] for r in study.rows]
    shortened = sum(r.get("judged_until") is not None for r in study.rows)
    parts.append("<h2>Every point</h2>" + (
        f"<p>{shortened} point(s) judged up to where a run left its validity only (study.csv: judged_until); "
        "what follows is outside what that model represents.</p>" if shortened else "") + html.table(
        ["configuration", "status", "judged over", "wall (s)"] + [f"{q} {PARETO_METRIC}" for q in main_quantities(study)]
        + ["Pareto"], table_rows, text_columns=3))
    return html.page(f"Study: {s.title}", "\n".join(parts))
