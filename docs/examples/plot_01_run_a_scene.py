"""
Running a scene from Python and plotting both models
====================================================

A scene is read with :func:`comparisons.scenes.reader.load_scene` (a bundled scene's name, or a
path to a TOML file), and any installed model runs on it with
:func:`comparisons.runs.run.run_model`, which returns the model's
:class:`~comparisons.models.protocol.RunOutput` without writing a file. Here the paper's
elasto-plastic single pendulum runs for 0.3 s in the modal model, the FE reference and the rigid
limit, and :func:`comparisons.metrics.compare.compare_scene` judges the modal run against the
reference.
"""
from dataclasses import replace

import matplotlib.pyplot as plt

from comparisons.metrics.compare import compare_scene, format_table
from comparisons.runs.run import run_model
from comparisons.scenes.reader import load_scene

# %%
# The bundled scene runs 2 s; a shorter duration keeps this example quick. ``picture_times`` are
# the report's picture instants, of no use here.
scene = replace(load_scene("paper_single_epp"), duration=0.3, picture_times=())
print(scene.title, "-", len(scene.beams), "beam,", scene.duration, "s")

# %%
# Each model with the scene's own options (``[modal]``, ``[fem]``); keyword overrides would replace
# some of them, as ``run_model(scene, "modal", transverse_modes=6)``.
runs = {name: run_model(scene, name) for name in ("modal", "fem", "rigid")}
for name, out in runs.items():
    print(f"{name:6s} {out.status}, {out.validity}, {len(out.t)} samples")

# %%
# The midspan deflection and bending moment of the three models on the same axes. The rigid limit
# has no deflection; its moment is the one the section must carry for the bar to swing rigidly.
fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
for name, style in (("fem", "-"), ("modal", "--"), ("rigid", ":")):
    out = runs[name]
    axes[0].plot(out.t, 1e3 * out.series["w_mid_1"], style, label=name)
    axes[1].plot(out.t, out.series["M_mid_1"], style, label=name)
axes[0].set_ylabel("w_mid_1 (mm)")
axes[1].set_ylabel("M_mid_1 (N m)")
axes[1].set_xlabel("t (s)")
axes[0].legend()
axes[0].set_title("Paper single pendulum, elasto-plastic: the first 0.3 s")
fig.tight_layout()

# %%
# The metrics of the modal run against the reference, as ``beamval compare`` prints them.
modal, fem = runs["modal"], runs["fem"]
comparison = compare_scene(scene, modal.t, modal.series, fem.t, fem.series)
print(format_table(comparison))
