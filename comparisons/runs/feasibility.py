"""Whether this machine can hold a run: checked where runs start, since it depends on the host
(a scene file that one machine refuses may run on another)."""
from __future__ import annotations

import os

from .. import registry
from ..scenes.reader import Scene, SceneError

MEMORY_SHARE = 0.5          # of the machine's memory, what a run may count on
COPIES_IN_MEMORY = 3        # of its samples, what a run holds at once while it computes and writes


def memory_needed(scene: Scene, model: str, overrides: dict) -> float:
    """Bytes a run holds at its peak: every sample's numbers, a few times over.

    Parameters
    ----------
    scene : Scene
        The scene to run: its duration and output interval give the samples (one for statics).
    model : str
        The model's name in the registry; it says how many values a sample holds.
    overrides : dict
        Option values that replace the scene's own for that model.

    Returns
    -------
    float
        ``COPIES_IN_MEMORY`` x 8 bytes x (samples + 1) x values per sample.
    """
    samples = 1 if scene.analysis.static else round(scene.duration / scene.output_interval)
    values = registry.get(model).values_per_sample(scene, {**scene.options_of(model), **overrides})
    return COPIES_IN_MEMORY * 8.0 * (samples + 1) * values


def refuse_if_too_big(scene: Scene, model: str, overrides: dict) -> None:
    """Refuse a run this machine cannot hold: more than ``MEMORY_SHARE`` of its memory.

    Parameters
    ----------
    scene : Scene
        The scene to run.
    model : str
        The model's name in the registry.
    overrides : dict
        Option values that replace the scene's own for that model.

    Raises
    ------
    SceneError
        Naming the scene's file and ``scene.output_interval``, the memory needed and the
        machine's, and what to change (the model's own advice among it).
    """
    needed = memory_needed(scene, model, overrides)
    available = MEMORY_SHARE * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    if needed > available:
        advice = registry.get(model).memory_advice
        raise SceneError(scene.path, "scene.output_interval",
                         f"the {model} run's samples would need about {needed / 2**30:.3g} GiB while it computes, "
                         f"more than {MEMORY_SHARE:.0%} of this machine's {available / MEMORY_SHARE / 2**30:.3g} GiB; "
                         f"raise output_interval or shorten scene.duration" + (f", or {advice}" if advice else ""))
