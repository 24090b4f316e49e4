"""Result files: one self-describing HDF5 file per run, and a small API to read them back.

Layout:
    /            attrs: format, format_version, model, version, scene, title, status, t_fail
    /scene.toml  the scene file's text, as run
    /options     attrs: the model's option values (JSON in attr "json" too)
    /stats       attrs: wall_time, steps, rhs or Newton counts, ...
    /metadata    attr "json": model-specific notes
    /t           output times (s)
    /series/NAME one dataset per column of MODEL.md section 4 (SI units)
    /snapshots   beam shapes at the picture instants (comparisons/snapshots.py), if kept
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import h5py
import numpy as np

from . import snapshots as snapshot_layout

FORMAT = "beamval-result"
FORMAT_VERSION = 1


def suite_version() -> str:
    try:
        return version("beamval")
    except PackageNotFoundError:
        return "unknown"


def write_result(path, *, model: str, scene, t, series: dict, options: dict, stats: dict, metadata: dict,
                 status: str = "ok", t_fail=None, snapshots: dict | None = None) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".part")
    with h5py.File(tmp, "w") as f:
        f.attrs.update(format=FORMAT, format_version=FORMAT_VERSION, model=model, version=suite_version(),
                       scene=scene.name, title=scene.title, status=status,
                       t_fail=np.nan if t_fail is None else float(t_fail))
        f.create_dataset("scene.toml", data=scene.text)
        g = f.create_group("options")
        g.attrs["json"] = json.dumps(options)
        for k, v in options.items():
            g.attrs[k] = v if not isinstance(v, (list, tuple)) else np.asarray(v)
        s = f.create_group("stats")
        for k, v in stats.items():
            s.attrs[k] = v
        f.create_group("metadata").attrs["json"] = json.dumps(metadata, default=str)
        f.create_dataset("t", data=np.asarray(t, float))
        ser = f.create_group("series")
        for k, v in series.items():
            ser.create_dataset(k, data=np.asarray(v, float))
        if snapshots:
            snapshot_layout.write(f.create_group("snapshots"), snapshots)
    tmp.replace(path)
    return path


@dataclass
class Result:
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
        return list(self.series)

    def __getitem__(self, name) -> np.ndarray:
        return self.t if name == "t" else self.series[name]


def read_result(path) -> Result:
    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != FORMAT:
            raise ValueError(f"{path}: not a {FORMAT} file")
        attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items()}
        t_fail = attrs.get("t_fail")
        return Result(
            path=str(path), model=attrs["model"], status=attrs["status"],
            t_fail=None if t_fail is None or np.isnan(t_fail) else float(t_fail),
            t=f["t"][()], series={k: f["series"][k][()] for k in f["series"]},
            options=json.loads(f["options"].attrs["json"]),
            stats={k: (v.item() if hasattr(v, "item") else v) for k, v in f["stats"].attrs.items()},
            metadata=json.loads(f["metadata"].attrs["json"]),
            scene_text=f["scene.toml"][()].decode() if isinstance(f["scene.toml"][()], bytes) else f["scene.toml"][()],
            attrs=attrs, snapshots=snapshot_layout.read(f["snapshots"]) if "snapshots" in f else None)


SECTION4_ORDER = ("theta", "omega", "w_mid", "M_mid", "eps_p_bot", "eps_p_top")
ENERGY_ORDER = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_numerical", "E_total")


def export_columns(result: Result) -> list[str]:
    """The MODEL.md section 4 columns in their documented order, then any extra columns."""
    n = 1
    while f"theta_{n + 1}" in result.series:
        n += 1
    cols = ["t"] + [f"{q}_{i}" for i in range(1, n + 1) for q in SECTION4_ORDER if f"{q}_{i}" in result.series]
    cols += [e for e in ENERGY_ORDER if e in result.series]
    return cols + [c for c in result.series if c not in cols]


def export_csv(result: Result, path) -> Path:
    cols = export_columns(result)
    table = np.column_stack([result[c] for c in cols])
    np.savetxt(path, table, delimiter=",", header=",".join(cols), comments="", fmt="%.10g")
    return Path(path)
