"""Where the FE reference's own assumptions stop holding, checked on what a run recorded.

The corotational elements allow any rotation but assume small strains in their fibres; the
generalised-alpha scheme dissipates, by design, only what the unresolved high frequencies carry.
Each check has a stated limit; the first one exceeded is reported with its time, quantity and
value. (Newton failures stop the run already, with their own status.)

Energy is conserved (``conserves_energy``) when no clamp turns and every end load is constant:
E_kin + E_grav + E_elastic + E_plastic then changes only by the loads' work W_ext, which is the
negative of their potential's change, so E_numerical = E_mech(0) + W_ext - E_mech measures what
the integrator alone took out. A turning clamp or a ramping load works on the system by a
prescribed history, and the balance says nothing about the integrator there.
"""
from __future__ import annotations

import numpy as np

PLASTIC_STRAIN = 0.05      # probe-fibre plastic strain (small strain)
DISSIPATION = 0.05         # the integrator's dissipation / energy exchanged, where no load or clamp does work


def conserves_energy(system, duration: float) -> bool:
    """Whether energy is conserved: no clamp turns during ``duration``, and no end load ramps.

    Parameters
    ----------
    system : System
        The system.
    duration : float
        The run's length (s); each clamp's rotation rate is sampled at 33 times over it.

    Returns
    -------
    bool
        True when the energy balance judges the integrator alone.
    """
    times = np.linspace(0.0, duration, 33)
    turned = any(getattr(j, "rotation", None) is not None and any(abs(j.rotation(t)[1]) > 0 for t in times)
                 for j in system.joints)
    return not turned and all(ld.ramp_time == 0.0 for ld in system.loads)


def first_violation(t, series: dict, conserving: bool) -> str:
    """The run's validity in words: the first stated limit exceeded, if any.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Output times (s).
    series : dict of str to ndarray, shape (n,)
        The recorded columns (with ``W_ext`` where recorded).
    conserving : bool
        Whether the run conserves energy (`conserves_energy`), so that its dissipation is judged.

    Returns
    -------
    str
        "valid", or "invalid from t = ... s: <quantity> = <value> exceeds its limit <limit>".
    """
    found = first_violation_record(t, series, conserving)
    if found is None:
        return "valid"
    return (f"invalid from t = {found['t']:.6g} s: {found['quantity']} = {found['value']:.4g} exceeds its limit "
            f"{found['limit']:.3g}")


def first_violation_record(t, series: dict, conserving: bool) -> dict | None:
    """The first stated limit exceeded, as data, or None.

    The limits: a probe fibre's plastic strain above ``PLASTIC_STRAIN`` (small strains), and,
    where energy is conserved, the integrator's dissipation above ``DISSIPATION`` of the energy
    exchanged (once that is a tenth of its largest).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Output times (s).
    series : dict of str to ndarray, shape (n,)
        The recorded columns (with ``W_ext`` where recorded).
    conserving : bool
        Whether the run conserves energy (`conserves_energy`).

    Returns
    -------
    dict or None
        ``{"t", "quantity", "value", "limit"}`` of the earliest limit exceeded; None when none is.
    """
    found = []
    for name, x in series.items():
        if name.startswith("eps_p_"):
            bad = np.flatnonzero(~(np.abs(x) <= PLASTIC_STRAIN))
            if bad.size:
                found.append((t[bad[0]], f"|{name}|", abs(x[bad[0]]), PLASTIC_STRAIN))
    if conserving and "E_numerical" in series and "E_grav" in series:
        # the energy exchanged: with gravity, and with the loads (their work, in W_ext where recorded)
        moved = np.abs(series["E_grav"] - series["E_grav"][0])
        if "W_ext" in series:
            moved = np.maximum(moved, np.abs(series["W_ext"]))
        exchanged = np.maximum.accumulate(moved)
        judged = exchanged >= 0.1 * max(exchanged.max(), 1e-300)
        ratio = np.where(judged, np.abs(series["E_numerical"]) / np.maximum(exchanged, 1e-300), 0.0)
        bad = np.flatnonzero(~(ratio <= DISSIPATION))
        if bad.size:
            found.append((t[bad[0]], "numerical dissipation / energy exchanged", ratio[bad[0]], DISSIPATION))
    if not found:
        return None
    time, quantity, value, limit = min(found, key=lambda f: f[0])
    return {"t": float(time), "quantity": quantity, "value": float(value), "limit": float(limit)}
