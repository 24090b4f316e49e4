"""What a scene is: the checked scene's dataclasses, the error a bad file raises, the keys each
section allows, and the range every number must lie in (with their table, in docs/scenes.md).

Nothing here reads a file or checks a value; ``checks``, ``sections`` and ``parse`` do, with
these tables.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


class SceneError(ValueError):
    """A scene file that cannot be run, said so that a user can fix it without reading code.

    Parameters
    ----------
    path : str or os.PathLike
        The scene file (or whatever else gave the value, such as a command-line argument).
    key : str
        Where in the file, as a path such as ``beams[2].length``, or ``(file)`` / ``(syntax)``.
    message : str
        What is wrong and what is allowed.
    """

    def __init__(self, path, key: str, message: str):
        self.path, self.key, self.message = str(path), key, message
        super().__init__(f"{path}: {key}: {message}")


@dataclass(frozen=True)
class BeamSpec:
    """One ``[[beams]]`` table, checked: SI units, angles in rad.

    Parameters
    ----------
    name : str
        The beam's name, by which joints and loads refer to it.
    length, width, height : float
        l, b, h (m).
    youngs_modulus : float
        E (Pa).
    density : float
        rho (kg/m^3).
    material : {"elastic", "elastic-plastic"}
        Whether the beam can yield.
    yield_stress : float or None
        sigma_y (Pa); None for an elastic material.
    hardening_modulus : float
        The linear kinematic hardening modulus (Pa); 0 is perfect plasticity.
    initial_angle : float
        The beam's angle at t = 0 (rad).
    initial_angular_velocity : float
        Its rate at t = 0 (rad/s).
    """
    name: str
    length: float
    width: float
    height: float
    youngs_modulus: float
    density: float
    material: str
    yield_stress: float | None
    hardening_modulus: float
    initial_angle: float
    initial_angular_velocity: float


@dataclass(frozen=True)
class JointSpec:
    """One ``[[joints]]`` table, checked: what holds the first end of ``beam``.

    Parameters
    ----------
    type : {"pin", "hinge", "clamp"}
        The joint: the first end pinned to the ground, hinged to the parent's tip, or clamped
        with a prescribed rotation.
    beam : str
        The beam whose first end the joint holds (a hinge's child).
    parent : str or None, optional
        A hinge's parent, whose tip carries it; None otherwise.
    at : (float, float), optional
        A pin's or clamp's global position (m); the origin by default.
    rotation : dict, optional
        A clamp's rotation history: ``kind`` and its parameters (``ROTATION_KEYS``; rad, rad/s,
        s, Hz); empty for a constant 0 rad.
    """
    type: str                    # pin | hinge | clamp
    beam: str                    # the beam whose first end the joint holds (the child of a hinge)
    parent: str | None = None
    at: tuple = (0.0, 0.0)
    rotation: dict = field(default_factory=dict)


@dataclass(frozen=True)
class LoadSpec:
    """One ``[[loads]]`` table, checked: a force and moment on one end of ``beam``, ramped up over ``ramp_time``.

    Parameters
    ----------
    beam : str
        The loaded beam's name.
    end : {"tip", "root"}
        The loaded end.
    force : (float, float)
        The force's global components (N).
    moment : float
        The moment, counter-clockwise positive (N m).
    ramp_time : float
        The time over which both grow linearly to their full value (s); 0 for at once.
    """
    beam: str
    end: str
    force: tuple
    moment: float
    ramp_time: float


@dataclass(frozen=True)
class Analysis:
    """The ``[analysis]`` section: a dynamic run in time, or a static equilibrium path.

    Parameters
    ----------
    type : {"dynamic", "static"}, optional
        "dynamic" (the default) integrates in time; "static" solves equilibrium under the scene's
        loads and gravity.
    load_steps : int, optional
        A static analysis's increments.
    control : dict or None, optional
        For a static analysis, the beam-end coordinate prescribed instead of the load: {beam (a
        name), end "tip" | "root", component "x" | "y" | "theta", value (m or rad)}; None for
        load control.
    """
    type: str = "dynamic"
    load_steps: int = 20
    control: dict | None = None

    @property
    def static(self) -> bool:
        """Whether the analysis is static."""
        return self.type == "static"


@dataclass(frozen=True)
class Scene:
    """A scene file, checked whole: everything a run of any model needs.

    Parameters
    ----------
    path : str
        The file it was read from.
    text : str
        Its text, whose sha256 a result records.
    title : str
        Its title (the file's path or stem where it gives none).
    duration : float
        Simulated time (s); 1 for a static analysis's step fractions.
    output_interval : float
        Time between output samples (s), or a static analysis's step fraction.
    gravity : (float, float)
        The acceleration of gravity, global components (m/s^2).
    beams : tuple of BeamSpec
        The beams.
    joints : tuple of JointSpec
        The joints, one holding each beam's first end.
    loads : tuple of LoadSpec
        The end loads.
    probes : tuple of float
        The ``[output]`` probes: positions along each beam as fractions of its length ((0.5,) by default).
    model_options : dict
        A model's name to its section's options, as the model checked them.
    acceptance : dict
        Each acceptance key "<quantity>.<metric>" to its upper bound.
    picture_times : tuple of float, optional
        The instants (s) the report draws the beams at.
    analysis : Analysis, optional
        The analysis; dynamic by default.
    expect : str or None, optional
        The outcome the scene declares (``EXPECTATIONS``); None where it declares none.
    """
    path: str
    text: str
    title: str
    duration: float
    output_interval: float
    gravity: tuple
    beams: tuple
    joints: tuple
    loads: tuple
    probes: tuple
    model_options: dict          # a model's name -> its section's options, checked by the model
    acceptance: dict
    picture_times: tuple = ()
    analysis: Analysis = Analysis()
    expect: str | None = None    # the outcome the scene declares (EXPECTATIONS), None where it declares none

    @property
    def name(self) -> str:
        """The scene's name: its file's stem."""
        return Path(self.path).stem

    def options_of(self, model: str) -> dict:
        """The scene's own options for ``model`` (its ``[model]`` section), empty where it has none.

        Parameters
        ----------
        model : str
            The model's name.

        Returns
        -------
        dict
            A copy of the section's options.
        """
        return dict(self.model_options.get(model, {}))

    def beam_index(self, name: str) -> int:
        """The index of a beam in ``beams``, by its name.

        Parameters
        ----------
        name : str
            The beam's name.

        Returns
        -------
        int
            Its index, from 0.

        Raises
        ------
        ValueError
            When no beam has that name.
        """
        return [b.name for b in self.beams].index(name)


# The keys each section allows; where a table maps keys to values, the value is the default
# (None: required)
TOP_KEYS = {"scene", "beams", "joints", "loads", "output", "acceptance", "report", "analysis"}   # and a section per model
ANALYSIS_KEYS = {"type", "load_steps", "control"}
ANALYSES = ("dynamic", "static")
CONTROL_KEYS = {"beam", "end", "component", "value"}
CONTROL_COMPONENTS = ("x", "y", "theta")
MAX_LOAD_STEPS = 10_000
SCENE_KEYS = {"title": "", "duration": None, "output_interval": None, "gravity": [0.0, -9.81], "expect": ""}
# the outcomes a scene may declare as its own ([scene] expect); every hard case declares one, and
# ``beamval report`` shows each case's outcome as expected or unexpected against it
EXPECTATIONS = {
    "valid": "both models run to the end and stay valid, and every [acceptance] bound is met",
    "flagged": "a model leaves its validity (a stated limit exceeded, or a failure), and says so before any run "
               "stops; every [acceptance] bound is met up to the first flag, the span the metrics judge",
}
BEAM_KEYS = {"name": None, "length": None, "width": None, "height": None, "youngs_modulus": None, "density": None,
             "material": "elastic", "yield_stress": None, "hardening_modulus": 0.0, "initial_angle": 0.0,
             "initial_angular_velocity": 0.0}
JOINT_KEYS = {"pin": {"type", "beam", "at"}, "hinge": {"type", "parent", "child"},
              "clamp": {"type", "beam", "at", "rotation"}}
ROTATION_KEYS = {"constant": {"kind", "theta0"}, "spin-up": {"kind", "theta0", "omega", "ramp_time"},
                 "harmonic": {"kind", "theta0", "amplitude", "frequency"}}
LOAD_KEYS = {"beam": None, "end": "tip", "force": [0.0, 0.0], "moment": 0.0, "ramp_time": 0.0}
MATERIALS = ("elastic", "elastic-plastic")


@dataclass(frozen=True)
class Range:
    """The values a number may take: low < x (or low <= x) and x <= high, in unit.

    Parameters
    ----------
    low, high : float
        The bounds.
    unit : str
        The number's unit, for messages and the documentation; empty for none.
    low_open : bool, optional
        The lower bound itself is not allowed.
    why : str, optional
        A further condition or reason, said with the range.
    """
    low: float
    high: float
    unit: str
    low_open: bool = False
    why: str = ""

    def holds(self, x: float) -> bool:
        """Whether a number lies in the range.

        Parameters
        ----------
        x : float
            The number.

        Returns
        -------
        bool
            True when it does.
        """
        return (x > self.low if self.low_open else x >= self.low) and x <= self.high

    def text(self) -> str:
        """The range in words: "0 < x <= 1e+04 s".

        Returns
        -------
        str
            Both bounds with their comparisons and the unit.
        """
        unit = f" {self.unit}" if self.unit else ""
        return f"{self.low:g} {'<' if self.low_open else '<='} x <= {self.high:g}{unit}"


# Physical ranges, wide enough for any beam system a planar Euler-Bernoulli model describes and
# narrow enough that no value overflows the models' arithmetic (1e300 squared is inf)
RANGES = {
    "scene.duration": Range(0.0, 1e4, "s", low_open=True),
    "scene.output_interval": Range(0.0, 1e4, "s", low_open=True),
    "scene.gravity": Range(-1e3, 1e3, "m/s^2"),
    "beams.length": Range(0.0, 1e3, "m", low_open=True),
    "beams.width": Range(0.0, 1e2, "m", low_open=True, why="and at most the length: a beam is slender"),
    "beams.height": Range(0.0, 1e2, "m", low_open=True, why="and at most the length: a beam is slender"),
    "beams.youngs_modulus": Range(1e3, 1e13, "Pa"),
    "beams.density": Range(1.0, 1e5, "kg/m^3"),
    "beams.yield_stress": Range(0.0, 1e11, "Pa", low_open=True,
                                why="and at most youngs_modulus / 10: a yield strain within small strains"),
    "beams.hardening_modulus": Range(0.0, 1e13, "Pa"),
    "beams.initial_angle": Range(-1e3, 1e3, "rad"),
    "beams.initial_angular_velocity": Range(-1e4, 1e4, "rad/s"),
    "joints.at": Range(-1e4, 1e4, "m"),
    "joints.rotation.theta0": Range(-1e3, 1e3, "rad"),
    "joints.rotation.omega": Range(-1e4, 1e4, "rad/s"),
    "joints.rotation.ramp_time": Range(0.0, 1e4, "s", low_open=True),
    "joints.rotation.amplitude": Range(-1e3, 1e3, "rad"),
    "joints.rotation.frequency": Range(0.0, 1e5, "Hz", low_open=True),
    "loads.force": Range(-1e12, 1e12, "N"),
    "loads.moment": Range(-1e12, 1e12, "N m"),
    "loads.ramp_time": Range(0.0, 1e4, "s"),
    "analysis.control.value": Range(-1e4, 1e4, "m or rad"),
    "output.probes": Range(0.0, 1.0, "", why="a fraction of the beam length"),
    "report.pictures_at": Range(0.0, 1e4, "s", why="and within scene.duration"),
    "acceptance": Range(0.0, 1e300, "", why="an upper bound on the metric's magnitude"),
}
MAX_PROBES = 20
# output samples of a run: a result file's rows, on any machine (a result keeps every sample in
# memory while it runs and again while it is written)
MAX_SAMPLES = 10**8
MAX_PICTURES = 50
MAX_NAME_LENGTH = 200


def expectations_documentation() -> str:
    """A Markdown table of the outcomes ``[scene] expect`` may declare, for docs/scenes.md.

    Returns
    -------
    str
        One row per value of ``EXPECTATIONS``, in its order.
    """
    rows = ["| `expect` | the case is as expected when |", "|---|---|"]
    rows += [f'| `"{value}"` | {meaning} |' for value, meaning in EXPECTATIONS.items()]
    return "\n".join(rows)


def ranges_documentation() -> str:
    """A Markdown table of every scene number's allowed range, for docs/scenes.md.

    Returns
    -------
    str
        One row per key of ``RANGES``, in its order.
    """
    rows = ["| key | allowed |", "|---|---|"]
    rows += [f"| `{key}` | {r.text()}{' (' + r.why + ')' if r.why else ''} |" for key, r in RANGES.items()]
    return "\n".join(rows)
