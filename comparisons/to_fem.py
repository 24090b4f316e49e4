"""A scene becomes the finite-element reference's inputs: a System and FEOptions."""
from __future__ import annotations

from dataclasses import fields

import fem_reference as fe

from .histories import rotation_history
from .scene import Scene, SceneError


def fem_option_names() -> set[str]:
    return {f.name for f in fields(fe.FEOptions)}


def fem_options(scene: Scene, **overrides) -> fe.FEOptions:
    values = {**scene.fem, **overrides}
    resolution = values.pop("resolution", "default")
    allowed = fem_option_names() | {"resolution"}
    for key, value in values.items():
        if key not in allowed:
            raise SceneError(scene.path, f"fem.{key}", f"unknown option; allowed: {', '.join(sorted(allowed))}")
        default = getattr(fe.FEOptions, key, None)
        if isinstance(default, bool) != isinstance(value, bool) or (
                isinstance(default, (int, float)) and not isinstance(value, (int, float))):
            raise SceneError(scene.path, f"fem.{key}", f"{value!r} must be of the type of its default {default!r}")
    if resolution == "reference":
        return fe.FEOptions.reference_resolution(**values)
    if resolution != "default":
        raise SceneError(scene.path, "fem.resolution", f"{resolution!r} is not allowed; choose default or reference")
    return fe.FEOptions(**values)


def fem_system(scene: Scene) -> fe.System:
    index = {b.name: i for i, b in enumerate(scene.beams)}
    beams = [fe.Beam(b.length, b.width, b.height, b.youngs_modulus, b.density, yield_stress=b.yield_stress,
                     hardening_modulus=b.hardening_modulus) for b in scene.beams]
    joints = []
    for j in scene.joints:
        if j.type == "pin":
            joints.append(fe.Pin(index[j.beam], j.at))
        elif j.type == "hinge":
            joints.append(fe.Hinge(index[j.parent], index[j.beam]))
        else:
            joints.append(fe.Clamp(index[j.beam], j.at, rotation_history(j.rotation)))
    loads = [fe.EndLoad(index[ld.beam], ld.end, ld.force, ld.moment, ld.ramp_time) for ld in scene.loads]
    return fe.System(beams, joints, loads, gravity=scene.gravity,
                     initial_angles=[b.initial_angle for b in scene.beams],
                     initial_angular_velocities=[b.initial_angular_velocity for b in scene.beams])


def run_fem(scene: Scene, progress=None, snapshot_times=(), **overrides) -> fe.FEResult:
    """The FE reference keeps a snapshot at every output sample; ``snapshot_times`` picks from them later."""
    return fe.simulate(fem_system(scene), scene.duration, scene.output_interval, fem_options(scene, **overrides),
                       progress=progress, probes=scene.probes)
