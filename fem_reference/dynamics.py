"""simulate(): generalised-alpha with Newton, step cuts, outputs and energies."""
from __future__ import annotations

import math
import time

import numpy as np

from .api import FEOptions, FEResult, System
from .assembly import Model
from .banded import band_solve
from .problem import beam_residual
from .integrator import AlphaParameters, State, newton_step
from .outputs import MidspanProbes, column_names


class BeamProblem:
    """Loads, prescribed motion and the compiled residual of the beam model."""

    def __init__(self, model: Model):
        self.model = model
        self.free = model.free
        self.pdata = (model.element_data(), model.idata)
        self._t_ext = None
        self._f_ext = None
        # force scale for the residual test: the weight of the heaviest node, or the loads
        scale = float(np.max(np.abs(model.gravity_force)))
        for _, pat in model.load_patterns:
            scale = max(scale, float(np.max(np.abs(pat))))
        self.scale = scale if scale > 0 else 1.0

    def f_ext(self, t):
        """Nodal end loads at t (gravity is in the residual, consistent with the element)."""
        if t != self._t_ext:
            self._f_ext = self.model.external_force(t, gravity_factor=0.0)
            self._t_ext = t
        return self._f_ext

    def impose(self, t, q, v, qdd):
        for dof, th, dth, ddth in self.model.prescribed_motion(t):
            q[dof], v[dof], qdd[dof] = th, dth, ddth

    def full_residual(self, q, v, qdd, t):
        f = np.zeros_like(q)
        beam_residual(self.pdata, q, v, qdd, 0.0, f, self.model.band)
        return f - self.f_ext(t)


def initial_acceleration(problem, q, v, t):
    """a0 = M^-1 (F_ext - F_int - velocity terms) at t = 0 (free DOFs; prescribed from their history)."""
    m = problem.model
    qdd = np.zeros_like(q)
    problem.impose(t, q, v, qdd)
    f = np.zeros_like(q)
    m.band[:] = 0.0
    beam_residual(problem.pdata, q, v, qdd, 0.0, f, m.band)
    rhs = (problem.f_ext(t) - f)[problem.free]
    if not band_solve(m.band, m.bw, rhs):
        raise ValueError("singular mass matrix")
    qdd[problem.free] = rhs
    return qdd


def simulate(system: System, duration: float, output_interval: float, options: FEOptions = None,
             progress=None, raise_on_failure: bool = False) -> FEResult:
    options = options or FEOptions()
    wall0 = time.perf_counter()
    model = Model(system, options)
    problem = BeamProblem(model)
    params = AlphaParameters.from_rho_inf(options.rho_inf)
    probes = MidspanProbes(model)
    nb = len(system.beams)
    dt = float(options.dt)
    n_steps = max(1, int(round(duration / dt)))
    stride = max(1, int(round(output_interval / dt)))
    length_scale = max(b.length for b in system.beams)
    increment_tol = options.newton_dtol * length_scale

    q0, v0 = model.q0.copy(), model.v0.copy()
    qdd0 = initial_acceleration(problem, q0, v0, 0.0)
    state = State(0.0, q0.copy(), v0.copy(), qdd0, qdd0.copy())
    # the initial evaluation fills the section buffers for the t = 0 outputs
    model.evaluate(state.q, want_tangent=False)
    V0 = model.energies_at(state.q, state.v)[1]

    names = column_names(nb)
    rows, times = [], []
    snaps = {"t": [], "points": [], "eps_p_sections": [], "eps_p_top_fibre": [], "eps_p_bot_fibre": []}
    loaded = [(load, pat) for load, pat in model.load_patterns]
    prescribed_dofs = [dof for dof, _ in model.prescribed]
    E_plastic = 0.0
    W_ext = 0.0
    E_mech0 = None

    def record(state, per_beam):
        nonlocal E_mech0
        e_el = float(model.energies[0])
        Ek, V = model.energies_at(state.q, state.v)
        Eg = V - V0
        Ee = e_el
        Em = Ek + Eg + Ee + E_plastic
        if E_mech0 is None:
            E_mech0 = Em
        E_num = E_mech0 + W_ext - Em
        row = []
        for vals in per_beam:
            row.extend(vals)
        row += [Ek, Eg, Ee, E_plastic, E_num, Em + E_num]
        rows.append(row)
        times.append(state.t)
        if options.keep_snapshots:
            snaps["t"].append(state.t)
            snaps["points"].append(np.stack([state.q[nd[:, :2]] for nd in model.node_dofs]))
            snaps["eps_p_sections"].append(np.max(np.abs(model.eps_p), axis=2))
            snaps["eps_p_top_fibre"].append(model.eps_p[:, :, -1].copy())
            snaps["eps_p_bot_fibre"].append(model.eps_p[:, :, 0].copy())

    def ext_power_terms(state):
        """Generalised forces of end loads and clamp reactions, for trapezoidal work sums."""
        vals = []
        for load, pat in loaded:
            vals.append(load.factor(state.t) * pat)
        if prescribed_dofs:
            R = problem.full_residual(state.q, state.v, state.qdd, state.t)
            pr = np.zeros_like(state.q)
            pr[prescribed_dofs] = R[prescribed_dofs]
            vals.append(pr)
        return sum(vals) if vals else None

    record(state, probes.accept(state.q, state.v))
    F_prev = ext_power_terms(state)
    stats = {"steps": 0, "newton_iterations": 0, "step_cuts": 0, "max_newton_in_step": 0,
             "rejected_steps": 0}
    status, t_fail = "ok", None
    last_progress = wall0
    min_h = dt / 2.0 ** options.max_step_cuts
    am, af, gam, bet = params.alpha_m, params.alpha_f, params.gamma, params.beta
    res_tol = options.newton_atol + options.newton_rtol * problem.scale
    presc_dofs = np.array(prescribed_dofs, dtype=np.int64)
    presc = np.zeros((3, len(prescribed_dofs)))
    has_loads = bool(loaded)
    f_ext_const = problem.f_ext(0.0).copy()
    work = [np.zeros(model.ndof) for _ in range(5)]
    rhs = np.zeros(model.nfree)
    try:
        for n in range(n_steps):
            t_target = (n + 1) * dt
            h = t_target - state.t
            while state.t < t_target - 1e-12 * dt:
                h = min(h, t_target - state.t)
                t1 = state.t + h
                f_ext = problem.f_ext(t1) if has_loads else f_ext_const
                for k, (dof, th, dth, ddth) in enumerate(model.prescribed_motion(t1)):
                    presc[:, k] = th, dth, ddth
                q1, v1, qdd1, a1, f_int = work
                code, its, rnorm = newton_step(
                    beam_residual, problem.pdata, model.free, state.q, state.v, state.qdd,
                    state.a, h, am, af, gam, bet, f_ext, presc_dofs, presc[0], presc[1], presc[2],
                    res_tol, increment_tol, options.max_newton, q1, v1, qdd1, a1, f_int,
                    model.band, model.bw, rhs)
                stats["newton_iterations"] += its
                if code != 1:
                    stats["rejected_steps"] += 1
                    if h / 2.0 < min_h * (1 - 1e-9):
                        raise RuntimeError(
                            f"Newton failed at t = {state.t:.6g} s after {options.max_step_cuts} step cuts "
                            f"(last residual {rnorm:.3e}, step {h:.3e} s)")
                    h /= 2.0
                    stats["step_cuts"] += 1
                    continue
                stats["steps"] += 1
                if its > stats["max_newton_in_step"]:
                    stats["max_newton_in_step"] = its
                new = State(t1, q1.copy(), v1.copy(), qdd1.copy(), a1.copy())
                model.commit()
                E_plastic += float(model.energies[1])
                if has_loads or prescribed_dofs:
                    F_new = ext_power_terms(new)
                    W_ext += 0.5 * float((F_prev + F_new) @ (new.q - state.q))
                    F_prev = F_new
                probes.update(new.q)
                state = new
                h = t_target - state.t
            if (n + 1) % stride == 0 or n == n_steps - 1:
                record(state, probes.read(state.q, state.v))
            if progress is not None:
                now = time.perf_counter()
                if now - last_progress > 0.25:
                    progress(state.t, n_steps * dt)
                    last_progress = now
    except (RuntimeError, FloatingPointError, ValueError, ZeroDivisionError) as exc:
        status, t_fail = f"failed at t = {state.t:.6g} s: {exc}", state.t
    if progress is not None:
        progress(state.t, n_steps * dt)
    wall = time.perf_counter() - wall0
    data = np.array(rows, dtype=float)
    series = {name: data[:, j] for j, name in enumerate(names)}
    stats["wall_time"] = wall
    stats["simulated_time"] = state.t
    stats["wall_per_simulated_second"] = wall / state.t if state.t > 0 else float("nan")
    stats["newton_per_step"] = stats["newton_iterations"] / max(stats["steps"], 1)
    metadata = describe(model, options, params)
    snapshots = None
    if options.keep_snapshots:
        snapshots = {k: np.asarray(v) for k, v in snaps.items()}
        snapshots["cells"] = [np.column_stack((np.arange(model.n_el_beam), np.arange(1, model.n_el_beam + 1)))
                              for _ in range(nb)]
        snapshots["section_x"] = model.sec_x.copy()
        snapshots["element_beam"] = model.elem_beam.copy()
    result = FEResult(t=np.asarray(times), series=series, stats=stats, status=status, t_fail=t_fail,
                      metadata=metadata, snapshots=snapshots, extra={"W_ext": W_ext})
    if status != "ok" and raise_on_failure:
        from .api import SimulationError
        raise SimulationError(status, result)
    return result


def describe(model, options, params):
    any_plastic = bool(np.any(model.elem_fibres))
    any_perfect = any(b.yield_stress is not None and b.hardening_modulus == 0.0 for b in model.system.beams)
    notes = ("With perfect plasticity (H = 0) a plastic hinge localises in one element (double "
             "pendulum, inner beam near midspan): the hinge's plastic strain does not converge under "
             "mesh refinement while angles, deflections and moments do; a small hardening modulus "
             "regularises it." if any_plastic and any_perfect and len(model.system.beams) > 1 else "")
    return {
        "formulation": "planar corotational Euler-Bernoulli beam (Crisfield; Battini & Pacoste), "
                       "chord angle tracked incrementally, linear local element with Hermite curvature",
        "section": ("fibres: %d through the height (%s), return map of linear kinematic hardening"
                    % (options.fibre_layers, "2-point Gauss in %d layers" % (options.fibre_layers // 2)
                       if options.fibre_layers % 2 == 0 else "midpoint layers")) if any_plastic
                   else "closed-form elastic section (EA, EI)",
        "section_points": "%d Gauss-Lobatto points per element" % options.section_points,
        "mass": "corotational consistent inertia (Le, Battini & Hjiaj 2011): linear axial and cubic "
                "transverse field in the chord frame, exact d'Alembert force incl. gyroscopic terms; "
                "rigid-body inertia exact, bending inertia cubic-consistent; gravity consistent with the "
                "same field" + (", plus lumped section rotary inertia rho I" if options.rotary_inertia
                                else "; no section rotary inertia (Euler-Bernoulli)"),
        "integrator": "generalised-alpha (Chung-Hulbert, Arnold-Bruls form), rho_inf = %g, "
                      "alpha_m = %.6g, alpha_f = %.6g, gamma = %.6g, beta = %.6g; a0 = M^-1 (F_ext - F_int)"
                      % (options.rho_inf, params.alpha_m, params.alpha_f, params.gamma, params.beta),
        "energy": "E_grav from the initial configuration; E_plastic = int sigma d eps_p so far; "
                  "E_numerical closes the balance with the work of end loads and clamp rotations",
        "elements_per_beam": options.elements_per_beam,
        "dt": options.dt,
        "convergence_notes": notes,
    }
