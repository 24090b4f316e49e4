"""A scene becomes the modal model's inputs: a System and ModalOptions."""
from __future__ import annotations

from contextlib import contextmanager

import modal_model as mm
from modal_model.options import OptionError

from .reader import Scene, SceneError


def modal_system(scene: Scene) -> mm.System:
    index = {b.name: i for i, b in enumerate(scene.beams)}
    beams = tuple(mm.Beam(b.length, b.width, b.height, b.youngs_modulus, b.density,
                          yield_stress=b.yield_stress, hardening_modulus=b.hardening_modulus) for b in scene.beams)
    joints = []
    for j in scene.joints:
        if j.type == "pin":
            joints.append(mm.Pin(index[j.beam], j.at))
        elif j.type == "hinge":
            joints.append(mm.Hinge(index[j.parent], index[j.beam]))
        else:
            joints.append(mm.Clamp(index[j.beam], j.at, mm.RotationHistory(**j.rotation)))
    loads = tuple(mm.EndLoad(index[ld.beam], ld.end, ld.force, ld.moment, ld.ramp_time) for ld in scene.loads)
    return mm.System(beams=beams, joints=tuple(joints), loads=loads, gravity=scene.gravity,
                     initial_angles=tuple(b.initial_angle for b in scene.beams),
                     initial_angular_velocities=tuple(b.initial_angular_velocity for b in scene.beams))


def modal_options(scene: Scene, **overrides) -> mm.ModalOptions:
    return mm.ModalOptions(**{**scene.modal, **overrides})


def control_of(scene: Scene) -> dict | None:
    """The scene's displacement control with the beam as its index, or None (load control)."""
    control = scene.analysis.control
    return None if control is None else {**control, "beam": scene.beam_index(control["beam"])}


@contextmanager
def _named_in(scene: Scene):
    """An option the model refuses once it sees the system (say, a grid too coarse for the modes of an
    elastic-plastic beam) is refused as the scene's own key is, naming the file."""
    try:
        yield
    except OptionError as e:
        raise SceneError(scene.path, f"modal.{e.key}", e.message) from None


def run_modal(scene: Scene, progress=None, snapshot_times=(), **overrides) -> mm.ModalResult:
    with _named_in(scene):
        return _run_modal(scene, progress, snapshot_times, **overrides)


def _run_modal(scene: Scene, progress=None, snapshot_times=(), **overrides) -> mm.ModalResult:
    if scene.analysis.static:
        from modal_model.statics import solve_static
        return solve_static(modal_system(scene), modal_options(scene, **overrides),
                            load_steps=scene.analysis.load_steps, control=control_of(scene), probes=scene.probes,
                            progress=progress)
    return mm.simulate(modal_system(scene), scene.duration, scene.output_interval,
                       modal_options(scene, **overrides), probes=scene.probes, progress=progress,
                       snapshot_times=snapshot_times)


def estimate_modal(scene: Scene, **overrides):
    """The cost of ``run_modal`` on a dynamic scene, estimated before it runs (modal_model.cost)."""
    from modal_model.cost import estimate
    with _named_in(scene):
        return estimate(modal_system(scene), scene.duration, scene.output_interval, modal_options(scene, **overrides),
                        probes=scene.probes, snapshot_times=scene.picture_times)


def cheaper_modal(scene: Scene, current, **overrides) -> list:
    """Cheaper options for a dynamic scene's modal run, each estimated (modal_model.cost.cheaper_choices)."""
    from modal_model.cost import cheaper_choices
    return cheaper_choices(modal_system(scene), scene.duration, scene.output_interval,
                           modal_options(scene, **overrides), probes=scene.probes,
                           snapshot_times=scene.picture_times, current=current)
