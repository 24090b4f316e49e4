"""The modal model's ``beamval bench``: wall seconds per simulated second of the paper's scenes, a
benchmark that prints figures, not a test.

Each row also says what its speed costs in accuracy: the largest error of any compared
quantity (MODEL.md section 4: angles, rates, midspan deflection and moment, probe plastic
strain), relative to that quantity's peak, against the scene run with its own options.
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..quantities import is_per_beam
from ..scenes.reader import PAPER_SCENES, load_scene

# quasi-static axial modes, so nothing stiff is integrated, and tolerances on the slow motion that keep
# the single pendulums and the elastic double within 5e-3 of peak of their scene's run (the
# elasto-plastic double, far more sensitive, departs by 9e-2: docs/performance.md, modal model speed)
CHEAPEST_MODAL = {"axial": "quasi-static", "rtol": 1e-6, "atol": 1e-9, "velocity_atol": "mode-frequency"}
# RK4 is cheaper where dynamic axial modes hold the step at the stability limit, DOPRI5 where accuracy does
MODAL_INTEGRATORS = ("dopri5", "rk4")


def largest_relative_error(result, reference) -> tuple[float, str]:
    """The largest relative error over the compared columns, and the column where it is.

    The error of a column is max |x - x_ref| / max |x_ref|.

    Parameters
    ----------
    result : ModalResult
        The run judged; it holds every column of ``reference``.
    reference : ModalResult
        The run it is judged against, at the same output times; its columns of zero peak are skipped.

    Returns
    -------
    error : float
        The largest relative error over the beams' columns (``quantities.is_per_beam``).
    column : str
        Where it is largest; empty when no column has a peak.
    """
    worst, where = 0.0, ""
    for name, ref in reference.series.items():
        if not is_per_beam(name):
            continue
        peak = np.abs(ref).max()
        if peak == 0.0:
            continue
        err = np.abs(result.series[name] - ref).max() / peak
        if err >= worst:
            worst, where = float(err), name
    return worst, where


def bench_modal(run_modal, scene_names=PAPER_SCENES, duration=None, repeat=3, integrators=MODAL_INTEGRATORS,
                progress=print) -> list[dict]:
    """Each scene timed with its own options and with the cheapest ones, under each explicit integrator.

    Each configuration is run once on a short stretch first (so that compiling stays out of
    the timing), then ``repeat`` times, the fastest kept.

    Parameters
    ----------
    run_modal : callable
        ``run_modal(scene, **overrides)`` runs the model and returns its result.
    scene_names : sequence of str, optional
        The scenes, by bundled name; the paper's by default.
    duration : float or None, optional
        Simulated time (s) instead of each scene's own.
    repeat : int, optional
        Timed runs per configuration.
    integrators : sequence of str, optional
        The explicit integrators.
    progress : callable or None, optional
        Called with a line per configuration; None for silence.

    Returns
    -------
    list of dict
        One row per scene, options and integrator: the overrides, simulated and wall seconds,
        wall seconds per simulated second, steps, rejected steps, right-hand sides, status, and
        the largest relative error against the scene's own options with its column.
    """
    rows = []
    for name in scene_names:
        scene = load_scene(name)
        if duration is not None:
            scene = replace(scene, duration=duration)
        reference = run_modal(scene)
        for label, options in (("paper options", {}), ("cheapest options", CHEAPEST_MODAL)):
            for integrator in integrators:
                overrides = {**options, "integrator": integrator}
                if integrator == "dopri5" and overrides.get("axial", scene.options_of("modal").get("axial", "dynamic")) == "dynamic":
                    overrides["velocity_atol"] = "uniform"      # the combination ModalOptions refuses
                warm = replace(scene, duration=min(scene.duration, 10 * scene.output_interval))
                run_modal(warm, **overrides)                    # compile outside the timing
                best = None
                for _ in range(repeat):
                    t0 = time.perf_counter()
                    res = run_modal(scene, **overrides)
                    wall = time.perf_counter() - t0
                    best = wall if best is None else min(best, wall)
                error, where = largest_relative_error(res, reference)
                rows.append({"scene": name, "options": label, "integrator": integrator, "overrides": overrides,
                             "simulated_s": scene.duration, "wall_s": best, "wall_per_simulated_s": best / scene.duration,
                             "steps": res.stats["steps"], "rejected_steps": res.stats["rejected_steps"],
                             "rhs_evaluations": res.stats["rhs_evaluations"], "status": res.status,
                             "error_vs_scene_options": error, "largest_error_in": where})
                if progress:
                    progress(f"{name}, {label}, {integrator}: {best / scene.duration:.3f} s per simulated s")
    return rows


def table(rows) -> str:
    """The benchmark's rows as a fixed-width text table.

    Parameters
    ----------
    rows : list of dict
        As ``bench_modal`` returns them.

    Returns
    -------
    str
        A header and one line per row.
    """
    lines = [f"{'scene':22s} {'options':17s} {'integrator':10s} {'wall/sim s':>10s} {'steps':>7s} {'rejected':>8s} "
             f"{'rhs':>8s}  error vs scene's options"]
    for r in rows:
        lines.append(f"{r['scene']:22s} {r['options']:17s} {r['integrator']:10s} {r['wall_per_simulated_s']:10.3f} "
                     f"{r['steps']:7d} {r['rejected_steps']:8d} {r['rhs_evaluations']:8d}  "
                     f"{r['error_vs_scene_options']:.1e} ({r['largest_error_in']})")
    return "\n".join(lines)
