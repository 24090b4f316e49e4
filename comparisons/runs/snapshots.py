"""Beam shapes at chosen instants, in one layout for both models, for the report's pictures.

A snapshot set is a dict: ``t`` (k,) and, per beam, ``x_ref`` (n,) material stations,
``position`` (k, n, 2) deformed centre line in the global plane and ``eps_p`` (k, n)
the largest |plastic strain| of the section's fibres at each station.
"""
from __future__ import annotations

import numpy as np


def default_picture_times(duration: float) -> list[float]:
    return [duration / 4, duration / 2, duration]


def from_modal(result) -> dict | None:
    s = result.snapshots
    if not s:
        return None
    return {"t": np.asarray(s["t"]), "x_ref": list(s["x_ref"]), "position": list(s["position"]),
            "eps_p": list(s["eps_p"])}


def from_fem(result, scene, times) -> dict | None:
    """Nearest output samples to ``times``; stations are the element sections (Gauss-Lobatto,
    so they include the nodes), centre-line points between nodes interpolated linearly."""
    s = result.snapshots
    if not s or len(s["t"]) == 0:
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
        x_sec = sec_x[mine].ravel()
        x_ref, where = np.unique(np.round(x_sec, 12), return_inverse=True)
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


def write(group, snaps: dict) -> None:
    group.attrs["eps_p"] = "largest |plastic strain| of the section's fibres at each station"
    group.create_dataset("t", data=snaps["t"])
    for b, (x, p, e) in enumerate(zip(snaps["x_ref"], snaps["position"], snaps["eps_p"]), start=1):
        g = group.create_group(f"beam_{b}")
        g.create_dataset("x_ref", data=x)
        g.create_dataset("position", data=p)
        g.create_dataset("eps_p", data=e)


def read(group) -> dict:
    n = len([k for k in group if k.startswith("beam_")])
    beams = [group[f"beam_{b}"] for b in range(1, n + 1)]
    return {"t": group["t"][()], "x_ref": [g["x_ref"][()] for g in beams],
            "position": [g["position"][()] for g in beams], "eps_p": [g["eps_p"][()] for g in beams]}
