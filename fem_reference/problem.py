"""The beam system as the integrator sees it: a compiled residual and a compiled
commit hook, both reading one tuple (element data, inertia data, probe data)."""
from __future__ import annotations

from numba import njit

from .corotational import internal_force
from .inertia import inertia_force
from .outputs import update_probes


@njit(cache=True)
def beam_residual(pdata, q, v, qdd, c, want_matrix, f, band):
    """f = inertia - gravity + internal force (all DOFs), band += M + c K (free DOFs)."""
    data, idata, pr = pdata
    internal_force(data, q, f, band, c, want_matrix)
    inertia_force(idata, q, v, qdd, f, band, data.dof_free, data.bw, want_matrix, False)


@njit(cache=True)
def beam_accept(pdata, q, v):
    """History commit of a converged step: fibre plastic strains, chord angles, plastic
    work, then chord-angle tracking and probe fibres of the outputs."""
    data, idata, pr = pdata
    # element loops, not slice copies: a slice copy compiles a shape check with its formatted message
    ne, nq, nf = data.eps_p_n.shape
    for e in range(ne):
        for j in range(nq):
            for f in range(nf):
                data.eps_p_n[e, j, f] = data.eps_p_trial[e, j, f]
    for e in range(data.beta_ref.shape[0]):
        data.beta_ref[e] = data.beta_out[e]
    pr.plastic_work[0] += data.energies[1]
    update_probes(pr, q, data.sec_eps0, data.sec_kappa)

