"""Fibre plasticity on the n1 x n2 cell grid (MODEL.md eq. 25 and 28), and probe fibres.

The uniaxial law is elastic with linear kinematic hardening (modulus H; H = 0 is the
paper's perfect plasticity): sigma = E (eps - eps_p), |sigma - H eps_p| <= sigma_y.
Every evaluation maps from the last committed plastic strain; only an accepted step
commits (``commit``), so a rejected or intermediate Runge-Kutta stage leaves no trace.

Probe fibres sit exactly at chosen points (a section of layers at each probe x, plus
the two surfaces); they run the same law but add no force.

The cell and layer sums are compiled with reassociation allowed (no assumption about
NaN or infinity): that lets them run on vector units, at a change of a unit in the last
place; the return map is branch-free for the same reason.
"""
import math

from numba import njit

SUMS = {"reassoc", "contract", "nsz"}


@njit(cache=True, inline="always")
def return_map(eps, eps_p, E, sigma_y, H):
    xi = E * (eps - eps_p) - H * eps_p
    excess = max(abs(xi) - sigma_y, 0.0)
    return eps_p + math.copysign(excess, xi) / (E + H)


@njit(cache=True)
def plastic_work(eps_p_old, eps_p_new, sigma_y, H):
    """int sigma d eps_p along the increment (exact for a monotone increment)."""
    return sigma_y * abs(eps_p_new - eps_p_old) + 0.5 * H * (eps_p_new**2 - eps_p_old**2)


@njit(cache=True, fastmath=SUMS)
def column_strains(bd, b, p, axial, curvature):
    """Centre-line strain phi1'(x_i) p and curvature phi2''(x_i) p at every cell column i of beam b."""
    n1 = bd.n1[b]
    dphi1, ddphi2 = bd.cell_dphi1[b], bd.cell_ddphi2[b]
    for i in range(n1):
        axial[i] = 0.0
        curvature[i] = 0.0
    for k in range(p.shape[0]):
        pk = p[k]
        for i in range(n1):
            axial[i] += dphi1[k, i] * pk
            curvature[i] += ddphi2[k, i] * pk


@njit(cache=True, fastmath=SUMS)
def add_force(bd, b, p, eps_p_committed, Q, buf):
    """Q_p += f_p = sum_cells E B^T eps_p dV, with eps_p from the trial return map.

    eps_p_committed[j, i] is the cell of layer j (height y_j) and column i; buf holds four rows
    of n1 scratch. A layer's cells run together, one column after another, on vector units.
    """
    E, sy, H = bd.E[b], bd.sigma_y[b], bd.hardening[b]
    n1 = bd.n1[b]
    cell_y, dphi1, ddphi2 = bd.cell_y[b], bd.cell_dphi1[b], bd.cell_ddphi2[b]
    axial, curvature, s0, s1 = buf[0], buf[1], buf[2], buf[3]
    column_strains(bd, b, p, axial, curvature)
    for i in range(n1):
        s0[i] = 0.0
        s1[i] = 0.0
    for j in range(bd.n2[b]):
        yj = cell_y[j]
        committed = eps_p_committed[j]
        for i in range(n1):
            ep = return_map(axial[i] - yj * curvature[i], committed[i], E, sy, H)
            s0[i] += ep
            s1[i] += yj * ep
    w = bd.cell_dV[b] * E
    for k in range(p.shape[0]):
        f = 0.0
        for i in range(n1):
            f += dphi1[k, i] * s0[i] - ddphi2[k, i] * s1[i]
        Q[3 + k] += w * f


@njit(cache=True, fastmath=SUMS)
def grid_state(bd, b, p, eps_p_committed, buf, commit):
    """Trial (or, with commit, committed) grid: returns (plastic work increment, p.f_p, 1/2 E eps_p^2 dV sum)."""
    E, sy, H = bd.E[b], bd.sigma_y[b], bd.hardening[b]
    dV = bd.cell_dV[b]
    n1 = bd.n1[b]
    cell_y = bd.cell_y[b]
    work = 0.0
    p_fp = 0.0
    stored = 0.0
    axial, curvature = buf[0], buf[1]
    column_strains(bd, b, p, axial, curvature)
    for j in range(bd.n2[b]):
        yj = cell_y[j]
        committed = eps_p_committed[j]
        for i in range(n1):
            eps = axial[i] - yj * curvature[i]
            old = committed[i]
            ep = return_map(eps, old, E, sy, H)
            work += dV * plastic_work(old, ep, sy, H)
            p_fp += dV * E * eps * ep
            stored += 0.5 * dV * E * ep * ep
            if commit:
                committed[i] = ep
    return work, p_fp, stored


@njit(cache=True, fastmath=SUMS)
def probe_section(bd, b, k, p, probe_committed, commit, out_eps_p):
    """Moment M = b int sigma y dy at probe k of beam b; out_eps_p receives each probe fibre's plastic strain."""
    E, sy, H = bd.E[b], bd.sigma_y[b], bd.hardening[b]
    dphi1, ddphi2 = bd.probe_dphi1[b, k], bd.probe_ddphi2[b, k]
    probe_y, layer_w = bd.probe_y[b], bd.probe_layer_w[b]
    axial = 0.0
    curvature = 0.0
    for m in range(p.shape[0]):
        axial += dphi1[m] * p[m]
        curvature += ddphi2[m] * p[m]
    nl = bd.n_layers[b]
    committed = probe_committed[k]
    for j in range(nl + 2):                   # the layers, then the two surface fibres
        out_eps_p[j] = return_map(axial - probe_y[j] * curvature, committed[j], E, sy, H)
    moment = 0.0
    for j in range(nl):
        y = probe_y[j]
        moment += layer_w[j] * E * (axial - y * curvature - out_eps_p[j]) * y
    if commit:
        for j in range(nl + 2):
            committed[j] = out_eps_p[j]
    return moment
