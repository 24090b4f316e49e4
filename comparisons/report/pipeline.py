"""``beamval report``: both models on each scene, compared, written as self-contained HTML.

The pipeline: validate every scene, run both models on each (parallel processes), make each
scene's page as soon as its runs are in, then the index with the paper's claims.

reports/
    index.html                the paper's claims checked on both models, one line per scene
    <scene>.html              figures, metric table, acceptance, runs, pictures, scene file
    data/<scene>.<model>.h5   the result files the pages were made from
    data/<scene>.fem.mesh.xdmf (+ .h5)   the FE reference's deformed beams, for ParaView
"""
from __future__ import annotations

import time
from pathlib import Path

from ..metrics import compare
from ..runs.parallel import Task, cost, run_tasks
from ..runs.provenance import read_pair
from ..scenes.reader import Scene, load_scene
from .claims import paper_claims
from .pages import MODEL_TITLES, ScenePage, index_html, scene_html

MODELS = ("fem", "modal")


def result_path(data: Path, scene: Scene, model: str) -> Path:
    return data / f"{scene.name}.{model}.h5"


PAGE_COST = 8.0          # a page's figures and pictures, in the units of parallel.cost


def build(scene_paths, out_dir="reports", jobs: int = 2, progress: bool = True, force: bool = False) -> Path:
    """Run, compare and write; returns the index page. Scenes are all validated before any run.

    A scene's page is built by the same workers as soon as its two runs are in, while the
    longer runs go on."""
    t0 = time.perf_counter()
    scenes = [load_scene(p) for p in scene_paths]
    out, data = Path(out_dir), Path(out_dir) / "data"
    out.mkdir(parents=True, exist_ok=True)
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
        if len(runs) == len(MODELS):
            return write_scene_page, (outcome.task.scene_path, str(out), runs, force), PAGE_COST
        return None

    run_tasks(tasks, durations, costs, jobs=jobs, progress=progress, after=after)
    pages = [_scene_summary(s, data, done[str(s.path)], force, warn=True) for s in scenes]
    claims = paper_claims([p for p in pages if p.comparison is not None])
    index = out / "index.html"
    index.write_text(index_html(pages, claims, time.perf_counter() - t0))
    return index


def _problem(outcomes: dict) -> str:
    return "; ".join(f"{MODEL_TITLES[m]}: {o.message}" for m, o in outcomes.items() if o.status.startswith("error"))


def _scene_summary(scene: Scene, data: Path, outcomes: dict, force: bool = False, warn: bool = False) -> ScenePage:
    """The comparison again, in this process (cheap: metrics only), for the index and the claims."""
    problem = _problem(outcomes)
    cmp = None
    if not problem:
        cmp = compare.compare_results(scene, *read_pair(scene, result_path(data, scene, "modal"),
                                                        result_path(data, scene, "fem"), force, warn))
    return ScenePage(scene, f"{scene.name}.html", cmp, outcomes, problem)


def write_scene_page(scene_path: str, out_dir: str, outcomes: dict, force: bool = False) -> str:
    """One scene's page from its result files (runs in a worker process)."""
    scene, out = load_scene(scene_path), Path(out_dir)
    page = _scene_summary(scene, out / "data", outcomes, force)      # its warnings are printed by build
    (out / page.file).write_text(scene_html(page, out / "data"))
    return page.file
