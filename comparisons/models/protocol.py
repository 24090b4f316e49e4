"""What the harness asks of a model: the protocol every adapter follows, and what a run returns.

A model is a name, its option table, the columns it can produce and ``run``. The harness (the
command line, reports, studies, baselines) speaks to models through this protocol only; each
adapter in this package turns a scene into its model's inputs and its model's result into a
``RunOutput``. A package adds a model by subclassing ``Model`` and declaring an instance under
the ``beamval.models`` entry-point group (``comparisons.registry``).
"""
from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from ..quantities import beam_columns
from ..registry import OptionProblem  # noqa: F401  (part of the protocol: what check_options and run raise)


@dataclass(frozen=True)
class OptionDoc:
    """One option of a model's table, as ``beamval models`` lists it.

    Parameters
    ----------
    key : str
        The option's name in the scene's ``[<model>]`` section.
    default : object
        Its default value.
    doc : str
        What it sets, with its unit and what is allowed.
    """
    key: str
    default: Any
    doc: str


@dataclass
class RunOutput:
    """What a run computed, in the harness's terms.

    ``t`` and ``series`` hold the samples computed, all of them also when the run failed.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Output times (s), or a static solve's step fractions.
    series : dict of str to ndarray, shape (n,)
        The columns, by their MODEL.md section 4 names (SI units).
    status : str, optional
        "ok", or the failure.
    t_fail : float or None, optional
        Where the run stopped (s, or step fraction); None for a whole run.
    validity : str, optional
        "valid", or the first of the model's stated limits the run exceeded, and when, in words.
    violation : dict or None, optional
        The same as data: ``{"t", "quantity", "value", "limit"}`` for a stated limit,
        ``{"t", "reason"}`` for a run that failed, None for a valid run.
    stats : dict, optional
        Figures of the run: wall time, steps, ...
    metadata : dict, optional
        Model-specific notes: formulation, resolution, ...
    options : dict, optional
        The options as run, defaults filled in.
    snapshots : dict or None, optional
        The beam shapes for the report's pictures (``runs.snapshots`` layout), or None.
    extra_files : callable or None, optional
        ``extra_files(stem)``: the files to keep beside the result file (name -> bytes), e.g.
        ParaView's; None for none.
    """
    t: np.ndarray
    series: dict
    status: str = "ok"
    t_fail: float | None = None
    validity: str = "valid"
    violation: dict | None = None
    stats: dict = field(default_factory=dict)
    metadata: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)
    snapshots: dict | None = None
    extra_files: Callable[[str], dict] | None = None

    @property
    def ok(self) -> bool:
        """Whether the run reached its end (``status == "ok"``)."""
        return self.status == "ok"


@contextmanager
def as_option_problems(error_type):
    """Raise a model library's option errors, within the block, as the protocol's OptionProblem.

    The harness names an OptionProblem in the scene's file: so also an option the library
    refuses only once it sees the system, say a grid too coarse for the modes of an
    elastic-plastic beam.

    Parameters
    ----------
    error_type : type
        The library's option error; it carries ``key`` and ``message``.

    Yields
    ------
    None
        Control to the block.

    Raises
    ------
    OptionProblem
        With the library error's key and message, in its place.
    """
    try:
        yield
    except error_type as e:
        raise OptionProblem(e.key, e.message) from None


def per_beam_columns(scene) -> tuple[str, ...]:
    """Every beam's columns of MODEL.md section 4, for a dynamic run.

    Parameters
    ----------
    scene : Scene
        The scene: its beams and probes.

    Returns
    -------
    tuple of str
        Per beam, in order: angle, angular velocity, at each probe the deflection, moment and
        both plastic strains (zero where a beam stays elastic), and the tip's position.
    """
    cols = []
    for i in range(1, len(scene.beams) + 1):
        cols += beam_columns(i, scene.probes, plastic=True, static=False)
    return tuple(cols)


class Model:
    """The base of every model adapter; subclasses set the attributes and implement ``run``.

    Attributes
    ----------
    name : str
        The ``--model`` value, the scene's ``[name]`` options section and the result file's tag.
    title : str
        How pages name it ("FE reference").
    description : str
        One line for ``beamval models``.
    compile_seconds : float
        A cold first run's extra cost (a JIT compile), for scheduling; 0 if none.
    memory_advice : str
        What else makes a run that the machine cannot hold smaller (an option), or "".
    """
    name = ""
    title = ""
    description = ""
    compile_seconds = 0.0
    memory_advice = ""

    def options(self) -> dict[str, OptionDoc]:
        """The option table, as ``beamval models`` lists it.

        Returns
        -------
        dict of str to OptionDoc
            Each option by its key; empty by default.
        """
        return {}

    def check_options(self, scene, values: dict) -> dict:
        """Check a run's option values, each and together. The default refuses any option.

        Parameters
        ----------
        scene : Scene
            The scene the options are for.
        values : dict
            The scene's ``[<model>]`` section with any overrides over it.

        Returns
        -------
        dict
            The values in canonical form.

        Raises
        ------
        OptionProblem
            Naming the key and what is allowed.
        """
        for key in values:
            raise OptionProblem(key, f"{self.name} takes no options")
        return {}

    def columns(self, scene) -> tuple[str, ...]:
        """The series a run of ``scene`` writes.

        Parameters
        ----------
        scene : Scene
            The scene.

        Returns
        -------
        tuple of str
            The column names (MODEL.md section 4, ``t`` not among them).
        """
        raise NotImplementedError

    def run(self, scene, overrides: dict, progress=None, snapshot_times=()) -> RunOutput:
        """Run on ``scene`` with ``overrides`` over its options.

        Parameters
        ----------
        scene : Scene
            The scene.
        overrides : dict
            Option values over the scene's own for the model.
        progress : callable, optional
            ``progress(t, t_end)``, called as the run advances; when it raises StopIteration the
            run stops and returns what it has.
        snapshot_times : sequence of float, optional
            Times (s) at which to keep the beams' shapes for the pictures.

        Returns
        -------
        RunOutput
            What the run computed, also when it failed.

        Raises
        ------
        OptionProblem
            For an option the model refuses.
        """
        raise NotImplementedError

    def estimate(self, scene, overrides: dict):
        """The run's cost before it runs, or None where the model cannot say (the default).

        Parameters
        ----------
        scene : Scene
            The scene.
        overrides : dict
            Option values over the scene's own for the model.

        Returns
        -------
        object or None
            An estimate with ``seconds``, ``describe()`` and ``as_stats()``, or None.
        """
        return None

    def explain_estimate(self, scene, estimate, limit: float, overrides: dict) -> tuple[str, str, str, str]:
        """Explain a refusal of a run estimated above ``limit`` s.

        Parameters
        ----------
        scene : Scene
            The scene.
        estimate : object
            The run's estimate (`estimate`).
        limit : float
            The longest estimate allowed (s).
        overrides : dict
            Option values over the scene's own for the model.

        Returns
        -------
        key : str
            The option that makes the run cost what it does ("" by default).
        why : str
            Why it does.
        cost : str
            The estimate against the limit, in words.
        cheaper : str
            Cheaper choices with their estimates ("" for none).
        """
        return "", "", f"the run is estimated at {estimate.seconds:.3g} s, above the limit of {limit:g} s", ""

    def values_per_sample(self, scene, values: dict) -> int:
        """The numbers a run keeps per output sample while it computes: what memory must hold.

        Parameters
        ----------
        scene : Scene
            The scene.
        values : dict
            The run's option values.

        Returns
        -------
        int
            Its columns and anything else it keeps per sample, say beam shapes; by default the
            number of columns.
        """
        return len(self.columns(scene))

    def resolved_options(self, scene, overrides: dict) -> dict:
        """The options a run would use, defaults filled in (what identifies a run in a store).

        Parameters
        ----------
        scene : Scene
            The scene.
        overrides : dict
            Option values over the scene's own for the model.

        Returns
        -------
        dict
            The options by key; by default the scene's section with the overrides over it.
        """
        return {**scene.options_of(self.name), **overrides}

    def relative_cost(self, scene, overrides: dict) -> float:
        """A run's rough cost against one elastic modal beam-second, to start the longest first.

        Parameters
        ----------
        scene : Scene
            The scene.
        overrides : dict
            Option values over the scene's own for the model.

        Returns
        -------
        float
            The relative cost; 1 by default.
        """
        return 1.0

    def reference_overrides(self, resolution: str, refinements: int = 0) -> dict | None:
        """The options of the model's run as a study's reference, at a named resolution.

        Parameters
        ----------
        resolution : str
            The resolution's name (a study's ``reference`` setting).
        refinements : int, optional
            How many times to refine it (the reference's own error is measured against one
            refinement).

        Returns
        -------
        dict or None
            The option overrides; None (the default) for a model that is no converged reference.
        """
        return None

    def study_presets(self) -> dict:
        """The model's study presets, for ``beamval study PRESET SCENE``.

        Returns
        -------
        dict
            Preset name -> (a one-line description, a function of the scene giving the option
            overrides of each point, a list of dicts); empty by default.
        """
        return {}

    def benchmark(self, duration: float | None, repeat: int) -> tuple[str, object]:
        """The model's own benchmark, for ``beamval bench``.

        Parameters
        ----------
        duration : float or None
            Simulated time of each benchmark run (s); None for the benchmark's own.
        repeat : int
            How many times each run is repeated (the best is kept).

        Returns
        -------
        tuple of (str, object) or None
            The table to print and the figures as JSON-ready data; None (the default) where the
            model has no benchmark of its own.
        """
        return None

    def baseline_step(self, scene, duration: float) -> float:
        """The fixed step of a golden baseline's short run, or 0 for the model's own stepping.

        Under a fixed step the answer moves only by round-off when the machine changes.

        Parameters
        ----------
        scene : Scene
            The scene.
        duration : float
            The short run's length (s).

        Returns
        -------
        float
            The step (s); 0 by default.
        """
        return 0.0

    def fixed_step_overrides(self, step: float) -> dict:
        """Overrides that run at fixed steps of ``step`` s (``step`` > 0 from ``baseline_step``).

        Parameters
        ----------
        step : float
            The fixed step (s); 0 for the model's own stepping.

        Returns
        -------
        dict
            The option overrides; none by default.
        """
        return {}
