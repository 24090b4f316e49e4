"""The FE reference's options: every resolution and solver setting, declared once with its
type, allowed range, default and meaning, and validated whenever ``FEOptions`` is made.

The ranges keep out values that would run and give wrong physics rather than fail:
one fibre layer sits on the neutral axis (no bending stiffness, no plastic strain), a
Newton tolerance looser than 1e-3 accepts unconverged steps, a negative step runs once.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any


class OptionError(ValueError):
    """An option has a value the reference does not accept; ``key`` names the option.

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
    kind : type, optional
        ``float``, ``int``, ``bool`` or ``str``.
    choices : tuple of str, optional
        The values allowed, for an option that is a choice; empty otherwise.
    minimum : float or None, optional
        A number's lower bound; None for none.
    maximum : float or None, optional
        A number's inclusive upper bound; None for none.
    exclusive_minimum : bool, optional
        The lower bound itself is not allowed.
    """
    default: Any
    doc: str
    kind: type = float
    choices: tuple = ()
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False

    def allowed(self) -> str:
        """What the option may be, in words, for messages and the documentation.

        Returns
        -------
        str
            The choices ("consistent / lumped"), "true / false", or "integer" or "number" with
            its bounds (">= 1, <= 2000").
        """
        if self.choices:
            return " / ".join(map(str, self.choices))
        if self.kind is bool:
            return "true / false"
        low = "" if self.minimum is None else f"{'>' if self.exclusive_minimum else '>='} {self.minimum:g}"
        high = "" if self.maximum is None else f"<= {self.maximum:g}"
        bounds = ", ".join(b for b in (low, high) if b)
        return f"{'integer' if self.kind is int else 'number'}" + (f" {bounds}" if bounds else "")


SPECS: dict[str, OptionSpec] = {
    "elements_per_beam": OptionSpec(20, "corotational elements per beam", int, minimum=1, maximum=2000),
    "fibre_layers": OptionSpec(
        20, "fibres through the height; an even count is fibre_layers/2 equal layers with a 2-point Gauss rule "
        "each (exact elastic stiffness and fully plastic moment), an odd count midpoint layers", int,
        minimum=2, maximum=400),
    "section_points": OptionSpec(3, "Gauss-Lobatto sections per element, ends included", int, minimum=2, maximum=12),
    "dt": OptionSpec(1e-4, "time step (s); the output interval must be a whole number of steps", float,
                     minimum=0.0, exclusive_minimum=True, maximum=1.0),
    "rho_inf": OptionSpec(
        0.9, "spectral radius at infinite frequency of the generalised-alpha scheme: 0.9 damps the stiff axial "
        "and rotary modes a sudden release excites, keeping second order; 1.0 dissipates nothing", float,
        minimum=0.0, maximum=1.0),
    "newton_rtol": OptionSpec(
        1e-10, "Newton converged when the residual is below newton_atol + newton_rtol x the heaviest nodal "
        "weight or load", float, minimum=0.0, exclusive_minimum=True, maximum=1e-3),
    "newton_atol": OptionSpec(1e-12, "absolute part of the Newton residual tolerance (N)", float,
                              minimum=0.0, maximum=1e-3),
    "newton_dtol": OptionSpec(
        1e-11, "Newton converged when its correction (m, rad) is below newton_dtol x the longest beam length",
        float, minimum=0.0, exclusive_minimum=True, maximum=1e-3),
    "max_newton": OptionSpec(25, "Newton iterations per step before the step is cut", int, minimum=1, maximum=200),
    "max_step_cuts": OptionSpec(8, "halvings of a step that does not converge before the run stops", int,
                                minimum=0, maximum=30),
    "plasticity": OptionSpec(True, "fibre plasticity of elastic-plastic beams (false: every fibre elastic)", bool),
    "rotary_inertia": OptionSpec(
        False, "add the section's rotary inertia rho I, lumped per node (Rayleigh beam); the Euler-Bernoulli "
        "model compared against has none", bool),
    "mass": OptionSpec(
        "consistent", "'consistent': the corotational consistent inertia of the element's own field; 'lumped': "
        "row-sum lumped mass in global coordinates, an independent formulation for convergence studies "
        "(needs rotary_inertia, its chain rotary inertia is O(h^2) wrong)", str, ("consistent", "lumped")),
    "keep_snapshots": OptionSpec(True, "keep the beam shapes at every output sample (for pictures and XDMF)", bool),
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
    int, float, bool or str
        The value, a whole number given for a float option as a float.

    Raises
    ------
    OptionError
        An unknown key, a value of the wrong type, not finite, or out of its range.
    """
    if key not in SPECS:
        raise OptionError(key, f"unknown option; known options are {', '.join(sorted(SPECS))}")
    spec = SPECS[key]
    if spec.kind is bool:
        if not isinstance(value, bool):
            raise OptionError(key, f"{value!r} must be true or false")
        return value
    if spec.choices:
        if not isinstance(value, str) or value not in spec.choices:
            raise OptionError(key, f"{value!r} is not allowed; choose one of {', '.join(map(repr, spec.choices))}")
        return value
    whole = isinstance(value, int) and not isinstance(value, bool)
    if spec.kind is int and not whole:
        raise OptionError(key, f"{value!r} must be a whole number ({spec.allowed()})")
    if spec.kind is float:
        if not (whole or isinstance(value, float)) or not math.isfinite(value):
            raise OptionError(key, f"{value!r} must be a finite number ({spec.allowed()})")
        value = float(value)
    too_low = spec.minimum is not None and (value <= spec.minimum if spec.exclusive_minimum else value < spec.minimum)
    too_high = spec.maximum is not None and value > spec.maximum
    if too_low or too_high:
        raise OptionError(key, f"{value!r} is out of range; allowed: {spec.allowed()}")
    return value


@dataclass(frozen=True)
class FEOptions:
    """Resolution and solver settings, validated when made; ``SPECS`` holds each one's range.

    Parameters
    ----------
    elements_per_beam : int, optional
        Corotational elements per beam (1 to 2000; 20 by default).
    fibre_layers : int, optional
        Fibres through the section height (2 to 400; 20 by default): an even count is
        fibre_layers / 2 equal layers with a 2-point Gauss rule each, an odd count midpoint layers.
    section_points : int, optional
        Gauss-Lobatto sections per element, ends included (2 to 12; 3 by default).
    dt : float, optional
        Time step (s), in (0, 1]; 1e-4 by default. The output interval must be a whole number
        of steps.
    rho_inf : float, optional
        Spectral radius at infinite frequency of the generalised-alpha scheme, in [0, 1]; 0.9
        by default (damps the stiff axial and rotary modes a sudden release excites).
    newton_rtol : float, optional
        Relative Newton residual tolerance, times the heaviest nodal weight or load, in
        (0, 1e-3]; 1e-10 by default.
    newton_atol : float, optional
        Absolute Newton residual tolerance (N), in [0, 1e-3]; 1e-12 by default.
    newton_dtol : float, optional
        Newton correction tolerance, times the longest beam length (m, rad), in (0, 1e-3];
        1e-11 by default.
    max_newton : int, optional
        Newton iterations per step before the step is cut (1 to 200; 25 by default).
    max_step_cuts : int, optional
        Halvings of a step that does not converge before the run stops (0 to 30; 8 by default).
    plasticity : bool, optional
        Fibre plasticity of elastic-plastic beams; False makes every fibre elastic.
    rotary_inertia : bool, optional
        Add the section's rotary inertia rho I, lumped per node (a Rayleigh beam); False by
        default (the Euler-Bernoulli model compared against has none).
    mass : {"consistent", "lumped"}, optional
        The corotational consistent inertia of the element's own field (the default), or
        row-sum lumped mass in global coordinates (needs ``rotary_inertia``).
    keep_snapshots : bool, optional
        Keep the beam shapes at every output sample, for pictures and XDMF (True by default).

    Raises
    ------
    OptionError
        A value of the wrong type or out of its range, or lumped mass without rotary inertia.
    """
    elements_per_beam: int = SPECS["elements_per_beam"].default
    fibre_layers: int = SPECS["fibre_layers"].default
    section_points: int = SPECS["section_points"].default
    dt: float = SPECS["dt"].default
    rho_inf: float = SPECS["rho_inf"].default
    newton_rtol: float = SPECS["newton_rtol"].default
    newton_atol: float = SPECS["newton_atol"].default
    newton_dtol: float = SPECS["newton_dtol"].default
    max_newton: int = SPECS["max_newton"].default
    max_step_cuts: int = SPECS["max_step_cuts"].default
    plasticity: bool = SPECS["plasticity"].default
    rotary_inertia: bool = SPECS["rotary_inertia"].default
    mass: str = SPECS["mass"].default
    keep_snapshots: bool = SPECS["keep_snapshots"].default

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, validate_option(f.name, getattr(self, f.name)))
        if self.mass == "lumped" and not self.rotary_inertia:
            raise OptionError("mass", "'lumped' needs rotary_inertia = true (the rotations carry no other mass)")

    @classmethod
    def reference_resolution(cls, **overrides) -> "FEOptions":
        """Options at the reference resolution: 40 elements per beam, dt = 1.25e-5 s.

        At this resolution w_mid, M_mid and the probe plastic strains of the paper's single
        pendulum lie within 1% of peak of a run with twice the elements and half the step
        (tests/test_fem_refinement.py). The plain defaults (20 elements, dt = 1e-4 s) are the
        benchmark resolution: angles and deflections are converged there, the midspan moment
        and plastic strain only to a few percent, because the high bending modes the sudden
        release excites carry them.

        Parameters
        ----------
        **overrides
            Other option values, which replace the reference resolution's and the defaults.

        Returns
        -------
        FEOptions
            The validated options.
        """
        return cls(**{**dict(elements_per_beam=40, dt=1.25e-5), **overrides})

    def as_dict(self) -> dict:
        """Every option by name.

        Returns
        -------
        dict of str to int, float, bool or str
            Each field's name and value.
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


def documentation() -> str:
    """A Markdown table of every option, for docs/scenes.md.

    Returns
    -------
    str
        One row per option: its name, default, allowed values and meaning.
    """
    rows = ["| option | default | allowed | meaning |", "|---|---|---|---|"]
    for key, spec in SPECS.items():
        default = str(spec.default).lower() if spec.kind is bool else spec.default
        rows.append(f"| `{key}` | `{default}` | {spec.allowed()} | {spec.doc} |")
    return "\n".join(rows)
