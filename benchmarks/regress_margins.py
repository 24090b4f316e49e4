"""``beamval regress`` under each perturbation of what differs between machines: every baselined
scene and model must still pass, and the smallest margin (tolerance over movement) is printed.

Each perturbation runs in a process of its own with its environment (OpenBLAS core types and thread
count, numba for a generic CPU, numpy without SIMD dispatch) or with the initial state nudged by
round-off, exactly as ``beamval bless`` measured them. A margin of 10 is the safety factor: a
perturbation that set a tolerance moves its quantity by a tenth of it here; a quantity set by the
floor shows a larger margin.

    python benchmarks/regress_margins.py [--baselines DIR]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

from comparisons.runs import baselines

CHECK = r"""
import json, sys
from pathlib import Path
from comparisons.runs import baselines
from comparisons.scenes.reader import load_scene
folder, nudge = sys.argv[1], sys.argv[2] == "1"
out = []
for path in sorted(Path(folder).glob("*.h5")):
    name, model = baselines.scene_of(path), baselines.model_of(path)
    scene = load_scene(name)
    c = baselines.regress(name, model, folder, scene=baselines.nudged(scene) if nudge else None)
    out.append([baselines.key_of(name), model, c.passed, c.margin, [s.describe() for s in c.shifts]])
print(json.dumps(out))
"""


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--baselines", default=str(baselines.DEFAULT))
    args = p.parse_args(argv)
    failed = 0
    print(f"{'perturbation':28s} {'runs':>4s} {'passed':>6s} {'smallest margin':>16s}  where   (wall s)")
    for pert in [baselines.Perturbation("as built", {})] + baselines.perturbations():
        env = baselines.environment(pert)
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-c", CHECK, args.baselines, "1" if pert.nudge else "0"],
                              env=env, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            print(f"{pert.name:28s} failed to run: {proc.stderr.strip().splitlines()[-1:]}")
            failed += 1
            continue
        rows = json.loads(proc.stdout.strip().splitlines()[-1])
        passed = sum(r[2] for r in rows)
        worst = min(rows, key=lambda r: r[3])
        print(f"{pert.name:28s} {len(rows):4d} {passed:6d} {worst[3]:16.3g}  {worst[0]} [{worst[1]}]  ({wall:.0f})")
        for r in rows:
            for shift in r[4]:
                print(f"    {shift}")
        failed += passed != len(rows)
    print("every perturbation passes" if not failed else f"{failed} perturbation(s) with failures")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
