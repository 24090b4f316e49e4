"""
The energy balance of both models
=================================

Each model reports its energies: kinetic, gravitational, elastic (the strain energy of the elastic
part of the strain), the plastic work dissipated so far and, where the integrator dissipates some
itself, ``E_numerical``; their sum ``E_total`` must stay at its initial value
(``comparisons.metrics.energy``). The FE reference closes its balance exactly by construction
(``E_numerical`` is what generalised-alpha took); the modal model's first-order truncation is not
exactly conservative: its error is of higher order in the modal coordinates
(``tests/test_modal_limits.py`` bounds it between 1e-9 and 1e-4 of the potential drop for the elastic
pendulum over 2 s). Here the elasto-plastic pendulum swings for 0.5 s.
"""
from dataclasses import replace

import matplotlib.pyplot as plt
import numpy as np

from comparisons.runs.run import run_model
from comparisons.scenes.reader import load_scene

scene = replace(load_scene("paper_single_epp"), duration=0.5, picture_times=())
runs = {"modal": run_model(scene, "modal"), "fem": run_model(scene, "fem", elements_per_beam=20, dt=1e-4)}

fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
for name, ax in zip(runs, axes[:2]):
    s, t = runs[name].series, runs[name].t
    for key in ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_total"):
        ax.plot(t, s[key] - (s[key][0] if key in ("E_grav", "E_total") else 0.0), label=key)
    ax.set_title(name)
    ax.set_xlabel("t (s)")
axes[0].set_ylabel("energy (J), gravity and total from their start")
axes[0].legend(fontsize="small")
for name, out in runs.items():
    s = out.series
    exchanged = s["E_grav"][0] - s["E_grav"].min()
    drift = (s["E_total"] - s["E_total"][0]) / exchanged
    axes[2].semilogy(out.t, np.maximum(np.abs(drift), 1e-16), label=name)
    print(f"{name}: largest |E_total - E_total(0)| = {np.abs(drift).max():.2e} of the {exchanged:.3f} J exchanged; "
          f"dissipated plastically {s['E_plastic'][-1]:.2e} J")
axes[2].set_title("|E_total - E_total(0)| / potential drop")
axes[2].set_xlabel("t (s)")
axes[2].legend()
fig.tight_layout()
