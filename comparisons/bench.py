"""Wall seconds per simulated second of the paper's scenes: a benchmark that prints figures, not a test."""
from __future__ import annotations

import json
import time
from pathlib import Path

from .scene import load_scene
from .to_modal import run_modal

PAPER_SCENES = ("paper_single_elastic", "paper_single_epp", "paper_double_elastic", "paper_double_epp")
CHEAPEST_MODAL = {"axial": "quasi-static", "rtol": 1e-6, "atol": 1e-8}
# RK4 is cheaper where dynamic axial modes hold the step at the stability limit, DOPRI5 where accuracy does
MODAL_INTEGRATORS = ("dopri5", "rk4")


def scenes_dir() -> Path:
    return Path(__file__).resolve().parent.parent / "scenes"


def bench_modal(scene_names=PAPER_SCENES, duration=None, repeat=1, integrators=MODAL_INTEGRATORS) -> list[dict]:
    """Each scene with its own options and with the cheapest ones, under each explicit integrator."""
    from dataclasses import replace
    rows = []
    for name in scene_names:
        scene = load_scene(scenes_dir() / f"{name}.toml")
        if duration:
            scene = replace(scene, duration=duration)
        for label, options in (("paper options", {}), ("cheapest options", CHEAPEST_MODAL)):
            for integrator in integrators:
                overrides = {**options, "integrator": integrator}
                warm = replace(scene, duration=min(scene.duration, 10 * scene.output_interval))
                run_modal(warm, **overrides)                    # compile outside the timing
                best = None
                for _ in range(repeat):
                    t0 = time.perf_counter()
                    res = run_modal(scene, **overrides)
                    wall = time.perf_counter() - t0
                    best = wall if best is None else min(best, wall)
                rows.append({"scene": name, "options": label, "integrator": integrator, "overrides": overrides,
                             "simulated_s": scene.duration, "wall_s": best, "wall_per_simulated_s": best / scene.duration,
                             "steps": res.stats["steps"], "rejected_steps": res.stats["rejected_steps"],
                             "rhs_evaluations": res.stats["rhs_evaluations"], "status": res.status})
    return rows


def print_table(rows) -> None:
    print(f"{'scene':24s} {'options':18s} {'integrator':10s} {'wall/sim s':>11s} {'steps':>8s} {'rejected':>8s} "
          f"{'rhs':>9s}")
    for r in rows:
        print(f"{r['scene']:24s} {r['options']:18s} {r['integrator']:10s} {r['wall_per_simulated_s']:11.3f} "
              f"{r['steps']:8d} {r['rejected_steps']:8d} {r['rhs_evaluations']:9d}")


def write_json(rows, path) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(rows, indent=2))
