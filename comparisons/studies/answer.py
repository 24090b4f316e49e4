"""From a study's answer to a scene: the cheapest configuration meeting a target, and the scene
file that simulates with it."""
from __future__ import annotations

import math
import re

from ..metrics.registry import STUDY_METRICS, names
from ..quantities import split_acceptance_key
from ..scenes.reader import Scene, SceneError, parse_scene
from .design import Point


def parse_target(argument: str) -> tuple[str, str, float]:
    """A study's ``--target``: ("M_mid_1", "rms_rel", 0.01) for "M_mid_1.rms_rel=0.01".

    Parameters
    ----------
    argument : str
        QUANTITY.METRIC=VALUE as typed.

    Returns
    -------
    quantity : str
        The compared column.
    metric : str
        One of the metrics a study tabulates (``STUDY_METRICS``).
    limit : float
        The target, a finite number > 0.

    Raises
    ------
    SceneError
        Naming ``--target`` and the argument, when it is not of that form, the metric is not one
        a study tabulates, or the value is not a number > 0.
    """
    key, eq, value = argument.partition("=")
    try:
        quantity, metric = split_acceptance_key(key.strip())
        limit = float(value)
    except ValueError:
        raise SceneError("--target", argument, "write QUANTITY.METRIC=VALUE, such as M_mid_1.rms_rel=0.01") from None
    metrics = names(STUDY_METRICS)
    if not eq or metric not in metrics or not (math.isfinite(limit) and limit > 0):
        raise SceneError("--target", argument, f"the metric must be one a study tabulates ({', '.join(metrics)}) "
                                               "and the value a number > 0")
    return quantity, metric, limit


def toml_value(v) -> str:
    """An option's value as TOML writes it.

    Parameters
    ----------
    v : bool, int, float, str, tuple or list
        The value.

    Returns
    -------
    str
        true / false, a bracketed list, a quoted and escaped string, or the number's repr.
    """
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (tuple, list)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, str):
        return '"' + v.replace('\\', '\\\\').replace('"', '\\"') + '"'
    return repr(v)


def scene_with(scene: Scene, point: Point) -> str:
    """The scene's text with the point's options set in its model's table, checked by loading it.

    The other lines, comments included, stay as they were; each option set is marked "chosen by
    beamval study", and a table the scene lacks is added at its end.

    Parameters
    ----------
    scene : Scene
        The scene.
    point : Point
        The configuration: its model names the table ([modal], [fem], ...).

    Returns
    -------
    str
        The new scene text.

    Raises
    ------
    SceneError
        When the new text does not load (``parse_scene``).
    """
    lines = scene.text.splitlines()
    header = re.compile(r"^\s*\[\s*" + point.model + r"\s*\]\s*(#.*)?$")
    start = next((i for i, line in enumerate(lines) if header.match(line)), None)
    if start is None:
        lines += ["", f"[{point.model}]"]
        start = len(lines) - 1
    end = next((i for i in range(start + 1, len(lines)) if re.match(r"^\s*\[", lines[i])), len(lines))
    keys = dict(point.overrides)
    body = [line for line in lines[start + 1:end]
            if not any(re.match(rf"^\s*{re.escape(k)}\s*=", line) for k in keys)]
    while body and not body[-1].strip():
        body.pop()
    body += [f"{k} = {toml_value(v)}  # chosen by beamval study" for k, v in point.overrides] + [""]
    text = "\n".join(lines[:start + 1] + body + lines[end:]).rstrip("\n") + "\n"
    parse_scene(text, scene.path)
    return text
