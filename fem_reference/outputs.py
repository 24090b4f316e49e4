"""The quantities of MODEL.md section 4, read off the discrete state in compiled code.

theta: chord angle tip - root, tracked from the last accepted value so it is
continuous over any number of turns; omega from the nodal velocities,
(d x d_dot)/|d|^2 with d = tip - root (no differencing); w_mid: deflection of the
material point x = l/2 from the chord, along the chord turned +90 degrees, from
the element's own cubic field; M_mid = int sigma y dA at x = l/2, averaged over
the sections that sit there (the two element ends at a midspan node); probe
fibres at (l/2, -h/2) and (l/2, +h/2) run the same return map on the strain there
(average of those sections) and add no force.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .inertia import inertia_force
from .material import return_map

ProbeData = namedtuple("ProbeData", [
    "chord_ref", "root", "tip", "pe", "pk", "pn", "half", "E", "H", "sy", "plastic",
    "eps_p_bot", "eps_p_top", "plastic_work", "w_elem", "w_xi",
    # output buffers
    "rows", "snap_q", "snap_eps_max", "snap_eps_top", "snap_eps_bot", "count", "scratch"])

N_BEAM_COLUMNS = 6


def midspan_locations(model):
    """Per beam: the (element, section) pairs at x = l/2 and the element/xi holding l/2."""
    sections, w_loc = [], []
    for b, beam in enumerate(model.system.beams):
        sl = slice(b * model.n_el_beam, (b + 1) * model.n_el_beam)
        hits = np.argwhere(np.abs(model.sec_x[sl] - 0.5 * beam.length) <= 1e-9 * beam.length)
        if hits.size == 0:
            raise ValueError("no section sits at x = l/2: use an even number of elements per beam "
                             "(or an odd section_points with an odd element count)")
        sections.append([(b * model.n_el_beam + int(e), int(k)) for e, k in hits][:2])
        x_nodes = model.node_x[b]
        e_loc = int(np.clip(np.searchsorted(x_nodes, 0.5 * beam.length) - 1, 0, model.n_el_beam - 1))
        xi = (0.5 * beam.length - x_nodes[e_loc]) / (x_nodes[e_loc + 1] - x_nodes[e_loc])
        w_loc.append((b * model.n_el_beam + e_loc, xi))
    return sections, w_loc


def make_probe_data(model, n_out, keep_snapshots):
    nb = len(model.system.beams)
    sections, w_loc = midspan_locations(model)
    pe = np.zeros((nb, 2), dtype=np.int64)
    pk = np.zeros((nb, 2), dtype=np.int64)
    pn = np.zeros(nb, dtype=np.int64)
    for b, secs in enumerate(sections):
        pn[b] = len(secs)
        for i, (e, k) in enumerate(secs):
            pe[b, i], pk[b, i] = e, k
    beams = model.system.beams
    ns = n_out if keep_snapshots else 0
    return ProbeData(
        chord_ref=np.array(model.initial_angles, float),
        root=np.array([model.node_dofs[b][0, :2] for b in range(nb)], dtype=np.int64),
        tip=np.array([model.node_dofs[b][-1, :2] for b in range(nb)], dtype=np.int64),
        pe=pe, pk=pk, pn=pn,
        half=np.array([0.5 * bm.height for bm in beams]),
        E=np.array([bm.youngs_modulus for bm in beams]),
        H=np.array([bm.hardening_modulus for bm in beams]),
        sy=np.array([bm.yield_stress if bm.yield_stress is not None else np.inf for bm in beams]),
        plastic=np.array([bool(model.elem_fibres[b * model.n_el_beam]) for b in range(nb)]),
        eps_p_bot=np.zeros(nb), eps_p_top=np.zeros(nb), plastic_work=np.zeros(1),
        w_elem=np.array([e for e, _ in w_loc], dtype=np.int64),
        w_xi=np.array([xi for _, xi in w_loc]),
        rows=np.zeros((n_out, 1 + N_BEAM_COLUMNS * nb + 5)),
        snap_q=np.zeros((ns, model.ndof)),
        snap_eps_max=np.zeros((ns, model.ne, model.nq)),
        snap_eps_top=np.zeros((ns, model.ne, model.nq)),
        snap_eps_bot=np.zeros((ns, model.ne, model.nq)),
        count=np.zeros(1, dtype=np.int64),
        scratch=np.zeros(model.ndof))


@njit(cache=True)
def update_probes(pr, q, sec_eps0, sec_kappa):
    """Once per accepted step: chord tracking and the probe fibres' return map."""
    for b in range(pr.chord_ref.size):
        dx = q[pr.tip[b, 0]] - q[pr.root[b, 0]]
        dy = q[pr.tip[b, 1]] - q[pr.root[b, 1]]
        a = math.atan2(dy, dx) - pr.chord_ref[b]
        pr.chord_ref[b] += a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))
        if pr.plastic[b]:
            eps0 = 0.0
            kap = 0.0
            for i in range(pr.pn[b]):
                eps0 += sec_eps0[pr.pe[b, i], pr.pk[b, i]]
                kap += sec_kappa[pr.pe[b, i], pr.pk[b, i]]
            eps0 /= pr.pn[b]
            kap /= pr.pn[b]
            h2 = pr.half[b]
            _, pr.eps_p_bot[b], _ = return_map(eps0 + h2 * kap, pr.eps_p_bot[b], pr.E[b], pr.H[b], pr.sy[b])
            _, pr.eps_p_top[b], _ = return_map(eps0 - h2 * kap, pr.eps_p_top[b], pr.E[b], pr.H[b], pr.sy[b])


@njit(cache=True)
def record_outputs(pdata, q, v, qdd, t, ext_work):
    """Appends one row: t, per beam (theta, omega, w_mid, M_mid, eps_p_bot, eps_p_top),
    then E_kin, V_grav (absolute, -int mu g.r), E_elastic, E_plastic, W_ext; and the
    snapshot of this state if snapshots are kept."""
    data, idata, pr = pdata
    k = pr.count[0]
    if k >= pr.rows.shape[0]:
        return
    row = pr.rows[k]
    row[0] = t
    nb = pr.chord_ref.size
    for b in range(nb):
        x0, y0 = q[pr.root[b, 0]], q[pr.root[b, 1]]
        dx = q[pr.tip[b, 0]] - x0
        dy = q[pr.tip[b, 1]] - y0
        dvx = v[pr.tip[b, 0]] - v[pr.root[b, 0]]
        dvy = v[pr.tip[b, 1]] - v[pr.root[b, 1]]
        theta = pr.chord_ref[b]
        omega = (dx * dvy - dy * dvx) / (dx * dx + dy * dy)
        # the material point x = l/2 from its element's cubic field in that element's chord frame
        e = pr.w_elem[b]
        xi = pr.w_xi[b]
        d = data.elem_dofs[e]
        beta = data.beta_out[e]
        L = data.L0[e]
        th1 = q[d[2]] - beta
        th2 = q[d[5]] - beta
        wl = L * ((xi - 2 * xi * xi + xi ** 3) * th1 + (xi ** 3 - xi * xi) * th2)
        rx = q[d[0]] + xi * (q[d[3]] - q[d[0]]) - wl * math.sin(beta)
        ry = q[d[1]] + xi * (q[d[4]] - q[d[1]]) + wl * math.cos(beta)
        w_mid = -(rx - x0) * math.sin(theta) + (ry - y0) * math.cos(theta)
        M = 0.0
        for i in range(pr.pn[b]):
            M += data.sec_M[pr.pe[b, i], pr.pk[b, i]]
        M /= pr.pn[b]
        c = 1 + N_BEAM_COLUMNS * b
        row[c] = theta
        row[c + 1] = omega
        row[c + 2] = w_mid
        row[c + 3] = M
        row[c + 4] = pr.eps_p_bot[b]
        row[c + 5] = pr.eps_p_top[b]
    pr.scratch[:] = 0.0
    inertia_force(idata, q, v, qdd, pr.scratch, np.zeros((1, 1)), data.dof_free, 0, False, True)
    c = 1 + N_BEAM_COLUMNS * nb
    row[c] = idata.energies[0]
    row[c + 1] = idata.energies[1]
    row[c + 2] = data.energies[0]
    row[c + 3] = pr.plastic_work[0]
    row[c + 4] = ext_work
    if pr.snap_q.shape[0] > k:
        pr.snap_q[k] = q
        ne, nq, nf = data.eps_p_n.shape
        for e in range(ne):
            for j in range(nq):
                m = 0.0
                for f in range(nf):
                    a = abs(data.eps_p_n[e, j, f])
                    if a > m:
                        m = a
                pr.snap_eps_max[k, e, j] = m
                pr.snap_eps_bot[k, e, j] = data.eps_p_n[e, j, 0]
                pr.snap_eps_top[k, e, j] = data.eps_p_n[e, j, nf - 1]
    pr.count[0] = k + 1


def column_names(n_beams):
    names = []
    for i in range(1, n_beams + 1):
        names += [f"theta_{i}", f"omega_{i}", f"w_mid_{i}", f"M_mid_{i}", f"eps_p_bot_{i}", f"eps_p_top_{i}"]
    return names + ["E_kin", "E_grav", "E_elastic", "E_plastic", "E_numerical", "E_total"]
