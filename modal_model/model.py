"""From a System and ModalOptions to the arrays the compiled kernels read, and the run itself."""
from __future__ import annotations

import time
from collections import namedtuple
from dataclasses import dataclass, field

import numpy as np

from . import integrators, joints, stiffening
from .equations import rhs
from .invariants import ShapeFunctions, beam_invariants, gauss_on_beam
from .options import ModalOptions
from .outputs import ENERGY_COLUMNS, beam_columns, commit, sample
from .system import Clamp, Hinge, System

PROBE_LAYERS = 200          # midpoint layers of a probe section: the elastic moment is exact to 1/200^2

ModelData = namedtuple("ModelData", [
    "beams", "loads", "order", "gravity", "Kaa_inv", "level", "n_dyn", "n_modes", "n_loads", "quasi_static_passes",
])

_VECTORS = ("Y1", "Y2", "Z11", "Z12", "phi1_tip", "phi2_tip", "dphi2_tip", "phi1_root", "phi2_root", "dphi2_root")
_MATRICES = ("W11", "W12", "W21", "W22", "C", "D", "K", "H_tip", "H_root")


def beam_dtype(n, nq, n1, n2, P, nl, N):
    """One record per beam: every constant the kernels read, so a kernel takes one beam, not sixty arrays."""
    f8, i8 = np.float64, np.int64
    fields = [(k, f8) for k in ("length", "m", "E1", "J11", "E", "EI", "sigma_y", "hardening", "cell_dV")]
    fields += [(k, i8) for k in ("root_kind", "parent", "rot_kind", "theta_index", "plastic", "n_quad", "n1", "n2",
                                 "n_probes", "n_layers", "n_dense")]
    fields += [("root_at", f8, (2,)), ("rot_params", f8, (5,)), ("p_index", i8, (n,)), ("dense_columns", i8, (N,))]
    fields += [(k, f8, (n,)) for k in _VECTORS] + [(k, f8, (n, n)) for k in _MATRICES] + [("N_sym", f8, (n, n, n))]
    fields += [("xq", f8, (nq,)), ("wq_mu", f8, (nq,)), ("phi1q", f8, (nq, n)), ("phi2q", f8, (nq, n)),
               ("Hq", f8, (nq, n, n)), ("cell_dphi1", f8, (n, n1)), ("cell_ddphi2", f8, (n, n1)),
               ("cell_y", f8, (n2,)), ("probe_x", f8, (P,))]
    fields += [(k, f8, (P, n)) for k in ("probe_phi1", "probe_phi2", "probe_dphi1", "probe_ddphi2")]
    fields += [("probe_H", f8, (P, n, n)), ("probe_y", f8, (nl + 2,)), ("probe_layer_w", f8, (nl,))]
    return np.dtype(fields, align=True)


LOAD_DTYPE = np.dtype([("beam", np.int64), ("at_tip", np.int64), ("force", np.float64, (2,)),
                       ("moment", np.float64), ("ramp", np.float64)], align=True)


def work_dtype(nb, n, N, n_alg, n1, nl):
    nf = 3 + n
    f8 = np.float64
    shapes = dict(theta=(nb,), theta_dot=(nb,), r0=(nb, 2), p=(nb, n), p_dot=(nb, n), T=(nb, nf, N), tau=(nb, nf),
                  gam=(nb, nf), rho=(2,), rho_p=(2, n), point=(2,), point_p=(2, n), Mi=(nf, nf), Qi=(nf,),
                  MT=(nf, N), Mred=(N, N), Qred=(N,), L=(N, N), acc=(N,), qm=(N,), vm=(N,), residual=(max(n_alg, 1),),
                  scratch=(8, n), cell_buf=(4, max(n1, 1)), probe_buf=(nl + 2,), vi=(nf,),
                  solved_t=(1,), solved_y=(2 * (N - n_alg),))
    return np.dtype([(k, f8, v) for k, v in shapes.items()], align=True)


def history_dtype(nb, n1, n2, P, nl, n_alg):
    f8 = np.float64
    # a beam's grid as [layer, column]: see plasticity.add_force
    return np.dtype([("eps_p", f8, (nb, n2, n1)), ("probe_eps_p", f8, (nb, P, nl + 2)), ("plastic_work", f8, (1,)),
                     ("a_committed", f8, (max(n_alg, 1),))], align=True)


LEVELS = {"none": stiffening.NONE, "first-order": stiffening.FIRST_ORDER, "full": stiffening.FULL}


@dataclass
class Layout:
    """Where each beam's coordinates sit in the minimal-coordinate vector."""
    n_dyn: int
    n_min: int
    theta_index: np.ndarray
    p_index: np.ndarray
    n_axial: int
    n_transverse: int


def _layout(system: System, opts: ModalOptions, order) -> Layout:
    nb = len(system.beams)
    na, nt = opts.n_axial, opts.transverse_modes
    n = na + nt
    theta_index = -np.ones(nb, np.int64)
    p_index = np.zeros((nb, n), np.int64)
    k = 0
    algebraic = opts.axial == "quasi-static"
    for b in order:
        if not isinstance(system.root_joint(b), Clamp):
            theta_index[b] = k
            k += 1
        for m in range(n):
            if algebraic and m < na:
                continue
            p_index[b, m] = k
            k += 1
    n_dyn = k
    if algebraic:
        for b in order:
            for m in range(na):
                p_index[b, m] = k
                k += 1
    return Layout(n_dyn, k, theta_index, p_index, na, nt)


def build(system: System, opts: ModalOptions, probes=(0.5,)):
    """ModelData, an empty history and work record, the Layout and each beam's shape functions."""
    nb = len(system.beams)
    order = system.order()
    lay = _layout(system, opts, order)
    n = lay.n_axial + lay.n_transverse
    level = LEVELS[opts.stiffening]
    plastic = [bool(bm.plastic and opts.plasticity == "fibre-grid") for bm in system.beams]
    # arrays sized by the grid option even for an elastic system: the kernels' types then do not
    # depend on the material, so an elastic and an elasto-plastic scene share one compile; an
    # elastic beam does no fibre work (n1 = 0 in its record)
    n1, n2 = opts.grid if opts.plasticity == "fibre-grid" else (1, 1)
    nq = opts.quadrature_points if level == stiffening.FULL else 1
    P, nl = len(probes), PROBE_LAYERS
    beams = np.zeros(nb, beam_dtype(n, nq, n1, n2, P, nl, lay.n_min))
    shapes_of = []
    for b, bm in enumerate(system.beams):
        rec = beams[b]
        l = bm.length
        sh = ShapeFunctions(l, lay.n_axial, lay.n_transverse, opts.axial_family, opts.transverse_family)
        shapes_of.append(sh)
        inv = beam_invariants(bm, sh, opts.quadrature_points)
        rec["length"], rec["m"], rec["E1"], rec["J11"] = l, inv.m, inv.E1, inv.J11
        rec["E"], rec["EI"] = bm.youngs_modulus, bm.youngs_modulus * bm.second_moment
        rec["sigma_y"], rec["hardening"] = bm.yield_stress or 0.0, bm.hardening_modulus
        rec["plastic"], rec["theta_index"], rec["p_index"] = plastic[b], lay.theta_index[b], lay.p_index[b]
        rec["n_quad"] = nq if level == stiffening.FULL else 0
        rec["n1"], rec["n2"] = (n1, n2) if plastic[b] else (0, 0)
        rec["n_probes"], rec["n_layers"] = P, nl
        for k in ("Y1", "Y2", "Z11", "Z12", "W11", "W12", "W21", "W22", "C", "D", "K", "H_tip"):
            rec[k] = getattr(inv, k)
        rec["N_sym"] = inv.N + inv.N.transpose(1, 0, 2)
        phi1, _, phi2, dphi2, _ = sh(np.array([0.0, l]))
        rec["phi1_root"], rec["phi1_tip"] = phi1
        rec["phi2_root"], rec["phi2_tip"] = phi2
        rec["dphi2_root"], rec["dphi2_tip"] = dphi2
        if level == stiffening.FULL:
            x, w = gauss_on_beam(l, nq)
            rec["xq"], rec["wq_mu"] = x, w * bm.mass_per_length
            rec["phi1q"], _, rec["phi2q"], _, _ = sh(x)
            rec["Hq"] = sh.foreshortening(x, opts.quadrature_points)
        if plastic[b]:
            _, dphi1, _, _, ddphi2 = sh((np.arange(n1) + 0.5) * l / n1)
            rec["cell_dphi1"], rec["cell_ddphi2"] = dphi1.T, ddphi2.T
            rec["cell_y"] = (np.arange(n2) + 0.5) * bm.height / n2 - bm.height / 2
            rec["cell_dV"] = bm.width * (l / n1) * (bm.height / n2)
        xp = np.asarray(probes, float) * l
        rec["probe_x"] = xp
        rec["probe_phi1"], rec["probe_dphi1"], rec["probe_phi2"], _, rec["probe_ddphi2"] = sh(xp)
        rec["probe_H"] = sh.foreshortening(xp, opts.quadrature_points)
        dy = bm.height / nl
        rec["probe_y"] = np.concatenate([(np.arange(nl) + 0.5) * dy - bm.height / 2, [-bm.height / 2, bm.height / 2]])
        rec["probe_layer_w"] = bm.width * dy
        j = system.root_joint(b)
        rec["parent"] = -1
        if isinstance(j, Hinge):
            rec["root_kind"], rec["parent"] = joints.HINGE, j.parent
        elif isinstance(j, Clamp):
            rec["root_kind"], rec["root_at"] = joints.CLAMP, j.at
            rec["rot_kind"], rec["rot_params"] = j.rotation.code(), j.rotation.parameters()
        else:
            rec["root_kind"], rec["root_at"] = joints.PIN, j.at
    for b in order:
        # the columns where a hinged beam's origin rows of T can be non-zero: its ancestors' coordinates
        rec = beams[b]
        if rec["root_kind"] == joints.HINGE:
            parent = beams[rec["parent"]]
            own = list(parent["p_index"]) + ([int(parent["theta_index"])] if parent["theta_index"] >= 0 else [])
            columns = sorted(set(parent["dense_columns"][:parent["n_dense"]]) | set(own))
            rec["n_dense"] = len(columns)
            rec["dense_columns"][:len(columns)] = columns
    loads = np.zeros(len(system.loads), LOAD_DTYPE)
    for i, ld in enumerate(system.loads):
        loads[i] = (ld.beam, int(ld.end == "tip"), ld.force, ld.moment, ld.ramp_time)
    n_alg = lay.n_min - lay.n_dyn
    Kaa = np.zeros((n_alg, n_alg))
    for b in range(nb):
        if n_alg:
            idx = lay.p_index[b, :lay.n_axial] - lay.n_dyn
            Kaa[np.ix_(idx, idx)] = beams[b]["K"][:lay.n_axial, :lay.n_axial]
    data = ModelData(beams=beams, loads=loads, order=np.asarray(order, np.int64),
                     gravity=np.asarray(system.gravity, float), Kaa_inv=np.linalg.inv(Kaa) if n_alg else np.zeros((1, 1)),
                     level=level, n_dyn=lay.n_dyn, n_modes=n, n_loads=len(system.loads),
                     quasi_static_passes=opts.quasi_static_iterations)
    # two work records: the right-hand side and commit use the first, output samples the second, so a
    # sample taken between a step's last stage and its commit leaves that stage's state for commit
    work = np.zeros(2, work_dtype(nb, n, lay.n_min, n_alg, n1, nl))
    work["solved_t"] = np.nan
    hist = np.zeros(1, history_dtype(nb, n1, n2, P, nl, n_alg))
    return data, hist, work, lay, shapes_of


def absolute_tolerances(opts: ModalOptions, data, lay: Layout) -> np.ndarray:
    """atol for every component of y = [dynamic coordinates, their rates] (see the velocity_atol option)."""
    atol = np.full(2 * lay.n_dyn, opts.atol)
    if opts.velocity_atol == "mode-frequency":
        for rec in data.beams:
            modal_mass = np.diag(rec["W11"] + rec["W22"])
            omega = np.sqrt(np.diag(rec["K"]) / modal_mass)
            for m, k in enumerate(rec["p_index"]):
                if k < lay.n_dyn:
                    atol[lay.n_dyn + k] = opts.atol * omega[m]
    return atol


def initial_state(system: System, lay: Layout) -> np.ndarray:
    y = np.zeros(2 * lay.n_dyn)
    nb = len(system.beams)
    angles = system.initial_angles or (0.0,) * nb
    rates = system.initial_angular_velocities or (0.0,) * nb
    for b in range(nb):
        k = lay.theta_index[b]
        if k >= 0:
            y[k] = angles[b]
            y[lay.n_dyn + k] = rates[b]
    return y


def column_names(n_beams: int, probes) -> list[str]:
    names = []
    for i in range(1, n_beams + 1):
        names += [f"theta_{i}", f"omega_{i}"]
        for x in probes:
            tag = "mid" if x == 0.5 else f"at_{x:g}"
            names += [f"w_{tag}_{i}", f"M_{tag}_{i}", f"eps_p_bot_{i}" if x == 0.5 else f"eps_p_bot_{tag}_{i}",
                      f"eps_p_top_{i}" if x == 0.5 else f"eps_p_top_{tag}_{i}"]
    return names + list(ENERGY_COLUMNS)


@dataclass
class ModalResult:
    t: np.ndarray
    series: dict
    stats: dict
    status: str = "ok"
    t_fail: float | None = None
    metadata: dict = field(default_factory=dict)
    snapshots: dict | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class SimulationFailed(RuntimeError):
    """The run stopped early; ``result`` holds everything computed up to ``result.t_fail``."""

    def __init__(self, result: ModalResult):
        super().__init__(f"modal run stopped at t = {result.t_fail:.6g} s: {result.status}")
        self.result = result


SNAPSHOT_STATIONS = 41       # centre-line points per beam of an elastic beam's snapshot


def _snapshot(system: System, opts: ModalOptions, data, hist, work, shapes_of):
    """Centre line and plastic strain of every beam at the state of the last accepted step.

    Stations are the beam ends, the plastic cell centres (41 points for an elastic grid-free
    beam) and the probe points; the plastic strain at a station is the largest |eps_p| of the
    cell column that holds it.
    """
    w, h = work[0], hist[0]
    level = data.level
    positions, strains, stations = [], [], []
    for b, bm in enumerate(system.beams):
        rec = data.beams[b]
        l = bm.length
        n1 = int(rec["n1"])
        x = np.concatenate([[0.0], (np.arange(n1) + 0.5) * l / n1, [l]]) if n1 else np.linspace(0, l, SNAPSHOT_STATIONS)
        x = np.unique(np.concatenate([x, rec["probe_x"]]))
        sh = shapes_of[b]
        phi1, _, phi2, _, _ = sh(x)
        p = w["p"][b]
        u1 = x + phi1 @ p
        if level >= stiffening.FIRST_ORDER:
            u1 -= 0.5 * np.einsum("j,aij,i->a", p, sh.foreshortening(x, opts.quadrature_points), p)
        u2 = phi2 @ p
        c, s = np.cos(w["theta"][b]), np.sin(w["theta"][b])
        positions.append(np.column_stack([w["r0"][b, 0] + c * u1 - s * u2, w["r0"][b, 1] + s * u1 + c * u2]))
        eps = np.zeros(len(x))
        if n1:
            column = np.abs(h["eps_p"][b, :int(rec["n2"]), :n1]).max(axis=0)
            eps = column[np.clip((x / l * n1).astype(int), 0, n1 - 1)]
        strains.append(eps)
        stations.append(x)
    return positions, strains, stations


def _without_round_off_twins(instants, duration):
    """Sorted, with instants closer than 1e-9 of the duration merged into the later (a zero step otherwise)."""
    kept = []
    for ts in sorted(set(instants)):
        if not kept or ts - kept[-1] > 1e-9 * duration:
            kept.append(ts)
        else:
            kept[-1] = max(kept[-1], ts)
    return kept


def simulate(system: System, duration: float, output_interval: float, options: ModalOptions | None = None,
             probes=(0.5,), progress=None, chunks: int = 100, raise_on_failure: bool = False,
             snapshot_times=()) -> ModalResult:
    """Run the modal model; a pure function of its inputs. ``progress(t, t_end)`` is called between chunks.

    ``snapshot_times``: instants at which the deformed centre lines and the plastic strain
    along every beam are kept (``result.snapshots``) for pictures.
    """
    opts = options or ModalOptions()
    probes = tuple(sorted(set((0.5,) + tuple(probes))))
    wall0 = time.perf_counter()
    data, hist, work, lay, shapes_of = build(system, opts, probes)
    ctx = (data, hist, work)
    y = initial_state(system, lay)
    atol = absolute_tolerances(opts, data, lay)
    n_samples = int(np.floor(duration / output_interval + 1e-9)) + 1
    t_samples = np.arange(n_samples) * output_interval
    ncol = beam_columns(len(probes)) * len(system.beams) + len(ENERGY_COLUMNS)
    rows = np.full((n_samples, ncol), np.nan)
    stats = np.zeros(3, np.int64)
    h_max = opts.max_step if opts.max_step > 0 else duration
    t, h, i_sample, status = 0.0, min(1e-5, output_interval), 0, integrators.OK
    commit(0.0, y, ctx)                       # the quasi-static axial state at rest
    stepper = None
    if opts.integrator == "radau":
        stepper = integrators.RadauStepper(rhs, commit, sample, ctx, 0.0, y, duration, opts.rtol, atol, h_max)
    explicit_advance = integrators.rk4_advance if opts.integrator == "rk4" else integrators.dopri5_advance
    wanted = sorted({float(ts) for ts in snapshot_times if 0.0 <= ts <= duration})
    # the explicit drivers land exactly on the pictures' instants and the end; the progress pauses
    # between them take the first step past them, so reporting progress does not change the steps
    landings = _without_round_off_twins(wanted + [duration], duration)
    pauses = _without_round_off_twins(list(duration * np.arange(1, chunks + 1) / chunks) + landings, duration)
    k1, memory, start = np.empty_like(y), np.empty(1), True      # carried between the driver's calls
    snaps = {"t": [], "position": [], "eps_p": [], "x_ref": None}
    for t_pause in pauses:
        if t_pause <= t:
            continue
        t_end = min(tl for tl in landings if tl >= t_pause - 1e-9 * duration)
        t_pause = min(t_pause, t_end)
        if stepper is None:
            status, t, h, i_sample = explicit_advance(
                ctx, t, y, h, t_pause, t_end, k1, memory, start, t_samples, i_sample, rows,
                opts.rtol, atol, h_max, 10**8, stats)
            start = False
        else:
            status, t, h, i_sample = stepper.advance(t_pause, y, t_samples, i_sample, rows, stats, 10**8)
        if progress is not None:
            progress(t, duration)
        if status != integrators.OK:
            break
        due = [ts for ts in wanted if ts <= t * (1 + 1e-12)]
        if due:
            wanted = wanted[len(due):]          # Radau steps past a stop: the picture is at its accepted time t
            positions, strains, stations = _snapshot(system, opts, data, hist, work, shapes_of)
            snaps["t"].append(t)
            snaps["position"].append(positions)
            snaps["eps_p"].append(strains)
            snaps["x_ref"] = stations
    wall = time.perf_counter() - wall0
    names = column_names(len(system.beams), probes)
    kept = rows[:i_sample]
    series = {name: kept[:, k].copy() for k, name in enumerate(names)}
    series["E_numerical"] = np.zeros(i_sample)
    series["E_total"] = sum(series[k] for k in ENERGY_COLUMNS)
    result = ModalResult(
        t=t_samples[:i_sample].copy(), series=series,
        stats={"wall_time": wall, "steps": int(stats[0]), "rejected_steps": int(stats[1]),
               "rhs_evaluations": int(stats[2]), "wall_per_simulated_second": wall / max(t, 1e-300)},
        status="ok" if status == integrators.OK else integrators.STATUS_TEXT[status],
        t_fail=None if status == integrators.OK else float(t),
        metadata={"model": "modal", "options": opts.as_dict(), "probes": list(probes),
                  "coordinates": {"dynamic": lay.n_dyn, "total": lay.n_min},
                  "E_grav datum": "global origin", "E_numerical": "not tracked (0): explicit Runge-Kutta has no designed dissipation; "
                                                   "RK4 damps unresolved axial vibration, ~1e-12 J in the paper's runs"})
    if snaps["t"]:
        result.snapshots = {"t": np.array(snaps["t"]), "x_ref": snaps["x_ref"],
                            "position": [np.array([p[b] for p in snaps["position"]]) for b in range(len(system.beams))],
                            "eps_p": [np.array([e[b] for e in snaps["eps_p"]]) for b in range(len(system.beams))],
                            "eps_p_meaning": "largest |eps_p| of the plastic cell column at each station"}
    if not result.ok and raise_on_failure:
        raise SimulationFailed(result)
    return result
