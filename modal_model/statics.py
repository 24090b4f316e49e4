"""Static equilibrium of the modal model: its own reduced equations at zero velocity,
Q_red(q; lambda) = 0, stepped in load increments by Newton's method.

Gravity and the end loads grow with the load factor lambda (the loads' ramps do not apply);
each converged step commits the plastic history, so the path through yielding is followed
as the dynamics follows it. Displacement control prescribes one component of a beam end
(global x, y, or the section angle theta) in equal steps and solves for lambda too, with the
bordered Newton update, which passes limit points of the load.

The Jacobian is formed by differences of Q_red: the system has tens of coordinates at most,
and a difference quotient across the yield kink is a secant, which Newton tolerates.
"""
from __future__ import annotations

import time

import numpy as np

from . import pacing
from .model import ModalResult, basis_metadata, build, column_names, initial_state
from .options import ModalOptions
from .entry import commit, reduced_system, sample
from .outputs import row_width
from .stiffening import FIRST_ORDER
from .system import System

COMPONENTS = ("x", "y", "theta")


class _Equilibrium:
    """Q_red at zero velocity as a function of the minimal coordinates and the load factor."""

    def __init__(self, system, opts, probes):
        self.ctx, self.records, self.lay, self.shapes_of = build(system, opts, probes)
        data = self.records.data
        self.gravity0 = data.gravity.copy()
        self.force0 = data.loads.force.copy()
        self.moment0 = data.loads.moment.copy()
        data.loads.ramp[:] = 0.0
        self.N = self.lay.n_min
        self.v0 = np.zeros(self.N)

    def load(self, lam):
        data = self.records.data
        data.gravity[:] = lam * self.gravity0
        data.loads.force[:] = lam * self.force0
        data.loads.moment[:] = lam * self.moment0

    def residual(self, q, lam):
        d, hist, w, _ = self.ctx
        self.load(lam)
        reduced_system(d, 0.0, q.copy(), self.v0, hist, w)
        return self.records.work.Qred[:self.N].copy()

    def jacobian(self, q, lam, r0, steps, between=None):
        """By forward differences, column by column; ``between()`` is called after each column."""
        J = np.empty((self.N, self.N))
        for j in range(self.N):
            qj = q.copy()
            qj[j] += steps[j]
            J[:, j] = (self.residual(qj, lam) - r0) / steps[j]
            if between is not None:
                between()
        return J

    def state(self, q):
        """y = [the integrated coordinates, zero rates] of q, for the kernels that commit and sample."""
        nd = self.lay.n_dyn
        return np.concatenate([q[:nd], np.zeros(nd)])

    def commit(self, q, lam):
        self.load(lam)
        hist = self.records.hist
        nd = self.lay.n_dyn
        hist.a_committed[:self.N - nd] = q[nd:]       # the quasi-static axial coordinates as solved
        commit(0.0, self.state(q), self.ctx)


def _end_value(records, lay, b, end, component, q):
    """A beam end's global x, y, or section angle, from the kinematics of the last evaluation at q."""
    w, bd, level = records.work, records.data.beams, records.data.level
    p, th = w.p[b], w.theta[b]
    tip = end == "tip"
    x = bd.length[b] if tip else 0.0
    phi1, phi2, dphi2, H = ((bd.phi1_tip[b], bd.phi2_tip[b], bd.dphi2_tip[b], bd.H_tip[b]) if tip else
                            (bd.phi1_root[b], bd.phi2_root[b], bd.dphi2_root[b], None))
    if component == "theta":
        return th + dphi2 @ p
    u1 = x + phi1 @ p - (0.5 * p @ H @ p if (H is not None and level >= FIRST_ORDER) else 0.0)
    u2 = phi2 @ p
    c, s = np.cos(th), np.sin(th)
    return w.r0[b, 0] + c * u1 - s * u2 if component == "x" else w.r0[b, 1] + s * u1 + c * u2


def solve_static(system: System, options: ModalOptions | None = None, load_steps: int = 20,
                 control: dict | None = None, probes=(0.5,), rtol: float = 1e-10, max_iterations: int = 30,
                 max_cuts: int = 10, progress=None) -> ModalResult:
    """Load-stepped static equilibrium of the modal model, by Newton's method on its reduced equations.

    A step that does not converge is halved (at most ``max_cuts`` times in a row); the result
    then holds the steps reached, with a status saying where it stopped and a validity "invalid
    from t = <the step fraction reached>: ..." that says why.

    Parameters
    ----------
    system : System
        The beams, joints, gravity and end loads (their ramps do not apply: every load grows with
        the load factor); the initial angles are the solve's start.
    options : ModalOptions, optional
        The model's options (``ModalOptions()`` if not given).
    load_steps : int, optional
        The landed steps: the step fractions 0, 1/load_steps, ..., 1.
    control : dict or None, optional
        None for load control up to load factor 1, or dict(beam=b, end="tip" | "root",
        component="x" | "y" | "theta", value=target) to prescribe that end's global coordinate
        (m) or section angle (rad) instead, in equal steps from its unloaded value to ``value``.
    probes : tuple of float, optional
        Probe points as fractions of the length; the midspan (0.5) is always one.
    rtol : float, optional
        The Newton tolerance on the residual, relative to the full load's generalised forces.
    max_iterations : int, optional
        Newton iterations per step before the step is halved.
    max_cuts : int, optional
        Halvings of a step in a row before the solve stops.
    progress : callable or None, optional
        ``progress(s, 1)``, called with the step fraction s reached after every landed step and,
        between them, about every quarter second of wall time (within the Newton iterations and
        the Jacobian's columns); one that raises StopIteration stops the solve there, with status
        "stopped at t = <the step fraction> by the caller" and t_fail that fraction.

    Returns
    -------
    ModalResult
        ``t`` holds the landed step fractions (the load factor under load control), ``series``
        the compared columns there (omega zero) and ``load_factor``; stats hold the wall time,
        the steps and the Newton iterations; metadata says ``analysis = "static"`` and the abscissa.

    Raises
    ------
    ValueError
        When ``control`` names an end other than "tip" or "root" or a component not in ``COMPONENTS``.
    OptionError
        When the options do not fit the system (``model.build``).
    """
    opts = options or ModalOptions()
    probes = tuple(sorted(set((0.5,) + tuple(probes))))
    wall0 = time.perf_counter()
    eq = _Equilibrium(system, opts, probes)
    lay, records = eq.lay, eq.records
    q = np.zeros(eq.N)
    q[:lay.n_dyn] = initial_state(system, lay)[:lay.n_dyn]
    length = max(b.length for b in system.beams)
    # difference steps: angles in rad, modal coordinates in m
    steps = np.full(eq.N, 1e-7 * length)
    steps[lay.theta_index[lay.theta_index >= 0]] = 1e-7
    load_scale = max(np.abs(eq.residual(q, 1.0) - eq.residual(q, 0.0)).max(), 1e-300)
    tol = rtol * load_scale
    if control is not None:
        b, end, component = control["beam"], control.get("end", "tip"), control.get("component", "theta")
        if component not in COMPONENTS or end not in ("tip", "root"):
            raise ValueError(f"control needs end 'tip' or 'root' and a component among {', '.join(COMPONENTS)}")
        eq.residual(q, 0.0)
        start = _end_value(records, lay, b, end, component, q)

        def controlled(qq):
            eq.residual(qq, 0.0)                        # the kinematics at qq
            return _end_value(records, lay, b, end, component, qq)

    rows = np.full((load_steps + 1, row_width(len(system.beams), len(probes))), np.nan)
    fractions, factors = [0.0], [0.0]
    eq.commit(q, 0.0)
    sample(0.0, eq.state(q), eq.ctx, rows[0])
    lam, s_done, ds, cuts, iterations = 0.0, 0.0, 1.0 / load_steps, 0, 0
    status, validity, violation = "ok", "valid", None
    reports = pacing.Reports()

    def report_when_due():
        """A progress report within a step, once a quarter second or so after the last one."""
        if progress is not None and reports.due():
            progress(s_done, 1.0)
            reports.made()

    try:
        while s_done < 1.0 - 1e-12:
            landing = (np.floor(s_done * load_steps + 1e-9) + 1) / load_steps
            ds = min(ds, landing - s_done)
            s_new = landing if abs(s_done + ds - landing) <= 1e-12 else s_done + ds
            q_try, lam_try = q.copy(), (s_new if control is None else lam)
            target = None if control is None else start + s_new * (control["value"] - start)
            converged = False
            for _ in range(max_iterations):
                iterations += 1
                r = eq.residual(q_try, lam_try)
                if not np.all(np.isfinite(r)):
                    break
                gap = 0.0 if control is None else target - controlled(q_try)
                if np.abs(r).max() <= tol and abs(gap) <= 1e-12 * length:
                    converged = True
                    break
                J = eq.jacobian(q_try, lam_try, r, steps, between=report_when_due)
                try:
                    if control is None:
                        dq = np.linalg.solve(J, -r)
                    else:
                        # bordered system: Q_red is linear in lambda, so d Q_red / d lambda is a difference of one
                        r_lam = eq.residual(q_try, lam_try + 1.0) - r
                        g0 = controlled(q_try)
                        dg = np.empty(eq.N)
                        for j in range(eq.N):
                            dg[j] = (controlled(q_try + np.eye(eq.N)[j] * steps[j]) - g0) / steps[j]
                            report_when_due()
                        A = np.block([[J, r_lam[:, None]], [dg[None, :], np.zeros((1, 1))]])
                        sol = np.linalg.solve(A, np.concatenate([-r, [gap]]))
                        dq, lam_try = sol[:-1], lam_try + sol[-1]
                except np.linalg.LinAlgError:      # a singular Jacobian: no Newton step from here
                    break
                if not np.all(np.isfinite(dq)):
                    break
                q_try = q_try + dq
                report_when_due()
            if converged:
                q, lam, s_done, cuts = q_try, lam_try, s_new, 0
                eq.commit(q, lam)
                if s_new == landing:
                    k = len(fractions)
                    sample(0.0, eq.state(q), eq.ctx, rows[k])
                    fractions.append(s_new)
                    factors.append(lam)
                    if progress is not None:
                        progress(s_new, 1.0)
                        reports.made()
                ds = min(ds * 1.5, 1.0 / load_steps)
            else:
                cuts += 1
                ds /= 2.0
                if cuts > max_cuts:
                    status = f"Newton failed at step fraction {s_done:.4g} (load factor {lam:.6g})"
                    # no equilibrium found beyond s_done: nothing the solve gives there can be trusted
                    violation = {"t": float(s_done), "reason": "Newton did not converge"}
                    validity = (f"invalid from t = {s_done:.6g} (step fraction): Newton did not converge beyond "
                                f"load factor {lam:.6g}, with the step halved {max_cuts} times")
                    break
    except StopIteration:
        if s_done < 1.0 - 1e-12:                # at the end there is nothing left to stop
            status = f"stopped at t = {s_done:.6g} (step fraction) by the caller"
    names = column_names(len(system.beams), probes)
    kept = rows[:len(fractions)]
    series = {name: kept[:, k].copy() for k, name in enumerate(names)}
    series["load_factor"] = np.array(factors)
    wall = time.perf_counter() - wall0
    return ModalResult(
        t=np.array(fractions), series=series,
        stats={"wall_time": wall, "steps": len(fractions) - 1, "newton_iterations": iterations},
        status=status, t_fail=None if status == "ok" else s_done, validity=validity, violation=violation,
        metadata={"analysis": "static", "abscissa": "load_factor" if control is None else "control_fraction",
                  "probes": list(probes), "options": opts.as_dict(), "coordinates": int(eq.N), "validity": validity,
                  "basis": basis_metadata(opts, eq.shapes_of[0].enrichment)})
