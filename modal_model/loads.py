"""Forces and moments at beam ends: generalised forces L(x_e)^T F and the section rotation's share of a moment."""
import numpy as np
from numba import njit

from .stiffening import foreshortened_point


@njit(cache=True)
def ramp(t, ramp_time):
    if ramp_time <= 0.0 or t >= ramp_time:
        return 1.0
    return t / ramp_time


@njit(cache=True)
def load_point(bd, b, tip, level, p, rho, rho_p):
    """Frame position rho and d rho / d p of beam b's loaded end; returns phi2' there (the section's rotation)."""
    if tip:
        foreshortened_point(level, bd.length[b], bd.phi1_tip[b], bd.phi2_tip[b], bd.H_tip[b], p, p, rho, rho_p)
        return bd.dphi2_tip[b]
    foreshortened_point(level, 0.0, bd.phi1_root[b], bd.phi2_root[b], bd.H_root[b], p, p, rho, rho_p)
    return bd.dphi2_root[b]


@njit(cache=True)
def add_end_loads(bd, b, loads, level, t, theta, p, Q, rho, rho_p):
    c, s = np.cos(theta), np.sin(theta)
    n = p.shape[0]
    for i in range(loads.beam.shape[0]):
        if loads.beam[i] != b:
            continue
        dphi2 = load_point(bd, b, loads.at_tip[i] == 1, level, p, rho, rho_p)
        lam = ramp(t, loads.ramp[i])
        Fx, Fy = lam * loads.force[i, 0], lam * loads.force[i, 1]
        F1 = c * Fx + s * Fy                 # A^T F
        F2 = -s * Fx + c * Fy
        moment = lam * loads.moment[i]
        Q[0] += Fx
        Q[1] += Fy
        Q[2] += -rho[1] * F1 + rho[0] * F2 + moment
        for k in range(n):
            Q[3 + k] += rho_p[0, k] * F1 + rho_p[1, k] * F2 + moment * dphi2[k]


@njit(cache=True)
def potential(bd, b, loads, level, t, r0, theta, p, rho, rho_p):
    """-F.r_e - M psi_e of the loads held at their current magnitude (exact for constant loads)."""
    c, s = np.cos(theta), np.sin(theta)
    V = 0.0
    for i in range(loads.beam.shape[0]):
        if loads.beam[i] != b:
            continue
        dphi2 = load_point(bd, b, loads.at_tip[i] == 1, level, p, rho, rho_p)
        lam = ramp(t, loads.ramp[i])
        rx = r0[0] + c * rho[0] - s * rho[1]
        ry = r0[1] + s * rho[0] + c * rho[1]
        psi = theta
        for k in range(p.shape[0]):
            psi += dphi2[k] * p[k]
        V -= lam * (loads.force[i, 0] * rx + loads.force[i, 1] * ry + loads.moment[i] * psi)
    return V
