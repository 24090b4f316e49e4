"""Golden baselines: a short run of a scene by one model, kept with the tolerance each compared
quantity may move by, so that CI notices when either model's answer changes, on any machine.

A tolerance says how far a quantity may move on another machine, and is measured, not guessed.
Blessing runs the scene as built here, then once under each of the ``perturbations()`` of what
differs between machines, each in a process of its own:

- OpenBLAS's kernels for other CPUs (``OPENBLAS_CORETYPE``, every core type this CPU can run) and
  another thread count (``OPENBLAS_NUM_THREADS``): the FE reference's banded solves and the modal
  model's invariants go through them;
- the kernels compiled for a generic CPU at another LLVM optimisation level (``NUMBA_CPU_NAME=
  generic``: no wide vector units, no fused multiply-adds, other summation orders);
- numpy with its SIMD dispatch turned off (``NPY_DISABLE_CPU_FEATURES``);
- the initial state moved by round-off (``nudged``): what any change of rounding anywhere does to
  a trajectory, which a threshold (a yield event, a step accepted or rejected) may amplify.

Each quantity's tolerance is ``SAFETY`` times the larger of the largest movement under these and
the floor ``FLOOR`` of its peak, which covers what this machine cannot emulate (wider vector units,
another compiler of the libraries). The derivation is written into the baseline, movement by
movement.

The file is one small HDF5 file per scene and model: the samples as one 2-D dataset under a
Fletcher-32 checksum, the column names, the scene text it was made from, and the tolerances. The
bundled scenes' baselines ship with the package (``comparisons/baselines``), so ``beamval regress``
checks an installed suite as it checks a checkout.
"""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path

import h5py
import numpy as np

from ..quantities import beam_columns
from ..scenes.reader import Scene, bundled_scenes, hard_scenes, load_scene
from .results import ResultError, code_sha256, scene_sha256
from .. import registry
from .run import run_model

DEFAULT = Path(__file__).resolve().parent.parent / "baselines"
DURATION = 0.1              # s of each scene: enough to reach yielding, short enough for every test run
SAFETY = 10.0
FLOOR = 1e-8                # of a quantity's peak: ten times the largest movement measured at fixed steps, on two CPUs
ROUND_OFF = 4 * float(np.finfo(float).eps)
FORMAT = "beamval-baseline"
FORMAT_VERSION = 2


# ---------------------------------------------------------------- what differs between machines

@dataclass(frozen=True)
class Perturbation:
    """One way another machine computes differently, emulated in a process of its own.

    Parameters
    ----------
    name : str
        The perturbation's name in a baseline's derivation ("openblas-Haswell", ...).
    env : dict of str to str, optional
        Environment variables set for the process.
    nudge : bool, optional
        Move the initial state by round-off (`nudged`).
    needs_own_cache : bool, optional
        The compiled code differs, so the process needs a numba cache of its own.
    """

    name: str
    env: dict = field(default_factory=dict)
    nudge: bool = False
    needs_own_cache: bool = False       # compiled code differs: a numba cache of its own


# OpenBLAS core types, oldest first, with the CPU flags each needs (x86-64; Linux calls SSE3 "pni")
OPENBLAS_CORES = (("Prescott", {"pni"}), ("Nehalem", {"sse4_2"}), ("Sandybridge", {"avx"}),
                  ("Haswell", {"avx2", "fma"}), ("SkylakeX", {"avx512f", "avx512bw", "avx512vl", "avx512dq"}))


def cpu_flags() -> set[str]:
    """The CPU's feature flags, as Linux lists them in /proc/cpuinfo.

    Returns
    -------
    set of str
        The flags ("avx2", "fma", ...) of the first ``flags`` (x86) or ``Features`` (ARM) line;
        empty where /proc/cpuinfo cannot be read.
    """
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return set()
    line = next((ln for ln in text.splitlines() if ln.startswith(("flags", "Features"))), "")
    return set(line.partition(":")[2].split())


def numpy_dispatch() -> list[str]:
    """The SIMD targets numpy dispatches to on this CPU (beyond its compiled baseline).

    Returns
    -------
    list of str
        The targets ("AVX2", "AVX512F", ...) this CPU has, of those numpy was built to dispatch to.
    """
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    return [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]


def perturbations() -> list[Perturbation]:
    """The perturbations this machine can run.

    A core type the CPU lacks would die of an illegal instruction, so only the OpenBLAS core
    types it can run are listed.

    Returns
    -------
    list of Perturbation
        OpenBLAS's core types (x86-64 only), another OpenBLAS thread count, numba for a generic
        CPU at another optimisation level, numpy without its SIMD dispatch (where it has any),
        and the initial state nudged by round-off.
    """
    out = []
    if platform.machine().lower() in ("x86_64", "amd64"):
        flags = cpu_flags()
        out += [Perturbation(f"openblas-{core}", {"OPENBLAS_CORETYPE": core})
                for core, needs in OPENBLAS_CORES if needs <= flags]
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "")
    out.append(Perturbation("openblas-threads", {"OPENBLAS_NUM_THREADS": "2" if threads == "1" else "1"}))
    other_opt = "3" if os.environ.get("NUMBA_OPT", "3") == "1" else "1"
    out.append(Perturbation("numba-generic-cpu", {"NUMBA_CPU_NAME": "generic", "NUMBA_OPT": other_opt},
                            needs_own_cache=True))
    dispatch = numpy_dispatch()
    if dispatch:
        out.append(Perturbation("numpy-no-simd", {"NPY_DISABLE_CPU_FEATURES": " ".join(dispatch)}))
    out.append(Perturbation("initial-state-round-off", nudge=True))
    return out


def environment(p: Perturbation) -> dict:
    """The environment of a process that runs under ``p``.

    Parameters
    ----------
    p : Perturbation
        The perturbation.

    Returns
    -------
    dict of str to str
        This process's environment with ``p.env`` over it, and a numba cache of its own in the
        temporary folder (kept between commands) where ``p`` needs one.
    """
    env = {**os.environ, **p.env}
    if p.needs_own_cache:                   # kept between commands: numba checks its entries' sources
        env["NUMBA_CACHE_DIR"] = os.path.join(tempfile.gettempdir(), f"beamval-numba-{p.name}")
    return env


def nudged(scene: Scene) -> Scene:
    """The scene with its initial state moved by a few units of round-off.

    Parameters
    ----------
    scene : Scene
        The scene.

    Returns
    -------
    Scene
        A copy with every beam's initial angle moved by 4 machine epsilons (rad; times the
        angle where it exceeds 1 rad) and every clamp's initial rotation by 4 epsilons (rad); a
        static scene has no initial state, so its loads are scaled by 1 + 4 eps instead.
    """
    if scene.analysis.static:
        loads = tuple(replace(ld, force=tuple(f * (1 + ROUND_OFF) for f in ld.force), moment=ld.moment * (1 + ROUND_OFF))
                      for ld in scene.loads)
        return replace(scene, loads=loads)
    beams = tuple(replace(b, initial_angle=b.initial_angle + ROUND_OFF * max(1.0, abs(b.initial_angle)))
                  for b in scene.beams)
    joints = tuple(replace(j, rotation={**j.rotation, "theta0": j.rotation.get("theta0", 0.0) + ROUND_OFF})
                   if j.rotation else j for j in scene.joints)
    return replace(scene, beams=beams, joints=joints)


# ---------------------------------------------------------------- runs

def short(scene: Scene, duration: float = DURATION) -> Scene:
    """The scene cut to a baseline's short run, without pictures.

    Parameters
    ----------
    scene : Scene
        The scene.
    duration : float, optional
        The longest simulated time kept (s); a static scene keeps its load steps.

    Returns
    -------
    Scene
        A copy lasting min(duration, scene.duration), with no picture times.
    """
    if scene.analysis.static:
        return replace(scene, picture_times=())
    return replace(scene, duration=min(duration, scene.duration), picture_times=())


def columns(scene: Scene) -> list[str]:
    """The columns a baseline keeps: every beam's, plastic strains only for elastic-plastic beams.

    Parameters
    ----------
    scene : Scene
        The scene.

    Returns
    -------
    list of str
        The MODEL.md section 4 columns of each beam, with its probes, in beam order.
    """
    return [c for i, b in enumerate(scene.beams, start=1)
            for c in beam_columns(i, scene.probes, plastic=b.material == "elastic-plastic",
                                  static=scene.analysis.static)]


def compute(scene: Scene, model: str, duration: float = DURATION, nudge: bool = False,
            step: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """A baseline's short run, in this process.

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name in the registry.
    duration : float, optional
        The run's length (s), at most the scene's (`short`).
    nudge : bool, optional
        Move the initial state by round-off first (`nudged`).
    step : float, optional
        A fixed step (s) if > 0 (the model's ``fixed_step_overrides``); 0 is the model's own
        stepping.

    Returns
    -------
    t : ndarray, shape (n,)
        The output times (s), or the step fractions of a static scene.
    samples : ndarray, shape (n, n_columns)
        The samples, one column per name of `columns`.

    Raises
    ------
    ResultError
        Naming the scene's file when the run stops before its end.
    """
    s = short(nudged(scene) if nudge else scene, duration)
    res = run_model(s, model, **registry.get(model).fixed_step_overrides(step))
    if res.status != "ok":
        raise ResultError(scene.path, f"the {model} run for its baseline stopped: {res.status}")
    return np.asarray(res.t), np.column_stack([res.series[c] for c in columns(scene)])


def step_for(scene: Scene, model: str, duration: float = DURATION) -> float:
    """The fixed step of a baseline run (the model's ``baseline_step``): 0 for its own stepping.

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name in the registry.
    duration : float, optional
        The run's length (s).

    Returns
    -------
    float
        The step (s), or 0.
    """
    return registry.get(model).baseline_step(scene, duration)


_PERTURBED = r"""
import json, sys, numpy as np
from comparisons.runs.baselines import compute
from comparisons.scenes.reader import load_scene
jobs, nudge, out = json.loads(sys.argv[1]), sys.argv[2] == "1", sys.argv[3]
np.savez(out, *[compute(load_scene(scene), model, duration, nudge, step)[1] for scene, model, duration, step in jobs])
"""


def compute_perturbed(jobs: list[tuple[str, str, float, float]], p: Perturbation, folder) -> list[np.ndarray]:
    """The samples of every (scene path, model, duration, step) under one perturbation, in one process.

    Parameters
    ----------
    jobs : list of (str, str, float, float)
        The runs: scene file, model name, duration (s) and fixed step (s, 0 for the model's own).
    p : Perturbation
        The perturbation the process runs under.
    folder : path-like
        A folder for the process's output file.

    Returns
    -------
    list of ndarray
        Each job's samples, as `compute` gives them, in the order of `jobs`.

    Raises
    ------
    ResultError
        When the process fails, naming the first job's scene file, the perturbation and the
        process's last line of error output.
    """
    env = environment(p)
    out = os.path.join(folder, f"{p.name}.npz")
    proc = subprocess.run([sys.executable, "-c", _PERTURBED, json.dumps(jobs), "1" if p.nudge else "0", out],
                          env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise ResultError(jobs[0][0], f"the runs under the perturbation {p.name} ({p.env or 'nudged'}) failed "
                                      f"(exit {proc.returncode}): {last}")
    with np.load(out) as z:
        return [z[f"arr_{k}"] for k in range(len(jobs))]


# ---------------------------------------------------------------- files

@dataclass
class Baseline:
    """A golden baseline: a short run of a scene by one model, and each column's tolerance.

    Parameters
    ----------
    scene_name : str
        The baseline's name (`key_of`): a bundled scene's name, or a scene file's stem.
    model : str
        The model's name.
    scene_text : str
        The scene file's text it was made from.
    duration : float
        The run's length (s).
    step : float
        The model's fixed step (s); 0 for the scene's own stepping.
    t : ndarray, shape (n,)
        The output times (s), or step fractions.
    columns : list of str
        The columns' names (`columns`).
    samples : ndarray, shape (n, n_columns)
        The samples.
    tolerance : dict of str to float
        Each column's absolute tolerance (its unit's).
    derivation : dict of str to dict
        Each column's peak, movement under each perturbation, the largest one, and whether the
        movement or the floor bounds it.
    machine : dict, optional
        What the movements were measured on (`this_machine`).
    """
    scene_name: str
    model: str
    scene_text: str
    duration: float
    step: float                     # s, the modal model's fixed step (0: the scene's own stepping)
    t: np.ndarray
    columns: list
    samples: np.ndarray
    tolerance: dict                 # column -> absolute tolerance
    derivation: dict                # column -> {"peak", "movement": {perturbation: size}, "largest", "bound"}
    machine: dict = field(default_factory=dict)


def key_of(scene_arg: str) -> str:
    """A baseline's name: a bundled scene's name ("hard/chain_5"), or a scene file's stem.

    Parameters
    ----------
    scene_arg : str
        A scene as the command line gives it: a bundled scene's name or a file's path.

    Returns
    -------
    str
        The name.
    """
    return scene_arg if scene_arg in {**bundled_scenes(), **hard_scenes()} else Path(scene_arg).stem


def path_of(folder, scene_arg: str, model: str) -> Path:
    """A baseline's file: ``<folder>/<name>.<model>.h5``, a "/" of the name written "--".

    Parameters
    ----------
    folder : path-like
        The baselines' folder.
    scene_arg : str
        A bundled scene's name or a scene file's path (`key_of`).
    model : str
        The model's name.

    Returns
    -------
    Path
        The file.
    """
    return Path(folder) / f"{key_of(scene_arg).replace('/', '--')}.{model}.h5"


def scene_of(path) -> str:
    """The bundled scene name a baseline file is of (the inverse of path_of).

    Parameters
    ----------
    path : path-like
        A baseline file.

    Returns
    -------
    str
        The scene's name ("hard/chain_5").
    """
    return Path(path).name.rsplit(".", 2)[0].replace("--", "/")


def model_of(path) -> str:
    """The model a baseline file is of, read from its name (`path_of`).

    Parameters
    ----------
    path : path-like
        A baseline file.

    Returns
    -------
    str
        The model's name.
    """
    return Path(path).name.rsplit(".", 2)[1]


def this_machine() -> dict:
    """What the baseline's movements were measured on.

    Returns
    -------
    dict of str to str
        The CPU's model name, the machine type, and the versions of Python, numpy, scipy and numba.
    """
    import numba
    import scipy
    model = next((ln.partition(":")[2].strip() for ln in _cpuinfo_lines() if ln.startswith("model name")),
                 platform.processor() or platform.machine())
    return {"cpu": model, "machine": platform.machine(), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__, "numba": numba.__version__}


def _cpuinfo_lines() -> list[str]:
    try:
        return Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return []


def write(b: Baseline, folder) -> Path:
    """Write baseline ``b`` into ``folder``, whole or not at all.

    Parameters
    ----------
    b : Baseline
        The baseline.
    folder : path-like
        The baselines' folder, made if missing.

    Returns
    -------
    Path
        The file written (`path_of`).

    Raises
    ------
    ResultWriteError
        When the folder cannot take the file.
    """
    from .files import hdf5_image, memory_hdf5
    from .results import write_whole

    path = path_of(folder, b.scene_name, b.model)
    with memory_hdf5(path.name) as f:
        f.attrs.update(format=FORMAT, format_version=FORMAT_VERSION, scene=b.scene_name, model=b.model,
                       scene_sha256=scene_sha256(b.scene_text), code_sha256=code_sha256(), duration=b.duration,
                       step=b.step, columns=json.dumps(b.columns), tolerance=json.dumps(b.tolerance),
                       derivation=json.dumps(b.derivation), machine=json.dumps(b.machine),
                       safety=SAFETY, floor=FLOOR,
                       rule="tolerance = safety x max(largest movement under the perturbations, floor x peak)")
        f.create_dataset("scene.toml", data=np.frombuffer(b.scene_text.encode(), np.uint8), fletcher32=True)
        f.create_dataset("t", data=b.t, fletcher32=True)
        f.create_dataset("samples", data=b.samples, fletcher32=True)
        image = hdf5_image(f)
    return write_whole(path, image, "the baseline is not blessed", "give another folder (--baselines)")


def read(path) -> Baseline:
    """Read a baseline file that `write` wrote.

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    Baseline
        Its contents.

    Raises
    ------
    ResultError
        For a file that cannot be read, is not a baseline, or is of another format version.
    """
    try:
        with h5py.File(path, "r") as f:
            a = f.attrs
            if a.get("format") != FORMAT:
                raise ResultError(path, f"is not a {FORMAT} file")
            if a.get("format_version") != FORMAT_VERSION:
                raise ResultError(path, f"is a baseline of format version {a.get('format_version', 1)}, whose "
                                        f"tolerances were not measured across machines; bless the scene again")
            return Baseline(a["scene"], a["model"], bytes(f["scene.toml"][()]).decode(), float(a["duration"]),
                            float(a["step"]), f["t"][()], json.loads(a["columns"]), f["samples"][()], json.loads(a["tolerance"]),
                            json.loads(a["derivation"]), json.loads(a["machine"]))
    except OSError as e:
        raise ResultError(path, f"cannot be read as a baseline ({e}); bless the scene again") from None


# ---------------------------------------------------------------- bless and regress

def derive(x: np.ndarray, moved: dict[str, np.ndarray], cols: list[str]) -> tuple[dict, dict]:
    """Each column's tolerance from its peak and its movement under each perturbation.

    The tolerance is ``SAFETY`` x max(the largest movement, ``FLOOR`` x the peak).

    Parameters
    ----------
    x : ndarray, shape (n, n_columns)
        The samples as run here.
    moved : dict of str to ndarray, shape (n, n_columns)
        The samples under each perturbation, by its name.
    cols : list of str
        The columns' names.

    Returns
    -------
    tolerance : dict of str to float
        Each column's absolute tolerance.
    derivation : dict of str to dict
        Each column's peak, movement under each perturbation, the largest one, and whether the
        movement or the floor bounds it.
    """
    tolerance, derivation = {}, {}
    for k, c in enumerate(cols):
        peak = float(np.max(np.abs(x[:, k])))
        movement = {name: float(np.max(np.abs(other[:, k] - x[:, k]))) for name, other in moved.items()}
        largest = max(movement, key=movement.get) if movement else None
        bound = max(movement[largest] if largest else 0.0, FLOOR * peak)
        tolerance[c] = SAFETY * max(bound, 1e-300)
        derivation[c] = {"peak": peak, "movement": movement, "largest": largest,
                         "bound": "movement" if largest and movement[largest] >= FLOOR * peak else "floor"}
    return tolerance, derivation


def bless(scene_names, folder=DEFAULT, models=None, duration: float = DURATION,
          perturbations_run=None, say=lambda text: None) -> list[tuple[Baseline, list[str]]]:
    """New baselines of the scenes as they are now, and what changed against the old ones.

    Every perturbation runs every scene in one process of its own. Each baseline is written
    into ``folder``, over the old one.

    Parameters
    ----------
    scene_names : sequence of str
        Bundled scenes' names or scene files' paths.
    folder : path-like, optional
        The baselines' folder; the package's own by default.
    models : sequence of str, optional
        The models; the compared pair by default.
    duration : float, optional
        Each run's length (s).
    perturbations_run : list of Perturbation, optional
        The perturbations to measure under; all those this machine can run by default.
    say : callable, optional
        ``say(text)`` before each perturbation's process, for progress.

    Returns
    -------
    list of (Baseline, list of str)
        Each new baseline and its changes against the old one, in words: every column that moved
        at all, the scene text if it changed, or why the old one is not comparable.
    """
    models = registry.compared_pair() if models is None else models
    scenes = {name: load_scene(name) for name in scene_names}
    pairs = [(name, m) for name in scene_names for m in models]
    steps = {(name, m): step_for(scenes[name], m, duration) for name, m in pairs}
    runs = {(name, m): compute(scenes[name], m, duration, step=steps[name, m]) for name, m in pairs}
    jobs = [(str(scenes[name].path), m, duration, steps[name, m]) for name, m in pairs]
    moved = {pair: {} for pair in pairs}
    with tempfile.TemporaryDirectory(prefix="beamval-bless-") as tmp:
        for p in perturbations_run if perturbations_run is not None else perturbations():
            say(f"running {len(jobs)} runs under {p.name} {p.env or '(initial state nudged)'}")
            for pair, samples in zip(pairs, compute_perturbed(jobs, p, tmp)):
                moved[pair][p.name] = samples
    machine = this_machine()
    out = []
    for name, m in pairs:
        scene, (t, x) = scenes[name], runs[name, m]
        cols = columns(scene)
        tolerance, derivation = derive(x, moved[name, m], cols)
        new = Baseline(key_of(name), m, scene.text, float(duration), steps[name, m], t, cols, x, tolerance,
                       derivation, machine)
        changes = []
        old_path = path_of(folder, name, m)
        if old_path.exists():
            try:
                old = read(old_path)
            except ResultError as e:
                changes = [f"the old baseline is not comparable: {e.message}"]
            else:
                changes = [s.describe() for s in shifts(old, new.t, new.samples, new.columns)]
                if scene_sha256(old.scene_text) != scene_sha256(scene.text):
                    changes.insert(0, "the scene text changed")
        write(new, folder)
        out.append((new, changes))
    return out


@dataclass
class Shift:
    """A column's largest movement against its baseline.

    Parameters
    ----------
    scene : str
        The baseline's scene name.
    model : str
        The model's name.
    column : str
        The column ("t" when the output times themselves differ).
    time : float
        Where it moved most (s, or step fraction).
    size : float
        By how much (the column's unit); inf for a column missing or a NaN.
    tolerance : float
        The column's tolerance.
    """
    scene: str
    model: str
    column: str
    time: float
    size: float
    tolerance: float

    def describe(self) -> str:
        """The shift in words, for bless's and regress's output.

        Returns
        -------
        str
            "<scene> [<model>] <column>: moved by <size> at t = <time> (tolerance <tolerance>)".
        """
        return (f"{self.scene} [{self.model}] {self.column}: moved by {self.size:.3g} at t = {self.time:.6g} "
                f"(tolerance {self.tolerance:.3g})")


def shifts(base: Baseline, t, samples, cols, all_columns: bool = True) -> list[Shift]:
    """Every column that moved beyond its tolerance (all columns that moved at all, for bless).

    Parameters
    ----------
    base : Baseline
        The baseline.
    t : ndarray, shape (n,)
        The new run's output times.
    samples : ndarray, shape (n, n_columns)
        The new run's samples.
    cols : list of str
        The new run's columns' names.
    all_columns : bool, optional
        Report every column that moved at all, not only those beyond their tolerance.

    Returns
    -------
    list of Shift
        One per column reported; a single shift of "t" when the output times differ.
    """
    out = []
    if len(t) != len(base.t) or not np.allclose(t, base.t, rtol=0, atol=1e-12):
        return [Shift(base.scene_name, base.model, "t", float(t[-1]) if len(t) else 0.0, np.inf, 0.0)]
    for c in base.columns:
        k = base.columns.index(c)
        if c not in cols:
            out.append(Shift(base.scene_name, base.model, c, 0.0, np.inf, base.tolerance[c]))
            continue
        d = np.abs(samples[:, cols.index(c)] - base.samples[:, k])
        d = np.where(np.isnan(d), np.inf, d)
        i = int(np.argmax(d))
        if d[i] > base.tolerance[c] or (all_columns and d[i] > 0):
            out.append(Shift(base.scene_name, base.model, c, float(t[i]), float(d[i]), base.tolerance[c]))
    return out


@dataclass
class Check:
    """One scene and model against its baseline.

    Parameters
    ----------
    scene : str
        The baseline's scene name.
    model : str
        The model's name.
    shifts : list of Shift
        The columns that moved beyond their tolerance.
    stale : bool
        The scene's text is not the one the baseline was made from.
    margin : float
        The smallest tolerance / movement over the columns (inf: nothing moved).
    """

    scene: str
    model: str
    shifts: list
    stale: bool                     # the scene's text is not the one the baseline was made from
    margin: float                   # the smallest tolerance / movement over the columns (inf: nothing moved)

    @property
    def passed(self) -> bool:
        """Whether nothing moved beyond its tolerance and the baseline is of the scene as it is."""
        return not self.shifts and not self.stale


def regress(scene_name: str, model: str, folder=DEFAULT, scene: Scene | None = None) -> Check:
    """The scene as it is now (or ``scene``, an edited one) against its baseline.

    Parameters
    ----------
    scene_name : str
        A bundled scene's name or a scene file's path.
    model : str
        The model's name.
    folder : path-like, optional
        The baselines' folder; the package's own by default.
    scene : Scene, optional
        The scene to run instead of the one `scene_name` loads.

    Returns
    -------
    Check
        The columns that moved beyond their tolerance, whether the baseline is stale, and the margin.

    Raises
    ------
    ResultError
        When the scene has no baseline there, it cannot be read, or the run stops early.
    """
    path = path_of(folder, scene_name, model)
    if not path.exists():
        raise ResultError(path, f"no baseline; make one with: beamval bless {scene_name}")
    base = read(path)
    scene = scene or load_scene(scene_name)
    t, x = compute(scene, model, base.duration, step=base.step)
    moved = shifts(base, t, x, columns(scene))
    margin = min((s.tolerance / s.size for s in moved), default=np.inf)
    return Check(base.scene_name, model, [s for s in moved if s.size > s.tolerance],
                 scene_sha256(scene.text) != scene_sha256(base.scene_text), float(margin))
