"""Element-level and static checks of fem_reference against independent truths."""
import numpy as np
import pytest
from scipy.integrate import solve_bvp

from fem_reference import Beam, Clamp, EndLoad, FEOptions, System, static_solve
from fem_reference.assembly import Model
from fem_reference.material import return_map, return_map_array
from fem_reference.section import fibre_layout, plastic_moment, yield_moment

STEEL = dict(length=1.0, width=0.004, height=0.004, youngs_modulus=2.1e11, density=7800.0)


def _fd_tangent(model, q, h=1e-9):
    K = np.zeros((q.size, q.size))
    for j in range(q.size):
        qp, qm = q.copy(), q.copy()
        qp[j] += h
        qm[j] -= h
        K[:, j] = (model.evaluate(qp, want_tangent=False).copy()
                   - model.evaluate(qm, want_tangent=False).copy()) / (2 * h)
    return K


def _deformed(model, rng, curvature_scale, stretch=1e-4):
    """Node coordinates of a bent, stretched beam along the model's initial direction."""
    q = model.q0.copy()
    q += rng.normal(size=q.size) * stretch * 1e-2
    q[model.rotation_dofs] += rng.normal(size=model.rotation_dofs.size) * curvature_scale
    return q


@pytest.mark.parametrize("angle", [0.3, 2.0, 3.5, -2.8, 7.5])
@pytest.mark.parametrize("state", ["elastic", "yielding", "unloading"])
def test_tangent_matches_finite_differences(angle, state):
    rng = np.random.default_rng(1)
    hardening = 0.0 if angle > 0 else 2e9
    beam = Beam(**STEEL, yield_stress=None if state == "elastic" else 5e6, hardening_modulus=hardening)
    model = Model(System([beam], [], initial_angles=[angle]), FEOptions(elements_per_beam=3, fibre_layers=8))
    q = _deformed(model, rng, 2e-2)
    if state == "unloading":
        model.evaluate(q)
        model.commit()
        assert np.any(model.eps_p != 0.0)
        # reverse half of the bending: many fibres unload elastically from the yielded state
        q = model.q0 + 0.5 * (q - model.q0)
    f, K = model.dense_tangent(q)
    if state == "yielding":
        assert np.mean(model.eps_p_trial != 0.0) > 0.3
    if state == "unloading":
        unloading = (model.eps_p_trial == model.eps_p) & (model.eps_p != 0.0)
        assert np.mean(unloading) > 0.2
    Kfd = _fd_tangent(model, q)
    # central differences with h = 1e-9 on forces of order EA * 1e-4 leave about
    # 1e-7 of max|K| in round-off and O(h^2) truncation; a kink crossing would be O(1)
    assert np.max(np.abs(K - Kfd)) <= 2e-6 * np.max(np.abs(K))
    assert np.max(np.abs(K - K.T)) <= 1e-12 * np.max(np.abs(K))


def test_return_map_compiled_equals_numpy():
    rng = np.random.default_rng(2)
    eps = rng.normal(size=200) * 1e-4
    ep_n = rng.normal(size=200) * 3e-5
    E, H, sy = 2.1e11, 3e9, 5e6
    s_np, ep_np, t_np = return_map_array(eps, ep_n, E, H, sy)
    for i in range(eps.size):
        s, ep, t = return_map(eps[i], ep_n[i], E, H, sy)
        assert s == pytest.approx(s_np[i], rel=1e-14, abs=1e-6)
        assert ep == pytest.approx(ep_np[i], rel=1e-14, abs=1e-20)
        assert t == t_np[i]
        # consistency: the new state lies on or inside the yield surface
        assert abs(s - H * ep) <= sy * (1 + 1e-12)


def test_fibre_layout_exact_stiffness_and_plastic_modulus():
    y, A = fibre_layout(0.004, 0.004, 20)
    # 2-point Gauss per layer integrates y^2 exactly and |y| exactly (no layer crosses 0)
    assert np.sum(A * y ** 2) == pytest.approx(0.004 ** 4 / 12, rel=1e-13)
    assert np.sum(A * np.abs(y)) == pytest.approx(0.004 ** 3 / 4, rel=1e-13)


def _cantilever(beam, loads, n, fibres=20):
    return System([beam], [Clamp(0)], loads, gravity=(0.0, 0.0)), \
        FEOptions(elements_per_beam=n, fibre_layers=fibres)


@pytest.mark.parametrize("turns", [0.5, 1.0, 1.35])
def test_pure_bending_exact_circle(turns):
    beam = Beam(**STEEL)
    EI = beam.youngs_modulus * beam.second_moment
    M = turns * 2 * np.pi * EI / beam.length
    errors = []
    for n in (20, 40):
        system, opts = _cantilever(beam, [EndLoad(0, "tip", (0.0, 0.0), M)], n)
        res = static_solve(system, opts, load_steps=int(24 * turns) + 2)
        assert res.converged, res.status
        # tip rotation M l / EI is exact for the corotational element (constant moment)
        assert res.node_rotations[0][-1] == pytest.approx(M * beam.length / EI, rel=1e-9)
        R = EI / M
        p = res.points[0]
        radial = np.hypot(p[:, 0], p[:, 1] - R) - R
        errors.append(np.max(np.abs(radial)) / R)
        # discrete truth: no axial force, so every chord keeps its length h and turns by
        # kappa h; the nodes lie exactly on the circle of radius R_d = h / (2 sin(kappa h / 2))
        # tangent to the clamp
        h = beam.length / n
        R_d = h / (2 * np.sin(h / (2 * R)))
        assert np.max(np.abs(np.hypot(p[:, 0], p[:, 1] - R_d) - R_d)) < 1e-9 * R
    # so the distance to the exact circle is at most 2 (R_d - R) = R (kappa h)^2 / 12,
    # shrinking 4x per halving of h
    assert errors[1] <= 1.02 * (2 * np.pi * turns / 40) ** 2 / 12
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)


def _elastica_tip(load_parameter):
    """Cantilever, tip force P in -y, EI theta'' = P cos(theta), theta(0) = 0, theta'(1) = 0."""
    k = load_parameter

    def rhs(s, y):
        return np.vstack((y[1], k * np.cos(y[0]), np.cos(y[0]), np.sin(y[0])))

    def bc(ya, yb):
        return np.array([ya[0], yb[1], ya[2], ya[3]])

    s = np.linspace(0, 1, 201)
    guess = np.zeros((4, s.size))
    guess[2] = s
    sol = solve_bvp(rhs, bc, s, guess, tol=1e-10, max_nodes=100000)
    assert sol.success
    return sol.y[0, -1], sol.y[2, -1], sol.y[3, -1]


@pytest.mark.parametrize("load_parameter", [1.0, 5.0])
def test_cantilever_tip_load_vs_elastica(load_parameter):
    beam = Beam(**STEEL)
    EI = beam.youngs_modulus * beam.second_moment
    P = load_parameter * EI / beam.length ** 2
    theta_ex, x_ex, y_ex = _elastica_tip(load_parameter)
    errs = []
    for n in (16, 32):
        system, opts = _cantilever(beam, [EndLoad(0, "tip", (0.0, -P), 0.0)], n)
        res = static_solve(system, opts, load_steps=10)
        assert res.converged
        tip = res.points[0][-1]
        errs.append(max(abs(tip[0] - x_ex), abs(tip[1] - y_ex), abs(res.node_rotations[0][-1] - theta_ex)))
    # second order convergence of the corotational element: the 32-element error is
    # about a quarter of the 16-element one and below 3e-5 l per unit of P l^2/EI
    # (extensibility adds only P/EA ~ 1e-6). Elastica for P l^2/EI = 1: tip rotation
    # 0.46135 rad, tip at (0.94357, -0.30172) l.
    assert errs[1] < 3e-5 * load_parameter
    assert errs[0] / errs[1] > 3.0


def test_partly_plastic_end_moment_gives_analytic_curvature_and_arc():
    beam = Beam(**STEEL, yield_stress=5e6)
    My = yield_moment(beam.width, beam.height, 5e6)
    EI = beam.youngs_modulus * beam.second_moment
    kappa_y = My / EI
    for ratio in (1.2, 1.45):
        M = ratio * My
        kappa_exact = kappa_y / np.sqrt(3 - 2 * ratio)
        system, opts = _cantilever(beam, [EndLoad(0, "tip", (0.0, 0.0), M)], 20, fibres=80)
        res = static_solve(system, opts, load_steps=20)
        assert res.converged
        # the moment is the same everywhere, so every section has the same curvature
        k = res.section_curvature
        # 40 layers with 2 Gauss points: the elastic-plastic interface cuts one layer,
        # a relative resultant error O((1/40)^2) amplified by dkappa/dM near M_p
        # (factor kappa/(M (3 - 2 M/My)) ~ 10 at 1.45 My): 1e-3 relative is ample
        assert np.max(np.abs(k / kappa_exact - 1)) < 1e-3
        assert res.node_rotations[0][-1] == pytest.approx(kappa_exact * beam.length, rel=1e-3)
        R = 1 / kappa_exact
        p = res.points[0]
        assert np.max(np.abs(np.hypot(p[:, 0], p[:, 1] - R) - R)) < 2e-3 * R
        assert np.all(res.section_moment == pytest.approx(-M, rel=1e-8))


def test_end_moment_limit_is_plastic_moment():
    beam = Beam(**STEEL, yield_stress=5e6)
    Mp = plastic_moment(beam.width, beam.height, 5e6)
    My = yield_moment(beam.width, beam.height, 5e6)
    EI = beam.youngs_modulus * beam.second_moment
    kappa_y = My / EI
    system, opts = _cantilever(beam, [EndLoad(0, "tip", (0.0, 0.0), Mp)], 10, fibres=40)
    # displacement control of the tip rotation up to kappa = 30 kappa_y: the load
    # factor M/Mp follows the analytic moment-curvature curve 1 - (kappa_y/kappa)^2/3
    # from below and approaches 1 (load control could not pass M_p)
    target = 30 * kappa_y * beam.length
    curve = []
    res = static_solve(system, opts, load_steps=60, control=dict(beam=0, end="tip", component="theta", value=target),
                       record=lambda m, lam: curve.append((np.mean(m.sec_kappa), lam)))
    assert res.converged, res.status
    kap, lam = np.array(curve).T
    assert np.all(np.diff(lam) > 0) and np.all(lam < 1.0)
    plastic = kap > 1.5 * kappa_y
    analytic = (1.5 - 0.5 * (kappa_y / kap[plastic]) ** 2) * My / Mp
    # 20 layers: interface error O(1/20^2) of the moment
    assert np.max(np.abs(lam[plastic] - analytic)) < 3e-3
    assert 1 - lam[-1] == pytest.approx((kappa_y / kap[-1]) ** 2 / 3, abs=2e-3)


def test_cantilever_under_weak_self_weight_matches_beam_theory():
    beam = Beam(**STEEL)
    EI, mu, l = beam.youngs_modulus * beam.second_moment, beam.mass_per_length, beam.length
    g = 0.0981     # weak gravity keeps the response linear (w/l ~ 3e-4)
    system = System([beam], [Clamp(0)], gravity=(0.0, -g))
    res = static_solve(system, FEOptions(elements_per_beam=8), load_steps=2)
    assert res.converged
    q = mu * g
    # consistent (work-equivalent) gravity makes the Hermite nodal values exact for a
    # uniform load; geometric nonlinearity enters at O((w/l)^2) ~ 1e-7
    assert res.points[0][-1, 1] == pytest.approx(-q * l ** 4 / (8 * EI), rel=1e-5)
    assert res.node_rotations[0][-1] == pytest.approx(-q * l ** 3 / (6 * EI), rel=1e-5)
    # hogging cantilever: u2'' < 0, so int sigma y dA = -EI u2'' = +q (l - x)^2 / 2; the
    # linear-curvature element's end section is first order there (2% at 8 elements)
    k = np.argmin(np.abs(res.section_x - 0.5 * l))
    M_fe = res.section_moment.flat[k]
    assert M_fe == pytest.approx(q * (0.5 * l) ** 2 / 2, rel=2e-2)


def test_kinematic_hardening_cycle_closed_form():
    """Strain 0 -> 3 eps_y -> -3 eps_y in single steps (the return map is exact for a
    linear path): Prager hardening shifts the reverse yield to sigma = H eps_p - sigma_y."""
    E, H, sy = 2.1e11, 2.1e10, 5e6
    ey = sy / E
    s1, ep1, t1 = return_map(3 * ey, 0.0, E, H, sy)
    assert ep1 == pytest.approx(2 * sy / (E + H), rel=1e-14)
    assert s1 == pytest.approx(sy + E * H / (E + H) * 2 * ey, rel=1e-12)
    assert t1 == pytest.approx(E * H / (E + H), rel=1e-14)
    s2, ep2, _ = return_map(-3 * ey, ep1, E, H, sy)
    assert ep2 == pytest.approx(-2 * sy / (E + H), rel=1e-12)
    assert s2 - H * ep2 == pytest.approx(-sy, rel=1e-12)
    # a small reversal stays elastic inside the shifted yield surface
    s3, ep3, t3 = return_map(3 * ey - 1.9 * ey, ep1, E, H, sy)
    assert ep3 == ep1 and t3 == E
