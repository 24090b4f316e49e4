"""Whether result files were computed from the scene they are about to be compared on.

A result records the sha256 of its scene text, its model, the analysis, the scene's duration
and whether it ran to the end (comparisons/results.py). A comparison of results from another
or an edited scene, of swapped models, of one file as both models or of a run cut short while
calling itself complete would look like a finding about the models; it is refused unless
forced, and when forced the reasons are returned to be shown with the output.
"""
from __future__ import annotations

import os
import sys

from .. import registry
from .results import Result, ResultError, read_result, scene_sha256

FIX = "Re-run the model on this scene, or pass --force to use the files anyway"


def mismatches(result: Result, scene, model: str) -> list[str]:
    """Why ``result`` is not the ``model`` run of ``scene``: one sentence per reason, naming the file.

    Parameters
    ----------
    result : Result
        A result file, read.
    scene : comparisons.scenes.reader.Scene
        The scene it must be a run of.
    model : str
        The model it must hold.

    Returns
    -------
    list of str
        Empty when it matches. Otherwise: computed from another or an edited scene (its text's
        sha256 differs), another model, another analysis, or a run that ends before the scene's
        duration with status ok.
    """
    reasons = []
    analysis = scene.analysis.type
    expected = scene_sha256(scene.text)
    if result.scene_sha256 != expected:
        reasons.append(f"{result.path} was computed from another scene or an edited one (scene "
                       f"{result.attrs.get('scene', '?')!r}, text sha256 {result.scene_sha256[:12]}; "
                       f"{scene.path} has {expected[:12]})")
    if result.model != model:
        reasons.append(f"{result.path} holds a {result.model} result but is given as the {model} result")
    if result.analysis != analysis:
        reasons.append(f"{result.path} is a {result.analysis} analysis, not the {analysis} one asked for")
    # a failed or interrupted run says so in its status and is compared up to its end
    if result.status == "ok" and result.t_end < scene.duration - 0.5 * scene.output_interval:
        where, end = ((f"step fraction {result.t_end:.6g}", "1") if analysis == "static" else
                      (f"t = {result.t_end:.6g} s", f"{scene.duration:.6g} s"))
        reasons.append(f"{result.path} ends at {where} with status ok, but the scene runs to {end} (a shorter run)")
    return reasons


def _settle(scene, reasons: list[str], force: bool) -> list[str]:
    if reasons and not force:
        raise ResultError(scene.path, "results do not match this scene: " + "; ".join(reasons) + f". {FIX}")
    return reasons


def check_against_scene(result: Result, scene, model: str, force: bool = False) -> list[str]:
    """Refuse a result that is not the ``model`` run of ``scene``; with ``force``, return the reasons.

    Parameters
    ----------
    result : Result
        A result file, read.
    scene : comparisons.scenes.reader.Scene
        The scene it must be a run of.
    model : str
        The model it must hold.
    force : bool, optional
        Return the reasons (``mismatches``) as warnings instead of refusing.

    Returns
    -------
    list of str
        The reasons it does not match; empty when it does (and always, unless ``force``).

    Raises
    ------
    ResultError
        Without ``force``, when it does not match: naming the scene, the reasons and the fix.
    """
    return _settle(scene, mismatches(result, scene, model), force)


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)


def check_results(scene, named: dict, force: bool = False) -> list[str]:
    """Check every result given under a name against the scene, and refuse one file given under two names.

    Parameters
    ----------
    scene : comparisons.scenes.reader.Scene
        The scene they must be runs of.
    named : dict
        Each result (``Result``) by the model it must hold (a model's name, or an imported one's).
    force : bool, optional
        Return the reasons as warnings instead of refusing.

    Returns
    -------
    list of str
        The reasons, each once; empty when all match (and always, unless ``force``).

    Raises
    ------
    ResultError
        Without ``force``, when a result does not match (``mismatches``) or one file is given
        under two names.
    """
    reasons = []
    items = list(named.items())
    for i, (name, result) in enumerate(items):
        for other, earlier in items[:i]:
            if _same_file(result.path, earlier.path):
                reasons.append(f"{result.path} is given as both the {other} and the {name} result")
        reasons += mismatches(result, scene, name)
    return _settle(scene, list(dict.fromkeys(reasons)), force)


def read_pair(scene, judged_path, reference_path, force: bool = False, warn: bool = True,
              names: tuple[str, str] | None = None) -> tuple[Result, Result]:
    """The judged result and its reference, read and checked against the scene.

    Parameters
    ----------
    scene : comparisons.scenes.reader.Scene
        The scene both results must be runs of.
    judged_path, reference_path : str or path
        The two result files.
    force : bool
        Return the reasons a result does not match instead of refusing it.
    warn : bool
        Print the forced reasons to stderr as warnings.
    names : (str, str), optional
        The models the two results must hold; the registry's compared pair unless given.

    Returns
    -------
    (Result, Result)
        The judged result and the reference.

    Raises
    ------
    ResultError
        When a file cannot be read as a result, or, without ``force``, does not match (``check_results``).
    """
    judged_name, reference_name = names or registry.compared_pair()
    judged, reference = read_result(judged_path), read_result(reference_path)
    for w in check_results(scene, {judged_name: judged, reference_name: reference}, force):
        if warn:
            print(f"warning: {w}", file=sys.stderr)
    return judged, reference
