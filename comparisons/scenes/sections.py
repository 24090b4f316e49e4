"""The checks of the scene sections that stand on their own: ``[analysis]``, ``[acceptance]``,
the output grid of ``[scene]``, and the model sections (whose options each model checks).

``parse`` calls them in its order of sections; ``checked_options`` also serves the studies, which
check options given on the command line the way a file's are.
"""
from __future__ import annotations

from .. import registry
from ..metrics.registry import canonical
from ..metrics.thresholds import acceptance_problem
from ..quantities import ENERGY_QUANTITY, beam_columns, split_acceptance_key
from .checks import Checker
from .schema import (ANALYSES, ANALYSIS_KEYS, CONTROL_COMPONENTS, CONTROL_KEYS, MAX_LOAD_STEPS, MAX_SAMPLES,
                     TOP_KEYS, Analysis, Scene, SceneError)


def acceptance_limits(check: Checker, table, beams, probes, static) -> dict:
    """The ``[acceptance]`` section: each key's upper bound on a metric, checked.

    A key ``"<quantity>.<metric>" = limit`` is an upper bound on |metric| of the judged result against
    the reference, e.g. ``"w_mid_1.max_rel" = 0.1`` or ``"w_at_0.25_1.max_rel" = 0.1`` for a
    probe; ``"energy.judged_rel_residual"`` and ``"energy.reference_rel_residual"`` bound the
    judged result's and the reference's own energy-balance residuals. The old names of those
    metrics (``energy.modal_rel_residual``, ``energy.fem_rel_residual`` and the ``abs`` ones,
    `metrics.registry.ALIASES`) are read as the names they stand for.

    Parameters
    ----------
    check : Checker
        The checks of the scene's file.
    table : dict
        The ``[acceptance]`` section as read.
    beams : sequence of BeamSpec
        The scene's beams, whose columns the quantities name.
    probes : sequence of float
        The scene's probe positions (fractions of a beam's length).
    static : bool
        Whether the analysis is static (no energy balance, the static columns).

    Returns
    -------
    dict
        Each key, under the registry's name of its metric -> its limit, as a float.
    """
    check.table(table, "acceptance", set(table))
    quantities = [c for i, b in enumerate(beams, start=1)
                  for c in beam_columns(i, probes, plastic=b.material == "elastic-plastic", static=static)]
    out = {}
    for key, limit in table.items():
        where = f"acceptance.{key}"
        problem = acceptance_problem(key, quantities)
        if problem:
            check.fail(where, problem)
        if static and key.startswith(ENERGY_QUANTITY + "."):
            check.fail(where, "a static analysis has no energy balance to bound; remove it")
        quantity, metric = split_acceptance_key(key)
        named = f"{quantity}.{canonical(quantity, metric)}"
        if named in out:
            given = next(k for k in table if k != key and f"{quantity}.{canonical(*split_acceptance_key(k))}" == named)
            check.fail(where, f"bounds the same metric as acceptance.{given} ({named}); give it once")
        out[named] = check.number(limit, where, "acceptance")
    return out


def model_sections(check: Checker, raw: dict) -> dict:
    """Each model section of the file as a table, by the installed model's name.

    The sections are checked later, by the model, against the scene they belong to.

    Parameters
    ----------
    check : Checker
        The checks of the scene's file.
    raw : dict
        The whole file as read; every key other than TOP_KEYS must name an installed model.

    Returns
    -------
    dict
        A model's name -> a copy of its section.
    """
    sections = {}
    for key, value in raw.items():
        if key in TOP_KEYS:
            continue
        if not registry.is_model(key):
            installed = registry.names()
            check.fail(key, f"unknown section; allowed: {', '.join(sorted(TOP_KEYS | set(installed)))} "
                            f"(a section per installed model: {', '.join(installed)})")
        if not isinstance(value, dict):
            check.fail(key, f"must be a table of the {key} model's options, got {type(value).__name__}")
        sections[key] = dict(value)
    return sections


def checked_options(scene: Scene, model: str, overrides: dict, origin: str) -> dict:
    """One model's options for this scene with ``overrides`` over its own section, checked by the model.

    The model checks them against the scene; a SceneError names ``origin`` (say, the file, or
    the command-line argument that asked for them) and the key.

    Parameters
    ----------
    scene : Scene
        The scene the options are for.
    model : str
        An installed model's name.
    overrides : dict
        Options that replace the scene's own.
    origin : str or os.PathLike
        What gave the options, for the error.

    Returns
    -------
    dict
        The options as the model checked them.

    Raises
    ------
    SceneError
        Where the model refuses an option (key ``<model>.<option>``).
    """
    try:
        return registry.get(model).check_options(scene, {**scene.options_of(model), **overrides})
    except registry.OptionProblem as e:
        raise SceneError(origin, f"{model}.{e.key}", e.message) from None


def output_sample_count(check: Checker, duration: float, interval: float) -> int:
    """The output samples after t = 0: a whole number, so that both models sample one grid.

    Parameters
    ----------
    check : Checker
        The checks of the scene's file.
    duration, interval : float
        ``scene.duration`` and ``scene.output_interval``, each already in its range (s).

    Returns
    -------
    int
        duration / interval, at most MAX_SAMPLES.
    """
    if interval > duration:
        check.fail("scene.output_interval", f"{interval:g} must not exceed scene.duration = {duration:g}")
    ratio = duration / interval
    count = round(ratio)
    if abs(ratio - count) > 1e-9 * count:
        check.fail("scene.output_interval", f"{interval:g} s does not divide scene.duration = {duration:g} s "
                                            f"({ratio:.6g} intervals); choose an interval that does, e.g. "
                                            f"{duration / max(count, 1):.6g} s")
    if count > MAX_SAMPLES:
        check.fail("scene.output_interval", f"{interval:g} s gives {count:.3g} output samples, more than the "
                                            f"{MAX_SAMPLES:.0e} any result holds; raise it or shorten scene.duration")
    return count


def analysis_settings(check: Checker, table) -> Analysis:
    """The ``[analysis]`` section: dynamic, or static with its load steps and controlled coordinate.

    A dynamic analysis has no other key; a static one its load steps and, where given, the
    controlled coordinate (whose beam ``parse`` checks once the beams are known).

    Parameters
    ----------
    check : Checker
        The checks of the scene's file.
    table : dict
        The section as read (empty where the file has none).

    Returns
    -------
    Analysis
        The analysis's type and, for a static one, its settings.
    """
    table = check.table(table, "analysis", ANALYSIS_KEYS)
    kind = check.string(table.get("type", "dynamic"), "analysis.type", ANALYSES)
    if kind == "dynamic":
        for k in ("load_steps", "control"):
            if k in table:
                check.fail(f"analysis.{k}", 'only a static analysis (analysis.type = "static") has it')
        return Analysis()
    steps = table.get("load_steps", Analysis.load_steps)
    if isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= MAX_LOAD_STEPS:
        check.fail("analysis.load_steps", f"{steps!r} must be a whole number from 1 to {MAX_LOAD_STEPS}")
    control = None
    if "control" in table:
        c = check.table(table["control"], "analysis.control", CONTROL_KEYS)
        control = {"beam": check.string(check.required(c, "beam", "analysis.control"), "analysis.control.beam"),
                   "end": check.string(c.get("end", "tip"), "analysis.control.end", ("tip", "root")),
                   "component": check.string(check.required(c, "component", "analysis.control"),
                                             "analysis.control.component", CONTROL_COMPONENTS),
                   "value": check.number(check.required(c, "value", "analysis.control"), "analysis.control.value",
                                         "analysis.control.value")}
    return Analysis("static", steps, control)
