"""The hard cases that are cheap enough for every test run: what each scene's comment says must hold.
(The others run in `beamval report --hard`; Kane's beam is in test_validity.py.)"""
import numpy as np
import pytest

from comparisons.report.compared import compare_results
from comparisons.runs.run import run_model
from comparisons.scenes.reader import hard_scenes, load_scene


def both(name):
    scene = load_scene(name)
    return scene, run_model(scene, "modal"), run_model(scene, "fem")


def test_every_hard_case_loads_and_says_what_must_hold():
    from comparisons.scenes.schema import EXPECTATIONS
    cases = hard_scenes()
    assert len(cases) >= 15
    for name, path in cases.items():
        assert load_scene(name).expect in EXPECTATIONS, name       # each declares its outcome
        assert "What must hold" in path.read_text(), name


# ---------------------------------------------------------------- the hard-cases table, on constructed runs

T = np.linspace(0.0, 1.0, 1001)
FLAG = 0.5                          # s: where the constructed judged run leaves its validity


def constructed_run(leak_from=None, flag=None, status="ok", until=1.0, model="modal"):
    """One beam swinging with a closed energy balance (E_kin + E_grav constant), leaking energy at
    10 W after ``leak_from``; ``flag`` is where it says it left its validity, ``until`` where it ends."""
    from types import SimpleNamespace
    t = T[T <= until]
    e_kin = 0.5 * (1.8 * np.cos(6.0 * t)) ** 2
    leak = 0.0 if leak_from is None else 10.0 * np.clip(t - leak_from, 0.0, None)
    series = {"theta_1": 0.3 * np.sin(6.0 * t), "omega_1": 1.8 * np.cos(6.0 * t), "w_mid_1": 1e-4 * np.sin(300 * t),
              "M_mid_1": 0.2 * np.sin(300 * t), "E_kin": e_kin, "E_grav": 1.62 - e_kin + leak, "E_elastic": 0 * t}
    violation = None if flag is None else {"t": flag, "quantity": "|w| / l", "value": 0.2, "limit": 0.1}
    return SimpleNamespace(model=model, t=t, series=series, status=status, violation=violation,
                           validity="valid" if flag is None else f"invalid from t = {flag} s: |w| / l = 0.2 exceeds "
                                                                 "its limit 0.1")


def failed_at(t_fail):
    """A run that stops at ``t_fail`` with its failure as its violation (a reason, no stated limit):
    what the models record when they fail before any limit is exceeded."""
    run = constructed_run(status="failed: Newton did not converge", until=t_fail)
    run.violation = {"t": t_fail, "reason": "Newton did not converge"}
    run.validity = f"invalid from t = {t_fail} s: Newton did not converge"
    return run


def hard_page(title, expect, judged, reference=None):
    from dataclasses import replace
    from comparisons.report.pages import ScenePage
    scene = load_scene("paper_single_elastic")
    scene = replace(scene, title=title, expect=expect, path=str(scene.path).replace("paper_single_elastic", "hard/x"),
                    acceptance={"energy.judged_rel_residual": 1e-9})
    reference = reference or constructed_run(model="fem")
    return ScenePage(scene, f"{title}.html", compare_results(scene, judged, reference), {})


def test_the_hard_cases_table_says_whether_each_case_behaved_as_it_declares():
    """A run flagged at 0.5 s that leaks energy only after it (its balance closed to round-off before,
    so the bound of 1e-9 of the energy exchanged is met up to the flag, and far exceeded over the whole
    run: 10 W x 0.5 s against 1.62 J exchanged) is as expected when the case declares "flagged", and
    unexpected when it declares "valid"; a run that stops without a flag (none, or only its failure
    recorded), or one that stays valid but leaks within its span, is unexpected; only the unexpected
    rows are red."""
    from comparisons.report.pages import hard_cases_html, unexpected_hard_cases
    flagged = constructed_run(leak_from=FLAG, flag=FLAG)
    pages = [hard_page("flagged as declared", "flagged", flagged),
             hard_page("declared valid, flagged", "valid", flagged),
             hard_page("stopped unflagged", "flagged", constructed_run(status="failed: Newton", until=0.8)),
             hard_page("valid but leaking", "valid", constructed_run(leak_from=0.2)),
             hard_page("its failure recorded, no flag before", "flagged", failed_at(0.8))]
    c = pages[0].comparison
    assert c.valid_until == FLAG and c.passed
    assert compare_results(pages[0].scene, constructed_run(leak_from=FLAG), constructed_run(model="fem")).failures
    assert c.energy["judged"].relative < 1e-12                 # round-off, up to the flag
    table = hard_cases_html(pages)
    rows = table.split("<tr")[2:]                             # after the header
    assert len(rows) == 5
    assert rows[0].startswith(' class="pass"') and "as expected" in rows[0] and "unexpected" not in rows[0]
    for row in rows[1:]:
        assert row.startswith(' class="fail"') and "unexpected" in row, row
    assert "expected valid" in rows[1] and "without leaving its validity" in rows[2] and "not met" in rows[3]
    assert "without leaving its validity" in rows[4]
    assert unexpected_hard_cases(pages) == ["declared valid, flagged", "stopped unflagged", "valid but leaking",
                                            "its failure recorded, no flag before"]


def test_report_hard_exits_1_on_an_unexpected_case(tmp_path, monkeypatch, capsys):
    """The command's exit follows the table: 1, naming the case, when one is unexpected; 0 otherwise."""
    from comparisons.cli import main
    from comparisons.report import pipeline
    for unexpected, code in ((("Kane's beam, zero order",), 1), ((), 0)):
        monkeypatch.setattr(pipeline, "build", lambda *a, **k: pipeline.Report(tmp_path / "index.html", [], unexpected))
        assert main(["report", "--hard", "--quiet", "--out", str(tmp_path / "out")]) == code
        err = capsys.readouterr().err
        assert ("Kane's beam, zero order" in err) == bool(unexpected)


@pytest.mark.slow          # 5 to 9 s: in benchmarks/run_slow.sh, to keep the default test run in its budget
def test_a_looping_pendulum_tracks_its_angle_through_several_turns():
    scene, modal, fem = both("hard/single_revolutions")
    for r in (modal, fem):
        assert r.status == "ok" and r.validity == "valid"
        theta = r.series["theta_1"]
        assert np.abs(np.diff(theta)).max() < 0.1              # 12 rad/s x 1 ms: no jump of 2 pi
        assert theta.max() - theta.min() > 3 * 2 * np.pi
    c = compare_results(scene, modal, fem)
    assert c.row("theta_1")["max_rel"] < 0.01
    assert c.energy["judged"].relative <= scene.acceptance["energy.judged_rel_residual"]


@pytest.mark.slow          # in benchmarks/run_slow.sh, to keep the default test run in its budget
def test_a_five_beam_chain_runs_valid_and_the_models_agree_on_the_inner_beams():
    scene, modal, fem = both("hard/chain_5")
    assert all(r.status == "ok" and r.validity == "valid" for r in (modal, fem))
    c = compare_results(scene, modal, fem)
    assert c.row("theta_1")["max_rel"] < 0.02 and c.row("theta_2")["max_rel"] < 0.05
    assert c.energy["judged"].relative <= scene.acceptance["energy.judged_rel_residual"]


def test_a_beam_yields_at_its_root_under_a_prescribed_spin_up():
    _, modal, fem = both("hard/spin_up_epp")
    assert all(r.status == "ok" and r.validity == "valid" for r in (modal, fem))
    root = {m: np.abs(r.series["eps_p_top_at_0.05_1"]).max() for m, r in (("modal", modal), ("fem", fem))}
    assert root["fem"] > 1e-6 and abs(root["modal"] / root["fem"] - 1) < 0.15, root
    assert np.abs(fem.series["eps_p_top_1"]).max() == 0.0     # the midspan stays elastic


def test_the_hinges_hold_exactly_in_both_models():
    """Both models hold a hinge by construction (the modal model's minimal coordinates put the child's
    origin on the parent's tip; the FE reference's child root shares the parent tip's translations):
    the constraint residual of the five-beam chain is round-off, at every picture instant."""
    from dataclasses import replace
    scene = load_scene("hard/chain_5")
    scene = replace(scene, duration=0.2, picture_times=(0.1, 0.2))
    modal = run_model(scene, "modal", snapshot_times=scene.picture_times).snapshots
    fem = run_model(scene, "fem", snapshot_times=scene.picture_times).snapshots
    for shapes in (modal, fem):
        for parent, child in zip(shapes["position"], shapes["position"][1:]):
            gap = np.abs(np.asarray(child)[:, 0] - np.asarray(parent)[:, -1]).max()
            assert gap < 1e-12, gap


def test_many_modes_on_a_fine_grid_stay_within_their_step_bound():
    """10 + 10 modes, 80 x 40 cells: RK4's stability (h omega <= 2.83) with the tenth axial mode's
    frequency sets the steps; the scene's comment bounds the count between 1e5 and three times that.
    Checked on the first 0.2 s (a tenth of the scene), which the bound scales with."""
    from dataclasses import replace
    scene = load_scene("hard/single_epp_many_modes")
    res = run_model(replace(scene, duration=0.2, picture_times=()), "modal")
    assert res.status == "ok" and res.validity == "valid"
    assert 1e4 <= res.stats["steps"] <= 3e4, res.stats


@pytest.mark.slow          # 5 to 9 s: in benchmarks/run_slow.sh, to keep the default test run in its budget
def test_a_turning_hub_page_shows_the_tip_in_the_hub_frame(tmp_path):
    from comparisons.report import pipeline
    scene = load_scene("hard/kane_spin_up_4")
    short = tmp_path / "kane_short.toml"
    short.write_text(scene.text.replace("duration = 20.0", "duration = 2.0"))
    made = pipeline.build([str(short)], out_dir=tmp_path / "r", jobs=1, progress=False)
    assert made.failed == []
    assert "beam: tip in the hub frame" in (tmp_path / "r" / "kane_short.html").read_text()


def test_steps_too_large_for_the_bending_vibration_still_swing_right():
    """dt = 1 ms with rho_inf = 0.5: the generalised-alpha damping removes the unresolved bending
    vibration, and the swing (the chord angle) stays within 1 % of peak of the default resolution."""
    from dataclasses import replace
    coarse_scene = load_scene("hard/fem_large_steps")
    coarse = run_model(coarse_scene, "fem")
    fine = run_model(replace(coarse_scene, model_options={**coarse_scene.model_options, "fem": {"resolution": "default"}}), "fem")
    assert coarse.status == "ok" and coarse.validity == "valid" and np.all(np.isfinite(coarse.series["w_mid_1"]))
    peak = np.abs(fine.series["theta_1"]).max()
    assert np.abs(coarse.series["theta_1"] - fine.series["theta_1"]).max() < 0.01 * peak


def test_forty_clamped_free_modes_converge_to_the_arc():
    """hard/cantilever_40_modes: the static solve converges, valid; the tip within 1e-3 of the arc
    (the n^-1.5 bound is 7.6e-4) and the midspan moment within 1 % of the applied one."""
    import math
    scene = load_scene("hard/cantilever_40_modes")
    res = run_model(scene, "modal")
    assert res.status == "ok" and res.validity == "valid"
    E, sigma_y, b, h = 2.1e11, 5e6, 0.004, 0.004
    m_y, kappa_y = sigma_y * b * h**2 / 6, 2 * sigma_y / (E * h)
    moment = scene.loads[0].moment
    kappa = kappa_y / math.sqrt(3 - 2 * moment / m_y)
    assert abs(res.series["y_tip_1"][-1] / ((1 - math.cos(kappa)) / kappa) - 1) < 1e-3
    assert abs(abs(res.series["M_mid_1"][-1]) / moment - 1) < 0.01


def test_forty_dynamic_axial_modes_are_estimated_then_run_valid():
    """hard/single_axial_40_modes: the estimate names axial mode 40 and RK4's stability before the
    run; its steps are those of that limit, 2 ms / (2.83 / omega_40), within -10 % (the controller
    settles at |h omega| up to 2.9, where the error estimate rather than stability holds the step)
    and +50 % (its retries); the run ends ok and valid, its energy balance closed; and the swing and the
    bending are those of the quasi-static axial limit (the axial modes' periods, 0.2 ms and shorter,
    are far below the swing's and the bending's), within 1e-6 of peak."""
    from comparisons.runs.run import estimated
    scene = load_scene("hard/single_axial_40_modes")
    estimate = estimated(scene, "modal")
    assert estimate.mode.option == "axial_modes" and estimate.mode.number == 40
    assert "stability" in estimate.why()
    omega_40 = 79 * np.pi / 2 * np.sqrt(2.1e11 / 7800.0)          # fixed-free rod, l = 1 m
    stable_steps = scene.duration * omega_40 / 2.83
    modal = run_model(scene, "modal")
    assert modal.status == "ok" and modal.validity == "valid"
    assert 0.9 * stable_steps <= modal.stats["steps"] <= 1.5 * stable_steps
    from comparisons.metrics.energy import energy_balance_residual
    balance = energy_balance_residual(modal.t, modal.series)
    assert balance.relative <= scene.acceptance["energy.judged_rel_residual"]
    limit = run_model(scene, "modal", axial="quasi-static")
    for key in ("theta_1", "w_mid_1"):
        peak = np.abs(modal.series[key]).max()
        assert np.abs(modal.series[key] - limit.series[key]).max() < 1e-6 * peak, key
