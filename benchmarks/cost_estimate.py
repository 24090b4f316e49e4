"""The modal model's cost estimate against the measured run: steps, wall time and their ratios.

Each configuration runs in a process of its own, as ``beamval run`` runs it: the scene (its
duration shortened where a full run would take long), the estimate (modal_model.cost), then
the run, whose result keeps both figures (``estimated_wall_time`` beside ``wall_time``). The
estimate aims at a factor of 3 of the measured wall time.

    .venv/bin/python benchmarks/cost_estimate.py            # every configuration, a few minutes
    .venv/bin/python benchmarks/cost_estimate.py --only radau --json results/cost_estimate.json

A figure, not a test: the machine's load moves the measured times (two shared cores).
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# (label, scene, simulated seconds, options over the scene's [modal] table)
CONFIGURATIONS = [
    ("paper single elastic", "paper_single_elastic", 2.0, {}),
    ("paper single elasto-plastic", "paper_single_epp", 2.0, {}),
    ("paper double elastic", "paper_double_elastic", 2.0, {}),
    ("paper double elasto-plastic", "paper_double_epp", 2.0, {}),
    ("axial_modes = 40, RK4", "paper_single_elastic", 2e-3, {"axial_modes": 40}),
    ("axial_modes = 40, RK4, elasto-plastic", "paper_single_epp", 2e-3, {"axial_modes": 40}),
    ("axial_modes = 40, DOPRI5", "paper_single_elastic", 2e-3, {"axial_modes": 40, "integrator": "dopri5"}),
    ("axial_modes = 40, Radau", "paper_single_elastic", 2e-3, {"axial_modes": 40, "integrator": "radau"}),
    ("transverse_modes = 30", "paper_single_elastic", 0.05, {"transverse_modes": 30}),
    ("transverse_modes = 40", "paper_single_elastic", 0.05, {"transverse_modes": 40}),
    ("transverse_modes = 40, quasi-static axial, DOPRI5", "paper_single_elastic", 0.02,
     {"transverse_modes": 40, "axial": "quasi-static", "integrator": "dopri5"}),
    # the scene's grid has 20 cell columns: 30 transverse modes need more than 30 (model.too_few_columns)
    ("transverse_modes = 30, quadrature_points = 1000, grid [40, 10], elasto-plastic", "paper_single_epp", 0.02,
     {"transverse_modes": 30, "quadrature_points": 1000, "grid": [40, 10]}),
    ("quadrature_points = 1000, stiffening full", "paper_single_epp", 0.05,
     {"quadrature_points": 1000, "stiffening": "full"}),
    ("grid [400, 400]", "paper_single_epp", 0.05, {"grid": [400, 400]}),
    ("grid [400, 400], double", "paper_double_epp", 0.02, {"grid": [400, 400]}),
    ("DOPRI5", "paper_single_elastic", 0.5, {"integrator": "dopri5"}),
    ("DOPRI5, elasto-plastic, uniform atol", "paper_single_epp", 0.5,
     {"integrator": "dopri5", "velocity_atol": "uniform"}),
    ("RK4, elasto-plastic, uniform atol", "paper_single_epp", 0.5, {"velocity_atol": "uniform"}),
    ("Radau", "paper_single_elastic", 0.2, {"integrator": "radau"}),
    ("Radau, elasto-plastic", "paper_single_epp", 0.2, {"integrator": "radau"}),
    ("Radau, double elasto-plastic", "paper_double_epp", 0.1, {"integrator": "radau"}),
    ("quasi-static axial, DOPRI5", "paper_single_elastic", 2.0, {"axial": "quasi-static", "integrator": "dopri5"}),
    ("quasi-static axial, DOPRI5, double elasto-plastic", "paper_double_epp", 2.0,
     {"axial": "quasi-static", "integrator": "dopri5", "velocity_atol": "uniform"}),
    ("fixed steps: rtol = 1, max_step = 1e-5", "paper_single_elastic", 0.05, {"rtol": 1.0, "max_step": 1e-5}),
    ("chain of 5", "hard/chain_5", 1.0, {}),
    ("Kane spin-up (cantilever modes)", "hard/kane_spin_up_4", 20.0, {}),
    ("10 + 10 modes, grid [80, 40]", "hard/single_epp_many_modes", 0.5, {}),
]

ONE = r"""
import json, sys
from dataclasses import replace
from comparisons.runs.run import run_scene
from comparisons.scenes.reader import load_scene
name, duration, options, out = sys.argv[1], float(sys.argv[2]), json.loads(sys.argv[3]), sys.argv[4]
scene = load_scene(name)
scene = replace(scene, duration=duration, picture_times=tuple(t for t in scene.picture_times if t <= duration))
_, res = run_scene(scene, "modal", out=out, progress=False, **options)
print(json.dumps({k: res.stats[k] for k in ("wall_time", "steps", "rejected_steps", "rhs_evaluations",
                  "estimated_wall_time", "estimated_steps", "estimated_rhs_evaluations", "estimate_limited_by",
                  "estimate_took")} | {"status": res.status}))
"""


def measure(scene: str, duration: float, options: dict) -> dict:
    with tempfile.TemporaryDirectory() as folder:
        done = subprocess.run([sys.executable, "-c", ONE, scene, repr(duration), json.dumps(options),
                               str(Path(folder) / "run.modal.h5")], cwd=ROOT, capture_output=True, text=True)
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit {done.returncode}"}
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--only", help="configurations whose label contains this text")
    p.add_argument("--json", help="also write the rows here")
    args = p.parse_args(argv)
    rows = []
    head = (f"{'configuration':58s} {'sim s':>6s} {'steps est':>10s} {'measured':>9s} {'wall est':>9s} "
            f"{'measured':>9s} {'ratio':>6s}  limited by")
    print(head)
    print("-" * len(head))
    for label, scene, duration, options in CONFIGURATIONS:
        if args.only and args.only.lower() not in label.lower():
            continue
        m = measure(scene, duration, options)
        row = {"configuration": label, "scene": scene, "duration": duration, "options": options, **m}
        rows.append(row)
        if "error" in m:
            print(f"{label:58s} {duration:6g}  failed: {m['error']}")
            continue
        ratio = m["estimated_wall_time"] / m["wall_time"]
        row["ratio"] = ratio
        print(f"{label:58s} {duration:6g} {m['estimated_steps']:10d} {m['steps']:9d} {m['estimated_wall_time']:8.3g}s "
              f"{m['wall_time']:8.3g}s {ratio:6.2f}  {m['estimate_limited_by']}"
              + ("" if m["status"] == "ok" else f"  [run: {m['status']}]"), flush=True)
    ratios = [r["ratio"] for r in rows if "ratio" in r]
    if ratios:
        print(f"\nestimate / measured wall time: {min(ratios):.2f} to {max(ratios):.2f} over {len(ratios)} "
              f"configurations; {sum(1 / 3 <= r <= 3 for r in ratios)} within a factor of 3")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(rows, indent=1))
        print(f"written {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
