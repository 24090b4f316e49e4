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
from .joints import HINGE, chain_kinematics
from .linalg import cholesky_solve, zero_matrix, zero_vector


@njit(cache=True)
def beam_mass_and_forces(d, b, t, theta, p, theta_dot, p_dot, hist, w, M, Q, with_deformation_forces):
    """M and Q of beam b; without deformation forces (elastic, plastic, end loads) Q holds only the
    inertial and gravity terms, which is all the kinetic energy needs of it."""
    bd = d.beams
    zero_matrix(M)
    zero_vector(Q)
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


@njit(cache=True)
def reduced_system(d, t, qm, vm, hist, w):
    """M_red = sum T^T M T (its lower triangle: all the Cholesky factor reads) and
    Q_red = sum T^T (Q - M gamma) over the beams.

    T's rows are of two kinds: the frame angle's and the modal coordinates' select one column
    each (``selected_rows``, ``selected_columns``), and only a hinged beam's two origin rows are
    dense, over its ancestors' columns (``dense_columns``); the sum is formed block by block, never
    multiplying by T's zeros. Each entry of the lower triangle sums the same terms in the same
    order as the full product would, so skipping the upper one leaves every answer bit-identical.
    """
    chain_kinematics(d, t, qm, vm, w)
    # fields read once: a StructRef field read in a loop is a load and a reference count each time
    Mi, Qi, MT, Mred, Qred, gam = w.Mi, w.Qi, w.MT, w.Mred, w.Qred, w.gam
    theta, theta_dot, p, p_dot, T_all = w.theta, w.theta_dot, w.p, w.p_dot, w.T
    bd = d.beams
    root_kind, n_selected, selected_rows, selected_columns = bd.root_kind, bd.n_selected, bd.selected_rows, \
        bd.selected_columns
    nf = Mi.shape[0]
    zero_matrix(Mred)
    zero_vector(Qred)
    for b in range(d.order.shape[0]):
        beam_mass_and_forces(d, b, t, theta[b], p[b], theta_dot[b], p_dot[b], hist, w, Mi, Qi, np.bool_(True))
        for i in range(nf):                   # gamma: the origin's and the angle's, never the modes'
            Qi[i] -= Mi[i, 0] * gam[b, 0] + Mi[i, 1] * gam[b, 1] + Mi[i, 2] * gam[b, 2]
        ns, rows, columns = n_selected[b], selected_rows[b], selected_columns[b]
        for a in range(ns):                   # columns ascend: a2 <= a is the lower triangle
            i, r = rows[a], columns[a]
            Qred[r] += Qi[i]
            for a2 in range(a + 1):
                Mred[r, columns[a2]] += Mi[i, rows[a2]]
        if root_kind[b] != HINGE:
            continue
        T = T_all[b]
        nd = bd.n_dense[b]
        dense_columns = bd.dense_columns[b]
        for i in range(nf):                   # MT = M [T_0; T_1] over the dense columns
            for k in range(nd):
                c = dense_columns[k]
                MT[i, k] = Mi[i, 0] * T[0, c] + Mi[i, 1] * T[1, c]
        for k in range(nd):
            c = dense_columns[k]
            Qred[c] += T[0, c] * Qi[0] + T[1, c] * Qi[1]
            for a in range(ns):               # the origin rows against the selected ones, and M's symmetry
                r = columns[a]
                mt = MT[rows[a], k]
                if c <= r:
                    Mred[r, c] += mt
                if r <= c:
                    Mred[c, r] += mt
            for k2 in range(nd):
                c2 = dense_columns[k2]
                if c <= c2:
                    Mred[c2, c] += T[0, c2] * MT[0, k] + T[1, c2] * MT[1, k]


@njit(cache=True)
def accelerations(d, t, y, hist, w):
    """Set w.qm, w.vm (all minimal coordinates, quasi-static axial ones solved) and w.acc; False if M is singular."""
    nd = d.n_dyn
    qm, vm, acc, Mred, Qred, residual = w.qm, w.vm, w.acc, w.Mred, w.Qred, w.residual
    N = qm.shape[0]
    for i in range(nd):                       # element loops, not slice copies: a slice copy compiles
        qm[i] = y[i]                          # a shape check with its formatted error message
        vm[i] = y[nd + i]
    zero_vector(vm, nd)
    if N == nd:
        reduced_system(d, t, qm, vm, hist, w)
        return cholesky_solve(Mred, Qred, w.L, acc, N)
    a_committed = hist.a_committed
    for r in range(N - nd):
        qm[nd + r] = a_committed[r]
    ok = True
    for _ in range(d.quasi_static_passes):
        reduced_system(d, t, qm, vm, hist, w)
        ok = cholesky_solve(Mred, Qred, w.L, acc, nd)
        for r in range(nd, N):
            s = Qred[r]
            for c in range(nd):
                s -= Mred[r, c] * acc[c]
            residual[r - nd] = s
        for r in range(N - nd):
            s = 0.0
            for c in range(N - nd):
                s += d.Kaa_inv[r, c] * residual[c]
            qm[nd + r] += s
    zero_vector(acc, nd)
    return ok


@njit(cache=True)
def _remember(w, t, y, ok):
    w.solved_t[0] = t if ok else np.nan
    solved_y = w.solved_y
    for i in range(y.shape[0]):
        solved_y[i] = y[i]


@njit(cache=True)
def _remembered(w, t, y):
    if w.solved_t[0] != t:
        return False
    solved_y = w.solved_y
    for i in range(y.shape[0]):
        if solved_y[i] != y[i]:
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
            qm, vm = w.qm, w.vm
            for i in range(nd):
                qm[i] = y[i]
                vm[i] = y[nd + i]
            chain_kinematics(d, t, qm, vm, w)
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
    acc = w.acc
    for i in range(nd):
        out[i] = y[nd + i]
        out[nd + i] = acc[i] if ok else np.nan
