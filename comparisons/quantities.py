"""The names every part of the harness shares: result columns (MODEL.md section 4), and the
acceptance keys "<quantity>.<metric>" that bound a comparison's metrics (the metrics themselves
are listed once, in comparisons/metrics/registry.py).

Imports nothing of the harness, so scene reading, metrics, comparisons and pages can all
import it without a cycle.
"""
from __future__ import annotations

# per beam i, suffix _i; the midspan quantities are the probe at x = 0.5 under their own names
SECTION4 = ("theta", "omega", "w_mid", "M_mid", "eps_p_bot", "eps_p_top")
PLASTIC = ("eps_p_bot", "eps_p_top")
PROBED = ("w", "M", "eps_p_bot", "eps_p_top")          # recorded at every probe of [output] probes
TIP = ("x_tip", "y_tip")                                # the global position of each beam's second end
LOAD_FACTOR = "load_factor"                             # a static result's load factor at each step
MIDSPAN = 0.5
ENERGIES = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_numerical", "E_total")

# how a column behaves, for the metrics that apply to it: a vibration (its frequency and decay), a
# plastic strain (when it grows), a position or anything else (amplitude metrics only)
OSCILLATING_PREFIXES = ("theta_", "omega_", "w_mid_", "M_mid_", "w_at_", "M_at_")
PLASTIC_PREFIXES = ("eps_p_",)


def kind(column: str) -> str:
    """How a result column behaves, for the metrics that apply to it.

    Parameters
    ----------
    column : str
        A result column's name.

    Returns
    -------
    str
        "oscillating" (``OSCILLATING_PREFIXES``), "plastic" (``PLASTIC_PREFIXES``), "energy"
        (``ENERGIES`` or any ``E_`` column) or "other" (tip positions, the load factor).
    """
    if column.startswith(OSCILLATING_PREFIXES):
        return "oscillating"
    if column.startswith(PLASTIC_PREFIXES):
        return "plastic"
    if column in ENERGIES or column.startswith("E_"):
        return "energy"
    return "other"


def is_per_beam(column: str) -> bool:
    """Whether a column is a beam's (MODEL.md section 4, a probe, a tip position), not an energy or the load factor.

    Parameters
    ----------
    column : str
        A result column's name.

    Returns
    -------
    bool
        True for a beam's column.
    """
    return kind(column) != "energy" and column != LOAD_FACTOR


# a model's own energy balance, as the metrics of the pseudo-quantity "energy"
ENERGY_QUANTITY = "energy"


def probe_tag(x: float) -> str:
    """How a probe's position is named in its columns.

    Parameters
    ----------
    x : float
        The probe's position as a fraction of the beam's length.

    Returns
    -------
    str
        "mid" at the midspan, "at_<x>" elsewhere ("at_0.25").
    """
    return "mid" if x == MIDSPAN else f"at_{x:g}"


def probe_column(quantity: str, x: float, beam: int) -> str:
    """The column of a probed quantity at fraction x of a beam.

    Parameters
    ----------
    quantity : {"w", "M", "eps_p_bot", "eps_p_top"}
        The probed quantity (``PROBED``).
    x : float
        The probe's position as a fraction of the beam's length.
    beam : int
        The beam, from 1.

    Returns
    -------
    str
        "w_mid_1", "eps_p_bot_1" (the midspan's plastic strains keep MODEL.md's names),
        "M_at_0.25_2", ...

    Raises
    ------
    ValueError
        When ``quantity`` is not probed.
    """
    if quantity not in PROBED:
        raise ValueError(f"{quantity!r} is not probed; the probed quantities are {', '.join(PROBED)}")
    if x == MIDSPAN:
        return f"{quantity}_{beam}" if quantity in PLASTIC else f"{quantity}_mid_{beam}"
    return f"{quantity}_{probe_tag(x)}_{beam}"


def beam_columns(beam: int, probes=(MIDSPAN,), plastic: bool = True, static: bool = False) -> list[str]:
    """The compared columns of one beam, in the order the pages list them.

    Parameters
    ----------
    beam : int
        The beam, from 1.
    probes : sequence of float, optional
        Probe positions as fractions of the length; the midspan is always first.
    plastic : bool, optional
        Whether the beam can yield: its probes' plastic strains are compared.
    static : bool, optional
        A static analysis: no angular velocity (it is zero).

    Returns
    -------
    list of str
        The angle, the angular velocity, each probe's deflection, moment and plastic strains,
        and the tip's global x and y.
    """
    cols = [f"theta_{beam}"] + ([] if static else [f"omega_{beam}"])
    for x in (MIDSPAN, *(p for p in probes if p != MIDSPAN)):
        cols += [probe_column(q, x, beam) for q in PROBED if plastic or q not in PLASTIC]
    return cols + [f"{q}_{beam}" for q in TIP]


def split_acceptance_key(key: str) -> tuple[str, str]:
    """Split an acceptance key "<quantity>.<metric>" at its last dot, so that probe columns (which hold a dot) work.

    Parameters
    ----------
    key : str
        An acceptance key, "w_at_0.25_1.max_rel".

    Returns
    -------
    quantity : str
        "w_at_0.25_1".
    metric : str
        "max_rel".

    Raises
    ------
    ValueError
        When the key has no dot, or nothing before it.
    """
    quantity, dot, metric = key.rpartition(".")
    if not dot or not quantity:
        raise ValueError(f"{key!r} is not '<quantity>.<metric>'")
    return quantity, metric
