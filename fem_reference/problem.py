"""The beam system as the integrator sees it: one compiled residual function."""
from __future__ import annotations

from numba import njit

from .corotational import evaluate as internal_evaluate
from .inertia import inertia_force


@njit(cache=False)
def beam_residual(pdata, q, v, qdd, c, f, band):
    """f = inertia - gravity + internal force (all DOFs), band += M + c K (free DOFs)."""
    data, idata = pdata
    internal_evaluate(data, q, c, True, f, band)
    inertia_force(idata, q, v, qdd, f, band, data.dof_free, data.bw, True, False)
