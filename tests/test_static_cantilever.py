"""A cantilever under an end moment, solved statically by both models, against its analytic answer.

The moment is the same in every section, so the beam bends into a circular arc of curvature
kappa, which the moment-curvature law of the elastic-perfectly-plastic rectangular section gives:
  elastic, M <= M_y:  kappa = M / EI;
  partly plastic:     M / M_y = 3/2 (1 - (kappa_y / kappa)^2 / 3), M_y = sigma_y b h^2 / 6,
                      kappa_y = 2 sigma_y / (E h),
and the tip lies at (sin(kappa l) / kappa, (1 - cos(kappa l)) / kappa); the surface fibres'
plastic strain is kappa h / 2 - sigma_y / E. Both models are run through the harness too.
"""
import math

import numpy as np
import pytest

import fem_reference as fe
import modal_model as mm
from comparisons.scenes.reader import BUNDLED
from modal_model.statics import solve_static

E, SIGMA_Y, B, H, L = 2.1e11, 5e6, 0.004, 0.004, 1.0
M_Y = SIGMA_Y * B * H**2 / 6
KAPPA_Y = 2 * SIGMA_Y / (E * H)


def curvature(moment):
    m = moment / M_Y
    return KAPPA_Y * m if m <= 1 else KAPPA_Y / math.sqrt(3 - 2 * m)


def arc_tip(kappa):
    return math.sin(kappa * L) / kappa, (1 - math.cos(kappa * L)) / kappa


def fem_system(moment):
    return fe.System([fe.Beam(L, B, H, E, 7800.0, yield_stress=SIGMA_Y)], [fe.Clamp(0)],
                     [fe.EndLoad(0, "tip", (0.0, 0.0), moment, 0.0)], gravity=(0.0, 0.0))


def modal_system(moment):
    return mm.System([mm.Beam(L, B, H, E, 7800.0, yield_stress=SIGMA_Y)], [mm.Clamp(0)],
                     [mm.EndLoad(0, "tip", (0.0, 0.0), moment, 0.0)], gravity=(0.0, 0.0))


def modal_options(modes):
    # grid columns resolve the modes (8 per mode), 160 layers the elastic-plastic interface
    return mm.ModalOptions(transverse_family="cantilever", transverse_modes=modes, axial="quasi-static",
                           grid=(8 * modes, 160))


# FE: the cubic elements hold a uniform curvature exactly; the fibre layers integrate the section
# exactly except the one layer (thickness h/n) holding the elastic-plastic interface, whose 2-point
# Gauss rule errs on the kinked stress by at most ~E kappa (h/n)^2 b h / 8, i.e. 1.6 / n^2 of M =
# 6e-5 for n = 160. dln(kappa)/dln(M) = M/M_y / (3 - 2 M/M_y) = 2 at 1.2 M_y: kappa, and the tip
# deflection with it, within 1.3e-4; the plastic strain, a difference of strains 4.4 times smaller
# than kappa h / 2, within 6e-4.
FIBRES = 160
FE_TIP_TOL, FE_EPS_TOL = 2e-4, 1e-3


@pytest.mark.parametrize("ratio", [0.8, 1.2])
def test_fem_tip_and_plastic_strain_follow_the_moment_curvature_law(ratio):
    moment = ratio * M_Y
    kappa = curvature(moment)
    n = 4
    res = fe.static_solve(fem_system(moment), fe.FEOptions(elements_per_beam=n, fibre_layers=FIBRES),
                          load_steps=10, probes=(0.5,))
    assert res.converged
    np.testing.assert_allclose(res.steps, np.linspace(0, 1, 11), atol=1e-12)
    s = res.series
    x, y = arc_tip(kappa)
    assert abs(s["y_tip_1"][-1] / y - 1) < FE_TIP_TOL
    # a corotational element measures its stretch by its chord, kappa^2 l_e^2 / 24 shorter than its arc,
    # so the beam's shortening l - x (kappa^2 l^2 / 6 of l) comes out short by 1 / (4 n^2): 1.6% at 4
    # elements; the rest is the curvature's error, doubled (shortening ~ kappa^2)
    assert abs((L - s["x_tip_1"][-1]) / ((L - x) * (1 - 1 / (4 * n**2))) - 1) < 4 * FE_TIP_TOL
    assert abs(s["theta_1"][-1] / (kappa * L / 2) - 1) < FE_TIP_TOL         # the chord of an arc
    eps_p = max(kappa * H / 2 - SIGMA_Y / E, 0.0)
    if eps_p == 0.0:
        assert s["eps_p_top_1"][-1] == 0.0 and s["eps_p_bot_1"][-1] == 0.0
    else:
        assert abs(s["eps_p_bot_1"][-1] / eps_p - 1) < FE_EPS_TOL
        assert abs(-s["eps_p_top_1"][-1] / eps_p - 1) < FE_EPS_TOL
    assert abs(-s["M_mid_1"][-1] / moment - 1) < 1e-9                         # statics: the moment is M


def test_fem_displacement_control_finds_the_moment():
    """Prescribing the tip's section angle kappa l asks for the load factor that bends it there: 1."""
    moment = 1.2 * M_Y
    kappa = curvature(moment)
    control = dict(beam=0, end="tip", component="theta", value=kappa * L)
    res = fe.static_solve(fem_system(moment), fe.FEOptions(elements_per_beam=4, fibre_layers=FIBRES),
                          load_steps=10, control=control, probes=(0.5,))
    assert res.converged
    assert abs(res.series["load_factor"][-1] - 1) < FE_TIP_TOL / 2            # ΔM/M, not Δkappa/kappa


# Modal: the clamped-free modes' curvature vanishes at the free end while the end moment's does
# not, so the Galerkin tip deflection converges slowly: errors 3.7e-2, 1.35e-2, 4.4e-3, 1.3e-3 at
# 3, 6, 12, 24 modes (about n^-1.5). At 24 modes the bound 3.7e-2 (3/24)^1.5 = 1.6e-3; tested at 3e-3,
# and the error must fall by at least half each doubling.
@pytest.mark.parametrize("ratio", [0.8, 1.2])
def test_modal_tip_converges_to_the_arc(ratio):
    moment = ratio * M_Y
    x, y = arc_tip(curvature(moment))
    errors = []
    for modes in (6, 12, 24):
        res = solve_static(modal_system(moment), modal_options(modes), load_steps=10)
        assert res.status == "ok"
        errors.append(abs(res.series["y_tip_1"][-1] / y - 1))
        assert abs((L - res.series["x_tip_1"][-1]) / (L - x) - 1) < 3 * errors[-1] + 1e-3
    assert errors[2] < 3e-3
    assert errors[1] < 0.6 * errors[0] and errors[2] < 0.6 * errors[1]


def test_modal_displacement_control_finds_the_moment():
    """Prescribing the analytic tip deflection: the load factor comes within the deflection's own
    error (dln y / dln M = 2 at 1.2 M_y, so half of it), which falls with the modes."""
    moment = 1.2 * M_Y
    control = dict(beam=0, end="tip", component="y", value=arc_tip(curvature(moment))[1])
    res = solve_static(modal_system(moment), modal_options(24), load_steps=10, control=control)
    assert res.status == "ok"
    assert abs(res.series["load_factor"][-1] - 1) < 3e-3


def test_the_shipped_static_scene_runs_in_both_models_and_compares(tmp_path, capsys):
    """The bundled cantilever scene through beamval run and compare: tip curves agree to the modal
    model's discretisation error (0.5% at 12 modes, above)."""
    from comparisons.cli import main
    from comparisons.runs.results import read_result
    scene = BUNDLED / "cantilever_end_moment_epp.toml"
    paths = {m: tmp_path / f"{m}.h5" for m in ("modal", "fem")}
    for m, p in paths.items():
        assert main(["run", str(scene), "--model", m, "--out", str(p), "--quiet"]) == 0
    results = {m: read_result(p) for m, p in paths.items()}
    x, y = arc_tip(curvature(0.064))
    for m, r in results.items():
        np.testing.assert_allclose(r.t, np.linspace(0, 1, 21), atol=1e-12)
        np.testing.assert_allclose(r.series["load_factor"], r.t, atol=1e-12)
        assert abs(r.series["y_tip_1"][-1] / y - 1) < (FE_TIP_TOL if m == "fem" else 6e-3), m
    capsys.readouterr()
    assert main(["compare", str(scene), "--modal-result", str(paths["modal"]),
                 "--fem-result", str(paths["fem"])]) == 0
    assert "y_tip_1" in capsys.readouterr().out
    csv = tmp_path / "fem.csv"
    assert main(["export", str(paths["fem"]), "--csv", str(csv)]) == 0
    header = csv.read_text().splitlines()[0].split(",")
    assert header[:4] == ["step_fraction", "theta_1", "omega_1", "w_mid_1"] and "load_factor" in header


def test_modal_at_the_largest_mode_count_converges_to_the_arc():
    """40 clamped-free modes, the table's largest count: the Newton solve converges at every load step
    and the tip comes within the n^-1.5 bound 3.7e-2 (3/40)^1.5 = 7.6e-4 of the arc (tested at 1e-3);
    with shapes that lost their growing part above 12 modes it failed at a load factor of 0.003."""
    moment = 1.2 * M_Y
    res = solve_static(modal_system(moment), modal_options(40), load_steps=10)
    assert res.status == "ok" and res.validity == "valid"
    assert abs(res.series["y_tip_1"][-1] / arc_tip(curvature(moment))[1] - 1) < 1e-3
