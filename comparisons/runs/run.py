"""Running a model on a scene and keeping what it computed, also when it fails."""
from __future__ import annotations

import json
import signal
import sys
from pathlib import Path

from .. import registry
from ..scenes.reader import Scene, SceneError
from .blas_preload import preload_cython_blas
from .feasibility import refuse_if_too_big
from .files import why_not_written, write_atomic
from .results import ResultWriteError, check_writable, write_result

MAX_ESTIMATE = 3600.0             # s: a run estimated to take longer is refused unless forced


def run_model(scene: Scene, model: str, progress=None, snapshot_times=(), **overrides):
    """Run a model on ``scene`` in this process, writing nothing.

    An option the model refuses once it sees the system is refused naming the scene's file.

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name in the registry.
    progress : callable, optional
        ``progress(t, t_end)`` as the run advances; raising StopIteration stops it.
    snapshot_times : sequence of float, optional
        Times (s) at which to keep the beams' shapes for the pictures.
    **overrides
        Option values over the scene's own for the model.

    Returns
    -------
    RunOutput
        What the run computed (``comparisons.models.protocol.RunOutput``).

    Raises
    ------
    SceneError
        Naming the scene's file and ``<model>.<option>`` for an option the model refuses.
    """
    preload_cython_blas()           # before numba's first kernel: it saves 0.2-0.3 s of start-up
    try:
        return registry.get(model).run(scene, overrides, progress, snapshot_times)
    except registry.OptionProblem as e:
        raise SceneError(scene.path, f"{model}.{e.key}", e.message) from None


def estimated(scene: Scene, model: str, **overrides):
    """The run's cost estimate, or None where its model cannot say (the FE reference, statics).

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name in the registry.
    **overrides
        Option values over the scene's own for the model.

    Returns
    -------
    object or None
        The model's estimate (with ``seconds``, ``describe()`` and ``as_stats()``), or None.

    Raises
    ------
    SceneError
        Naming the scene's file and ``<model>.<option>`` for an option the model refuses.
    """
    preload_cython_blas()           # the estimate may time kernels: before numba's first
    try:
        return registry.get(model).estimate(scene, overrides)
    except registry.OptionProblem as e:
        raise SceneError(scene.path, f"{model}.{e.key}", e.message) from None


class EstimateTooLong(SceneError):
    """A run estimated above the limit, refused before it computes.

    The message names the option that makes it cost what it does, and cheaper choices with
    their estimates (the model's ``explain_estimate``).

    Parameters
    ----------
    scene : Scene
        The scene whose file the refusal names.
    model : str
        The model's name in the registry.
    estimate : object
        The run's estimate; ``estimate.seconds`` is above `limit`.
    limit : float
        The longest estimate allowed (s).
    force_option : str, optional
        How the user forces the run anyway, named in the message.
    origin : str, optional
        Words put before the estimate in the message (say, which point of a study).
    **overrides
        Option values over the scene's own for the model.
    """

    def __init__(self, scene: Scene, model: str, estimate, limit: float, force_option: str = "--force",
                 origin: str = "", **overrides):
        self.estimate, self.limit = estimate, limit
        key, what, cost, cheaper = registry.get(model).explain_estimate(scene, estimate, limit, overrides)
        message = (f"{what}: {origin}{cost} (--max-estimate {limit:g})" + (f"; cheaper: {cheaper}" if cheaper else "")
                   + f"; or give {force_option} to run it anyway")
        super().__init__(scene.path, f"{model}.{key}", message)


def refuse_if_too_long(scene: Scene, model: str, estimate, limit: float | None, force: bool,
                       force_option: str = "--force", origin: str = "", **overrides):
    """Raise EstimateTooLong where the estimate is above ``limit`` s and the run is not forced.

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name in the registry.
    estimate : object or None
        The run's estimate (`estimated`); None is never refused.
    limit : float or None
        The longest estimate allowed (s); None allows any.
    force : bool
        Run anyway.
    force_option : str, optional
        How the user forces the run, named in the message.
    origin : str, optional
        Words put before the estimate in the message.
    **overrides
        Option values over the scene's own for the model.

    Raises
    ------
    EstimateTooLong
        When the estimate is above the limit and the run is not forced.
    """
    if estimate is not None and limit is not None and not force and estimate.seconds > limit:
        raise EstimateTooLong(scene, model, estimate, limit, force_option, origin, **overrides)


def default_output(scene: Scene, model: str) -> Path:
    """Where a run's result goes unless told: ``results/<scene>.<model>.h5``.

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name.

    Returns
    -------
    Path
        The path, relative to the current folder.
    """
    return Path("results") / f"{scene.name}.{model}.h5"


class RunInterrupted(Exception):
    """SIGINT or SIGTERM came during run_scene(..., signals=True); what was computed is written at ``path``.

    Parameters
    ----------
    path : Path
        The result file written.
    result : RunOutput
        What the run computed before it stopped (or all of it, if the signal came at its end).
    model : str
        The model's name, for the message.
    signum : int
        The signal's number; ``exit_code`` is 128 + signum, the shell's code for it.
    """

    def __init__(self, path: Path, result, model: str, signum: int):
        self.path, self.result, self.signum = path, result, signum
        self.signal_name = signal.Signals(signum).name
        self.exit_code = 128 + signum              # the shell's code for a process ended by the signal
        n = len(result.t)
        if result.ok:
            text = f"{self.signal_name} came as the {model} run finished; its whole result is in {path}"
        elif result.status.startswith("interrupted"):
            text = (f"{model} run interrupted by {self.signal_name} at t = {result.t_fail:.6g} s; "
                    f"the {n} samples computed so far are in {path}")
        else:
            text = (f"{model} run stopped at t = {result.t_fail:.6g} s: {result.status} (and "
                    f"{self.signal_name} came); the {n} samples computed so far are in {path}")
        super().__init__(text)


class _SignalsStop:
    """While entered, SIGINT and SIGTERM only take note (the first one counts) for the run to stop
    at its next progress report; the previous handlers are back on exit. A signal the process was
    told to ignore (``nohup``, a shell's background job for SIGINT) stays ignored."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self, active: bool):
        self.active = active
        self.received = None

    def _note(self, signum, frame):
        if self.received is None:
            self.received = signum

    def __enter__(self):
        if self.active:
            self._previous = {s: signal.getsignal(s) for s in self.SIGNALS
                              if signal.getsignal(s) != signal.SIG_IGN}
            for s in self._previous:
                signal.signal(s, self._note)
        return self

    def __exit__(self, *exc):
        if self.active:
            for s, handler in self._previous.items():
                if handler is not None:           # None: set outside Python, cannot be put back
                    signal.signal(s, handler)
        return False


def run_scene(scene: Scene, model: str, out=None, progress: bool = True, on_progress=None,
              signals: bool = False, estimate=None, **overrides):
    """Run one model on a scene and write its result file.

    A run is estimated first where its model can (a modal run) (``estimated``, or the
    ``estimate`` given): the estimate is shown above the progress bar and kept in the result's
    stats beside the measured figures (``estimated_wall_time``, ``estimated_steps``, ...). The
    output path is checked before computing. With ``signals`` (main thread only), SIGINT and
    SIGTERM stop the run at its next progress report instead of killing it: what was computed
    is written with status "interrupted at t = ... s (SIGINT)" (or SIGTERM), and RunInterrupted
    is raised after writing, carrying the path, the result and the exit code. Signals during
    the writing wait for it to end, so the file is whole.

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name in the registry.
    out : path-like, optional
        The result file; ``default_output`` when None.
    progress : bool, optional
        Show the estimate and a progress bar on stderr.
    on_progress : callable, optional
        ``on_progress(t, t_end)``, called as the run advances (besides the progress bar).
    signals : bool, optional
        Stop at SIGINT or SIGTERM and keep what was computed, as above.
    estimate : object, optional
        The run's estimate, if the caller has made it; else made here.
    **overrides
        Option values over the scene's own for the model.

    Returns
    -------
    path : Path
        The result file written.
    result : RunOutput
        What the run computed.

    Raises
    ------
    SceneError
        When the machine cannot hold the run, or the model refuses an option.
    UnknownModel
        When no installed package declares `model`.
    ResultError
        When the output path cannot be written (checked before computing), or the run's other
        files cannot (ResultWriteError, the result file itself kept).
    RunInterrupted
        With ``signals``, after writing, when a signal stopped the run.
    """
    refuse_if_too_big(scene, model, overrides)    # and UnknownModel, naming the installed ones
    out = check_writable(out or default_output(scene, model))
    with _SignalsStop(signals) as caught:
        path, result = _run_and_write(scene, model, out, progress, on_progress, caught, overrides, estimate)
    if caught.received is not None:
        raise RunInterrupted(path, result, model, caught.received)
    return path, result


def _run_and_write(scene, model, out, progress, on_progress, caught, overrides, estimate=None):
    estimate = estimate or estimated(scene, model, **overrides)
    if estimate is not None and progress:
        print(f"{scene.name} [{model}]: {estimate.describe()}", file=sys.stderr, flush=True)
    bar = None
    if progress:
        from tqdm import tqdm           # here: a quiet run imports no progress bar (30 ms of its start)
        bar = tqdm(total=scene.duration, desc=f"{scene.name} [{model}]", unit="sim s",
                   bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}]")
    stop_asked = False

    def report(t, t_end):
        nonlocal stop_asked
        if bar is not None:
            bar.n = min(t, t_end)
            bar.refresh()
        if on_progress is not None:
            on_progress(t, t_end)
        if caught.received is not None:
            stop_asked = True
            raise StopIteration         # the models' way to be told to stop and return what they have

    try:
        result = run_model(scene, model, progress=report, snapshot_times=scene.picture_times, **overrides)
    finally:
        if bar is not None:
            bar.close()
    if stop_asked and result.t_fail is not None and result.status.startswith("stopped at t ="):
        # a static solve's t is its step fraction, not a time
        where = "(step fraction)" if scene.analysis.static else "s"
        result.status = f"interrupted at t = {result.t_fail:.6g} {where} ({signal.Signals(caught.received).name})"
    if estimate is not None:
        result.stats.update(estimate.as_stats())
    stats = {k: (v if isinstance(v, (int, float, str, bool)) else json.dumps(v, default=str))
             for k, v in result.stats.items()}
    path = write_result(out, model=model, scene=scene, t=result.t,
                        series=result.series, options=result.options, stats=stats,
                        metadata=result.metadata, status=result.status, t_fail=result.t_fail,
                        snapshots=result.snapshots, analysis=scene.analysis.type, validity=result.validity,
                        violation=result.violation)
    if result.extra_files is not None:
        _write_beside(result.extra_files(path.stem), path)
    return path, result


def _write_beside(files: dict, path: Path):
    """A run's other files (say, the FE reference's ParaView files) beside its result: all of them
    whole, or none (ResultWriteError; the result file itself is kept)."""
    written = []
    for name, data in files.items():
        target = path.parent / name
        try:
            written.append(write_atomic(target, data))
        except OSError as e:
            for done in written:               # an .xdmf without its .h5, or the reverse, shows nothing
                done.unlink(missing_ok=True)
            raise ResultWriteError(target, f"cannot be written, so the run's other files are not kept "
                                           f"{why_not_written(e, path.parent)}; the result itself is in {path}") from None
