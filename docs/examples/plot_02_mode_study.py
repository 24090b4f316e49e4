"""
A mode study and its Pareto front
=================================

A study runs many configurations of one scene, judges each against the FE reference and records
what it cost. :func:`comparisons.studies.design.sweep_points` turns ``--sweep`` arguments into
points (each checked against the scene), :func:`comparisons.studies.study.run_study` runs them and
returns a :class:`~comparisons.studies.study.Study` whose rows are ``study.csv``'s. A point is on
the Pareto front of a quantity when no other point is both cheaper and at least as accurate.

This study sweeps the transverse modes of the elasto-plastic single pendulum over its first 0.1 s,
with the reference at its ``default`` resolution, so that it takes seconds.
"""
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from comparisons.scenes.reader import BUNDLED, parse_scene
from comparisons.studies.design import sweep_points
from comparisons.studies.study import run_study

# %%
# A study's points run in worker processes that read the scene from its file: a shortened copy of
# the bundled scene is written to a folder of its own.
work = Path(tempfile.mkdtemp(prefix="beamval-study-"))
text = (BUNDLED / "paper_single_epp.toml").read_text().replace("duration = 2.0", "duration = 0.1")
(work / "short_epp.toml").write_text(text)
scene = parse_scene(text, work / "short_epp.toml")

points = sweep_points(scene, ["modal.transverse_modes=1,2,3,4,6"])
print([p.label for p in points])

# %%
# ``store=None``: every point is computed, into the study's own folder; ``jobs=1`` runs them in this
# process (more jobs start worker processes, and a script must then guard its body with
# ``if __name__ == "__main__":``). The reference's own error, against one refinement beyond it, is
# the floor below which a point's error is not resolved.
study = run_study(scene, points, work / "study", reference_resolution="default", jobs=1, store=None,
                  progress=False)
for row in study.rows:
    print(f"{row['label']:28s} wall {row['wall_s']:.3f} s   w_mid_1 rms_rel {row['w_mid_1.rms_rel']:.4f}"
          f"   pareto {row['pareto.w_mid_1']}")
print("reference floor, w_mid_1:", f"{study.floor['w_mid_1']:.2e}")

# %%
# Error against wall time for the deflection and the moment, the Pareto front joined. Wall times of
# runs this short are a few milliseconds and move with the machine's load; the errors do not.
fig, axes = plt.subplots(1, 2, figsize=(9, 4), sharey=True)
for ax, quantity in zip(axes, ("w_mid_1", "M_mid_1")):
    rows = sorted(study.rows, key=lambda r: r["wall_s"])
    ax.loglog([r["wall_s"] for r in rows], [r[f"{quantity}.rms_rel"] for r in rows], "o", color="0.6")
    front = [r for r in rows if r[f"pareto.{quantity}"]]
    ax.loglog([r["wall_s"] for r in front], [r[f"{quantity}.rms_rel"] for r in front], "o-", label="Pareto front")
    for r in rows:
        ax.annotate(str(r["transverse_modes"]), (r["wall_s"], r[f"{quantity}.rms_rel"]),
                    textcoords="offset points", xytext=(4, 4))
    ax.axhline(study.floor[quantity], ls=":", color="k", label="reference floor")
    ax.set_xlabel("wall time (s)")
    ax.set_title(quantity)
axes[0].set_ylabel("RMS error / reference peak")
axes[0].legend()
fig.tight_layout()
