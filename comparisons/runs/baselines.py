"""Golden baselines: a short run of a scene by one model, kept with the tolerance each compared
quantity may move by, so that CI notices when either model's answer changes.

A baseline's tolerances come from measurement, not from a guess: blessing runs the scene twice,
once as compiled here and once compiled for a generic CPU (``NUMBA_CPU_NAME=generic``: no wide
vector units, no fused multiply-adds) at another LLVM optimisation level, which changes the
summation order of the vectorised sums as another machine would.
Each quantity's tolerance is ``SAFETY`` times the larger of that difference and the round-off floor
``ROUND_OFF`` of its peak, and is written into the baseline with how it was found.

The file is one small HDF5 file per scene and model: the samples as one 2-D dataset under a
Fletcher-32 checksum, the column names, the scene text it was made from, and the tolerances.
"""
from __future__ import annotations

import functools
import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import h5py
import numpy as np

from ..quantities import beam_columns
from ..scenes.reader import Scene, bundled_scenes, hard_scenes, load_scene
from .results import ResultError, code_sha256, scene_sha256

DEFAULT = Path(__file__).resolve().parent.parent.parent / "tests" / "baselines"
DURATION = 0.1              # s of each scene: enough to reach yielding, short enough for every test run
SAFETY = 10.0
ROUND_OFF = 1e-12
FORMAT = "beamval-baseline"


def short(scene: Scene, duration: float = DURATION) -> Scene:
    if scene.analysis.static:
        return replace(scene, picture_times=())
    return replace(scene, duration=min(duration, scene.duration), picture_times=())


def columns(scene: Scene) -> list[str]:
    return [c for i, b in enumerate(scene.beams, start=1)
            for c in beam_columns(i, scene.probes, plastic=b.material == "elastic-plastic",
                                  static=scene.analysis.static)]


def compute(scene: Scene, model: str) -> tuple[np.ndarray, np.ndarray]:
    """(t, samples by column) of a short run, in this process."""
    from .run import RUNNERS
    s = short(scene)
    res = RUNNERS[model](s)
    if res.status != "ok":
        raise ResultError(scene.path, f"the {model} run for its baseline stopped: {res.status}")
    return np.asarray(res.t), np.column_stack([res.series[c] for c in columns(scene)])


_OTHER_BUILD = r"""
import sys, numpy as np
from comparisons.runs.baselines import compute
from comparisons.scenes.reader import load_scene
t, x = compute(load_scene(sys.argv[1]), sys.argv[2])
np.save(sys.argv[3], x)
"""


@functools.lru_cache(maxsize=1)
def _other_build_folder() -> tempfile.TemporaryDirectory:
    """One folder, and so one compile of the other build, per process (per bless command)."""
    return tempfile.TemporaryDirectory(prefix="beamval-other-build-")


def compute_other_build(scene_path: str, model: str) -> np.ndarray:
    """The same run compiled for a generic CPU at another optimisation level, in a process with a
    cache of its own."""
    folder = _other_build_folder().name
    env = {**os.environ, "NUMBA_OPT": "1" if os.environ.get("NUMBA_OPT", "3") != "1" else "3",
           "NUMBA_CPU_NAME": "generic", "NUMBA_CACHE_DIR": os.path.join(folder, "cache")}
    out = os.path.join(folder, f"{model}.npy")
    subprocess.run([sys.executable, "-c", _OTHER_BUILD, scene_path, model, out], check=True, env=env,
                   capture_output=True)
    return np.load(out)


@dataclass
class Baseline:
    scene_name: str
    model: str
    scene_text: str
    t: np.ndarray
    columns: list
    samples: np.ndarray
    tolerance: dict                 # column -> absolute tolerance
    derivation: dict                # column -> {"build_difference", "peak"}


def key_of(scene_arg: str) -> str:
    """A baseline's name: a bundled scene's name ("hard/chain_5"), or a scene file's stem."""
    return scene_arg if scene_arg in {**bundled_scenes(), **hard_scenes()} else Path(scene_arg).stem


def path_of(folder, scene_arg: str, model: str) -> Path:
    return Path(folder) / f"{key_of(scene_arg).replace('/', '--')}.{model}.h5"


def scene_of(path) -> str:
    """The bundled scene name a baseline file is of (the inverse of path_of)."""
    return Path(path).name.rsplit(".", 2)[0].replace("--", "/")


def write(b: Baseline, folder) -> Path:
    path = path_of(folder, b.scene_name, b.model)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".part")
    os.close(fd)
    with h5py.File(tmp, "w") as f:
        f.attrs.update(format=FORMAT, scene=b.scene_name, model=b.model, scene_sha256=scene_sha256(b.scene_text),
                       code_sha256=code_sha256(), columns=json.dumps(b.columns), tolerance=json.dumps(b.tolerance),
                       derivation=json.dumps(b.derivation), safety=SAFETY, round_off=ROUND_OFF)
        f.create_dataset("scene.toml", data=np.frombuffer(b.scene_text.encode(), np.uint8), fletcher32=True)
        f.create_dataset("t", data=b.t, fletcher32=True)
        f.create_dataset("samples", data=b.samples, fletcher32=True)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)              # as a file made by open(), not mkstemp's private one
    os.replace(tmp, path)
    return path


def read(path) -> Baseline:
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("format") != FORMAT:
                raise ResultError(path, f"is not a {FORMAT} file")
            a = f.attrs
            return Baseline(a["scene"], a["model"], bytes(f["scene.toml"][()]).decode(), f["t"][()],
                            json.loads(a["columns"]), f["samples"][()], json.loads(a["tolerance"]),
                            json.loads(a["derivation"]))
    except OSError as e:
        raise ResultError(path, f"cannot be read as a baseline ({e}); bless the scene again") from None


def bless(scene_name: str, model: str, folder=DEFAULT) -> tuple[Baseline, list[str]]:
    """A new baseline of the scene as it is now, and what changed against the old one, if any."""
    scene = load_scene(scene_name)
    t, x = compute(scene, model)
    other = compute_other_build(str(scene.path), model)
    cols = columns(scene)
    tolerance, derivation = {}, {}
    for k, c in enumerate(cols):
        peak = float(np.max(np.abs(x[:, k])))
        diff = float(np.max(np.abs(x[:, k] - other[:, k])))
        tolerance[c] = SAFETY * max(diff, ROUND_OFF * peak, 1e-300)
        derivation[c] = {"build_difference": diff, "peak": peak}
    new = Baseline(key_of(scene_name), model, scene.text, t, cols, x, tolerance, derivation)
    changes = []
    old_path = path_of(folder, scene_name, model)
    if old_path.exists():
        old = read(old_path)
        changes = [s.describe() for s in shifts(old, new.t, new.samples, new.columns)]
        if scene_sha256(old.scene_text) != scene_sha256(scene.text):
            changes.insert(0, "the scene text changed")
    write(new, folder)
    return new, changes


@dataclass
class Shift:
    scene: str
    model: str
    column: str
    time: float
    size: float
    tolerance: float

    def describe(self) -> str:
        return (f"{self.scene} [{self.model}] {self.column}: moved by {self.size:.3g} at t = {self.time:.6g} "
                f"(tolerance {self.tolerance:.3g})")


def shifts(base: Baseline, t, samples, cols, all_columns: bool = True) -> list[Shift]:
    """Every column that moved beyond its tolerance (all columns that moved at all, for bless)."""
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


def regress(scene_name: str, model: str, folder=DEFAULT) -> tuple[list[Shift], bool]:
    """The columns of the scene as it is now that moved beyond their baseline's tolerance, and
    whether the scene's text is the one the baseline was made from."""
    path = path_of(folder, scene_name, model)
    if not path.exists():
        raise ResultError(path, f"no baseline; make one with: beamval bless {scene_name}")
    base = read(path)
    scene = load_scene(scene_name)
    t, x = compute(scene, model)
    return shifts(base, t, x, columns(scene), all_columns=False), scene_sha256(scene.text) == scene_sha256(base.scene_text)
