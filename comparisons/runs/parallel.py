"""Several model runs at once, one process each, with one progress bar for all of them.

A run is a pure function of its scene and model, so runs are independent tasks; the
longest are started first so the last one to finish is short. Worker processes are
single-threaded (BLAS and numba) because the machine's cores are what runs in parallel.
"""
from __future__ import annotations

import multiprocessing as mp
import os
import signal
import threading
import time
import traceback
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from .results import ResultError


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main process like an interrupt, so that the same path stops the workers."""
    signum = signal.SIGTERM


@contextmanager
def _terminate_as_interrupt():
    def stop(signum, frame):
        raise Terminated()
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, stop) if main else None
    try:
        yield
    finally:
        if main:
            signal.signal(signal.SIGTERM, previous)


SECONDS_PER_SIMULATED_SECOND = 1.5     # one elastic beam: modal with the scenes' options, FE at 20 elements


@dataclass(frozen=True)
class Task:
    """One model run of a scene, to be done in a worker process.

    Parameters
    ----------
    scene_path : str
        The scene file.
    model : str
        The model's name in the registry.
    out : str
        The result file the run writes.
    overrides : tuple of (str, object), optional
        (option, value) pairs over the scene's own options for the model; a list value is
        kept as a tuple, so that the task stays hashable.
    label : str, optional
        How the progress bar names the run; its result file's name when empty.
    """
    scene_path: str
    model: str
    out: str
    overrides: tuple = ()       # (option, value) pairs over the scene's own options for the model
    label: str = ""             # how the progress bar names the run (default: its result file's name)

    def options(self) -> dict:
        """The overrides as the run's keyword options.

        Returns
        -------
        dict
            Each option's name and value, tuples turned back into lists.
        """
        return {k: list(v) if isinstance(v, tuple) else v for k, v in self.overrides}


@dataclass
class Outcome:
    """How one task went.

    Parameters
    ----------
    task : Task
        The task.
    status : str
        "ok", the model's failure text, or "error: <exception type>" for an exception.
    t_end : float
        The last time of its result (s, or the step fraction of a static scene); 0 after an error.
    wall_time : float
        Wall seconds the worker spent on it, the warm-up of the model's kernels included.
    message : str, optional
        Where the run stopped and why, or the exception's text; empty for a run that went well.
    error : Exception or None, optional
        A ResultError (the file refused or not written), for a caller to raise; None otherwise.
    """
    task: Task
    status: str                 # "ok", the model's failure text, or "error: ..." for an exception
    t_end: float
    wall_time: float
    message: str = ""
    error: Exception | None = None      # a ResultError (file refused or not written), for a caller to raise


def _single_threaded_env() -> None:
    for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
        os.environ.setdefault(k, "1")


_WARM: set[str] = set()         # the models whose kernels this worker has called


def _short_run(scene, model: str):
    """The scene for two output samples: calls (and so compiles or loads) the model's kernels."""
    from dataclasses import replace

    from .run import run_model
    run_model(replace(scene, duration=2 * scene.output_interval, picture_times=()), model)
    _WARM.add(model)


def _warm_up(scene, model: str):
    """A worker's first call of a model loads its kernels from the cache (a few tenths of a second):
    paid on a short run first, so that no run's own wall time counts it."""
    if model not in _WARM and not scene.analysis.static:
        _short_run(scene, model)


def _run(task: Task, queue) -> Outcome:
    _single_threaded_env()
    from .run import run_scene
    from ..scenes.reader import load_scene

    t0 = time.perf_counter()
    try:
        scene = load_scene(task.scene_path)
        _warm_up(scene, task.model)
        def report(t, t_end):
            if queue is not None:
                queue.put((task, t))

        _, res = run_scene(scene, task.model, out=task.out, progress=False, on_progress=report, **task.options())
        t_end = float(res.t[-1]) if len(res.t) else 0.0
        return Outcome(task, res.status, t_end, time.perf_counter() - t0,
                       "" if res.status == "ok" else f"stopped at t = {res.t_fail:.6g} s: {res.status}")
    except Exception as e:                                   # reported in the report, never hidden
        # a result file's error names the file and the fix; any other is a bug, shown with its type
        known = e if isinstance(e, ResultError) else None
        message = str(e) if known else "".join(traceback.format_exception_only(type(e), e))
        return Outcome(task, f"error: {type(e).__name__}", 0.0, time.perf_counter() - t0, message.strip(), known)


def _compile(scene_paths: list[str], model: str) -> float:
    """Run each scene for two output samples: compiles (or loads) the model's kernels.

    Each kernel has one compiled version for every system, so processes that compile it at once
    write the same cache entry with the same code (numba renames each file into place), which
    is safe but wasted work on two cores: one process per model and kind of analysis compiles
    first (a static solve calls kernels of its own), the two models' dynamic compiles side by
    side, a model's statics once its dynamic kernels are cached, and those runs start when their
    kernels are in the cache. With a warm cache this costs about a second.
    """
    _single_threaded_env()
    from ..scenes.reader import load_scene

    t0 = time.perf_counter()
    for path in scene_paths:
        _short_run(load_scene(path), model)
    return time.perf_counter() - t0


def cost(task: Task, scene) -> float:
    """Rough wall seconds of a run (2-core machine, measured), to start the longest first.

    Parameters
    ----------
    task : Task
        The run.
    scene : Scene
        Its scene, read.

    Returns
    -------
    float
        ``SECONDS_PER_SIMULATED_SECOND`` times the model's relative cost of the scene with the
        task's options (s).
    """
    from .. import registry
    return SECONDS_PER_SIMULATED_SECOND * registry.get(task.model).relative_cost(scene, task.options())


STATIC_COMPILE_SHARE = 0.2        # of a model's cold compile, what its static solve adds


def compile_cost(model: str) -> float:
    """A model's cold compile, s (0 for a model that compiles nothing).

    Parameters
    ----------
    model : str
        The model's name in the registry.

    Returns
    -------
    float
        The model's declared ``compile_seconds`` (s).
    """
    from .. import registry
    return registry.get(model).compile_seconds


def run_tasks(tasks: list[Task], durations: list[float], costs: list[float], jobs: int = 2,
              progress: bool = True, after=None, expected_followups: float = 0.0) -> tuple[list[Outcome], list]:
    """Run every task, the longest first, in `jobs` worker processes.

    Each task writes its own result file. With several processes, each model's kernels are
    compiled first (``_compile``), and a model's runs start as soon as its compile is done.
    SIGTERM stops the workers as an interrupt does.

    Parameters
    ----------
    tasks : list of Task
        The runs.
    durations : list of float
        Each task's simulated duration (s), to turn its progress reports into work done.
    costs : list of float
        Each task's estimated wall time (s, `cost`): the order of starts and the bar's weights.
    jobs : int, optional
        Worker processes; 1 runs every task in this process.
    progress : bool, optional
        Show one progress bar for all tasks.
    after : callable, optional
        ``after(outcome)``, called in this process as each task finishes, may return
        ``(function, args, cost)``, or a list of them: follow-ups (say, a report page once its
        scene's runs are in) that the same workers run while the other tasks go on; picklable
        module-level functions.
    expected_followups : float, optional
        The follow-ups' total cost as the caller foresees it (s), counted in the progress bar
        from the start, so that the bar does not step back as they come.

    Returns
    -------
    outcomes : list of Outcome
        One per task, in the order of ``tasks``.
    followups : list
        The follow-ups' return values, in the order they finished.
    """
    for t in tasks:
        Path(t.out).parent.mkdir(parents=True, exist_ok=True)
    order = sorted(range(len(tasks)), key=lambda i: -costs[i])
    # progress in estimated work, not simulated seconds: an FE second costs many modal seconds
    weight = {t: c / max(d, 1e-300) for t, c, d in zip(tasks, costs, durations)}
    bar = tqdm(total=float(sum(costs)) + expected_followups, desc=f"{len(tasks)} runs on {jobs} processes",
               disable=not progress, bar_format="{desc}: {percentage:3.0f}%|{bar}| [{elapsed}<{remaining}{postfix}]")
    foreseen = _Foreseen(expected_followups)
    outcomes: list[Outcome | None] = [None] * len(tasks)
    extras = []
    _single_threaded_env()
    if jobs <= 1:
        for i in order:
            outcomes[i] = _run(tasks[i], None)
            bar.update(costs[i])
            for fn, args, c in _follow_ups(after, outcomes[i]):
                foreseen.claim(bar, c)
                extras.append(fn(*args))
                bar.update(c)
        bar.close()
        return outcomes, extras
    ctx = mp.get_context("spawn")          # a fresh interpreter: no inherited numba or BLAS threads
    with _terminate_as_interrupt(), ctx.Manager() as manager:
        queue = manager.Queue()
        with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
            try:
                _schedule(pool, queue, tasks, order, durations, costs, weight, after, bar, foreseen, outcomes,
                          extras)
            except BaseException:
                # the pool would let its workers finish their runs first: what stops the command stops them
                for child in mp.active_children():
                    child.terminate()
                raise
    bar.close()
    return outcomes, extras


def _follow_ups(after, outcome) -> list:
    """What ``after`` asks to run once ``outcome`` is in: none, one or several (function, args, cost)."""
    follow = after(outcome) if after else None
    if not follow:
        return []
    return [follow] if isinstance(follow, tuple) else list(follow)


@dataclass
class _Foreseen:
    """What the caller foresaw the follow-ups to cost, less what those so far have used."""
    left: float

    def claim(self, bar, cost: float):
        """A follow-up's cost comes out of what was foreseen; beyond it, it adds to the bar's total."""
        used = min(cost, self.left)
        self.left -= used
        bar.total += cost - used


def _schedule(pool, queue, tasks, order, durations, costs, weight, after, bar, foreseen, outcomes, extras):
    """Compile each model in one worker, then start its runs, and their follow-ups as they finish."""
    from ..scenes.reader import load_scene
    static = {p: load_scene(p).analysis.static for p in {t.scene_path for t in tasks}}
    groups: dict[tuple, set] = {}
    for t in tasks:
        groups.setdefault((t.model, static[t.scene_path]), set()).add(t.scene_path)
    # the longest first; a static solve's kernels are a fraction of a model's, most of them its
    # dynamic kernels: a model's second kind compiles once its first is cached (side by side, the
    # two would compile those shared kernels twice: 10.5 s against 4.0 s for the modal statics)
    ordered = sorted(groups, key=lambda g: -compile_cost(g[0]) * (STATIC_COMPILE_SHARE if g[1] else 1.0))
    first, later = {}, {}
    for g in ordered:
        if g[0] in first:
            later.setdefault(g[0], []).append(g)
        else:
            first[g[0]] = g
    compiles = {pool.submit(_compile, sorted(groups[g]), g[0]): g for g in first.values()}
    futures = {}
    followers = {}
    bar.set_postfix_str("compiling the models' kernels (cached after the first run)")
    reached = {}                           # task -> estimated work done
    limit = dict(zip(tasks, durations))
    pending = set(compiles)
    while pending:
        while not queue.empty():
            task, t = queue.get_nowait()
            reached[task] = min(t, limit[task]) * weight[task]
        for f in [f for f in pending if f.done()]:
            pending.discard(f)
            if f in compiles:
                f.result()                 # a compile that fails is a bug: let it show
                model, kind = compiles[f]
                bar.set_postfix_str(f"{model} kernels ready{' (statics)' if kind else ''}", refresh=False)
                for g in later.pop(model, []):
                    h = pool.submit(_compile, sorted(groups[g]), model)
                    compiles[h] = g
                    pending.add(h)
                for i in order:
                    if (tasks[i].model, static[tasks[i].scene_path]) == compiles[f]:
                        g = pool.submit(_run, tasks[i], queue)
                        futures[g] = i
                        pending.add(g)
                continue
            if f in followers:
                extras.append(f.result())
                reached[f] = followers[f]
                continue
            i = futures[f]
            outcomes[i] = f.result()
            reached[tasks[i]] = costs[i]
            finished = sum(o is not None for o in outcomes)
            running = sum(g.running() for g in futures if g in pending)
            bar.set_postfix_str(f"{finished} done, {running} running, {len(tasks) - finished - running} left; "
                                f"last {tasks[i].label or Path(tasks[i].out).name}", refresh=False)
            for fn, args, c in _follow_ups(after, outcomes[i]):
                g = pool.submit(fn, *args)
                followers[g] = c
                pending.add(g)
                foreseen.claim(bar, c)
        bar.n = sum(reached.values())
        bar.refresh()
        time.sleep(0.25)
