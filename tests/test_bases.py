"""Static-correction and local shape functions beside the paper's modes (modal_model/bases.py,
docs/bases.md), against independent truths: the first-order theory's own answer for a moment-loaded
cantilever, the analytic beam frequencies (Rayleigh-Ritz bounds them from above), a composite rule
refined to round-off, and the energy balance of an elastic run."""
import math
from dataclasses import replace

import numpy as np
import pytest

import modal_model as mm
from comparisons.metrics.energy import energy_balance_residual
from comparisons.runs.run import run_model
from comparisons.scenes.reader import load_scene
from modal_model import bases
from modal_model.invariants import ShapeFunctions, beam_invariants
from modal_model.options import OptionError
from modal_model.statics import solve_static

E, B, H, L, RHO = 2.1e11, 0.004, 0.004, 1.0, 7800.0
BEAM = mm.Beam(L, B, H, E, RHO)
EI, MU = E * B * H**3 / 12, RHO * B * H


def first_order_error(kappa_l):
    """The first-order model's relative error of the tip deflection of a uniformly bent cantilever.

    The model's section rotation and curvature are linear in the deflection (w' and w''), so a tip moment
    M whose curvature M / EI = kappa the basis holds gives w = kappa x^2 / 2 exactly: a parabola with tip
    kappa l^2 / 2. The exact elastic arc's tip is (1 - cos kappa l) / kappa, so the parabola's tip is
    high by (kappa l)^2 / (2 (1 - cos kappa l)) - 1 = (kappa l)^2 / 12 + (kappa l)^4 / 240 + ...
    The foreshortening l - x = int w'^2 / 2 = kappa^2 l^3 / 6 is the arc's to (kappa l)^4 l / 120.
    """
    return kappa_l**2 / (2.0 * (1.0 - math.cos(kappa_l))) - 1.0


def cantilever_under_moment(moment):
    return mm.System([BEAM], [mm.Clamp(0)], [mm.EndLoad(0, "tip", (0.0, 0.0), moment, 0.0)], gravity=(0.0, 0.0))


@pytest.mark.parametrize("modes", [1, 3, 6])
def test_static_correction_gives_the_first_order_arc_under_a_tip_moment(modes):
    """With the tip moment's static shape (uniform curvature) in the basis, any number of clamped-free modes
    gives the first-order theory's exact answer: tip at kappa l^2 / 2, l - kappa^2 l^3 / 6. Newton's
    tolerance (1e-10 of the load's generalised force) bounds the solve's error; tested at 1e-8. Against
    the arc, that leaves the theory's own error, (kappa l)^2 / 12 = 8.3e-4 at kappa l = 0.1, matched to
    1e-8. Without the shape, three modes miss the tip by 3.7 % (tests/test_static_cantilever.py)."""
    kappa = 0.1 / L
    opts = mm.ModalOptions(transverse_family="cantilever", transverse_modes=modes, axial="quasi-static",
                           static_correction=True)
    res = solve_static(cantilever_under_moment(kappa * EI), opts, load_steps=2)
    assert res.status == "ok" and res.validity == "valid"
    assert res.metadata["basis"]["static_shapes"] == ["tip moment"]
    assert res.metadata["basis"]["size"] == 3 + modes + 1
    y, x = res.series["y_tip_1"][-1], res.series["x_tip_1"][-1]
    assert abs(y / (kappa * L**2 / 2) - 1) < 1e-8
    assert abs((L - x) / (kappa**2 * L**3 / 6) - 1) < 1e-8
    arc = (1 - math.cos(kappa * L)) / kappa
    assert abs((y / arc - 1) - first_order_error(kappa * L)) < 1e-8
    assert abs(first_order_error(kappa * L) - (kappa * L) ** 2 / 12) < 1e-6
    # the midspan moment, from the probe's fibres: EI kappa to the probe's 200 layers (1 / 200^2)
    assert abs(-res.series["M_mid_1"][-1] / (kappa * EI) - 1) < 5e-5
    if modes == 3:
        plain = solve_static(cantilever_under_moment(kappa * EI), mm.ModalOptions(
            transverse_family="cantilever", transverse_modes=modes, axial="quasi-static"), load_steps=2)
        assert abs(plain.series["y_tip_1"][-1] / (kappa * L**2 / 2) - 1) > 1e-2


# the clamped-free beam's beta_k l, k = 1..6 (Blevins, Formulas for natural frequency and mode shape, table 8-1)
CLAMPED_FREE = np.array([1.87510407, 4.69409113, 7.85475744, 10.99554073, 14.13716839, 17.27875953])


def ritz_frequencies(family, modes, static=(), local=0):
    """sqrt of the eigenvalues of the transverse block of the basis's (K, M), rad/s, ascending."""
    extra = bases.enrichment(family, modes, static, local)
    shapes = ShapeFunctions(L, 1, modes, "fixed-free", family, extra)
    inv = beam_invariants(BEAM, shapes, 3 * (modes + 10) + 12)
    omega = bases.coordinate_frequencies(inv.K, inv.W11 + inv.W22, 1, True)
    return np.sort(omega[1:])


@pytest.mark.parametrize("family, exact_beta_l", [
    ("cantilever", CLAMPED_FREE),
    ("simply-supported", np.pi * np.arange(1, 7)),        # pinned-pinned: beta_k l = k pi
])
def test_augmented_frequencies_converge_from_above_to_the_beam_frequencies(family, exact_beta_l):
    """Rayleigh-Ritz: on nested spaces (local functions N = 2, 6, 18: the knots (j + 1/2) / N of N are knots
    of 3 N, and so are the ends of the flat parts), every frequency is bounded below by the beam's and
    falls as N grows. Two modes, so that frequencies 3 to 6 come from the added shapes alone; at N = 18 they
    are 3e-5 to 1.2e-3 high (tested at 2e-3), and they fall as N^-4 (the cubic splines' order: 17 to 19
    times from N = 18 to 36, docs/bases.md)."""
    exact = exact_beta_l**2 * math.sqrt(EI / MU) / L**2
    previous = None
    for n in (2, 6, 18):
        omega = ritz_frequencies(family, 2, local=n)[:6]
        if n == 2:
            omega = np.concatenate([omega, np.full(6 - len(omega), np.inf)])
        # the table's nine digits of beta l hold omega ~ (beta l)^2 to 1e-8
        assert np.all(omega >= exact * (1 - 3e-8)), (n, omega / exact)
        if previous is not None:
            assert np.all(omega <= previous * (1 + 1e-9)), (n, omega / previous)
        previous = omega
    assert np.all(previous / exact - 1 < 2e-3), previous / exact - 1
    # the modes' own frequencies stay theirs: the first two to round-off
    np.testing.assert_allclose(previous[:2], exact[:2], rtol=3e-8)


def test_the_composite_rule_integrates_local_shapes_to_round_off():
    """The invariants of 6 modes and 8 local functions by the composite rule at the count a model uses,
    against the same rule with four times the points: agreement to 1e-12 of each matrix's largest entry.
    One Gauss rule on the whole beam with as many points errs by more than 1e-6 in the stiffness, whose
    integrand (products of piecewise-linear curvatures) has kinks the rule does not see."""
    extra = bases.enrichment("simply-supported", 6, (), 8)
    shapes = ShapeFunctions(L, 3, 6, "fixed-free", "simply-supported", extra)
    opts = mm.ModalOptions(transverse_modes=6, local_functions=8)
    used = beam_invariants(BEAM, shapes, opts.gauss_points, opts.foreshortening_points)
    fine = beam_invariants(BEAM, shapes, 4 * opts.gauss_points, 4 * opts.foreshortening_points)
    for name in ("W22", "K", "C", "D", "H_tip", "N", "Y2", "Z12"):
        a, b = getattr(used, name), getattr(fine, name)
        assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max(), name
    x, w = shapes.rule(opts.gauss_points)
    g, wg = np.polynomial.legendre.leggauss(len(x))
    xs, ws = 0.5 * L * (g + 1), 0.5 * L * wg
    dd = shapes(xs)[4]
    K_plain = EI * np.einsum("g,gi,gj->ij", ws, dd, dd)
    block = slice(3, shapes.n)
    assert np.abs(K_plain[block, block] - fine.K[block, block]).max() > 1e-6 * np.abs(fine.K).max()


def test_no_static_load_adds_no_static_shape_and_changes_no_bit():
    """The paper's pendulum has no end load and no hinge, and its simply-supported frame takes end forces
    itself: static_correction adds nothing there, and the run is the paper basis's, bit for bit."""
    scene = load_scene("paper_single_elastic")
    short = replace(scene, duration=0.02)
    plain = run_model(short, "modal")
    corrected = run_model(short, "modal", static_correction=True)
    assert corrected.metadata["basis"]["static_shapes"] == [] and corrected.metadata["basis"]["size"] == 6
    for k, v in plain.series.items():
        assert np.array_equal(v, corrected.series[k]), k


def test_the_static_shapes_follow_the_scene():
    """A hinge passes a force to its parent's tip; a clamp takes a root moment; a tip moment load its own."""
    beam = BEAM
    double = mm.System([beam, beam], [mm.Pin(0), mm.Hinge(0, 1)])
    assert bases.static_loads(double, "simply-supported") == ("tip force",)
    clamped = cantilever_under_moment(1.0)
    assert bases.static_loads(clamped, "cantilever") == ("tip moment",)
    assert bases.static_loads(clamped, "simply-supported") == ("tip moment", "root moment")


@pytest.mark.parametrize("key, value, says", [
    ("static_correction", 1, "true or false"),
    ("local_functions", 41, "<= 40"),
    ("local_functions", -1, ">= 0"),
])
def test_bad_basis_options_are_refused_by_name(key, value, says):
    with pytest.raises(OptionError) as err:
        mm.ModalOptions(**{key: value})
    assert err.value.key == key and says in str(err.value)


@pytest.mark.parametrize("duration", [0.02, pytest.param(0.2, marks=pytest.mark.slow)])
def test_energy_balance_holds_with_both_options_on(duration):
    """The paper's elastic double pendulum (a hinge: one static shape per beam) with 4 local functions. Under
    full stiffening the model is conservative: its balance closes to the integrator's tolerance, 1e-13 of the
    energy exchanged over 0.2 s with the paper's basis and 5e-12 with the augmented one (held to 1e-10). The
    paper's first-order model is not exactly conservative (its C and D terms are the kinematics' first
    order): 4.5e-5 there with either basis over 0.2 s (1.8e-8 and 1.4e-8 over 0.02 s); the augmented one is
    held to at most 1.1 times the paper basis's, and to 1e-4 (the 1e-5 class of the paper basis's 4.5e-5).
    The default run takes the first 0.02 s."""
    scene = load_scene("paper_double_elastic")
    short = replace(scene, duration=duration)
    residual = {}
    for stiffening in ("first-order", "full"):
        for enriched in (False, True):
            options = dict(static_correction=True, local_functions=4) if enriched else {}
            res = run_model(short, "modal", stiffening=stiffening, **options)
            assert res.status == "ok" and res.validity == "valid"
            if enriched:
                assert res.metadata["basis"]["static_shapes"] == ["tip force"]
                assert res.metadata["basis"]["transverse_shapes"] == 3 + 1 + 4
            residual[stiffening, enriched] = energy_balance_residual(res.t, res.series).relative
    assert residual["full", True] < 1e-10 and residual["full", False] < 1e-10
    assert residual["first-order", True] <= 1.1 * residual["first-order", False]
    assert residual["first-order", True] < 1e-4


def test_local_functions_at_their_bound_run_valid_and_a_grid_off_their_knots_is_refused():
    """40 local functions (the table's largest count) beside 10 modes through the yield-hundredth pendulum's
    first plastic milliseconds: valid, yielding, its energy balance within the model's stated limit. On 20
    cell columns (fewer than the 50 shapes) the run is refused, and on 60 (not a multiple of 80: the knots
    fall inside cells), each naming the grid and the columns that would do; 80 columns run."""
    from comparisons.scenes.reader import SceneError
    from modal_model.options import MAX_LOCAL
    from modal_model.validity import ENERGY
    scene = replace(load_scene("hard/single_epp_yield_hundredth"), duration=0.005, picture_times=())
    with pytest.raises(SceneError) as refused:
        run_model(scene, "modal", transverse_modes=10, local_functions=MAX_LOCAL, grid=(20, 10))
    assert refused.value.key == "modal.grid" and "50 transverse shapes" in refused.value.message
    with pytest.raises(SceneError) as refused:
        run_model(scene, "modal", transverse_modes=10, local_functions=MAX_LOCAL, grid=(60, 10))
    assert refused.value.key == "modal.grid" and "multiple of 2 * local_functions = 80" in refused.value.message
    result = run_model(scene, "modal", transverse_modes=10, local_functions=MAX_LOCAL, grid=(80, 10))
    assert result.status == "ok" and result.validity == "valid"
    assert result.metadata["basis"]["transverse_shapes"] == 10 + MAX_LOCAL
    assert np.abs(result.series["eps_p_bot_1"]).max() > 0
    assert energy_balance_residual(result.t, result.series).relative < ENERGY
