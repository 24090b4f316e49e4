"""The modal model (``modal_model``) behind the protocol: a scene becomes a System and
ModalOptions, a ModalResult becomes a RunOutput."""
from __future__ import annotations

from ..quantities import LOAD_FACTOR
from .protocol import Model, OptionDoc, RunOutput, as_option_problems, per_beam_columns
from .systems import control_of, system_of

# besides each beam's columns: the energies of MODEL.md section 4, with E_load the work of the end
# loads and clamps; a static solve has no numerical dissipation, and its abscissa is the load factor
DYNAMIC_COLUMNS = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_load", "E_numerical", "E_total")
STATIC_COLUMNS = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_load", LOAD_FACTOR)


def modal_system(scene):
    """The modal model's System of a scene: its beams, joints, loads, gravity and initial state.

    Parameters
    ----------
    scene : Scene
        The scene.

    Returns
    -------
    modal_model.System
        The same system in the modal model's terms (``systems.system_of``).
    """
    import modal_model as mm
    return system_of(scene, mm, lambda b: mm.Beam(b.length, b.width, b.height, b.youngs_modulus, b.density,
                                                  yield_stress=b.yield_stress, hardening_modulus=b.hardening_modulus),
                     lambda table: mm.RotationHistory(**table))


def modal_options(scene, **overrides):
    """The modal model's options of a scene: its ``[modal]`` section with ``overrides`` over it.

    Parameters
    ----------
    scene : Scene
        The scene.
    **overrides
        Option values over the scene's own.

    Returns
    -------
    modal_model.ModalOptions
        The options, validated.

    Raises
    ------
    modal_model.OptionError
        When a value is not allowed, or the values are not allowed together.
    """
    from modal_model.options import ModalOptions
    return ModalOptions(**{**scene.options_of("modal"), **overrides})


def _named():
    from modal_model.options import OptionError
    return as_option_problems(OptionError)


class ModalModel(Model):
    """The modal model (``modal_model``) behind the model protocol, registered as "modal".

    Its options are ``modal_model.options.SPECS``; a dynamic scene runs ``modal_model.simulate``,
    a static one ``modal_model.statics.solve_static``. Its runs can be estimated beforehand
    (``modal_model.cost``), and it offers the study presets "modes" and "basis".
    """

    name = "modal"
    title = "modal model"
    description = "assumed-mode floating-frame model (MODEL.md section 2): modes, stiffening, fibre grid"
    compile_seconds = 30.0

    def options(self):
        from modal_model.options import SPECS
        return {k: OptionDoc(k, list(s.default) if isinstance(s.default, tuple) else s.default, s.doc)
                for k, s in SPECS.items()}

    def check_options(self, scene, values):
        from modal_model.options import ModalOptions, validate_option
        with _named():
            checked = {k: validate_option(k, v) for k, v in values.items()}
            ModalOptions(**checked)                 # options that are each valid but not together
        return checked

    def resolved_options(self, scene, overrides):
        import json
        with _named():
            return json.loads(json.dumps(modal_options(scene, **overrides).as_dict()))

    def columns(self, scene):
        return per_beam_columns(scene) + (STATIC_COLUMNS if scene.analysis.static else DYNAMIC_COLUMNS)

    def run(self, scene, overrides, progress=None, snapshot_times=()):
        import modal_model as mm

        with _named():
            if scene.analysis.static:
                from modal_model.statics import solve_static
                res = solve_static(modal_system(scene), modal_options(scene, **overrides),
                                   load_steps=scene.analysis.load_steps, control=control_of(scene),
                                   probes=scene.probes, progress=progress)
            else:
                res = mm.simulate(modal_system(scene), scene.duration, scene.output_interval,
                                  modal_options(scene, **overrides), probes=scene.probes, progress=progress,
                                  snapshot_times=snapshot_times)
        snapshots = None
        if res.snapshots:
            s = res.snapshots
            snapshots = {"t": s["t"], "x_ref": list(s["x_ref"]), "position": list(s["position"]),
                         "eps_p": list(s["eps_p"])}
        return RunOutput(t=res.t, series=dict(res.series), status=res.status, t_fail=res.t_fail,
                         validity=res.validity, violation=res.violation, stats=dict(res.stats),
                         metadata=dict(res.metadata), options=dict(res.metadata["options"]), snapshots=snapshots)

    def estimate(self, scene, overrides):
        if scene.analysis.static:
            return None
        from modal_model.cost import estimate
        with _named():
            return estimate(modal_system(scene), scene.duration, scene.output_interval,
                            modal_options(scene, **overrides), probes=scene.probes, snapshot_times=scene.picture_times)

    def cheaper(self, scene, current, overrides) -> list:
        """Cheaper options for a dynamic scene's run, each estimated (modal_model.cost.cheaper_choices).

        Parameters
        ----------
        scene : Scene
            A dynamic scene.
        current : modal_model.CostEstimate
            The run's own estimate.
        overrides : dict
            Option values over the scene's own.

        Returns
        -------
        list of modal_model.cost.Choice
            The cheaper choices, cheapest first.
        """
        from modal_model.cost import cheaper_choices
        return cheaper_choices(modal_system(scene), scene.duration, scene.output_interval,
                               modal_options(scene, **overrides), probes=scene.probes,
                               snapshot_times=scene.picture_times, current=current)

    def explain_estimate(self, scene, estimate, limit, overrides):
        from modal_model.cost import duration_text, responsible

        choices = self.cheaper(scene, estimate, overrides)
        key, value = responsible(estimate, modal_options(scene, **overrides), choices)
        shown = f"[{', '.join(map(str, value))}]" if isinstance(value, tuple) else f"{value!r}" \
            if isinstance(value, str) else f"{value:g}" if isinstance(value, float) else f"{value}"
        mode = estimate.mode
        if key in ("axial_modes", "transverse_modes") and mode is not None and mode.option == key:
            what = (f"{shown} puts {mode.family} mode {mode.number} of beam {mode.beam + 1} (omega = "
                    f"{mode.omega:.3g} rad/s) into the run, and {estimate.why().partition(' at ')[0]} "
                    f"holds its step to {estimate.step:.2g} s")
        elif key == "max_step":
            what = f"{shown} s holds the step"
        else:
            what = (f"{shown} makes a right-hand side cost {estimate.seconds_per_rhs * 1e6:.3g} us and a step's "
                    f"commit {estimate.seconds_per_step * 1e6:.3g} us, at steps limited by {estimate.why()}")
        cost = (f"the run is estimated at {estimate.steps:.2g} steps, about {duration_text(estimate.seconds)}, "
                f"above the limit of {duration_text(limit)}")
        return key, what, cost, "; ".join(c.describe() for c in choices)

    def relative_cost(self, scene, overrides):
        plastic = any(b.material == "elastic-plastic" for b in scene.beams)
        return scene.duration * len(scene.beams) * (2.5 if plastic else 1.0)

    def study_presets(self):
        return {"modes": ("a sparse design around the scene's own options: modes, grid, stiffening, axial "
                          "treatment, tolerances, one factor at a time", modes_design),
                "basis": ("the basis beside the paper's modes: transverse modes 3 / 6 / 10 against static "
                          "correction off / on against local functions 0 / 4 / 8 / 16, on a plastic grid "
                          "fine enough not to limit (docs/bases.md)", basis_design)}

    def benchmark(self, duration, repeat):
        from . import modal_bench
        rows = modal_bench.bench_modal(lambda scene, **o: self.run(scene, o), duration=duration, repeat=repeat)
        return modal_bench.table(rows), rows

    def baseline_step(self, scene, duration):
        """Half the mean step the scene's own options take, made a whole fraction of the output interval.

        Stability and accuracy then follow the scene. It is 0 for statics and for Radau, whose
        Newton iterations the error tolerance steers.

        Parameters
        ----------
        scene : Scene
            The scene.
        duration : float
            The simulated time (s) of the short run that measures the mean step.

        Returns
        -------
        float
            The step (s), output_interval / k for a whole k; 0 where there is none.
        """
        from dataclasses import replace

        import numpy as np

        if scene.analysis.static:
            return 0.0
        short = replace(scene, duration=duration, picture_times=())
        res = self.run(short, {})
        if res.options.get("integrator") == "radau" or not res.stats.get("steps"):
            return 0.0
        mean = short.duration / res.stats["steps"]
        return short.output_interval / int(np.ceil(2.0 * short.output_interval / mean))

    def fixed_step_overrides(self, step):
        """The options of fixed steps: every step accepted (rtol = atol = 1) at max_step.

        No error ratio near 1 then decides whether a step is taken, so a change in the last bit
        stays a change in the last bits instead of another step sequence (which moves an
        elasto-plastic run by 1e-4 of its peak).

        Parameters
        ----------
        step : float
            The fixed step (s); 0 for none.

        Returns
        -------
        dict
            rtol, atol and max_step; empty for a step of 0.
        """
        return {"rtol": 1.0, "atol": 1.0, "max_step": step} if step > 0 else {}


def modes_design(scene) -> list[dict]:
    """The ``modes`` preset: a sparse design around the scene's own options, one factor at a time.

    Transverse modes 1 to 10, axial modes 1 to 5, the grid from coarse to fine, every stiffening
    level and axial treatment, two tolerances, plus the modes against the grid (the two that set
    the plastic strain); the scene's own options first.

    Parameters
    ----------
    scene : Scene
        The scene (the design is the same for every scene).

    Returns
    -------
    list of dict
        Each point's option overrides; the first, empty, is the scene's own options.
    """
    designs = [{}]
    designs += [{"transverse_modes": n} for n in (1, 2, 3, 4, 6, 8, 10)]
    designs += [{"axial_modes": n} for n in (1, 2, 5)]
    designs += [{"grid": g} for g in ([10, 5], [40, 20], [80, 40])]
    designs += [{"transverse_modes": n, "grid": [40, 20]} for n in (6, 10)]
    designs += [{"stiffening": s} for s in ("none", "full")]
    designs += [{"axial": a} for a in ("quasi-static", "rigid")]
    designs += [{"rtol": r} for r in (1e-5, 1e-9)]
    return designs


BASIS_MODES = (3, 6, 10)
BASIS_LOCAL = (0, 4, 8, 16)
# cell columns and layers of the basis study's grid, at least (docs/bases.md: how far the grid still moves
# the plastic strain there); the columns are rounded up to a multiple of twice the largest local count
BASIS_GRID = (96, 20)


def basis_design(scene) -> list[dict]:
    """The ``basis`` preset: the modes against static correction against local functions.

    Every combination of ``BASIS_MODES`` transverse modes, static correction off and on, and
    ``BASIS_LOCAL`` local functions.

    Parameters
    ----------
    scene : Scene
        The scene; where a beam is elastic-plastic, every point runs on a grid of at least
        ``BASIS_GRID`` cells (the scene's own where finer), its columns a multiple of 32 so that every
        local function's knots are cell boundaries (``modal_model.model.columns_off_the_knots``).

    Returns
    -------
    list of dict
        The modal options of each point, the paper's basis (both options off) among them.
    """
    plastic = any(b.material == "elastic-plastic" for b in scene.beams)
    own = scene.options_of("modal").get("grid", list(_default_grid()))
    # the columns a multiple of twice every local function count, so that their knots are cell boundaries
    step = 2 * max(BASIS_LOCAL)
    grid = {"grid": [step * -(-max(BASIS_GRID[0], own[0]) // step), max(BASIS_GRID[1], own[1])]} if plastic else {}
    return [{"transverse_modes": n, "static_correction": s, "local_functions": k, **grid}
            for n in BASIS_MODES for s in (False, True) for k in BASIS_LOCAL]


def _default_grid():
    from modal_model.options import SPECS
    return SPECS["grid"].default


MODEL = ModalModel()
