"""
Reading and comparing result files
==================================

``beamval run`` writes one HDF5 result per model and scene; from Python,
:func:`comparisons.runs.run.run_scene` does the same and returns the file's path.
:func:`comparisons.runs.results.read_result` reads a whole file back (and refuses a damaged,
truncated or foreign one, naming it), giving a :class:`~comparisons.runs.results.Result`: the
series, the options as run, the run's statistics and the scene text it was computed from.
Two results of the same scene are judged with :func:`comparisons.metrics.compare.compare_scene`,
which is what ``beamval compare --result NAME=FILE --reference FILE`` does.
"""
import tempfile
from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt

from comparisons.metrics.compare import compare_scene
from comparisons.runs.results import export_csv, read_result
from comparisons.runs.run import run_scene
from comparisons.scenes.reader import load_scene

work = Path(tempfile.mkdtemp(prefix="beamval-results-"))
scene = replace(load_scene("paper_double_epp"), duration=0.25, picture_times=())

# %%
# Two files: the modal model, and the FE reference at its ``default`` resolution.
modal_path, _ = run_scene(scene, "modal", out=work / "double.modal.h5", progress=False)
fem_path, _ = run_scene(scene, "fem", out=work / "double.fem.h5", progress=False,
                        elements_per_beam=20, dt=1e-4)

# %%
# What a file holds besides its series.
modal, fem = read_result(modal_path), read_result(fem_path)
print("model:", modal.model, "| status:", modal.status, "| validity:", modal.validity)
print("columns:", ", ".join(modal.columns()))
print("options as run:", fem.options)
print("wall time:", f"{modal.stats['wall_time']:.3f} s (modal),", f"{fem.stats['wall_time']:.3f} s (fem)")
print("scene it was computed from:", modal.scene_text.splitlines()[0][:70], "...")

# %%
# Judged against each other, and exported as CSV (``beamval export RESULT --csv FILE``).
comparison = compare_scene(scene, modal.t, modal.series, fem.t, fem.series)
for quantity in ("theta_2", "w_mid_1", "w_mid_2", "M_mid_1"):
    row = comparison.row(quantity)
    print(f"{quantity:8s} max_rel {row['max_rel']:.4f}  rms_rel {row['rms_rel']:.4f}")
csv = export_csv(modal, work / "double.modal.csv")
print(csv.name, "first line:", csv.read_text().splitlines()[0][:80], "...")

# %%
# The two beams' midspan deflections from the files, and the discrepancy.
fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
for i, ax in zip((1, 2), axes):
    ax.plot(fem.t, 1e3 * fem[f"w_mid_{i}"], label="FE reference")
    ax.plot(modal.t, 1e3 * modal[f"w_mid_{i}"], "--", label="modal")
    ax.plot(modal.t, 1e3 * (modal[f"w_mid_{i}"] - fem[f"w_mid_{i}"]), color="0.5", lw=0.8, label="modal - FE")
    ax.set_ylabel(f"w_mid_{i} (mm)")
axes[0].legend(ncol=3)
axes[1].set_xlabel("t (s)")
axes[0].set_title("Elasto-plastic double pendulum: inner (1) and outer (2) beams")
fig.tight_layout()
