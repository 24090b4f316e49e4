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
def load_point(bm, tip, level, p, rho, rho_p):
    """Frame position rho and d rho / d p of the loaded end; returns phi2' there (the section's rotation)."""
    if tip:
        foreshortened_point(level, bm.length, bm.phi1_tip, bm.phi2_tip, bm.H_tip, p, p, rho, rho_p)
        return bm.dphi2_tip
    foreshortened_point(level, 0.0, bm.phi1_root, bm.phi2_root, bm.H_root, p, p, rho, rho_p)
    return bm.dphi2_root


@njit(cache=True)
def add_end_loads(bm, b, loads, level, t, theta, p, Q, rho, rho_p):
    c, s = np.cos(theta), np.sin(theta)
    n = p.shape[0]
    for i in range(loads.shape[0]):
        ld = loads[i]
        if ld.beam != b:
            continue
        dphi2 = load_point(bm, ld.at_tip == 1, level, p, rho, rho_p)
        lam = ramp(t, ld.ramp)
        Fx, Fy = lam * ld.force[0], lam * ld.force[1]
        F1 = c * Fx + s * Fy                 # A^T F
        F2 = -s * Fx + c * Fy
        moment = lam * ld.moment
        Q[0] += Fx
        Q[1] += Fy
        Q[2] += -rho[1] * F1 + rho[0] * F2 + moment
        for k in range(n):
            Q[3 + k] += rho_p[0, k] * F1 + rho_p[1, k] * F2 + moment * dphi2[k]


@njit(cache=True)
def potential(bm, b, loads, level, t, r0, theta, p, rho, rho_p):
    """-F.r_e - M psi_e of the loads held at their current magnitude (exact for constant loads)."""
    c, s = np.cos(theta), np.sin(theta)
    V = 0.0
    for i in range(loads.shape[0]):
        ld = loads[i]
        if ld.beam != b:
            continue
        dphi2 = load_point(bm, ld.at_tip == 1, level, p, rho, rho_p)
        lam = ramp(t, ld.ramp)
        rx = r0[0] + c * rho[0] - s * rho[1]
        ry = r0[1] + s * rho[0] + c * rho[1]
        psi = theta
        for k in range(p.shape[0]):
            psi += dphi2[k] * p[k]
        V -= lam * (ld.force[0] * rx + ld.force[1] * ry + ld.moment * psi)
    return V
