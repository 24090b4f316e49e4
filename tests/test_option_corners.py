"""The corners of both option tables, at short durations: each ends in one of three ways.

- **ok**: it ran to the end, valid, and where energy is conserved its balance closes within the
  scene's own acceptance bound;
- **flagged**: its validity names a limit it exceeded or the numerical reason it stopped (never
  "valid" on a run that did not finish);
- **refused**: before anything ran, with a message naming the option (the option table's own
  checks, or a cost estimate above what a test run may spend).

Anything else (an exception, a failed run called valid, an energy balance that does not close)
fails. The cheap corners run in every test run; the costly ones (`slow`) in benchmarks/run_slow.sh.
"""
from dataclasses import replace

import numpy as np
import pytest

from comparisons.metrics.energy import energy_balance_residual
from comparisons.runs.run import EstimateTooLong, estimated, refuse_if_too_long
from comparisons.scenes.reader import SceneError, load_scene
from comparisons.runs.run import run_model
from fem_reference.options import OptionError as FEOptionError
from modal_model.options import MAX_GRID, MAX_MODES, SPECS, OptionError
from modal_model.validity import ENERGY as MODAL_ENERGY_LIMIT

DURATION = 0.005                 # s: the yield-hundredth pendulum yields from 2 ms on; cheap
LIMIT = 20.0                     # s: a corner estimated above it is refused, as a user's --max-estimate would
SLOW = pytest.mark.slow
# where a scene states no bound: the modal model's own validity limit, and for the FE reference, whose
# balance counts the integrator's dissipation, the Newton tolerance's scale with a wide margin
ENERGY_BOUND = {"modal": MODAL_ENERGY_LIMIT, "fem": 1e-3}

# what each corner stands on: (scene, [overrides]); the scenes' own options stay for what is not named
# the elasto-plastic corners on the pendulum with a hundredth of the paper's yield stress, which yields
# within the short run (the paper's own yields only after 20 ms)
SINGLE_ELASTIC, SINGLE_EPP, SPIN_UP = "paper_single_elastic", "hard/single_epp_yield_hundredth", "hard/spin_up_epp"
QUAD_MIN, QUAD_MAX = SPECS["quadrature_points"].minimum, SPECS["quadrature_points"].maximum

MODAL_CORNERS = [
    pytest.param(SINGLE_ELASTIC, dict(transverse_modes=1), id="simply-supported-1"),
    pytest.param(SINGLE_ELASTIC, dict(transverse_modes=MAX_MODES, axial="quasi-static"), id="simply-supported-40"),
    pytest.param(SPIN_UP, dict(transverse_modes=1), id="cantilever-1"),
    pytest.param(SPIN_UP, dict(transverse_modes=MAX_MODES), id="cantilever-40-scene-grid"),
    pytest.param(SPIN_UP, dict(transverse_modes=MAX_MODES, grid=(2 * MAX_MODES + 2, 10)), id="cantilever-40"),
    pytest.param(SINGLE_ELASTIC, dict(axial_modes=1), id="axial-1"),
    pytest.param(SINGLE_ELASTIC, dict(axial_modes=MAX_MODES), id="axial-40-rk4", marks=SLOW),
    pytest.param(SINGLE_ELASTIC, dict(axial_modes=MAX_MODES, integrator="dopri5"), id="axial-40-dopri5",
                 marks=SLOW),
    pytest.param(SINGLE_EPP, dict(grid=(1, 1)), id="grid-1x1"),
    pytest.param(SINGLE_EPP, dict(grid=(MAX_GRID, 2)), id="grid-400x2"),
    pytest.param(SINGLE_EPP, dict(grid=(2, MAX_GRID)), id="grid-2x400"),
    pytest.param(SINGLE_EPP, dict(grid=(MAX_GRID, MAX_GRID)), id="grid-400x400", marks=SLOW),
    pytest.param(SINGLE_ELASTIC, dict(stiffening="full", quadrature_points=QUAD_MIN), id="quadrature-min-full"),
    pytest.param(SINGLE_ELASTIC, dict(stiffening="full", quadrature_points=QUAD_MAX), id="quadrature-max-full",
                 marks=SLOW),
    # the configuration that stopped at 25.6 ms calling itself valid: its grid is now refused, and with
    # columns enough for its modes it runs
    pytest.param(SINGLE_EPP, dict(stiffening="full", quadrature_points=QUAD_MAX, transverse_modes=30),
                 id="quadrature-max-30-modes-scene-grid"),
    pytest.param(SINGLE_EPP, dict(stiffening="full", quadrature_points=QUAD_MAX, transverse_modes=30, grid=(62, 10)),
                 id="quadrature-max-30-modes", marks=SLOW),
    pytest.param(SINGLE_ELASTIC, dict(integrator="dopri5"), id="dopri5"),
    pytest.param(SINGLE_ELASTIC, dict(integrator="rk4"), id="rk4"),
    pytest.param(SINGLE_ELASTIC, dict(integrator="radau"), id="radau"),
    pytest.param(SINGLE_EPP, dict(integrator="radau"), id="radau-plastic"),
    pytest.param(SINGLE_ELASTIC, dict(stiffening="none"), id="stiffening-none"),
    pytest.param(SINGLE_ELASTIC, dict(stiffening="first-order"), id="stiffening-first-order"),
    pytest.param(SINGLE_ELASTIC, dict(stiffening="full"), id="stiffening-full"),
    pytest.param(SINGLE_EPP, dict(axial="dynamic"), id="axial-dynamic"),
    pytest.param(SINGLE_EPP, dict(axial="quasi-static"), id="axial-quasi-static"),
    pytest.param(SINGLE_EPP, dict(axial="rigid"), id="axial-rigid"),
    pytest.param(SINGLE_EPP, dict(plasticity="none"), id="plasticity-none"),
    pytest.param(SINGLE_EPP, dict(plasticity="fibre-grid"), id="plasticity-fibre-grid"),
    pytest.param(SINGLE_ELASTIC, dict(rtol=1.0, atol=1.0, max_step=1e-5), id="fixed-steps"),
    pytest.param(SINGLE_ELASTIC, dict(rtol=SPECS["rtol"].maximum, atol=SPECS["atol"].maximum), id="loosest-tolerances"),
    pytest.param(SINGLE_ELASTIC, dict(rtol=1e-13, atol=1e-15), id="tightest-tolerances"),
    pytest.param(SINGLE_ELASTIC, dict(velocity_atol="mode-frequency", integrator="dopri5"), id="dopri5-mode-frequency"),
    pytest.param(SINGLE_EPP, dict(velocity_atol="mode-frequency", integrator="rk4"), id="rk4-mode-frequency"),
    pytest.param(SINGLE_EPP, dict(velocity_atol="uniform"), id="uniform-atol"),
    pytest.param(SINGLE_EPP, dict(on_invalid="stop"), id="stop-when-invalid"),
    pytest.param(SINGLE_EPP, dict(on_invalid="flag"), id="flag-when-invalid"),
]

FE_OPTIONS_MAX = {"elements_per_beam": 2000, "fibre_layers": 400, "section_points": 12}
FE_CORNERS = [
    pytest.param(SINGLE_EPP, dict(elements_per_beam=1), id="elements-1"),
    pytest.param(SINGLE_EPP, dict(elements_per_beam=2000), id="elements-2000", marks=SLOW),
    pytest.param(SINGLE_EPP, dict(fibre_layers=2), id="fibres-2"),
    pytest.param(SINGLE_EPP, dict(fibre_layers=400), id="fibres-400"),
    pytest.param(SINGLE_EPP, dict(section_points=2), id="sections-2"),
    pytest.param(SINGLE_EPP, dict(section_points=12), id="sections-12"),
    pytest.param(SINGLE_ELASTIC, dict(dt=1e-3), id="dt-output-interval"),
    pytest.param(SINGLE_ELASTIC, dict(dt=1e-7), id="dt-1e-7", marks=SLOW),
    pytest.param(SINGLE_ELASTIC, dict(rho_inf=1.0), id="rho-inf-1"),
    pytest.param(SINGLE_ELASTIC, dict(rho_inf=0.0), id="rho-inf-0"),
    pytest.param(SINGLE_EPP, dict(max_newton=1, max_step_cuts=0), id="one-newton-no-cuts"),
    pytest.param(SINGLE_EPP, dict(mass="lumped", rotary_inertia=True), id="lumped-mass"),
]


def _short(name):
    scene = load_scene(name)
    return replace(scene, duration=DURATION, picture_times=())


def _conserves_energy(scene) -> bool:
    """No prescribed clamp motion and no ramping load: the total energy, dissipation included, must stay."""
    return all(j.type != "clamp" or not j.rotation or j.rotation.get("kind", "constant") == "constant"
               for j in scene.joints) and all(ld.ramp_time == 0 for ld in scene.loads)


def _judge(scene, model, result):
    """'ok' or 'flagged', asserting what each must show; anything else fails."""
    finished = result.status == "ok"
    if not finished:
        assert result.validity != "valid", f"{model} stopped ({result.status}) and called itself valid"
        assert result.validity.startswith("invalid from t = "), result.validity
        return f"flagged, stopped: {result.validity}"
    assert len(result.t) == round(scene.duration / scene.output_interval) + 1
    if result.validity != "valid":
        assert result.validity.startswith("invalid from t = "), result.validity
        return f"flagged, went on: {result.validity}"
    for name, values in result.series.items():
        assert np.all(np.isfinite(values)), (name, "not finite in a valid run")
    if _conserves_energy(scene):
        balance = energy_balance_residual(result.t, result.series)
        bound = scene.acceptance.get(f"energy.{'judged' if model == 'modal' else 'reference'}_rel_residual", ENERGY_BOUND[model])
        assert balance.relative <= bound, (balance.relative, bound)
    return "ok"


@pytest.mark.parametrize("scene_name, overrides", MODAL_CORNERS)
def test_a_modal_corner_runs_right_or_is_flagged_or_refused(scene_name, overrides):
    scene = _short(scene_name)
    try:
        estimate = estimated(scene, "modal", **overrides)
        refuse_if_too_long(scene, "modal", estimate, LIMIT, force=False, **overrides)
    except OptionError as e:
        assert e.key in overrides, e                # the table's own refusal names an option asked for
        return
    except SceneError as e:                         # refused once the model sees the system
        key = e.key.removeprefix("modal.")
        assert key in SPECS and (key in overrides or any(k in e.message for k in overrides)), e
        return
    except EstimateTooLong as e:
        assert e.key.startswith("modal.") and "--force" in str(e), e
        return
    _judge(scene, "modal", run_model(scene, "modal", **overrides))


@pytest.mark.parametrize("scene_name, overrides", FE_CORNERS)
def test_an_fe_corner_runs_right_or_is_flagged_or_refused(scene_name, overrides):
    scene = _short(scene_name)
    try:
        result = run_model(scene, "fem", **overrides)
    except FEOptionError as e:
        assert e.key in overrides, e
        return
    _judge(scene, "fem", result)


def test_the_corners_cover_both_tables_at_their_bounds():
    """Every bounded integer option and every choice of both tables is one of the corners above."""
    from fem_reference.options import SPECS as FE_SPECS
    asked = [dict(p.values[1]) for p in MODAL_CORNERS]
    for key, spec in SPECS.items():
        values = {a[key] for a in asked if key in a}
        if spec.choices and key not in ("transverse_family", "axial_family"):
            assert set(spec.choices) <= values, key
    assert {1, MAX_MODES} <= {a["transverse_modes"] for a in asked if "transverse_modes" in a}
    assert {1, MAX_MODES} <= {a["axial_modes"] for a in asked if "axial_modes" in a}
    assert {QUAD_MIN, QUAD_MAX} <= {a["quadrature_points"] for a in asked if "quadrature_points" in a}
    fe_asked = [dict(p.values[1]) for p in FE_CORNERS]
    for key in FE_OPTIONS_MAX:
        assert {FE_SPECS[key].minimum, FE_SPECS[key].maximum} <= {a[key] for a in fe_asked if key in a}, key


def test_a_grid_too_coarse_for_the_modes_is_refused_and_one_column_more_runs_valid():
    """The midpoint rule of n1 columns sums sin(i pi x) sin(j pi x) exactly unless i + j is a multiple
    of 2 n1: with n1 = n two of n modes alias (an error of 1/2 against the exact Gram matrix of 1/2 on
    its diagonal), with n1 = n + 1 none do. The model refuses the first, naming the key, and runs the
    second valid through the yield-hundredth pendulum's plastic swing."""
    n = 10
    exact = np.eye(n) / 2
    for n1, aliased in ((n, True), (n + 1, False)):
        x = (np.arange(n1) + 0.5) / n1
        k = np.arange(1, n + 1) * np.pi
        curvature = np.sin(np.outer(x, k))
        midpoint = curvature.T @ curvature / n1
        assert (np.max(np.abs(midpoint - exact)) > 0.4) == aliased
    scene = replace(load_scene(SINGLE_EPP), duration=0.02, picture_times=())
    with pytest.raises(SceneError) as refused:
        run_model(scene, "modal", transverse_modes=n, grid=(n, 10))
    assert refused.value.key == "modal.grid" and str(n + 1) in refused.value.message
    result = run_model(scene, "modal", transverse_modes=n, grid=(n + 1, 10))
    assert result.status == "ok" and result.validity == "valid"
    assert np.abs(result.series["eps_p_bot_1"]).max() > 0      # it did yield
