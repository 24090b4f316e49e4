"""A scene becomes the finite-element reference's inputs: a System and FEOptions."""
from __future__ import annotations

import time

import fem_reference as fe

from .histories import rotation_history
from .reader import Scene, SceneError, fem_options_from
from .to_modal import control_of


def fem_options(scene: Scene, **overrides) -> fe.FEOptions:
    """The scene's [fem] options (checked when it loaded), with overrides checked by the same table."""
    try:
        return fem_options_from({**scene.fem, **overrides})
    except fe.OptionError as e:
        raise SceneError(scene.path, f"fem.{e.key}", e.message) from None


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
    if scene.analysis.static:
        return run_fem_static(scene, progress=progress, **overrides)
    return fe.simulate(fem_system(scene), scene.duration, scene.output_interval, fem_options(scene, **overrides),
                       progress=progress, probes=scene.probes)


def run_fem_static(scene: Scene, progress=None, **overrides) -> fe.FEResult:
    """The static solver's curve as a result: ``t`` the step fractions, the series at each."""
    options = fem_options(scene, **overrides)
    static_solve = fe.static_solve          # its first use imports the FE model: no part of the solve's time
    wall0 = time.perf_counter()
    res = static_solve(fem_system(scene), options, load_steps=scene.analysis.load_steps,
                       control=control_of(scene), probes=scene.probes, progress=progress)
    wall = time.perf_counter() - wall0
    done = res.steps[-1] if len(res.steps) else 0.0
    return fe.FEResult(t=res.steps, series=res.series, status=res.status,
                       t_fail=None if res.converged else float(done), validity=res.validity,
                       stats={"wall_time": wall, "steps": len(res.steps) - 1},
                       metadata={"analysis": "static", "abscissa": "load_factor" if scene.analysis.control is None
                                 else "control_fraction", "probes": list(scene.probes), "validity": res.validity})
