"""A model's own energy balance: how far its total energy drifts, against the energy it exchanges."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ENERGY_PARTS = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_load")


@dataclass(frozen=True)
class EnergyBalance:
    """The drift of a run's total energy.

    Parameters
    ----------
    residual : float
        max_t |E_total(t) - E_total(0)| (J).
    exchanged : float
        max_t |E_grav(t) - E_grav(0)| or, if gravity is absent or does no work, the largest
        max_t |E_k(t) - E_k(0)| over the parts of ENERGY_PARTS (J).
    relative : float
        residual / exchanged.
    exchanged_by : str
        The part that set `exchanged` ("none" if none changed).
    """
    residual: float
    exchanged: float
    relative: float
    exchanged_by: str


def energy_balance_residual(t, series: dict, include_numerical: bool = True) -> EnergyBalance:
    """Drift of the total energy, absolute and relative to the energy exchanged.

    E_total(t) = E_kin + E_grav + E_elastic + E_plastic [+ E_numerical] [+ E_load] [- W_ext],
    formed here from the parts (absent parts count as 0), not read from an E_total column:

    - E_plastic is the plastic work dissipated so far (>= 0, grows);
    - E_load is the POTENTIAL of the applied end loads, -F.r - M psi (modal_model/loads.py),
      i.e. minus the work the loads have done (for constant loads), so it is added; this is how
      modal_model/model.py forms its E_total = E_kin + E_grav + E_elastic + E_plastic + E_load
      (its E_numerical is 0);
    - E_numerical is an integrator's own dissipation closing the balance; the FE reference
      (fem_reference/energy.py) defines it as E_mech(0) + W_ext - E_mech, so its E_total =
      E_mech(0) + W_ext: constant without loads, growing by the loads' work with them.

    Energy datums (E_grav from the origin or from the initial state) do not matter: only
    changes from t = 0 enter.

    Parameters
    ----------
    t : array_like
        Times (s).
    series : dict of str to array_like
        The run's energy columns (J); the work done ON the system by loads and clamps, as
        "W_ext", is subtracted.
    include_numerical : bool
        False leaves E_numerical out, so that an FE run's residual shows its integrator's
        dissipation instead of zero.

    Returns
    -------
    EnergyBalance
        All nan (exchanged_by "none") for no samples; relative nan if no part changes.
    """
    t = np.asarray(t, dtype=float)
    parts = {k: np.asarray(series[k], dtype=float) for k in ENERGY_PARTS if k in series}
    total = np.zeros_like(t)
    for v in parts.values():
        total = total + v
    if include_numerical and "E_numerical" in series:
        total = total + np.asarray(series["E_numerical"], dtype=float)
    if "W_ext" in series:
        total = total - np.asarray(series["W_ext"], dtype=float)
    if total.size == 0:
        return EnergyBalance(math.nan, math.nan, math.nan, "none")
    residual = float(np.max(np.abs(total - total[0])))
    exchanged_by_part = {k: float(np.max(np.abs(v - v[0]))) for k, v in parts.items()}
    if exchanged_by_part.get("E_grav", 0.0) > 0:
        by = "E_grav"
    elif exchanged_by_part and max(exchanged_by_part.values()) > 0:
        by = max(exchanged_by_part, key=exchanged_by_part.get)
    else:
        return EnergyBalance(residual, 0.0, math.nan, "none")
    exchanged = exchanged_by_part[by]
    return EnergyBalance(residual, exchanged, residual / exchanged, by)
