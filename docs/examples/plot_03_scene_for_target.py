"""
Writing a scene for a target accuracy
=====================================

``beamval study SCENE --sweep ... --target M_mid_1.rms_rel=0.05 --write-scene cheapest.toml`` finds
the cheapest configuration that meets a target and writes the scene with its options. From Python
the same takes three calls: :meth:`Study.cheapest <comparisons.studies.study.Study.cheapest>`, then
:func:`comparisons.studies.answer.scene_with`, which sets the point's options in the scene's
``[modal]`` table and checks the text by loading it. The scene so written is run again here and
its error checked against the target.
"""
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from comparisons.metrics.compare import compare_scene
from comparisons.runs.run import run_model
from comparisons.scenes.reader import BUNDLED, parse_scene
from comparisons.studies.answer import parse_target, scene_with
from comparisons.studies.design import Point, sweep_points
from comparisons.studies.study import run_study

work = Path(tempfile.mkdtemp(prefix="beamval-target-"))
text = (BUNDLED / "paper_single_epp.toml").read_text().replace("duration = 2.0", "duration = 0.1")
(work / "short_epp.toml").write_text(text)
scene = parse_scene(text, work / "short_epp.toml")

# %%
# The modes against the plastic grid: the moment needs both.
points = sweep_points(scene, ["modal.transverse_modes=1,3,6", "modal.grid=[10,6],[20,10]"])
study = run_study(scene, points, work / "study", reference_resolution="default", jobs=1, store=None,
                  progress=False)

quantity, metric, limit = parse_target("M_mid_1.rms_rel=0.05")
best = study.cheapest(quantity, metric, limit, model="modal")
print("cheapest meeting the target:", best["label"], f"({best[f'{quantity}.{metric}']:.4f})")

# %%
# The scene with those options, as ``--write-scene`` would write it.
options = {k: best[k] for k in ("transverse_modes", "grid")}
point = Point("modal", tuple(sorted((k, tuple(v) if isinstance(v, list) else v) for k, v in options.items())))
written = scene_with(scene, point)
path = work / "cheapest.toml"
path.write_text(written)
print(written[written.index("[modal]"):].split("\n[")[0])

# %%
# Run the written scene as it is and judge it again: the target holds.
chosen = parse_scene(written, path)
modal, fem = run_model(chosen, "modal"), run_model(chosen, "fem", elements_per_beam=20, dt=1e-4)
again = compare_scene(chosen, modal.t, modal.series, fem.t, fem.series).row(quantity)[metric]
print(f"{quantity}.{metric} of the written scene: {again:.4f} (target {limit})")

# %%
# Every point's error on the moment, the target drawn across.
fig, ax = plt.subplots(figsize=(7, 4))
labels = [r["label"].removeprefix("modal: ") for r in study.rows]
errors = [r[f"{quantity}.{metric}"] for r in study.rows]
colours = ["C2" if e <= limit else "C3" for e in errors]
ax.barh(labels, errors, color=colours)
ax.axvline(limit, color="k", ls="--", label=f"target {limit}")
ax.set_xscale("log")
ax.set_xlabel(f"{quantity}.{metric}")
ax.set_title("Which configurations meet the target (green)")
ax.legend()
fig.tight_layout()
