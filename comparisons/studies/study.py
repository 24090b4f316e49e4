"""A study: many configurations of one scene, each run once (or found in the store), each judged
against one FE reference, with what it cost; the table ``study.csv`` and the page ``study.html``.

The reference's own error is estimated from one refinement beyond it (twice the elements, half the
step): the floor below which a point's error is not resolved. A quantity whose floor is itself
large does not converge under refinement (the perfectly plastic hinge of a double pendulum): its
errors are reported as unresolved, not as findings.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

from .. import registry
from ..metrics.compare import compare_scene
from ..metrics.registry import STUDY_METRICS, names
from ..metrics.spans import valid_part, valid_until
from ..runs import folders
from ..runs.parallel import Task, cost, run_tasks
from ..runs.provenance import check_against_scene
from ..runs.results import read_result
from ..runs.run import estimated, refuse_if_too_long
from ..scenes.reader import Scene, SceneError
from .design import Point
from .distributed import run_on_dask
from .store import Store

METRICS = names(STUDY_METRICS)          # each point's columns <quantity>.<metric>, and what --target may bound
PARETO_METRIC = "rms_rel"
# a reference that moves by more than this under one refinement is not converged on that quantity
# (the elasto-plastic double pendulum's inner midspan fibres: 4 to 5 %): it cannot judge a 1 % target
UNRESOLVED_FLOOR = 0.02
TARGETS = (0.01, 0.05, 0.10)
# study.csv, study.html and, without a store, runs/ (a store of its own); other files are never touched
STUDY = folders.Kind("study", "study", "--out")


@dataclass
class Study:
    """A study's points judged against one reference, with what each cost: the rows of study.csv.

    Parameters
    ----------
    scene : Scene
        The scene every point runs.
    reference : Point or None
        The reference's configuration; None where a reference result file was given.
    rows : list of dict
        One per point, the columns of study.csv (``columns``).
    quantities : list of str
        The compared columns.
    floor : dict, optional
        Quantity -> the reference's own rms_rel error, against one refinement beyond it.
    reference_wall_s : float, optional
        The reference's wall time (s).
    failures : list of str, optional
        The points whose runs failed, with why.
    paths : dict, optional
        Point -> its result file; "reference" -> the reference's.
    """
    scene: Scene
    reference: Point | None                 # None: a reference result file was given
    rows: list[dict]                        # one per point, the columns of study.csv
    quantities: list[str]
    floor: dict = field(default_factory=dict)          # quantity -> the reference's own rms_rel error
    reference_wall_s: float = math.nan
    failures: list[str] = field(default_factory=list)
    paths: dict = field(default_factory=dict)          # Point -> its result file; "reference" -> the reference's

    @property
    def unresolved(self) -> list[str]:
        """The quantities the reference does not resolve: its floor above ``UNRESOLVED_FLOOR``."""
        return [q for q in self.quantities if self.floor.get(q, 0.0) > UNRESOLVED_FLOOR]

    def cheapest(self, quantity: str, metric: str, limit: float, model: str | None = None) -> dict | None:
        """The cheapest point whose error on quantity.metric is at most limit.

        Parameters
        ----------
        quantity : str
            The compared column.
        metric : str
            One of ``METRICS``.
        limit : float
            The largest error allowed.
        model : str or None, optional
            Only this model's points; any model's when None.

        Returns
        -------
        dict or None
            The row of least wall time that meets the limit; None where none does, and on a
            quantity the reference does not resolve (``unresolved``).
        """
        if quantity in self.unresolved:
            return None
        ok = [r for r in self.rows if (model is None or r["model"] == model)
              and finite(r.get(f"{quantity}.{metric}")) and r[f"{quantity}.{metric}"] <= limit]
        return min(ok, key=lambda r: r["wall_s"], default=None)


def finite(x) -> bool:
    """Whether a table's value is a finite float (None, a string or nan are not).

    Parameters
    ----------
    x : object
        The value.

    Returns
    -------
    bool
        True for a finite float.
    """
    return x is not None and isinstance(x, float) and math.isfinite(x)


def resolution(name: str, refinements: int = 0) -> Point:
    """The reference model's point at a named resolution, refined ``refinements`` times.

    Parameters
    ----------
    name : str
        The resolution's name, as the reference's adapter knows it (``reference_overrides``).
    refinements : int, optional
        How many times to refine it (twice the elements, half the step, each).

    Returns
    -------
    Point
        The reference model with those overrides.

    Raises
    ------
    SceneError
        Naming ``--reference-resolution``, when the adapter does not know the name.
    """
    model = registry.DEFAULT_REFERENCE
    try:
        overrides = registry.get(model).reference_overrides(name, refinements)
    except registry.OptionProblem as e:
        raise SceneError("--reference-resolution", name, e.message) from None
    return Point(model, tuple(sorted(overrides.items())))


def run_study(scene: Scene, points: list[Point], out_dir, reference_file=None, reference_resolution="reference",
              jobs: int = 2, store: Store | None = Store(), progress: bool = True, scheduler: str | None = None,
              max_estimate: float | None = None, force: bool = False) -> Study:
    """Run what the store lacks, then judge every point against the reference.

    The runs go to local processes, or to the Dask scheduler at ``scheduler``; the reference is
    the reference file given (an FE result of this scene), or the FE reference at
    ``reference_resolution``.

    Every modal point's row holds its estimated wall time (``estimated_wall_s``, modal_model.cost)
    beside the measured one (``wall_s``): the estimate its run made before it started, kept in its
    result. With ``max_estimate`` (s), a modal point still to run whose estimate is above it is
    refused (runs.run.EstimateTooLong) before anything runs, unless ``force``.

    ``out_dir`` and the store must each be empty, new or beamval's own (runs/folders.py): a folder
    holding anything else is refused (folders.FolderError) before anything is computed.

    Parameters
    ----------
    scene : Scene
        The scene.
    points : list of Point
        The configurations (``design``).
    out_dir : path-like
        The study's folder.
    reference_file : path-like or None, optional
        A result of this scene to judge against; None to run the reference model.
    reference_resolution : str, optional
        The reference's named resolution, when it is run.
    jobs : int, optional
        Local worker processes.
    store : Store or None, optional
        The result store; None computes every point into a store of the study's own (runs/).
    progress : bool, optional
        Show progress bars.
    scheduler : str or None, optional
        A Dask scheduler's address, to run there instead of locally.
    max_estimate : float or None, optional
        The largest estimated wall time (s) of a modal point still to run; None for no limit.
    force : bool, optional
        Run points estimated above ``max_estimate`` anyway.

    Returns
    -------
    Study
        Every point's row that ran, judged over the span where it and the reference are valid,
        the reference's floor and the Pareto marks.

    Raises
    ------
    FolderError
        When ``out_dir`` or the store's folder is another's.
    EstimateTooLong
        When a point's estimate is above ``max_estimate`` (without ``force``).
    ResultError
        When the reference file does not match the scene, or the reference's run failed.
    SceneError
        When the reference resolution is not known.
    """
    out = folders.check(out_dir, STUDY)
    if store is not None:
        store.check()
    if reference_file:                       # any model's result, or an imported one, judged as it names itself
        given = read_result(reference_file)
        check_against_scene(given, scene, given.model)
    runs_dir = out / "runs"
    reference = None if reference_file else resolution(reference_resolution)
    floor_point = None if reference_file else resolution(reference_resolution, refinements=1)
    wanted = list(dict.fromkeys(points + [p for p in (reference, floor_point) if p is not None]))

    # without a store, every point is computed, into a store of this study's own
    keep = store is not None
    store = store if keep else Store(runs_dir)

    def place(p: Point) -> Path:
        return store.path(scene, p.model, p.options)

    todo = [p for p in wanted if not keep or not store.usable(scene, p.model, p.options)[0]]
    if max_estimate is not None and not force:      # before anything is written or run
        for p in todo:
            refuse_if_too_long(scene, p.model, estimated(scene, p.model, **p.options), max_estimate, force,
                               origin=f"the study's point {p.label!r}: ", **p.options)
    folders.claim(out, STUDY)              # before the store's: the store may lie inside it
    store.claim()
    tasks = [Task(str(scene.path), p.model, str(place(p)), p.overrides, _progress_label(p)) for p in todo]
    if not tasks:
        outcomes = []
    elif scheduler:
        outcomes = run_on_dask(tasks, scheduler, progress)
    else:
        outcomes, _ = run_tasks(tasks, [scene.duration] * len(tasks), [cost(t, scene) for t in tasks],
                                jobs=min(jobs, len(tasks)), progress=progress)
    failures = [f"{p.label}: {o.message}" for p, o in zip(todo, outcomes) if o.status.startswith("error")]
    broken = {p for p, o in zip(todo, outcomes) if o.status.startswith("error")}
    for p, o in zip(todo, outcomes):
        if p == reference and o.error is not None:
            raise o.error              # nothing can be judged: why its file is missing, not that it is
    ref = read_result(reference_file) if reference_file else read_result(place(reference))
    study = Study(scene, reference, [], [], failures=failures, reference_wall_s=float(ref.stats.get("wall_time", math.nan)),
                  paths={"reference": Path(reference_file) if reference_file else place(reference)})
    if floor_point is not None and floor_point not in broken:
        fine = read_result(place(floor_point))
        until = valid_until(ref, fine)
        floor_rows = compare_scene(scene, *valid_part(ref, until), *valid_part(fine, until)).rows
        study.floor = {r["quantity"]: r[PARETO_METRIC] for r in floor_rows}
    for p in points:
        if p in broken:
            continue
        res = read_result(place(p))
        study.paths[p] = place(p)
        # judged where both are valid only, as compare and the report judge (metrics/spans.py)
        until = valid_until(res, ref)
        cmp = compare_scene(scene, *valid_part(res, until), *valid_part(ref, until))
        if not study.quantities:
            study.quantities = [r["quantity"] for r in cmp.rows]
        row = {"model": p.model, **{k: v for k, v in p.overrides}, "label": p.label, "status": res.status,
               "judged_until": until,
               "wall_s": float(res.stats.get("wall_time", math.nan)),
               "estimated_wall_s": _estimated_wall(scene, p, res), "steps": res.stats.get("steps"),
               "rhs_evaluations": res.stats.get("rhs_evaluations"),
               "newton_iterations": res.stats.get("newton_iterations")}
        for r in cmp.rows:
            for m in METRICS:
                row[f"{r['quantity']}.{m}"] = r[m]
        study.rows.append(row)
    mark_pareto(study)
    return study


def _progress_label(p) -> str:
    """The point as the progress bar names it ("modal: transverse_modes = 6"), not its store entry."""
    return p.label if isinstance(p, Point) else str(p)


def _estimated_wall(scene: Scene, p: Point, res) -> float | None:
    """The wall time the point's run estimated for itself before it ran (None where its model cannot
    say); estimated now for a result from before the runs kept their estimates."""
    kept = res.stats.get("estimated_wall_time")
    if kept is not None:
        return float(kept)
    guess = estimated(scene, p.model, **p.options)
    return None if guess is None else float(guess.seconds)


def mark_pareto(study: Study):
    """Mark each row's Pareto front membership, in place.

    ``pareto.<quantity>``: no other point is both cheaper and at least as accurate on it
    (``PARETO_METRIC``); ``pareto``: on any quantity.

    Parameters
    ----------
    study : Study
        The study whose rows get the marks.
    """
    for q in study.quantities:
        col = f"{q}.{PARETO_METRIC}"
        for r in study.rows:
            e, w = r.get(col), r["wall_s"]
            r[f"pareto.{q}"] = finite(e) and not any(
                o is not r and finite(o.get(col)) and o["wall_s"] <= w and o[col] <= e
                and (o["wall_s"] < w or o[col] < e) for o in study.rows)
    for r in study.rows:
        r["pareto"] = any(r[f"pareto.{q}"] for q in study.quantities)


def columns(study: Study) -> list[str]:
    """The columns of study.csv, in its order.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    list of str
        model, the swept options (sorted), label, status, judged_until, the measured and estimated
        wall times, the counts, every quantity.metric, then pareto and each pareto.quantity.
    """
    swept = sorted({k for r in study.rows for k in r} - {"model", "label", "status", "judged_until", "wall_s",
                                                        "estimated_wall_s", "steps", "rhs_evaluations",
                                                        "newton_iterations", "pareto"}
                   - {f"{q}.{m}" for q in study.quantities for m in METRICS} - {f"pareto.{q}" for q in study.quantities})
    return (["model"] + swept + ["label", "status", "judged_until", "wall_s", "estimated_wall_s", "steps",
                                 "rhs_evaluations", "newton_iterations"]
            + [f"{q}.{m}" for q in study.quantities for m in METRICS] + ["pareto"]
            + [f"pareto.{q}" for q in study.quantities])


def write_csv(study: Study, path) -> Path:
    """Write study.csv: a row per point, booleans as true / false, tuples in brackets, None as empty.

    Parameters
    ----------
    study : Study
        The study.
    path : path-like
        The file; its folder is made if missing.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    cols = columns(study)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, cols, extrasaction="ignore")
        w.writeheader()
        for r in study.rows:
            w.writerow({c: _cell(r.get(c)) for c in cols})
    return path


def _cell(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, tuple):
        return "[" + ", ".join(map(str, v)) + "]"
    if v is None:
        return ""
    return repr(v) if isinstance(v, float) else v


def read_csv(path) -> list[dict]:
    """Read study.csv back as rows of numbers, booleans and strings.

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    list of dict
        A row per point: each cell an int, float, bool, str, or None where empty.
    """
    def value(text):
        if text == "":
            return None
        if text in ("true", "false"):
            return text == "true"
        try:
            return int(text)
        except ValueError:
            pass
        try:
            return float(text)
        except ValueError:
            return text
    with Path(path).open() as f:
        return [{k: value(v) for k, v in r.items()} for r in csv.DictReader(f)]
