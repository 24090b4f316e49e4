"""The models the suite can run, found through the ``beamval.models`` entry-point group.

A package adds a model by declaring, in its own ``pyproject.toml``::

    [project.entry-points."beamval.models"]
    mymodel = "my_package.beamval_adapter:MODEL"

where ``MODEL`` follows ``comparisons.models.protocol.Model``. The suite's own three (``modal``,
``fem`` and ``rigid``) are declared the same way. Loading a model imports its adapter only:
the registry lists names without importing anything.
"""
from __future__ import annotations

from functools import lru_cache
from importlib import import_module

GROUP = "beamval.models"
# the suite's own, as its pyproject.toml declares them: also found in a source tree that was not
# installed (no entry points), and not shadowed by another package's model of the same name
OWN = {"modal": "comparisons.models.modal:MODEL", "fem": "comparisons.models.fem:MODEL",
       "rigid": "comparisons.models.rigid:MODEL"}
DEFAULT_MODEL = "modal"          # what ``beamval run`` runs unless told otherwise
DEFAULT_REFERENCE = "fem"        # what ``beamval compare`` judges against unless told otherwise
DEFAULT_COMPARED = "modal"       # what ``beamval compare`` judges unless given results


class OptionProblem(ValueError):
    """An option value a model does not accept, with what is allowed.

    Raised by a model's adapter (``models.protocol``); the harness names the scene's file and
    section with it.

    Parameters
    ----------
    key : str
        The option's name, without its section.
    message : str
        What is wrong with the value and what is allowed.
    """

    def __init__(self, key: str, message: str):
        super().__init__(f"{key}: {message}")
        self.key, self.message = key, message


class UnknownModel(KeyError):
    """A model name that no installed package declares.

    Parameters
    ----------
    name : str
        The name asked for; the message lists the installed models.
    """

    def __init__(self, name: str):
        super().__init__(name)
        self.name = name

    def __str__(self) -> str:
        return f"unknown model {self.name!r}; installed: {', '.join(names())}"


@lru_cache(maxsize=None)
def _declared() -> dict:
    """name -> "module:attribute" of every model: the suite's own, then the installed packages'.
    Reading the installed packages' metadata takes a tenth of a second: done only when a name
    outside the suite's own is asked for, or the whole list."""
    from importlib.metadata import entry_points
    found = dict(OWN)
    for ep in entry_points(group=GROUP):
        found.setdefault(ep.name, ep.value)       # the first distribution that declares a name keeps it
    return found


def is_model(name: str) -> bool:
    """Whether some installed package (the suite among them) declares a model of this name.

    Parameters
    ----------
    name : str
        A model's name, as scene files and the command line give it.

    Returns
    -------
    bool
        True when the name is the suite's own or an entry point of the ``beamval.models`` group.
    """
    return name in OWN or name in _declared()


def names() -> tuple[str, ...]:
    """The installed models' names: the suite's own first, then the others sorted.

    Returns
    -------
    tuple of str
        Every model's name.
    """
    own = list(OWN)
    return tuple(own + sorted(set(_declared()) - set(own)))


@lru_cache(maxsize=None)
def get(name: str):
    """The model declared as ``name``, its adapter imported now (once per name).

    Parameters
    ----------
    name : str
        A model's name.

    Returns
    -------
    Model
        The adapter's model object (``comparisons.models.protocol.Model``).

    Raises
    ------
    UnknownModel
        When no installed package declares the name.
    TypeError
        When the entry point gives a model of another name.
    """
    value = OWN.get(name) or _declared().get(name)
    if value is None:
        raise UnknownModel(name)
    module, _, attribute = value.partition(":")
    model = getattr(import_module(module), attribute)
    if getattr(model, "name", None) != name:
        raise TypeError(f"entry point {name!r} ({value}) gives a model named {getattr(model, 'name', None)!r}")
    return model


BESIDE = ("rigid",)              # shown beside the compared pair on every page: what flexibility changes


def title(name: str) -> str:
    """How pages name a model ("FE reference"); an imported result goes by its own name.

    Parameters
    ----------
    name : str
        A model's name, or the name an imported result was given.

    Returns
    -------
    str
        The model's title, or `name` itself when no model has it.
    """
    return get(name).title if is_model(name) else name


def compared_pair() -> tuple[str, str]:
    """The models a scene's page and ``compare`` put side by side by default.

    Returns
    -------
    judged : str
        The name of the model judged (``DEFAULT_COMPARED``).
    reference : str
        The name of its reference (``DEFAULT_REFERENCE``).
    """
    return DEFAULT_COMPARED, DEFAULT_REFERENCE
