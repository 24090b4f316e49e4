"""The modal model's options: every effect is a named option, validated and documented here.

A model assembles only the submodels its options ask for:

- ``plasticity = "none"`` treats every beam as elastic and does no fibre work at all;
  ``"fibre-grid"`` integrates the plastic force on an n1 x n2 cell grid for the beams
  whose material is elastic-plastic (elastic beams still do no fibre work).
- ``stiffening = "none"`` is the zero-order model (no foreshortening, no C, D, H terms);
  ``"first-order"`` is the paper's model (C, D terms, foreshortening in the joints);
  ``"full"`` forms M and Q by quadrature of the complete kinematics (conservative).
- ``axial = "dynamic"`` integrates the axial modes; ``"quasi-static"`` solves them from
  the axial equilibrium at every evaluation (no stiff axial frequencies to integrate);
  ``"rigid"`` drops them.
- ``static_correction = true`` and ``local_functions = N`` add transverse shapes beside the
  modes (``bases.py``, docs/bases.md); both off is the paper's basis.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from . import modes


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
        What the option sets, with its unit (the table of ``documentation``).
    choices : tuple of str, optional
        The values allowed, for an option that is a choice; empty otherwise.
    kind : type or tuple, optional
        ``int``, ``float``, ``bool`` or ``tuple`` (the grid) for an option that is not a choice.
    minimum : float or None, optional
        A number's lower bound; None for none.
    exclusive_minimum : bool, optional
        The lower bound itself is not allowed.
    maximum : float or None, optional
        A number's inclusive upper bound; None for none.
    """
    default: Any
    doc: str
    choices: tuple = ()
    kind: type | tuple = ()
    minimum: float | None = None
    exclusive_minimum: bool = False
    maximum: float | None = None


# beyond these the mode shapes' closed forms lose their digits (cosh of large arguments) and the
# grid outgrows any use: refused rather than run into round-off or memory
MAX_MODES = 40
MAX_GRID = 400
MAX_LOCAL = 40

SPECS: dict[str, OptionSpec] = {
    "plasticity": OptionSpec(
        "fibre-grid", "plastic strain model of elastic-plastic beams", ("none", "fibre-grid")),
    "grid": OptionSpec(
        (20, 10), "plastic cells [n1 along x, n2 through the height] (paper: [20, 10])", kind=tuple),
    "stiffening": OptionSpec(
        "first-order", "geometric stiffening level", ("none", "first-order", "full")),
    "axial": OptionSpec(
        "dynamic", "treatment of the axial modes", ("dynamic", "quasi-static", "rigid")),
    "axial_modes": OptionSpec(3, "number of axial modes (ignored when axial = rigid)", kind=int, minimum=1,
                              maximum=MAX_MODES),
    "transverse_modes": OptionSpec(3, "number of transverse modes", kind=int, minimum=1, maximum=MAX_MODES),
    "static_correction": OptionSpec(
        False, "add, per beam, the frame's static deflection under a unit end load of each kind the scene "
        "applies (tip moment; tip force, which a hinge passes too; the root moment of a clamp on a "
        "simply-supported frame), mass-orthonormalised against the modes (docs/bases.md)", kind=bool),
    "local_functions": OptionSpec(
        0, "add, per beam, this many shape functions of local curvature (hat functions of curvature on as "
        "many equal intervals, integrated to the frame's boundary conditions), orthonormalised against the "
        "modes and the static shapes; the quadrature is refined with them (docs/bases.md)", kind=int,
        minimum=0, maximum=MAX_LOCAL),
    "axial_family": OptionSpec("fixed-free", "axial mode family", modes.AXIAL_FAMILIES),
    "transverse_family": OptionSpec(
        "simply-supported", "transverse mode family (cantilever for a beam clamped to its frame)",
        modes.TRANSVERSE_FAMILIES),
    "integrator": OptionSpec(
        "dopri5", "time integrator: adaptive explicit Dormand-Prince 5(4); adaptive classical Runge-Kutta 4 "
        "with an embedded third-order error estimate (FSAL), stable up to h omega = 2.83 on the imaginary axis, "
        "which damps unresolved axial vibration; or implicit Radau IIA (stiff)",
        ("dopri5", "rk4", "radau")),
    "rtol": OptionSpec(1e-7, "relative error tolerance of the integrator (1 never rejects a step: with max_step, "
                       "fixed steps for convergence studies)", kind=float, minimum=0.0, exclusive_minimum=True,
                       maximum=1.0),
    "atol": OptionSpec(1e-9, "absolute error tolerance (m, rad, m/s, rad/s)", kind=float, minimum=0.0,
                       exclusive_minimum=True, maximum=1.0),
    "velocity_atol": OptionSpec(
        "uniform", "absolute tolerance of the modal velocities: atol itself, or atol times the mode's "
        "natural frequency on a fixed frame, so that a velocity error counts as much as a displacement "
        "error of the same energy (a stiff axial mode's vibration is then resolved to atol in amplitude, "
        "not in velocity); angles and angular velocities always use atol. Not with DOPRI5 and dynamic axial "
        "modes, whose unresolved vibration DOPRI5 would then let grow",
        ("uniform", "mode-frequency")),
    "max_step": OptionSpec(0.0, "largest step in s (0: no limit; dense output serves the output times)", kind=float,
                           minimum=0.0, maximum=1e3),
    "quadrature_points": OptionSpec(48, "Gauss points per beam for the invariants and full kinematics; at least "
                                    "3 n + 12 are used for n modes of a family (fewer do not integrate the products "
                                    "of the highest modes: 48 points leave 40 modes' mass matrix 40 % off)",
                                    kind=int, minimum=8, maximum=1000),
    "on_invalid": OptionSpec(
        "flag", "what a run does when it leaves the model's validity (modal_model/validity.py: deformation, "
        "rotation, axial and plastic strain, energy balance, each against a stated limit): 'flag' records the "
        "first violation and goes on, 'stop' ends the run there", ("flag", "stop")),
    "quasi_static_iterations": OptionSpec(
        1, "fixed-point passes per evaluation that solve the quasi-static axial equilibrium, from the last accepted "
        "step", kind=int, minimum=1, maximum=50),
}


@dataclass(frozen=True)
class ModalOptions:
    """Every setting of the modal model, validated when made; ``SPECS`` holds each one's range.

    Parameters
    ----------
    plasticity : {"fibre-grid", "none"}, optional
        ``fibre-grid`` (the default) integrates the plastic force of elastic-plastic beams on a
        cell grid; ``none`` makes every beam elastic.
    grid : (int, int), optional
        Plastic cells [n1 along x, n2 through the height], each 1 to ``MAX_GRID``; (20, 10), the
        paper's, by default.
    stiffening : {"first-order", "none", "full"}, optional
        Geometric stiffening: the paper's first-order model (the default), the zero-order model,
        or M and Q by quadrature of the complete kinematics.
    axial : {"dynamic", "quasi-static", "rigid"}, optional
        The axial modes integrated (the default), solved from the axial equilibrium at every
        evaluation, or dropped.
    axial_modes : int, optional
        Axial modes per beam, 1 to ``MAX_MODES`` (3 by default; not read when ``axial`` is rigid).
    transverse_modes : int, optional
        Transverse modes per beam, 1 to ``MAX_MODES`` (3 by default).
    static_correction : bool, optional
        Add each beam's static deflection under a unit end load of each kind the scene applies,
        mass-orthonormalised against the modes (False by default; ``bases.py``).
    local_functions : int, optional
        Add this many shape functions of local curvature per beam, 0 to ``MAX_LOCAL`` (0 by default).
    axial_family : {"fixed-free"}, optional
        The axial mode family.
    transverse_family : {"simply-supported", "cantilever"}, optional
        The transverse mode family; the paper's simply supported modes by default.
    integrator : {"dopri5", "rk4", "radau"}, optional
        Adaptive Dormand-Prince 5(4) (the default), adaptive classical Runge-Kutta 4 with an
        embedded third-order estimate, or scipy's implicit Radau IIA.
    rtol : float, optional
        The integrator's relative tolerance, in (0, 1]; 1e-7 by default.
    atol : float, optional
        Its absolute tolerance (m, rad, m/s, rad/s), in (0, 1]; 1e-9 by default.
    velocity_atol : {"uniform", "mode-frequency"}, optional
        The modal velocities' absolute tolerance: ``atol`` itself (the default), or ``atol``
        times each mode's natural frequency on a fixed frame.
    max_step : float, optional
        The largest step (s), 0 to 1e3; 0 (the default) for no limit.
    quadrature_points : int, optional
        Gauss points per beam for the invariants and the full kinematics, 8 to 1000 (48 by
        default); at least 3 n + 12 are used for n modes (``gauss_points``).
    quasi_static_iterations : int, optional
        Fixed-point passes per evaluation of the quasi-static axial equilibrium, 1 to 50 (1 by default).
    on_invalid : {"flag", "stop"}, optional
        What a run does when it first leaves the model's validity (``validity.py``): record it
        and go on (the default), or end there.

    Raises
    ------
    OptionError
        When a value is not allowed (``validate_option``), or when ``velocity_atol`` is
        "mode-frequency" with DOPRI5 and dynamic axial modes.
    """
    plasticity: str = SPECS["plasticity"].default
    grid: tuple = SPECS["grid"].default
    stiffening: str = SPECS["stiffening"].default
    axial: str = SPECS["axial"].default
    axial_modes: int = SPECS["axial_modes"].default
    transverse_modes: int = SPECS["transverse_modes"].default
    static_correction: bool = SPECS["static_correction"].default
    local_functions: int = SPECS["local_functions"].default
    axial_family: str = SPECS["axial_family"].default
    transverse_family: str = SPECS["transverse_family"].default
    integrator: str = SPECS["integrator"].default
    rtol: float = SPECS["rtol"].default
    atol: float = SPECS["atol"].default
    velocity_atol: str = SPECS["velocity_atol"].default
    max_step: float = SPECS["max_step"].default
    quadrature_points: int = SPECS["quadrature_points"].default
    quasi_static_iterations: int = SPECS["quasi_static_iterations"].default
    on_invalid: str = SPECS["on_invalid"].default

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, validate_option(f.name, getattr(self, f.name)))
        if self.velocity_atol == "mode-frequency" and self.integrator == "dopri5" and self.axial == "dynamic":
            # DOPRI5's stability region barely touches the imaginary axis (|R(1.5i)| = 1.003): held only by
            # the error estimate, the looser velocity control lets unresolved axial vibration grow (on the
            # paper's single elasto-plastic pendulum, 30 times the physical energy error within 2 s)
            raise OptionError("velocity_atol", "'mode-frequency' with dynamic axial modes needs an integrator whose "
                              "stability reaches along the imaginary axis: choose integrator 'rk4' or 'radau', "
                              "or axial 'quasi-static' or 'rigid', or velocity_atol 'uniform'")

    @property
    def n_axial(self) -> int:
        """The axial modes per beam a model uses: ``axial_modes``, or 0 when ``axial`` is rigid."""
        return 0 if self.axial == "rigid" else self.axial_modes

    @property
    def gauss_points(self) -> int:
        """The Gauss points per beam a model uses: ``quadrature_points`` or, if more, 3 n + 12.

        3 n + 12 is about the fewest that integrate the products of n modes of a family (and the
        polynomial weights of the invariants) to round-off.

        That count, measured for both transverse families with as many axial modes, rises from 10 points
        at n = 1 to 116 at n = 40, the foreshortening's share of the mass matrix (N) needing the most
        (tests/test_mode_shapes.py); 3 n + 12 keeps a margin.
        """
        return max(self.quadrature_points, 3 * max(self.n_axial, self.transverse_modes) + 12)

    @property
    def foreshortening_points(self) -> int:
        """The Gauss points of the inner rule of H(x) = int_0^x phi2'^T phi2' dxi, one rule per x.

        H on [0, x] is as smooth as on [0, l], so the count that integrates the modes' products on
        the beam does on every part of it; more only costs (points^2 n^2 work and memory: 1000 points
        and 80 modes took 70 s and 640 MB). At least the default 48, the rule the paper's scenes use.
        """
        floor = max(SPECS["quadrature_points"].default, 3 * max(self.n_axial, self.transverse_modes) + 12)
        return min(self.gauss_points, floor)

    def as_dict(self) -> dict:
        """The options as plain data, for a result's metadata and the store's keys.

        Returns
        -------
        dict
            Every option by name, the grid as a list.
        """
        return {f.name: (list(v) if isinstance(v := getattr(self, f.name), tuple) else v)
                for f in fields(self)}


def validate_option(key: str, value):
    """Return the value in canonical form, or raise OptionError naming the key and what is allowed.

    Parameters
    ----------
    key : str
        The option's name.
    value : object
        Its value as given (a TOML list for the grid, an int for a float option, ...).

    Returns
    -------
    object
        The value in canonical form: the grid as a tuple, a whole number of a float option as a float.

    Raises
    ------
    OptionError
        When the option is unknown, or the value is not one of its choices, of the wrong type,
        not finite, or out of its range.
    """
    if key not in SPECS:
        raise OptionError(key, f"unknown option; known options are {', '.join(sorted(SPECS))}")
    spec = SPECS[key]
    if spec.choices:
        if value not in spec.choices:
            raise OptionError(key, f"{value!r} is not allowed; choose one of {', '.join(map(repr, spec.choices))}")
        return value
    if key == "grid":
        if (not isinstance(value, (list, tuple)) or len(value) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
            raise OptionError(key, f"{value!r} must be two whole numbers [n1, n2]")
        if min(value) < 1 or max(value) > MAX_GRID:
            raise OptionError(key, f"{list(value)} must have 1 <= n1, n2 <= {MAX_GRID}")
        return tuple(value)
    if spec.kind is bool:
        if not isinstance(value, bool):
            raise OptionError(key, f"{value!r} must be true or false")
        return value
    if spec.kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if isinstance(value, bool) or not isinstance(value, spec.kind) or not math.isfinite(value):
        raise OptionError(key, f"{value!r} must be {'a whole number' if spec.kind is int else 'a finite number'}")
    if spec.minimum is not None:
        low_bad = value <= spec.minimum if spec.exclusive_minimum else value < spec.minimum
        if low_bad:
            op = ">" if spec.exclusive_minimum else ">="
            raise OptionError(key, f"{value!r} must be {op} {spec.minimum}")
    if spec.maximum is not None and value > spec.maximum:
        raise OptionError(key, f"{value!r} must be <= {spec.maximum:g}")
    return value


def documentation() -> str:
    """A Markdown table of every option, for docs/scenes.md.

    Returns
    -------
    str
        A header and one row per option: its name, default, what is allowed and its meaning.
    """
    rows = ["| option | default | allowed | meaning |", "|---|---|---|---|"]
    for key, spec in SPECS.items():
        allowed = " / ".join(spec.choices) if spec.choices else (
            f"[n1, n2], each in 1..{MAX_GRID}" if key == "grid" else "true / false" if spec.kind is bool else
            f"{'integer' if spec.kind is int else 'number'}"
            + (f" {'>' if spec.exclusive_minimum else '>='} {spec.minimum:g}" if spec.minimum is not None else "")
            + (f", <= {spec.maximum:g}" if spec.maximum is not None else ""))
        default = list(spec.default) if isinstance(spec.default, tuple) else str(spec.default).lower() \
            if isinstance(spec.default, bool) else spec.default
        rows.append(f"| `{key}` | `{default}` | {allowed} | {spec.doc} |")
    return "\n".join(rows)
