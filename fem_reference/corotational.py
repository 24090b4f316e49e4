"""Planar corotational Euler-Bernoulli element (Crisfield 1991, Battini & Pacoste 2002).

Nodes carry absolute (x, y, theta), theta the absolute angle of the section's
tangent. The chord angle beta of each element is tracked relative to its last
converged value, beta = beta_ref + wrap(atan2(dy, dx) - beta_ref), so that it
never jumps by 2 pi however many turns the element makes. Local deformations:
elongation u = (l^2 - L0^2)/(l + L0) (no cancellation for tiny strains), end
rotations theta_i - beta. The local element is a linear Euler-Bernoulli beam:
eps0 = u / L0 and kappa(x) = B1(x) th1 + B2(x) th2 (Hermite curvature),
fibre strain eps = eps0 - y kappa. Its section resultants (N, Mk = -int sigma y dA)
are integrated at Gauss-Lobatto sections along the element.

Global force f = B^T f_l, tangent K = B^T k_l B + N/l z z^T + (m1 + m2)/l^2 (r z^T + z r^T)
with r = [-c, -s, 0, c, s, 0], z = [s, -c, 0, -s, c, 0].
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .banded import scatter_element
from .material import return_map


@njit(cache=True)
def _wrap(a):
    return a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))


# The element arrays the kernels read. Committed history: eps_p_n (element, section, fibre) and
# beta_ref (chord angles); every evaluation writes its trial values into eps_p_trial, beta_out and the
# section buffers sec_eps0, sec_kappa, sec_M. dof_free, bw: the band structure of the free DOFs.
ElementData = namedtuple("ElementData", [
    "elem_dofs", "L0", "beta_ref", "B1", "B2", "secw", "elem_EA", "elem_EI", "elem_E",
    "elem_H", "elem_sy", "elem_fibres", "fib_y", "fib_A", "eps_p_n", "eps_p_trial",
    "sec_eps0", "sec_kappa", "sec_M", "beta_out", "dof_free", "bw", "energies"])
ElementData.__doc__ = """The element arrays the compiled kernels read, shared by reference with ``assembly.Model``.

Parameters
----------
elem_dofs : ndarray of int64, shape (ne, 6)
    Each element's global DOFs (x1, y1, theta1, x2, y2, theta2).
L0 : ndarray, shape (ne,)
    Undeformed element lengths (m).
beta_ref : ndarray, shape (ne,)
    Committed chord angles (rad).
B1, B2 : ndarray, shape (ne, nq)
    Curvature per unit local end rotation at each section (1/m).
secw : ndarray, shape (ne, nq)
    Section weights w_q L_e (m).
elem_EA, elem_EI : ndarray, shape (ne,)
    Axial (N) and bending (N m^2) stiffness of each element's section.
elem_E, elem_H, elem_sy : ndarray, shape (ne,)
    Young's modulus, hardening modulus and yield stress (Pa; inf where elastic).
elem_fibres : ndarray of bool, shape (ne,)
    Integrate the section through its fibres (plastic) instead of in closed form (elastic).
fib_y, fib_A : ndarray, shape (ne, nf)
    Fibre heights from the centroid (m) and areas (m^2).
eps_p_n, eps_p_trial : ndarray, shape (ne, nq, nf)
    Committed and trial plastic strains of every fibre.
sec_eps0, sec_kappa, sec_M : ndarray, shape (ne, nq)
    Each section's axial strain, curvature (1/m) and bending moment int sigma y dA (N m), of the
    last evaluation.
beta_out : ndarray, shape (ne,)
    Trial chord angles of the last evaluation (rad).
dof_free : ndarray of int64, shape (ndof,)
    Band row of each DOF, -1 where fixed.
bw : int
    Half bandwidth of the free DOFs' band matrix.
energies : ndarray, shape (2,)
    Elastic strain energy and the trial's plastic work relative to the committed plastic
    strains (J), of the last evaluation.
"""


@njit(cache=True)
def internal_force(data, q, f, band, scale, want_tangent):
    """Internal force into f (all DOFs, zeroed here) and scale * tangent added into
    the band matrix band[i, j - i + bw] over free DOFs (dof_free[d] = -1 if fixed).

    data.energies[0] = elastic strain energy, [1] = plastic work of this trial
    relative to the committed plastic strains, int sigma_trial d eps_p (backward
    Euler, consistent with the return map).
    """
    elem_dofs, L0, beta_ref, B1, B2, secw = data.elem_dofs, data.L0, data.beta_ref, data.B1, data.B2, data.secw
    elem_EA, elem_EI, elem_E, elem_H, elem_sy = data.elem_EA, data.elem_EI, data.elem_E, data.elem_H, data.elem_sy
    elem_fibres, fib_y, fib_A, eps_p_n, eps_p_trial = (data.elem_fibres, data.fib_y, data.fib_A, data.eps_p_n,
                                                       data.eps_p_trial)
    sec_eps0, sec_kappa, sec_M, beta_out = data.sec_eps0, data.sec_kappa, data.sec_M, data.beta_out
    dof_free, bw, energies = data.dof_free, data.bw, data.energies
    ne = elem_dofs.shape[0]
    nq = B1.shape[1]
    nf = fib_y.shape[1]
    f[:] = 0.0
    e_el = 0.0
    w_pl = 0.0
    BT = np.zeros((6, 3))
    kl = np.zeros((3, 3))
    fl = np.zeros(3)
    Kg = np.zeros((6, 6))
    fg = np.zeros(6)
    rv = np.zeros(6)
    zv = np.zeros(6)
    for e in range(ne):
        d = elem_dofs[e]
        dx = q[d[3]] - q[d[0]]
        dy = q[d[4]] - q[d[1]]
        ln = math.sqrt(dx * dx + dy * dy)
        c = dx / ln
        s = dy / ln
        beta = beta_ref[e] + _wrap(math.atan2(dy, dx) - beta_ref[e])
        beta_out[e] = beta
        L = L0[e]
        u = (ln * ln - L * L) / (ln + L)
        th1 = q[d[2]] - beta
        th2 = q[d[5]] - beta
        eps0 = u / L
        fl[:] = 0.0
        kl[:, :] = 0.0
        EA = elem_EA[e]
        EI = elem_EI[e]
        for k in range(nq):
            b1 = B1[e, k]
            b2 = B2[e, k]
            wq = secw[e, k]
            kap = b1 * th1 + b2 * th2
            sec_eps0[e, k] = eps0
            sec_kappa[e, k] = kap
            if elem_fibres[e]:
                E = elem_E[e]
                H = elem_H[e]
                sy = elem_sy[e]
                N = 0.0
                Mk = 0.0
                D00 = 0.0
                D01 = 0.0
                D11 = 0.0
                for j in range(nf):
                    y = fib_y[e, j]
                    A = fib_A[e, j]
                    eps = eps0 - y * kap
                    sig, ep, Et = return_map(eps, eps_p_n[e, k, j], E, H, sy)
                    eps_p_trial[e, k, j] = ep
                    N += sig * A
                    Mk -= sig * y * A
                    D00 += Et * A
                    D01 -= Et * y * A
                    D11 += Et * y * y * A
                    e_el += wq * A * 0.5 * sig * sig / E
                    w_pl += wq * A * sig * (ep - eps_p_n[e, k, j])
            else:
                N = EA * eps0
                Mk = EI * kap
                D00 = EA
                D01 = 0.0
                D11 = EI
                e_el += wq * 0.5 * (EA * eps0 * eps0 + EI * kap * kap)
            sec_M[e, k] = -Mk
            # generalised strains (eps0, kappa) = [[1/L, 0, 0], [0, b1, b2]] (u, th1, th2)
            fl[0] += wq * N / L
            fl[1] += wq * Mk * b1
            fl[2] += wq * Mk * b2
            if want_tangent:
                kl[0, 0] += wq * D00 / (L * L)
                kl[0, 1] += wq * D01 * b1 / L
                kl[0, 2] += wq * D01 * b2 / L
                kl[1, 1] += wq * D11 * b1 * b1
                kl[1, 2] += wq * D11 * b1 * b2
                kl[2, 2] += wq * D11 * b2 * b2
        # B = [r; e3 - z/l; e6 - z/l]
        r0, r1, r3, r4 = -c, -s, c, s
        z0, z1, z3, z4 = s, -c, -s, c
        BT[:, :] = 0.0
        BT[0, 0] = r0
        BT[1, 0] = r1
        BT[3, 0] = r3
        BT[4, 0] = r4
        for col in range(1, 3):
            BT[0, col] = -z0 / ln
            BT[1, col] = -z1 / ln
            BT[3, col] = -z3 / ln
            BT[4, col] = -z4 / ln
        BT[2, 1] = 1.0
        BT[5, 2] = 1.0
        for a in range(6):
            fg[a] = BT[a, 0] * fl[0] + BT[a, 1] * fl[1] + BT[a, 2] * fl[2]
            f[d[a]] += fg[a]
        if want_tangent:
            kl[1, 0] = kl[0, 1]
            kl[2, 0] = kl[0, 2]
            kl[2, 1] = kl[1, 2]
            rv[0], rv[1], rv[3], rv[4] = r0, r1, r3, r4
            zv[0], zv[1], zv[3], zv[4] = z0, z1, z3, z4
            gN = fl[0] / ln
            gM = (fl[1] + fl[2]) / (ln * ln)
            for a in range(6):
                for b in range(6):
                    acc = 0.0
                    for i in range(3):
                        tmp = 0.0
                        for j in range(3):
                            tmp += kl[i, j] * BT[b, j]
                        acc += BT[a, i] * tmp
                    Kg[a, b] = acc + gN * zv[a] * zv[b] + gM * (rv[a] * zv[b] + zv[a] * rv[b])
            scatter_element(band, bw, d, dof_free, Kg, scale, False)
    energies[0] = e_el
    energies[1] = w_pl
