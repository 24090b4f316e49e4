"""Rigid-body motion of the floating frame coupled to linear modal deformation (zero order).

Mass matrix and right-hand side of MODEL.md section 2 without the foreshortening
terms (those are the geometric stiffening, in ``stiffening.py``), gravity included.
Full coordinates of one beam: q = [r0x, r0y, theta, p_0 .. p_{n-1}].
"""
import numpy as np
from numba import njit


@njit(cache=True)
def add_mass_and_forces(bd, b, g, theta, p, theta_dot, p_dot, M, Q):
    """Beam b's zero-order M and Q (added into M, Q)."""
    c, s = np.cos(theta), np.sin(theta)
    gx, gy = g[0], g[1]
    f1 = c * gx + s * gy                   # f = A^T g
    f2 = -s * gx + c * gy
    Y1, Y2, Z11, Z12 = bd.Y1[b], bd.Y2[b], bd.Z11[b], bd.Z12[b]
    W_sum, W_skew = bd.W_sum[b], bd.W_skew[b]          # W11 + W22, W12 - W21
    n = p.shape[0]
    m, E1, J11 = bd.m[b], bd.E1[b], bd.J11[b]
    Y1p = Y2p = Y1v = Y2v = Z11p = Z11v = 0.0
    for k in range(n):
        Y1p += Y1[k] * p[k]
        Y2p += Y2[k] * p[k]
        Y1v += Y1[k] * p_dot[k]
        Y2v += Y2[k] * p_dot[k]
        Z11p += Z11[k] * p[k]
        Z11v += Z11[k] * p_dot[k]

    M[0, 0] += m
    M[1, 1] += m
    a1, a2 = -Y2p, E1 + Y1p                # M_rt = A [-Y2 p ; E1 + Y1 p]
    M[0, 2] += c * a1 - s * a2
    M[1, 2] += s * a1 + c * a2
    M[2, 2] += J11 + 2.0 * Z11p
    for k in range(n):
        M[0, 3 + k] += c * Y1[k] - s * Y2[k]          # M_rp = A [Y1 ; Y2]
        M[1, 3 + k] += s * Y1[k] + c * Y2[k]
        mtp = Z12[k]
        for j in range(n):
            mtp += p[j] * W_skew[j, k]
            M[3 + j, 3 + k] += W_sum[j, k]
        M[2, 3 + k] += mtp
    for i in range(3):
        for k in range(3, 3 + n):
            M[k, i] = M[i, k]
    M[2, 0], M[2, 1] = M[0, 2], M[1, 2]

    w2 = theta_dot * theta_dot
    b1 = 2.0 * theta_dot * Y2v + w2 * (E1 + Y1p)
    b2 = -2.0 * theta_dot * Y1v + w2 * Y2p
    Q[0] += c * b1 - s * b2 + m * gx
    Q[1] += s * b1 + c * b2 + m * gy
    Q[2] += -2.0 * theta_dot * Z11v + f2 * (E1 + Y1p) - f1 * Y2p
    for k in range(n):
        qk = w2 * Z11[k] + f1 * Y1[k] + f2 * Y2[k]
        for j in range(n):
            qk += 2.0 * theta_dot * W_skew[k, j] * p_dot[j] + w2 * W_sum[k, j] * p[j]    # -2 th' (W21 - W12) p
        Q[3 + k] += qk


@njit(cache=True)
def gravity_potential(bd, b, g, r0, theta, p):
    """-int mu g . r dx, without the foreshortening part (added in stiffening.py)."""
    c, s = np.cos(theta), np.sin(theta)
    gx, gy = g[0], g[1]
    f1 = c * gx + s * gy
    f2 = -s * gx + c * gy
    Y1, Y2 = bd.Y1[b], bd.Y2[b]
    Y1p = Y2p = 0.0
    for k in range(p.shape[0]):
        Y1p += Y1[k] * p[k]
        Y2p += Y2[k] * p[k]
    return -(bd.m[b] * (gx * r0[0] + gy * r0[1]) + f1 * (bd.E1[b] + Y1p) + f2 * Y2p)
