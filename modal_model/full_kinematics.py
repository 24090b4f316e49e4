"""Mass matrix and forces by quadrature of the complete kinematics (no truncation in p).

r = r0 + A (rho0 + u), u1 = phi1 p - 1/2 p^T H(x) p, u2 = phi2 p.  With L = dr/dq,
M = int mu L^T L and Q = int mu L^T (g - a_c), a_c the velocity-dependent part of r''.
This is Lagrange's equations of the exact kinetic and gravitational energies, so the
elastic model conserves energy; working in frame coordinates (L = A L_f) keeps A out
of the quadrature loop.
"""
import numpy as np
from numba import njit

from .linalg import zero_matrix, zero_vector


@njit(cache=True)
def add_mass_and_forces(bd, b, grav, theta, p, theta_dot, p_dot, M, Q, work):
    n = p.shape[0]
    c, s = np.cos(theta), np.sin(theta)
    gx, gy = grav[0], grav[1]
    f1 = c * gx + s * gy
    f2 = -s * gx + c * gy
    up1 = work[0, :n]
    Hp = work[1, :n]
    Hv = work[2, :n]
    S_rt1 = S_rt2 = 0.0                    # int mu I~ rho
    S_rp = work[3:5, :n]                   # int mu up
    zero_matrix(S_rp)
    Mtt = 0.0
    Mtp = work[5, :n]
    zero_vector(Mtp)
    Ac1 = Ac2 = 0.0                        # int mu a_c (frame)
    Qt = 0.0
    Qp = work[6, :n]
    zero_vector(Qp)
    Mpp = M[3:, 3:]
    wq_mu, xq, phi1q, phi2q, Hq = bd.wq_mu[b], bd.xq[b], bd.phi1q[b], bd.phi2q[b], bd.Hq[b]
    for g in range(bd.n_quad[b]):
        wm = wq_mu[g]
        x = xq[g]
        phi1 = phi1q[g]
        phi2 = phi2q[g]
        H = Hq[g]
        u1 = x
        u2 = 0.0
        vHv = 0.0
        for k in range(n):
            hp = 0.0
            hv = 0.0
            for j in range(n):
                hp += H[k, j] * p[j]
                hv += H[k, j] * p_dot[j]
            Hp[k] = hp
            Hv[k] = hv
        for k in range(n):
            u1 += phi1[k] * p[k] - 0.5 * p[k] * Hp[k]
            u2 += phi2[k] * p[k]
            vHv += p_dot[k] * Hv[k]
            up1[k] = phi1[k] - Hp[k]
        up1v = 0.0
        up2v = 0.0
        for k in range(n):
            up1v += up1[k] * p_dot[k]
            up2v += phi2[k] * p_dot[k]
        # I~ rho = [-u2, u1]; a_c = -theta'^2 rho + 2 theta' I~ up p' + [-p'^T H p', 0]
        a1 = -theta_dot * theta_dot * u1 - 2.0 * theta_dot * up2v - vHv
        a2 = -theta_dot * theta_dot * u2 + 2.0 * theta_dot * up1v
        e1 = f1 - a1
        e2 = f2 - a2
        S_rt1 += wm * (-u2)
        S_rt2 += wm * u1
        Mtt += wm * (u1 * u1 + u2 * u2)
        Ac1 += wm * a1
        Ac2 += wm * a2
        Qt += wm * (-u2 * e1 + u1 * e2)
        for k in range(n):
            S_rp[0, k] += wm * up1[k]
            S_rp[1, k] += wm * phi2[k]
            Mtp[k] += wm * (-u2 * up1[k] + u1 * phi2[k])
            Qp[k] += wm * (up1[k] * e1 + phi2[k] * e2)
            for j in range(n):
                Mpp[k, j] += wm * (up1[k] * up1[j] + phi2[k] * phi2[j])
    m = bd.m[b]
    M[0, 0] += m
    M[1, 1] += m
    M[0, 2] += c * S_rt1 - s * S_rt2
    M[1, 2] += s * S_rt1 + c * S_rt2
    M[2, 0] = M[0, 2]
    M[2, 1] = M[1, 2]
    M[2, 2] += Mtt
    for k in range(n):
        M[0, 3 + k] += c * S_rp[0, k] - s * S_rp[1, k]
        M[1, 3 + k] += s * S_rp[0, k] + c * S_rp[1, k]
        M[2, 3 + k] += Mtp[k]
        for i in range(3):
            M[3 + k, i] = M[i, 3 + k]
    Q[0] += m * gx - (c * Ac1 - s * Ac2)
    Q[1] += m * gy - (s * Ac1 + c * Ac2)
    Q[2] += Qt
    for k in range(n):
        Q[3 + k] += Qp[k]


@njit(cache=True)
def gravity_potential(bd, b, grav, r0, theta, p):
    c, s = np.cos(theta), np.sin(theta)
    gx, gy = grav[0], grav[1]
    f1 = c * gx + s * gy
    f2 = -s * gx + c * gy
    n = p.shape[0]
    V = -bd.m[b] * (gx * r0[0] + gy * r0[1])
    wq_mu, xq, phi1q, phi2q, Hq = bd.wq_mu[b], bd.xq[b], bd.phi1q[b], bd.phi2q[b], bd.Hq[b]
    for g in range(bd.n_quad[b]):
        u1 = xq[g]
        u2 = 0.0
        for k in range(n):
            hp = 0.0
            for j in range(n):
                hp += Hq[g, k, j] * p[j]
            u1 += phi1q[g, k] * p[k] - 0.5 * p[k] * hp
            u2 += phi2q[g, k] * p[k]
        V -= wq_mu[g] * (f1 * u1 + f2 * u2)
    return V
