"""Deformed beams with per-section plastic strain as a meshio XDMF time series (ParaView).

The two files (the .xdmf and the .h5 it points into) are made in memory, HDF5 through h5py's
core driver, and written by plain Python writes: a full disk is then an OSError, not a failure
inside HDF5's close (which can crash the process), and a caller can write them its own way.
"""
from __future__ import annotations

import io
import secrets
from pathlib import Path
from xml.etree.ElementTree import ElementTree

import h5py
import meshio
import numpy as np


class _InMemoryWriter(meshio.xdmf.TimeSeriesWriter):
    """meshio's writer with its HDF5 file in memory and its XML kept: nothing touches the disk.
    (It fills ``h5_file``, and names ``h5_filename`` in the XML, as meshio 5.3's own does.)"""

    def __enter__(self):
        self.h5_filename = self.filename.stem + ".h5"
        self.h5_file = h5py.File(f"{self.h5_filename}.{secrets.token_hex(6)}", "w", driver="core",
                                 backing_store=False)
        return self

    def __exit__(self, *exc):
        self.h5_file.close()
        return False

    def files(self) -> dict[str, bytes]:
        self.h5_file.flush()
        xml = io.BytesIO()
        ElementTree(self.xdmf_file).write(xml)           # as meshio's own writer does, to a file
        return {self.filename.name: xml.getvalue(), self.h5_filename: self.h5_file.id.get_file_image()}


def xdmf_files(result, stem, stride: int = 1) -> dict[str, bytes]:
    """The files of write_xdmf, made in memory: {"STEM.xdmf": its XML, "STEM.h5": its HDF5 image}.

    Parameters
    ----------
    result : FEResult
        A result with snapshots (``FEOptions.keep_snapshots``).
    stem : str
        The files' name without extension; the .xdmf refers to the .h5 by this name, so the two
        must be written side by side under these names.
    stride : int
        Keep every stride-th snapshot (and the last).

    Returns
    -------
    dict of str to bytes
        The two files' contents by name.

    Raises
    ------
    ValueError
        When the result holds no snapshots.
    """
    snaps = result.snapshots
    if not snaps or len(snaps["t"]) == 0:
        raise ValueError("the result holds no snapshots (FEOptions.keep_snapshots=False?)")
    points_t = snaps["points"]                   # (nt, n_beams, n_nodes, 2)
    nt, nb, nn, _ = points_t.shape
    cells = np.concatenate([c + b * nn for b, c in enumerate(snaps["cells"])])
    beam_id = np.repeat(np.arange(nb), nn).astype(float)
    p0 = np.zeros((nb * nn, 3))
    p0[:, :2] = points_t[0].reshape(-1, 2)
    with _InMemoryWriter(f"{stem}.xdmf") as writer:
        writer.write_points_cells(p0, [("line", cells)])
        frames = sorted(set(range(0, len(snaps["t"]), max(1, int(stride)))) | {len(snaps["t"]) - 1})
        # an elastic system's plastic strains are zero throughout: its series leaves them out
        # (three of a frame's five arrays, most of the time its files take to make)
        plastic = snaps.get("plastic", True)
        for i in frames:
            t = snaps["t"][i]
            disp = np.zeros((nb * nn, 3))
            disp[:, :2] = points_t[i].reshape(-1, 2) - points_t[0].reshape(-1, 2)
            cell_data = {"eps_p_max": [snaps["eps_p_sections"][i].max(axis=1)],
                         "eps_p_top": [snaps["eps_p_top_fibre"][i].mean(axis=1)],
                         "eps_p_bot": [snaps["eps_p_bot_fibre"][i].mean(axis=1)]} if plastic else None
            writer.write_data(float(t), point_data={"displacement": disp, "beam": beam_id}, cell_data=cell_data)
        return writer.files()


def write_xdmf(result, folder, stem, stride: int = 1):
    """Write a result's snapshots as an XDMF time series, folder/stem.xdmf and stem.h5.

    One line mesh of all beams' nodes, with point data 'displacement' (m, from the first
    snapshot) and 'beam' (its index), and, where a beam can yield, cell data per element: the
    largest absolute plastic strain over its sections, and the plastic strain of the outermost
    bottom and top fibres averaged over the element's sections. A write that fails (OSError)
    removes both files.

    Parameters
    ----------
    result : FEResult
        A result with snapshots (``FEOptions.keep_snapshots``).
    folder : str or path-like
        The folder to write into, made if missing.
    stem : str
        The files' name without extension.
    stride : int, optional
        Keep every stride-th snapshot (and the last).

    Returns
    -------
    pathlib.Path
        The .xdmf file written.

    Raises
    ------
    ValueError
        When the result holds no snapshots.
    """
    files = xdmf_files(result, stem, stride)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    try:
        for name, data in files.items():
            (folder / name).write_bytes(data)
    except BaseException:
        for name in files:
            (folder / name).unlink(missing_ok=True)
        raise
    return folder / f"{stem}.xdmf"
