"""Static equilibrium f_int(q) = lambda F_ref (gravity + end loads), load-stepped Newton.

Gravity is the consistent load of the element's interpolated field (as in the
dynamics). Load control steps lambda from 0 to load_factor; displacement control instead
prescribes one DOF (a beam end's x, y or theta) in equal steps and solves for
lambda with the bordered Newton update (passes limit points of the load). The
plastic history and chord angles are committed after each converged step.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .api import FEOptions, System
from .assembly import Model
from .banded import band_solve
from .outputs import beam_columns, column_names, make_probe_data, normalise_probes, record_outputs, update_probes
from .pacing import Reports


@dataclass
class StaticResult:
    """The equilibrium :func:`fem_reference.static_solve` reached.

    Parameters
    ----------
    converged : bool
        Whether every load step converged (False too when the caller stopped the solve).
    status : str
        "ok", or where Newton failed or the solve was stopped.
    load_factor : float
        The load factor lambda of the last converged step.
    q : ndarray, shape (ndof,)
        The generalised coordinates of that step: node positions (m) and tangent angles (rad).
    points : list of ndarray, shape (n_nodes, 2)
        Per beam, its node coordinates (m).
    node_rotations : list of ndarray, shape (n_nodes,)
        Per beam, its nodes' absolute tangent angles (rad).
    section_x : ndarray, shape (n_el, nq)
        Material coordinate of each section of each element (m).
    section_moment : ndarray, shape (n_el, nq)
        Bending moment int sigma y dA at each section (N m).
    section_curvature : ndarray, shape (n_el, nq)
        Curvature at each section (1/m).
    section_axial_strain : ndarray, shape (n_el, nq)
        Axial strain of the reference axis at each section.
    eps_p : ndarray, shape (n_el, nq, n_fibres)
        Plastic strain of each fibre of each section.
    fibre_y : ndarray
        The fibres' distances from the neutral axis (m).
    history : dict, optional
        Per converged step: ``load_factor`` and ``controlled`` (the controlled DOF's value, or
        the load factor under load control).
    model : object, optional
        The assembled discrete model (``assembly.Model``) in its final state.
    steps : ndarray, optional
        With probes: the step fractions 0, 1/load_steps, ..., reached.
    series : dict of str to ndarray, optional
        With probes: the MODEL.md section 4 columns at those steps, and ``load_factor``.
    validity : str, optional
        "valid", or "invalid from t = <step fraction> ...: <why>" where Newton failed.
    violation : dict or None, optional
        The same as data: t (the step fraction) and reason; None when valid.
    stopped : bool, optional
        Whether the caller's progress callback stopped the solve.
    """
    converged: bool
    status: str
    load_factor: float
    q: np.ndarray
    points: list                     # per beam (n_nodes, 2) node coordinates
    node_rotations: list             # per beam (n_nodes,) absolute tangent angles
    section_x: np.ndarray            # (n_el, nq) material coordinate of each section
    section_moment: np.ndarray       # (n_el, nq) int sigma y dA
    section_curvature: np.ndarray    # (n_el, nq)
    section_axial_strain: np.ndarray
    eps_p: np.ndarray                # (n_el, nq, n_fibres)
    fibre_y: np.ndarray
    history: dict = field(default_factory=dict)   # per step: load factor, controlled value
    model: object = None
    steps: np.ndarray = None         # with probes: the step fractions 0, 1/load_steps, ..., reached
    series: dict = None              # with probes: MODEL.md section 4 columns at those steps, and load_factor
    validity: str = "valid"          # or "invalid from t = <step fraction> ...: <why>" where Newton failed
    violation: dict | None = None    # the same as data: t (the step fraction), reason
    stopped: bool = False            # stopped by the caller's progress callback


def _control_dof(model, control):
    comp = {"x": 0, "y": 1, "theta": 2}[control.get("component", "theta")]
    node = -1 if control.get("end", "tip") == "tip" else 0
    dof = int(model.node_dofs[control.get("beam", 0)][node, comp])
    if model.dof_free[dof] < 0:
        raise ValueError("the controlled DOF is fixed by a joint")
    return dof


def static_solve(system: System, options: FEOptions = None, load_steps: int = 20,
                 load_factor: float = 1.0, control: dict = None, time: float = 0.0,
                 max_cuts: int = 10, record=None, probes=None, progress=None) -> StaticResult:
    """Static equilibrium of the system under gravity and end loads, in Newton load steps.

    Load control (no `control`) steps the load factor lambda from 0 to `load_factor` in
    `load_steps` equal steps; displacement control instead prescribes one DOF in equal steps
    from its initial value to a target and solves for lambda with the bordered Newton update,
    which passes limit points of the load. The plastic history is committed after each
    converged step.

    A step that does not converge is halved, at most ``max_cuts`` times; then the solve ends
    with converged False, a status saying where, and a validity "invalid from t = <the step
    fraction reached> ..." that says why. ``progress(s, 1)`` is called with the step fraction s
    reached after every converged step and, between them, after any Newton iteration that ends a
    quarter second or more after the last report; one that raises StopIteration stops the solve
    there (converged False, stopped True, status "stopped at t = <s> (step fraction) by the
    caller").

    Parameters
    ----------
    system : System
        The beams, joints, loads and gravity; the initial angles give the starting shape.
    options : FEOptions, optional
        Resolution and Newton settings; ``FEOptions()`` when None.
    load_steps : int, optional
        Number of equal steps from the unloaded state to the full load (or target).
    load_factor : float, optional
        The load factor lambda reached under load control (multiplies gravity and end loads).
    control : dict, optional
        None for load control, or ``dict(beam=i, end='tip'|'root', component='x'|'y'|'theta',
        value=target)`` for displacement control: the target of that end's x or y (m) or
        absolute angle (rad).
    time : float, optional
        Time (s) at which the clamp rotations and the load ramps are evaluated.
    max_cuts : int, optional
        Step halvings allowed, in all, before the solve gives up.
    record : callable, optional
        ``record(model, lam)`` after each converged step, with the assembled model and the
        load factor reached (for load-displacement curves).
    probes : sequence of float, optional
        Fractions of each beam's length; if given, the result's ``series`` holds the MODEL.md
        section 4 columns (omega zero) and the load factor at every step fraction
        k / load_steps (a cut step is subdivided, but lands on them).
    progress : callable, optional
        ``progress(s, 1)`` with the step fraction reached, as above.

    Returns
    -------
    StaticResult
        The last converged configuration, its section forces and plastic strains, the
        history of load factors, and the status and validity.

    Raises
    ------
    ValueError
        When the controlled DOF is fixed by a joint.
    """
    options = options or FEOptions()
    model = Model(system, options)
    ndof = model.ndof
    free = model.free
    loads = model.external_force(time, gravity_factor=0.0)
    has_gravity = bool(np.any(model.gravity != 0.0))
    q = model.q0.copy()
    for dof, th, _, _ in model.prescribed_motion(time):
        q[dof] = th
    model.evaluate(q, want_tangent=False)
    f_ref = loads + (model.gravity_load(q) if has_gravity else 0.0)
    fscale = max(float(np.max(np.abs(f_ref))), 1e-300)
    cdof = _control_dof(model, control) if control else None
    c_row = model.dof_free[cdof] if control else None
    u_start = q[cdof] if control else None
    lam = 0.0
    length_scale = max(b.length for b in system.beams)
    hist = {"load_factor": [0.0], "controlled": [u_start if control else 0.0]}
    status, converged = "ok", True
    s_done, ds = 0.0, 1.0 / load_steps
    cuts = 0
    model.evaluate(q, want_tangent=False)
    outputs = _Outputs(model, probes, load_steps, q) if probes is not None else None
    reports = Reports()
    validity, violation, stopped = "valid", None, False
    try:
        while s_done < 1.0 - 1e-12:
            landing = (np.floor(s_done * load_steps + 1e-9) + 1) / load_steps
            ds = min(ds, landing - s_done)
            s_new = landing if abs(s_done + ds - landing) <= 1e-12 else s_done + ds
            q_try, lam_try = q.copy(), lam
            if not control:
                lam_try = load_factor * s_new
            target = u_start + s_new * (control["value"] - u_start) if control else None
            ok = False
            for it in range(options.max_newton * 2):
                f_int = model.evaluate(q_try, scale=1.0, want_tangent=True)
                # gravity follows the element's field (forces and moments consistent with
                # the dynamic model); its small configuration derivative is left out of K
                if has_gravity:
                    f_ref = loads + model.gravity_load(q_try)
                r = (f_int - lam_try * f_ref)[free]
                if not np.all(np.isfinite(r)):
                    break
                rn = float(np.max(np.abs(r)))
                gap = (target - q_try[cdof]) if control else 0.0
                if rn <= options.newton_atol + options.newton_rtol * fscale * max(abs(lam_try), 1.0) \
                        and abs(gap) <= 1e-12 * (1 + abs(target if control else 0)) and it > 0:
                    ok = True
                    break
                band = model.band.copy()
                a = -r.copy()
                if not band_solve(model.band, model.bw, a):
                    break
                small = float(np.max(np.abs(a))) <= options.newton_dtol * length_scale
                if small and abs(gap) <= 1e-12 * (1 + abs(target if control else 0)) and it > 0:
                    ok = True
                    break
                if control:
                    b = f_ref[free].copy()
                    if not band_solve(band, model.bw, b):
                        break
                    dlam = (gap - a[c_row]) / b[c_row]
                    dq = a + dlam * b
                    lam_try += dlam
                else:
                    dq = a
                q_try[free] += dq
                if progress is not None and reports.due():
                    progress(s_done, 1.0)
                    reports.made()
            if ok:
                model.commit()
                q, lam, s_done = q_try, lam_try, s_new
                hist["load_factor"].append(lam)
                hist["controlled"].append(q[cdof] if control else lam)
                if record is not None:
                    record(model, lam)
                if outputs is not None:
                    outputs.step(q, lam, s_new, s_new == landing)
                if progress is not None:
                    progress(s_new, 1.0)
                    reports.made()
                ds = min(ds * 1.5, 1.0 / load_steps)
            else:
                cuts += 1
                ds /= 2.0
                if cuts > max_cuts or ds < 1e-6 / load_steps:
                    status = f"Newton failed at step fraction {s_done:.4g} (load factor {lam:.6g})"
                    validity = (f"invalid from t = {s_done:.6g} (step fraction): Newton did not converge beyond "
                                f"load factor {lam:.6g}, with the step halved {cuts - 1} times")
                    violation = {"t": float(s_done), "reason": "Newton did not converge"}
                    converged = False
                    break
    except StopIteration:
        if s_done < 1.0 - 1e-12:                 # at the end there is nothing left to stop
            status, converged, stopped = f"stopped at t = {s_done:.6g} (step fraction) by the caller", False, True
    model.evaluate(q, want_tangent=False)
    return StaticResult(
        converged=converged, status=status, load_factor=lam, q=q,
        points=[q[nd[:, :2]] for nd in model.node_dofs],
        node_rotations=[q[nd[:, 2]] for nd in model.node_dofs],
        section_x=model.sec_x.copy(), section_moment=model.sec_M.copy(),
        section_curvature=model.sec_kappa.copy(), section_axial_strain=model.sec_eps0.copy(),
        eps_p=model.eps_p.copy(), fibre_y=model.fib_y.copy(), history=hist, model=model,
        steps=outputs.fractions() if outputs else None, series=outputs.series() if outputs else None,
        validity=validity, violation=violation, stopped=stopped)


class _Outputs:
    """The compared quantities at every landed step fraction, by the dynamic run's own recorder."""

    def __init__(self, model, probes, load_steps, q):
        self.model = model
        self.probe_x = normalise_probes(probes)
        self.pr = make_probe_data(model, load_steps + 1, False, self.probe_x)
        self.load_factors = []
        self.step(q, 0.0, 0.0, True)

    def step(self, q, lam, s, landed):
        m = self.model
        update_probes(self.pr, q, m.sec_eps0, m.sec_kappa)   # every converged step: the probes' plastic path
        if landed:
            z = np.zeros_like(q)
            record_outputs((m.element_data(), m.idata, self.pr), q, z, z, s, 0.0)
            self.load_factors.append(lam)

    def fractions(self):
        return self.pr.rows[:self.pr.count[0], 0].copy()

    def series(self):
        rows = self.pr.rows[:self.pr.count[0]]
        nb = len(self.model.system.beams)
        names = column_names(nb, self.probe_x)
        n = beam_columns(len(self.probe_x)) * nb
        out = {name: rows[:, 1 + j].copy() for j, name in enumerate(names[:n])}
        out["E_elastic"] = rows[:, 1 + n + 2].copy()
        out["E_plastic"] = rows[:, 1 + n + 3].copy()
        out["load_factor"] = np.array(self.load_factors)
        return out
