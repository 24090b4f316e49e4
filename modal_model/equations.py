"""The equations of motion: each beam's M and Q from the submodels its options ask for,
reduced to the system's minimal coordinates, and solved for the accelerations.

Quasi-static axial modes are algebraic: their inertia is dropped and their rows
solved for the axial coordinates a by fixed-point passes with the axial stiffness
as the Jacobian (its other parts are smaller by m theta'^2 / K_aa, about 1e-6),
starting from the a of the last accepted step.

``accelerations`` remembers the (t, y) it solved at, so that ``solve_state`` for an
accepted step's commit reuses the step's last stage instead of solving again.
"""
import numpy as np
from numba import njit

from . import elasticity, floating_frame, full_kinematics, loads, plasticity, stiffening
from .joints import CLAMP, HINGE, chain_kinematics
from .linalg import cholesky_solve


@njit(cache=True)
def beam_mass_and_forces(d, b, t, theta, p, theta_dot, p_dot, hist, w, M, Q, with_deformation_forces=True):
    """M and Q of beam b; without deformation forces (elastic, plastic, end loads) Q holds only the
    inertial and gravity terms, which is all the kinetic energy needs of it."""
    bd = d.beams
    M[:, :] = 0.0
    Q[:] = 0.0
    if d.level == stiffening.FULL:
        full_kinematics.add_mass_and_forces(bd, b, d.gravity, theta, p, theta_dot, p_dot, M, Q, w.scratch)
    else:
        floating_frame.add_mass_and_forces(bd, b, d.gravity, theta, p, theta_dot, p_dot, M, Q)
        if d.level == stiffening.FIRST_ORDER:
            stiffening.add_first_order(bd, b, d.gravity, theta, p, theta_dot, M, Q)
    if not with_deformation_forces:
        return
    elasticity.add_force(bd, b, p, Q)
    if bd.plastic[b]:
        plasticity.add_force(bd, b, p, hist.eps_p[b], Q, w.cell_buf)
    if d.n_loads > 0:
        loads.add_end_loads(bd, b, d.loads, d.level, t, theta, p, Q, w.rho, w.rho_p)


@njit(cache=True, inline="always")
def _selected_column(bd, b, i):
    """Row i >= 2 of beam b's T is the unit row of this column of the reduced coordinates (-1: none)."""
    if i == 2:
        return -1 if bd.root_kind[b] == CLAMP else bd.theta_index[b]
    return bd.p_index[b, i - 3]


@njit(cache=True)
def reduced_system(d, t, qm, vm, hist, w):
    """M_red = sum T^T M T and Q_red = sum T^T (Q - M gamma) over the beams.

    T's rows are of two kinds: the frame angle's and the modal coordinates' select one column
    each, and only a hinged beam's two origin rows are dense, over its ancestors' columns
    (``dense_columns``); the sum is formed block by block, never multiplying by T's zeros.
    """
    chain_kinematics(d, t, qm, vm, w)
    nf = w.Mi.shape[0]
    w.Mred[:, :] = 0.0
    w.Qred[:] = 0.0
    Mi, Qi, MT = w.Mi, w.Qi, w.MT
    bd = d.beams
    for b in range(d.order.shape[0]):
        beam_mass_and_forces(d, b, t, w.theta[b], w.p[b], w.theta_dot[b], w.p_dot[b], hist, w, Mi, Qi)
        for i in range(nf):                   # gamma: the origin's and the angle's, never the modes'
            Qi[i] -= Mi[i, 0] * w.gam[b, 0] + Mi[i, 1] * w.gam[b, 1] + Mi[i, 2] * w.gam[b, 2]
        for i in range(2, nf):
            r = _selected_column(bd, b, i)
            if r < 0:
                continue
            w.Qred[r] += Qi[i]
            for j in range(2, nf):
                c = _selected_column(bd, b, j)
                if c >= 0:
                    w.Mred[r, c] += Mi[i, j]
        if bd.root_kind[b] != HINGE:
            continue
        T = w.T[b]
        nd = bd.n_dense[b]
        dense_columns = bd.dense_columns[b]
        for i in range(nf):                   # MT = M [T_0; T_1] over the dense columns
            for k in range(nd):
                c = dense_columns[k]
                MT[i, k] = Mi[i, 0] * T[0, c] + Mi[i, 1] * T[1, c]
        for k in range(nd):
            c = dense_columns[k]
            w.Qred[c] += T[0, c] * Qi[0] + T[1, c] * Qi[1]
            for i in range(2, nf):            # the origin rows against the selected ones, and M's symmetry
                r = _selected_column(bd, b, i)
                if r >= 0:
                    w.Mred[r, c] += MT[i, k]
                    w.Mred[c, r] += MT[i, k]
            for k2 in range(nd):
                c2 = dense_columns[k2]
                w.Mred[c2, c] += T[0, c2] * MT[0, k] + T[1, c2] * MT[1, k]


@njit(cache=True)
def accelerations(d, t, y, hist, w):
    """Set w.qm, w.vm (all minimal coordinates, quasi-static axial ones solved) and w.acc; False if M is singular."""
    nd = d.n_dyn
    N = w.qm.shape[0]
    for i in range(nd):                       # element loops, not slice copies: a slice copy compiles
        w.qm[i] = y[i]                        # a shape check with its formatted error message
        w.vm[i] = y[nd + i]
    w.vm[nd:] = 0.0
    if N == nd:
        reduced_system(d, t, w.qm, w.vm, hist, w)
        return cholesky_solve(w.Mred, w.Qred, w.L, w.acc, N)
    for r in range(N - nd):
        w.qm[nd + r] = hist.a_committed[r]
    ok = True
    for _ in range(d.quasi_static_passes):
        reduced_system(d, t, w.qm, w.vm, hist, w)
        ok = cholesky_solve(w.Mred, w.Qred, w.L, w.acc, nd)
        for r in range(nd, N):
            s = w.Qred[r]
            for c in range(nd):
                s -= w.Mred[r, c] * w.acc[c]
            w.residual[r - nd] = s
        for r in range(N - nd):
            s = 0.0
            for c in range(N - nd):
                s += d.Kaa_inv[r, c] * w.residual[c]
            w.qm[nd + r] += s
    w.acc[nd:] = 0.0
    return ok


@njit(cache=True)
def _remember(w, t, y, ok):
    w.solved_t[0] = t if ok else np.nan
    for i in range(y.shape[0]):
        w.solved_y[i] = y[i]


@njit(cache=True)
def _remembered(w, t, y):
    if w.solved_t[0] != t:
        return False
    for i in range(y.shape[0]):
        if w.solved_y[i] != y[i]:
            return False
    return True


@njit(cache=True)
def forget_state(w):
    """After the history changes: what accelerations solved no longer holds."""
    w.solved_t[0] = np.nan


@njit(cache=True)
def solve_state(d, t, y, hist, w):
    """w.qm, w.vm (quasi-static axial coordinates solved) and every beam's kinematics at (t, y)."""
    nd = d.n_dyn
    N = w.qm.shape[0]
    known = _remembered(w, t, y)
    if N == nd:
        if not known:
            for i in range(nd):
                w.qm[i] = y[i]
                w.vm[i] = y[nd + i]
            chain_kinematics(d, t, w.qm, w.vm, w)
        return
    if not known:
        accelerations(d, t, y, hist, w)
    chain_kinematics(d, t, w.qm, w.vm, w)     # accelerations moved the axial coordinates after its kinematics


@njit(cache=True)
def rhs(t, y, ctx, out):
    d, hist, w, _ = ctx
    ok = accelerations(d, t, y, hist, w)
    _remember(w, t, y, ok)
    nd = d.n_dyn
    for i in range(nd):
        out[i] = y[nd + i]
        out[nd + i] = w.acc[i] if ok else np.nan
