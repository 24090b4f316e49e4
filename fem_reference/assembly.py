"""The discrete problem: element data, lumped mass, loads, and the band structure
of the free DOFs. Built once per run; the Newton loop only calls `evaluate`."""
from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import reverse_cuthill_mckee

from .api import FEOptions, System
from .corotational import ElementData, internal_force
from .inertia import InertiaData, gauss_legendre_01, inertia_force
from .joints import number_dofs, rigid_initial_state
from .mesh import beam_mesh, curvature_operators, lumped_node_weights
from .section import fibre_layout


class Model:
    """The discrete model of a system at given options: element data, masses, loads, band structure.

    Built once per run. It holds the history (fibre plastic strains, chord angles) and the trial
    buffers every evaluation writes; the free DOFs are numbered by reverse Cuthill-McKee, row i of
    the band being global DOF ``free[i]``.

    Parameters
    ----------
    system : System
        The beams, joints, loads, gravity and initial state.
    options : FEOptions
        Elements per beam, sections, fibres, plasticity, mass formulation, rotary inertia.

    Raises
    ------
    ValueError
        For a system without beams or free DOFs, fewer than one element per beam, an end load
        at an end other than 'tip' or 'root', or a joint problem (``joints``).
    """

    def __init__(self, system: System, options: FEOptions):
        self.system = system
        self.options = options
        ne_b = int(options.elements_per_beam)
        if ne_b < 1:
            raise ValueError("elements_per_beam must be >= 1")
        nb = len(system.beams)
        if nb == 0:
            raise ValueError("the system has no beams")
        self.n_el_beam = ne_b
        node_dofs, fixed, prescribed, ndof, order, roots = number_dofs(system, ne_b)
        self.node_dofs, self.ndof, self.roots, self.order = node_dofs, ndof, roots, order
        self.prescribed = prescribed
        nq = int(options.section_points)
        nf = int(options.fibre_layers)
        ne = nb * ne_b
        self.ne, self.nq, self.nf = ne, nq, nf
        self.elem_dofs = np.zeros((ne, 6), dtype=np.int64)
        self.L0 = np.zeros(ne)
        self.B1 = np.zeros((ne, nq))
        self.B2 = np.zeros((ne, nq))
        self.secw = np.zeros((ne, nq))
        self.sec_x = np.zeros((ne, nq))
        self.elem_beam = np.zeros(ne, dtype=np.int64)
        self.elem_EA = np.zeros(ne)
        self.elem_EI = np.zeros(ne)
        self.elem_E = np.zeros(ne)
        self.elem_H = np.zeros(ne)
        self.elem_sy = np.full(ne, np.inf)
        self.elem_fibres = np.zeros(ne, dtype=np.bool_)
        self.fib_y = np.zeros((ne, nf))
        self.fib_A = np.zeros((ne, nf))
        self.mass = np.zeros(ndof)              # lumped translational mass (diagnostics only)
        self.rot_mass = np.zeros(ndof)          # optional section rotary inertia rho I
        self.elem_mu = np.zeros(ne)
        self.gravity_force = np.zeros(ndof)     # lumped weights (force scale only)
        self.node_x = []
        g = np.asarray(system.gravity, float)
        for b, beam in enumerate(system.beams):
            mesh = beam_mesh(beam.length, ne_b)
            x_nodes = np.asarray(mesh.p[0], float)
            self.node_x.append(x_nodes)
            B1, B2, w, xs, self.xi_sec, self.w_sec = curvature_operators(mesh, nq)
            sl = slice(b * ne_b, (b + 1) * ne_b)
            nd = node_dofs[b]
            self.elem_dofs[sl, :3] = nd[:-1]
            self.elem_dofs[sl, 3:] = nd[1:]
            self.L0[sl] = np.diff(x_nodes)
            self.B1[sl], self.B2[sl], self.secw[sl], self.sec_x[sl] = B1, B2, w, xs
            self.elem_beam[sl] = b
            self.elem_EA[sl] = beam.youngs_modulus * beam.area
            self.elem_EI[sl] = beam.youngs_modulus * beam.second_moment
            self.elem_E[sl] = beam.youngs_modulus
            self.elem_H[sl] = beam.hardening_modulus
            plastic = options.plasticity and beam.yield_stress is not None
            if plastic:
                self.elem_sy[sl] = beam.yield_stress
                self.elem_fibres[sl] = True
            y, A = fibre_layout(beam.width, beam.height, nf)
            self.fib_y[sl], self.fib_A[sl] = y, A
            mu = beam.mass_per_length
            weights = lumped_node_weights(mesh)
            np.add.at(self.mass, nd[:, 0], mu * weights)
            np.add.at(self.mass, nd[:, 1], mu * weights)
            self.elem_mu[sl] = mu
            if options.rotary_inertia:
                np.add.at(self.rot_mass, nd[:, 2], beam.density * beam.second_moment * weights)
            np.add.at(self.gravity_force, nd[:, 0], mu * weights * g[0])
            np.add.at(self.gravity_force, nd[:, 1], mu * weights * g[1])
        self.translation_mass = self.mass.copy()
        rot = np.concatenate([nd[:, 2] for nd in node_dofs])
        self.translation_mass[rot] = 0.0
        self.rotation_dofs = rot
        # end loads as unit patterns scaled by their ramp factor
        self.load_patterns = []
        for load in system.loads:
            if load.end not in ("tip", "root"):
                raise ValueError(f"EndLoad.end must be 'tip' or 'root', got {load.end!r}")
            nd = node_dofs[load.beam][-1 if load.end == "tip" else 0]
            pat = np.zeros(ndof)
            pat[nd[0]] += load.force[0]
            pat[nd[1]] += load.force[1]
            pat[nd[2]] += load.moment
            self.load_patterns.append((load, pat))
        # free DOFs, ordered by reverse Cuthill-McKee for a narrow band
        is_fixed = np.zeros(ndof, dtype=bool)
        is_fixed[list(fixed)] = True
        for dof, _ in prescribed:
            is_fixed[dof] = True
        self.fixed_dofs = np.flatnonzero(is_fixed)
        free = np.flatnonzero(~is_fixed)
        if free.size == 0:
            raise ValueError("no free DOFs")
        local = -np.ones(ndof, dtype=np.int64)
        local[free] = np.arange(free.size)
        rows, cols = [], []
        for a in range(6):
            for b_ in range(6):
                ra, cb = local[self.elem_dofs[:, a]], local[self.elem_dofs[:, b_]]
                ok = (ra >= 0) & (cb >= 0)
                rows.append(ra[ok]); cols.append(cb[ok])
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        graph = coo_matrix((np.ones(rows.size), (rows, cols)), shape=(free.size, free.size)).tocsr()
        perm = reverse_cuthill_mckee(graph, symmetric_mode=True)
        self.free = free[perm]                        # free[i] = global DOF of band row i
        self.dof_free = -np.ones(ndof, dtype=np.int64)
        self.dof_free[self.free] = np.arange(free.size)
        fr = self.dof_free[self.elem_dofs]
        bw = 0
        for a in range(6):
            for b_ in range(6):
                ok = (fr[:, a] >= 0) & (fr[:, b_] >= 0)
                if ok.any():
                    bw = max(bw, int(np.max(np.abs(fr[ok, a] - fr[ok, b_]))))
        self.bw = bw
        self.nfree = free.size
        # initial rigid state and history
        self.q0, self.v0, self.initial_angles = rigid_initial_state(
            system, node_dofs, self.node_x, order, roots, ndof)
        self.beta_ref = np.zeros(ne)
        for b in range(nb):
            self.beta_ref[b * ne_b:(b + 1) * ne_b] = self.initial_angles[b]
        self.eps_p = np.zeros((ne, nq, nf))
        # trial buffers written by every evaluation
        self.eps_p_trial = np.zeros((ne, nq, nf))
        self.sec_eps0 = np.zeros((ne, nq))
        self.sec_kappa = np.zeros((ne, nq))
        self.sec_M = np.zeros((ne, nq))
        self.beta_trial = np.zeros(ne)
        self.f_int = np.zeros(ndof)
        self.band = np.zeros((self.nfree, 2 * bw + 1))
        self.energies = np.zeros(2)
        self._no_band = np.zeros((1, 1))
        # 4 Gauss points integrate the degree-6 products of the cubic field exactly
        xg, wg = gauss_legendre_01(4)
        self.gravity = g
        self.inertia_energies = np.zeros(2)
        lumped = options.mass == "lumped"
        self.idata = InertiaData(self.elem_dofs, self.L0, self.elem_mu, xg, wg, g, self.rot_mass,
                                 self.beta_trial, self.inertia_energies, lumped,
                                 self.translation_mass, self.gravity_force)

    def element_data(self):
        """The arrays the compiled kernel reads, shared by reference with this model.

        Returns
        -------
        ElementData
            The element arrays, history and trial buffers (``corotational.ElementData``).
        """
        return ElementData(self.elem_dofs, self.L0, self.beta_ref, self.B1, self.B2, self.secw,
                           self.elem_EA, self.elem_EI, self.elem_E, self.elem_H, self.elem_sy,
                           self.elem_fibres, self.fib_y, self.fib_A, self.eps_p, self.eps_p_trial,
                           self.sec_eps0, self.sec_kappa, self.sec_M, self.beta_trial,
                           self.dof_free, self.bw, self.energies)

    # ---- loads and prescribed motion -------------------------------------------------
    def external_force(self, t, load_factor=1.0, gravity_factor=1.0):
        """The lumped external force vector: nodal weights and end loads at time `t`.

        Parameters
        ----------
        t : float
            Time (s), for the loads' ramps.
        load_factor : float, optional
            Factor on the end loads.
        gravity_factor : float, optional
            Factor on the lumped nodal weights (0 where gravity comes from the consistent field).

        Returns
        -------
        ndarray, shape (ndof,)
            Forces (N) and moments (N m).
        """
        f = gravity_factor * self.gravity_force
        if self.load_patterns:
            f = f.copy()
            for load, pat in self.load_patterns:
                f += (load_factor * load.factor(t)) * pat
        return f

    def prescribed_motion(self, t):
        """Values, rates and second rates of the prescribed (clamped) rotation DOFs.

        Parameters
        ----------
        t : float
            Time (s).

        Returns
        -------
        list of (int, float, float, float)
            Per clamp: its rotation DOF, angle (rad), rate (rad/s) and acceleration (rad/s^2);
            a clamp without a rotation history holds its beam's initial angle.
        """
        out = []
        for dof, clamp in self.prescribed:
            if clamp.rotation is None:
                b = clamp.beam
                out.append((dof, float(self.initial_angles[b]), 0.0, 0.0))
            else:
                th, dth, ddth = clamp.rotation(t)
                out.append((dof, float(th), float(dth), float(ddth)))
        return out

    # ---- evaluation and commit -----------------------------------------------------
    def evaluate(self, q, scale=1.0, want_tangent=True):
        """Internal force at q (into self.f_int) and scale * K into self.band (zeroed first).

        Also writes the trial history (plastic strains, chord angles) and the section buffers.

        Parameters
        ----------
        q : ndarray, shape (ndof,)
            Node positions (m) and tangent angles (rad).
        scale : float, optional
            Factor on the tangent stiffness added into the band.
        want_tangent : bool, optional
            Assemble the tangent too.

        Returns
        -------
        ndarray, shape (ndof,)
            ``self.f_int``, the internal force (N, N m).
        """
        band = self.band if want_tangent else self._no_band
        if want_tangent:
            band[:] = 0.0
        internal_force(self.element_data(), q, self.f_int, band, scale, want_tangent)
        return self.f_int

    def inertia(self, q, v, qdd, f, band=None, want_energy=False):
        """Add inertia minus gravity into f, and M into band if given; needs evaluate(q) first.

        It reads that evaluation's chord angles.

        Parameters
        ----------
        q, v, qdd : ndarray, shape (ndof,)
            Positions (m, rad), rates and accelerations.
        f : ndarray, shape (ndof,)
            Added into (N, N m).
        band : ndarray, optional
            The free DOFs' band, M added into it; None for none.
        want_energy : bool, optional
            Also write the kinetic energy and gravity potential into ``self.inertia_energies``.
        """
        want = band is not None
        inertia_force(self.idata, q, v, qdd, f, band if want else self._no_band, self.dof_free,
                      self.bw, want, want_energy)

    def gravity_load(self, q):
        """Consistent gravity forces and moments at q (after evaluate(q)).

        Parameters
        ----------
        q : ndarray, shape (ndof,)
            Positions (m, rad).

        Returns
        -------
        ndarray, shape (ndof,)
            The gravity load of the element's interpolated field (N, N m).
        """
        f = np.zeros(self.ndof)
        z = np.zeros(self.ndof)
        self.inertia(q, z, z, f)
        return -f

    def energies_at(self, q, v):
        """The kinetic energy and gravity potential at q, v; needs evaluate(q) first.

        Parameters
        ----------
        q, v : ndarray, shape (ndof,)
            Positions (m, rad) and rates (m/s, rad/s).

        Returns
        -------
        kinetic : float
            Kinetic energy (J).
        potential : float
            Gravity potential -int mu g . r dx (J).
        """
        f = np.zeros(self.ndof)
        z = np.zeros(self.ndof)
        self.inertia(q, v, z, f, want_energy=True)
        return float(self.inertia_energies[0]), float(self.inertia_energies[1])

    def commit(self):
        """Accept the last evaluated state as the new history."""
        self.eps_p[:] = self.eps_p_trial
        self.beta_ref[:] = self.beta_trial

    def dense_mass(self, q):
        """Full consistent mass matrix over all DOFs at q (tests and small studies only).

        Parameters
        ----------
        q : ndarray, shape (ndof,)
            Positions (m, rad).

        Returns
        -------
        ndarray, shape (ndof, ndof)
            M (kg, kg m, kg m^2).
        """
        self.evaluate(q, want_tangent=False)
        band = np.zeros((self.ndof, 2 * self.ndof - 1))
        z = np.zeros(self.ndof)
        inertia_force(self.idata, q, z, z, np.zeros(self.ndof), band,
                      np.arange(self.ndof, dtype=np.int64), self.ndof - 1, True, False)
        M = np.zeros((self.ndof, self.ndof))
        for i in range(self.ndof):
            for j in range(self.ndof):
                M[i, j] = band[i, j - i + self.ndof - 1]
        return M

    def dense_tangent(self, q):
        """Full tangent over all DOFs (tests and small studies only).

        Parameters
        ----------
        q : ndarray, shape (ndof,)
            Positions (m, rad).

        Returns
        -------
        f : ndarray, shape (ndof,)
            The internal force (N, N m).
        K : ndarray, shape (ndof, ndof)
            Its tangent stiffness.
        """
        saved = (self.dof_free, self.bw, self.band)
        self.dof_free = np.arange(self.ndof, dtype=np.int64)
        self.bw = self.ndof - 1
        self.band = np.zeros((self.ndof, 2 * self.bw + 1))
        try:
            f = self.evaluate(q).copy()
            K = np.zeros((self.ndof, self.ndof))
            for i in range(self.ndof):
                for j in range(self.ndof):
                    K[i, j] = self.band[i, j - i + self.bw]
        finally:
            self.dof_free, self.bw, self.band = saved
        return f, K
