"""One scene, both models: the metric table, the energy balances, the acceptance check.

The FE reference is the reference; every error is modal minus FE. The comparison is a pure
function of the scene and the two runs' series, held in memory: it reads no file (its callers
read the results), so a report can be rebuilt without rerunning.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..quantities import ENERGY_QUANTITY, beam_columns
from . import registry
from .energy import energy_balance_residual
from .events import angular_acceleration, fastest_change_times
from .grids import on_common_grid
from .tables import compare_series
from .thresholds import check_thresholds

PAPER_FAST_CHANGE_TIMES = (0.6, 0.91)      # the outer beam's angular acceleration, MODEL.md section 1
FAST_CHANGES = 4                           # the paper's two, and the two of the swing back within 2 s


@dataclass
class Comparison:
    """The metrics of one scene's model against its reference.

    Parameters
    ----------
    scene : comparisons.scenes.reader.Scene
        The scene both runs simulate.
    columns : list of str
        The compared columns.
    rows : list of dict
        Their metrics (`tables.compare_series`).
    grid : str
        How the two time grids were made one.
    energy : dict of str to EnergyBalance
        Each run's energy balance by its role, ``registry.JUDGED`` and ``registry.REFERENCE``;
        empty for a static analysis.
    fast_changes : dict of str to list of float
        By role, the times (s) the outer beam's angular acceleration changes fastest; empty for
        a single beam or a static analysis.
    failures : list of dict
        The acceptance limits not met (`thresholds.check_thresholds`).
    names : dict of str to str
        By role, the name of what ran it (a model's, or an imported result's), for the labels.
    """
    scene: object
    columns: list[str]
    rows: list[dict]
    grid: str
    energy: dict
    fast_changes: dict = field(default_factory=dict)
    failures: list[dict] = field(default_factory=list)
    names: dict = field(default_factory=lambda: {registry.JUDGED: registry.JUDGED,
                                                 registry.REFERENCE: registry.REFERENCE})

    @property
    def passed(self) -> bool:
        """Whether every acceptance limit was met (none failed)."""
        return not self.failures

    def row(self, quantity: str) -> dict:
        """The metrics of one compared column.

        Parameters
        ----------
        quantity : str
            The column's name.

        Returns
        -------
        dict
            Its row of ``rows``.

        Raises
        ------
        StopIteration
            When no row is of that quantity.
        """
        return next(r for r in self.rows if r["quantity"] == quantity)


def compared_columns(scene, modal: dict, fem: dict) -> list[str]:
    """The columns of MODEL.md section 4, at the midspan and every probe, that both runs hold.

    Plastic strain is compared only where a beam can yield.

    Parameters
    ----------
    scene : comparisons.scenes.reader.Scene
        Its beams, probes and analysis.
    modal, fem : dict of str to array_like
        Both runs' series.

    Returns
    -------
    list of str
        Beam by beam, in `quantities.beam_columns` order.
    """
    return [name for i, beam in enumerate(scene.beams, start=1)
            for name in beam_columns(i, scene.probes, plastic=beam.material == "elastic-plastic",
                                     static=scene.analysis.static)
            if name in modal and name in fem]


def outer_angular_acceleration(t, series: dict) -> np.ndarray:
    """The angular acceleration alpha of the last beam of the chain, from its omega series.

    Parameters
    ----------
    t : array_like
        The run's times (s).
    series : dict of str to array_like
        The run's series, with omega_1, omega_2, ...

    Returns
    -------
    numpy.ndarray
        The angular acceleration (rad/s^2, `events.angular_acceleration`).
    """
    n = 1
    while f"omega_{n + 1}" in series:
        n += 1
    return angular_acceleration(t, series[f"omega_{n}"])


def vibration_floor_hz(scene) -> float:
    """Half the lowest first bending frequency of the scene's beams, simply supported.

    The dominant frequency is sought above it, so that the slow swing of a pendulum is not
    taken for the beam's vibration.

    Parameters
    ----------
    scene : comparisons.scenes.reader.Scene
        Its beams' length, section, Young's modulus and density.

    Returns
    -------
    float
        min over the beams of (pi / l)^2 sqrt(E I / mu) / 2 pi, halved (Hz).
    """
    f1 = [(np.pi / b.length) ** 2 * np.sqrt(b.youngs_modulus * b.width * b.height ** 3 / 12
                                             / (b.density * b.width * b.height)) / (2 * np.pi) for b in scene.beams]
    return 0.5 * min(f1)


def compare_scene(scene, t_judged, judged: dict, t_reference, reference: dict,
                  names: tuple[str, str] | None = None) -> Comparison:
    """The metrics of a run against the reference's, on one scene.

    Parameters
    ----------
    scene : comparisons.scenes.reader.Scene
        The scene both runs simulate: its beams, probes, analysis and acceptance limits.
    t_judged : array_like
        The judged run's times (s), or load-step fractions in a static analysis.
    judged : dict of str to array_like
        The judged run's series (a model's, an imported result's, or in a study any point's).
    t_reference : array_like
        The reference's times.
    reference : dict of str to array_like
        The reference's series.
    names : (str, str), optional
        What made the judged run and the reference, for the labels; their roles if not given.

    Returns
    -------
    Comparison
        The metric rows, energy balances, fast-change times and the acceptance limits not met.
    """
    columns = compared_columns(scene, judged, reference)
    static = scene.analysis.static
    rows = compare_series(t_reference, reference, t_judged, judged, columns,
                          min_frequency_hz=vibration_floor_hz(scene), curves=static)
    grid = on_common_grid(t_reference, t_reference, t_judged, t_judged)[3]
    runs = ((registry.JUDGED, t_judged, judged), (registry.REFERENCE, t_reference, reference))
    # without E_numerical: the FE's closes its balance by definition, so leaving it out shows the
    # generalised-alpha dissipation; the modal model's is zero. A static path has no energy balance.
    energy = {} if static else {role: energy_balance_residual(t, series, include_numerical=False)
                                for role, t, series in runs}
    fast = {}
    if len(scene.beams) > 1 and not static:
        for role, t, series in runs:
            fast[role] = list(fastest_change_times(t, outer_angular_acceleration(t, series), count=FAST_CHANGES,
                                                   min_separation=0.1))
    failures = check_thresholds(rows + energy_rows(energy), dict(scene.acceptance))
    labels = dict(zip((registry.JUDGED, registry.REFERENCE), names or (registry.JUDGED, registry.REFERENCE)))
    return Comparison(scene, columns, rows, grid, energy, fast, failures, labels)


def energy_rows(energy: dict) -> list[dict]:
    """The energy balances as the row of quantity "energy", so that thresholds address them alike.

    Parameters
    ----------
    energy : dict of str to EnergyBalance
        A comparison's balances, by role (`Comparison.energy`).

    Returns
    -------
    list of dict
        One row: "quantity" and every balance metric of the registry whose role is in `energy`.
    """
    row = {"quantity": ENERGY_QUANTITY}
    for m in registry.BALANCE_METRICS:
        if m.role in energy:
            row[m.name] = m.function(energy[m.role])
    return [row]


def format_table(cmp: Comparison) -> str:
    """The rows and balances as a text table, the registry's terminal metrics as columns.

    Parameters
    ----------
    cmp : Comparison
        The comparison.

    Returns
    -------
    str
        A header, a line per compared column ("-" where a metric does not apply), then a line
        per model's energy balance.
    """
    metrics = registry.names(registry.TERMINAL_METRICS)
    head = f"{'quantity':14s}" + "".join(f"{m:>16s}" for m in metrics)
    lines = [head, "-" * len(head)]
    for r in cmp.rows:
        cells = []
        for m in metrics:
            v = r.get(m)
            cells.append(f"{'-':>16s}" if v is None else f"{v:16.4g}")
        lines.append(f"{r['quantity']:14s}" + "".join(cells))
    for role, e in cmp.energy.items():
        lines.append(f"energy balance, {cmp.names[role]}: max |E_total - E_total(0)| = {e.residual:.3g} J "
                     f"({e.relative:.3g} of the energy exchanged)")
    return "\n".join(lines)


def format_failures(cmp: Comparison) -> str:
    """The acceptance check in words: how many limits were exceeded, and why.

    Parameters
    ----------
    cmp : Comparison
        The comparison.

    Returns
    -------
    str
        That the scene declares no limits, that all were met, or a table of those exceeded
        with value, limit and reason.
    """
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
