"""``beamval report``: both models on each scene, compared, written as self-contained HTML.

The pipeline: validate every scene, run both models on each (parallel processes), make each
scene's page as soon as its runs are in, then the index with the paper's claims.

reports/
    .beamval-report           the marker: beamval made this folder, and the files it made (runs/folders.py)
    index.html                the paper's claims checked on both models, one line per scene
    <scene>.html              figures, metric table, acceptance, runs, pictures, scene file
    data/<scene>.<model>.h5   the result files the pages were made from
    data/<scene>.fem.mesh.xdmf (+ .h5)   the FE reference's deformed beams, for ParaView
    study/                    the small mode study and the basis study beside it (study.csv, study.html)
"""
from __future__ import annotations

import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from ..runs import folders
from ..runs.files import why_not_written
from ..runs.parallel import Task, cost, run_tasks
from ..runs.provenance import check_against_scene, read_pair
from ..runs.results import ResultError, ResultWriteError, read_result, scene_sha256
from ..scenes.reader import Scene, load_scene
from .. import registry
from .claims import paper_claims
from .compared import compare_results
from .. import html_pages as html
from ..registry import title as model_title
from .pages import ScenePage, index_html, scene_html, unexpected_hard_cases

JUDGED, REFERENCE = registry.compared_pair()
MODELS = (REFERENCE, JUDGED) + registry.BESIDE        # run on every scene: the pair, and the models beside it


def result_path(data: Path, scene: Scene, model: str) -> Path:
    """Where a report keeps a model's result of a scene: <data>/<scene>.<model>.h5.

    Parameters
    ----------
    data : pathlib.Path
        The report's data folder.
    scene : Scene
        The scene.
    model : str
        The model's name (or an added result's).

    Returns
    -------
    pathlib.Path
        The result file's path.
    """
    return data / f"{scene.name}.{model}.h5"


PAGE_COST = 8.0          # a page's figures and pictures, in the units of parallel.cost
STUDY_COST = 8.0         # the mode study's runs and page
REPORT = folders.Kind("report", "report", "--out", replaces=True)


class ReportError(ValueError):
    """The report folder cannot be written; the message names it and the fix."""


@dataclass
class Report:
    """What a report build made: its index page and what went wrong.

    Parameters
    ----------
    index : pathlib.Path
        The index page.
    failed : list of str
        Titles of the scenes whose runs, comparison or page failed.
    unexpected : tuple of str, optional
        Titles of the hard cases whose outcome is not the one they declare.
    """
    index: Path
    failed: list[str]           # titles of the scenes whose runs, comparison or page failed
    unexpected: tuple = ()      # titles of the hard cases whose outcome is not the one they declare


def build(scene_paths, out_dir="reports", jobs: int = 2, progress: bool = True, force: bool = False,
          added: dict | None = None) -> Report:
    """Run, compare and write a report; every scene is validated before any run.

    Everything is made in a fresh folder beside ``out_dir``, which replaces the old report only
    once every page is written: a report never mixes new pages with stale ones. A scene whose
    runs or page fail shows as failed, with the reason, on the index and on its page. If the
    build itself stops (an interrupt), the old report stays as it was and what was made so far
    is kept in the fresh folder, whose name is printed; a disk that cannot take the report (an
    OSError: full, read-only, failing) removes the fresh folder and raises ResultWriteError.

    ``out_dir`` must not exist, be empty or hold only a report that beamval made there, as its
    marker says (runs/folders.py): anything else is refused (folders.FolderError) before any run,
    and again at the swap, if a file came meanwhile.

    ``added`` maps a name to a result file (say, one of ``beamval import``): each is shown on the
    page of the scene it was computed from, beside the models; one that matches none of the scenes
    is refused (ResultError) before any run.

    Parameters
    ----------
    scene_paths : sequence of str
        Scene files, or bundled scenes' names.
    out_dir : path-like, optional
        The report's folder.
    jobs : int, optional
        Worker processes for the runs and pages.
    progress : bool, optional
        Show progress bars.
    force : bool, optional
        Compare results that do not match their scene, with warnings, instead of refusing them.
    added : dict or None, optional
        A name to a result file, shown beside the models on its scene's page.

    Returns
    -------
    Report
        The index page, the scenes that failed and the hard cases with unexpected outcomes.

    Raises
    ------
    SceneError
        When a scene does not load.
    FolderError
        When ``out_dir`` holds anything but a report of beamval's.
    ReportError
        When the fresh folder beside ``out_dir`` cannot be made.
    ResultWriteError
        When the disk cannot take the report.
    ResultError
        When an added result matches none of the scenes.
    """
    t0 = time.perf_counter()
    scenes = [load_scene(p) for p in scene_paths]
    extra = _added_results(scenes, added or {})
    final = folders.check(out_dir, REPORT)
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{final.name}.", suffix=".partial", dir=final.parent))
    except OSError as e:
        raise ReportError(f"{final}: cannot be written ({e.strerror}); choose another folder (--out)") from None
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(staging, 0o777 & ~umask)          # as a folder made by mkdir, not mkdtemp's private one
    try:
        pages = _build_into(staging, scenes, jobs, progress, force, t0, extra)
        folders.mark(staging, REPORT)
    except OSError as e:                       # a full or failing disk: a report it cannot finish is not kept
        shutil.rmtree(staging, ignore_errors=True)
        raise ResultWriteError(final, f"cannot be written, so the report and its runs are lost "
                                      f"{why_not_written(e, final.parent)}, or choose another folder (--out); "
                                      f"{final} is as it was") from None
    except BaseException:
        print(f"beamval report: stopped; {final} is as it was, and what was made so far is in {staging}",
              file=sys.stderr)
        raise
    _replace_folder(final, staging)
    return Report(final / "index.html", [p.scene.title for p in pages if p.comparison is None],
                  tuple(unexpected_hard_cases(pages)))


def _replace_folder(final: Path, fresh: Path):
    """fresh takes final's place, if final still holds only a report of beamval's; the old folder is
    removed only after the swap. A refusal keeps fresh and says where it is."""
    try:
        folders.check(final, REPORT)
    except folders.FolderError as e:
        raise folders.FolderError(f"{e}; the new report is kept in {fresh}") from None
    if not final.exists():
        os.rename(fresh, final)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{final.name}.", suffix=".old", dir=final.parent))
    os.rmdir(old)
    os.rename(final, old)
    os.rename(fresh, final)
    shutil.rmtree(old, ignore_errors=True)


def _added_results(scenes, added: dict) -> dict:
    """{scene path: {name: result file}}: each added result under the scene it was computed from."""
    by_scene = {}
    for name, path in added.items():
        if name in registry.names():
            raise ResultError(path, f"--add {name}=...: {name!r} is an installed model's name; give the result "
                                    f"another name (the report runs the models itself)")
        result = read_result(path)
        match = [s for s in scenes if scene_sha256(s.text) == result.scene_sha256]
        if not match:
            raise ResultError(path, f"was computed from none of the report's scenes ({', '.join(s.name for s in scenes)}); "
                                    f"import it for one of them (beamval import SCENE FILE --as {name})")
        check_against_scene(result, match[0], result.model)
        by_scene.setdefault(str(match[0].path), {})[name] = path
    return by_scene


def _build_into(out: Path, scenes, jobs, progress, force, t0, extra=None):
    data = out / "data"
    extra = extra or {}
    data.mkdir(parents=True, exist_ok=True)
    for scene_path, named in extra.items():          # the report keeps what its pages were made from
        scene = next(s for s in scenes if str(s.path) == scene_path)
        for name, path in named.items():
            shutil.copyfile(path, result_path(data, scene, name))
    tasks, durations, costs = [], [], []
    for s in scenes:
        for m in MODELS:
            task = Task(str(s.path), m, str(result_path(data, s, m)))
            tasks += [task]
            durations.append(s.duration)
            costs.append(cost(task, s))
    done: dict[str, dict] = {}

    def after(outcome):
        runs = done.setdefault(outcome.task.scene_path, {})
        runs[outcome.task.model] = outcome
        follow = []
        if len(runs) == len(MODELS):
            follow.append((write_scene_page, (outcome.task.scene_path, str(out), runs, force,
                                              tuple(extra.get(outcome.task.scene_path, {}))), PAGE_COST))
        # the mode study needs the reference's run only: it goes on beside the other runs and pages
        if (Path(outcome.task.scene_path).stem == ACCURACY_SCENE and outcome.task.model == REFERENCE
                and not outcome.status.startswith("error")):
            follow.append((accuracy_study, (outcome.task.scene_path, str(out)), STUDY_COST))
        return follow

    study_foreseen = STUDY_COST if any(s.name == ACCURACY_SCENE for s in scenes) else 0.0
    _, written = run_tasks(tasks, durations, costs, jobs=jobs, progress=progress, after=after,
                           expected_followups=PAGE_COST * len(scenes) + study_foreseen)
    accuracy = next((text for kind, text in written if kind == STUDY_SECTION), "")
    page_problems = dict(w for w in written if w[0] != STUDY_SECTION)
    pages = [_scene_summary(s, data, done[str(s.path)], force, warn=True, added=tuple(extra.get(str(s.path), {})))
             for s in scenes]
    for i, p in enumerate(pages):
        if page_problems.get(p.file):
            pages[i] = ScenePage(p.scene, p.file, None, p.outcomes, page_problems[p.file])
        if not (out / p.file).exists():         # a page's worker that died: its page says so
            (out / p.file).write_text(scene_html(pages[i], data))
    claims = paper_claims([p for p in pages if p.comparison is not None])
    (out / "index.html").write_text(index_html(pages, claims, time.perf_counter() - t0, accuracy))
    return pages


ACCURACY_SCENE = "paper_single_epp"
ACCURACY_SWEEP = ("modal.transverse_modes=1,3,6,10", "modal.grid=[20,10],[40,20]")


STUDY_SECTION = "study"     # what accuracy_study's value is tagged with, among the pages' follow-ups


def accuracy_study(scene_path: str, out_dir: str) -> tuple[str, str]:
    """A small mode and basis study of a scene, judged against this report's own FE run of it.

    It runs no reference beyond the report's, in a worker beside the report's other runs and
    pages (the elasto-plastic single pendulum's); a study that fails is said in its section and
    costs the report nothing else.

    Parameters
    ----------
    scene_path : str
        The scene.
    out_dir : str
        The report's folder (being built); the study goes to its study/ folder.

    Returns
    -------
    tag : str
        ``STUDY_SECTION``, which tells it from the pages among the workers' answers.
    section : str
        The index's section: the study in words, its Pareto chart and a link to its page.
    """
    return STUDY_SECTION, _accuracy_study(load_scene(scene_path), Path(out_dir))


def _accuracy_study(scene: Scene, out: Path) -> str:
    from ..studies.design import point, sweep_points
    from ..studies.page import cost_chart
    from ..studies.outputs import write_outputs
    from ..studies.study import run_study
    try:
        modes = sweep_points(scene, list(ACCURACY_SWEEP))
        # the basis study runs in the same study: one reading of the reference, one page, one chart
        basis = [point(scene, JUDGED, overrides, "report basis study") for overrides in ACCURACY_BASIS]
        study = run_study(scene, modes + basis, out / "study",
                          reference_file=result_path(out / "data", scene, REFERENCE), jobs=1, store=None,
                          progress=False)
        write_outputs(study, out / "study")
        chart = cost_chart(study, "M_mid_1")
    except Exception as e:                      # the study is a section: its failure must not lose the report
        return f'<p class="fail">The mode study failed: {html.esc(type(e).__name__)}: {html.esc(e)}</p>'
    enriched = [r for r in study.rows if r["model"] == JUDGED and r.get("local_functions")]
    best = study.cheapest("M_mid_1", "rms_rel", 0.05, JUDGED)
    text = (f"<p>{len(modes)} modal configurations of {html.esc(scene.title)} (1, 3, 6 and 10 transverse "
            "modes, two plastic grids), each against this report's FE run of the scene. "
            + (f"The cheapest within 5 % RMS in the midspan moment: {html.esc(best['label'])}, "
               f"{best['wall_s']:.3g} s. " if best else "None is within 5 % RMS in the midspan moment. ")
            + f"Beside them, a basis study: {len(basis)} configurations of the paper's three modes with local "
            "shape functions added (docs/bases.md), "
            + "; ".join(f"{html.esc(_basis_label(r))}: {100 * r['M_mid_1.rms_rel']:.2g} % RMS in the midspan "
                        f"moment, {100 * r['eps_p_bot_1.rms_rel']:.2g} % in the plastic strain, "
                        f"{r['wall_s']:.3g} s" for r in enriched)
            + ". Every basis: <code>beamval study basis SCENE</code>. "
            + 'The whole study: <a href="study/study.html">study/study.html</a> (table: study/study.csv).</p>')
    return text + html.image(chart, "midspan moment error against wall time")


# the basis study beside the mode study: the paper's three modes with local functions (docs/bases.md),
# on grids whose columns put the local functions' knots on cell boundaries; each run under a second
ACCURACY_BASIS = ({"local_functions": 4, "grid": [32, 10]}, {"local_functions": 8, "grid": [32, 10]})


def _basis_label(row: dict) -> str:
    grid = row.get("grid")
    return f"{row['local_functions']} local functions" + (f", grid {list(grid)}" if grid else "")


def _problem(outcomes: dict) -> str:
    """Why the compared pair has no comparison (a run that failed), or ""."""
    return "; ".join(f"{model_title(m)}: {o.message}" for m, o in outcomes.items()
                     if m in (JUDGED, REFERENCE) and o.status.startswith("error"))


def _scene_summary(scene: Scene, data: Path, outcomes: dict, force: bool = False, warn: bool = False,
                   added=()) -> ScenePage:
    """The comparison again, in this process (cheap: metrics only), for the index and the claims;
    a comparison that cannot be made (results refused, a metric's error) is the page's problem. The
    results beside the pair (the rigid limit, ``added``) are each compared with the same reference;
    one that cannot be is said on the page, and costs the page nothing else."""
    problem = _problem(outcomes)
    cmp = None
    beside = {}
    if not problem:
        try:
            cmp = compare_results(scene, *read_pair(scene, result_path(data, scene, JUDGED),
                                                    result_path(data, scene, REFERENCE), force, warn))
        except Exception as e:                  # shown as this scene's failure, never lost in a traceback
            problem = f"the comparison failed: {type(e).__name__}: {e}"
    if cmp is not None:
        for name in registry.BESIDE + tuple(added):
            outcome = outcomes.get(name)
            if outcome is not None and outcome.status.startswith("error"):
                beside[name] = f"its run failed: {outcome.message}"
                continue
            try:
                result = read_result(result_path(data, scene, name))
                check_against_scene(result, scene, name, force)
                beside[name] = compare_results(scene, result, cmp.reference)
            except Exception as e:
                beside[name] = f"no comparison: {type(e).__name__}: {e}"
    return ScenePage(scene, f"{scene.name}.html", cmp, outcomes, problem, beside)


def write_scene_page(scene_path: str, out_dir: str, outcomes: dict, force: bool = False,
                     added=()) -> tuple[str, str]:
    """Write one scene's page from its result files (in a worker process).

    A page that cannot be made is replaced by one that says why.

    Parameters
    ----------
    scene_path : str
        The scene.
    out_dir : str
        The report's folder (being built); the results are in its data/ folder.
    outcomes : dict
        Each model's run outcome (``runs.parallel.Outcome``) by name.
    force : bool, optional
        Compare results that do not match the scene, instead of refusing them.
    added : sequence of str, optional
        Names of added results to compare beside the models.

    Returns
    -------
    file : str
        The page's file name.
    problem : str
        Why the page has no comparison or could not be written; empty where all went well.
    """
    scene, out = load_scene(scene_path), Path(out_dir)
    page = _scene_summary(scene, out / "data", outcomes, force, added=added)   # its warnings are printed by build
    try:
        text = scene_html(page, out / "data")
    except Exception as e:
        page = ScenePage(scene, page.file, None, outcomes, f"the page could not be made: {type(e).__name__}: {e}")
        text = scene_html(page, out / "data")
    try:
        (out / page.file).write_text(text)
    except OSError as e:
        # build writes a missing page again in its own process, where a disk that cannot take it
        # stops the report with one message; raised here, it would come through the worker pool
        (out / page.file).unlink(missing_ok=True)
        return page.file, f"the page could not be written ({e.strerror or e})"
    return page.file, page.problem if page.comparison is None else ""
