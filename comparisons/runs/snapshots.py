"""Beam shapes at chosen instants, in one layout for every model, for the report's pictures: how a
result file keeps them (each model's adapter, in comparisons/models/, puts its shapes in it).

A snapshot set is a dict: ``t`` (k,) and, per beam, ``x_ref`` (n,) material stations,
``position`` (k, n, 2) deformed centre line in the global plane and ``eps_p`` (k, n)
the largest |plastic strain| of the section's fibres at each station.
"""
from __future__ import annotations


def write(group, snaps: dict) -> None:
    """Write a snapshot set into an HDF5 group: ``t``, then one group ``beam_<i>`` per beam.

    Parameters
    ----------
    group : h5py.Group
        An empty group of the result file.
    snaps : dict
        The snapshot set, in the module's layout.
    """
    group.attrs["eps_p"] = "largest |plastic strain| of the section's fibres at each station"
    group.create_dataset("t", data=snaps["t"])
    for b, (x, p, e) in enumerate(zip(snaps["x_ref"], snaps["position"], snaps["eps_p"]), start=1):
        g = group.create_group(f"beam_{b}")
        g.create_dataset("x_ref", data=x)
        g.create_dataset("position", data=p)
        g.create_dataset("eps_p", data=e)


def read(group) -> dict:
    """Read a snapshot set that `write` wrote.

    Parameters
    ----------
    group : h5py.Group
        The group holding it.

    Returns
    -------
    dict
        ``t`` (k,) and, per beam, ``x_ref`` (n,), ``position`` (k, n, 2) and ``eps_p`` (k, n).
    """
    n = len([k for k in group if k.startswith("beam_")])
    beams = [group[f"beam_{b}"] for b in range(1, n + 1)]
    return {"t": group["t"][()], "x_ref": [g["x_ref"][()] for g in beams],
            "position": [g["position"][()] for g in beams], "eps_p": [g["eps_p"][()] for g in beams]}
