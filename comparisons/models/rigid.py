"""The rigid-body limit (``rigid_model``) behind the protocol: the scene's beams as rigid bars on
the same joints, under the same loads: what flexibility changes."""
from __future__ import annotations

from ..quantities import LOAD_FACTOR
from .protocol import Model, OptionDoc, OptionProblem, RunOutput, as_option_problems, per_beam_columns
from .systems import system_of

DYNAMIC_COLUMNS = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_load", "E_numerical", "E_total")
STATIC_COLUMNS = DYNAMIC_COLUMNS + (LOAD_FACTOR,)


def rigid_system(scene):
    """The scene's system in the rigid model's description.

    Parameters
    ----------
    scene : Scene
        The scene.

    Returns
    -------
    rigid_model.System
        Its beams as rigid bars (length, section, density; the material is kept but never read),
        joints, loads, gravity and initial state, clamp rotations as ``RotationHistory``.
    """
    import rigid_model as rm
    return system_of(scene, rm, lambda b: rm.Beam(b.length, b.width, b.height, b.youngs_modulus, b.density),
                     lambda table: rm.RotationHistory(**table))


def _named():
    from rigid_model.options import OptionError
    return as_option_problems(OptionError)


class RigidModel(Model):
    """The rigid-body limit (``rigid_model``) as a model of the protocol: ``MODEL``, named "rigid".

    Its options are ``RigidOptions``'s (the integrator and its tolerances). It solves dynamics
    and load-controlled statics; a scene under displacement control is refused (``(analysis)``),
    since a rigid bar has no displacement to control.
    """
    name = "rigid"
    title = "rigid bodies"
    description = "the rigid-body limit: rigid bars on the same joints and loads, no deformation, no plasticity"

    def options(self):
        from rigid_model.options import SPECS
        return {k: OptionDoc(k, s.default, s.doc) for k, s in SPECS.items()}

    def check_options(self, scene, values):
        from rigid_model.options import RigidOptions, validate_option
        with _named():
            checked = {k: validate_option(k, v) for k, v in values.items()}
            RigidOptions(**checked)
        if scene.analysis.static and scene.analysis.control is not None:
            raise OptionProblem("(analysis)", "a rigid bar has no displacement to control; the rigid model "
                                              "solves load-controlled statics only")
        return checked

    def columns(self, scene):
        return per_beam_columns(scene) + (STATIC_COLUMNS if scene.analysis.static else DYNAMIC_COLUMNS)

    def resolved_options(self, scene, overrides):
        from rigid_model.options import RigidOptions
        with _named():
            return RigidOptions(**{**scene.options_of("rigid"), **overrides}).as_dict()

    def run(self, scene, overrides, progress=None, snapshot_times=()):
        import rigid_model as rm

        with _named():
            options = rm.RigidOptions(**{**scene.options_of("rigid"), **overrides})
        if scene.analysis.static:
            if scene.analysis.control is not None:
                raise OptionProblem("(analysis)", "a rigid bar has no displacement to control")
            res = rm.solve_static(rigid_system(scene), options, load_steps=scene.analysis.load_steps,
                                  probes=scene.probes, progress=progress)
        else:
            res = rm.simulate(rigid_system(scene), scene.duration, scene.output_interval, options,
                              probes=scene.probes, progress=progress)
        return RunOutput(t=res.t, series=dict(res.series), status=res.status, t_fail=res.t_fail,
                         validity=res.validity, violation=res.violation, stats=dict(res.stats),
                         metadata=dict(res.metadata), options=options.as_dict())

    def relative_cost(self, scene, overrides):
        return 0.02 * scene.duration * len(scene.beams)


MODEL = RigidModel()
