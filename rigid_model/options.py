"""The rigid model's options, validated and documented in one place.

Rigid bars have nothing to resolve: the options are the integrator and its tolerances.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any


class OptionError(ValueError):
    """An option has a value the model does not accept; ``key`` names the option.

    Parameters
    ----------
    key : str
        The option's name.
    message : str
        What is wrong with the value and what is allowed.
    """

    def __init__(self, key: str, message: str):
        super().__init__(f"{key}: {message}")
        self.key = key
        self.message = message


@dataclass(frozen=True)
class OptionSpec:
    """One option: its default, its meaning, and what it may be.

    Parameters
    ----------
    default : object
        The value when none is given.
    doc : str
        What the option sets, with its unit.
    choices : tuple of str, optional
        The values allowed, for an option that is a choice; empty for a number.
    minimum : float or None, optional
        A number's exclusive lower bound; None for none.
    maximum : float or None, optional
        A number's inclusive upper bound; None for none.
    """
    default: Any
    doc: str
    choices: tuple = ()
    minimum: float | None = None            # exclusive
    maximum: float | None = None            # inclusive


SPECS: dict[str, OptionSpec] = {
    "integrator": OptionSpec(
        "DOP853", "scipy.integrate's method: explicit Runge-Kutta 8(5,3) (DOP853) or 5(4) (RK45), or implicit "
        "Radau IIA of order 5 (Radau, with a finite-difference Jacobian)", ("DOP853", "RK45", "Radau")),
    "rtol": OptionSpec(1e-10, "relative error tolerance of the integrator", minimum=0.0, maximum=1.0),
    "atol": OptionSpec(1e-12, "absolute error tolerance of the integrator (rad, rad/s)", minimum=0.0, maximum=1.0),
}


def validate_option(key: str, value):
    """The value in canonical form, or OptionError naming the key and what is allowed.

    Parameters
    ----------
    key : str
        An option's name (a key of ``SPECS``).
    value : object
        The value given.

    Returns
    -------
    str or float
        The value (a number as a float).

    Raises
    ------
    OptionError
        An unknown key, or a value it does not allow.
    """
    if key not in SPECS:
        raise OptionError(key, f"unknown option; known options are {', '.join(sorted(SPECS))}")
    spec = SPECS[key]
    if spec.choices:
        if not isinstance(value, str) or value not in spec.choices:
            raise OptionError(key, f"{value!r} is not allowed; choose one of {', '.join(map(repr, spec.choices))}")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise OptionError(key, f"{value!r} must be a finite number")
    value = float(value)
    if spec.minimum is not None and value <= spec.minimum:
        raise OptionError(key, f"{value!r} must be > {spec.minimum:g}")
    if spec.maximum is not None and value > spec.maximum:
        raise OptionError(key, f"{value!r} must be <= {spec.maximum:g}")
    return value


@dataclass(frozen=True)
class RigidOptions:
    """The integrator and its tolerances; every field is checked by ``validate_option``.

    Parameters
    ----------
    integrator : {"DOP853", "RK45", "Radau"}, optional
        scipy.integrate's method: explicit Runge-Kutta 8(5,3) (the default) or 5(4), or
        implicit Radau IIA of order 5 with a finite-difference Jacobian.
    rtol : float, optional
        The integrator's relative error tolerance, in (0, 1]; 1e-10 by default.
    atol : float, optional
        The integrator's absolute error tolerance (rad, rad/s), in (0, 1]; 1e-12 by default.

    Raises
    ------
    OptionError
        A value of the wrong type or out of its range.
    """
    integrator: str = SPECS["integrator"].default
    rtol: float = SPECS["rtol"].default
    atol: float = SPECS["atol"].default

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, validate_option(f.name, getattr(self, f.name)))

    def as_dict(self) -> dict:
        """The options as plain data, for a result's metadata.

        Returns
        -------
        dict of str to str or float
            Each field's name and value.
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


def documentation() -> str:
    """A Markdown table of every option.

    Returns
    -------
    str
        One row per option: its name, default, allowed values and meaning.
    """
    rows = ["| option | default | allowed | meaning |", "|---|---|---|---|"]
    for key, spec in SPECS.items():
        if spec.choices:
            allowed = " / ".join(spec.choices)
        else:
            allowed = "number" + (f" > {spec.minimum:g}" if spec.minimum is not None else "") + (
                f", <= {spec.maximum:g}" if spec.maximum is not None else "")
        rows.append(f"| `{key}` | `{spec.default}` | {allowed} | {spec.doc} |")
    return "\n".join(rows)
