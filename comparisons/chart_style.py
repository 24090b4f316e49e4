"""How a chart shows a run, the report's figures and the study's alike: each model's line, and a
column's name and unit in words.

Imports nothing, so that the report and the studies share it without importing each other.
"""
from __future__ import annotations

REFERENCE_STYLE = dict(color="black", lw=1.2)             # the reference's line, whichever model made it
JUDGED_STYLE = dict(color="tab:red", lw=1.0, ls="--")     # the judged run's
BESIDE_STYLE = dict(color="tab:blue", lw=0.8, ls=":")        # the rigid limit, an imported result
LABELS = {
    "theta": ("chord angle", "rad"), "omega": ("angular velocity", "rad/s"),
    "alpha": ("angular acceleration", "rad/s²"), "w_mid": ("midspan deflection", "m"),
    "M_mid": ("midspan moment", "N m"), "eps_p_bot": ("plastic strain, bottom fibre (y = -h/2)", "-"),
    "eps_p_top": ("plastic strain, top fibre (y = +h/2)", "-"),
    "x_tip": ("tip position x", "m"), "y_tip": ("tip position y", "m"),
}
BEAM_NAMES = {1: "inner beam", 2: "outer beam"}


def label(column: str, n_beams: int) -> tuple[str, str]:
    """A column's quantity and unit in words: ('midspan moment, inner beam', 'N m') for 'M_mid_1'.

    Parameters
    ----------
    column : str
        A series column named as in MODEL.md section 4, ending in its beam's index from 1
        (``M_mid_1``, ``w_at_0.25_2``, ...).
    n_beams : int
        The number of beams of the scene: with one, the beam is not named; with two, they are
        the inner and the outer beam; with more, beam i.

    Returns
    -------
    name : str
        The quantity in words, with the beam when the scene has several.
    unit : str
        Its unit ("-" for a strain; empty for a quantity not known).
    """
    quantity, _, index = column.rpartition("_")
    name, unit = LABELS.get(quantity, (quantity, ""))
    if quantity not in LABELS and "_at_" in quantity:          # a probe: w_at_0.25 -> deflection at 0.25 l
        q, _, x = quantity.partition("_at_")
        base = LABELS.get(f"{q}_mid", LABELS.get(q, (q, "")))
        name, unit = base[0].replace("midspan ", "") + f" at {x} l", base[1]
    if n_beams > 1:
        i = int(index)
        name += ", " + (BEAM_NAMES.get(i, f"beam {i}") if n_beams == 2 else f"beam {i}")
    return name, unit
