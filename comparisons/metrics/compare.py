"""One scene, both models: the metric table, the energy balances, the acceptance check.

The FE reference is the reference; every error is modal minus FE. The comparison is a
pure function of the two result files, so a report can be rebuilt without rerunning.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import series as metrics
from ..quantities import beam_columns
from ..runs.results import Result
from ..scenes.reader import Scene

PAPER_FAST_CHANGE_TIMES = (0.6, 0.91)      # the outer beam's angular acceleration, MODEL.md section 1
FAST_CHANGES = 4                           # the paper's two, and the two of the swing back within 2 s


@dataclass
class Comparison:
    scene: Scene
    modal: Result
    fem: Result
    columns: list[str]
    rows: list[dict]
    grid: str
    energy: dict                            # model -> metrics.energy_balance_residual(...)
    fast_changes: dict = field(default_factory=dict)   # model -> times of fastest change of the outer alpha
    failures: list[dict] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return not self.failures

    def row(self, quantity: str) -> dict:
        return next(r for r in self.rows if r["quantity"] == quantity)


def compared_columns(scene: Scene, modal: Result, fem: Result) -> list[str]:
    """Section-4 columns, at the midspan and every probe, that both results hold; plastic strain
    only where a beam can yield."""
    return [name for i, beam in enumerate(scene.beams, start=1)
            for name in beam_columns(i, scene.probes, plastic=beam.material == "elastic-plastic",
                                     static=scene.analysis.static)
            if name in modal.series and name in fem.series]


def outer_angular_acceleration(result: Result):
    """alpha of the last beam of the chain, from its omega series."""
    n = 1
    while f"omega_{n + 1}" in result.series:
        n += 1
    return metrics.angular_acceleration(result.t, result.series[f"omega_{n}"])


def vibration_floor_hz(scene: Scene) -> float:
    """Half the lowest first bending frequency of the scene's beams, simply supported,
    (pi / l)^2 sqrt(E I / mu) / 2 pi: the dominant frequency is sought above it, so that
    the slow swing of a pendulum is not taken for the beam's vibration."""
    f1 = [(np.pi / b.length) ** 2 * np.sqrt(b.youngs_modulus * b.width * b.height ** 3 / 12
                                             / (b.density * b.width * b.height)) / (2 * np.pi) for b in scene.beams]
    return 0.5 * min(f1)


def compare_results(scene: Scene, modal: Result, fem: Result) -> Comparison:
    columns = compared_columns(scene, modal, fem)
    static = scene.analysis.static
    rows = metrics.compare_series(fem.t, fem.series, modal.t, modal.series, columns,
                                  min_frequency_hz=vibration_floor_hz(scene), curves=static)
    grid = metrics.on_common_grid(fem.t, fem.t, modal.t, modal.t)[3]
    # without E_numerical: the FE's closes its balance by definition, so leaving it out shows the
    # generalised-alpha dissipation; the modal model's is zero. A static path has no energy balance.
    energy = {} if static else {name: metrics.energy_balance_residual(r.t, r.series, include_numerical=False)
                                for name, r in (("modal", modal), ("fem", fem))}
    fast = {}
    if len(scene.beams) > 1 and not static:
        for name, r in (("modal", modal), ("fem", fem)):
            fast[name] = list(metrics.fastest_change_times(r.t, outer_angular_acceleration(r), count=FAST_CHANGES,
                                                           min_separation=0.1))
    failures = metrics.check_thresholds(rows + energy_rows(energy),
                                        {k: v for k, v in scene.acceptance.items()})
    return Comparison(scene, modal, fem, columns, rows, grid, energy, fast, failures)


def energy_rows(energy: dict) -> list[dict]:
    """The energy residuals as rows of quantity "energy", so thresholds address them alike."""
    row = {"quantity": "energy"}
    for name, e in energy.items():     # keys as in ENERGY_METRICS
        row[f"{name}_abs_residual"] = e.residual
        row[f"{name}_rel_residual"] = e.relative
    return [row]


TABLE_METRICS = ("max_abs", "max_rel", "rms_rel", "mean_ref", "mean_model", "freq_ref_hz", "freq_model_hz",
                 "decay_ref", "decay_model", "peak_time_shift")


def format_table(cmp: Comparison) -> str:
    head = f"{'quantity':14s}" + "".join(f"{m:>16s}" for m in TABLE_METRICS)
    lines = [head, "-" * len(head)]
    for r in cmp.rows:
        cells = []
        for m in TABLE_METRICS:
            v = r.get(m)
            cells.append(f"{'-':>16s}" if v is None else f"{v:16.4g}")
        lines.append(f"{r['quantity']:14s}" + "".join(cells))
    for name, e in cmp.energy.items():
        lines.append(f"energy balance, {name}: max |E_total - E_total(0)| = {e.residual:.3g} J "
                     f"({e.relative:.3g} of the energy exchanged)")
    return "\n".join(lines)


def format_failures(cmp: Comparison) -> str:
    if not cmp.scene.acceptance:
        return "no acceptance thresholds declared in the scene"
    if not cmp.failures:
        return f"all {len(cmp.scene.acceptance)} acceptance thresholds met"
    lines = [f"{len(cmp.failures)} of {len(cmp.scene.acceptance)} acceptance thresholds exceeded:",
             f"  {'threshold':32s} {'value':>12s} {'limit':>12s}  reason"]
    for f in cmp.failures:
        v = f.get("value")
        lines.append(f"  {f['quantity'] + '.' + f['metric']:32s} {np.nan if v is None else v:12.4g} "
                     f"{f['limit']:12.4g}  {f.get('reason', 'exceeds the limit')}")
    return "\n".join(lines)
