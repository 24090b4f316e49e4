"""The compared quantities (MODEL.md section 4) and the energies, and committing history.

Row layout per beam b: [theta, omega, then per probe k: w, M, eps_p_bot, eps_p_top, then the
tip's global x, y]; then the system's E_kin, E_grav, E_elastic, E_plastic, E_load; then, for
the validity monitor and not among the results, per beam the largest transverse deformation,
deformation rotation and axial strain over ``validity.STATIONS`` (``CHECK_COLUMNS``).
"""
import numpy as np
from numba import njit

from . import elasticity, floating_frame, full_kinematics, loads, plasticity, stiffening
from .equations import beam_mass_and_forces, forget_state, solve_state
from .stiffening import foreshortened_point

ENERGY_COLUMNS = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_load")


CHECK_COLUMNS = ("largest transverse deformation", "largest deformation rotation (rad)", "largest axial strain")


def beam_columns(n_probes: int) -> int:
    """How many result columns a sample's row holds per beam.

    Parameters
    ----------
    n_probes : int
        The number of probed sections per beam.

    Returns
    -------
    int
        4 + 4 n_probes: theta and omega, w, M, eps_p_bot and eps_p_top per probe, the tip's x and y.
    """
    return 4 + 4 * n_probes


def row_width(n_beams: int, n_probes: int) -> int:
    """A sample's row: the results' columns, then the validity monitor's.

    Parameters
    ----------
    n_beams : int
        The number of beams.
    n_probes : int
        The number of probed sections per beam.

    Returns
    -------
    int
        The row's length: every beam's result columns, the five energies, and every beam's
        ``CHECK_COLUMNS``.
    """
    return (beam_columns(n_probes) + len(CHECK_COLUMNS)) * n_beams + len(ENERGY_COLUMNS)


@njit(cache=True)
def _largest(value, largest):
    """max(|value|, largest), where a NaN once met stays (so the monitor sees it)."""
    a = abs(value)
    return a if (a > largest or a != a) else largest


@njit(cache=True)
def commit(t, y, ctx):
    """An accepted step: plastic history and its work become the new starting point."""
    d, hist, w, _ = ctx
    bd = d.beams
    solve_state(d, t, y, hist, w)          # usually the step's last stage, already solved
    for b in range(d.order.shape[0]):
        if bd.plastic[b]:
            work, _, _ = plasticity.grid_state(bd, b, w.p[b], hist.eps_p[b], w.cell_buf, np.bool_(True))
            hist.plastic_work[0] += work
            for k in range(bd.n_probes[b]):
                plasticity.probe_section(bd, b, k, w.p[b], hist.probe_eps_p[b], np.bool_(True), w.probe_buf)
    nd = d.n_dyn
    N = w.qm.shape[0]
    for r in range(N - nd):
        hist.a_committed[r] = w.qm[nd + r]
    forget_state(w)


@njit(cache=True)
def sample(t, y, ctx, row):
    d, hist, _, w = ctx
    bd = d.beams
    solve_state(d, t, y, hist, w)
    nb = d.order.shape[0]
    rho, rho_p = w.rho, w.rho_p
    rho_r = w.point
    rho_rp = w.point_p
    n = d.n_modes
    e_kin = e_grav = e_el = e_load = 0.0
    e_pl = hist.plastic_work[0]
    # fields read once: a StructRef field read in a loop is a load and a reference count each time
    Mi, Qi, T_all, tau_all, vm, v_frame, probe_buf = w.Mi, w.Qi, w.T, w.tau, w.vm, w.vi, w.probe_buf
    col = 0
    for b in range(nb):
        p, v = w.p[b], w.p_dot[b]
        th, thd = w.theta[b], w.theta_dot[b]
        foreshortened_point(d.level, 0.0, bd.phi1_root[b], bd.phi2_root[b], bd.H_root[b], p, v, rho_r, rho_rp)
        foreshortened_point(d.level, bd.length[b], bd.phi1_tip[b], bd.phi2_tip[b], bd.H_tip[b], p, v, rho, rho_p)
        c1 = rho[0] - rho_r[0]
        c2 = rho[1] - rho_r[1]
        c1d = c2d = 0.0
        for k in range(n):
            c1d += (rho_p[0, k] - rho_rp[0, k]) * v[k]
            c2d += (rho_p[1, k] - rho_rp[1, k]) * v[k]
        cc = c1 * c1 + c2 * c2
        row[col] = th + np.arctan2(c2, c1)
        row[col + 1] = thd + (c1 * c2d - c2 * c1d) / cc
        col += 2
        chord = np.sqrt(cc)
        for k in range(bd.n_probes[b]):
            x = bd.probe_x[b, k]
            foreshortened_point(d.level, x, bd.probe_phi1[b, k], bd.probe_phi2[b, k], bd.probe_H[b, k], p, v, rho, rho_p)
            row[col] = ((rho[0] - rho_r[0]) * (-c2) + (rho[1] - rho_r[1]) * c1) / chord
            if bd.plastic[b]:
                row[col + 1] = plasticity.probe_section(bd, b, k, p, hist.probe_eps_p[b], np.bool_(False), probe_buf)
                row[col + 2] = probe_buf[bd.n_layers[b]]
                row[col + 3] = probe_buf[bd.n_layers[b] + 1]
            else:
                kappa = 0.0
                for m in range(n):
                    kappa += bd.probe_ddphi2[b, k, m] * p[m]
                row[col + 1] = -bd.EI[b] * kappa
                row[col + 2] = 0.0
                row[col + 3] = 0.0
            col += 4
        foreshortened_point(d.level, bd.length[b], bd.phi1_tip[b], bd.phi2_tip[b], bd.H_tip[b], p, v, rho, rho_p)
        c, s = np.cos(th), np.sin(th)
        row[col] = w.r0[b, 0] + c * rho[0] - s * rho[1]
        row[col + 1] = w.r0[b, 1] + s * rho[0] + c * rho[1]
        col += 2
        beam_mass_and_forces(d, b, t, th, p, thd, v, hist, w, Mi, Qi, np.bool_(False))
        nf = Mi.shape[0]
        T, tau = T_all[b], tau_all[b]
        for i in range(nf):
            vi = tau[i]
            for c in range(vm.shape[0]):
                vi += T[i, c] * vm[c]
            v_frame[i] = vi
        for i in range(nf):
            for j in range(nf):
                e_kin += 0.5 * v_frame[i] * Mi[i, j] * v_frame[j]
        if d.level == stiffening.FULL:
            e_grav += full_kinematics.gravity_potential(bd, b, d.gravity, w.r0[b], th, p)
        else:
            e_grav += floating_frame.gravity_potential(bd, b, d.gravity, w.r0[b], th, p)
            if d.level == stiffening.FIRST_ORDER:
                e_grav += stiffening.gravity_potential_correction(bd, b, d.gravity, th, p)
        e_el += elasticity.energy(bd, b, p)
        if bd.plastic[b]:
            work, p_fp, stored = plasticity.grid_state(bd, b, p, hist.eps_p[b], w.cell_buf, np.bool_(False))
            e_pl += work
            e_el += stored - p_fp
        if d.n_loads > 0:
            e_load += loads.potential(bd, b, d.loads, d.level, t, w.r0[b], th, p, rho, rho_p)
    row[col] = e_kin
    row[col + 1] = e_grav
    row[col + 2] = e_el
    row[col + 3] = e_pl
    row[col + 4] = e_load
    col += 5
    phi2_all, dphi2_all, dphi1_all = bd.station_phi2, bd.station_dphi2, bd.station_dphi1
    for b in range(nb):
        p = w.p[b]
        phi2, dphi2, dphi1 = phi2_all[b], dphi2_all[b], dphi1_all[b]
        deformation = rotation = strain = 0.0
        for i in range(phi2.shape[0]):
            u = r = a = 0.0
            for k in range(n):
                u += phi2[i, k] * p[k]
                r += dphi2[i, k] * p[k]
                a += dphi1[i, k] * p[k]
            deformation = _largest(u, deformation)
            rotation = _largest(r, rotation)
            strain = _largest(a, strain)
        row[col] = deformation
        row[col + 1] = rotation
        row[col + 2] = strain
        col += 3
