"""How soon a run of a never-run system shape starts integrating, in a new process, once the cache is warm.

    python benchmarks/bench_start.py [--repeat N]

For each model, one short run fills (or loads) the numba cache; then each timed run starts a new
Python process on a system of a shape not run before (mode counts, grid, probes, element and fibre
counts, and a 3-beam chain) and reports the wall time from the process's launch to its first
progress callback, which comes after the first integration chunk. A benchmark that prints figures,
not a test.
"""
from __future__ import annotations

import argparse
import json
import random
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

CHILD = r"""
import json, sys, time
spec = json.loads(sys.argv[1])
started = {}
def progress(t, t_end):
    started.setdefault("first_progress", time.time())
if spec["model"] == "modal":
    from modal_model import Beam, Hinge, ModalOptions, Pin, System, simulate
    beam = Beam(1.0, 0.004, 0.004, 2.1e11, 7800.0, yield_stress=5e6)
    joints = (Pin(0),) + tuple(Hinge(i, i + 1) for i in range(spec["beams"] - 1))
    system = System(beams=(beam,) * spec["beams"], joints=joints)
    options = ModalOptions(integrator="rk4", axial_modes=spec["axial"], transverse_modes=spec["transverse"],
                           grid=tuple(spec["grid"]))
    result = simulate(system, spec["duration"], 1e-3, options, probes=tuple(spec["probes"]), progress=progress)
else:
    import fem_reference as fe
    beam = fe.Beam(1.0, 0.004, 0.004, 2.1e11, 7800.0, yield_stress=5e6)
    joints = [fe.Pin(0)] + [fe.Hinge(i, i + 1) for i in range(spec["beams"] - 1)]
    system = fe.System(beams=[beam] * spec["beams"], joints=joints)
    options = fe.FEOptions(elements_per_beam=spec["elements"], fibre_layers=spec["fibres"], dt=1e-4,
                           keep_snapshots=False)
    result = fe.simulate(system, spec["duration"], 1e-3, options, probes=tuple(spec["probes"]), progress=progress)
print(json.dumps({"first_progress": started.get("first_progress"), "status": result.status}))
"""


def run(spec: dict) -> float:
    launched = time.time()
    proc = subprocess.run([sys.executable, "-c", CHILD, json.dumps(spec)], cwd=ROOT, capture_output=True, text=True,
                          env={"PATH": "/usr/bin:/bin", "OPENBLAS_NUM_THREADS": "1", "HOME": str(Path.home())})
    if proc.returncode != 0:
        raise SystemExit(proc.stderr[-2000:])
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    return out["first_progress"] - launched


def new_shape(model: str, rng: random.Random) -> dict:
    probes = sorted({0.5, round(rng.uniform(0.05, 0.95), 3)})
    if model == "modal":
        return {"model": model, "beams": rng.choice([1, 2, 3]), "axial": rng.randint(1, 5),
                "transverse": rng.randint(1, 12), "grid": [rng.randint(4, 60), rng.randint(2, 30)],
                "probes": probes, "duration": 0.05}
    return {"model": model, "beams": rng.choice([1, 2, 3]), "elements": rng.randint(5, 45),
            "fibres": 2 * rng.randint(2, 15), "probes": probes, "duration": 0.01}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    rng = random.Random(time.time_ns())
    for model in ("modal", "fem"):
        warm = run(new_shape(model, rng))
        print(f"{model}: a first run, which fills the cache if it is cold: {warm:.2f} s from launch to integrating",
              flush=True)
        for _ in range(args.repeat):
            spec = new_shape(model, rng)
            shape = {k: v for k, v in spec.items() if k not in ("model", "duration")}
            print(f"{model}: new shape {shape}: {run(spec):.2f} s from launch to integrating", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
