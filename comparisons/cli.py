"""``beamval``: the suite's command line."""
from __future__ import annotations

import argparse
import gc
import math
import os
import signal
import sys
from pathlib import Path

# LLVM at -O1 compiles the modal kernels in 48 s where -O3 takes 61 s (a fresh cache, this
# machine), and both compute the same bits at the same speed (no fast-math; docs/performance.md,
# One compile, cached). Set before anything imports numba, so that the workers a command starts
# inherit it; a user's own NUMBA_OPT wins.
os.environ.setdefault("NUMBA_OPT", "1")

from . import registry  # noqa: E402
from .runs import results
from .runs.folders import FolderError
from .runs.run import MAX_ESTIMATE, RunInterrupted, default_output, estimated, refuse_if_too_long, run_scene
from .scenes.reader import SceneError, load_scene


MAX_SECONDS = 1e4           # as a scene's duration


def _run(args) -> int:
    if args.out and len(args.scenes) > 1:
        print("beamval run: --out names one file; give one scene with it", file=sys.stderr)
        return 2
    scenes = [load_scene(path) for path in args.scenes]
    for scene in scenes:                # every output, before the first run computes
        results.check_writable(args.out or default_output(scene, args.model))
    estimates = [estimated(scene, args.model) for scene in scenes]      # and every cost
    for scene, estimate in zip(scenes, estimates):
        refuse_if_too_long(scene, args.model, estimate, args.max_estimate, args.force)
    status = 0
    for k, (path, scene) in enumerate(zip(args.scenes, scenes)):
        try:
            out, res = run_scene(scene, args.model, out=args.out, progress=not args.quiet, signals=True,
                                 estimate=estimates[k])
        except RunInterrupted as e:
            rest = args.scenes[k + 1:]
            print(f"{path}: {e}" + (f"; not run: {', '.join(rest)}" if rest else ""), file=sys.stderr)
            return e.exit_code
        except results.ResultWriteError as e:
            rest = args.scenes[k + 1:]
            print(f"beamval: {e}" + (f"; not run: {', '.join(rest)}" if rest else ""), file=sys.stderr)
            return 1
        if res.status != "ok":
            print(f"{path}: {args.model} run stopped at t = {res.t_fail:.6g} s: {res.status}; "
                  f"the {len(res.t)} samples computed so far are in {out}", file=sys.stderr)
            status = 1
        else:
            guess = estimates[k]
            print(f"{out}  ({res.stats['wall_time']:.2f} s wall, {res.stats.get('steps', '?')} steps"
                  + (f"; estimated {guess.seconds:.2g} s, {guess.steps} steps" if guess else "") + ")")
        validity = getattr(res, "validity", "valid")
        if validity != "valid":
            print(f"{path}: the {args.model} model is {validity}; its results after that are outside what it "
                  "can represent", file=sys.stderr)
    return status


def _export(args) -> int:
    from .runs.provenance import check_against_scene

    try:
        res = results.read_result(args.result)
        warnings = check_against_scene(res, load_scene(args.scene), res.model, args.force) if args.scene else []
    except results.ResultError as e:
        print(f"beamval: {e}", file=sys.stderr)
        return 2
    for w in warnings:
        print(f"warning: {w}", file=sys.stderr)
    results.export_csv(res, args.csv)
    print(f"{args.csv}: {len(res.t)} rows, columns {', '.join(results.export_columns(res))}")
    return 0


def _bench(args) -> int:
    import json

    done = registry.get(args.model).benchmark(args.duration, args.repeat)
    if done is None:
        print(f"beamval bench: the {args.model} model has no benchmark", file=sys.stderr)
        return 2
    text, figures = done
    print(text)
    json_path = Path(args.json or f"results/bench_{args.model}.json")
    json_path.parent.mkdir(parents=True, exist_ok=True)
    json_path.write_text(json.dumps(figures, indent=2))
    print(f"written {json_path}")
    return 0


def _compared(args, scene) -> tuple[dict, str, str | None]:
    """({judged name: its file, or None to run that model}, the reference's name, its file or None)."""
    judged_default, reference_default = registry.compared_pair()
    judged = {}
    for item in args.result:
        name, eq, path = item.partition("=")
        if not name or (eq and not path):
            raise SceneError("--result", item, "give NAME=FILE (a result file, say one made by beamval import) "
                                               "or the name of a model to run")
        if not eq and name not in registry.names():
            raise SceneError("--result", item, f"no such model; the installed ones are {', '.join(registry.names())}"
                                               ", or give NAME=FILE")
        judged[name] = path or None
    if not judged:
        judged[judged_default] = args.modal_result
    reference, reference_file = args.reference or reference_default, None
    if reference not in registry.names():
        reference_file = reference
        reference = results.read_result(reference_file).model
    elif reference == reference_default:
        reference_file = args.fem_result
    return judged, reference, reference_file


def _compare(args) -> int:
    from .metrics import compare
    from .report.compared import beyond_validity, compare_results, judged_span
    from .runs.parallel import Task, cost, run_tasks
    from .runs.provenance import check_results

    scene = load_scene(args.scene)
    try:
        judged, reference, reference_file = _compared(args, scene)
        paths = {**judged, reference: reference_file}
        missing = [m for m, p in paths.items() if p is None]
        for m in missing:                       # refused before anything runs
            refuse_if_too_long(scene, m, estimated(scene, m), args.max_estimate, args.force)
        if missing:
            tasks = [Task(str(scene.path), m, str(Path(args.out) / f"{scene.name}.{m}.h5")) for m in missing]
            for t in tasks:
                results.check_writable(t.out)
            outcomes, _ = run_tasks(tasks, [scene.duration] * len(tasks), [cost(t, scene) for t in tasks],
                                    jobs=min(args.jobs, len(tasks)), progress=not args.quiet)
            for t, o in zip(tasks, outcomes):
                if o.status.startswith("error"):
                    print(f"{args.scene}: {t.model} run failed: {o.message}", file=sys.stderr)
                    return 1
                paths[t.model] = t.out
        read = {name: results.read_result(path) for name, path in paths.items()}
        forced = check_results(scene, read, force=args.force)
    except results.ResultError as e:
        print(f"beamval: {e}", file=sys.stderr)
        return 2
    for w in forced:
        print(f"warning: {w}", file=sys.stderr)
    passed = True
    for name in judged:
        cmp = compare_results(scene, read[name], read[reference])
        print(f"{scene.title}: {name} {paths[name]} against {reference} {paths[reference]} ({cmp.grid})"
              + (f" (forced: {'; '.join(forced)})" if forced else ""))
        print(f"metrics taken {judged_span(cmp)}")
        print(compare.format_table(cmp))
        for line in beyond_validity(cmp):
            print(line)
        print(compare.format_failures(cmp))
        passed &= cmp.passed
    for name, r in read.items():
        print(f"validity of the {name} result: {r.validity}")
        if r.status != "ok":
            print(f"note: the {name} result stopped at t = {r.t_fail:.6g} s ({r.status}); compared up to there",
                  file=sys.stderr)
    return 0 if passed else 1


def _report(args) -> int:
    from .report import pipeline as report
    from .scenes.reader import bundled_scenes, hard_scenes

    if args.hard and args.scenes:
        print("beamval report: --hard reports the bundled hard cases; give no scenes with it", file=sys.stderr)
        return 2
    paths = list(hard_scenes()) if args.hard else args.scenes or list(bundled_scenes())
    if args.hard and args.out == "reports":
        args.out = "reports-hard"
    added = {}
    for item in args.add:
        name, eq, path = item.partition("=")
        if not (name and eq and path):
            print(f"beamval report: --add {item!r}: give NAME=FILE, a result file (say one of beamval import)",
                  file=sys.stderr)
            return 2
        added[name] = path
    try:
        made = report.build(paths, out_dir=args.out, jobs=args.jobs, progress=not args.quiet, force=args.force,
                            added=added)
    except report.ReportError as e:
        print(f"beamval: {e}", file=sys.stderr)
        return 2
    print(f"written {made.index}")
    status = 0
    if made.failed:
        print(f"beamval report: {len(made.failed)} scene(s) failed, shown as failed on the index: "
              + "; ".join(made.failed), file=sys.stderr)
        status = 1
    if made.unexpected:
        print(f"beamval report: {len(made.unexpected)} hard case(s) did not behave as they declare "
              "([scene] expect), shown as unexpected on the index: " + "; ".join(made.unexpected), file=sys.stderr)
        status = 1
    return status


def model_name(text: str) -> str:
    """An installed model's name, for argparse, which turns the refusal into exit 2 naming the option.

    The installed packages' list is read only for a name outside the suite's own.

    Parameters
    ----------
    text : str
        The argument as typed.

    Returns
    -------
    str
        ``text``.

    Raises
    ------
    argparse.ArgumentTypeError
        When no installed model has that name; the message lists the installed ones.
    """
    if not registry.is_model(text):
        raise argparse.ArgumentTypeError(f"unknown model {text!r}; installed: {', '.join(registry.names())}")
    return text


def positive_seconds(text: str) -> float:
    """A duration in s: finite and > 0 (argparse turns the refusal into exit 2 naming the option).

    Parameters
    ----------
    text : str
        The argument as typed.

    Returns
    -------
    float
        The duration (s).

    Raises
    ------
    argparse.ArgumentTypeError
        When it is not a number, or not in (0, ``MAX_SECONDS``].
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (math.isfinite(value) and 0.0 < value <= MAX_SECONDS):
        raise argparse.ArgumentTypeError(f"{text} must be > 0 and <= {MAX_SECONDS:g} s")
    return value


def estimate_limit(text: str) -> float:
    """A wall-time limit in s: finite and > 0.

    Parameters
    ----------
    text : str
        The argument as typed.

    Returns
    -------
    float
        The limit (s).

    Raises
    ------
    argparse.ArgumentTypeError
        When it is not a finite number > 0.
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"{text} must be a finite number of seconds > 0")
    return value


def _estimate_options(p: argparse.ArgumentParser, force: bool = True):
    p.add_argument("--max-estimate", type=estimate_limit, default=MAX_ESTIMATE, metavar="SECONDS",
                   help=f"refuse a modal run whose estimated wall time is above this (default {MAX_ESTIMATE:g} s); "
                        "the estimate is printed above the progress bar")
    if force:
        p.add_argument("--force", action="store_true", help="run a modal run estimated above --max-estimate anyway")


def at_least_one(text: str) -> int:
    """A count: a whole number >= 1.

    Parameters
    ----------
    text : str
        The argument as typed.

    Returns
    -------
    int
        The count.

    Raises
    ------
    argparse.ArgumentTypeError
        When it is not a whole number, or below 1.
    """
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text} must be >= 1")
    return value


def _study(args) -> int:
    from .studies import answer, design
    from .studies.store import Store
    from .studies.outputs import write_outputs
    from .studies.study import run_study

    presets = design.presets()
    if len(args.what) == 2 and args.what[0] in presets:
        preset, scene_arg = args.what
    elif len(args.what) == 1:
        preset, scene_arg = None, args.what[0]
    else:
        print(f"beamval study: give SCENE, or a preset and SCENE: {' | '.join(f'{p} SCENE' for p in presets)}",
              file=sys.stderr)
        return 2
    scene = load_scene(scene_arg)
    target = answer.parse_target(args.target) if args.target else None
    points = (design.preset_points(preset, scene) if preset else []) + design.sweep_points(scene, args.sweep)
    if not points:
        print(f"beamval study: nothing to run: give --sweep KEY=V1,V2,... or a preset ({', '.join(presets)})",
              file=sys.stderr)
        return 2
    out = Path(args.out or Path("results") / f"study-{scene.name}")
    store = None if args.no_store else Store(args.store)
    study = run_study(scene, list(dict.fromkeys(points)), out, reference_file=args.reference,
                      reference_resolution=args.reference_resolution, jobs=args.jobs, store=store,
                      progress=not args.quiet, scheduler=args.scheduler, max_estimate=args.max_estimate,
                      force=args.force)
    csv_path, html_path = write_outputs(study, out)
    print(f"{len(study.rows)} points: {csv_path}, {html_path}")
    for f in study.failures:
        print(f"beamval study: a point failed: {f}", file=sys.stderr)
    if target:
        quantity, metric, limit = target
        if quantity not in study.quantities:
            print(f"beamval study: --target: {quantity!r} is not compared; the quantities are "
                  f"{', '.join(study.quantities)}", file=sys.stderr)
            return 2
        if quantity in study.unresolved:
            print(f"the reference moves by {study.floor[quantity]:.2g} (rms_rel) on {quantity} under one refinement: "
                  "it cannot judge the target")
            return 1
        best = study.cheapest(quantity, metric, limit)
        if best is None:
            print(f"no swept configuration reaches {quantity}.{metric} <= {limit:g}")
            return 1
        print(f"cheapest configuration with {quantity}.{metric} <= {limit:g}: {best['label']} "
              f"({best[f'{quantity}.{metric}']:.3g}, {best['wall_s']:.3g} s)"
              + (f"; judged up to t = {best['judged_until']:.4g} s only, where a run left its validity"
                 if best.get("judged_until") is not None else ""))
        if args.write_scene:
            point = next(p for p in points if p.label == best["label"])
            Path(args.write_scene).write_text(answer.scene_with(scene, point))
            print(f"written {args.write_scene}")
    elif args.write_scene:
        print("beamval study: --write-scene needs --target", file=sys.stderr)
        return 2
    return 0


def _regress(args) -> int:
    from .runs import baselines
    folder = Path(args.baselines or baselines.DEFAULT)
    if args.scenes:
        pairs = [(name, m) for name in args.scenes for m in registry.names()
                 if baselines.path_of(folder, name, m).exists()]
        missing = [name for name in args.scenes if not any(n == name for n, _ in pairs)]
        if missing:
            print(f"beamval regress: no baseline of {', '.join(missing)} in {folder}; make one with beamval "
                  f"bless {missing[0]} --baselines {folder}", file=sys.stderr)
            return 2
    else:
        pairs = sorted((baselines.scene_of(p), baselines.model_of(p)) for p in folder.glob("*.h5"))
        if not pairs:
            print(f"beamval regress: no baselines in {folder}; make them with beamval bless SCENE "
                  "--baselines FOLDER, or give the folder that holds them (--baselines)", file=sys.stderr)
            return 2
    failed = 0
    for name, model in pairs:
        check = baselines.regress(name, model, folder)
        label = f"{baselines.key_of(name)} [{model}]"
        if check.stale:
            print(f"FAIL {label}: stale: the scene's text is not the one its baseline was made from; "
                  f"if the edit is meant, bless it (beamval bless {name})")
        elif check.shifts:
            print(f"FAIL {label}:")
        else:
            print(f"ok   {label}  (margin {check.margin:.3g})" if math.isfinite(check.margin) else f"ok   {label}")
        for shift in check.shifts:
            print(f"  {shift.describe()}")
        failed += not check.passed
    if failed:
        print(f"beamval regress: {failed} of {len(pairs)} runs moved beyond their baselines' tolerances or are "
              "stale; if the change is meant, beamval bless the scenes", file=sys.stderr)
        return 1
    return 0


def _bless(args) -> int:
    from .runs import baselines
    args.baselines = args.baselines or baselines.DEFAULT
    existed = {(baselines.key_of(n), m): baselines.path_of(args.baselines, n, m).exists()
               for n in args.scenes for m in registry.names()}
    made = baselines.bless(args.scenes, args.baselines, duration=args.duration,
                           say=lambda text: print(f"beamval bless: {text}", flush=True))
    for new, changes in made:
        path = baselines.path_of(args.baselines, new.scene_name, new.model)
        state = "what changed:" if changes else "unchanged" if existed[new.scene_name, new.model] else "new"
        print(f"blessed {path}: {state}")
        for c in changes:
            print(f"  {c}")
        bounds = [d["bound"] for d in new.derivation.values()]
        print(f"  tolerances: {bounds.count('movement')} of {len(bounds)} columns set by their measured movement, "
              f"the others by the floor ({baselines.FLOOR:g} of peak), times {baselines.SAFETY:g}")
    return 0


def _import(args) -> int:
    from .runs.imported import import_result

    scene = load_scene(args.scene)
    results.check_writable(args.out)
    path, grid = import_result(scene, args.file, args.name, args.out)
    print(f"{path}: {args.file} as {args.name!r}, a result of {scene.name} ({grid})")
    return 0


def _models(args) -> int:
    names = registry.names()
    for name in names:
        model = registry.get(name)
        print(f"{name}: {model.title} -- {model.description}")
        for preset, (doc, _) in model.study_presets().items():
            print(f"    study preset {preset}: {doc}")
        if args.options:
            table = model.options()
            width = max(map(len, table), default=0)
            for key, o in table.items():
                default = o.default if not isinstance(o.default, tuple) else list(o.default)
                print(f"    {key:{width}s}  = {default!r:18s}  {o.doc}")
    print(f"({len(names)} models, from the {registry.GROUP} entry points; --options lists their options)")
    return 0


def _scenes(args) -> int:
    from .scenes.reader import bundled_scenes, hard_scenes
    scenes = {name: load_scene(path) for name, path in {**bundled_scenes(), **hard_scenes()}.items()}
    width = max(map(len, scenes))
    for name, scene in scenes.items():
        kind = "static" if scene.analysis.static else f"{scene.duration:g} s"
        print(f"{name:{width}s}  {len(scene.beams)} beam{'s' if len(scene.beams) > 1 else ' '}  {kind:>7s}  "
              f"{scene.title}")
    print(f"(bundled in {next(iter(bundled_scenes().values())).parent}; a name works wherever a scene file does)")
    return 0


def parser() -> argparse.ArgumentParser:
    """The ``beamval`` command line: its subcommands, their arguments and help.

    Returns
    -------
    argparse.ArgumentParser
        With the subcommands run, export, bench, compare, report, study, regress, bless, import,
        models and scenes, each calling its handler (``args.func``).
    """
    p = argparse.ArgumentParser(prog="beamval", description="Cross-validation of elasto-plastic beam models.")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a model on one or more scene files and write HDF5 results")
    r.add_argument("scenes", nargs="+", help="scene TOML files, or names of bundled scenes (beamval scenes)")
    r.add_argument("--model", type=model_name, default=registry.DEFAULT_MODEL,
                   help="an installed model (beamval models lists them; default modal)")
    r.add_argument("--out", help="result file (default results/<scene>.<model>.h5)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    _estimate_options(r)
    r.set_defaults(func=_run)
    e = sub.add_parser("export", help="write a result file's time series as CSV (MODEL.md section 4 columns)")
    e.add_argument("result")
    e.add_argument("--csv", required=True)
    e.add_argument("--scene", help="refuse the result unless it was computed from this scene (file or bundled name) "
                                   "and ran to its end")
    e.add_argument("--force", action="store_true", help="export a result that does not match --scene, with a warning; "
                                                         "the file's own integrity (checksums, format) is never overridden")
    e.set_defaults(func=_export)
    b = sub.add_parser("bench", help="wall seconds per simulated second on the paper's scenes")
    b.add_argument("--model", type=model_name, default=registry.DEFAULT_MODEL,
                   help="an installed model (default modal)")
    b.add_argument("--json", help="where to write the figures (default results/bench_<model>.json)")
    b.add_argument("--duration", type=positive_seconds, help="simulate this long instead of the scenes' duration")
    b.add_argument("--repeat", type=at_least_one, default=3, help="best of this many runs (the machine may be shared)")
    b.set_defaults(func=_bench)
    c = sub.add_parser("compare", help="run both models on a scene (or read their results) and compare them; "
                                       "exits 1 when an acceptance threshold of the scene is exceeded")
    c.add_argument("scene", help="a scene TOML file or a bundled scene's name")
    c.add_argument("--result", action="append", default=[], metavar="NAME=FILE",
                   help="a result to judge (a file, say from beamval import; or a model's name, to run it); "
                        "several may be given (default: the modal model)")
    c.add_argument("--reference", metavar="MODEL|FILE", help="what to judge against: a model to run, or a result "
                                                             "file (default: the FE reference)")
    c.add_argument("--modal-result", help="use this modal result file instead of running the modal model")
    c.add_argument("--fem-result", help="use this FE result file instead of running the FE reference")
    c.add_argument("--out", default="results", help="folder for the result files of the runs (default results)")
    c.add_argument("--jobs", type=at_least_one, default=2, help="runs in parallel (default 2)")
    c.add_argument("--quiet", action="store_true", help="no progress bar")
    c.add_argument("--force", action="store_true", help="compare results that do not match the scene (another "
                                                         "or edited scene, swapped models, a shorter run), with warnings; "
                                                         "and run a modal run estimated above --max-estimate")
    _estimate_options(c, force=False)
    c.set_defaults(func=_compare)
    rp = sub.add_parser("report", help="run both models on scenes (default: every bundled scene) and write the "
                                       "HTML validation report")
    rp.add_argument("scenes", nargs="*", help="scene TOML files or bundled scene names (default: every bundled scene)")
    rp.add_argument("--out", default="reports", help="report folder (default reports)")
    rp.add_argument("--jobs", type=at_least_one, default=2, help="runs in parallel (default 2)")
    rp.add_argument("--hard", action="store_true", help="the hard cases (beamval scenes lists them) instead, into "
                                                        "reports-hard/ unless --out says otherwise")
    rp.add_argument("--add", action="append", default=[], metavar="NAME=FILE",
                    help="a result file (say from beamval import) to show on the page of its scene, beside the models")
    rp.add_argument("--quiet", action="store_true", help="no progress bar")
    rp.add_argument("--force", action="store_true", help="build pages from results that do not match their scene, "
                                                          "with warnings")
    rp.set_defaults(func=_report)
    st = sub.add_parser("study", help="what accuracy costs: sweep options (or a model's preset), judge every "
                                      "point against the FE reference, write study.csv and study.html")
    st.add_argument("what", nargs="+", metavar="[PRESET] SCENE", help="a scene file or bundled name, after an "
                                                                      "optional preset (beamval models lists "
                                                                      "each model's)")
    st.add_argument("--sweep", action="append", default=[], metavar="KEY=V1,V2,...",
                    help="a scene option path and TOML values, e.g. modal.grid=[20,10],[40,20]; several form "
                         "their product")
    ref = st.add_mutually_exclusive_group()
    ref.add_argument("--reference", metavar="FILE", help="an FE result file to judge against (default: the FE "
                                                         "reference at --reference-resolution)")
    ref.add_argument("--reference-resolution", default="reference",
                     help="the FE resolution of the reference: reference (default) or default")
    st.add_argument("--out", help="folder for study.csv and study.html (default results/study-<scene>)")
    st.add_argument("--jobs", type=at_least_one, default=2, help="runs in parallel (default 2)")
    st.add_argument("--scheduler", metavar="ADDRESS", help="run the points on this Dask distributed scheduler "
                                                           "(tcp://HOST:PORT) instead of local processes")
    st.add_argument("--store", default="results/store", help="the result store (default results/store)")
    st.add_argument("--no-store", action="store_true", help="compute every point, keep nothing between studies")
    st.add_argument("--target", metavar="QUANTITY.METRIC=VALUE", help="print the cheapest configuration meeting it, "
                                                                      "e.g. M_mid_1.rms_rel=0.01")
    st.add_argument("--write-scene", metavar="FILE", help="with --target: write the scene with that configuration")
    st.add_argument("--quiet", action="store_true", help="no progress bar")
    _estimate_options(st)
    st.set_defaults(func=_study)
    rg = sub.add_parser("regress", help="run scenes (short versions) and compare both models with their golden "
                                        "baselines; exits 1 naming every quantity that moved beyond its tolerance")
    rg.add_argument("scenes", nargs="*", help="scene files or bundled names (default: every scene with a baseline)")
    rg.add_argument("--baselines", default=None,
                    help="the baselines' folder (default: the bundled scenes' baselines, shipped with beamval)")
    rg.set_defaults(func=_regress)
    bl = sub.add_parser("bless", help="rewrite the golden baselines of scenes, both models, and print what changed")
    bl.add_argument("scenes", nargs="+", help="scene files or bundled names")
    bl.add_argument("--baselines", default=None,
                    help="the baselines' folder (default: the bundled scenes' baselines, shipped with beamval)")
    bl.add_argument("--duration", type=positive_seconds, default=0.1,
                    help="simulated seconds of each baseline run (default 0.1; a scene that yields later needs more)")
    bl.set_defaults(func=_bless)
    im = sub.add_parser("import", help="turn another code's time series (CSV or HDF5: t and MODEL.md section 4 "
                                       "columns) into a result of a scene, to compare and report like a model's")
    im.add_argument("scene", help="the scene the series were computed for (file or bundled name)")
    im.add_argument("file", help="a CSV with a header row, or an HDF5 file of 1-d datasets: t and any columns")
    im.add_argument("--as", dest="name", required=True, help="the result's name, e.g. opensees (not a model's)")
    im.add_argument("--out", required=True, help="the result file to write")
    im.set_defaults(func=_import)
    md = sub.add_parser("models", help="list the installed models (beamval.models entry points) and their options")
    md.add_argument("--options", action="store_true", help="each model's option table with defaults")
    md.set_defaults(func=_models)
    sc = sub.add_parser("scenes", help="list the bundled scenes; their names work wherever a scene file does")
    sc.set_defaults(func=_scenes)
    return p


def main(argv=None) -> int:
    """Run the command ``argv`` (default: the process's own arguments, ``beamval``'s) and return its exit code.

    A refusal is printed to stderr as "beamval: <the error>", never as a traceback.

    Parameters
    ----------
    argv : list of str or None, optional
        The arguments after ``beamval``; None for the process's own.

    Returns
    -------
    int
        The command's own code; 1 when a result was computed but could not be written; 2 for a
        bad scene, result file, folder or model name (and argparse's usage errors, which exit);
        128 + the signal's number when stopped by SIGINT or SIGTERM.
    """
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except results.ResultWriteError as e:       # computed, but not kept: the command failed
        print(f"beamval: {e}", file=sys.stderr)
        return 1
    except (SceneError, results.ResultError, FolderError, registry.UnknownModel) as e:
        print(f"beamval: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as e:             # SIGINT, or SIGTERM where runs go to worker processes
        signum = getattr(e, "signum", signal.SIGINT)
        print(f"beamval: stopped by {signal.Signals(signum).name}", file=sys.stderr)
        return 128 + signum
    finally:
        if argv is None:
            # the process ends with the command: the interpreter's collections at exit would walk every
            # object numba made (0.2 s); frozen, they are left to the exit
            gc.freeze()


if __name__ == "__main__":
    sys.exit(main())
