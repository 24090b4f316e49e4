"""Running a model on a scene and keeping what it computed, also when it fails."""
from __future__ import annotations

from pathlib import Path

from tqdm import tqdm

from .results import write_result
from .scene import Scene
from .to_modal import run_modal

MODELS = ("modal",)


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
        result = run_modal(scene, progress=report, **overrides)
    finally:
        bar.close()
    path = write_result(out or default_output(scene, model), model=model, scene=scene, t=result.t,
                        series=result.series, options=result.metadata["options"], stats=result.stats,
                        metadata=result.metadata, status=result.status, t_fail=result.t_fail)
    return path, result
