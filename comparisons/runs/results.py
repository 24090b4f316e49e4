"""Result files: one self-describing HDF5 file per run, and a small API to read them back.

Layout (format version 3):
    /            attrs: format, format_version, model, version, code_sha256 (the source of the models
                 and the harness), analysis, scene, scene_path, title, scene_sha256, duration,
                 output_interval, status, t_fail, validity (in words), validity_t, validity_quantity,
                 validity_value, validity_limit, validity_reason (the same as data: NaN and "" where
                 they do not apply), attrs_sha256
    /scene.toml  the scene file's text, as run (UTF-8 bytes, uint8)
    /options     attrs: the model's option values (JSON in attr "json" too)
    /stats       attrs: wall_time, steps, rhs or Newton counts, ...
    /metadata    attr "json": model-specific notes
    /t           output times (s)
    /series/NAME one dataset per column of MODEL.md section 4 (SI units)
    /snapshots   beam shapes at the picture instants (comparisons/snapshots.py), if kept

Every dataset carries HDF5's Fletcher-32 checksum per chunk, and ``attrs_sha256`` is the
sha256 of every attribute and of the list of objects with their shapes, so damage to the
data, the attributes or the layout is found when the file is read, not taken for numbers.
A file is made in memory and written in one piece under a unique temporary name in its folder,
then renamed into place (files.write_atomic): readers and concurrent writers only ever see a
whole file, and a full or failing disk leaves no partial one.
"""
from __future__ import annotations

import functools
import hashlib
import importlib.util
import json
import os
import tempfile
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import h5py
import numpy as np

from ..quantities import ENERGIES, SECTION4, TIP
from . import snapshots as snapshot_layout
from .files import hdf5_image, memory_hdf5, why_not_written, write_atomic

FORMAT = "beamval-result"
FORMAT_VERSION = 3          # 3: the validity as data besides its sentence
DIGEST_ATTR = "attrs_sha256"
ANALYSES = ("dynamic", "static")


class ResultError(ValueError):
    """A result file that cannot be written, read or used as asked; names the file and the fix.

    Parameters
    ----------
    path : path-like
        The file.
    message : str
        What is wrong and the fix; the error's text is "<path>: <message>".
    """

    def __init__(self, path, message: str):
        self.path, self.message = str(path), message
        super().__init__(f"{path}: {message}")

    def __reduce__(self):                    # raised in report worker processes and sent back
        return type(self), (self.path, self.message)


class ResultWriteError(ResultError):
    """What was computed could not be written (a full, read-only or failing disk).

    The command then fails (exit 1), where a refused input (ResultError, exit 2) is the
    caller's to fix.

    Parameters
    ----------
    path : path-like
        The file that could not be written.
    message : str
        What is lost, the reason and the fixes.
    """


# the code a result depends on: the models and their adapters, and the harness's path from a scene
# to a result file (an edit of the pages or the studies changes no result, and keeps a study's store valid)
PACKAGES = ("modal_model", "fem_reference", "rigid_model", "comparisons.models", "comparisons.scenes",
            "comparisons.runs")


def suite_version() -> str:
    """The installed beamval's version.

    Returns
    -------
    str
        The distribution's version, or "unknown" in a source tree that was not installed.
    """
    try:
        return version("beamval")
    except PackageNotFoundError:
        return "unknown"


@functools.lru_cache(maxsize=1)
def code_sha256() -> str:
    """One hash of the source a result depends on (PACKAGES), as installed.

    It tells two builds of one version apart (an edit, a checkout of another commit), with or
    without git. Computed once per process.

    Returns
    -------
    str
        The hex sha256 of every ``.py`` file of those packages, with its path, in sorted order.
    """
    h = hashlib.sha256()
    for package in PACKAGES:
        root = Path(importlib.util.find_spec(package).origin).parent      # found, not imported
        for path in sorted(root.rglob("*.py")):
            h.update(package.encode() + b"/" + str(path.relative_to(root)).encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def scene_sha256(text: str) -> str:
    """The sha256 of a scene file's text, as result files record it.

    Parameters
    ----------
    text : str
        The scene file's text.

    Returns
    -------
    str
        The hex digest of its UTF-8 bytes.
    """
    return hashlib.sha256(text.encode()).hexdigest()


# ---------------------------------------------------------------- writing

def check_writable(path) -> Path:
    """Refuse, before any computing, a result path that could not be written at the end.

    Parameters
    ----------
    path : path-like
        The result file to be written; its folder is made if missing.

    Returns
    -------
    Path
        ``path``, its folder now existing and shown writable.

    Raises
    ------
    ResultError
        When the path is a folder, a parent is a file, or the folder cannot be made or written.
    """
    path = Path(path)
    if path.is_dir():
        raise ResultError(path, "is a folder; give a file name for the result, such as "
                                f"{path / 'scene.model.h5'}")
    for up in path.parents:
        if up.exists():
            if not up.is_dir():
                raise ResultError(path, f"cannot be created: {up} is a file, not a folder; "
                                        "choose another output path")
            break
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ResultError(path, f"its folder {path.parent} cannot be created ({e.strerror}); "
                                "choose another output path") from None
    try:
        fd, probe = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".check")
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise ResultError(path, f"its folder {path.parent} is not writable ({e.strerror}); "
                                "choose another output path or make the folder writable") from None
    return path


class _Checksummed:
    """A group whose datasets are all created with Fletcher-32, for writers that know nothing of it."""

    def __init__(self, group):
        self._group = group
        self.attrs = group.attrs

    def create_dataset(self, name, data):
        return self._group.create_dataset(name, data=np.asarray(data), fletcher32=True)

    def create_group(self, name):
        return _Checksummed(self._group.create_group(name))


def _plain(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    return value


def _attrs_digest(f: h5py.File) -> str:
    """sha256 of every attribute and of every object's name, kind, shape and dtype (HDF5 has no
    checksum of its own for attributes in the default file format)."""
    entries = []

    def add(name, obj):
        shape = [list(obj.shape), str(obj.dtype)] if isinstance(obj, h5py.Dataset) else "group"
        attrs = sorted((k, _plain(v)) for k, v in obj.attrs.items() if not (name == "/" and k == DIGEST_ATTR))
        entries.append([name, shape, attrs])

    add("/", f)
    f.visititems(add)
    return hashlib.sha256(json.dumps(entries, sort_keys=True, default=str).encode()).hexdigest()


def write_result(path, *, model: str, scene, t, series: dict, options: dict, stats: dict, metadata: dict,
                 status: str = "ok", t_fail=None, snapshots: dict | None = None,
                 analysis: str = "dynamic", validity: str = "valid", violation: dict | None = None) -> Path:
    """Write a whole result file at ``path``; when two runs write the same path, the later wins whole.

    The file is made in memory and written in one piece (files.write_atomic): a folder that cannot
    take it raises ResultWriteError, naming the path and the reason, and leaves no partial file.
    The layout is the module's.

    Parameters
    ----------
    path : path-like
        The result file.
    model : str
        The model's name (or an imported result's).
    scene : Scene
        The scene run: its name, path, title, text, duration and output interval are recorded.
    t : array_like, shape (n,)
        Output times (s), or a static solve's step fractions.
    series : dict of str to array_like, shape (n,)
        The columns (MODEL.md section 4 names, SI units).
    options : dict
        The model's option values as run.
    stats : dict
        Figures of the run (wall time, steps, ...); plain numbers, strings or booleans.
    metadata : dict
        Model-specific notes, kept as JSON.
    status : str, optional
        "ok", or why the run ended early.
    t_fail : float or None, optional
        Where it ended early (s or step fraction).
    snapshots : dict or None, optional
        Beam shapes in the ``runs.snapshots`` layout.
    analysis : {"dynamic", "static"}, optional
        The kind of analysis.
    validity : str, optional
        "valid", or from when the answer is not one, in words.
    violation : dict or None, optional
        The same as data: t and quantity, value, limit, or t and reason.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ValueError
        For an unknown analysis.
    ResultWriteError
        When the folder cannot take the file.
    """
    if analysis not in ANALYSES:
        raise ValueError(f"unknown analysis {analysis!r}; one of {', '.join(ANALYSES)}")
    path = Path(path)
    with memory_hdf5(path.name) as f:
        f.attrs.update(format=FORMAT, format_version=FORMAT_VERSION, model=model, version=suite_version(),
                       code_sha256=code_sha256(),
                       analysis=analysis, scene=scene.name, scene_path=str(scene.path), title=scene.title,
                       scene_sha256=scene_sha256(scene.text), duration=float(scene.duration),
                       output_interval=float(scene.output_interval), status=status, validity=validity,
                       t_fail=np.nan if t_fail is None else float(t_fail), **_violation_attrs(violation))
        root = _Checksummed(f)
        root.create_dataset("scene.toml", np.frombuffer(scene.text.encode(), dtype=np.uint8))
        g = f.create_group("options")
        g.attrs["json"] = json.dumps(options)
        for k, v in options.items():
            g.attrs[k] = v if not isinstance(v, (list, tuple)) else np.asarray(v)
        s = f.create_group("stats")
        for k, v in stats.items():
            s.attrs[k] = v
        f.create_group("metadata").attrs["json"] = json.dumps(metadata, default=str)
        root.create_dataset("t", np.asarray(t, float))
        ser = root.create_group("series")
        for k, v in series.items():
            ser.create_dataset(k, np.asarray(v, float))
        if snapshots:
            snapshot_layout.write(root.create_group("snapshots"), snapshots)
        f.attrs[DIGEST_ATTR] = _attrs_digest(f)
        image = hdf5_image(f)
    return write_whole(path, image, f"the {len(t)} samples computed are lost", "choose another output path")


def _violation_attrs(violation: dict | None) -> dict:
    v = violation or {}
    return {"validity_t": float(v.get("t", np.nan)), "validity_quantity": str(v.get("quantity", "")),
            "validity_value": float(v.get("value", np.nan)), "validity_limit": float(v.get("limit", np.nan)),
            "validity_reason": str(v.get("reason", ""))}


def write_whole(path, data: bytes, lost: str, fix: str) -> Path:
    """Write ``data`` at ``path``, whole or not at all (files.write_atomic), making its folder.

    Parameters
    ----------
    path : path-like
        The file.
    data : bytes
        Its whole content.
    lost : str
        What is lost if it cannot be written, for the message ("the 2001 samples computed are lost").
    fix : str
        The other way out besides the disk's own fix ("choose another output path").

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ResultWriteError
        Naming the path, what is lost, the reason and the fixes.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        return write_atomic(path, data)
    except OSError as e:
        raise ResultWriteError(path, f"cannot be written, so {lost} {why_not_written(e, path.parent)}, "
                                     f"or {fix}") from None


# ---------------------------------------------------------------- reading

@dataclass
class Result:
    """A result file read back (`read_result`).

    Indexing by a column's name gives its series; ``"t"`` (or ``"step_fraction"``) gives ``t``.

    Parameters
    ----------
    path : str
        The file it was read from.
    model : str
        The model's name, or an imported result's.
    status : str
        "ok", or why the run ended early.
    t_fail : float or None
        Where it ended early (s, or step fraction); None for a whole run.
    t : ndarray, shape (n,)
        Output times (s), or a static solve's step fractions.
    series : dict of str to ndarray, shape (n,)
        The columns (MODEL.md section 4 names, SI units).
    options : dict
        The model's option values as run.
    stats : dict
        Figures of the run (wall time, steps, ...).
    metadata : dict
        Model-specific notes.
    scene_text : str
        The scene file's text, as run.
    attrs : dict
        The file's root attributes (the module's layout), as plain Python values.
    snapshots : dict or None, optional
        Beam shapes in the ``runs.snapshots`` layout, if kept.
    """
    path: str
    model: str
    status: str
    t_fail: float | None
    t: np.ndarray
    series: dict
    options: dict
    stats: dict
    metadata: dict
    scene_text: str
    attrs: dict
    snapshots: dict | None = None

    def columns(self) -> list[str]:
        """The series' names, in the file's order.

        Returns
        -------
        list of str
            Every column but ``t``.
        """
        return list(self.series)

    def __getitem__(self, name) -> np.ndarray:
        return self.t if name in ("t", STATIC_ABSCISSA) else self.series[name]

    @property
    def scene_sha256(self) -> str:
        """The sha256 of the scene text it was computed from ("" if the file does not say)."""
        return self.attrs.get("scene_sha256", "")

    @property
    def analysis(self) -> str:
        """The kind of analysis, "dynamic" or "static"."""
        return self.attrs.get("analysis", "dynamic")

    @property
    def validity(self) -> str:
        """"valid", or which of the model's stated validity limits was first exceeded, and when."""
        return self.attrs.get("validity", "valid")

    @property
    def violation(self) -> dict | None:
        """Where the run left its model's validity, as data; None for a valid run.

        A dict of t and either quantity, value and limit (a stated limit exceeded) or reason (a
        failure).
        """
        t = _plain(self.attrs.get("validity_t"))
        if t is None or not np.isfinite(t):
            return None
        quantity = _plain(self.attrs.get("validity_quantity"))
        if quantity:
            return {"t": float(t), "quantity": quantity, "value": float(_plain(self.attrs["validity_value"])),
                    "limit": float(_plain(self.attrs["validity_limit"]))}
        return {"t": float(t), "reason": _plain(self.attrs.get("validity_reason"))}

    @property
    def invalid_from(self) -> float | None:
        """Where the run left its model's validity (s, or step fraction); None for a valid run."""
        v = self.violation
        return None if v is None else v["t"]

    @property
    def t_end(self) -> float:
        """The last output time (s, or step fraction); 0 for a result without samples."""
        return float(self.t[-1]) if len(self.t) else 0.0


def _rerun(path, model=None) -> str:
    return f"re-run the model to write it anew (beamval run SCENE --model {model or 'MODEL'} --out {path})"


def read_result(path) -> Result:
    """Read a whole result file, every dataset at once, so that damage is found here and not later.

    Every dataset's Fletcher-32 checksum, the attributes' sha256 and the scene text's sha256
    are checked.

    Parameters
    ----------
    path : path-like
        The result file.

    Returns
    -------
    Result
        The file's contents.

    Raises
    ------
    ResultError
        Naming the file and the fix, for a missing, unreadable, empty, truncated, damaged,
        foreign or other-version file.
    """
    path = Path(path)
    if not path.exists():
        raise ResultError(path, "no such result file")
    if path.is_dir():
        raise ResultError(path, "is a folder, not a result file")
    if not os.access(path, os.R_OK):
        raise ResultError(path, "cannot be read: permission denied; make it readable or copy it elsewhere")
    size = path.stat().st_size
    if size == 0:
        raise ResultError(path, f"is empty (0 bytes), not a result file; {_rerun(path)}")
    try:
        if not h5py.is_hdf5(path):
            raise ResultError(path, f"is not an HDF5 file, so not a {FORMAT} file; give a file written by beamval run")
        with h5py.File(path, "r") as f:
            return _read(f, path)
    except ResultError:
        raise
    except Exception as e:               # h5py's errors for damage come as OSError, KeyError, ValueError, ...
        why = " ".join(str(e).split()) or type(e).__name__
        what = "is truncated" if "truncated" in why else "is damaged"
        raise ResultError(path, f"{what} and cannot be read ({size} bytes; {why}); {_rerun(path)}") from None


def _read(f: h5py.File, path: Path) -> Result:
    fmt = _plain(f.attrs.get("format"))
    if fmt != FORMAT:
        raise ResultError(path, f"is an HDF5 file but not a {FORMAT} file (its 'format' attribute is "
                                f"{fmt!r}); give a file written by beamval run")
    found = _plain(f.attrs.get("format_version"))
    model = _plain(f.attrs.get("model"))
    rerun = _rerun(path, model if isinstance(model, str) else None)
    if not isinstance(found, int):
        raise ResultError(path, f"has no valid format_version attribute ({found!r}); {rerun}")
    if found > FORMAT_VERSION:
        raise ResultError(path, f"was written by a newer beamval (result format version {found}; this one reads "
                                f"version {FORMAT_VERSION}); update beamval to read it")
    if found < FORMAT_VERSION:
        lacks = ("checksums and what they were computed from" if found < 2 else
                 "where they left their model's validity as data")
        raise ResultError(path, f"is result format version {found}, written before results carried {lacks}; "
                                f"this beamval reads version {FORMAT_VERSION}: {rerun}")
    if _plain(f.attrs.get(DIGEST_ATTR)) != _attrs_digest(f):
        raise ResultError(path, "is damaged: its attributes or list of datasets (model, options, stats, "
                                f"metadata, provenance) do not match their recorded sha256; {rerun}")
    data = {}

    def load(name, obj):
        if not isinstance(obj, h5py.Dataset):
            return
        if not obj.fletcher32:
            raise ResultError(path, f"dataset /{name} carries no checksum, so the file was not written by "
                                    f"beamval or was altered; {rerun}")
        try:
            data[name] = obj[()]
        except OSError as e:
            raise ResultError(path, f"is damaged: dataset /{name} fails its Fletcher-32 checksum "
                                    f"({' '.join(str(e).split())}); {rerun}") from None

    f.visititems(load)
    scene_text = data["scene.toml"].tobytes().decode("utf-8")
    if scene_sha256(scene_text) != f.attrs["scene_sha256"]:
        raise ResultError(path, f"is damaged: its scene text does not match its recorded sha256; {rerun}")
    attrs = {k: _plain(v) for k, v in f.attrs.items()}
    t_fail = attrs.get("t_fail")
    return Result(
        path=str(path), model=attrs["model"], status=attrs["status"],
        t_fail=None if t_fail is None or np.isnan(t_fail) else float(t_fail),
        t=data["t"], series={k: data[f"series/{k}"] for k in f["series"]},
        options=json.loads(f["options"].attrs["json"]),
        stats={k: _plain(v) for k, v in f["stats"].attrs.items()},
        metadata=json.loads(f["metadata"].attrs["json"]),
        scene_text=scene_text, attrs=attrs,
        snapshots=snapshot_layout.read(f["snapshots"]) if "snapshots" in f else None)


STATIC_ABSCISSA = "step_fraction"     # a static result's /t: the fraction of the load (or prescribed value)


def export_columns(result: Result) -> list[str]:
    """The columns of a result's export, in their documented order.

    Parameters
    ----------
    result : Result
        The result.

    Returns
    -------
    list of str
        The abscissa (``t``, or ``step_fraction`` for a static result), then per beam the MODEL.md
        section 4 columns and the tip positions the result holds, then the energies, then any
        extra columns (probes, the load factor).
    """
    n = 1
    while f"theta_{n + 1}" in result.series:
        n += 1
    abscissa = STATIC_ABSCISSA if result.analysis == "static" else "t"
    cols = [abscissa] + [f"{q}_{i}" for i in range(1, n + 1) for q in SECTION4 + TIP if f"{q}_{i}" in result.series]
    cols += [e for e in ENERGIES if e in result.series]
    return cols + [c for c in result.series if c not in cols]


def export_csv(result: Result, path) -> Path:
    """Write a result's columns as CSV, a header row then one row per sample (10 significant digits).

    Parameters
    ----------
    result : Result
        The result.
    path : path-like
        The CSV file to write.

    Returns
    -------
    Path
        ``path``.
    """
    cols = export_columns(result)
    table = np.column_stack([result[c] for c in cols])
    np.savetxt(path, table, delimiter=",", header=",".join(cols), comments="", fmt="%.10g")
    return Path(path)
