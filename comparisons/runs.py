"""Running a model on a scene and keeping what it computed, also when it fails."""
from __future__ import annotations

from pathlib import Path

from tqdm import tqdm

import json
from dataclasses import asdict, is_dataclass

from . import snapshots
from .results import write_result
from .scene import Scene
from .to_fem import fem_options, run_fem
from .to_modal import run_modal

MODELS = ("modal", "fem")
XDMF_FRAME_INTERVAL = 0.01        # s
RUNNERS = {"modal": run_modal, "fem": run_fem}


def default_output(scene: Scene, model: str) -> Path:
    return Path("results") / f"{scene.name}.{model}.h5"


def run_scene(scene: Scene, model: str, out=None, progress: bool = True, on_progress=None, **overrides):
    """Run one model on a scene and write its result file; returns (path, result).

    ``on_progress(t, t_end)``, if given, is called as the run advances (besides the progress bar)."""
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; available: {', '.join(MODELS)}")
    bar = tqdm(total=scene.duration, desc=f"{scene.name} [{model}]", unit="sim s", disable=not progress,
               bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}]")

    def report(t, t_end):
        bar.n = min(t, t_end)
        bar.refresh()
        if on_progress is not None:
            on_progress(t, t_end)

    try:
        result = RUNNERS[model](scene, progress=report, snapshot_times=scene.picture_times, **overrides)
    finally:
        bar.close()
    if model == "modal":
        options = result.metadata["options"]
    else:
        opts = fem_options(scene, **overrides)
        options = {k: v for k, v in asdict(opts).items()} if is_dataclass(opts) else dict(opts)
    series = dict(result.series)
    if model == "fem" and "W_ext" in getattr(result, "extra", {}):
        series["W_ext"] = result.extra["W_ext"]      # work of end loads and clamps: closes the energy balance
    shapes = (snapshots.from_modal(result) if model == "modal"
              else snapshots.from_fem(result, scene, scene.picture_times))
    stats = {k: (v if isinstance(v, (int, float, str, bool)) else json.dumps(v, default=str))
             for k, v in result.stats.items()}
    path = write_result(out or default_output(scene, model), model=model, scene=scene, t=result.t,
                        series=series, options=options, stats=stats,
                        metadata=result.metadata, status=result.status, t_fail=result.t_fail,
                        snapshots=shapes)
    if model == "fem" and getattr(result, "snapshots", None):
        from fem_reference import write_xdmf
        # frames 10 ms apart are plenty to watch in ParaView and cost a tenth of writing every sample
        stride = max(1, round(XDMF_FRAME_INTERVAL / scene.output_interval))
        write_xdmf(result, path.parent, path.stem + ".mesh", stride=stride)   # its own .h5 beside the result
    return path, result
