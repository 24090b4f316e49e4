"""Geometric stiffening: the quadratic foreshortening u1 = s - 1/2 p^T H(x) p.

First order (the paper's; Liu & Hong 2004): the mass term -A [p^T C ; 0] in M_rp,
the axial-transverse mass coupling -(S + S^T), S_ik = int mu phi1_i (H p)_k, in M_pp
(first order in p, missing from MODEL.md's M_pp = W11 + W22: derived from
M_pp = int mu up^T up with up1 = phi1 - p^T H, and checked against the full
kinematics in tests/test_modal_consistency.py), the centrifugal stiffening
-theta'^2 D p and the gravity term -f1 C p in Q_p, and
the foreshortening of a point's position (``foreshortened_point``) used by joints,
loads and outputs.  Without these terms (the zero-order model) a fast-spinning beam
diverges.  Full kinematics lives in ``full_kinematics.py``.
"""
import numpy as np
from numba import njit

NONE, FIRST_ORDER, FULL = 0, 1, 2


@njit(cache=True)
def add_first_order(bd, b, g, theta, p, theta_dot, M, Q):
    c, s = np.cos(theta), np.sin(theta)
    f1 = c * g[0] + s * g[1]
    C, D = bd.C[b], bd.D[b]
    n = p.shape[0]
    w2 = theta_dot * theta_dot
    for k in range(n):
        pC = 0.0
        Dp = 0.0
        for j in range(n):
            pC += p[j] * C[j, k]
            Dp += D[k, j] * p[j]
        M[0, 3 + k] -= c * pC
        M[1, 3 + k] -= s * pC
        M[3 + k, 0] -= c * pC
        M[3 + k, 1] -= s * pC
        Q[3 + k] -= w2 * Dp + f1 * pC
    N_sym = bd.N_sym[b]                    # N_ikj + N_kij, symmetric in i, k
    for i in range(n):
        for k in range(i, n):
            s_ik = 0.0
            for j in range(n):
                s_ik += N_sym[i, k, j] * p[j]
            M[3 + i, 3 + k] -= s_ik
            if k != i:
                M[3 + k, 3 + i] -= s_ik


@njit(cache=True)
def gravity_potential_correction(bd, b, g, theta, p):
    """The foreshortening part of -int mu g . r: its gradient is the -f1 C p force."""
    f1 = np.cos(theta) * g[0] + np.sin(theta) * g[1]
    n = p.shape[0]
    C = bd.C[b]
    pCp = 0.0
    for i in range(n):
        for j in range(n):
            pCp += p[i] * C[i, j] * p[j]
    return 0.5 * f1 * pCp


@njit(cache=True)
def foreshortened_point(level, x, phi1, phi2, H, p, p_dot, rho, rho_p):
    """Frame coordinates rho = [x + u1, u2] of a centre-line point, and d rho / d p.

    Returns p_dot^T H p_dot, the quadratic velocity part of d^2 u1 / dt^2 (negated there).
    """
    n = p.shape[0]
    u1 = x
    u2 = 0.0
    for k in range(n):
        u1 += phi1[k] * p[k]
        u2 += phi2[k] * p[k]
        rho_p[0, k] = phi1[k]
        rho_p[1, k] = phi2[k]
    vHv = 0.0
    if level >= FIRST_ORDER:
        for k in range(n):
            Hp = 0.0
            Hv = 0.0
            for j in range(n):
                Hp += H[k, j] * p[j]
                Hv += H[k, j] * p_dot[j]
            u1 -= 0.5 * p[k] * Hp
            rho_p[0, k] -= Hp
            vHv += p_dot[k] * Hv
    rho[0] = u1
    rho[1] = u2
    return vHv
