"""
Natural frequencies with the frame held fixed
=============================================

With its floating frame clamped, the modal model of a straight beam is a Galerkin model of a
simply supported beam in bending and a fixed-free rod in tension, and the paper's sine modes are
exact eigenfunctions of both. Linearising the model's own right-hand side about rest (central
differences) and taking the eigenvalues must give the analytic frequencies
:math:`\\omega_k = (k\\pi/l)^2\\sqrt{EI/\\mu}` and :math:`\\omega_k = (2k-1)\\pi/(2l)\\sqrt{E/\\rho}`
to round-off (``tests/test_modal_limits.py`` asserts 1e-6).
"""
import matplotlib.pyplot as plt
import numpy as np

from modal_model import Beam, Clamp, ModalOptions, RotationHistory, System
from modal_model.equations import rhs
from modal_model.model import build, initial_state
from modal_model.outputs import commit

beam = Beam(length=1.0, width=0.004, height=0.004, youngs_modulus=2.1e11, density=7800.0)
system = System(beams=(beam,), joints=(Clamp(0, (0.0, 0.0), RotationHistory("constant", 0.0)),), gravity=(0, 0))
options = ModalOptions(axial_modes=3, transverse_modes=4)

# %%
# The Jacobian of y' = f(y) at rest by central differences; its eigenvalues are +-i omega.
ctx, _, layout, _ = build(system, options)
y0 = initial_state(system, layout)
commit(0.0, y0, ctx)
n = len(y0)
jacobian = np.zeros((n, n))
f_plus, f_minus = np.empty(n), np.empty(n)
for k in range(n):
    h = 1e-9 if k < n // 2 else 1e-6          # displacements, then velocities
    yp, ym = y0.copy(), y0.copy()
    yp[k] += h
    ym[k] -= h
    rhs(0.0, yp, ctx, f_plus)
    rhs(0.0, ym, ctx, f_minus)
    jacobian[:, k] = (f_plus - f_minus) / (2 * h)
eigenvalues = np.linalg.eigvals(jacobian)
model = np.sort(np.abs(eigenvalues.imag[eigenvalues.imag > 0]))

EI, mu, l = beam.youngs_modulus * beam.second_moment, beam.mass_per_length, beam.length
bending = np.array([(k * np.pi / l) ** 2 * np.sqrt(EI / mu) for k in range(1, 5)])
axial = np.array([(2 * k - 1) * np.pi / (2 * l) * np.sqrt(beam.youngs_modulus / beam.density) for k in range(1, 4)])
analytic = np.sort(np.concatenate([bending, axial]))
relative = np.abs(model / analytic - 1)
for a, m, r in zip(analytic, model, relative):
    print(f"{a / (2 * np.pi):12.3f} Hz analytic   {m / (2 * np.pi):12.3f} Hz model   relative error {r:.1e}")

# %%
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.8))
kinds = ["bending" if np.isclose(a, bending).any() else "axial" for a in analytic]
for kind, marker in (("bending", "o"), ("axial", "s")):
    pick = [i for i, k in enumerate(kinds) if k == kind]
    ax1.loglog(analytic[pick] / (2 * np.pi), model[pick] / (2 * np.pi), marker, label=kind)
    ax2.semilogy(np.array(pick) + 1, np.maximum(relative[pick], 1e-16), marker, label=kind)
span = [analytic.min() / 2 / np.pi / 2, analytic.max() / np.pi]
ax1.loglog(span, span, "k:", lw=0.8)
ax1.set_xlabel("analytic frequency (Hz)")
ax1.set_ylabel("modal model (Hz)")
ax1.legend()
ax2.axhline(1e-6, color="C3", ls="--", label="tested bound")
ax2.set_xlabel("frequency, in increasing order")
ax2.set_ylabel("relative error")
ax2.legend()
fig.tight_layout()
