"""
A custom model through the protocol
===================================

Every model the harness runs is an adapter following :class:`comparisons.models.protocol.Model`:
a name, an option table, the columns it writes and ``run``, which returns a
:class:`~comparisons.models.protocol.RunOutput`. A package makes its model available to every
command by declaring an instance under the ``beamval.models`` entry-point group in its own
``pyproject.toml``::

    [project.entry-points."beamval.models"]
    smallangle = "my_package.adapter:MODEL"

after which ``beamval models`` lists it and ``beamval run SCENE --model smallangle``,
``beamval compare`` and ``beamval study --sweep smallangle.gravity_factor=...`` use it like the
suite's own. This example writes such a model (the small-angle compound pendulum, a rigid bar
linearised about its hanging rest) and calls it through the protocol directly, then judges it
against the suite's rigid-body model on a swing of 0.05 rad, where the linearisation's error is of
third order in the amplitude.
"""
import math

import matplotlib.pyplot as plt
import numpy as np

from comparisons.metrics.compare import compare_scene
from comparisons.models.protocol import Model, OptionDoc, OptionProblem, RunOutput
from comparisons.runs.run import run_model
from comparisons.scenes.reader import BUNDLED, parse_scene


class SmallAngle(Model):
    """One pinned uniform bar, linearised about its hanging rest."""
    name = "smallangle"
    title = "small-angle pendulum"
    description = "one pinned bar, linearised about its hanging rest"

    def options(self):
        return {"gravity_factor": OptionDoc("gravity_factor", 1.0, "a factor on g (1: the scene's)")}

    def check_options(self, scene, values):
        for key, value in values.items():
            if key != "gravity_factor":
                raise OptionProblem(key, "unknown option; known options are gravity_factor")
            if not isinstance(value, (int, float)) or not value > 0:
                raise OptionProblem(key, f"{value!r} must be a positive number")
        if len(scene.beams) != 1 or scene.joints[0].type != "pin":
            raise OptionProblem("(scene)", "one pinned beam only")
        return {k: float(v) for k, v in values.items()}

    def columns(self, scene):
        return ("theta_1", "omega_1", "x_tip_1", "y_tip_1")

    def run(self, scene, overrides, progress=None, snapshot_times=()):
        options = self.check_options(scene, {**scene.options_of(self.name), **overrides})
        beam = scene.beams[0]
        g = options.get("gravity_factor", 1.0) * math.hypot(*scene.gravity)
        rest = math.atan2(scene.gravity[1], scene.gravity[0])
        w = math.sqrt(1.5 * g / beam.length)           # I = m l^2 / 3 about the pin, weight at l / 2
        t = np.arange(round(scene.duration / scene.output_interval) + 1) * scene.output_interval
        theta = rest + (beam.initial_angle - rest) * np.cos(w * t)
        omega = -(beam.initial_angle - rest) * w * np.sin(w * t)
        x0, y0 = scene.joints[0].at
        series = {"theta_1": theta, "omega_1": omega, "x_tip_1": x0 + beam.length * np.cos(theta),
                  "y_tip_1": y0 + beam.length * np.sin(theta)}
        return RunOutput(t=t, series=series, stats={"wall_time": 0.0, "steps": len(t) - 1},
                         options={"gravity_factor": options.get("gravity_factor", 1.0)})


MODEL = SmallAngle()

# %%
# The paper's elastic pendulum released 0.05 rad from its hanging rest, for 2 s.
text = (BUNDLED / "paper_single_elastic.toml").read_text()
text = text.replace("initial_angle = 0.0", f"initial_angle = {-math.pi / 2 + 0.05!r}")
scene = parse_scene(text, BUNDLED / "paper_single_elastic.toml")
print("the option table:", MODEL.options())
try:
    MODEL.check_options(scene, {"gravity_factor": -1})
except OptionProblem as refusal:
    print("refused:", refusal)

# %%
# The protocol's ``run``, then the suite's rigid-body model on the same scene as the truth.
small = MODEL.run(scene, {})
rigid = run_model(scene, "rigid")
comparison = compare_scene(scene, small.t, small.series, rigid.t, rigid.series)
row = comparison.row("theta_1")
# The nonlinear pendulum's frequency is lower by a factor 1 - a^2 / 16 at amplitude a, so the
# linearised angle drifts out of phase by about a^3 w t / 16 after a time t.
w = math.sqrt(1.5 * 9.81 / scene.beams[0].length)
print(f"theta_1 against the rigid model: max_abs {row['max_abs']:.2e} rad; "
      f"a^3 w t / 16 at the end: {0.05**3 * w * scene.duration / 16:.2e} rad")

# %%
# With a wrong g the error grows: the option a study would sweep.
fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
axes[0].plot(rigid.t, rigid.series["theta_1"] + math.pi / 2, label="rigid model (nonlinear)")
for factor in (1.0, 1.1):
    out = MODEL.run(scene, {"gravity_factor": factor})
    axes[0].plot(out.t, out.series["theta_1"] + math.pi / 2, "--", label=f"small-angle, g x {factor}")
    axes[1].plot(out.t, out.series["theta_1"] - rigid.series["theta_1"], label=f"g x {factor}")
axes[0].set_ylabel("angle from rest (rad)")
axes[1].set_ylabel("small-angle - rigid (rad)")
axes[1].set_xlabel("t (s)")
axes[0].legend(fontsize="small")
axes[1].legend(fontsize="small")
fig.tight_layout()
