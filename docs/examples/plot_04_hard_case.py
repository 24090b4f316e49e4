"""
A hard case and its validity flag
=================================

Every model states where it stops being valid, and every run says whether it stayed inside:
``RunOutput.validity`` is ``"valid"`` or the first limit exceeded, in words, and
``RunOutput.violation`` the same as data (the instant, the quantity, its value and the limit).

Kane, Ryan and Banerjee's spin-up beam (1987) is the classic test: an 8 m cantilever on a hub spun
up to 6 rad/s in 15 s. Without geometric stiffening (``stiffening = "none"``, the zero-order model)
the assumed-mode model softens as the hub turns and its deflection grows without bound; with the
first-order stiffening terms it follows the FE reference. The bundled hard case
``hard/kane_spin_up_6_zero_order`` runs the zero-order model; the modal model flags the run once its
largest transverse deformation passes a tenth of the beam's length, long before the deflection is
absurd. The metrics judge the series only up to that instant.
"""
import matplotlib.pyplot as plt
import numpy as np

from comparisons.runs.run import run_model
from comparisons.scenes.reader import load_scene

OMEGA, RAMP = 6.0, 15.0          # the scene's clamp: spin-up to 6 rad/s over 15 s


def hub_angle(t):
    """Kane's prescribed hub angle, as the scene's ``rotation = {kind = "spin-up"}`` defines it."""
    return np.where(t <= RAMP, OMEGA / RAMP * (t**2 / 2 + (RAMP / (2 * np.pi))**2 * (np.cos(2 * np.pi * t / RAMP) - 1)),
                    OMEGA * (t - RAMP / 2))


def tip_in_hub_frame(out):
    """The tip's deflection across the hub's radial line, from its global position."""
    theta = hub_angle(out.t)
    return -out.series["x_tip_1"] * np.sin(theta) + out.series["y_tip_1"] * np.cos(theta)


# %%
# The zero-order scene and the first-order one, each run by the modal model; the FE reference on the
# first (both scenes give it the same options).
zero_order = load_scene("hard/kane_spin_up_6_zero_order")
first_order = load_scene("hard/kane_spin_up_6")
runs = {"modal, zero-order": run_model(zero_order, "modal"),
        "modal, first-order": run_model(first_order, "modal"),
        "FE reference": run_model(first_order, "fem")}
for name, out in runs.items():
    print(f"{name:20s} {out.validity}")
violation = runs["modal, zero-order"].violation
print("violation as data:", violation)

# %%
# The tip deflection in the hub frame. The zero-order run is shaded from where it left its
# validity: what it computes there is not an answer of the model it implements.
fig, ax = plt.subplots(figsize=(7.5, 4.2))
for (name, out), style in zip(runs.items(), ("-", "--", ":")):
    ax.plot(out.t, tip_in_hub_frame(out), style, label=name, lw=1.6)
ax.axvspan(violation["t"], zero_order.duration, color="C3", alpha=0.12,
           label=f"zero-order invalid from t = {violation['t']:.2f} s")
ax.set_ylim(-3, 1.5)
ax.set_xlabel("t (s)")
ax.set_ylabel("tip deflection in the hub frame (m)")
ax.set_title("Kane's spin-up beam, 6 rad/s")
ax.legend(loc="lower left")
fig.tight_layout()

# %%
# The first-order model stays valid and within a few percent of the reference's swing; Kane's
# published tip deflection dips to about -0.75 m during the spin-up.
d_modal, d_fem = tip_in_hub_frame(runs["modal, first-order"]), tip_in_hub_frame(runs["FE reference"])
print(f"FE reference: smallest tip deflection {d_fem.min():.3f} m; "
      f"first-order modal differs by at most {np.abs(d_modal - d_fem).max() / np.abs(d_fem).max():.2%} of it")
