"""What a warm ``beamval`` process spends besides solving: imports, kernel loading, writing.

    python benchmarks/bench_startup.py [--repeat N] [--scenes NAME ...] [--models modal fem] [--json FILE]

Run from a tree's root; every child process runs the tree this script sits in (PYTHONPATH).
For each scene and model, a first ``beamval run`` fills (or loads) the numba cache; then, best of
``--repeat`` fresh processes each (the machine is shared and noisy):

- import: of what ``beamval run`` imports (``comparisons.cli``, ``comparisons.runs.run`` and the
  model's ``simulate``, for the FE model ``write_xdmf`` too)
- scene_load: reading and checking the scene file
- kernels: the first call's overhead: a run of the scene for two output samples (a static scene
  whole) less the same run again in the same process (numba's start-up, the cached kernels'
  loading, anything else done once per process)
- build: the model's own set-up (modal ``model.build``, FE ``assembly.Model``), warm
- solve: then the whole scene's model call (in ``run_scene``) less the build
- write: ``run_scene`` less its model call (the result file, and for FE the XDMF export), split into
  the result file (``write_result``) and the rest
- process: the wall time of ``beamval run SCENE --model M --quiet --out TMP`` as a subprocess, and
  what it spends besides the solve (besides_solve): its wall time less the run's own (its result
  file's ``stats/wall_time``, which counts the first call's overhead), both of one process so that
  a slow spell of the machine during a long solve does not show as start-up, plus that overhead
  (kernels)

the floor beneath every figure: the whole process of a bare Python, of one importing numba, numpy
and h5py, and of one that then calls a single trivial cached kernel (numba's own start-up: its
compiler's registries, which import ``scipy.linalg`` for BLAS, and the cache's loading), the same
with scipy's Cython BLAS loaded first as every run loads it (``comparisons.runs.blas_preload``),
and that with scikit-fem imported too (the FE reference's floor), which no design that keeps
numba (and for the FE reference scikit-fem) can go under; then the same whole-process figure for ``beamval compare SCENE`` (both models, two worker
processes) and for one study point, ``beamval study SCENE --sweep modal.transverse_modes=3
--reference FE.h5 --no-store``, judged against the FE run of the scene at its own resolution
(the default study would first run the FE reference at reference resolution and once refined,
minutes each); its split is the point's own wall time (study.csv) and the rest. A benchmark that
prints figures, not a test.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parent.parent
SCENES = ("paper_single_epp", "paper_single_elastic", "paper_double_epp")
BEAMVAL = "import sys; from comparisons.cli import main; sys.exit(main())"

PHASES = r"""
import json, sys, time
from dataclasses import replace
scene_name, model, out = sys.argv[1], sys.argv[2], sys.argv[3]
t0 = time.perf_counter()
import comparisons.cli
from comparisons.runs import run as runner
if model == "modal":
    import modal_model
    modal_model.simulate
else:
    import fem_reference
    fem_reference.simulate, fem_reference.write_xdmf
t_import = time.perf_counter() - t0
from comparisons.scenes.reader import load_scene
t0 = time.perf_counter()
scene = load_scene(scene_name)
t_scene = time.perf_counter() - t0

spent = {"model": 0.0, "result": 0.0}
def timed(key, f):
    def call(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return f(*args, **kwargs)
        finally:
            spent[key] += time.perf_counter() - t0
    return call

# the scene for two output samples (a static scene whole), twice: the first call's overhead
short = scene if scene.analysis.static else replace(scene, duration=2 * scene.output_interval, picture_times=())
calls = []
for _ in range(2):
    t0 = time.perf_counter()
    runner.run_model(short, model)
    calls.append(time.perf_counter() - t0)
runner.run_model = timed("model", runner.run_model)
runner.write_result = timed("result", runner.write_result)
t0 = time.perf_counter()
runner.run_scene(scene, model, out=out, progress=False)
total = time.perf_counter() - t0

t0 = time.perf_counter()
if model == "modal":
    from comparisons.models.modal import modal_options, modal_system
    from modal_model.model import build
    build(modal_system(scene), modal_options(scene), tuple(sorted({0.5, *scene.probes})))
else:
    from comparisons.models.fem import fem_options_from, fem_system
    from fem_reference.assembly import Model
    Model(fem_system(scene), fem_options_from(scene.options_of("fem")))
t_build = time.perf_counter() - t0
print(json.dumps({"import": t_import, "scene_load": t_scene, "kernels": calls[0] - calls[1], "build": t_build,
                  "solve": spent["model"] - t_build, "write": total - spent["model"], "result_file": spent["result"],
                  "write_rest": total - spent["model"] - spent["result"]}))
"""


def child_env() -> dict:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def wall(cmd: list[str], cwd: Path, ok=(0,)) -> tuple[float, str]:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=child_env(), capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if proc.returncode not in ok:
        raise SystemExit(f"{' '.join(cmd[3:])} failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    return elapsed, proc.stdout


def beamval(*args: str) -> list[str]:
    return [sys.executable, "-c", BEAMVAL, *args]


def phases(scene: str, model: str, tmp: Path) -> dict:
    proc = subprocess.run([sys.executable, "-c", PHASES, scene, model, str(tmp / f"phases.{model}")], cwd=tmp,
                          env=child_env(), capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"phases of {scene} [{model}] failed:\n{proc.stderr[-3000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def best(rows: list[dict]) -> dict:
    return {k: min(r[k] for r in rows) for k in rows[0]}


def bench_run(scene: str, model: str, repeat: int, tmp: Path) -> dict:
    out = tmp / f"{scene.replace('/', '--')}.{model}.h5"
    run = beamval("run", scene, "--model", model, "--quiet", "--out", str(out))
    wall(run, tmp, ok=(0, 1))              # fills or loads the cache; a run that stops early exits 1
    figures = best([phases(scene, model, tmp) for _ in range(repeat)])
    processes = []
    for _ in range(repeat):
        elapsed, _ = wall(run, tmp, ok=(0, 1))
        with h5py.File(out, "r") as f:
            stats = f["stats"].attrs
            # a modal run is estimated first (modal_model.cost), and the estimate's first kernel calls pay
            # numba's start-up the run's own wall time then no longer counts: both are the run's own
            processes.append((elapsed, float(stats["wall_time"]) + float(stats.get("estimate_took", 0.0))))
    figures["process"] = min(p for p, _ in processes)
    figures["besides_solve"] = min(p - r for p, r in processes) + figures["kernels"]
    figures["result"] = str(out)
    return figures


FLOOR = {
    "python": "pass",
    "imports": "import numpy, numba, h5py",
    "one cached kernel": "import numpy, numba, h5py\n"
                         "@numba.njit(cache=True)\n"
                         "def one_more(x):\n"
                         "    return x + 1.0\n"
                         "one_more(1.0)\n",
    # what a run pays: comparisons.runs.blas_preload spares numba's import of scipy.linalg
    "one cached kernel, BLAS preloaded": "import numpy, numba, h5py\n"
                                         "from comparisons.runs.blas_preload import preload_cython_blas\n"
                                         "preload_cython_blas()\n"
                                         "@numba.njit(cache=True)\n"
                                         "def one_more(x):\n"
                                         "    return x + 1.0\n"
                                         "one_more(1.0)\n",
    # and what an FE run pays before any FE work: scikit-fem, which the reference is built on,
    # imports scipy.sparse and scipy.sparse.csgraph (and through it scipy.linalg)
    "the same, scikit-fem imported": "import numpy, numba, h5py\n"
                                     "from comparisons.runs.blas_preload import preload_cython_blas\n"
                                     "preload_cython_blas()\n"
                                     "import skfem\n"
                                     "@numba.njit(cache=True)\n"
                                     "def one_more(x):\n"
                                     "    return x + 1.0\n"
                                     "one_more(1.0)\n",
}


def bench_floor(repeat: int, tmp: Path) -> dict:
    """Best whole-process wall time of each FLOOR script, its cache (absolute) filled first."""
    floor_dir = tmp / "floor"
    floor_dir.mkdir(exist_ok=True)
    env = {**child_env(), "NUMBA_CACHE_DIR": str(floor_dir / "cache")}
    figures = {}
    for name, code in FLOOR.items():
        script = floor_dir / f"{name.replace(' ', '_')}.py"
        script.write_text(code)
        times = []
        for _ in range(repeat + 1):                 # the first fills the cache
            t0 = time.perf_counter()
            subprocess.run([sys.executable, str(script)], cwd=floor_dir, env=env, check=True)
            times.append(time.perf_counter() - t0)
        figures[name] = min(times[1:])
    return figures


def bench_compare(scene: str, repeat: int, tmp: Path) -> float:
    return min(wall(beamval("compare", scene, "--out", str(tmp / "compare"), "--quiet"), tmp, ok=(0, 1))[0]
               for _ in range(repeat))


def bench_study(scene: str, reference: str, repeat: int, tmp: Path) -> dict:
    rows = []
    for k in range(repeat):
        out = tmp / f"study{k}"
        elapsed, _ = wall(beamval("study", scene, "--sweep", "modal.transverse_modes=3", "--reference", reference,
                                  "--no-store", "--out", str(out), "--quiet"), tmp)
        with (out / "study.csv").open() as f:
            point = sum(float(r["wall_s"]) for r in csv.DictReader(f))
        rows.append({"process": elapsed, "point_wall": point, "rest": elapsed - point})
    return best(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scenes", nargs="+", default=list(SCENES))
    ap.add_argument("--models", nargs="+", default=["modal", "fem"], choices=["modal", "fem"])
    ap.add_argument("--compare-scene", default="paper_single_elastic", help="the scene of the compare and the study")
    ap.add_argument("--no-compare", action="store_true", help="only the runs")
    ap.add_argument("--json", default=str(ROOT / "results" / "bench_startup.json"))
    args = ap.parse_args(argv)
    report = {"tree": str(ROOT), "repeat": args.repeat, "floor": None, "runs": [], "compare": None, "study": None}
    cols = ("import", "scene_load", "kernels", "build", "solve", "write", "result_file", "process", "besides_solve")
    if os.environ.get("PYTHONDONTWRITEBYTECODE"):
        print("note: PYTHONDONTWRITEBYTECODE is set: every process compiles the package's sources anew")
    print(f"best of {args.repeat} fresh processes, s; besides_solve: process - the run's own wall time + kernels")
    print(f"{'scene':22s} {'model':5s} " + " ".join(f"{c:>13s}" for c in cols), flush=True)
    with tempfile.TemporaryDirectory(prefix="bench-startup-") as tmp:
        tmp = Path(tmp)
        report["floor"] = bench_floor(args.repeat, tmp)
        print("floor, whole process: " + ", ".join(f"{k} {v:.3f}" for k, v in report["floor"].items()), flush=True)
        fem_results = {}
        for scene in args.scenes:
            for model in args.models:
                f = bench_run(scene, model, args.repeat, tmp)
                if model == "fem":
                    fem_results[scene] = f["result"]
                report["runs"].append({"scene": scene, "model": model, **f})
                print(f"{scene:22s} {model:5s} " + " ".join(f"{f[c]:13.3f}" for c in cols), flush=True)
        if not args.no_compare:
            scene = args.compare_scene
            report["compare"] = {"scene": scene, "process": bench_compare(scene, args.repeat, tmp)}
            print(f"beamval compare {scene}: {report['compare']['process']:.2f} s (whole process, both models)",
                  flush=True)
            reference = fem_results.get(scene)
            if reference is None:
                reference = str(tmp / f"{scene}.fem.h5")
                wall(beamval("run", scene, "--model", "fem", "--quiet", "--out", reference), tmp)
            s = bench_study(scene, reference, args.repeat, tmp)
            report["study"] = {"scene": scene, **s}
            print(f"beamval study {scene} --sweep modal.transverse_modes=3 --reference FE.h5 --no-store: "
                  f"{s['process']:.2f} s (the point's own run {s['point_wall']:.2f} s, the rest {s['rest']:.2f} s)",
                  flush=True)
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
