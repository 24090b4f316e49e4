"""Corotational consistent inertia and gravity (after Le, Battini & Hjiaj 2011).

Inside an element the centre line is interpolated as
    r(xi) = (1 - xi) x1 + xi x2 + w(xi) n(beta),
    w = L0 [N_a(xi) (theta1 - beta) + N_b(xi) (theta2 - beta)],
    N_a = xi (1 - xi)^2, N_b = -xi^2 (1 - xi),
i.e. the same linear axial / cubic transverse field the local element uses for
its strains, carried by the rotating chord frame. This field contains rigid
motions exactly, so the rigid-body inertia of a swinging chain is exact (a
lumped mass is O(h^2) wrong there), and the bending inertia is the cubic
consistent one (eigenfrequencies O(h^4)).

The inertia force is d'Alembert's, int mu J^T r_ddot dx with J = dr/dp and the
exact second time derivative r_ddot = J p_ddot + b(p, p_dot) of the interpolated
field, so it is the Lagrangian inertia force of T = 1/2 int mu |r_dot|^2:
the discrete model is conservative and E_kin = 1/2 p_dot^T M(p) p_dot.
Gravity is consistent with the same field (nodal forces and moments, potential
-int mu g . r dx). The Newton matrix uses M(p); the velocity and configuration
derivatives of b and of gravity are left out of it (relative size h * omega and
c * omega^2, about 1e-4 at dt = 1e-4 s), which costs no iterations here.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .banded import scatter_element

InertiaData = namedtuple("InertiaData", ["elem_dofs", "L0", "mu", "xi", "wq", "gravity",
                                         "rot_mass", "beta", "energies", "lumped", "node_mass",
                                         "node_weight"])
InertiaData.__doc__ = """The arrays the compiled inertia and gravity kernel reads.

Parameters
----------
elem_dofs : ndarray of int64, shape (ne, 6)
    Each element's global DOFs (x1, y1, theta1, x2, y2, theta2).
L0 : ndarray, shape (ne,)
    Undeformed element lengths (m).
mu : ndarray, shape (ne,)
    Mass per unit length of each element (kg/m).
xi, wq : ndarray, shape (ng,)
    Gauss-Legendre points and weights on [0, 1] for the element integrals.
gravity : ndarray, shape (2,)
    Acceleration of gravity (m/s^2).
rot_mass : ndarray, shape (ndof,)
    Lumped section rotary inertia rho I per node at the rotation DOFs (kg m^2), zero without it.
beta : ndarray, shape (ne,)
    The chord angles of the last evaluation of the internal force (rad).
energies : ndarray, shape (2,)
    Kinetic energy and gravity potential -int mu g . r dx (J), written when asked.
lumped : bool
    Row-sum lumped mass in global coordinates instead of the consistent inertia.
node_mass : ndarray, shape (ndof,)
    Lumped translational mass of each DOF (kg), zero at the rotations.
node_weight : ndarray, shape (ndof,)
    Lumped nodal weights (N).
"""


def gauss_legendre_01(n):
    """Gauss-Legendre points and weights on [0, 1].

    Parameters
    ----------
    n : int
        The number of points; the rule is exact for polynomials of degree 2n - 1.

    Returns
    -------
    x : ndarray, shape (n,)
        The points, increasing, in (0, 1).
    w : ndarray, shape (n,)
        Their weights, summing to 1.
    """
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


@njit(cache=True)
def inertia_force(idata, q, v, qdd, f, band, dof_free, bw, want_matrix, want_energy):
    """Adds inertia minus gravity forces into f (all DOFs) and M into band (free DOFs).
    Chord angles are read from idata.beta (set by the internal force kernel for this q).
    want_energy: idata.energies[0] = kinetic energy, [1] = -int mu g . r dx."""
    if idata.lumped:
        _lumped_inertia(idata, q, v, qdd, f, band, dof_free, bw, want_matrix, want_energy)
        return
    ne = idata.elem_dofs.shape[0]
    ng = idata.xi.size
    gx, gy = idata.gravity[0], idata.gravity[1]
    J = np.zeros((2, 6))
    Me = np.zeros((6, 6))
    fe = np.zeros(6)
    rv = np.zeros(6)
    zv = np.zeros(6)
    pd = np.zeros(6)
    pdd = np.zeros(6)
    ke = 0.0
    vg = 0.0
    for e in range(ne):
        d = idata.elem_dofs[e]
        x1, y1 = q[d[0]], q[d[1]]
        dx = q[d[3]] - x1
        dy = q[d[4]] - y1
        ln = math.sqrt(dx * dx + dy * dy)
        c, s = dx / ln, dy / ln
        beta = idata.beta[e]
        L = idata.L0[e]
        mu = idata.mu[e]
        th1 = q[d[2]] - beta
        th2 = q[d[5]] - beta
        for a in range(6):
            pd[a] = v[d[a]]
            pdd[a] = qdd[d[a]]
        rv[0], rv[1], rv[3], rv[4] = -c, -s, c, s
        zv[0], zv[1], zv[3], zv[4] = s, -c, -s, c
        ldot = 0.0
        bdot = 0.0
        for a in range(6):
            ldot += rv[a] * pd[a]
            bdot += zv[a] * pd[a]
        bdot /= ln
        th1d = pd[2] - bdot
        th2d = pd[5] - bdot
        tx, ty = c, s
        nx, ny = -s, c
        Me[:, :] = 0.0
        fe[:] = 0.0
        for g in range(ng):
            xi = idata.xi[g]
            wgt = idata.wq[g] * L * mu
            p1 = 1.0 - xi
            p2 = xi
            Na = xi * (1.0 - xi) * (1.0 - xi)
            Nb = -xi * xi * (1.0 - xi)
            w = L * (Na * th1 + Nb * th2)
            wd = L * (Na * th1d + Nb * th2d)
            # J = dr/dp
            J[:, :] = 0.0
            J[0, 0] = p1
            J[1, 1] = p1
            J[0, 3] = p2
            J[1, 4] = p2
            J[0, 2] = L * Na * nx
            J[1, 2] = L * Na * ny
            J[0, 5] = L * Nb * nx
            J[1, 5] = L * Nb * ny
            ux = (L * (Na + Nb) * nx + w * tx) / ln
            uy = (L * (Na + Nb) * ny + w * ty) / ln
            for a in range(6):
                J[0, a] -= ux * zv[a]
                J[1, a] -= uy * zv[a]
            # velocity part of the acceleration: r_ddot = J p_ddot + b
            k = 2.0 * bdot * ldot
            bx = ux * k - 2.0 * wd * bdot * tx - w * bdot * bdot * nx
            by = uy * k - 2.0 * wd * bdot * ty - w * bdot * bdot * ny
            ax = bx - gx
            ay = by - gy
            vx = 0.0
            vy = 0.0
            for a in range(6):
                ax += J[0, a] * pdd[a]
                ay += J[1, a] * pdd[a]
                vx += J[0, a] * pd[a]
                vy += J[1, a] * pd[a]
            for a in range(6):
                fe[a] += wgt * (J[0, a] * ax + J[1, a] * ay)
            if want_matrix:
                for a in range(6):
                    for b in range(a, 6):
                        Me[a, b] += wgt * (J[0, a] * J[0, b] + J[1, a] * J[1, b])
            if want_energy:
                ke += 0.5 * wgt * (vx * vx + vy * vy)
                rx = x1 + p2 * dx + w * nx
                ry = y1 + p2 * dy + w * ny
                vg -= wgt * (gx * rx + gy * ry)
        for a in range(6):
            f[d[a]] += fe[a]
        if want_matrix:
            scatter_element(band, bw, d, dof_free, Me, 1.0, True)
    # optional lumped section rotary inertia rho I on the nodal rotations
    rm = idata.rot_mass
    for i in range(rm.size):
        if rm[i] != 0.0:
            f[i] += rm[i] * qdd[i]
            if want_energy:
                ke += 0.5 * rm[i] * v[i] * v[i]
            if want_matrix:
                fi = dof_free[i]
                if fi >= 0:
                    band[fi, bw] += rm[i]
    if want_energy:
        idata.energies[0] = ke
        idata.energies[1] = vg


@njit(cache=True)
def _lumped_inertia(idata, q, v, qdd, f, band, dof_free, bw, want_matrix, want_energy):
    """The alternative formulation: row-sum lumped translational mass and nodal weights
    in global coordinates (constant, exact for rigid translation, O(h^2) for rotation of
    the chain), nodal rotary inertia rho I (needed: the rotations carry no other mass)."""
    m = idata.node_mass
    w = idata.node_weight
    ke = 0.0
    vg = 0.0
    for i in range(m.size):
        mi = m[i] + idata.rot_mass[i]
        if mi == 0.0 and w[i] == 0.0:
            continue
        f[i] += mi * qdd[i] - w[i]
        if want_matrix:
            fi = dof_free[i]
            if fi >= 0:
                band[fi, bw] += mi
        if want_energy:
            ke += 0.5 * mi * v[i] * v[i]
            vg -= w[i] * q[i]
    if want_energy:
        idata.energies[0] = ke
        idata.energies[1] = vg
