"""Dynamic checks of fem_reference against analytic and independent solutions."""
import numpy as np
import pytest
import scipy.linalg as sla
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.special import ellipk

from fem_reference import (Beam, Clamp, FEOptions, Hinge, Pin, SimulationError, System, simulate,
                           write_xdmf)
from fem_reference.assembly import Model

STEEL = dict(length=1.0, width=0.004, height=0.004, youngs_modulus=2.1e11, density=7800.0)


def _linear_frequencies(model, extra_fixed=()):
    K = model.dense_tangent(model.q0)[1]
    M = model.dense_mass(model.q0)
    fixed = set(model.fixed_dofs.tolist()) | set(extra_fixed)
    free = np.array([i for i in range(model.ndof) if i not in fixed])
    lam = sla.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True)
    return np.sqrt(np.abs(lam[lam > 1e-6]))


def test_mass_matrix_is_exact_for_rigid_motion():
    beam = Beam(**STEEL)
    model = Model(System([beam], [], initial_angles=[2.4]), FEOptions(elements_per_beam=7))
    M = model.dense_mass(model.q0)
    mu, l = beam.mass_per_length, beam.length
    # rigid rotation about the root: v = omega x n, theta_dot = omega
    n = np.array([-np.sin(2.4), np.cos(2.4)])
    v = np.zeros(model.ndof)
    for k, x in enumerate(model.node_x[0]):
        d = model.node_dofs[0][k]
        v[d[:2]] = x * n
        v[d[2]] = 1.0
    assert 0.5 * v @ M @ v == pytest.approx(0.5 * mu * l ** 3 / 3, rel=1e-12)
    u = np.zeros(model.ndof)
    u[model.node_dofs[0][:, 0]] = 1.0
    assert u @ M @ u == pytest.approx(mu * l, rel=1e-12)


def test_simply_supported_frequencies():
    beam = Beam(**STEEL)
    EI, mu = beam.youngs_modulus * beam.second_moment, beam.mass_per_length
    model = Model(System([beam], [Pin(0)], gravity=(0, 0)), FEOptions(elements_per_beam=20))
    tip_y = int(model.node_dofs[0][-1, 1])
    w = _linear_frequencies(model, [tip_y])
    exact = np.array([(k * np.pi) ** 2 * np.sqrt(EI / mu) for k in range(1, 5)])
    bending = np.array([w[np.argmin(np.abs(w - e))] for e in exact])
    # cubic consistent inertia: error O((k pi / n)^4), 3e-6 for mode 1 and 2e-4 for mode 4
    # at n = 20 (the axial modes are far above: c pi / l ~ 1.6e4 rad/s)
    assert np.all(np.abs(bending / exact - 1) < 3e-6 * np.arange(1, 5) ** 4)


def test_cantilever_frequencies():
    beam = Beam(**STEEL)
    EI, mu, l = beam.youngs_modulus * beam.second_moment, beam.mass_per_length, beam.length
    model = Model(System([beam], [Clamp(0)], gravity=(0, 0)), FEOptions(elements_per_beam=20))
    w = _linear_frequencies(model)
    roots = [brentq(lambda x: np.cos(x) * np.cosh(x) + 1, (k - 0.5) * np.pi - 0.5 + (k == 1) * 0.3,
                    (k - 0.5) * np.pi + 0.5) for k in range(1, 5)]
    exact = np.array([r ** 2 * np.sqrt(EI / (mu * l ** 4)) for r in roots])
    assert roots[0] == pytest.approx(1.8751040687, rel=1e-9)
    bending = np.array([w[np.argmin(np.abs(w - e))] for e in exact])
    # same O(h^4) bound as above
    assert np.all(np.abs(bending / exact - 1) < 3e-6 * np.arange(1, 5) ** 4)


def test_cantilever_vibration_period_in_time():
    beam = Beam(**STEEL)
    EI, mu, l = beam.youngs_modulus * beam.second_moment, beam.mass_per_length, beam.length
    omega1 = 1.8751040687 ** 2 * np.sqrt(EI / (mu * l ** 4))
    T1 = 2 * np.pi / omega1
    # a weak gravity switched on at t = 0 makes a linear step response, mostly mode 1
    system = System([beam], [Clamp(0)], gravity=(0.0, -0.01))
    dt = T1 / 400
    res = simulate(system, 6 * T1, 4 * dt, FEOptions(elements_per_beam=16, dt=dt, rho_inf=1.0))
    assert res.ok
    t, w = res.t, res.series["w_mid_1"]
    # fit w = a + b cos(omega t) + c sin(omega t) + (mode 2 terms) over omega
    omega2 = 4.6940911330 ** 2 * np.sqrt(EI / (mu * l ** 4))

    def misfit(om):
        A = np.column_stack([np.ones_like(t), np.cos(om * t), np.sin(om * t),
                             np.cos(omega2 * t), np.sin(omega2 * t)])
        coef = np.linalg.lstsq(A, w, rcond=None)[0]
        return np.sum((A @ coef - w) ** 2)

    grid = np.linspace(0.97, 1.03, 601) * omega1
    om = grid[np.argmin([misfit(g) for g in grid])]
    # trapezoidal rule (rho_inf = 1) lengthens the period by (omega dt)^2/12 = 2e-5; the
    # grid spacing is 1e-4 omega1
    assert om == pytest.approx(omega1, rel=3e-4)


# stiff limit: E so large that the release excites bending only at omega dt >> 1, where
# rho_inf = 0.5 damps it within a few steps (E = 2.1e14 leaves a 500 Hz ripple in omega)
RIGID = {**STEEL, "youngs_modulus": 2.1e17}


def test_rigid_pendulum_period():
    beam = Beam(**RIGID)
    g, l = 9.81, beam.length
    system = System([beam], [Pin(0)], gravity=(0.0, -g))
    # released horizontal from rest: amplitude 90 degrees, k^2 = sin^2(45 deg) = 1/2
    T = 4 * np.sqrt(2 * l / (3 * g)) * ellipk(0.5)
    dt = 1e-4
    res = simulate(system, 0.6 * T, dt, FEOptions(elements_per_beam=8, dt=dt, rho_inf=0.5))
    assert res.ok
    t, om, th = res.t, res.series["omega_1"], res.series["theta_1"]
    # omega returns to zero at the opposite horizontal, t = T/2
    i = np.flatnonzero((t[:-1] > 0.3 * T) & (om[:-1] < 0) & (om[1:] >= 0))[0]
    t_half = t[i] - om[i] * (t[i + 1] - t[i]) / (om[i + 1] - om[i])
    # the consistent inertia is exact for the rigid rod; what remains is the O(dt^2)
    # integration error (~1e-7) and the deformation under E = 2.1e17 (~1e-9)
    assert t_half == pytest.approx(T / 2, rel=1e-5)
    assert th.min() == pytest.approx(-np.pi, abs=2e-4)


def test_elastic_pendulum_energy_balance():
    beam = Beam(**STEEL)
    system = System([beam], [Pin(0)])
    res = simulate(system, 1.0, 1e-3, FEOptions(rho_inf=1.0))
    assert res.ok
    s = res.series
    scale = np.max(s["E_kin"])
    parts = s["E_kin"] + s["E_grav"] + s["E_elastic"] + s["E_plastic"] + s["E_numerical"]
    assert np.allclose(parts, s["E_total"], rtol=0, atol=1e-12 * scale)
    # rho_inf = 1: the trapezoidal rule conserves energy up to its O(dt^2) error on the
    # nonlinear terms; a wrong inertia force (e.g. missing gyroscopic part) would drift
    # by percent
    assert np.max(np.abs(s["E_numerical"])) < 1e-6 * scale
    assert np.max(np.abs(s["E_total"] - s["E_total"][0])) < 1e-12 * scale


def test_elastoplastic_pendulum_energy_balance():
    beam = Beam(**STEEL, yield_stress=5e6)
    res = simulate(System([beam], [Pin(0)]), 1.0, 1e-3, FEOptions(rho_inf=1.0))
    assert res.ok
    s = res.series
    Ep = s["E_plastic"]
    assert Ep[-1] > 1e-4                      # yielding dissipates
    assert np.all(np.diff(Ep) >= -1e-15)       # perfect plasticity only dissipates
    # the energy balance closes with a numerical part small against the dissipation
    # (the step-end return map meets the trapezoidal rule at O(dt) per yield episode)
    assert np.max(np.abs(s["E_numerical"])) < 1e-2 * Ep[-1]
    assert np.max(np.abs(s["eps_p_bot_1"])) > 0 and np.max(np.abs(s["eps_p_top_1"])) > 0


def test_free_spinning_beam_many_turns():
    beam = Beam(**STEEL)
    omega0 = 20.0
    system = System([beam], [], gravity=(0.0, 0.0), initial_angles=[0.3],
                    initial_angular_velocities=[omega0])
    res = simulate(system, 3.0, 1e-2, FEOptions(elements_per_beam=10, dt=2e-4))
    assert res.ok
    th = res.series["theta_1"]
    # about 9.5 turns: the chord angle must stay continuous and follow omega0 t; the
    # rigid start about the root excites slight bending that wobbles the chord by ~1e-4
    assert th[-1] > 0.3 + 18 * np.pi
    assert np.max(np.abs(th - (0.3 + omega0 * res.t))) < 1e-3
    assert np.max(np.abs(res.series["omega_1"] - omega0)) < 0.1
    scale = res.series["E_kin"][0]
    assert np.max(np.abs(res.series["E_kin"] + res.series["E_elastic"] - scale)) < 1e-3 * scale


def _rigid_double_pendulum(t_eval, g=9.81, l=1.0):
    def rhs(t, y):
        t1, t2, w1, w2 = y
        d = t1 - t2
        M = np.array([[4.0 / 3.0, 0.5 * np.cos(d)], [0.5 * np.cos(d), 1.0 / 3.0]])
        f = -np.array([0.5 * np.sin(d) * w2 ** 2 + 1.5 * g / l * np.cos(t1),
                       -0.5 * np.sin(d) * w1 ** 2 + 0.5 * g / l * np.cos(t2)])
        return np.concatenate(([w1, w2], np.linalg.solve(M, f)))

    sol = solve_ivp(rhs, (0, t_eval[-1]), [0, 0, 0, 0], t_eval=t_eval, rtol=1e-11, atol=1e-12,
                    method="DOP853")
    return sol.y


def test_stiff_double_pendulum_matches_rigid_rods():
    system = System([Beam(**RIGID), Beam(**RIGID)], [Pin(0), Hinge(0, 1)])
    res = simulate(system, 1.0, 1e-3, FEOptions(elements_per_beam=6, dt=1e-4, rho_inf=0.5))
    assert res.ok
    t1, t2, w1, w2 = _rigid_double_pendulum(res.t)
    # Lagrange equations of two uniform rigid rods (independent of the FE code); what
    # is left is the O(dt^2) integration error, ~1e-6 rad, amplified near alignment
    assert np.max(np.abs(res.series["theta_1"] - t1)) < 2e-5
    assert np.max(np.abs(res.series["theta_2"] - t2)) < 2e-5
    assert np.max(np.abs(res.series["omega_2"] - w2)) < 2e-4


def test_clamp_with_prescribed_rotation_work_balance():
    beam = Beam(**STEEL)
    T, turns = 2.0, 1.0

    def rotation(t):
        # smooth spin-up to `turns` turns in T seconds
        s = t / T
        if s >= 1:
            return 2 * np.pi * turns, 0.0, 0.0
        th = 2 * np.pi * turns * (s - np.sin(2 * np.pi * s) / (2 * np.pi))
        dth = 2 * np.pi * turns * (1 - np.cos(2 * np.pi * s)) / T
        ddth = 2 * np.pi * turns * 2 * np.pi * np.sin(2 * np.pi * s) / T ** 2
        return th, dth, ddth

    system = System([beam], [Clamp(0, rotation=rotation)], gravity=(0.0, 0.0))
    res = simulate(system, 2.2, 1e-3, FEOptions(elements_per_beam=10, dt=1e-4, rho_inf=1.0))
    assert res.ok, res.status
    s = res.series
    # the chord follows the clamp up to the bending the spin-up leaves ringing
    # (peak angular acceleration 4 pi^2 / T^2 turns, about 0.05 rad of tip lag)
    assert s["theta_1"][-1] == pytest.approx(2 * np.pi * turns, abs=0.1)
    # the clamp's work goes into kinetic and elastic energy; W_ext is its trapezoidal sum
    # the clamp spins the beam up and stops it again; at every instant the energy held
    # is the clamp's work so far (trapezoidal sum of reaction moment times rotation
    # increment), to the O(dt^2) error of the trapezoidal rule
    W = res.extra["W_ext"]
    peak = np.max(s["E_kin"])
    assert np.max(W) == pytest.approx(peak, rel=0.05)
    assert np.max(np.abs(s["E_kin"] + s["E_elastic"] - W)) < 1e-6 * peak
    assert np.max(np.abs(s["E_numerical"])) < 1e-6 * peak


def test_failure_keeps_partial_result(tmp_path):
    beam = Beam(**STEEL, yield_stress=5e6)
    system = System([beam], [Pin(0)])
    opts = FEOptions(max_newton=1, max_step_cuts=1)
    res = simulate(system, 0.1, 1e-3, opts)
    assert res.status.startswith("failed at t =")
    assert res.t_fail is not None and res.t[-1] == pytest.approx(res.t_fail)
    assert len(res.series["theta_1"]) == len(res.t) >= 1
    with pytest.raises(SimulationError) as err:
        simulate(system, 0.1, 1e-3, opts, raise_on_failure=True)
    assert err.value.result.t_fail is not None


def test_xdmf_roundtrip(tmp_path):
    import meshio
    beam = Beam(**STEEL, yield_stress=5e6)
    res = simulate(System([beam, Beam(**STEEL)], [Pin(0), Hinge(0, 1)]), 0.05, 1e-2,
                   FEOptions(elements_per_beam=6))
    path = write_xdmf(res, tmp_path / "out", "pend")
    with meshio.xdmf.TimeSeriesReader(str(path)) as reader:
        points, cells = reader.read_points_cells()
        assert points.shape == (2 * 7, 3)
        t, pd, cd = reader.read_data(reader.num_steps - 1)
        assert t == pytest.approx(res.t[-1])
        disp = pd["displacement"][:, :2]
        final = res.snapshots["points"][-1].reshape(-1, 2)
        assert np.allclose(points[:, :2] + disp, final)
        assert set(cd) == {"eps_p_max", "eps_p_top", "eps_p_bot"}
        eps_max = np.concatenate(cd["eps_p_max"])
        assert np.array_equal(eps_max, res.snapshots["eps_p_sections"][-1].max(axis=1))


def test_xdmf_of_an_elastic_system_carries_no_plastic_strains(tmp_path):
    """An elastic scene pays nothing for plasticity: its series has no all-zero strain fields."""
    import meshio
    res = simulate(System([Beam(**STEEL)], [Pin(0)]), 0.05, 1e-2, FEOptions(elements_per_beam=6))
    path = write_xdmf(res, tmp_path / "out", "pend")
    with meshio.xdmf.TimeSeriesReader(str(path)) as reader:
        reader.read_points_cells()
        t, pd, cd = reader.read_data(reader.num_steps - 1)
    assert set(pd) == {"displacement", "beam"} and not cd
    assert not np.any(res.snapshots["eps_p_sections"])


def test_mass_matrix_matches_scikit_fem_assembly_of_the_straight_beam():
    from skfem import (Basis, BilinearForm, ElementLineHermite, ElementLineP1, MeshLine1, asm)
    beam = Beam(**STEEL)
    n, mu = 6, beam.mass_per_length
    model = Model(System([beam], [], gravity=(0, 0)), FEOptions(elements_per_beam=n))
    M = model.dense_mass(model.q0)
    mesh = MeshLine1.init_tensor(np.linspace(0, beam.length, n + 1))
    mass = BilinearForm(lambda u, v, w: mu * u * v)
    M_axial = asm(mass, Basis(mesh, ElementLineP1())).toarray()
    M_bend = asm(mass, Basis(mesh, ElementLineHermite(), intorder=8)).toarray()
    nd = model.node_dofs[0]
    # straight along +x at rest: x DOFs carry the linear axial field, (y, theta) the
    # Hermite (u, u_x) field of the textbook consistent mass; the two do not couple
    ax = nd[:, 0]
    bend = np.empty(2 * (n + 1), dtype=int)
    bend[0::2], bend[1::2] = nd[:, 1], nd[:, 2]
    assert np.allclose(M[np.ix_(ax, ax)], M_axial, rtol=1e-12, atol=1e-15)
    assert np.allclose(M[np.ix_(bend, bend)], M_bend, rtol=1e-12, atol=1e-15)
    assert np.allclose(M[np.ix_(ax, bend)], 0.0, atol=1e-15)


def test_progress_callback_and_metadata():
    calls = []
    res = simulate(System([Beam(**STEEL)], [Pin(0)]), 0.05, 1e-2, FEOptions(elements_per_beam=4),
                   progress=lambda t, t_end: calls.append((t, t_end)))
    assert calls and calls[-1] == (pytest.approx(0.05), pytest.approx(0.05))
    assert res.t == pytest.approx(np.linspace(0, 0.05, 6))
    for key in ("formulation", "mass", "integrator", "energy", "convergence_notes"):
        assert res.metadata[key]
    assert set(res.series) == {"theta_1", "omega_1", "w_mid_1", "M_mid_1", "eps_p_bot_1", "eps_p_top_1",
                               "x_tip_1", "y_tip_1",
                               "E_kin", "E_grav", "E_elastic", "E_plastic", "E_numerical", "E_total"}
    # pinned at the origin: the tip lies on the chord, at the beam's length to within its stretch
    s = res.series
    assert np.allclose(np.arctan2(s["y_tip_1"], s["x_tip_1"]), s["theta_1"], atol=1e-12)
    assert np.allclose(np.hypot(s["x_tip_1"], s["y_tip_1"]), STEEL["length"], rtol=1e-5)


def test_inertia_force_is_lagrangian_of_the_kinetic_energy():
    """f_inertia(q, v, a) = M(q) a + (dM/dt) v - dT/dq with T = 1/2 v^T M(q) v, checked by
    finite differences of T and of the momentum M(q) v on a bent, spinning element chain."""
    rng = np.random.default_rng(4)
    model = Model(System([Beam(**STEEL)], [], gravity=(0.0, 0.0), initial_angles=[2.7]),
                  FEOptions(elements_per_beam=3))
    q = model.q0 + rng.normal(size=model.ndof) * 1e-3
    q[model.rotation_dofs] += rng.normal(size=model.rotation_dofs.size) * 0.05
    v = rng.normal(size=model.ndof)
    acc = rng.normal(size=model.ndof)

    def inertia(qq, vv, aa):
        model.evaluate(qq, want_tangent=False)
        f = np.zeros(model.ndof)
        model.inertia(qq, vv, aa, f)
        return f

    def momentum(qq):
        return model.dense_mass(qq) @ v

    def kinetic(qq):
        return 0.5 * v @ model.dense_mass(qq) @ v

    eps = 1e-6
    Mdot_v = (momentum(q + eps * v) - momentum(q - eps * v)) / (2 * eps)
    dTdq = np.array([(kinetic(q + eps * e) - kinetic(q - eps * e)) / (2 * eps) for e in np.eye(model.ndof)])
    expected = model.dense_mass(q) @ acc + Mdot_v - dTdq
    got = inertia(q, v, acc)
    # central differences: O(eps^2) truncation and ~1e-10 relative round-off
    assert np.max(np.abs(got - expected)) < 1e-6 * np.max(np.abs(expected))


def test_extra_probes_follow_the_modal_naming_and_agree_with_nodes():
    beam = Beam(**STEEL, yield_stress=5e6)
    system = System([beam], [Pin(0)])
    opts = FEOptions(elements_per_beam=20)
    res = simulate(system, 0.2, 1e-2, opts, probes=(0.25, 0.5, 0.2625))
    base = simulate(system, 0.2, 1e-2, opts)
    assert {"w_at_0.25_1", "M_at_0.25_1", "eps_p_bot_at_0.25_1", "eps_p_top_at_0.25_1",
            "w_at_0.2625_1"} <= set(res.series)
    for name in ("w_mid_1", "M_mid_1", "eps_p_bot_1"):
        assert np.array_equal(res.series[name], base.series[name])
    # x = 0.25 l is a node; 0.2625 l is the middle section of the next element: both
    # sit on sections, and deflection and moment vary smoothly between them
    assert np.max(np.abs(res.series["w_at_0.2625_1"] - res.series["w_at_0.25_1"])) < \
        0.2 * np.max(np.abs(res.series["w_at_0.25_1"]))
    assert np.max(np.abs(res.series["eps_p_bot_at_0.25_1"])) > 0


def test_progress_reports_change_nothing_in_the_answer():
    """A run that reports its progress, over several compiled chunks, gives the series of one that does not."""
    system = System([Beam(**STEEL, yield_stress=5e6)], [Pin(0)])
    options = FEOptions(elements_per_beam=6, fibre_layers=8, keep_snapshots=False)
    seen = []
    with_progress = simulate(system, 0.45, 1e-3, options, progress=lambda t, t_end: seen.append((t, t_end)))
    quiet = simulate(system, 0.45, 1e-3, options)
    assert with_progress.ok and seen[-1] == pytest.approx((0.45, 0.45))
    assert with_progress.stats["steps"] == 4500          # three chunks of at most 2000 steps
    for name, series in quiet.series.items():
        np.testing.assert_array_equal(with_progress.series[name], series, err_msg=name)
