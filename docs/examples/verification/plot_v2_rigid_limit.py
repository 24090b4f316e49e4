"""
The rigid limit: a stiff beam swings with the compound pendulum
===============================================================

A beam ten thousand times stiffer than steel is a rigid bar: released horizontally, it swings
with the compound pendulum's period :math:`T = 4\\sqrt{2l/(3g)}\\,K(1/2)` (amplitude
:math:`\\pi/2`, :math:`I = ml^2/3` about the pin, weight at :math:`l/2`). Both the modal model and the
rigid-body model must find it: ``tests/test_modal_limits.py`` asserts 1e-4 on the modal model's
period, ``tests/test_rigid_model.py`` the rigid model's.
"""
import matplotlib.pyplot as plt
import numpy as np
from scipy.special import ellipk

import rigid_model as rm
from modal_model import Beam, ModalOptions, Pin, System, simulate

l, g = 1.0, 9.81
period = 4 * np.sqrt(2 * l / (3 * g)) * ellipk(0.5)
stiff = Beam(length=l, width=0.004, height=0.004, youngs_modulus=2.1e15, density=7800.0)
modal = simulate(System(beams=(stiff,), joints=(Pin(0),)), 1.1 * period, 1e-3,
                 ModalOptions(axial="rigid", transverse_modes=1, rtol=1e-10, atol=1e-12))
rigid = rm.simulate(rm.System(beams=(rm.Beam(l, 0.004, 0.004, density=7800.0),), joints=(rm.Pin(0),)),
                    1.1 * period, 1e-3)


def return_time(t, omega):
    """The last sign change of omega (back at the release point), interpolated linearly."""
    s = np.where(np.diff(np.sign(omega[10:])) != 0)[0] + 10
    i = s[-1]
    return t[i] - omega[i] * (t[i + 1] - t[i]) / (omega[i + 1] - omega[i])


for name, res in (("modal", modal), ("rigid", rigid)):
    measured = return_time(res.t, res.series["omega_1"])
    print(f"{name}: period {measured:.6f} s, analytic {period:.6f} s, relative error {measured / period - 1:.1e}")

# %%
fig, ax = plt.subplots(figsize=(7, 3.8))
ax.plot(rigid.t, rigid.series["theta_1"], label="rigid model")
ax.plot(modal.t, modal.series["theta_1"], "--", label="modal model, E = 2.1e15 Pa")
ax.axvline(period, color="k", ls=":", label=f"analytic period {period:.4f} s")
ax.set_xlabel("t (s)")
ax.set_ylabel("theta_1 (rad)")
ax.legend()
fig.tight_layout()
