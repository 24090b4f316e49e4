"""Other codes' results as results of a scene: a time series from a CSV or HDF5 file, checked
against the scene's output grid and written as a result file that says where it came from.

The file holds a column ``t`` (s, or the step fraction of a static scene) and any of the columns
MODEL.md section 4 names for the scene (the README's import section and the refusal of an unknown
column list them). Every problem is refused before anything is written, naming the file, the
column and the row.
"""
from __future__ import annotations

import csv
import hashlib
import re
from pathlib import Path

import h5py
import numpy as np

from .. import registry
from .results import ResultError, write_result

NAME = re.compile(r"[A-Za-z][A-Za-z0-9_.-]{0,63}")
GRID_TOLERANCE = 1e-9          # of the output interval: a sample this close is on the grid


def importable_columns(scene) -> tuple[str, ...]:
    """Every column some installed model declares for the scene: the names an import may use.

    Parameters
    ----------
    scene : Scene
        The scene the import is a result of.

    Returns
    -------
    tuple of str
        The column names, each once, in the order the models declare them (``t`` not among them).
    """
    seen = {}
    for model in registry.names():
        seen.update(dict.fromkeys(registry.get(model).columns(scene)))
    return tuple(seen)


def scene_grid(scene) -> np.ndarray:
    """The scene's output times (a static scene's step fractions).

    Parameters
    ----------
    scene : Scene
        The scene.

    Returns
    -------
    ndarray, shape (n + 1,)
        k output_interval for k = 0 .. n, n = duration / output_interval (s); for a static
        scene the step fractions 0, 1 / load_steps, ..., 1.
    """
    if scene.analysis.static:
        return np.linspace(0.0, 1.0, scene.analysis.load_steps + 1)
    n = round(scene.duration / scene.output_interval)
    return np.arange(n + 1) * scene.output_interval


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """The file's columns by name, from a CSV with a header row or an HDF5 file.

    An HDF5 file holds one 1-d dataset per column, at its root, or ``t`` at the root and the
    others in ``series/``, as beamval writes.

    Parameters
    ----------
    path : Path
        The file to import.

    Returns
    -------
    dict of str to ndarray
        Each column's values as floats, by the name its header or dataset gives it.

    Raises
    ------
    ResultError
        Naming the file (and the row and column where one is wrong): a missing file, neither
        HDF5 nor UTF-8 text, an empty CSV, a row of the wrong length, a field that is not a
        number, a column named twice, a dataset that is not 1-d.
    """
    if not path.is_file():
        raise ResultError(path, "no such file to import")
    if h5py.is_hdf5(path):
        columns = {}
        with h5py.File(path, "r") as f:
            for group in (f, f.get("series")):
                if not isinstance(group, h5py.Group):
                    continue
                for key, obj in group.items():
                    if isinstance(obj, h5py.Dataset):
                        data = np.asarray(obj[()], dtype=float)
                        if data.ndim != 1:
                            raise ResultError(path, f"column {key!r}: a dataset of shape {data.shape}; give one "
                                                    f"1-d dataset per column")
                        columns[key] = data
        return columns
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ResultError(path, "is neither HDF5 nor UTF-8 text (CSV); give a CSV with a header row or an "
                                "HDF5 file") from None
    rows = list(csv.reader(text.splitlines()))
    if not rows:
        raise ResultError(path, "is empty; give a header row (t, then column names) and one row per sample")
    header = [h.strip() for h in rows[0]]
    values = np.empty((len(rows) - 1, len(header)))
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ResultError(path, f"row {i}: {len(row)} fields where the header has {len(header)}")
        for j, field in enumerate(row):
            try:
                values[i - 2, j] = float(field)
            except ValueError:
                raise ResultError(path, f"row {i}, column {header[j]!r}: {field.strip()!r} is not a number") from None
    if len(set(header)) != len(header):
        twice = next(h for h in header if header.count(h) > 1)
        raise ResultError(path, f"column {twice!r} appears twice in the header")
    return {h: values[:, j] for j, h in enumerate(header)}


def checked_series(path: Path, columns: dict, scene) -> tuple[np.ndarray, dict, str]:
    """The imported columns checked and put on the scene's output grid.

    Samples that lie on the grid (within ``GRID_TOLERANCE`` of the output interval) are kept
    bit for bit; others are interpolated linearly onto it.

    Parameters
    ----------
    path : Path
        The file the columns were read from, named in refusals.
    columns : dict of str to ndarray
        The file's columns (`read_columns`), ``t`` among them.
    scene : Scene
        The scene the import is a result of.

    Returns
    -------
    t : ndarray
        The scene's grid (`scene_grid`).
    series : dict of str to ndarray
        Every column but ``t``, on that grid.
    how : str
        "same grid", or "interpolated (linearly) from N samples onto the scene's M".

    Raises
    ------
    ResultError
        Naming the file, row and column: no ``t``, a column the scene does not have, columns of
        unequal lengths, a value that is not finite, fewer than two samples, ``t`` not strictly
        increasing or not covering the run.
    """
    row = 1 if h5py.is_hdf5(path) else 2          # a CSV's first sample is on its second line
    where = "sample" if row == 1 else "row"
    if "t" not in columns:
        raise ResultError(path, f"has no column 't'; its columns are {', '.join(columns) or 'none'}")
    allowed = importable_columns(scene)
    for name in columns:
        if name != "t" and name not in allowed:
            raise ResultError(path, f"column {name!r} is not a column of this scene; allowed: t, "
                                    f"{', '.join(allowed)}")
    if len(columns) == 1:
        raise ResultError(path, f"holds only 't'; add at least one of {', '.join(allowed[:6])}, ...")
    t = columns["t"]
    for name, x in columns.items():
        if len(x) != len(t):
            raise ResultError(path, f"column {name!r} has {len(x)} samples where 't' has {len(t)}")
        bad = np.flatnonzero(~np.isfinite(x))
        if len(bad):
            raise ResultError(path, f"{where} {bad[0] + row}, column {name!r}: {x[bad[0]]} is not a finite number")
    if len(t) < 2:
        raise ResultError(path, f"holds {len(t)} sample; at least two are needed")
    back = np.flatnonzero(np.diff(t) <= 0)
    if len(back):
        k = back[0] + 1
        raise ResultError(path, f"{where} {k + row}, column 't': {t[k]:.9g} does not come after {t[k - 1]:.9g}; "
                                f"'t' must increase strictly")
    grid = scene_grid(scene)
    spacing = grid[1] - grid[0]
    slack = GRID_TOLERANCE * spacing
    span = "the step fractions 0 .. 1" if scene.analysis.static else f"0 .. {scene.duration:g} s"
    if t[0] > grid[0] + slack or t[-1] < grid[-1] - slack:
        raise ResultError(path, f"column 't' covers {t[0]:.9g} .. {t[-1]:.9g}, which does not cover the scene's "
                                f"{span}; give samples over the whole run")
    if len(t) == len(grid) and np.max(np.abs(t - grid)) <= slack:
        return grid, {k: v for k, v in columns.items() if k != "t"}, "same grid"
    series = {k: np.interp(grid, t, v) for k, v in columns.items() if k != "t"}
    return grid, series, f"interpolated (linearly) from {len(t)} samples onto the scene's {len(grid)}"


def import_result(scene, source, name: str, out) -> tuple[Path, str]:
    """Write ``source``'s series as the result ``name`` of ``scene`` at ``out``.

    The result's metadata say it was imported, from which file, that file's sha256, and how
    its series met the grid. Anything that is not right is refused before writing.

    Parameters
    ----------
    scene : Scene
        The scene the series are a result of.
    source : path-like
        A CSV or HDF5 file (`read_columns`).
    name : str
        The result's model name: a letter, then up to 63 letters, digits, '_', '.' or '-';
        not the name of an installed model.
    out : path-like
        The result file to write.

    Returns
    -------
    path : Path
        The result file written.
    how : str
        How the series met the grid (`checked_series`).

    Raises
    ------
    ResultError
        For a name that is not allowed, and whatever `read_columns` and `checked_series` refuse.
    """
    source, out = Path(source), Path(out)
    if not NAME.fullmatch(name):
        raise ResultError(source, f"--as {name!r}: a name starts with a letter and holds letters, digits, "
                                  f"'_', '.' or '-' (at most 64)")
    if name in registry.names():
        raise ResultError(source, f"--as {name!r} is the name of an installed model; an imported result must "
                                  f"not pass for one of its runs: choose another name, such as {name}-external")
    columns = read_columns(source)
    t, series, grid = checked_series(source, columns, scene)
    digest = hashlib.sha256(source.read_bytes()).hexdigest()
    provenance = {"imported": True, "name": name, "source": source.name, "source_sha256": digest, "grid": grid}
    path = write_result(out, model=name, scene=scene, t=t, series=series, options={}, stats={"imported": True},
                        metadata=provenance, status="ok", analysis=scene.analysis.type, validity="valid")
    return path, grid
