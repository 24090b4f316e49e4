"""Deformed beams with per-section plastic strain as a meshio XDMF time series (ParaView).

meshio's TimeSeriesWriter puts its .h5 next to the working directory, not next to
the .xdmf, so we write from inside the target folder.
"""
from __future__ import annotations

import contextlib
import os
from pathlib import Path

import meshio
import numpy as np


@contextlib.contextmanager
def _inside(folder):
    old = os.getcwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(old)


def write_xdmf(result, folder, stem, stride: int = 1):
    """Writes folder/stem.xdmf (+ stem.h5): one line mesh of all beams' nodes, point data
    'beam', cell data per element: max |eps_p| over its sections, and the plastic strain
    of the outermost bottom and top fibres averaged over the element's sections.
    ``stride`` keeps every stride-th snapshot (and the last)."""
    snaps = result.snapshots
    if not snaps or len(snaps["t"]) == 0:
        raise ValueError("the result holds no snapshots (FEOptions.keep_snapshots=False?)")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    points_t = snaps["points"]                   # (nt, n_beams, n_nodes, 2)
    nt, nb, nn, _ = points_t.shape
    cells = np.concatenate([c + b * nn for b, c in enumerate(snaps["cells"])])
    beam_id = np.repeat(np.arange(nb), nn).astype(float)
    p0 = np.zeros((nb * nn, 3))
    p0[:, :2] = points_t[0].reshape(-1, 2)
    with _inside(folder):
        with meshio.xdmf.TimeSeriesWriter(f"{stem}.xdmf") as writer:
            writer.write_points_cells(p0, [("line", cells)])
            frames = sorted(set(range(0, len(snaps["t"]), max(1, int(stride)))) | {len(snaps["t"]) - 1})
            for i in frames:
                t = snaps["t"][i]
                disp = np.zeros((nb * nn, 3))
                disp[:, :2] = points_t[i].reshape(-1, 2) - points_t[0].reshape(-1, 2)
                writer.write_data(float(t),
                                  point_data={"displacement": disp, "beam": beam_id},
                                  cell_data={"eps_p_max": [snaps["eps_p_sections"][i].max(axis=1)],
                                             "eps_p_top": [snaps["eps_p_top_fibre"][i].mean(axis=1)],
                                             "eps_p_bot": [snaps["eps_p_bot_fibre"][i].mean(axis=1)]})
    return folder / f"{stem}.xdmf"
