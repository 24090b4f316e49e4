"""
Importing another code's result
===============================

``beamval import SCENE FILE --as NAME --out RESULT.h5`` turns the series another code computed for
a scene into a result file that ``beamval compare`` judges like a model's. From Python it is
:func:`comparisons.runs.imported.import_result`. The file is a CSV with a header row (or an HDF5 file
of 1-d datasets) holding ``t`` and any of the scene's columns, in SI units with the suite's sign
conventions; series on another time grid are interpolated linearly onto the scene's, and the
result says so.

The "other code" here is a coarse corotational model built directly with the ``fem_reference``
library (eight elements per beam, a 0.2 ms step), sampled every 2 ms: a different resolution and a
different output grid from the scene's. Its CSV is imported and judged against the FE reference at
the scene's own resolution.
"""
import csv
import tempfile
from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import fem_reference as fe
from comparisons.metrics.compare import compare_scene
from comparisons.runs.imported import import_result
from comparisons.runs.results import read_result
from comparisons.runs.run import run_model
from comparisons.scenes.reader import load_scene

work = Path(tempfile.mkdtemp(prefix="beamval-import-"))
scene = replace(load_scene("paper_single_elastic"), duration=0.3, picture_times=())

# %%
# The other code: the paper's elastic pendulum, written out by hand in that library's terms.
system = fe.System(beams=[fe.Beam(1.0, 0.004, 0.004, 2.1e11, 7800.0)], joints=[fe.Pin(0)], gravity=(0.0, -9.81))
other = fe.simulate(system, 0.3, 2e-3, fe.FEOptions(elements_per_beam=8, dt=2e-4))
columns = ("theta_1", "omega_1", "w_mid_1", "M_mid_1")
with open(work / "othercode.csv", "w", newline="") as f:
    writer = csv.writer(f)
    writer.writerow(("t",) + columns)
    writer.writerows(zip(other.t, *(other.series[c] for c in columns)))
print(len(other.t), "samples every 2 ms, columns", columns)

# %%
# The import: checked against the scene (columns it has, a time axis covering the run), put on its
# output grid, written as a result named ``othercode``.
path, grid = import_result(scene, work / "othercode.csv", "othercode", work / "single.othercode.h5")
imported = read_result(path)
print(path.name, "-", grid)
print("provenance:", {k: imported.metadata[k] for k in ("source", "grid")})

# %%
# Judged against the reference as ``beamval compare --result othercode=FILE`` would.
reference = run_model(scene, "fem")
comparison = compare_scene(scene, imported.t, imported.series, reference.t, reference.series)
for quantity in comparison.columns:
    row = comparison.row(quantity)
    print(f"{quantity:8s} max_rel {row['max_rel']:.2e}  rms_rel {row['rms_rel']:.2e}")

# %%
# The imported series (its own 2 ms samples as dots) on the reference's.
fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
for ax, c, scale, unit in ((axes[0], "w_mid_1", 1e3, "mm"), (axes[1], "M_mid_1", 1.0, "N m")):
    ax.plot(reference.t, scale * reference.series[c], label="FE reference (scene's resolution)")
    ax.plot(other.t, scale * other.series[c], ".", ms=3, label="other code, as sampled")
    ax.plot(imported.t, scale * imported[c], "--", lw=0.9, label="imported, on the scene's grid")
    ax.set_ylabel(f"{c} ({unit})")
axes[0].legend(fontsize="small")
axes[1].set_xlabel("t (s)")
fig.tight_layout()
print("largest gap between the imported and the reference moment:",
      f"{np.abs(imported['M_mid_1'] - reference.series['M_mid_1']).max():.3e} N m")
