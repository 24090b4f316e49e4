"""A scene's beams, joints and loads in a model library's own description of a system.

The three libraries describe a system alike (Beam, Pin, Hinge, Clamp, EndLoad, System) and share
no code; the scene is translated to each by the same walk, with what differs given: how a beam
and a clamp's rotation are made, and the sequence type the library keeps them in.
"""
from __future__ import annotations


def control_of(scene) -> dict | None:
    """The scene's displacement control with the beam as its index, or None (load control).

    Parameters
    ----------
    scene : Scene
        A static scene.

    Returns
    -------
    dict or None
        The ``[analysis]`` control table (end, component, value) with ``beam`` turned from the
        beam's name into its index in ``scene.beams``; None under load control.
    """
    control = scene.analysis.control
    return None if control is None else {**control, "beam": scene.beam_index(control["beam"])}


def system_of(scene, lib, beam, rotation, sequence=tuple):
    """The scene's system in a model library's own description, ``lib.System``.

    Parameters
    ----------
    scene : Scene
        The scene: beams, joints, loads, gravity, initial angles and rates.
    lib : module
        The library that describes the system: it has ``Pin``, ``Hinge``, ``Clamp``,
        ``EndLoad`` and ``System``, each taking the same fields.
    beam : callable
        ``beam(spec)`` makes the library's beam of a scene beam (``BeamSpec``).
    rotation : callable
        ``rotation(table)`` makes a clamp's prescribed rotation of its scene table.
    sequence : type, optional
        The sequence type the library keeps beams, joints, loads and initial values in.

    Returns
    -------
    object
        ``lib.System`` with the beams in the scene's order, joints and loads referring to them
        by index.
    """
    index = {b.name: i for i, b in enumerate(scene.beams)}
    joints = []
    for j in scene.joints:
        if j.type == "pin":
            joints.append(lib.Pin(index[j.beam], j.at))
        elif j.type == "hinge":
            joints.append(lib.Hinge(index[j.parent], index[j.beam]))
        else:
            joints.append(lib.Clamp(index[j.beam], j.at, rotation(j.rotation)))
    loads = [lib.EndLoad(index[ld.beam], ld.end, ld.force, ld.moment, ld.ramp_time) for ld in scene.loads]
    return lib.System(beams=sequence(beam(b) for b in scene.beams), joints=sequence(joints), loads=sequence(loads),
                      gravity=scene.gravity, initial_angles=sequence(b.initial_angle for b in scene.beams),
                      initial_angular_velocities=sequence(b.initial_angular_velocity for b in scene.beams))
