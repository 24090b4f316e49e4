"""Which configurations a study runs: ``--sweep KEY=V1,V2,...`` options and their product, or a
preset's sparse design; every point checked by the scene-loading rules before anything runs."""
from __future__ import annotations

import itertools
import tomllib
from dataclasses import dataclass

from .. import registry
from ..scenes.reader import Scene, SceneError, checked_options


@dataclass(frozen=True)
class Point:
    """One configuration: a model and its options over the scene's own (hashable: lists as tuples).

    Parameters
    ----------
    model : str
        The model's name.
    overrides : tuple
        Sorted (option, value) pairs over the scene's own options, lists as tuples.
    """
    model: str
    overrides: tuple                    # sorted (option, value) pairs

    @property
    def options(self) -> dict:
        """The overrides as a dict, option to value."""
        return dict(self.overrides)

    @property
    def label(self) -> str:
        """The point in words: "modal: transverse_modes = 6, grid = [40, 20]", or "modal: the scene's options"."""
        return f"{self.model}: " + (", ".join(f"{k} = {_text(v)}" for k, v in self.overrides) or "the scene's options")


def _text(v) -> str:
    return "[" + ", ".join(map(_text, v)) + "]" if isinstance(v, tuple) else str(v).lower() \
        if isinstance(v, bool) else str(v)


def _hashable(v):
    return tuple(_hashable(x) for x in v) if isinstance(v, list) else v


def parse_sweep(argument: str) -> tuple[str, str, list]:
    """One ``--sweep``: ("modal", "grid", [[20, 10], [40, 20]]) for "modal.grid=[20,10],[40,20]".

    The values are TOML values, separated by commas outside brackets.

    Parameters
    ----------
    argument : str
        MODEL.OPTION=V1,V2,... as typed.

    Returns
    -------
    model : str
        An installed model's name.
    option : str
        The option swept (checked later, against the scene).
    values : list
        Its values, as TOML reads them.

    Raises
    ------
    SceneError
        Naming ``--sweep`` and the argument, when it is not of that form, names no installed
        model, or its values are not TOML values or are none.
    """
    key, eq, values = argument.partition("=")
    model, dot, option = key.strip().partition(".")
    if not eq or not dot or model not in registry.names() or not option:
        raise SceneError("--sweep", argument, "write KEY=V1,V2,... with KEY a scene option path such as "
                                              "modal.transverse_modes or fem.elements_per_beam (a model among "
                                              f"{', '.join(registry.names())}, then one of its options)")
    try:
        parsed = tomllib.loads(f"v = [{values}]")["v"]
    except tomllib.TOMLDecodeError as e:
        raise SceneError("--sweep", argument, f"the values are not TOML values separated by commas ({e}); "
                                              "strings need quotes: modal.axial=\"dynamic\",\"quasi-static\"") from None
    if not parsed:
        raise SceneError("--sweep", argument, "give at least one value")
    return model, option, parsed


def sweep_points(scene: Scene, arguments: list[str]) -> list[Point]:
    """The product of the sweeps, per model, each point checked against the scene.

    A key's prefix says which model a point runs; a model with no sweep runs no point.

    Parameters
    ----------
    scene : Scene
        The scene.
    arguments : list of str
        The ``--sweep`` arguments (``parse_sweep``).

    Returns
    -------
    list of Point
        Model by model, the product of that model's sweeps in the order given.

    Raises
    ------
    SceneError
        When an argument is not a sweep, an option is swept twice for one model, or a point's
        options are not allowed for the scene.
    """
    by_model: dict[str, list[tuple[str, list]]] = {}
    for argument in arguments:
        model, option, values = parse_sweep(argument)
        by_model.setdefault(model, []).append((option, values))
    points = []
    for model, sweeps in by_model.items():
        names = [o for o, _ in sweeps]
        if len(set(names)) != len(names):
            raise SceneError("--sweep", model, f"an option is swept twice: {', '.join(names)}")
        for combo in itertools.product(*(v for _, v in sweeps)):
            points.append(point(scene, model, dict(zip(names, combo)), "--sweep"))
    return points


def point(scene: Scene, model: str, overrides: dict, origin: str) -> Point:
    """One configuration, its options checked by the model against the scene.

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name.
    overrides : dict
        Option values over the scene's own.
    origin : str
        What asked for them ("--sweep", "study <preset>"), which a refusal names.

    Returns
    -------
    Point
        The model and the overrides as checked, sorted and hashable.

    Raises
    ------
    SceneError
        When the model refuses the options for this scene (``checked_options``).
    """
    checked = checked_options(scene, model, overrides, f"{origin} {model} {overrides}")
    return Point(model, tuple(sorted((k, _hashable(checked[k])) for k in overrides)))


def presets() -> dict:
    """Every installed model's study presets: name -> (model, description, design of the scene).

    Returns
    -------
    dict
        Each preset's name to (model's name, description, design), the design a function of a
        scene giving a list of overrides; where two models name a preset alike, the first model's.
    """
    found = {}
    for model in registry.names():
        for name, (doc, design) in registry.get(model).study_presets().items():
            found.setdefault(name, (model, doc, design))
    return found


def preset_points(name: str, scene: Scene) -> list[Point]:
    """The points of a preset, each checked against the scene.

    A design point the scene's other options exclude (say, DOPRI5 and rigid axial modes) is left
    out, and a preset the scene excludes whole is refused with the first point's reason.

    Parameters
    ----------
    name : str
        The preset's name (``presets``).
    scene : Scene
        The scene.

    Returns
    -------
    list of Point
        The design's points that the scene allows, each once, in the design's order.

    Raises
    ------
    KeyError
        When no installed model has a preset of that name.
    SceneError
        When the scene allows none of its points.
    """
    model, _, design = presets()[name]
    points, refused = [], []
    for overrides in design(scene):
        try:
            points.append(point(scene, model, overrides, f"study {name}"))
        except SceneError as e:
            refused.append(e)
    if refused and not points:
        raise refused[0]
    return list(dict.fromkeys(points))
