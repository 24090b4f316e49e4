"""Wall-clock benchmark of the paper's pendulums (MODEL.md section 1).

run_benchmark() times the single and double pendulum, elastic and elasto-plastic,
at the default resolution (20 elements per beam, dt = 1e-4 s, 20 fibres) and at a
refined one, and returns wall seconds per simulated second with the Newton counts.
The first, untimed run pays numba's one-off compilation (cached on disk after that).
"""
from __future__ import annotations

import json
import os
import platform
import time

from .api import Beam, FEOptions, Hinge, Pin, System
from .dynamics import simulate

PAPER_BEAM = dict(length=1.0, width=0.004, height=0.004, youngs_modulus=2.1e11, density=7800.0)
RESOLUTIONS = {
    "default": dict(elements_per_beam=20, dt=1e-4, fibre_layers=20),
    "refined": dict(elements_per_beam=40, dt=2.5e-5, fibre_layers=20),
}


def paper_system(n_beams: int, plastic: bool) -> System:
    """The paper's pendulum of `n_beams` beams, released from horizontal (MODEL.md section 1).

    Parameters
    ----------
    n_beams : int
        1 for the single pendulum, 2 for the double; more make a longer chain.
    plastic : bool
        Elastic-perfectly plastic beams (yield stress 5 MPa) instead of elastic ones.

    Returns
    -------
    System
        Beams of 1 m, 4 x 4 mm, steel (E = 210 GPa, 7800 kg/m^3), the first pinned at the
        origin, each further one hinged to the tip of the one before, under gravity.
    """
    beams = [Beam(**PAPER_BEAM, yield_stress=5e6 if plastic else None) for _ in range(n_beams)]
    joints = [Pin(0)] + [Hinge(i - 1, i) for i in range(1, n_beams)]
    return System(beams, joints)


def run_benchmark(quick: bool = False, duration: float = None, output_interval: float = 1e-3) -> dict:
    """Time the single and double pendulums, elastic and elasto-plastic, at each resolution.

    Parameters
    ----------
    quick : bool, optional
        0.2 s runs instead of 1 s, without the refined double pendulum.
    duration : float, optional
        Simulated time of each run (s); overrides `quick`'s choice.
    output_interval : float, optional
        Output interval of each run (s).

    Returns
    -------
    dict
        ``model``, ``machine`` (CPUs, platform, Python), ``first_run_seconds_incl_compilation``,
        ``output_interval`` and ``cases``: per case ("single/elastic/default", ...) its status,
        resolution, simulated and wall seconds, wall_per_simulated_second, steps, Newton
        iterations (in all, per step, most in a step) and step cuts.
    """
    duration = duration if duration is not None else (0.2 if quick else 1.0)
    t0 = time.perf_counter()
    simulate(paper_system(2, True), 0.002, 1e-3, FEOptions(elements_per_beam=4))
    warmup = time.perf_counter() - t0
    cases = {}
    for n_beams, name in ((1, "single"), (2, "double")):
        for plastic in (False, True):
            for res_name, res in RESOLUTIONS.items():
                if quick and res_name == "refined" and n_beams == 2:
                    continue
                opts = FEOptions(**res, keep_snapshots=False)
                r = simulate(paper_system(n_beams, plastic), duration, output_interval, opts)
                key = f"{name}/{'elasto-plastic' if plastic else 'elastic'}/{res_name}"
                cases[key] = {
                    "status": r.status,
                    "elements_per_beam": opts.elements_per_beam,
                    "dt": opts.dt,
                    "fibre_layers": opts.fibre_layers if plastic else 0,
                    "simulated_seconds": r.stats["simulated_time"],
                    "wall_seconds": r.stats["wall_time"],
                    "wall_per_simulated_second": r.stats["wall_per_simulated_second"],
                    "steps": r.stats["steps"],
                    "newton_iterations": r.stats["newton_iterations"],
                    "newton_per_step": r.stats["newton_per_step"],
                    "max_newton_in_step": r.stats["max_newton_in_step"],
                    "step_cuts": r.stats["step_cuts"],
                }
    return {
        "model": "fem",
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(),
                    "python": platform.python_version()},
        "first_run_seconds_incl_compilation": warmup,
        "output_interval": output_interval,
        "cases": cases,
    }


def format_benchmark(report: dict) -> str:
    """The benchmark's figures as a text table, one case a row.

    Parameters
    ----------
    report : dict
        What `run_benchmark` returned.

    Returns
    -------
    str
        Columns: case, wall seconds per simulated second, Newton iterations per step, steps.
    """
    lines = [f"{'case':40s} {'wall/sim s':>10s} {'Newton/step':>11s} {'steps':>8s}"]
    for key, c in report["cases"].items():
        lines.append(f"{key:40s} {c['wall_per_simulated_second']:10.3f} {c['newton_per_step']:11.3f} "
                     f"{c['steps']:8d}")
    return "\n".join(lines)


if __name__ == "__main__":
    import sys
    rep = run_benchmark(quick="--quick" in sys.argv)
    print(format_benchmark(rep))
    print(json.dumps(rep, indent=2))
