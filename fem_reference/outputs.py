"""The quantities of MODEL.md section 4, read off the discrete state in compiled code.

theta: chord angle tip - root, tracked from the last accepted value so it is
continuous over any number of turns; omega from the nodal velocities,
(d x d_dot)/|d|^2 with d = tip - root (no differencing). At each probe position
(x = l/2 always, others on request): w, the deflection of that material point from
the chord along the chord turned +90 degrees, from the element's own cubic field;
M = int sigma y dA there, averaged over the sections that sit there (the two
element ends at a node), or interpolated between the neighbouring sections; probe
fibres at (x, -h/2) and (x, +h/2) run the same return map on the strain there and
add no force.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .inertia import inertia_force
from .material import return_map

ProbeData = namedtuple("ProbeData", [
    "chord_ref", "root", "tip", "pe", "pk", "pw", "half", "E", "H", "sy", "plastic",
    "eps_p_bot", "eps_p_top", "plastic_work", "w_elem", "w_xi",
    # output buffers
    "rows", "snap_q", "snap_eps_max", "snap_eps_top", "snap_eps_bot", "count", "scratch"])
ProbeData.__doc__ = """What the output recorder tracks and the buffers it fills (`make_probe_data`).

Parameters
----------
chord_ref : ndarray, shape (nb,)
    Each beam's chord angle, tracked from its last accepted value (rad).
root, tip : ndarray of int64, shape (nb, 2)
    The translation DOFs of each beam's root and tip nodes.
pe, pk : ndarray of int64, shape (nb, P, 2)
    Element and section of the two entries that give each probe's section state.
pw : ndarray, shape (nb, P, 2)
    Their weights (`probe_sections`).
half : ndarray, shape (nb,)
    Half of each beam's section height (m).
E, H, sy : ndarray, shape (nb,)
    Young's modulus, hardening modulus and yield stress of each beam (Pa; inf where elastic).
plastic : ndarray of bool, shape (nb,)
    Whether each beam's fibres are plastic.
eps_p_bot, eps_p_top : ndarray, shape (nb, P)
    The plastic strains of the probe fibres at y = -h/2 and +h/2.
plastic_work : ndarray, shape (1,)
    Plastic work done so far (J).
w_elem : ndarray of int64, shape (nb, P)
    The element holding each probe's material point.
w_xi : ndarray, shape (nb, P)
    Its local coordinate in [0, 1] (`probe_element`).
rows : ndarray, shape (n_out, 1 + (4 + 4 P) nb + 5)
    The recorded rows (`record_outputs`).
snap_q : ndarray, shape (n_snap, ndof)
    The state at each recorded row, when snapshots are kept (else n_snap = 0).
snap_eps_max, snap_eps_top, snap_eps_bot : ndarray, shape (n_snap, ne, nq)
    Each section's largest |eps_p| over its fibres, and its top and bottom fibres' eps_p.
count : ndarray of int64, shape (1,)
    The rows recorded so far.
scratch : ndarray, shape (ndof,)
    Work array.
"""


def beam_columns(n_probes):
    """The number of columns per beam: theta, omega, four per probe, then the tip's global x, y.

    Parameters
    ----------
    n_probes : int
        The number of probes.

    Returns
    -------
    int
        4 + 4 n_probes.
    """
    return 4 + 4 * n_probes


def probe_sections(model, b, x):
    """Two (element, section, weight) entries giving the section state at material x of beam b.

    The sections sitting at x (averaged when x is a node between two elements), else linear
    interpolation between the neighbouring sections of x's element.

    Parameters
    ----------
    model : Model
        The discrete model (``assembly.Model``).
    b : int
        The beam's index.
    x : float
        The material coordinate (m).

    Returns
    -------
    list of (int, int, float)
        Two entries of global element index, section index and weight; the weights sum to 1.
    """
    ne = model.n_el_beam
    sl = slice(b * ne, (b + 1) * ne)
    xs = model.sec_x[sl]
    length = model.system.beams[b].length
    hits = np.argwhere(np.abs(xs - x) <= 1e-9 * length)
    if hits.size:
        hits = hits[:2]
        w = 1.0 / len(hits)
        out = [(b * ne + int(e), int(k), w) for e, k in hits]
        return out + [(out[0][0], out[0][1], 0.0)] * (2 - len(out))
    x_nodes = model.node_x[b]
    e = int(np.clip(np.searchsorted(x_nodes, x) - 1, 0, ne - 1))
    k = int(np.clip(np.searchsorted(xs[e], x) - 1, 0, model.nq - 2))
    s = (x - xs[e, k]) / (xs[e, k + 1] - xs[e, k])
    return [(b * ne + e, k, 1.0 - s), (b * ne + e, k + 1, s)]


def probe_element(model, b, x):
    """The element holding material point x of beam b, and x's local coordinate in it.

    Parameters
    ----------
    model : Model
        The discrete model.
    b : int
        The beam's index.
    x : float
        The material coordinate (m).

    Returns
    -------
    element : int
        The global element index.
    xi : float
        The local coordinate, in [0, 1].
    """
    x_nodes = model.node_x[b]
    e = int(np.clip(np.searchsorted(x_nodes, x) - 1, 0, model.n_el_beam - 1))
    xi = (x - x_nodes[e]) / (x_nodes[e + 1] - x_nodes[e])
    return b * model.n_el_beam + e, xi


def normalise_probes(probes):
    """Sorted unique fractions of the beam length, always including 0.5.

    Parameters
    ----------
    probes : iterable of float
        Probe positions as fractions of the beam length.

    Returns
    -------
    tuple of float
        The positions, 0.5 among them, sorted, each once.

    Raises
    ------
    ValueError
        For a position outside [0, 1].
    """
    probes = tuple(sorted(set((0.5,) + tuple(float(p) for p in probes))))
    for p in probes:
        if not 0.0 <= p <= 1.0:
            raise ValueError(f"probe position {p} must lie in [0, 1] (a fraction of the beam length)")
    return probes


def make_probe_data(model, n_out, keep_snapshots, probes=(0.5,)):
    """The output recorder's data and buffers for a run of at most `n_out` rows.

    Parameters
    ----------
    model : Model
        The discrete model.
    n_out : int
        The rows the buffers hold.
    keep_snapshots : bool
        Also keep the state and section plastic strains at every row.
    probes : sequence of float, optional
        Probe positions as fractions of the beam length (`normalise_probes`).

    Returns
    -------
    ProbeData
        The probes located, the buffers zeroed, the chord angles at their initial values.
    """
    nb = len(model.system.beams)
    P = len(probes)
    pe = np.zeros((nb, P, 2), dtype=np.int64)
    pk = np.zeros((nb, P, 2), dtype=np.int64)
    pw = np.zeros((nb, P, 2))
    w_elem = np.zeros((nb, P), dtype=np.int64)
    w_xi = np.zeros((nb, P))
    for b, beam in enumerate(model.system.beams):
        for j, p in enumerate(probes):
            for i, (e, k, w) in enumerate(probe_sections(model, b, p * beam.length)):
                pe[b, j, i], pk[b, j, i], pw[b, j, i] = e, k, w
            w_elem[b, j], w_xi[b, j] = probe_element(model, b, p * beam.length)
    beams = model.system.beams
    ns = n_out if keep_snapshots else 0
    return ProbeData(
        chord_ref=np.array(model.initial_angles, float),
        root=np.array([model.node_dofs[b][0, :2] for b in range(nb)], dtype=np.int64),
        tip=np.array([model.node_dofs[b][-1, :2] for b in range(nb)], dtype=np.int64),
        pe=pe, pk=pk, pw=pw,
        half=np.array([0.5 * bm.height for bm in beams]),
        E=np.array([bm.youngs_modulus for bm in beams]),
        H=np.array([bm.hardening_modulus for bm in beams]),
        sy=np.array([bm.yield_stress if bm.yield_stress is not None else np.inf for bm in beams]),
        plastic=np.array([bool(model.elem_fibres[b * model.n_el_beam]) for b in range(nb)]),
        eps_p_bot=np.zeros((nb, P)), eps_p_top=np.zeros((nb, P)), plastic_work=np.zeros(1),
        w_elem=w_elem, w_xi=w_xi,
        rows=np.zeros((n_out, 1 + beam_columns(P) * nb + 5)),
        snap_q=np.zeros((ns, model.ndof)),
        snap_eps_max=np.zeros((ns, model.ne, model.nq)),
        snap_eps_top=np.zeros((ns, model.ne, model.nq)),
        snap_eps_bot=np.zeros((ns, model.ne, model.nq)),
        count=np.zeros(1, dtype=np.int64),
        scratch=np.zeros(model.ndof))


@njit(cache=True)
def update_probes(pr, q, sec_eps0, sec_kappa):
    """Once per accepted step: chord tracking and the probe fibres' return map."""
    nb, P = pr.eps_p_bot.shape
    for b in range(nb):
        dx = q[pr.tip[b, 0]] - q[pr.root[b, 0]]
        dy = q[pr.tip[b, 1]] - q[pr.root[b, 1]]
        a = math.atan2(dy, dx) - pr.chord_ref[b]
        pr.chord_ref[b] += a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))
        if pr.plastic[b]:
            for j in range(P):
                eps0 = 0.0
                kap = 0.0
                for i in range(2):
                    w = pr.pw[b, j, i]
                    eps0 += w * sec_eps0[pr.pe[b, j, i], pr.pk[b, j, i]]
                    kap += w * sec_kappa[pr.pe[b, j, i], pr.pk[b, j, i]]
                h2 = pr.half[b]
                _, pr.eps_p_bot[b, j], _ = return_map(eps0 + h2 * kap, pr.eps_p_bot[b, j], pr.E[b],
                                                      pr.H[b], pr.sy[b])
                _, pr.eps_p_top[b, j], _ = return_map(eps0 - h2 * kap, pr.eps_p_top[b, j], pr.E[b],
                                                      pr.H[b], pr.sy[b])


@njit(cache=True)
def record_outputs(pdata, q, v, qdd, t, ext_work):
    """Appends one row: t, per beam (theta, omega, per probe w, M, eps_p_bot, eps_p_top, then the
    tip's x, y), then E_kin, V_grav (absolute, -int mu g.r), E_elastic, E_plastic, W_ext; and the
    snapshot of this state if snapshots are kept."""
    data, idata, pr = pdata
    k = pr.count[0]
    if k >= pr.rows.shape[0]:
        return
    row = pr.rows[k]
    row[0] = t
    nb, P = pr.eps_p_bot.shape
    ncol = 4 + 4 * P
    for b in range(nb):
        x0, y0 = q[pr.root[b, 0]], q[pr.root[b, 1]]
        dx = q[pr.tip[b, 0]] - x0
        dy = q[pr.tip[b, 1]] - y0
        dvx = v[pr.tip[b, 0]] - v[pr.root[b, 0]]
        dvy = v[pr.tip[b, 1]] - v[pr.root[b, 1]]
        theta = pr.chord_ref[b]
        c = 1 + ncol * b
        row[c] = theta
        row[c + 1] = (dx * dvy - dy * dvx) / (dx * dx + dy * dy)
        for j in range(P):
            # the material point from its element's cubic field in that element's chord frame
            e = pr.w_elem[b, j]
            xi = pr.w_xi[b, j]
            d = data.elem_dofs[e]
            beta = data.beta_out[e]
            L = data.L0[e]
            th1 = q[d[2]] - beta
            th2 = q[d[5]] - beta
            wl = L * ((xi - 2 * xi * xi + xi ** 3) * th1 + (xi ** 3 - xi * xi) * th2)
            rx = q[d[0]] + xi * (q[d[3]] - q[d[0]]) - wl * math.sin(beta)
            ry = q[d[1]] + xi * (q[d[4]] - q[d[1]]) + wl * math.cos(beta)
            M = 0.0
            for i in range(2):
                M += pr.pw[b, j, i] * data.sec_M[pr.pe[b, j, i], pr.pk[b, j, i]]
            cj = c + 2 + 4 * j
            row[cj] = -(rx - x0) * math.sin(theta) + (ry - y0) * math.cos(theta)
            row[cj + 1] = M
            row[cj + 2] = pr.eps_p_bot[b, j]
            row[cj + 3] = pr.eps_p_top[b, j]
        row[c + ncol - 2] = q[pr.tip[b, 0]]
        row[c + ncol - 1] = q[pr.tip[b, 1]]
    pr.scratch[:] = 0.0
    inertia_force(idata, q, v, qdd, pr.scratch, np.zeros((1, 1)), data.dof_free, 0, False, True)
    c = 1 + ncol * nb
    row[c] = idata.energies[0]
    row[c + 1] = idata.energies[1]
    row[c + 2] = data.energies[0]
    row[c + 3] = pr.plastic_work[0]
    row[c + 4] = ext_work
    if pr.snap_q.shape[0] > k:
        for i in range(q.shape[0]):
            pr.snap_q[k, i] = q[i]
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


def column_names(n_beams, probes=(0.5,)):
    """The MODEL.md section 4 column names of a run.

    An extra probe at fraction x adds w_at_x_i, M_at_x_i, eps_p_bot_at_x_i and eps_p_top_at_x_i
    (the modal model's naming); x_tip_i, y_tip_i are the global position of beam i's second end.

    Parameters
    ----------
    n_beams : int
        The number of beams.
    probes : sequence of float, optional
        Probe positions as fractions of the beam length.

    Returns
    -------
    list of str
        Every beam's columns in the order of the recorded rows, then the energies.
    """
    names = []
    for i in range(1, n_beams + 1):
        names += [f"theta_{i}", f"omega_{i}"]
        for x in probes:
            if x == 0.5:
                names += [f"w_mid_{i}", f"M_mid_{i}", f"eps_p_bot_{i}", f"eps_p_top_{i}"]
            else:
                tag = f"at_{x:g}"
                names += [f"w_{tag}_{i}", f"M_{tag}_{i}", f"eps_p_bot_{tag}_{i}", f"eps_p_top_{tag}_{i}"]
        names += [f"x_tip_{i}", f"y_tip_{i}"]
    return names + ["E_kin", "E_grav", "E_elastic", "E_plastic", "E_numerical", "E_total"]
