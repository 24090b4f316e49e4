"""From a System and ModalOptions to the arrays the compiled kernels read, and the run itself."""
from __future__ import annotations

import time
from collections import namedtuple
from dataclasses import dataclass, field

import numpy as np

from . import bases, integrators, joints, pacing, stiffening, validity
from .entry import commit, contiguous_rhs, sample
from .invariants import ShapeFunctions, beam_invariants
from .options import ModalOptions, OptionError
from .outputs import ENERGY_COLUMNS, row_width
from .records import (BEAM_FIELDS, HISTORY_FIELDS, LOAD_FIELDS, WORK_FIELDS, BeamData, History, LoadData,
                      ModelData, Work, allocate, kernel_records)
from .system import Clamp, Hinge, System

MAX_STEPS = 10**8           # accepted and rejected steps of a run: beyond them it fails as "step count exceeded"
PROBE_LAYERS = 200          # midpoint layers of a probe section: the elastic moment is exact to 1/200^2

# the records as namedtuples of arrays, for Python; the kernels' context holds the same arrays
Records = namedtuple("Records", ["data", "hist", "work", "sample_work"])
Records.__doc__ = """The model's records as namedtuples of arrays, for Python.

The kernels' context holds the same arrays.

Parameters
----------
data : records.ModelData
    The system, its beams and its loads.
hist : records.History
    The committed history.
work : records.Work
    The right-hand side's and commit's work record.
sample_work : records.Work
    The output samples' work record.
"""

LEVELS = {"none": stiffening.NONE, "first-order": stiffening.FIRST_ORDER, "full": stiffening.FULL}


@dataclass
class Layout:
    """Where each beam's coordinates sit in the minimal-coordinate vector.

    The integrated coordinates come first, beam by beam in the system's order (each free frame
    angle, then its dynamic modal coordinates); the quasi-static axial ones follow them.

    Parameters
    ----------
    n_dyn : int
        The integrated coordinates; the state y holds them and their rates.
    n_min : int
        All minimal coordinates, the quasi-static axial ones included.
    theta_index : numpy.ndarray
        Shape (nb,), int: each beam's frame angle's coordinate, -1 for a clamped beam.
    p_index : numpy.ndarray
        Shape (nb, n), int: each modal coordinate's place among the coordinates.
    n_axial : int
        Axial modes per beam.
    n_transverse : int
        Transverse shapes per beam: the modes and the shapes added beside them.
    n_added : int, optional
        Of those, the added static-correction and local shapes.
    """
    n_dyn: int
    n_min: int
    theta_index: np.ndarray
    p_index: np.ndarray
    n_axial: int
    n_transverse: int           # the modes and the shapes added beside them
    n_added: int = 0            # of which added (static-correction and local shapes)


def basis_of(system: System, opts: ModalOptions) -> bases.Enrichment | None:
    """The shapes the options add beside every beam's transverse modes (None: the paper's basis).

    Parameters
    ----------
    system : System
        The scene's beams, joints and loads, which say which static shapes apply.
    opts : ModalOptions
        ``static_correction``, ``local_functions``, the family and the mode count.

    Returns
    -------
    bases.Enrichment or None
        The same for every beam (one record layout), on a unit beam.
    """
    static = bases.static_loads(system, opts.transverse_family) if opts.static_correction else ()
    return bases.enrichment(opts.transverse_family, opts.transverse_modes, static, opts.local_functions)


def basis_metadata(opts: ModalOptions, extra: bases.Enrichment | None) -> dict:
    """The basis of every beam as a result's metadata: its modes, its added shapes, its size.

    Parameters
    ----------
    opts : ModalOptions
        The run's options (the mode counts).
    extra : bases.Enrichment or None
        The shapes added beside the modes (``basis_of``).

    Returns
    -------
    dict
        ``transverse_modes``, ``static_shapes`` (the loads whose shapes were kept), ``local_functions``
        (those kept), ``transverse_shapes`` (all of them) and ``size`` (the modal vector's length per beam).
    """
    if extra is None:
        return {"transverse_modes": opts.transverse_modes, "static_shapes": [], "local_functions": 0,
                "transverse_shapes": opts.transverse_modes, "size": opts.n_axial + opts.transverse_modes}
    return {"transverse_modes": opts.transverse_modes, "static_shapes": list(extra.kept_static),
            "local_functions": extra.kept_local, "transverse_shapes": opts.transverse_modes + extra.n_extra,
            "size": opts.n_axial + opts.transverse_modes + extra.n_extra}


def _layout(system: System, opts: ModalOptions, order, extra=None) -> Layout:
    nb = len(system.beams)
    na, nt = opts.n_axial, opts.transverse_modes + (extra.n_extra if extra is not None else 0)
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
    return Layout(n_dyn, k, theta_index, p_index, na, nt, nt - opts.transverse_modes)


def build(system: System, opts: ModalOptions, probes=(0.5,)):
    """Every array the kernels read, made from a system and the options.

    Parameters
    ----------
    system : System
        The beams, joints, loads and gravity.
    opts : ModalOptions
        The model's options.
    probes : tuple of float, optional
        Probe points as fractions of the length, sorted.

    Returns
    -------
    ctx : tuple
        The kernels' context (``records.kernel_records``): ModelData, History, and the right-hand
        side's and the samples' Work, as the kernels see them.
    records : Records
        The same records as namedtuples of arrays, for Python.
    layout : Layout
        Where each beam's coordinates sit.
    shapes : list of invariants.ShapeFunctions
        Each beam's shape functions.

    Raises
    ------
    OptionError
        When the plastic grid has too few cell columns for the transverse shapes
        (``too_few_columns``) or puts local functions' knots inside cells (``columns_off_the_knots``).
    ValueError
        When a beam has no joint holding its first end, or hinges close a loop (``System.order``).
    """
    nb = len(system.beams)
    order = system.order()
    extra = basis_of(system, opts)
    lay = _layout(system, opts, order, extra)
    n = lay.n_axial + lay.n_transverse
    level = LEVELS[opts.stiffening]
    plastic = [bool(bm.plastic and opts.plasticity == "fibre-grid") for bm in system.beams]
    # an elastic beam does no fibre work (n1 = 0 in its data)
    n1, n2 = opts.grid if any(plastic) else (1, 1)
    # one layer sits on the neutral axis and carries no bending plastic strain: nothing to alias
    if any(plastic) and n2 > 1 and n1 <= lay.n_transverse:
        raise OptionError("grid", too_few_columns(n1, lay.n_transverse, "transverse shapes" if lay.n_added else
                                                  "transverse modes"))
    if any(plastic) and n2 > 1 and opts.local_functions and n1 % (2 * opts.local_functions):
        raise OptionError("grid", columns_off_the_knots(n1, opts.local_functions))
    nq = opts.gauss_points if level == stiffening.FULL else 1
    # the full kinematics' rule: with local functions a composite one, of as many nodes on every beam
    xq_unit = (ShapeFunctions(1.0, lay.n_axial, opts.transverse_modes, opts.axial_family, opts.transverse_family,
                              extra).rule(nq)[0] if level == stiffening.FULL else np.zeros(1))
    nq = len(xq_unit)
    P, nl = len(probes), PROBE_LAYERS
    n_alg = lay.n_min - lay.n_dyn
    sizes = dict(beams=nb, modes=n, coords=lay.n_min, quad=nq, columns=n1, layers=n2, probes=P,
                 probe_layers=nl, probe_fibres=nl + 2, frame=3 + n, algebraic=max(n_alg, 1),
                 state=2 * lay.n_dyn, loads=len(system.loads), stations=len(validity.STATIONS))
    bd = allocate(BeamData, BEAM_FIELDS, sizes)
    shapes_of = []
    for b, bm in enumerate(system.beams):
        l = bm.length
        sh = ShapeFunctions(l, lay.n_axial, opts.transverse_modes, opts.axial_family, opts.transverse_family, extra)
        shapes_of.append(sh)
        inv = beam_invariants(bm, sh, opts.gauss_points, opts.foreshortening_points)
        bd.length[b], bd.m[b], bd.E1[b], bd.J11[b] = l, inv.m, inv.E1, inv.J11
        bd.E[b], bd.EI[b] = bm.youngs_modulus, bm.youngs_modulus * bm.second_moment
        bd.sigma_y[b], bd.hardening[b] = bm.yield_stress or 0.0, bm.hardening_modulus
        bd.plastic[b], bd.theta_index[b], bd.p_index[b] = plastic[b], lay.theta_index[b], lay.p_index[b]
        bd.n_quad[b] = nq if level == stiffening.FULL else 0
        bd.n1[b], bd.n2[b] = (n1, n2) if plastic[b] else (0, 0)
        bd.n_probes[b], bd.n_layers[b] = P, nl
        for k in ("Y1", "Y2", "Z11", "Z12", "C", "D", "K", "H_tip"):
            getattr(bd, k)[b] = getattr(inv, k)
        bd.W_sum[b], bd.W_skew[b] = inv.W11 + inv.W22, inv.W12 - inv.W21
        bd.N_sym[b] = inv.N + inv.N.transpose(1, 0, 2)
        phi1, _, phi2, dphi2, _ = sh(np.array([0.0, l]))
        bd.phi1_root[b], bd.phi1_tip[b] = phi1
        bd.phi2_root[b], bd.phi2_tip[b] = phi2
        bd.dphi2_root[b], bd.dphi2_tip[b] = dphi2
        if level == stiffening.FULL:
            x, w = sh.rule(opts.gauss_points)
            bd.xq[b], bd.wq_mu[b] = x, w * bm.mass_per_length
            bd.phi1q[b], _, bd.phi2q[b], _, _ = sh(x)
            bd.Hq[b] = sh.foreshortening(x, opts.foreshortening_points)
        if plastic[b]:
            _, dphi1, _, _, ddphi2 = sh((np.arange(n1) + 0.5) * l / n1)
            bd.cell_dphi1[b], bd.cell_ddphi2[b] = dphi1.T, ddphi2.T
            bd.cell_y[b] = (np.arange(n2) + 0.5) * bm.height / n2 - bm.height / 2
            bd.cell_dV[b] = bm.width * (l / n1) * (bm.height / n2)
        xp = np.asarray(probes, float) * l
        bd.probe_x[b] = xp
        bd.probe_phi1[b], bd.probe_dphi1[b], bd.probe_phi2[b], _, bd.probe_ddphi2[b] = sh(xp)
        bd.probe_H[b] = sh.foreshortening(xp, opts.foreshortening_points)
        _, bd.station_dphi1[b], bd.station_phi2[b], bd.station_dphi2[b], _ = sh(validity.STATIONS * l)
        dy = bm.height / nl
        bd.probe_y[b] = np.concatenate([(np.arange(nl) + 0.5) * dy - bm.height / 2, [-bm.height / 2, bm.height / 2]])
        bd.probe_layer_w[b] = bm.width * dy
        j = system.root_joint(b)
        # in the order of their columns: the reduced system's lower triangle is then each row's first ones
        selected = sorted(([] if isinstance(j, Clamp) else [(2, lay.theta_index[b])]) + [
            (3 + m, lay.p_index[b, m]) for m in range(n)], key=lambda row_column: row_column[1])
        bd.n_selected[b] = len(selected)
        bd.selected_rows[b, :len(selected)] = [i for i, _ in selected]
        bd.selected_columns[b, :len(selected)] = [c for _, c in selected]
        bd.parent[b] = -1
        if isinstance(j, Hinge):
            bd.root_kind[b], bd.parent[b] = joints.HINGE, j.parent
        elif isinstance(j, Clamp):
            bd.root_kind[b], bd.root_at[b] = joints.CLAMP, j.at
            bd.rot_kind[b], bd.rot_params[b] = j.rotation.code(), j.rotation.parameters()
        else:
            bd.root_kind[b], bd.root_at[b] = joints.PIN, j.at
    for b in order:
        # the columns where a hinged beam's origin rows of T can be non-zero: its ancestors' coordinates
        if bd.root_kind[b] == joints.HINGE:
            parent = bd.parent[b]
            own = list(bd.p_index[parent]) + ([int(bd.theta_index[parent])] if bd.theta_index[parent] >= 0 else [])
            columns = sorted(set(bd.dense_columns[parent, :bd.n_dense[parent]]) | set(own))
            bd.n_dense[b] = len(columns)
            bd.dense_columns[b, :len(columns)] = columns
    loads = allocate(LoadData, LOAD_FIELDS, sizes)
    for i, ld in enumerate(system.loads):
        loads.beam[i], loads.at_tip[i], loads.force[i], loads.moment[i], loads.ramp[i] = (
            ld.beam, int(ld.end == "tip"), ld.force, ld.moment, ld.ramp_time)
    Kaa = np.zeros((n_alg, n_alg))
    for b in range(nb):
        if n_alg:
            idx = lay.p_index[b, :lay.n_axial] - lay.n_dyn
            Kaa[np.ix_(idx, idx)] = bd.K[b, :lay.n_axial, :lay.n_axial]
    # two work records: the right-hand side and commit use the first, output samples the second, so a
    # sample taken between a step's last stage and its commit leaves that stage's state for commit
    works = tuple(allocate(Work, WORK_FIELDS, sizes) for _ in range(2))
    for w in works:
        w.solved_t[0] = np.nan
    hist = allocate(History, HISTORY_FIELDS, sizes)
    data = ModelData(beams=bd, loads=loads, order=np.asarray(order, np.int64),
                     gravity=np.asarray(system.gravity, float), Kaa_inv=np.linalg.inv(Kaa) if n_alg else np.zeros((1, 1)),
                     level=level, n_dyn=lay.n_dyn, n_modes=n, n_loads=len(system.loads),
                     quasi_static_passes=opts.quasi_static_iterations)
    return kernel_records(data, hist, *works), Records(data, hist, *works), lay, shapes_of


def too_few_columns(n1: int, modes: int, what: str = "transverse modes") -> str:
    """Why a grid of n1 cell columns cannot carry this many transverse modes, and what to give instead.

    The plastic force samples each mode's curvature at the n1 column centres: the midpoint rule of
    sin(i pi x / l) sin(j pi x / l) is exact unless i + j is a multiple of 2 n1, which two of n modes
    reach once n1 <= n. A yielded section's tangent stiffness then exceeds the elastic stiffness in
    the aliased direction and the run diverges (the elasto-plastic pendulum: step collapse within
    ms for n1 = n, a valid run for n1 = n + 1; tests/test_option_corners.py).

    Parameters
    ----------
    n1 : int
        The grid's cell columns.
    modes : int
        The transverse shapes per beam.
    what : str, optional
        What the message calls them: "transverse modes", or "transverse shapes" for an augmented basis.

    Returns
    -------
    str
        The refusal's message, naming the grid and what to give instead.
    """
    count = "transverse_modes" if what == "transverse modes" else "their number"
    return (f"[{n1}, n2]: {n1} cell columns cannot carry {modes} {what}' plastic curvature (the "
            f"column midpoints alias the products of the highest modes and a yielding section turns "
            f"unstable); give n1 > {count} ({modes + 1} or more; about 8 per mode resolve a "
            f"plastic zone), or fewer {what}")


def columns_off_the_knots(n1: int, local: int) -> str:
    """Why n1 cell columns cannot carry ``local`` local functions, and what to give instead.

    Parameters
    ----------
    n1 : int
        The grid's cell columns.
    local : int
        The local functions per beam.

    Returns
    -------
    str
        The refusal's text, naming the next column count that carries them.

    Notes
    -----
    The local functions' curvature is piecewise linear with knots at (j + 1/2) l / N; a cell column
    that holds a knot samples the curvature's peak at its midpoint, which overestimates the integral of
    its square, so a fully yielded section's tangent exceeds the elastic stiffness and the run diverges
    (the elasto-plastic pendulum with 10 modes: step collapse by 0.03 s for N = 8 on 40 columns and N = 16
    on 80, a valid run on 32, 48, 64 and 96; docs/bases.md). With n1 a multiple of 2 N every knot is a
    cell boundary and the curvature is linear within each cell, whose midpoint rule then underestimates.
    """
    return (f"[{n1}, n2]: {n1} cell columns put the knots of {local} local functions inside cells, where the "
            f"midpoint rule overestimates their curvature and a yielding section turns unstable; give n1 a "
            f"multiple of 2 * local_functions = {2 * local} (the next is {2 * local * -(-n1 // (2 * local))}), "
            f"or another number of local functions")


def absolute_tolerances(opts: ModalOptions, data, lay: Layout) -> np.ndarray:
    """The absolute tolerance of every component of y = [dynamic coordinates, their rates].

    Everything takes ``atol`` except, with ``velocity_atol = "mode-frequency"``, the modal rates,
    which take ``atol`` times their coordinate's frequency on a fixed frame; an augmented basis's
    coordinates take the frequencies of its reduced (K, M) eigenproblem (``bases.coordinate_frequencies``).

    Parameters
    ----------
    opts : ModalOptions
        ``atol`` and ``velocity_atol``.
    data : records.ModelData
        The model's records (each beam's K and modal mass).
    lay : Layout
        Where each beam's coordinates sit.

    Returns
    -------
    numpy.ndarray
        Shape (2 n_dyn,): the tolerances (m, rad, m/s, rad/s).
    """
    atol = np.full(2 * lay.n_dyn, opts.atol)
    if opts.velocity_atol == "mode-frequency":
        bd = data.beams
        augmented = lay.n_added > 0
        for b in range(bd.length.shape[0]):
            omega = bases.coordinate_frequencies(bd.K[b], bd.W_sum[b], lay.n_axial, augmented)
            for m, k in enumerate(bd.p_index[b]):
                if k < lay.n_dyn:
                    atol[lay.n_dyn + k] = opts.atol * omega[m]
    return atol


def initial_state(system: System, lay: Layout) -> np.ndarray:
    """The state at t = 0: the free frames' initial angles and rates, every modal coordinate zero.

    Parameters
    ----------
    system : System
        Its ``initial_angles`` and ``initial_angular_velocities`` (empty: zeros).
    lay : Layout
        Where each beam's coordinates sit.

    Returns
    -------
    numpy.ndarray
        Shape (2 n_dyn,): y = [dynamic coordinates, their rates]; a clamped beam's entries are not in it.
    """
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
    """The results' columns of a sample's row, in the row's order.

    Parameters
    ----------
    n_beams : int
        The number of beams.
    probes : sequence of float
        Probe points as fractions of the length; 0.5 is named "mid", any other x "at_<x>".

    Returns
    -------
    list of str
        Per beam i (from 1): theta_i, omega_i, per probe w, M, eps_p_bot and eps_p_top, then
        x_tip_i and y_tip_i; then ``outputs.ENERGY_COLUMNS``.
    """
    names = []
    for i in range(1, n_beams + 1):
        names += [f"theta_{i}", f"omega_{i}"]
        for x in probes:
            tag = "mid" if x == 0.5 else f"at_{x:g}"
            names += [f"w_{tag}_{i}", f"M_{tag}_{i}", f"eps_p_bot_{i}" if x == 0.5 else f"eps_p_bot_{tag}_{i}",
                      f"eps_p_top_{i}" if x == 0.5 else f"eps_p_top_{tag}_{i}"]
        names += [f"x_tip_{i}", f"y_tip_{i}"]
    return names + list(ENERGY_COLUMNS)


@dataclass
class ModalResult:
    """What a modal run (``simulate``) or static solve (``statics.solve_static``) gives.

    Parameters
    ----------
    t : numpy.ndarray
        Shape (n_samples,): the output times (s), or the step fractions of a static solve.
    series : dict
        Each column of ``column_names`` (with E_total and E_numerical, or load_factor for a
        static solve) as an array of shape (n_samples,), in SI units (rad, rad/s, m, N m, J).
    stats : dict
        Wall time (s), steps, rejected steps, right-hand sides (or Newton iterations) and the
        wall time per simulated second.
    status : str, optional
        "ok", or why and where the run stopped.
    t_fail : float or None, optional
        The time the run stopped at when it did not end well; None for a run that did.
    metadata : dict, optional
        The model, its options, probes, validity, coordinates and basis.
    snapshots : dict or None, optional
        At the ``snapshot_times``: t, each beam's stations x_ref (m), position (samples,
        stations, 2) (m) and eps_p (samples, stations), the largest |eps_p| of the cell column
        at each station; None when none were asked for.
    validity : str, optional
        "valid", or which stated limit was first exceeded and when (``validity.Violation.text``),
        or why a failed run has no valid answer beyond its end.
    violation : dict or None, optional
        The same as data: t, quantity, value and limit; or t and reason for a failure; None when valid.
    """
    t: np.ndarray
    series: dict
    stats: dict
    status: str = "ok"
    t_fail: float | None = None
    metadata: dict = field(default_factory=dict)
    snapshots: dict | None = None
    validity: str = "valid"             # or which stated limit was first exceeded, when (validity.py)
    violation: dict | None = None       # the same as data: t, quantity, value, limit; or t, reason for a failure

    @property
    def ok(self) -> bool:
        """Whether the run ended well (status "ok")."""
        return self.status == "ok"


class SimulationFailed(RuntimeError):
    """The run stopped early; ``result`` holds everything computed up to ``result.t_fail``.

    Parameters
    ----------
    result : ModalResult
        The run's result, up to where it stopped.
    """

    def __init__(self, result: ModalResult):
        super().__init__(f"modal run stopped at t = {result.t_fail:.6g} s: {result.status}")
        self.result = result


SNAPSHOT_STATIONS = 41       # centre-line points per beam of an elastic beam's snapshot


def _snapshot(system: System, opts: ModalOptions, data, hist, w, shapes_of):
    """Centre line and plastic strain of every beam at the state of the last accepted step.

    Stations are the beam ends, the plastic cell centres (41 points for an elastic grid-free
    beam) and the probe points; the plastic strain at a station is the largest |eps_p| of the
    cell column that holds it.
    """
    bd, level = data.beams, data.level
    positions, strains, stations = [], [], []
    for b, bm in enumerate(system.beams):
        l = bm.length
        n1 = int(bd.n1[b])
        x = np.concatenate([[0.0], (np.arange(n1) + 0.5) * l / n1, [l]]) if n1 else np.linspace(0, l, SNAPSHOT_STATIONS)
        x = np.unique(np.concatenate([x, bd.probe_x[b]]))
        sh = shapes_of[b]
        phi1, _, phi2, _, _ = sh(x)
        p = w.p[b]
        u1 = x + phi1 @ p
        if level >= stiffening.FIRST_ORDER:
            u1 -= 0.5 * np.einsum("j,aij,i->a", p, sh.foreshortening(x, opts.foreshortening_points), p)
        u2 = phi2 @ p
        c, s = np.cos(w.theta[b]), np.sin(w.theta[b])
        positions.append(np.column_stack([w.r0[b, 0] + c * u1 - s * u2, w.r0[b, 1] + s * u1 + c * u2]))
        eps = np.zeros(len(x))
        if n1:
            column = np.abs(hist.eps_p[b, :int(bd.n2[b]), :n1]).max(axis=0)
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
    """Run the modal model; a pure function of its inputs.

    A run that fails (its step size collapses, its step count exceeds ``MAX_STEPS``, its
    right-hand side is not finite) has a validity that says so, "invalid from t = ... s: <the
    reason>", unless a stated limit was exceeded before, which its validity names instead.

    Parameters
    ----------
    system : System
        The beams, joints, loads, gravity and initial state.
    duration : float
        Simulated time (s).
    output_interval : float
        Time between output samples (s); samples at 0, output_interval, ... up to ``duration``.
    options : ModalOptions, optional
        The model's options (``ModalOptions()`` if not given).
    probes : tuple of float, optional
        Probe points as fractions of the length; the midspan (0.5) is always one.
    progress : callable or None, optional
        ``progress(t, t_end)``, called at ``chunks`` pauses of the run, evenly spaced in simulated
        time, and between them about every quarter second of wall time: the compiled calls are
        sized by their measured cost per step (``pacing``). One that raises StopIteration
        (scipy.optimize's convention for a callback that ends a minimisation) stops the run there:
        the result holds the samples up to that t, with status "stopped at t = ... s by the
        caller" and t_fail = t. Raised at the end of the run, it changes nothing. Neither the
        pauses nor the reports change the steps taken.
    chunks : int, optional
        The progress pauses (none without ``progress``).
    raise_on_failure : bool, optional
        Raise SimulationFailed when the run fails or stops when invalid (not when the caller stops it).
    snapshot_times : sequence of float, optional
        Instants (s) at which the deformed centre lines and the plastic strain along every beam
        are kept (``result.snapshots``) for pictures; the explicit driver lands on each.

    Returns
    -------
    ModalResult
        The samples up to where the run ended, its stats, status, validity and metadata.

    Raises
    ------
    SimulationFailed
        With ``raise_on_failure``, when the run did not end well; its ``result`` holds what was computed.
    OptionError
        When the options do not fit the system (``build``).
    """
    opts = options or ModalOptions()
    probes = tuple(sorted(set((0.5,) + tuple(probes))))
    wall0 = time.perf_counter()
    ctx, arrays, lay, shapes_of = build(system, opts, probes)
    y = initial_state(system, lay)
    atol = absolute_tolerances(opts, arrays.data, lay)
    n_samples = int(np.floor(duration / output_interval + 1e-9)) + 1
    t_samples = np.arange(n_samples) * output_interval
    rows = np.full((n_samples, row_width(len(system.beams), len(probes))), np.nan)
    stats = np.zeros(3, np.int64)
    h_max = opts.max_step if opts.max_step > 0 else duration
    t, i_sample, status = 0.0, 0, integrators.OK
    commit(0.0, y, ctx)                       # the quasi-static axial state at rest
    if opts.integrator == "radau":
        stepper = integrators.RadauStepper(contiguous_rhs, commit, sample, ctx, 0.0, y, duration, opts.rtol, atol, h_max)
    else:
        method, ctl, ctl_state, state = integrators.explicit_integrator(opts.integrator, 0.0, y,
                                                                        min(1e-5, output_interval))
        integrators.begin(ctx, state, stats)
    wanted = sorted({float(ts) for ts in snapshot_times if 0.0 <= ts <= duration})
    # the explicit driver lands exactly on the pictures' instants and the end; the progress pauses
    # between them take the first step past them, so reporting progress does not change the steps
    landings = _without_round_off_twins(wanted + [duration], duration)
    # without a progress callback there is nothing to pause for (a compiled call costs its arguments' typing)
    reports = list(duration * np.arange(1, chunks + 1) / chunks) if progress is not None else []
    checks = list(duration * np.arange(1, validity.CHECKS + 1) / validity.CHECKS) if opts.on_invalid == "stop" else []
    pauses = _without_round_off_twins(reports + checks + landings, duration)
    names = column_names(len(system.beams), probes)
    monitor = validity.Monitor(names, [bm.length for bm in system.beams], validity.conserves_energy(system))
    invalid = False
    snaps = {"t": [], "position": [], "eps_p": [], "x_ref": None}
    stopped = False
    # without a progress callback nothing can stop the run between pauses: one call per look
    pacer = pacing.Pacer(validity.STEPS_PER_CHECK) if progress is not None else None
    reports = pacing.Reports()

    def taken():
        return int(stats[0] + stats[1])

    def call(t_pause, t_end, n):
        """At most n steps towards t_pause: (status, t reached, samples taken)."""
        if opts.integrator == "radau":
            status, t, _, i = stepper.advance(t_pause, y, t_samples, i_sample, rows, stats, n)
            return status, t, i
        status, i = integrators.advance(ctx, method, ctl, ctl_state, state, t_pause, t_end, t_samples, i_sample,
                                        rows, opts.rtol, atol, h_max, n, stats)
        return status, float(state.t[0]), i

    for t_pause in pauses:
        if t_pause <= t:
            continue
        t_end = min(tl for tl in landings if tl >= t_pause - 1e-9 * duration)
        t_pause = min(t_pause, t_end)
        # towards t_pause, with a look at the samples every STEPS_PER_CHECK steps (at the same steps
        # in every run, so that a run that stops when invalid stops at the same sample) and, with a
        # progress callback, in calls of about pacing.TARGET s of work, a report between them when due
        look_at = taken() + min(validity.STEPS_PER_CHECK, MAX_STEPS - taken())
        while True:
            n = look_at - taken() if pacer is None else pacer.steps(look_at - taken())
            before = taken()
            (status, t, i_sample), seconds = pacing.timed(call, t_pause, t_end, n)
            if pacer is not None:
                pacer.took(taken() - before, seconds)
            if status != integrators.TOO_MANY_STEPS or taken() >= look_at:
                monitor.rows(t_samples[:i_sample], rows)
                invalid = monitor.first is not None and opts.on_invalid == "stop"
                if invalid or not (status == integrators.TOO_MANY_STEPS and taken() < MAX_STEPS):
                    break
                look_at = taken() + min(validity.STEPS_PER_CHECK, MAX_STEPS - taken())
            if progress is not None and reports.due():
                try:
                    progress(t, duration)
                except StopIteration:
                    stopped = t < duration
                reports.made()
                if stopped:
                    status = integrators.OK         # the call only paused: the run is fine up to t
                    break
        if stopped:
            break
        if progress is not None:
            try:
                progress(t, duration)
            except StopIteration:
                stopped = t < duration
            reports.made()
        if invalid or status != integrators.OK:
            break
        due = [ts for ts in wanted if ts <= t * (1 + 1e-12)]
        if due:
            wanted = wanted[len(due):]          # Radau steps past a stop: the picture is at its accepted time t
            positions, strains, stations = _snapshot(system, opts, arrays.data, arrays.hist, arrays.work, shapes_of)
            snaps["t"].append(t)
            snaps["position"].append(positions)
            snaps["eps_p"].append(strains)
            snaps["x_ref"] = stations
        if stopped:
            break
    monitor.rows(t_samples[:i_sample], rows)    # the samples of a call a stop came after
    validity_text = monitor.text
    violation = None if monitor.first is None else monitor.first.as_dict()
    if status != integrators.OK and not invalid and monitor.first is None:
        # a run that failed before any stated limit was exceeded: no valid answer beyond t
        validity_text = f"invalid from t = {t:.6g} s: {integrators.STATUS_TEXT[status]}"
        violation = {"t": float(t), "reason": integrators.STATUS_TEXT[status]}
    wall = time.perf_counter() - wall0
    kept = rows[:i_sample]
    series = {name: kept[:, k].copy() for k, name in enumerate(names)}
    series["E_numerical"] = np.zeros(i_sample)
    series["E_total"] = sum(series[k] for k in ENERGY_COLUMNS)
    result = ModalResult(
        t=t_samples[:i_sample].copy(), series=series,
        stats={"wall_time": wall, "steps": int(stats[0]), "rejected_steps": int(stats[1]),
               "rhs_evaluations": int(stats[2]), "wall_per_simulated_second": wall / max(t, 1e-300)},
        status=(f"stopped: {monitor.text}" if invalid else integrators.STATUS_TEXT[status] if status != integrators.OK
                else f"stopped at t = {t:.6g} s by the caller" if stopped else "ok"),
        t_fail=float(t) if status != integrators.OK or stopped or invalid else None, validity=validity_text,
        violation=violation,
        metadata={"model": "modal", "options": opts.as_dict(), "probes": list(probes), "validity": validity_text,
                  "coordinates": {"dynamic": lay.n_dyn, "total": lay.n_min},
                  "basis": basis_metadata(opts, shapes_of[0].enrichment),
                  "E_grav datum": "global origin", "E_numerical": "not tracked (0): explicit Runge-Kutta has no designed dissipation; "
                                                   "RK4 damps unresolved axial vibration, ~1e-12 J in the paper's runs"})
    if snaps["t"]:
        result.snapshots = {"t": np.array(snaps["t"]), "x_ref": snaps["x_ref"],
                            "position": [np.array([p[b] for p in snaps["position"]]) for b in range(len(system.beams))],
                            "eps_p": [np.array([e[b] for e in snaps["eps_p"]]) for b in range(len(system.beams))],
                            "eps_p_meaning": "largest |eps_p| of the plastic cell column at each station"}
    if not result.ok and not stopped and raise_on_failure:
        raise SimulationFailed(result)
    return result
