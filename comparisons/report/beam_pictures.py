"""The report's beam pictures: both models' snapshots drawn alike (one magnification, one colour scale)."""
from __future__ import annotations

import numpy as np

from ..registry import title as model_title
from . import pictures
from ..registry import compared_pair

JUDGED, REFERENCE = compared_pair()      # the model judged, and its reference


def shapes_at(result, scene, k: int) -> list:
    """Every beam of a result's snapshot `k`, as the pictures draw it.

    Parameters
    ----------
    result : Result
        A result with snapshots (``comparisons.runs.snapshots`` layout).
    scene : Scene
        The scene it simulates: the beams' names and section sizes.
    k : int
        The snapshot's index in ``result.snapshots["t"]``.

    Returns
    -------
    list of pictures.BeamShape
        One per beam, in the scene's order, coloured by the largest |eps_p| of each section.
    """
    s = result.snapshots
    return [pictures.BeamShape(x_ref=s["x_ref"][b], position=s["position"][b][k], colour=s["eps_p"][b][k],
                               width=beam.width, height=beam.height, label=beam.name)
            for b, beam in enumerate(scene.beams)]


def pictures_of(cmp) -> list[tuple[bytes, str]]:
    """The beam pictures of a comparison: one per picture instant and model, the reference first.

    Every picture has the same deformation magnification and colour scale, so that the models
    can be compared by eye.

    Parameters
    ----------
    cmp : ComparedResults
        The comparison, with its scene and both results; a result without snapshots is left out.

    Returns
    -------
    list of (bytes, str)
        (PNG image, caption) in order of time; empty when neither result holds snapshots.
    """
    scene = cmp.scene
    runs = [(m, r) for m, r in ((REFERENCE, cmp.reference), (JUDGED, cmp.judged)) if r.snapshots is not None]
    if not runs:
        return []
    every = [(m, r, k) for m, r in runs for k in range(len(r.snapshots["t"]))]
    all_shapes = {(m, k): shapes_at(r, scene, k) for m, r, k in every}
    magnification = pictures.choose_magnification([s for shapes in all_shapes.values() for s in shapes])
    top = max(float(np.max(r.snapshots["eps_p"][b])) for _, r in runs for b in range(len(scene.beams)))
    colour_range = (0.0, top) if top > 0 else None
    out = []
    order = sorted(every, key=lambda e: (round(float(e[1].snapshots["t"][e[2]]), 9), e[0] != REFERENCE))
    for m, r, k in order:
        t = float(r.snapshots["t"][k])
        title = f"{model_title(m)}, t = {t:.3f} s"
        png = pictures.render_beams(all_shapes[(m, k)], magnification=magnification, title=title,
                                    colour_label="|eps_p|", colour_range=colour_range, size=(720, 450))
        out.append((png, f"{title}: deformation magnified {magnification:g} times, colour = largest |eps_p| "
                         f"of the section"))
    return out
