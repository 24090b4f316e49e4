"""
The static arc of a cantilever under an end moment
==================================================

Every section of a cantilever under an end moment carries the same moment, so the beam bends into
a circular arc whose curvature the elastic-perfectly-plastic rectangle's moment-curvature law gives:
:math:`\\kappa = M/EI` up to :math:`M_y`, then
:math:`M/M_y = \\tfrac32\\left(1 - (\\kappa_y/\\kappa)^2/3\\right)`. The tip lies at
:math:`(\\sin\\kappa l/\\kappa, (1-\\cos\\kappa l)/\\kappa)`. Here both models' static solvers run the
clamped paper beam at moments from 0.4 to 1.4 :math:`M_y`: the FE reference with 4 elements and
160 fibre layers (``tests/test_static_cantilever.py`` holds its tip within 2e-4), the modal model with
12 clamped-free modes (its tip converges only as about :math:`n^{-1.5}`: the modes have no curvature
at the free end, where the moment puts it).
"""
import math

import matplotlib.pyplot as plt
import numpy as np

import fem_reference as fe
import modal_model as mm
from modal_model.statics import solve_static

E, SIGMA_Y, B, H, L = 2.1e11, 5e6, 0.004, 0.004, 1.0
M_Y = SIGMA_Y * B * H**2 / 6
KAPPA_Y = 2 * SIGMA_Y / (E * H)


def curvature(moment):
    m = moment / M_Y
    return KAPPA_Y * m if m <= 1 else KAPPA_Y / math.sqrt(3 - 2 * m)


ratios = np.array([0.4, 0.8, 1.0, 1.1, 1.2, 1.3, 1.4])
exact, fem_tip, modal_tip = [], [], []
for ratio in ratios:
    moment = ratio * M_Y
    kappa = curvature(moment)
    exact.append((1 - math.cos(kappa * L)) / kappa)
    load = [fe.EndLoad(0, "tip", (0.0, 0.0), moment, 0.0)]
    fem = fe.static_solve(fe.System([fe.Beam(L, B, H, E, 7800.0, yield_stress=SIGMA_Y)], [fe.Clamp(0)], load,
                                    gravity=(0.0, 0.0)),
                          fe.FEOptions(elements_per_beam=4, fibre_layers=160), load_steps=10, probes=(0.5,))
    fem_tip.append(fem.series["y_tip_1"][-1])
    modal = solve_static(mm.System([mm.Beam(L, B, H, E, 7800.0, yield_stress=SIGMA_Y)], [mm.Clamp(0)],
                                   [mm.EndLoad(0, "tip", (0.0, 0.0), moment, 0.0)], gravity=(0.0, 0.0)),
                         mm.ModalOptions(transverse_family="cantilever", transverse_modes=12, axial="quasi-static",
                                         grid=(96, 160)), load_steps=10)
    modal_tip.append(modal.series["y_tip_1"][-1])
exact, fem_tip, modal_tip = map(np.array, (exact, fem_tip, modal_tip))
for r, e, f, m in zip(ratios, exact, fem_tip, modal_tip):
    print(f"M = {r:.1f} M_y: arc {1e3 * e:.4f} mm, FE error {f / e - 1:+.1e}, modal error {m / e - 1:+.1e}")

# %%
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9.5, 3.8))
fine = np.linspace(0.02, 1.45, 200)
ax1.plot(fine, [1e3 * (1 - math.cos(curvature(r * M_Y) * L)) / curvature(r * M_Y) for r in fine], "k-",
         label="the arc, from the moment-curvature law")
ax1.plot(ratios, 1e3 * fem_tip, "o", label="FE reference, 4 elements, 160 fibres")
ax1.plot(ratios, 1e3 * modal_tip, "s", mfc="none", label="modal model, 12 modes")
ax1.axvline(1.0, color="0.6", ls=":")
ax1.set_xlabel("end moment / M_y")
ax1.set_ylabel("tip deflection (mm)")
ax1.legend(fontsize="small")
ax2.semilogy(ratios, np.abs(fem_tip / exact - 1), "o-", label="FE reference")
ax2.semilogy(ratios, np.abs(modal_tip / exact - 1), "s-", mfc="none", label="modal model")
ax2.axhline(2e-4, color="C0", ls="--", lw=0.8, label="FE bound tested")
ax2.set_xlabel("end moment / M_y")
ax2.set_ylabel("relative tip error")
ax2.legend(fontsize="small")
fig.tight_layout()
