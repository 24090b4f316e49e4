"""The report's pages: one per scene (figures, metric table, acceptance, runs, pictures, scene
file) and the index (one line per scene, where the models part, the paper's claims)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import html_pages as html
from .. import registry as registry_of_models
from ..chart_style import label
from ..metrics import compare, registry
from ..metrics.registry import JUDGED as JUDGED_ROLE, REFERENCE as REFERENCE_ROLE
from ..metrics.grids import on_common_grid
from ..quantities import split_acceptance_key
from ..scenes.reader import Scene
from ..scenes.schema import EXPECTATIONS
from . import figures
from .claims import PAIRS, run_of
from .compared import ComparedResults, beyond_validity, judged_span
from .outcomes import outcome_of
from ..registry import compared_pair

JUDGED, REFERENCE = compared_pair()      # the model judged, and its reference

model_title = registry_of_models.title


@dataclass
class ScenePage:
    """What a scene's page shows: its comparison, or the problem that prevented one.

    Parameters
    ----------
    scene : Scene
        The scene.
    file : str
        The page's file name, "<scene>.html".
    comparison : ComparedResults or None
        The compared pair's comparison; None where there is none.
    outcomes : dict
        Each model's run outcome (``runs.parallel.Outcome``) by name.
    problem : str, optional
        Why there is no comparison; empty where there is one.
    beside : dict, optional
        Each other result's name (the rigid limit, imported results) to its ComparedResults
        against the same reference, or the reason there is none.
    """
    scene: Scene
    file: str
    comparison: ComparedResults | None
    outcomes: dict
    problem: str = ""
    beside: dict = None         # name -> ComparedResults against the same reference, or the reason there is none


# ---------------------------------------------------------------- scene page

def scene_html(page: ScenePage, data: Path) -> str:
    """A scene's page: its comparison's findings, acceptance, metrics, figures, runs and scene file.

    Parameters
    ----------
    page : ScenePage
        What the page shows; without a comparison, the problem and the scene file only.
    data : pathlib.Path
        The report's data folder, where the FE reference's XDMF files are linked from.

    Returns
    -------
    str
        The page's HTML, whole.
    """
    s = page.scene
    parts = [f"<h1>{html.esc(s.title)}</h1>", f'<p><a href="index.html">all scenes</a> · scene file '
             f"<code>{html.esc(s.path)}</code></p>"]
    if page.comparison is None:
        parts.append(f'<p class="fail">No comparison: {html.esc(page.problem)}</p>')
        parts.append(f"<h2>Scene file</h2><pre>{html.esc(s.text)}</pre>")
        return html.page(s.title, "\n".join(parts))
    c = page.comparison
    parts.append(_status(c))
    if s.expect:
        o = outcome_of(s, c)
        parts.append(f'<p class="{"pass" if o.as_expected else "fail"}">Declared outcome: {html.esc(s.expect)} '
                     f'({html.esc(EXPECTATIONS[s.expect])}); {"as expected" if o.as_expected else "unexpected"}: '
                     f"{html.esc(o.why)}.</p>")
    parts.append("<h2>Findings</h2>" + "".join(f'<p class="finding">{html.esc(f)}</p>' for f in findings(c)))
    beyond = beyond_validity(c)
    if beyond:
        parts.append("<h2>Beyond validity</h2><p>What follows the first validity flag is outside what that model "
                     "represents: no metric, finding or bound reads it, and the figures shade it.</p>"
                     + "".join(f'<p class="warn">{html.esc(b)}</p>' for b in beyond))
    parts.append("<h2>Acceptance</h2>" + _acceptance_html(c))
    parts.append(f"<h2>Metrics ({html.esc(_judged(c))} against the {html.esc(_reference(c))})</h2>"
                 + _metrics_html(c))
    if page.beside:
        parts.append("<h2>Beside them: what flexibility changes</h2>" + _beside_html(page))
    if s.analysis.static:
        parts.append("<h2>Load paths</h2>" + _load_paths(c) + _series_figures(c, page))
    else:
        parts.append("<h2>Time series</h2>" + _series_figures(c, page))
        parts.append("<h2>Energy balance</h2>" + _energy_html(c))
        parts.append("<h2>The beams</h2>" + _pictures_html(c, data))
    parts.append("<h2>Runs</h2>" + _runs_html(c, page.outcomes))
    parts.append(f"<h2>Scene file</h2><pre>{html.esc(s.text)}</pre>")
    return html.page(s.title, "\n".join(parts))


def _status(c: ComparedResults) -> str:
    out = []
    static = c.scene.analysis.static
    for name, r in ((JUDGED, c.judged), (REFERENCE, c.reference)):
        reached = (f"step fraction {r.t[-1]:.4g} (load factor {r.series['load_factor'][-1]:.6g})" if static
                   else f"t = {r.t[-1]:.4g} s")
        if r.status == "ok":
            out.append(f'<span class="pass">{model_title(name)}: reached {reached}</span>')
        else:
            out.append(f'<span class="fail">{model_title(name)}: stopped at {reached} '
                       f"({html.esc(r.status)}); what it computed is compared</span>")
    for name, r in ((JUDGED, c.judged), (REFERENCE, c.reference)):
        if r.validity != "valid":
            out.append(f'<span class="warn">{model_title(name)}: {html.esc(r.validity)}; the figures shade what '
                       "follows</span>")
    return "<p>" + " · ".join(out) + f"</p><p>Common grid: {html.esc(c.grid)}.</p>"


def _pct(x) -> str:
    if x is None or not np.isfinite(x):
        return "nan"
    return f"{100 * x:.0f}%" if abs(x) >= 0.1 else f"{100 * x:.2g}%"


def _judged(c: ComparedResults) -> str:
    return model_title(c.names[JUDGED_ROLE])


def _reference(c: ComparedResults) -> str:
    return model_title(c.names[REFERENCE_ROLE])


def _names(c: ComparedResults) -> tuple[str, str]:
    return _reference(c), _judged(c)


def _both(c: ComparedResults) -> str:
    return f"{_judged(c)} and {_reference(c)}"


def findings(c: ComparedResults) -> list[str]:
    """Plain sentences: how far the judged run is from the reference, and where it is not close.

    They speak of the span where both are valid (what follows is `compared.beyond_validity`'s).

    Parameters
    ----------
    c : ComparedResults
        The comparison.

    Returns
    -------
    list of str
        The judged span (where a run was flagged), a sentence per compared column, the energy
        balances and the outer beam's fastest changes.
    """
    n = len(c.scene.beams)
    out = [f"Judged {judged_span(c)}."] if c.valid_until is not None else []
    for r in c.rows:
        name, _ = label(r["quantity"], n)
        if r.get("max_rel") is None or not np.isfinite(r["max_rel"]):
            if r["max_abs"] == 0:
                out.append(f"{name}: zero throughout in both models.")
            else:
                out.append(f"{name}: the reference stays at zero; the {_judged(c)} reaches {r['max_abs']:.3g}.")
            continue
        verdict = ("agree closely" if r["max_rel"] <= 0.02 else "agree" if r["max_rel"] <= 0.1
                   else "disagree noticeably" if r["max_rel"] <= 0.3 else "disagree")
        text = (f"{name}: the models {verdict}: largest difference {_pct(r['max_rel'])} of the reference's peak, "
                f"RMS {_pct(r['rms_rel'])}.")
        if r.get("freq_ref_hz") and r.get("freq_model_hz"):
            text += (f" Dominant frequency {r['freq_ref_hz']:.4g} Hz ({_reference(c)}) vs "
                     f"{r['freq_model_hz']:.4g} Hz ({_judged(c)}).")
        if r.get("peak_time_shift") is not None:
            text += (f" Peak plastic strain at {r['peak_time_ref']:.3f} s ({_reference(c)}) vs "
                     f"{r['peak_time_model']:.3f} s ({_judged(c)}).")
        out.append(text)
    for role, e in c.energy.items():
        out.append(f"Energy balance of the {model_title(c.names[role])}: residual {e.residual:.2g} J, "
                   f"{e.relative:.2g} of the energy exchanged.")
    if c.fast_changes:
        out.append("The outer beam's angular acceleration changes fastest at "
                   + "; ".join(f"{', '.join(f'{t:.3f}' for t in ts)} s ({model_title(m)})"
                               for m, ts in ((c.names[role], ts) for role, ts in c.fast_changes.items()))
                   + f"; the paper names {', '.join(map(str, compare.PAPER_FAST_CHANGE_TIMES))} s.")
    return out


BESIDE_METRICS = ("max_rel", "rms_rel")


def _beside_html(page: ScenePage) -> str:
    """Each other result (the rigid-body limit, imported results) against the same FE reference:
    how far it is, beside how far the modal model is."""
    c = page.comparison
    judged = {r["quantity"]: r for r in c.rows}
    names = list(page.beside)
    out = [f"<p>Each against the {model_title(REFERENCE)}, as the {model_title(JUDGED)} is; the figures above draw "
           "them as thin dotted lines. The rigid-body limit has no deformation: its distance from the reference is "
           "what the beams' flexibility changes, and the judged model's should be well below it where flexibility "
           "matters.</p>"]
    rows = []
    for q in c.columns:
        row = [q] + [judged.get(q, {}).get(m) for m in BESIDE_METRICS]
        for name in names:
            other = page.beside[name]
            found = {r["quantity"]: r for r in other.rows} if not isinstance(other, str) else {}
            row += [found.get(q, {}).get(m) for m in BESIDE_METRICS]
        rows.append(row)
    heads = ["quantity"] + [f"{JUDGED} {m}" for m in BESIDE_METRICS] + [f"{n} {m}" for n in names for m in BESIDE_METRICS]
    out.append(html.table(heads, rows))
    for name, other in page.beside.items():
        if isinstance(other, str):
            out.append(f'<p class="warn">{html.esc(name)}: {html.esc(other)}</p>')
        elif other.judged.metadata.get("imported"):
            md = other.judged.metadata
            out.append(f"<p>{html.esc(name)}: imported from {html.esc(md.get('source'))} (sha256 "
                       f"{html.esc(str(md.get('source_sha256'))[:12])}…, {html.esc(md.get('grid'))}).</p>")
    return "".join(out)


def _beside_curves(page: ScenePage, col: str) -> list:
    return [(name, o.judged.t, o.judged.series[col]) for name, o in (page.beside or {}).items()
            if not isinstance(o, str) and col in o.judged.series]


def _acceptance_html(c: ComparedResults) -> str:
    if not c.scene.acceptance:
        return "<p>The scene declares no acceptance thresholds.</p>"
    failed = {(f["quantity"], f["metric"]): f for f in c.failures}
    rows, classes = [], []
    lookup = {r["quantity"]: r for r in c.rows + compare.energy_rows(c.energy)}
    for key, limit in c.scene.acceptance.items():
        q, m = split_acceptance_key(key)
        value = lookup.get(q, {}).get(m)
        bad = (q, m) in failed
        rows.append([key, value, limit, "exceeded" if bad else "met"])
        classes.append("fail" if bad else "pass")
    return html.table(["threshold", "value", "limit (upper bound on |value|)", "verdict"], rows, classes)


def _metrics_html(c: ComparedResults) -> str:
    rows = [[r["quantity"]] + [r.get(m.name) for m in registry.PAGE_METRICS] for r in c.rows]
    note = (f"<p>err = {html.esc(_judged(c))} − {html.esc(_reference(c))} on the common grid; peak = the "
            "reference series' largest |value|; means are time "
            "means; decay = amplitude in the last quarter of the run over that in the first; f = dominant "
            "frequency.</p>")
    span = f"<p>Taken {html.esc(judged_span(c))}" + (
        "; what follows is outside what that model represents (Beyond validity, above), and the figures shade "
        "it.</p>" if c.valid_until is not None else ".</p>")
    return span + html.table(["quantity"] + [m.header.format(**c.names) for m in registry.PAGE_METRICS], rows) + note


def _load_paths(c: ComparedResults) -> str:
    """Each beam's tip displacement against the load factor, both models on the same axes."""
    out = []
    for i in range(1, len(c.scene.beams) + 1):
        curves = {}
        for m, r in ((REFERENCE, c.reference), (JUDGED, c.judged)):
            dx, dy = (r.series[f"{q}_tip_{i}"] - r.series[f"{q}_tip_{i}"][0] for q in ("x", "y"))
            curves[model_title(m)] = (dx, dy, r.series["load_factor"], r.t)
        name = c.scene.beams[i - 1].name
        out.append(html.image(figures.load_deflection(curves, f"tip of {name}", invalid_from=c.valid_until),
                              f"load-deflection, {name}"))
    return "".join(out)


def _invalid_from(c: ComparedResults) -> float | None:
    """The first instant at which either model left its validity, or None."""
    return c.valid_until


def _hub_frame_tips(c: ComparedResults) -> str:
    """For a beam clamped to a turning hub (Kane's spin-up beam): its tip's deflection in the hub's
    frame, from the tip's global position and the hub angle, both models on the same axes."""
    from ..scenes.histories import rotation_history
    out = []
    for j in c.scene.joints:
        if j.type != "clamp" or j.rotation.get("kind", "constant") == "constant":
            continue
        i = c.scene.beam_index(j.beam) + 1
        hub = rotation_history(j.rotation)
        curves = {}
        for name, r in ((REFERENCE, c.reference), (JUDGED, c.judged)):
            th = np.array([hub(t)[0] for t in r.t])
            x, y = r.series[f"x_tip_{i}"] - j.at[0], r.series[f"y_tip_{i}"] - j.at[1]
            curves[name] = (r.t, -x * np.sin(th) + y * np.cos(th))
        out.append(html.image(figures.overlay(*curves[REFERENCE], *curves[JUDGED],
                                              f"tip deflection of {j.beam} in the hub frame", "m",
                                              invalid_from=_invalid_from(c), names=_names(c)), f"{j.beam}: tip in the hub frame"))
    return "".join(out)


def _series_figures(c: ComparedResults, page: ScenePage | None = None) -> str:
    n = len(c.scene.beams)
    axis = "step fraction (load factor)" if c.scene.analysis.static else "t (s)"
    out = []
    for col in c.columns:
        title, unit = label(col, n)
        if not np.any(c.reference.series[col]) and not np.any(c.judged.series[col]):
            out.append(f"<p>{html.esc(title)}: zero throughout in both models (the section stays elastic).</p>")
            continue
        out.append(html.image(figures.overlay(c.reference.t, c.reference.series[col], c.judged.t, c.judged.series[col],
                                              title, unit, xlabel=axis, invalid_from=_invalid_from(c),
                                              beside=_beside_curves(page, col) if page else (), names=_names(c)),
                              f"{col}: {_both(c)}"))
        t, x_ref, x_mod, _ = on_common_grid(c.reference.t, c.reference.series[col], c.judged.t, c.judged.series[col])
        valid = x_ref if c.valid_until is None else x_ref[t <= c.valid_until]     # the metrics' peak too
        peak = float(np.max(np.abs(valid))) if len(valid) else 0.0
        out.append(html.image(figures.discrepancy(t, x_mod - x_ref, title, unit, peak, xlabel=axis,
                                                  invalid_from=_invalid_from(c),
                                                  names=(c.names[REFERENCE_ROLE], c.names[JUDGED_ROLE])),
                              f"{col}: discrepancy"))
    out.append(_hub_frame_tips(c))
    if n > 1 and not c.scene.analysis.static:
        title, unit = label(f"alpha_{n}", n)
        out.append(html.image(figures.overlay(
            c.reference.t, compare.outer_angular_acceleration(c.reference.t, c.reference.series), c.judged.t,
            compare.outer_angular_acceleration(c.judged.t, c.judged.series),
            title, unit, marks=compare.PAPER_FAST_CHANGE_TIMES, invalid_from=_invalid_from(c), names=_names(c)),
            f"alpha_{n}: {_both(c)}", "vertical lines: t = 0.6 s and 0.91 s, named by the paper"))
    return "".join(out)


def _energy_html(c: ComparedResults) -> str:
    curves = {model_title(m): (r.t, r.series["E_total"] - r.series["E_total"][0])
              for m, r in ((REFERENCE, c.reference), (JUDGED, c.judged))}
    out = [html.image(figures.energy_balance(curves, invalid_from=_invalid_from(c)), "energy balance residuals")]
    for m, r in ((REFERENCE, c.reference), (JUDGED, c.judged)):
        out.append(html.image(figures.energies(r.t, r.series, f"energies, {model_title(m)}", invalid_from=_invalid_from(c)),
                              f"energies {m}"))
    return "".join(out)


def _pictures_html(c: ComparedResults, data: Path) -> str:
    xdmf = data / f"{c.scene.name}.{c.reference.model}.mesh.xdmf"
    link = (f'<p>The {html.esc(_reference(c))}\'s deformed beams over the whole run, for ParaView: '
            f'<a href="data/{xdmf.name}">data/{html.esc(xdmf.name)}</a> (with its .h5).</p>' if xdmf.exists() else "")
    try:
        from . import beam_pictures
    except ImportError as e:
        return f'<p class="warn">Pictures unavailable: {html.esc(e)} (pyvista, a dependency of the suite, did not import).</p>' + link
    try:
        figs = beam_pictures.pictures_of(c)
    except Exception as e:                       # a rendering problem must not lose the report
        return f'<p class="warn">Pictures could not be rendered: {html.esc(type(e).__name__)}: {html.esc(e)}</p>' + link
    return '<div class="pictures">' + "".join(html.image(png, alt, alt, width=540) for png, alt in figs) + "</div>" + link


def _runs_html(c: ComparedResults, outcomes: dict) -> str:
    rows = []
    for m, r in ((REFERENCE, c.reference), (JUDGED, c.judged)):
        st = r.stats
        if c.scene.analysis.static:
            counts = f"{st.get('steps')} load steps" + (f", {st['newton_iterations']} Newton iterations"
                                                        if "newton_iterations" in st else "")
        else:
            counts = (f"{st.get('steps')} steps, {st.get('newton_iterations')} Newton iterations"
                      if m == REFERENCE else f"{st.get('steps')} steps, {st.get('rejected_steps')} rejected, "
                                         f"{st.get('rhs_evaluations')} right-hand sides")
        rows.append([model_title(m), r.status, st.get("wall_time"), st.get("wall_per_simulated_second"), counts,
                     r.attrs.get("version", "?")])
    out = [html.table(["model", "status", "wall time (s)", "wall s per simulated s", "counts", "version"], rows,
                      text_columns=2)]
    for m, r in ((REFERENCE, c.reference), (JUDGED, c.judged)):
        opts = [[k, str(v)] for k, v in r.options.items()]
        out.append(f"<h3>{model_title(m)}: options and resolution</h3>"
                   + html.table(["option", "value"], opts, text_columns=2))
    return "".join(out)


# ---------------------------------------------------------------- index

def index_findings(pages: list[ScenePage]) -> list[str]:
    """Per scene, in words: the quantities on which the judged run is far from the reference.

    Parameters
    ----------
    pages : list of ScenePage
        The report's scene pages.

    Returns
    -------
    list of str
        One sentence per scene: those more than 10 % of the peak apart, those within 2 %, or why
        there is no comparison.
    """
    out = []
    for p in pages:
        c = p.comparison
        if c is None:
            out.append(f"{p.scene.title}: no comparison ({p.problem}).")
            continue
        n = len(p.scene.beams)
        rows = [r for r in c.rows if r.get("max_rel") is not None and np.isfinite(r["max_rel"])]
        far = sorted((r for r in rows if r["max_rel"] > 0.1), key=lambda r: -r["max_rel"])
        close = [r for r in rows if r["max_rel"] <= 0.02]
        text = f"{p.scene.title}: "
        if c.valid_until is not None:
            text += f"(judged {judged_span(c)}) "
        if far:
            text += f"the {_judged(c)} departs from the reference on " + ", ".join(
                f"{label(r['quantity'], n)[0]} ({_pct(r['max_rel'])} of peak)" for r in far) + ". "
        else:
            text += f"the {_judged(c)} stays within 10% of the reference's peak on every quantity. "
        if close:
            text += "Within 2%: " + ", ".join(label(r["quantity"], n)[0] for r in close) + "."
        out.append(text)
    return out


def _pair_figures(pages: list[ScenePage]) -> str:
    found = {p.scene.name: p.comparison for p in pages if p.comparison is not None}
    out = []
    for elastic, plastic in PAIRS:
        if elastic not in found or plastic not in found:
            continue
        n = len(found[plastic].scene.beams)
        for q in ("w_mid_1", "M_mid_1"):
            entries = [(f"{model_title(m)}, {'elasto-plastic' if p else 'elastic'}", run_of(c, m).t,
                        run_of(c, m).series[q], m, p)
                       for p, c in ((False, found[elastic]), (True, found[plastic])) for m in (REFERENCE, JUDGED)]
            title, unit = label(q, n)
            title = f"{found[plastic].scene.title.replace(', elasto-plastic', '')}: {title}"
            flags = [c.valid_until for c in (found[elastic], found[plastic]) if c.valid_until is not None]
            out.append(html.image(figures.elastic_and_plastic(entries, title, unit, min(flags, default=None)),
                                  f"{plastic}: {q}"))
    return "".join(out)


def hard_cases_html(pages: list[ScenePage]) -> str:
    """The hard-cases table: each case's runs, residual bounds and outcome against the one it declares.

    Each row holds each model's status and validity, its residual bounds (the scene's energy
    acceptance keys, judged up to the first validity flag) against what was measured, and its
    outcome against the one it declares: "as expected" or, in red, "unexpected".

    Parameters
    ----------
    pages : list of ScenePage
        The hard cases' pages.

    Returns
    -------
    str
        The table's HTML.
    """
    rows, classes = [], []
    for p in pages:
        c = p.comparison
        o = outcome_of(p.scene, c, p.problem)
        verdict = "as expected" if o.as_expected else "unexpected"
        if c is None:
            rows.append([html.link(p.file, p.scene.title), "failed", p.problem, "", p.scene.expect or "not declared",
                         f"{verdict}: {o.why}"])
            classes.append("fail")
            continue
        runs = [f"{r.status}; {r.validity}" for r in (c.judged, c.reference)]
        bounds = []
        lookup = {r["quantity"]: r for r in compare.energy_rows(c.energy)} if c.energy else {}
        for key, limit in p.scene.acceptance.items():
            q, m = split_acceptance_key(key)
            if q == "energy":
                value = lookup.get("energy", {}).get(m)
                bounds.append(f"{m} {value:.3g} ≤ {limit:.3g}" if value is not None else f"{m}: not computed")
        if bounds and c.valid_until is not None:
            bounds.append(f"up to {c.valid_until:.4g}")
        rows.append([html.link(p.file, p.scene.title), runs[0], runs[1], "; ".join(bounds) or "none stated",
                     p.scene.expect or "not declared", f"{verdict}: {o.why}"])
        classes.append("pass" if o.as_expected else "fail")
    return html.table(["case", f"{model_title(JUDGED)}: status; validity", f"{model_title(REFERENCE)}: status; validity",
                       "residual bounds", "declared outcome", "outcome"], rows, classes, text_columns=6)


def unexpected_hard_cases(pages: list[ScenePage]) -> list[str]:
    """The titles of the hard cases whose outcome is not the one they declare.

    Parameters
    ----------
    pages : list of ScenePage
        The report's scene pages; those of scenes in a folder named "hard" are the hard cases.

    Returns
    -------
    list of str
        Their titles, in the pages' order.
    """
    return [p.scene.title for p in pages if Path(p.scene.path).parent.name == "hard"
            and not outcome_of(p.scene, p.comparison, p.problem).as_expected]


def index_html(pages: list[ScenePage], claims: list[dict], wall: float, accuracy: str = "") -> str:
    """The report's index: the hard cases, a table of every scene, where the models part, the paper's claims.

    Parameters
    ----------
    pages : list of ScenePage
        The report's scene pages.
    claims : list of dict
        The paper's claims evaluated (``claims.paper_claims``).
    wall : float
        The report's wall time (s).
    accuracy : str, optional
        The HTML of what accuracy costs (a study's chart); empty to leave that section out.

    Returns
    -------
    str
        The page's HTML, whole.
    """
    parts = ["<h1>Validation report: modal model against the FE reference</h1>",
             f"<p>{len(pages)} scenes, both models, made in {wall:.0f} s. Each scene's page has the figures, "
             "the metric table, the runs and the scene file.</p>"]
    hard = [p for p in pages if Path(p.scene.path).parent.name == "hard"]
    if hard:
        parts.append("<h2>Hard cases</h2><p>Each scene's comment says what must hold and why, and its "
                     "<code>[scene] expect</code> declares the outcome: it stays valid and meets its bounds, or it is "
                     "flagged before it fails and meets them up to the flag. A model that leaves its validity says "
                     "when, and its page shades what follows. Only an outcome other than the declared one is "
                     "unexpected.</p>" + hard_cases_html(hard))
    parts.append("<h2>Scenes</h2>")
    rows, classes = [], []
    for p in pages:
        c = p.comparison
        if c is None:
            rows.append([p.scene.title, "failed", "", None, None, None, html.link(p.file, p.problem)])
            classes.append("fail")
            continue
        worst = max((r for r in c.rows if r.get("max_rel") is not None and np.isfinite(r["max_rel"])),
                    key=lambda r: r["max_rel"], default=None)
        verdict = ("no thresholds" if not p.scene.acceptance
                   else "thresholds met" if c.passed else f"{len(c.failures)} thresholds exceeded")
        energy = c.energy[JUDGED_ROLE].relative if JUDGED_ROLE in c.energy else None
        span = "the whole run" if c.valid_until is None else f"up to {c.valid_until:.4g} (a validity flag)"
        rows.append([f'{p.scene.title}', verdict, span, worst["quantity"] if worst else None,
                     worst["max_rel"] if worst else None, energy, html.link(p.file, p.file)])
        classes.append("" if not p.scene.acceptance else "pass" if c.passed else "fail")
    table = html.table(["scene", "acceptance", "judged over", "worst quantity", "its max |err| / peak",
                        f"{model_title(JUDGED)} energy residual (rel.)", "page"], rows, classes, text_columns=4)
    parts.append(table)
    parts.append("<h2>Where the models part</h2>" + "".join(f'<p class="finding">{html.esc(f)}</p>'
                                                             for f in index_findings(pages)))
    figs = _pair_figures(pages)
    if figs:
        parts.append("<h2>Elastic and elasto-plastic, both models</h2>" + figs)
    if claims:
        parts.append("<h2>The paper's claims, checked on the models</h2><p>MODEL.md section 1; the paper makes "
                     "the mean, amplitude and frequency claims for the single pendulum, and they are tried on "
                     "the double pendulum too.</p>")
        rows, classes = [], []
        others = list(dict.fromkeys(k for cl in claims for k in cl if k not in ("claim", JUDGED, REFERENCE)))
        for cl in claims:
            m_ok, m_txt = cl[JUDGED]
            f_ok, f_txt = cl[REFERENCE]
            rows.append([cl["claim"], ("holds" if f_ok else "does not hold") + f": {f_txt}",
                         ("holds" if m_ok else "does not hold") + f": {m_txt}"]
                        + [(("holds" if cl[o][0] else "does not hold") + f": {cl[o][1]}") if o in cl
                           else "(a claim about deformation)" for o in others])
            classes.append("pass" if m_ok and f_ok else "warn" if m_ok or f_ok else "fail")
        parts.append(html.table(["claim", model_title(REFERENCE), model_title(JUDGED)] + [model_title(o) for o in others],
                                rows, classes, text_columns=3 + len(others)))
        parts.append("<p>Where a claim holds in one model and not in the other, the models disagree about it; "
                     "that is a finding, and the scene's page shows where the series part.</p>")
    if accuracy:
        parts.append("<h2>What accuracy costs</h2>" + accuracy)
    return html.page("Validation report", "\n".join(parts))
