"""The quantities of MODEL.md section 4, read off the discrete state.

theta: chord angle tip - root, unwrapped by tracking it from the last accepted
value; omega from nodal velocities; w_mid: deflection of the material point
x = l/2 from the chord; M_mid = int sigma y dA at x = l/2 (elastic M = -E I u2'');
probe fibres at (l/2, -h/2) and (l/2, +h/2) run the same return map on the
strain there and add no force.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .material import return_map


ProbeData = namedtuple("ProbeData", ["chord_ref", "root", "tip", "pe", "pk", "pn", "half", "E", "H",
                                     "sy", "plastic", "eps_p_bot", "eps_p_top", "plastic_work"])


def wrap(a):
    return a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))


class MidspanProbes:
    def __init__(self, model):
        self.model = model
        nb = len(model.system.beams)
        self.sections = []
        self.w_element = []
        for b, beam in enumerate(model.system.beams):
            sl = slice(b * model.n_el_beam, (b + 1) * model.n_el_beam)
            xs = model.sec_x[sl]
            tol = 1e-9 * beam.length
            hits = np.argwhere(np.abs(xs - 0.5 * beam.length) <= tol)
            if hits.size == 0:
                raise ValueError(
                    "no section sits at x = l/2: use an even number of elements per beam "
                    "(or an odd section_points with an odd element count)")
            self.sections.append([(b * model.n_el_beam + int(e), int(k)) for e, k in hits])
            x_nodes = model.node_x[b]
            e_loc = int(np.clip(np.searchsorted(x_nodes, 0.5 * beam.length) - 1, 0, model.n_el_beam - 1))
            xi = (0.5 * beam.length - x_nodes[e_loc]) / (x_nodes[e_loc + 1] - x_nodes[e_loc])
            self.w_element.append((b * model.n_el_beam + e_loc, xi))
        self.chord_ref = np.array(model.initial_angles, float)
        self.eps_p_bot = np.zeros(nb)
        self.eps_p_top = np.zeros(nb)
        self._arrays()

    def chord(self, q, v, b):
        nd = self.model.node_dofs[b]
        r0, r1 = q[nd[0, :2]], q[nd[-1, :2]]
        d = r1 - r0
        dv = v[nd[-1, :2]] - v[nd[0, :2]]
        theta = self.chord_ref[b] + wrap(math.atan2(d[1], d[0]) - self.chord_ref[b])  # = chord_ref after update
        omega = (d[0] * dv[1] - d[1] * dv[0]) / (d @ d)
        return theta, omega, r0, d

    def midspan_deflection(self, q, b, r0, chord_angle):
        m = self.model
        e, xi = self.w_element[b]
        dofs = m.elem_dofs[e]
        p1, p2 = q[dofs[:2]], q[dofs[3:5]]
        beta = m.beta_trial[e]
        th1, th2 = q[dofs[2]] - beta, q[dofs[5]] - beta
        L = m.L0[e]
        w_loc = L * ((xi - 2 * xi ** 2 + xi ** 3) * th1 + (xi ** 3 - xi ** 2) * th2)
        n_e = np.array([-math.sin(beta), math.cos(beta)])
        r = p1 + xi * (p2 - p1) + w_loc * n_e
        n_c = np.array([-math.sin(chord_angle), math.cos(chord_angle)])
        return float((r - r0) @ n_c)

    def section_state(self, b):
        m = self.model
        secs = self.sections[b]
        eps0 = np.mean([m.sec_eps0[e, k] for e, k in secs])
        kap = np.mean([m.sec_kappa[e, k] for e, k in secs])
        M = np.mean([m.sec_M[e, k] for e, k in secs])
        return eps0, kap, M

    def _arrays(self):
        m = self.model
        nb = len(m.system.beams)
        self._root = np.array([m.node_dofs[b][0, :2] for b in range(nb)], dtype=np.int64)
        self._tip = np.array([m.node_dofs[b][-1, :2] for b in range(nb)], dtype=np.int64)
        self._pe = np.zeros((nb, 2), dtype=np.int64)
        self._pk = np.zeros((nb, 2), dtype=np.int64)
        self._pn = np.zeros(nb, dtype=np.int64)
        for b, secs in enumerate(self.sections):
            secs = secs[:2]
            self._pn[b] = len(secs)
            for i, (e, k) in enumerate(secs):
                self._pe[b, i], self._pk[b, i] = e, k
        beams = m.system.beams
        self._half = np.array([0.5 * bm.height for bm in beams])
        self._E = np.array([bm.youngs_modulus for bm in beams])
        self._H = np.array([bm.hardening_modulus for bm in beams])
        self._sy = np.array([bm.yield_stress if bm.yield_stress is not None else np.inf for bm in beams])
        self._plastic = np.array([bool(m.elem_fibres[b * m.n_el_beam]) for b in range(nb)])
        self.plastic_work = np.zeros(1)
        self.data = ProbeData(self.chord_ref, self._root, self._tip, self._pe, self._pk, self._pn,
                              self._half, self._E, self._H, self._sy, self._plastic,
                              self.eps_p_bot, self.eps_p_top, self.plastic_work)

    def update(self, q):
        """Once per accepted step: chord tracking and the probe fibres' return map."""
        update_probes(self.data, q, self.model.sec_eps0, self.model.sec_kappa)

    def read(self, q, v, qdd=None):
        """Per-beam (theta, omega, w_mid, M_mid, eps_p_bot, eps_p_top) after update(q).
        Also sets self.moment_section (pointwise resultant of the midspan sections) and
        self.moment_recovered (nodal equilibrium recovery, needs qdd)."""
        m = self.model
        out = []
        self.moment_section = []
        self.moment_recovered = []
        for b in range(len(m.system.beams)):
            theta, omega, r0, _ = self.chord(q, v, b)
            w = self.midspan_deflection(q, b, r0, theta)
            _, _, M = self.section_state(b)
            self.moment_section.append(M)
            Mr = self.recovered_moment(q, v, qdd, b) if qdd is not None else np.nan
            self.moment_recovered.append(Mr)
            out.append((theta, omega, w, M, self.eps_p_bot[b], self.eps_p_top[b]))
        return out

    def recovered_moment(self, q, v, qdd, b):
        vals = []
        for e, k in self.sections[b]:
            if k == 0:
                vals.append(element_end_moments(self.model, e, q, v, qdd)[0])
            elif k == self.model.nq - 1:
                vals.append(element_end_moments(self.model, e, q, v, qdd)[1])
        return float(np.mean(vals)) if vals else np.nan

    def accept(self, q, v):
        self.update(q)
        return self.read(q, v)


@njit(cache=True)
def update_probes(pr, q, sec_eps0, sec_kappa):
    chord_ref, root, tip, pe, pk, pn = pr.chord_ref, pr.root, pr.tip, pr.pe, pr.pk, pr.pn
    half, E, H, sy, plastic = pr.half, pr.E, pr.H, pr.sy, pr.plastic
    eps_p_bot, eps_p_top = pr.eps_p_bot, pr.eps_p_top
    for b in range(chord_ref.size):
        dx = q[tip[b, 0]] - q[root[b, 0]]
        dy = q[tip[b, 1]] - q[root[b, 1]]
        a = math.atan2(dy, dx) - chord_ref[b]
        chord_ref[b] += a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))
        if plastic[b]:
            eps0 = 0.0
            kap = 0.0
            for i in range(pn[b]):
                eps0 += sec_eps0[pe[b, i], pk[b, i]]
                kap += sec_kappa[pe[b, i], pk[b, i]]
            eps0 /= pn[b]
            kap /= pn[b]
            _, eps_p_bot[b], _ = return_map(eps0 + half[b] * kap, eps_p_bot[b], E[b], H[b], sy[b])
            _, eps_p_top[b], _ = return_map(eps0 - half[b] * kap, eps_p_top[b], E[b], H[b], sy[b])


def column_names(n_beams):
    names = []
    for i in range(1, n_beams + 1):
        names += [f"theta_{i}", f"omega_{i}", f"w_mid_{i}", f"M_mid_{i}", f"eps_p_bot_{i}", f"eps_p_top_{i}"]
    return names + ["E_kin", "E_grav", "E_elastic", "E_plastic", "E_numerical", "E_total"]


def element_end_moments(model, e, q, v, qdd):
    """Section moments int sigma y dA at both ends of element e, recovered from the
    element's own equilibrium: the end moment conjugate to a nodal rotation is the
    element's internal plus inertia-minus-gravity force at that rotation DOF (virtual
    work with delta theta_i alone moves only the element's transverse field). For the
    cubic element this nodal recovery is far more accurate than the pointwise
    resultant of the end section (exact at the nodes in linear statics)."""
    from .corotational import internal_force
    from .inertia import InertiaData, inertia_force
    m = model
    sl = slice(e, e + 1)
    dofs = m.elem_dofs[sl]
    f = np.zeros(m.ndof)
    nq, nf = m.nq, m.nf
    trial = np.zeros((1, nq, nf))
    s0, s1, s2 = np.zeros((1, nq)), np.zeros((1, nq)), np.zeros((1, nq))
    beta = np.zeros(1)
    energies = np.zeros(2)
    internal_force(q, dofs, m.L0[sl], m.beta_ref[sl], m.B1[sl], m.B2[sl], m.secw[sl],
                   m.elem_EA[sl], m.elem_EI[sl], m.elem_E[sl], m.elem_H[sl], m.elem_sy[sl],
                   m.elem_fibres[sl], m.fib_y[sl], m.fib_A[sl], m.eps_p[sl], trial, s0, s1, s2,
                   beta, f, np.zeros((1, 1)), m.dof_free, 0, 0.0, False, energies)
    idata = InertiaData(dofs, m.L0[sl], m.elem_mu[sl], m.idata.xi, m.idata.wq, m.gravity,
                        np.zeros(0), beta, np.zeros(2))
    inertia_force(idata, q, v, qdd, f, np.zeros((1, 1)), m.dof_free, 0, False, False)
    # Mk(0) = -f[theta1], Mk(L) = f[theta2]; int sigma y dA = -Mk
    return f[dofs[0, 2]], -f[dofs[0, 5]]
