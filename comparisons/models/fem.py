"""The finite-element reference (``fem_reference``) behind the protocol: a scene becomes a System
and FEOptions, an FEResult becomes a RunOutput (with its ParaView files)."""
from __future__ import annotations

import time

import numpy as np

from ..quantities import LOAD_FACTOR
from ..scenes.histories import rotation_history
from .protocol import Model, OptionDoc, OptionProblem, RunOutput, per_beam_columns
from .systems import control_of, system_of

RESOLUTIONS = ("default", "reference")      # "resolution": FEOptions() or FEOptions.reference_resolution()
XDMF_FRAME_INTERVAL = 0.01                  # s: frames 10 ms apart are plenty to watch in ParaView
# besides each beam's columns: the energies, with W_ext the work of end loads and clamps that
# closes the balance; a static solve records only the strain energies, against the load factor
DYNAMIC_COLUMNS = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_numerical", "E_total", "W_ext")
STATIC_COLUMNS = ("E_elastic", "E_plastic", LOAD_FACTOR)


def fem_options_from(values: dict):
    """FEOptions of checked values, where ``resolution = "reference"`` starts from the reference resolution.

    Parameters
    ----------
    values : dict
        The ``[fem]`` options, checked: FEOptions fields, and ``resolution`` ("default" or
        "reference").

    Returns
    -------
    fem_reference.FEOptions
        The options: ``FEOptions.reference_resolution`` or ``FEOptions`` with the other values
        over it.
    """
    import fem_reference as fe

    values = dict(values)
    resolution = values.pop("resolution", "default")
    return fe.FEOptions.reference_resolution(**values) if resolution == "reference" else fe.FEOptions(**values)


def fem_system(scene):
    """The scene's system in the FE reference's description.

    Parameters
    ----------
    scene : Scene
        The scene.

    Returns
    -------
    fem_reference.System
        Its beams (with their elastic and plastic material), joints, loads, gravity and initial
        state, clamp rotations as `rotation_history` callables.
    """
    import fem_reference as fe
    return system_of(scene, fe, lambda b: fe.Beam(b.length, b.width, b.height, b.youngs_modulus, b.density,
                                                  yield_stress=b.yield_stress, hardening_modulus=b.hardening_modulus),
                     rotation_history, sequence=list)


class FEModel(Model):
    """The FE reference (``fem_reference``) as a model of the protocol: ``MODEL``, named "fem".

    Its options are ``FEOptions``'s and ``resolution``; a dynamic run also keeps the energies and
    the work ``W_ext`` of end loads and clamps, and its ParaView files beside the result.
    """
    name = "fem"
    title = "FE reference"
    description = "corotational beam finite elements with fibre plasticity, generalised-alpha (MODEL.md section 3)"
    compile_seconds = 35.0
    memory_advice = "set fem.keep_snapshots = false"

    def options(self):
        from fem_reference.options import SPECS
        table = {k: OptionDoc(k, s.default, s.doc) for k, s in SPECS.items()}
        table["resolution"] = OptionDoc("resolution", "default", "'reference': start from the reference "
                                        "resolution (40 elements per beam, dt = 1.25e-5 s) instead of the defaults")
        return table

    def check_options(self, scene, values):
        """Check each option by the FE reference's table, then together, then against the scene.

        The scene asks for a step that divides the output interval a whole number of times, so
        that the FE samples fall on the output grid.

        Parameters
        ----------
        scene : Scene
            The scene the options are for.
        values : dict
            The scene's ``[fem]`` section with any overrides over it.

        Returns
        -------
        dict
            The values in canonical form.

        Raises
        ------
        OptionProblem
            Naming the key (``dt`` or ``resolution`` for a step that does not divide the output
            interval) and what is allowed.
        """
        from fem_reference.options import OptionError, validate_option

        checked = {}
        for k, v in values.items():
            if k == "resolution":
                if v not in RESOLUTIONS:
                    raise OptionProblem(k, f"{v!r} is not allowed; choose one of {', '.join(map(repr, RESOLUTIONS))}")
                checked[k] = v
                continue
            try:
                checked[k] = validate_option(k, v)
            except OptionError as e:
                raise OptionProblem(e.key, e.message) from None
        try:
            options = fem_options_from(checked)
        except OptionError as e:
            raise OptionProblem(e.key, e.message) from None
        if not scene.analysis.static:
            steps = scene.output_interval / options.dt
            if abs(steps - round(steps)) > 1e-6 * max(round(steps), 1) or round(steps) < 1:
                raise OptionProblem("dt" if "dt" in checked else "resolution",
                                    f"the FE step {options.dt:g} s must divide scene.output_interval = "
                                    f"{scene.output_interval:g} s a whole number of times (now {steps:.6g}), so "
                                    f"that the FE samples fall on the output grid")
        return checked

    def values_per_sample(self, scene, values):
        """The columns and, where it keeps them, the beam shapes of every sample (nodes and sections).

        Parameters
        ----------
        scene : Scene
            The scene.
        values : dict
            The run's ``[fem]`` option values.

        Returns
        -------
        int
            The number of columns, plus 5 numbers per node and 2 per section of every beam when
            ``keep_snapshots``.
        """
        options = fem_options_from(values)
        snapshot = (len(scene.beams) * (options.elements_per_beam + 1) * 5 + len(scene.beams)
                    * options.elements_per_beam * options.section_points * 2) if options.keep_snapshots else 0
        return len(self.columns(scene)) + snapshot

    def resolved_options(self, scene, overrides):
        import json
        from dataclasses import asdict
        return json.loads(json.dumps(asdict(fem_options_from({**scene.options_of("fem"), **overrides}))))

    def columns(self, scene):
        return per_beam_columns(scene) + (STATIC_COLUMNS if scene.analysis.static else DYNAMIC_COLUMNS)

    def run(self, scene, overrides, progress=None, snapshot_times=()):
        from dataclasses import asdict

        import fem_reference as fe

        options = fem_options_from({**scene.options_of("fem"), **overrides})
        if scene.analysis.static:
            res = self._static(scene, options, progress)
        else:
            res = fe.simulate(fem_system(scene), scene.duration, scene.output_interval, options,
                              progress=progress, probes=scene.probes)
        series = dict(res.series)
        if "W_ext" in getattr(res, "extra", {}):
            series["W_ext"] = res.extra["W_ext"]
        stride = max(1, round(XDMF_FRAME_INTERVAL / scene.output_interval))

        def paraview_files(stem: str) -> dict:
            from fem_reference.xdmf import xdmf_files
            return xdmf_files(res, stem + ".mesh", stride)

        return RunOutput(t=res.t, series=series, status=res.status, t_fail=res.t_fail,
                         validity=res.validity, violation=res.violation, stats=dict(res.stats),
                         metadata=dict(res.metadata), options=asdict(options),
                         snapshots=_snapshots(res, scene, snapshot_times),
                         extra_files=paraview_files if getattr(res, "snapshots", None) else None)

    @staticmethod
    def _static(scene, options, progress):
        """The static solver's curve as a result: ``t`` the step fractions, the series at each."""
        import fem_reference as fe

        static_solve = fe.static_solve          # its first use imports the FE model: no part of the solve's time
        wall0 = time.perf_counter()
        res = static_solve(fem_system(scene), options, load_steps=scene.analysis.load_steps,
                           control=control_of(scene), probes=scene.probes, progress=progress)
        wall = time.perf_counter() - wall0
        done = res.steps[-1] if len(res.steps) else 0.0
        return fe.FEResult(t=res.steps, series=res.series, status=res.status,
                           t_fail=None if res.converged else float(done), validity=res.validity,
                           violation=res.violation,
                           stats={"wall_time": wall, "steps": len(res.steps) - 1},
                           metadata={"analysis": "static", "abscissa": "load_factor"
                                     if scene.analysis.control is None else "control_fraction",
                                     "probes": list(scene.probes), "validity": res.validity})

    def reference_overrides(self, resolution, refinements=0):
        """The named resolution's step and elements, refined by twice the elements and half the step each time.

        Parameters
        ----------
        resolution : {"default", "reference"}
            As in ``[fem] resolution``.
        refinements : int, optional
            How many times to refine it.

        Returns
        -------
        dict
            ``dt`` (s) and ``elements_per_beam``.

        Raises
        ------
        OptionProblem
            For a resolution not known.
        """
        if resolution not in RESOLUTIONS:
            raise OptionProblem("resolution", f"{resolution!r} is not allowed; choose one of "
                                              f"{', '.join(map(repr, RESOLUTIONS))}")
        o = fem_options_from({"resolution": resolution})
        k = 2 ** refinements
        return {"dt": o.dt / k, "elements_per_beam": o.elements_per_beam * k}

    def study_presets(self):
        return {"fem": ("elements and time step refined together over four levels, each halving both",
                        refinement_design)}

    def benchmark(self, duration, repeat):
        from fem_reference.benchmark import format_benchmark, run_benchmark
        report = run_benchmark(duration=duration)
        return format_benchmark(report), report

    def relative_cost(self, scene, overrides):
        """A run's cost against one elastic modal beam-second, to start the longest first.

        Measured on two cores at 20 elements per beam and dt = 1e-4 s: proportional to the
        duration, the beams, the elements and 1 / dt, 2.5 times more with plasticity.

        Parameters
        ----------
        scene : Scene
            The scene.
        overrides : dict
            Option values over the scene's ``[fem]`` section.

        Returns
        -------
        float
            The relative cost.
        """
        plastic = any(b.material == "elastic-plastic" for b in scene.beams)
        c = scene.duration * len(scene.beams) * (2.5 if plastic else 1.0)
        values = {**scene.options_of("fem"), **overrides}
        reference = values.get("resolution") == "reference"
        c *= values.get("elements_per_beam", 40 if reference else 20) / 20
        c *= 1e-4 / values.get("dt", 1.25e-5 if reference else 1e-4)
        return c


def refinement_design(scene) -> list[dict]:
    """10 to 80 elements per beam with dt from 2e-4 to 2.5e-5 s, each level halving both.

    Parameters
    ----------
    scene : Scene
        The study's scene (the design does not depend on it).

    Returns
    -------
    list of dict
        The option overrides of each of the four points: ``elements_per_beam`` and ``dt`` (s).
    """
    return [{"elements_per_beam": 10 * 2 ** level, "dt": 2e-4 / 2 ** level} for level in range(4)]


def _snapshots(result, scene, times) -> dict | None:
    """The samples nearest to ``times`` in the layout of ``runs.snapshots``: stations are the element
    sections (Gauss-Lobatto, so they include the nodes), centre-line points between nodes
    interpolated linearly."""
    s = getattr(result, "snapshots", None)
    if not s or len(s["t"]) == 0 or not len(times):
        return None
    t_all = np.asarray(s["t"])
    picked = sorted({int(np.argmin(np.abs(t_all - ts))) for ts in times})
    out = {"t": t_all[picked], "x_ref": [], "position": [], "eps_p": []}
    points = np.asarray(s["points"])                       # (nt, n_beams, n_nodes, 2)
    sec_x = np.asarray(s["section_x"])                     # (n_elements, n_sections), along each beam
    element_beam = np.asarray(s["element_beam"])
    eps_sections = np.asarray(s["eps_p_sections"])         # (nt, n_elements, n_sections)
    for b, beam in enumerate(scene.beams):
        mine = element_beam == b
        x_ref, where = np.unique(np.round(sec_x[mine].ravel(), 12), return_inverse=True)
        nodes = np.linspace(0.0, beam.length, points.shape[2])
        pos = np.empty((len(picked), len(x_ref), 2))
        eps = np.zeros((len(picked), len(x_ref)))
        for k, i in enumerate(picked):
            for c in range(2):
                pos[k, :, c] = np.interp(x_ref, nodes, points[i, b, :, c])
            np.maximum.at(eps[k], where, np.abs(eps_sections[i][mine]).ravel())   # a node's two end sections
        out["x_ref"].append(x_ref)
        out["position"].append(pos)
        out["eps_p"].append(eps)
    return out


MODEL = FEModel()
