"""Joints in minimal (recursive) coordinates.

The system's coordinates are the free frame angles and all modal coordinates; a
beam's origin r0 is not a coordinate but follows its joint: fixed for a pin or a
clamp, the parent's tip for a hinge,

    r0_child = r0_parent + A_parent [l + phi1(l) p - 1/2 p^T H(l) p ; phi2(l) p].

Each beam's full velocity [r0', theta', p'] = T qm' + tau and acceleration
T qm'' + gamma (tau, gamma: prescribed clamp rotation and quadratic velocity terms),
so the hinge holds by construction and the reduced equations are sum T^T (M T qm'' - Q + M gamma) = 0.
"""
import numpy as np
from numba import njit

from .stiffening import foreshortened_point

PIN, CLAMP, HINGE = 0, 1, 2
CONSTANT, SPIN_UP, HARMONIC = 0, 1, 2


@njit(cache=True)
def prescribed_angle(kind, par, t):
    """(theta, theta', theta'') of a clamp's rotation history; par = [theta0, omega, ramp, amplitude, frequency]."""
    theta0 = par[0]
    if kind == SPIN_UP:
        omega, T = par[1], par[2]
        if t < T:
            a = 2.0 * np.pi / T
            return (theta0 + omega / T * (0.5 * t * t + (np.cos(a * t) - 1.0) / (a * a)),
                    omega / T * (t - np.sin(a * t) / a),
                    omega / T * (1.0 - np.cos(a * t)))
        return theta0 + omega * (t - 0.5 * T), omega, 0.0
    if kind == HARMONIC:
        w = 2.0 * np.pi * par[4]
        return (theta0 + par[3] * np.sin(w * t), par[3] * w * np.cos(w * t), -par[3] * w * w * np.sin(w * t))
    return theta0, 0.0, 0.0


@njit(cache=True)
def chain_kinematics(d, t, qm, vm, w):
    """Fill w.theta, w.theta_dot, w.r0, w.T, w.tau, w.gam, w.p, w.p_dot for every beam, parents first."""
    n = d.n_modes
    bd = d.beams
    rho = w.rho
    rho_p = w.rho_p
    # fields read once: a StructRef field read in a loop is a load and a reference count each time
    T, tau, gam, r0, theta, theta_dot, p, p_dot = w.T, w.tau, w.gam, w.r0, w.theta, w.theta_dot, w.p, w.p_dot
    root_kind, theta_index, p_index_all = bd.root_kind, bd.theta_index, bd.p_index
    order, level = d.order, d.level
    for idx in range(order.shape[0]):
        b = order[idx]
        p_index = p_index_all[b]
        # T's pattern is fixed by the joints: entries outside it keep a fresh work record's zeros
        for i in range(3):
            tau[b, i] = 0.0
            gam[b, i] = 0.0
        if root_kind[b] == CLAMP:
            th, thd, thdd = prescribed_angle(bd.rot_kind[b], bd.rot_params[b], t)
            tau[b, 2] = thd
            gam[b, 2] = thdd
        else:
            k = theta_index[b]
            th, thd = qm[k], vm[k]
            T[b, 2, k] = 1.0
        theta[b] = th
        theta_dot[b] = thd
        for m in range(n):
            T[b, 3 + m, p_index[m]] = 1.0
            p[b, m] = qm[p_index[m]]
            p_dot[b, m] = vm[p_index[m]]
        if root_kind[b] != HINGE:
            r0[b, 0] = bd.root_at[b, 0]
            r0[b, 1] = bd.root_at[b, 1]
            continue
        j = bd.parent[b]
        pj = p[j]
        vj = p_dot[j]
        vHv = foreshortened_point(level, bd.length[j], bd.phi1_tip[j], bd.phi2_tip[j], bd.H_tip[j], pj, vj,
                                  rho, rho_p)
        c, s = np.cos(theta[j]), np.sin(theta[j])
        ax, ay = c * rho[0] - s * rho[1], s * rho[0] + c * rho[1]          # A rho
        r0[b, 0] = r0[j, 0] + ax
        r0[b, 1] = r0[j, 1] + ay
        rv0 = rv1 = 0.0
        for m in range(n):
            rv0 += rho_p[0, m] * vj[m]
            rv1 += rho_p[1, m] * vj[m]
        thdj = theta_dot[j]
        # d r0 / d qm = the parent's origin rows + d(A rho) / d theta_parent + A d rho / d p_parent
        dense_columns = bd.dense_columns[j]
        for k in range(bd.n_dense[j]):
            col = dense_columns[k]
            T[b, 0, col] = T[j, 0, col]
            T[b, 1, col] = T[j, 1, col]
        if root_kind[j] != CLAMP:
            T[b, 0, theta_index[j]] = -ay
            T[b, 1, theta_index[j]] = ax
        for m in range(n):
            col = p_index_all[j, m]
            T[b, 0, col] = c * rho_p[0, m] - s * rho_p[1, m]
            T[b, 1, col] = s * rho_p[0, m] + c * rho_p[1, m]
        tau[b, 0] = tau[j, 0] - ay * tau[j, 2]
        tau[b, 1] = tau[j, 1] + ax * tau[j, 2]
        # -theta'^2 A rho + 2 theta' A I~ rho_p p' + A [-p'^T H p' ; 0]
        e1 = -thdj * thdj * rho[0] - 2.0 * thdj * rv1 - vHv
        e2 = -thdj * thdj * rho[1] + 2.0 * thdj * rv0
        gam[b, 0] = gam[j, 0] - ay * gam[j, 2] + c * e1 - s * e2
        gam[b, 1] = gam[j, 1] + ax * gam[j, 2] + s * e1 + c * e2
