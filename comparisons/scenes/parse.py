"""A scene file read and checked whole: ``load_scene`` reads the file, ``parse_scene`` checks its
text section by section, in a fixed order (a section's checks may use what an earlier one
found: the joints and loads name beams, the report's instants lie within the duration).

Every error names the file, the key (as a path such as ``beams[2].length``) and what is allowed,
so a user can fix the file without reading code.
"""
from __future__ import annotations

import tomllib
from dataclasses import replace
from pathlib import Path
from typing import NamedTuple

from .. import registry
from .catalogue import bundled_scenes, scene_file
from .checks import Checker
from .schema import (BEAM_KEYS, EXPECTATIONS, JOINT_KEYS, LOAD_KEYS, MATERIALS, MAX_PICTURES, MAX_PROBES, ROTATION_KEYS,
                     SCENE_KEYS, TOP_KEYS, Analysis, BeamSpec, JointSpec, LoadSpec, Scene, SceneError)
from .sections import (acceptance_limits, analysis_settings, checked_options, model_sections,
                       output_sample_count)


def load_scene(path) -> Scene:
    """The scene of a file path, or of a bundled scene's name (``beamval scenes`` lists them).

    Parameters
    ----------
    path : str or os.PathLike
        A scene file, or the name of a bundled scene or hard case (``hard/<name>``).

    Returns
    -------
    Scene
        The scene, checked whole (``parse_scene``).

    Raises
    ------
    SceneError
        For a file that is missing, unreadable or not UTF-8 (key ``(file)``), and for every
        problem ``parse_scene`` finds.
    """
    path = scene_file(path)
    if not path.exists():
        raise SceneError(path, "(file)", "no such file, and no bundled scene has that name; the bundled ones are "
                                         + ", ".join(bundled_scenes()) + ", and the hard cases hard/...")
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise SceneError(path, "(file)", f"cannot be read: {e.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SceneError(path, "(file)", f"is not UTF-8 text (byte {e.start} is {raw[e.start]:#04x}); "
                                         "save it as UTF-8") from None
    return parse_scene(text, path)


def parse_scene(text: str, path="<scene>") -> Scene:
    """The scene a TOML text describes, checked whole before any computation.

    Parameters
    ----------
    text : str
        The scene file's text.
    path : str or os.PathLike
        Where the text came from: every SceneError names it, and a file's stem is the default
        title.

    Returns
    -------
    Scene
        With each model section's options as that model checked them.

    Raises
    ------
    SceneError
        At the first problem, in the order of the sections below.
    """
    check = Checker(path)
    raw = _toml_tables(text, path)
    if not all(k in TOP_KEYS or registry.is_model(k) for k in raw):      # only then the full list is needed
        check.table(raw, "", TOP_KEYS | set(registry.names()))
    # the analysis first: a static scene has no time, which changes what [scene] may hold
    analysis = analysis_settings(check, raw.get("analysis", {}))
    header = _scene_header(check, raw.get("scene", {}), analysis, path)
    beams = _beams(check, raw.get("beams"))
    names = [b.name for b in beams]
    joints = _joints(check, raw.get("joints", []), names)
    loads = _loads(check, raw.get("loads", []), names)
    probes = _output_probes(check, raw.get("output", {}))
    _analysis_control_target(check, analysis, names, joints)
    sections = model_sections(check, raw)
    acceptance = acceptance_limits(check, raw.get("acceptance", {}), beams, probes, analysis.static)
    pictures = _report_picture_times(check, raw.get("report", {}), header, analysis.static)
    scene = Scene(picture_times=pictures, analysis=analysis, path=str(path), text=text, title=header.title,
                  duration=header.duration, output_interval=header.output_interval, gravity=header.gravity,
                  beams=tuple(beams), joints=tuple(joints), loads=tuple(loads), probes=probes,
                  model_options=sections, acceptance=acceptance, expect=header.expect)
    # a model checks its options against the scene they belong to, so only once the scene is whole
    checked = {name: checked_options(scene, name, {}, path) for name in sections}
    return replace(scene, model_options=checked)


def _toml_tables(text: str, path) -> dict:
    """The text's TOML as nested tables; a SceneError (key ``(syntax)``) where it is not TOML."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(path, "(syntax)", f"not valid TOML: {e}") from None


class _Header(NamedTuple):
    """What ``[scene]`` says, checked; a static scene's time is its load-step fraction 0 .. 1."""
    title: str
    duration: float
    output_interval: float
    gravity: tuple
    expect: str | None


def _scene_header(check: Checker, table, analysis: Analysis, path) -> _Header:
    """The ``[scene]`` section: the run's time and output grid, gravity and title."""
    head = check.table(table, "scene", set(SCENE_KEYS))
    if analysis.static:
        # the series run over the step fraction 0 .. 1, one sample per load step
        for k in ("duration", "output_interval"):
            if k in head:
                check.fail(f"scene.{k}", "a static scene has no time; remove it (analysis.load_steps sets the steps)")
        duration, interval = 1.0, 1.0 / analysis.load_steps
    else:
        duration = check.number(check.required(head, "duration", "scene"), "scene.duration", "scene.duration")
        interval = check.number(check.required(head, "output_interval", "scene"), "scene.output_interval",
                                "scene.output_interval")
        output_sample_count(check, duration, interval)       # a check only: the scene keeps the interval
    gravity = check.vector(head.get("gravity", SCENE_KEYS["gravity"]), "scene.gravity", "scene.gravity")
    title = check.name(head.get("title", path if isinstance(path, str) else Path(path).stem), "scene.title")
    expect = check.string(head["expect"], "scene.expect", tuple(EXPECTATIONS)) if "expect" in head else None
    return _Header(title, duration, interval, gravity, expect)


def _beams(check: Checker, tables) -> list[BeamSpec]:
    """The ``[[beams]]`` tables: at least one, each name used once."""
    if not isinstance(tables, list) or not tables:
        check.fail("beams", "at least one [[beams]] table is required")
    beams = []
    for i, table in enumerate(tables):
        beams.append(_beam(check, table, f"beams[{i}]", [b.name for b in beams]))
    return beams


def _beam(check: Checker, table, key: str, names_taken: list[str]) -> BeamSpec:
    """One ``[[beams]]`` table, at ``key``; ``names_taken`` are the earlier beams' names."""
    check.table(table, key, set(BEAM_KEYS))
    name = check.name(check.required(table, "name", key), f"{key}.name")
    if not name.strip():
        check.fail(f"{key}.name", "is empty; give the beam a name")
    if name in names_taken:
        check.fail(f"{key}.name", f"{name!r} is used by another beam; names must be unique")
    vals = {k: check.number(check.required(table, k, key), f"{key}.{k}", f"beams.{k}")
            for k in ("length", "width", "height", "youngs_modulus", "density")}
    for k in ("width", "height"):
        if vals[k] > vals["length"]:
            check.fail(f"{key}.{k}", f"{vals[k]:g} m exceeds the length {vals['length']:g} m; a beam model "
                                     "needs a slender beam")
    material = check.string(table.get("material", "elastic"), f"{key}.material", MATERIALS)
    yield_stress = None
    if material == "elastic-plastic":
        yield_stress = check.number(check.required(table, "yield_stress", key), f"{key}.yield_stress",
                                    "beams.yield_stress")
        if yield_stress > 0.1 * vals["youngs_modulus"]:
            check.fail(f"{key}.yield_stress", f"{yield_stress:g} Pa is a yield strain of "
                                              f"{yield_stress / vals['youngs_modulus']:.3g}; at most 0.1 "
                                              "(youngs_modulus / 10) is allowed")
    elif "yield_stress" in table:
        check.fail(f"{key}.yield_stress", 'only an "elastic-plastic" material has a yield stress')
    hardening = check.number(table.get("hardening_modulus", 0.0), f"{key}.hardening_modulus",
                             "beams.hardening_modulus")
    initial_angle = check.number(table.get("initial_angle", 0.0), f"{key}.initial_angle", "beams.initial_angle")
    initial_angular_velocity = check.number(table.get("initial_angular_velocity", 0.0),
                                            f"{key}.initial_angular_velocity", "beams.initial_angular_velocity")
    return BeamSpec(name=name, material=material, yield_stress=yield_stress, hardening_modulus=hardening,
                    initial_angle=initial_angle, initial_angular_velocity=initial_angular_velocity, **vals)


def _beam_reference(check: Checker, value, key: str, names: list[str]) -> str:
    """A value at ``key`` that names one of the scene's beams."""
    check.string(value, key)
    if value not in names:
        check.fail(key, f"names no beam; the beams are {', '.join(map(repr, names))}")
    return value


def _joints(check: Checker, tables, names: list[str]) -> list[JointSpec]:
    """The ``[[joints]]`` tables: exactly one holds each beam's first end, and the hinges form
    open chains that reach the ground."""
    if not isinstance(tables, list):
        check.fail("joints", "must be a list of [[joints]] tables")
    joints = []
    held = {}                    # a beam's name -> the index of the joint that holds its first end
    for i, table in enumerate(tables):
        key = f"joints[{i}]"
        spec = _joint(check, table, key, names)
        if spec.beam in held:
            check.fail(key, f"beam {spec.beam!r} is already held at its first end by joints[{held[spec.beam]}]")
        held[spec.beam] = i
        joints.append(spec)
    for name in names:
        if name not in held:
            check.fail("joints", f"beam {name!r} has no joint at its first end; add a pin, clamp or hinge for it")
    # every chain must reach the ground
    parent_of = {j.beam: j.parent for j in joints}
    for name in names:
        seen, b = set(), name
        while parent_of.get(b):
            if b in seen:
                check.fail("joints", f"the hinges through beam {name!r} form a closed loop; only open chains "
                                     "are supported")
            seen.add(b)
            b = parent_of[b]
    return joints


def _joint(check: Checker, table, key: str, names: list[str]) -> JointSpec:
    """One ``[[joints]]`` table, at ``key``: a hinge between two beams, or a pin or clamp at a point."""
    if not isinstance(table, dict):
        check.fail(key, "must be a table")
    kind = check.string(check.required(table, "type", key), f"{key}.type", tuple(JOINT_KEYS))
    check.table(table, key, JOINT_KEYS[kind])
    if kind == "hinge":
        parent = _beam_reference(check, check.required(table, "parent", key), f"{key}.parent", names)
        child = _beam_reference(check, check.required(table, "child", key), f"{key}.child", names)
        if parent == child:
            check.fail(f"{key}.child", "a hinge joins two different beams")
        return JointSpec("hinge", child, parent=parent)
    beam = _beam_reference(check, check.required(table, "beam", key), f"{key}.beam", names)
    at = check.vector(table.get("at", [0.0, 0.0]), f"{key}.at", "joints.at")
    rotation = {}
    if kind == "clamp":
        rotation = _clamp_rotation(check, table.get("rotation", {"kind": "constant"}), f"{key}.rotation")
    return JointSpec(kind, beam, at=at, rotation=rotation)


def _clamp_rotation(check: Checker, table, key: str) -> dict:
    """A clamp's ``rotation`` table, at ``key``: its kind, theta0 and the kind's own numbers."""
    if not isinstance(table, dict):
        check.fail(key, "must be a table such as { kind = \"spin-up\", omega = 4.0, ramp_time = 15.0 }")
    kind = check.string(table.get("kind", "constant"), f"{key}.kind", tuple(ROTATION_KEYS))
    check.table(table, key, ROTATION_KEYS[kind])
    rotation = {"kind": kind, "theta0": check.number(table.get("theta0", 0.0), f"{key}.theta0",
                                                     "joints.rotation.theta0")}
    for k in sorted(ROTATION_KEYS[kind] - {"kind", "theta0"}):
        rotation[k] = check.number(check.required(table, k, key), f"{key}.{k}", f"joints.rotation.{k}")
    return rotation


def _loads(check: Checker, tables, names: list[str]) -> list[LoadSpec]:
    """The ``[[loads]]`` tables, each on an end of a named beam."""
    if not isinstance(tables, list):
        check.fail("loads", "must be a list of [[loads]] tables")
    loads = []
    for i, table in enumerate(tables):
        key = f"loads[{i}]"
        check.table(table, key, set(LOAD_KEYS))
        loads.append(LoadSpec(beam=_beam_reference(check, check.required(table, "beam", key), f"{key}.beam", names),
                              end=check.string(table.get("end", "tip"), f"{key}.end", ("tip", "root")),
                              force=check.vector(table.get("force", [0.0, 0.0]), f"{key}.force", "loads.force"),
                              moment=check.number(table.get("moment", 0.0), f"{key}.moment", "loads.moment"),
                              ramp_time=check.number(table.get("ramp_time", 0.0), f"{key}.ramp_time",
                                                     "loads.ramp_time")))
    return loads


def _output_probes(check: Checker, table) -> tuple:
    """The ``[output]`` section's probes: positions along each beam, as fractions of its length."""
    out = check.table(table, "output", {"probes"})
    return tuple(check.number_list(out.get("probes", [0.5]), "output.probes", "output.probes", MAX_PROBES,
                                   "positions along each beam as fractions of its length"))


def _analysis_control_target(check: Checker, analysis: Analysis, names: list[str], joints: list[JointSpec]):
    """A static analysis's controlled beam end, which only the beams and joints can check: a
    beam of the scene, and a root only where a hinge (not the ground) holds it."""
    if analysis.control is None:
        return
    control = analysis.control
    _beam_reference(check, control["beam"], "analysis.control.beam", names)
    if control["end"] == "root" and next(j for j in joints if j.beam == control["beam"]).type != "hinge":
        check.fail("analysis.control.end", f"the root of {control['beam']!r} is held by its joint; control its tip")


def _report_picture_times(check: Checker, table, header: _Header, static: bool) -> tuple:
    """The ``[report]`` section's instants at which to draw the beams, on the output grid."""
    report = check.table(table, "report", {"pictures_at"})
    if static and "pictures_at" in report:
        check.fail("report.pictures_at", "a static scene is drawn at its final load step; remove pictures_at")
    duration, interval = header.duration, header.output_interval
    pictures = check.number_list(report.get("pictures_at", [duration / 4, duration / 2, duration]),
                                 "report.pictures_at", "report.pictures_at", MAX_PICTURES,
                                 "instants (s) at which to draw the beams")
    for i, x in enumerate(pictures):
        if x > duration:
            check.fail(f"report.pictures_at[{i}]", f"{x} lies after the end of the run (scene.duration = {duration})")
    # on the output grid, so both models draw the same instant (the FE keeps a snapshot per sample)
    pictures = tuple(sorted({round(x / interval) * interval for x in pictures}))
    if static:
        pictures = (1.0,)
    return pictures
