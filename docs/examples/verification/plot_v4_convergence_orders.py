"""
Convergence orders of the two integrators
=========================================

The modal model's RK4 (with its embedded third-order error estimate) must converge as
:math:`h^4` when its step is held fixed, and the FE reference's generalised-alpha as :math:`h^2`.
The modal check follows ``tests/test_modal_integrators.py``: a smooth problem (rigid axial, one
bending mode, 0.2 s of the paper's elastic pendulum), tolerances so loose that no step is rejected,
so that every step is ``max_step``, against DOPRI5 at rtol 1e-12; the test asserts an order of
4 +- 0.2. The FE reference runs the same pendulum with 10 elements at four steps, against a step
eight times smaller than the finest. Generalised-alpha is second-order by design; at these steps the
measured order of the angle is lower, about 1.4 to 1.5 (printed below). These steps do not resolve
the axial vibration the sudden release excites (the first axial mode at 1.3 kHz: omega dt = 0.8 at
1e-4 s), which the scheme damps rather than follows, so this range is not yet the asymptotic one.
No test asserts the FE reference's order in time; its refinement studies
(``fem_reference/NOTES.md``) measure its resolutions against finer runs instead.
"""
import matplotlib.pyplot as plt
import numpy as np

import fem_reference as fe
from modal_model import Beam, ModalOptions, Pin, System, simulate

beam = dict(length=1.0, width=0.004, height=0.004, youngs_modulus=2.1e11, density=7800.0)
duration, output_interval = 0.2, 5e-4

# %%
# RK4 at fixed steps.
system = System(beams=(Beam(**beam),), joints=(Pin(0),))
common = dict(axial="rigid", transverse_modes=1)
reference = simulate(system, duration, output_interval, ModalOptions(**common, integrator="dopri5", rtol=1e-12,
                                                                     atol=1e-14))
modal_steps, modal_errors = [4e-3, 2e-3, 1e-3, 5e-4], []
for step in modal_steps:
    res = simulate(system, duration, output_interval,
                   ModalOptions(**common, integrator="rk4", rtol=1.0, atol=1.0, max_step=step))
    modal_errors.append(max(np.abs(res.series[c] - reference.series[c]).max() for c in ("theta_1", "w_mid_1")))
modal_orders = np.log2(np.array(modal_errors[:-1]) / np.array(modal_errors[1:]))
print("RK4 errors", ", ".join(f"{e:.2e}" for e in modal_errors), "| orders", np.round(modal_orders, 2))

# %%
# Generalised-alpha (rho_inf = 0.9) at halved steps, the same 10 elements throughout, so that only
# the time discretisation differs; outputs every 1.6 ms, a whole number of every step.
fe_system = fe.System(beams=[fe.Beam(**beam)], joints=[fe.Pin(0)], gravity=(0.0, -9.81))
fine = fe.simulate(fe_system, duration, 1.6e-3, fe.FEOptions(elements_per_beam=10, dt=2.5e-5 / 2))
fe_steps, fe_errors = [8e-4, 4e-4, 2e-4, 1e-4], []
for dt in fe_steps:
    res = fe.simulate(fe_system, duration, 1.6e-3, fe.FEOptions(elements_per_beam=10, dt=dt))
    fe_errors.append(np.abs(res.series["theta_1"] - fine.series["theta_1"]).max())
fe_orders = np.log2(np.array(fe_errors[:-1]) / np.array(fe_errors[1:]))
print("generalised-alpha errors", ", ".join(f"{e:.2e}" for e in fe_errors), "| orders", np.round(fe_orders, 2))

# %%
fig, ax = plt.subplots(figsize=(6.5, 4.2))
ax.loglog(modal_steps, modal_errors, "o-", label="modal model, RK4 (theta, w_mid)")
ax.loglog(fe_steps, fe_errors, "s-", label="FE reference, generalised-alpha (theta)")
for steps, errors, order, where in ((modal_steps, modal_errors, 4, 0), (fe_steps, fe_errors, 2, 0)):
    h = np.array(steps)
    ax.loglog(h, errors[where] * (h / h[where]) ** order, "k:", lw=0.8)
    ax.annotate(f"slope {order}", (h[1], errors[where] * (h[1] / h[where]) ** order), textcoords="offset points",
                xytext=(6, -12))
ax.set_xlabel("time step (s)")
ax.set_ylabel("largest error over 0.2 s")
ax.set_title(f"measured orders: RK4 {modal_orders.mean():.2f}, generalised-alpha {fe_orders.mean():.2f}")
ax.legend(fontsize="small")
fig.tight_layout()
