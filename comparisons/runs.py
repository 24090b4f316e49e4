"""Running a model on a scene and keeping what it computed, also when it fails."""
from __future__ import annotations

from pathlib import Path

from tqdm import tqdm

import json
from dataclasses import asdict, is_dataclass

from .results import write_result
from .scene import Scene
from .to_fem import fem_options, run_fem
from .to_modal import run_modal

MODELS = ("modal", "fem")
RUNNERS = {"modal": run_modal, "fem": run_fem}


def default_output(scene: Scene, model: str) -> Path:
    return Path("results") / f"{scene.name}.{model}.h5"


def run_scene(scene: Scene, model: str, out=None, progress: bool = True, **overrides):
    """Run one model on a scene and write its result file; returns (path, result)."""
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; available: {', '.join(MODELS)}")
    bar = tqdm(total=scene.duration, desc=f"{scene.name} [{model}]", unit="sim s", disable=not progress,
               bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}]")

    def report(t, t_end):
        bar.n = min(t, t_end)
        bar.refresh()

    try:
        result = RUNNERS[model](scene, progress=report, **overrides)
    finally:
        bar.close()
    if model == "modal":
        options = result.metadata["options"]
    else:
        opts = fem_options(scene, **overrides)
        options = {k: v for k, v in asdict(opts).items()} if is_dataclass(opts) else dict(opts)
    stats = {k: (v if isinstance(v, (int, float, str, bool)) else json.dumps(v, default=str))
             for k, v in result.stats.items()}
    path = write_result(out or default_output(scene, model), model=model, scene=scene, t=result.t,
                        series=result.series, options=options, stats=stats,
                        metadata=result.metadata, status=result.status, t_fail=result.t_fail)
    if model == "fem" and getattr(result, "snapshots", None):
        from fem_reference import write_xdmf
        write_xdmf(result, path.parent, path.stem + ".mesh")     # its own .h5 beside the result file
    return path, result
