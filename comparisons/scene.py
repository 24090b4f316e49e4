"""Scene files: TOML that says everything a run needs, validated before any computation.

Every error names the file, the key (as a path such as ``beams[2].length``) and what
is allowed, so a user can fix the file without reading code.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from modal_model.options import SPECS as MODAL_SPECS
from modal_model.options import ModalOptions, OptionError, validate_option


class SceneError(ValueError):
    def __init__(self, path, key: str, message: str):
        self.path, self.key, self.message = str(path), key, message
        super().__init__(f"{path}: {key}: {message}")


@dataclass(frozen=True)
class BeamSpec:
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
    type: str                    # pin | hinge | clamp
    beam: str                    # the beam whose first end the joint holds (the child of a hinge)
    parent: str | None = None
    at: tuple = (0.0, 0.0)
    rotation: dict = field(default_factory=dict)


@dataclass(frozen=True)
class LoadSpec:
    beam: str
    end: str
    force: tuple
    moment: float
    ramp_time: float


@dataclass(frozen=True)
class Scene:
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
    modal: dict
    fem: dict
    acceptance: dict
    picture_times: tuple = ()

    @property
    def name(self) -> str:
        return Path(self.path).stem

    def beam_index(self, name: str) -> int:
        return [b.name for b in self.beams].index(name)


TOP_KEYS = {"scene", "beams", "joints", "loads", "output", "modal", "fem", "acceptance", "report"}
SCENE_KEYS = {"title": "", "duration": None, "output_interval": None, "gravity": [0.0, -9.81]}
BEAM_KEYS = {"name": None, "length": None, "width": None, "height": None, "youngs_modulus": None, "density": None,
             "material": "elastic", "yield_stress": None, "hardening_modulus": 0.0, "initial_angle": 0.0,
             "initial_angular_velocity": 0.0}
JOINT_KEYS = {"pin": {"type", "beam", "at"}, "hinge": {"type", "parent", "child"},
              "clamp": {"type", "beam", "at", "rotation"}}
ROTATION_KEYS = {"constant": {"kind", "theta0"}, "spin-up": {"kind", "theta0", "omega", "ramp_time"},
                 "harmonic": {"kind", "theta0", "amplitude", "frequency"}}
LOAD_KEYS = {"beam": None, "end": "tip", "force": [0.0, 0.0], "moment": 0.0, "ramp_time": 0.0}
MATERIALS = ("elastic", "elastic-plastic")


class _Reader:
    def __init__(self, path):
        self.path = path

    def fail(self, key, message):
        raise SceneError(self.path, key, message)

    def table(self, value, key, allowed):
        if not isinstance(value, dict):
            self.fail(key, f"must be a table, got {type(value).__name__}")
        for k in value:
            if k not in allowed:
                self.fail(f"{key}.{k}" if key else k,
                          f"unknown key; allowed here: {', '.join(sorted(allowed))}")
        return value

    def number(self, value, key, positive=False, non_negative=False):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(key, f"{value!r} must be a finite number")
        if positive and value <= 0:
            self.fail(key, f"{value!r} must be > 0")
        if non_negative and value < 0:
            self.fail(key, f"{value!r} must be >= 0")
        return float(value)

    def vector(self, value, key):
        if not isinstance(value, list) or len(value) != 2:
            self.fail(key, f"{value!r} must be two numbers [x, y]")
        return tuple(self.number(v, f"{key}[{i}]") for i, v in enumerate(value))

    def string(self, value, key, choices=None):
        if not isinstance(value, str):
            self.fail(key, f"{value!r} must be a string")
        if choices and value not in choices:
            self.fail(key, f"{value!r} is not allowed; choose one of {', '.join(choices)}")
        return value

    def required(self, table, key, prefix):
        if key not in table:
            self.fail(f"{prefix}.{key}" if prefix else key, "is required")
        return table[key]


COMPARED = ("theta", "omega", "w_mid", "M_mid", "eps_p_bot", "eps_p_top")


def _acceptance(r: _Reader, table, n_beams: int) -> dict:
    """``"<quantity>.<metric>" = limit``: an upper bound on |metric| of the modal model against
    the reference, e.g. ``"w_mid_1.max_rel" = 0.1``; ``"energy.modal_rel_residual"`` bounds a
    model's own energy-balance residual."""
    from .compare import ENERGY_METRICS
    from .metrics import METRIC_KEYS as THRESHOLD_METRICS

    r.table(table, "acceptance", set(table))
    quantities = [f"{q}_{i}" for i in range(1, n_beams + 1) for q in COMPARED]
    out = {}
    for key, limit in table.items():
        where = f"acceptance.{key}"
        quantity, _, metric = key.partition(".")
        if quantity == "energy":
            if metric not in ENERGY_METRICS:
                r.fail(where, f"unknown energy metric {metric!r}; choose one of {', '.join(ENERGY_METRICS)}")
        elif quantity not in quantities:
            r.fail(where, f"unknown quantity {quantity!r}; write \"<quantity>.<metric>\" with a quantity among "
                          f"{', '.join(quantities)} or energy")
        elif metric not in THRESHOLD_METRICS:
            r.fail(where, f"unknown metric {metric!r}; choose one of {', '.join(THRESHOLD_METRICS)}")
        out[key] = r.number(limit, where, non_negative=True)
    return out


def load_scene(path) -> Scene:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise SceneError(path, "(file)", f"cannot be read: {e.strerror}") from None
    return parse_scene(text, path)


def parse_scene(text: str, path="<scene>") -> Scene:
    r = _Reader(path)
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(path, "(syntax)", f"not valid TOML: {e}") from None
    r.table(raw, "", TOP_KEYS)
    head = r.table(raw.get("scene", {}), "scene", set(SCENE_KEYS))
    duration = r.number(r.required(head, "duration", "scene"), "scene.duration", positive=True)
    interval = r.number(r.required(head, "output_interval", "scene"), "scene.output_interval", positive=True)
    if interval > duration:
        r.fail("scene.output_interval", f"{interval} must not exceed scene.duration = {duration}")
    gravity = r.vector(head.get("gravity", SCENE_KEYS["gravity"]), "scene.gravity")
    title = r.string(head.get("title", path if isinstance(path, str) else Path(path).stem), "scene.title")

    beams_raw = raw.get("beams")
    if not isinstance(beams_raw, list) or not beams_raw:
        r.fail("beams", "at least one [[beams]] table is required")
    beams = []
    for i, b in enumerate(beams_raw):
        key = f"beams[{i}]"
        r.table(b, key, set(BEAM_KEYS))
        name = r.string(r.required(b, "name", key), f"{key}.name")
        if name in [x.name for x in beams]:
            r.fail(f"{key}.name", f"{name!r} is used by another beam; names must be unique")
        vals = {k: r.number(r.required(b, k, key), f"{key}.{k}", positive=True)
                for k in ("length", "width", "height", "youngs_modulus", "density")}
        material = r.string(b.get("material", "elastic"), f"{key}.material", MATERIALS)
        yield_stress = None
        if material == "elastic-plastic":
            yield_stress = r.number(r.required(b, "yield_stress", key), f"{key}.yield_stress", positive=True)
        elif "yield_stress" in b:
            r.fail(f"{key}.yield_stress", 'only an "elastic-plastic" material has a yield stress')
        hardening = r.number(b.get("hardening_modulus", 0.0), f"{key}.hardening_modulus", non_negative=True)
        beams.append(BeamSpec(name=name, material=material, yield_stress=yield_stress, hardening_modulus=hardening,
                              initial_angle=r.number(b.get("initial_angle", 0.0), f"{key}.initial_angle"),
                              initial_angular_velocity=r.number(b.get("initial_angular_velocity", 0.0),
                                                                f"{key}.initial_angular_velocity"), **vals))
    names = [b.name for b in beams]

    def beam_ref(value, key):
        r.string(value, key)
        if value not in names:
            r.fail(key, f"names no beam; the beams are {', '.join(map(repr, names))}")
        return value

    joints = []
    held = {}
    for i, j in enumerate(raw.get("joints", [])):
        key = f"joints[{i}]"
        if not isinstance(j, dict):
            r.fail(key, "must be a table")
        kind = r.string(r.required(j, "type", key), f"{key}.type", tuple(JOINT_KEYS))
        r.table(j, key, JOINT_KEYS[kind])
        if kind == "hinge":
            parent = beam_ref(r.required(j, "parent", key), f"{key}.parent")
            child = beam_ref(r.required(j, "child", key), f"{key}.child")
            if parent == child:
                r.fail(f"{key}.child", "a hinge joins two different beams")
            spec = JointSpec("hinge", child, parent=parent)
        else:
            beam = beam_ref(r.required(j, "beam", key), f"{key}.beam")
            at = r.vector(j.get("at", [0.0, 0.0]), f"{key}.at")
            rotation = {}
            if kind == "clamp":
                rot = j.get("rotation", {"kind": "constant"})
                if not isinstance(rot, dict):
                    r.fail(f"{key}.rotation", "must be a table such as { kind = \"spin-up\", omega = 4.0, ramp_time = 15.0 }")
                rkind = r.string(rot.get("kind", "constant"), f"{key}.rotation.kind", tuple(ROTATION_KEYS))
                r.table(rot, f"{key}.rotation", ROTATION_KEYS[rkind])
                rotation = {"kind": rkind, "theta0": r.number(rot.get("theta0", 0.0), f"{key}.rotation.theta0")}
                for k in sorted(ROTATION_KEYS[rkind] - {"kind", "theta0"}):
                    rotation[k] = r.number(r.required(rot, k, f"{key}.rotation"), f"{key}.rotation.{k}",
                                           positive=k in ("ramp_time", "frequency"))
            spec = JointSpec(kind, beam, at=at, rotation=rotation)
        if spec.beam in held:
            r.fail(key, f"beam {spec.beam!r} is already held at its first end by joints[{held[spec.beam]}]")
        held[spec.beam] = i
        joints.append(spec)
    for name in names:
        if name not in held:
            r.fail("joints", f"beam {name!r} has no joint at its first end; add a pin, clamp or hinge for it")
    # every chain must reach the ground
    parent_of = {j.beam: j.parent for j in joints}
    for name in names:
        seen, b = set(), name
        while parent_of.get(b):
            if b in seen:
                r.fail("joints", f"the hinges through beam {name!r} form a closed loop; only open chains are supported")
            seen.add(b)
            b = parent_of[b]

    loads = []
    for i, ld in enumerate(raw.get("loads", [])):
        key = f"loads[{i}]"
        r.table(ld, key, set(LOAD_KEYS))
        loads.append(LoadSpec(beam=beam_ref(r.required(ld, "beam", key), f"{key}.beam"),
                              end=r.string(ld.get("end", "tip"), f"{key}.end", ("tip", "root")),
                              force=r.vector(ld.get("force", [0.0, 0.0]), f"{key}.force"),
                              moment=r.number(ld.get("moment", 0.0), f"{key}.moment"),
                              ramp_time=r.number(ld.get("ramp_time", 0.0), f"{key}.ramp_time", non_negative=True)))

    out = r.table(raw.get("output", {}), "output", {"probes"})
    probes = out.get("probes", [0.5])
    if not isinstance(probes, list) or not probes:
        r.fail("output.probes", "must be a list of positions along each beam as fractions of its length")
    probes = tuple(r.number(x, f"output.probes[{i}]") for i, x in enumerate(probes))
    for i, x in enumerate(probes):
        if not 0.0 <= x <= 1.0:
            r.fail(f"output.probes[{i}]", f"{x} must lie in [0, 1] (a fraction of the beam length)")

    modal = r.table(raw.get("modal", {}), "modal", set(MODAL_SPECS))
    checked = {}
    for k, v in modal.items():
        try:
            checked[k] = validate_option(k, v)
        except OptionError as e:
            r.fail(f"modal.{k}", e.message)
    try:
        ModalOptions(**checked)                 # options that are each valid but not together
    except OptionError as e:
        r.fail(f"modal.{e.key}", e.message)
    fem = r.table(raw.get("fem", {}), "fem", set(raw.get("fem", {})))
    acceptance = _acceptance(r, raw.get("acceptance", {}), len(beams))
    report = r.table(raw.get("report", {}), "report", {"pictures_at"})
    pictures = report.get("pictures_at", [duration / 4, duration / 2, duration])
    if not isinstance(pictures, list) or not pictures:
        r.fail("report.pictures_at", "must be a list of instants (s) at which to draw the beams")
    pictures = [r.number(x, f"report.pictures_at[{i}]", non_negative=True) for i, x in enumerate(pictures)]
    for i, x in enumerate(pictures):
        if x > duration:
            r.fail(f"report.pictures_at[{i}]", f"{x} lies after the end of the run (scene.duration = {duration})")
    # on the output grid, so both models draw the same instant (the FE keeps a snapshot per sample)
    pictures = tuple(sorted({round(x / interval) * interval for x in pictures}))
    return Scene(picture_times=pictures, path=str(path), text=text, title=title, duration=duration, output_interval=interval,
                 gravity=gravity, beams=tuple(beams), joints=tuple(joints), loads=tuple(loads), probes=probes,
                 modal=checked, fem=dict(fem), acceptance=dict(acceptance))
