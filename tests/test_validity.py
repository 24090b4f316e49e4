"""Each model knows where it stops being valid: Kane's spin-up beam with a zero-order model diverges
and is flagged long before its deflection reaches the beam's length, while the first-order model stays
valid and agrees with the FE reference; massive plasticity takes the fibres past small strains."""
import numpy as np
import pytest

from comparisons.cli import main
from comparisons.runs.results import read_result
from comparisons.runs.run import run_model
from comparisons.scenes.reader import BUNDLED, load_scene, parse_scene

KANE = BUNDLED / "hard" / "kane_spin_up_6.toml"
OMEGA, RAMP = 6.0, 15.0


def hub_angle(t):
    return np.where(t <= RAMP, OMEGA / RAMP * (t**2 / 2 + (RAMP / (2 * np.pi))**2 * (np.cos(2 * np.pi * t / RAMP) - 1)),
                    OMEGA * (t - RAMP / 2))


def tip_deflection(res):
    """The tip's deflection in the hub frame, from its global position and the hub angle."""
    th = hub_angle(np.asarray(res.t))
    return -res.series["x_tip_1"] * np.sin(th) + res.series["y_tip_1"] * np.cos(th)


def kane(stiffening="first-order", on_invalid="flag"):
    text = KANE.read_text().replace('stiffening = "first-order"', f'stiffening = "{stiffening}"\non_invalid = "{on_invalid}"')
    return parse_scene(text, KANE)


def test_the_zero_order_spin_up_is_flagged_before_its_deflection_reaches_the_length():
    res = run_model(kane("none"), "modal")
    assert res.validity.startswith("invalid from t = ")
    t_invalid = res.violation["t"]
    d = np.abs(tip_deflection(res))
    reaches_length = res.t[np.argmax(d >= 8.0)]
    assert d.max() >= 8.0 and t_invalid < reaches_length - 0.5, (t_invalid, reaches_length)


def test_the_first_order_spin_up_stays_valid_and_agrees_with_the_reference():
    """Kane's result: the tip swings back to about -0.75 m in the hub frame during the spin-up and
    returns near zero after it; the first-order modal model and the FE reference agree to 2 %."""
    scene = kane()
    modal, fem = run_model(scene, "modal"), run_model(scene, "fem")
    assert modal.validity == "valid" and fem.validity == "valid"
    dm, df = tip_deflection(modal), tip_deflection(fem)
    assert -0.8 < df.min() < -0.7 and abs(df[-1]) < 0.05
    assert np.abs(dm - df).max() < 0.02 * np.abs(df).max()


def test_stop_ends_the_run_at_the_violation_and_keeps_what_came_before():
    flagged = run_model(kane("none"), "modal")
    stopped = run_model(kane("none", "stop"), "modal")
    t_invalid = flagged.violation["t"]
    assert stopped.status == f"stopped: {flagged.validity}"
    assert t_invalid <= stopped.t[-1] <= t_invalid + 20.0 / 50 + 1e-9          # at the next check
    n = len(stopped.t)
    np.testing.assert_array_equal(stopped.series["w_mid_1"], flagged.series["w_mid_1"][:n])


@pytest.mark.slow          # 4 s: in benchmarks/run_slow.sh, to keep the default test run in its budget
def test_massive_plasticity_takes_the_fe_fibres_past_small_strains(tmp_path, capsys):
    """A hundredth of the paper's yield stress: the pendulum collapses into a plastic hinge. Both
    models say when they left their validity; the result file and the command say it too."""
    text = (BUNDLED / "paper_single_epp.toml").read_text().replace("yield_stress = 5.0e6", "yield_stress = 5.0e4")
    text = text.replace("elements_per_beam = 40\ndt = 2.5e-5", 'resolution = "default"')
    path = tmp_path / "collapse.toml"
    path.write_text(text)
    fem = run_model(load_scene(path), "fem")
    assert fem.validity.startswith("invalid from t = ") and "eps_p" in fem.validity
    out = tmp_path / "m.h5"
    main(["run", str(path), "--model", "modal", "--out", str(out), "--quiet"])
    res = read_result(out)
    assert res.validity.startswith("invalid from t = ") and res.invalid_from < 0.5
    assert f"the modal model is {res.validity}" in capsys.readouterr().err


def test_each_sample_carries_the_largest_deformation_rotation_and_axial_strain_over_the_stations():
    """The first simply supported mode alone, p_1 = a: its deflection peaks at midspan (a) and its
    section rotation at the ends (a pi / l, both stations), it has no axial strain, and the sampled
    midspan probe (the probe tables, another path) sees the same deflection."""
    from comparisons.models import modal as to_modal
    from modal_model import model
    from modal_model.outputs import row_width, sample

    scene = load_scene("paper_single_elastic")
    system, opts = to_modal.modal_system(scene), to_modal.modal_options(scene)
    ctx, _, lay, _ = model.build(system, opts, (0.5,))
    y = model.initial_state(system, lay)
    a, length = 2e-3, system.beams[0].length
    y[lay.p_index[0, lay.n_axial]] = a
    row = np.full(row_width(1, 1), np.nan)
    sample(0.0, y, ctx, row)
    deformation, rotation, strain = row[-3:]
    names = model.column_names(1, (0.5,))
    assert deformation == pytest.approx(a, rel=1e-14)
    assert rotation == pytest.approx(a * np.pi / length, rel=1e-14)
    assert strain == 0.0
    assert row[names.index("w_mid_1")] == pytest.approx(deformation, rel=1e-12)


def test_a_result_file_carries_the_violation_as_data_and_the_sentence_says_the_same(tmp_path):
    """The flagged run's file: validity_t, quantity, value and limit, read back without parsing."""
    from comparisons.runs.results import read_result
    from comparisons.runs.run import run_scene
    path, res = run_scene(kane("none"), "modal", out=tmp_path / "kane.modal.h5", progress=False)
    back = read_result(path)
    assert back.violation == res.violation and back.invalid_from == res.violation["t"]
    v = back.violation
    assert v["value"] > v["limit"]
    assert back.validity == (f"invalid from t = {v['t']:.6g} s: {v['quantity']} = {v['value']:.4g} exceeds its "
                             f"limit {v['limit']:.3g}")


@pytest.mark.parametrize("loads, conserved", [
    ("", True),
    ("\n[[loads]]\nbeam = \"link\"\nforce = [0.0, -0.5]\n", True),                   # constant: a potential
    ("\n[[loads]]\nbeam = \"link\"\nforce = [0.0, -0.5]\nramp_time = 0.1\n", False),  # ramping: work by a history
])
def test_both_models_say_alike_when_energy_is_conserved(loads, conserved):
    """Each model defines it once (its validity module): no clamp turned, every end load constant."""
    import fem_reference.validity as fe_validity
    import modal_model.validity as mm_validity
    from comparisons.models.fem import fem_system
    from comparisons.models.modal import modal_system
    from comparisons.scenes.reader import BUNDLED
    text = (BUNDLED / "paper_single_elastic.toml").read_text()
    name = text.split('name = "', 1)[1].split('"', 1)[0]
    scene = parse_scene(text + loads.replace('"link"', f'"{name}"'), BUNDLED / "x.toml")
    assert mm_validity.conserves_energy(modal_system(scene)) is conserved
    assert fe_validity.conserves_energy(fem_system(scene), scene.duration) is conserved
    turning = load_scene("hard/spin_up_epp")
    assert not mm_validity.conserves_energy(modal_system(turning))
    assert not fe_validity.conserves_energy(fem_system(turning), turning.duration)


# ---------------------------------------------------------------- what the pages judge, and what they leave out

FLAG = 0.5          # s: where the constructed judged run leaves its validity
TAIL = 1e20         # what it is multiplied by after: the zero-order spin-up beam's divergence, as the issue saw it


def _swing(t):
    e_kin = 0.5 * (1.8 * np.cos(6.0 * t)) ** 2
    return {"theta_1": 0.3 * np.sin(6.0 * t), "omega_1": 1.8 * np.cos(6.0 * t), "w_mid_1": 1e-4 * np.sin(30.0 * t),
            "M_mid_1": 0.2 * np.sin(30.0 * t), "E_kin": e_kin, "E_grav": 1.62 - e_kin, "E_elastic": 0 * t}


def flagged_pair(tmp_path):
    """A scene file and two result files of it: the judged one flagged at FLAG and TAIL times larger
    after it (slightly off the reference before: 1 % on w_mid_1), the reference valid throughout."""
    from comparisons.runs.results import write_result
    path = tmp_path / "swing.toml"
    path.write_text((BUNDLED / "paper_single_elastic.toml").read_text().replace("duration = 2.0", "duration = 1.0"))
    scene = load_scene(path)
    t = np.arange(1001) * 1e-3
    judged = {k: np.where(t > FLAG, TAIL * v, v) for k, v in _swing(t).items()}
    judged["w_mid_1"] = np.where(t > FLAG, judged["w_mid_1"], 1.01 * judged["w_mid_1"])
    common = dict(scene=scene, t=t, options={}, stats={"steps": 1000, "wall_time": 0.1}, metadata={})
    files = (write_result(tmp_path / "swing.modal.h5", model="modal", series=judged,
                          validity=f"invalid from t = {FLAG} s: |w| / l = 0.2 exceeds its limit 0.1",
                          violation={"t": FLAG, "quantity": "|w| / l", "value": 0.2, "limit": 0.1}, **common),
             write_result(tmp_path / "swing.fem.h5", model="fem", series=_swing(t), **common))
    return scene, *files


def test_metrics_findings_and_axes_stop_at_the_first_flag_and_say_so(tmp_path, monkeypatch):
    """Up to the flag the judged run is 1 % off on w_mid_1, after it 1e20 times larger: the metric is
    the 1 % (max |err| / peak = 0.01 to round-off), the findings name no larger number, the metric
    table says the span, what follows is summarised apart as 1e20 times the valid peak, and every
    figure's y-range is that of the valid part (within 5 % padding), not the tail's."""
    from comparisons.report import figures, pages
    from comparisons.report.compared import beyond_validity, compare_results, judged_span
    scene, judged, reference = flagged_pair(tmp_path)
    c = compare_results(scene, read_result(judged), read_result(reference))
    assert c.valid_until == FLAG
    assert abs(c.row("w_mid_1")["max_rel"] - 0.01) < 1e-9
    assert all(r["max_rel"] < 0.011 for r in c.rows)
    assert judged_span(c) == "over t from 0 to 0.5 s only, where the modal model left its validity (of 1 s run)"
    beyond, = [b for b in beyond_validity(c) if "modal" in b]
    assert beyond.startswith("Beyond validity (t > 0.5 s to 1 s), not judged") and "reaches 1e+20 times" in beyond
    found = pages.findings(c)
    assert any(f.startswith("midspan deflection") and "largest difference 1% of the reference's peak" in f
               for f in found), found
    assert not any("e+" in f for f in found)
    assert "Taken over t from 0 to 0.5 s only" in pages._metrics_html(c)
    monkeypatch.setattr(figures, "_png", lambda fig: fig)
    valid = read_result(judged).t <= FLAG
    for col in ("theta_1", "w_mid_1"):
        peak = max(np.abs(read_result(judged).series[col][valid]).max(), np.abs(read_result(reference).series[col]).max())
        for fig in (figures.overlay(c.reference.t, c.reference.series[col], c.judged.t, c.judged.series[col], col, "",
                                    invalid_from=c.valid_until),
                    figures.discrepancy(c.reference.t, c.judged.series[col] - c.reference.series[col], col, "", peak,
                                        invalid_from=c.valid_until)):
            low, high = fig.axes[0].get_ylim()
            assert max(abs(low), abs(high)) < 1.2 * peak, (col, low, high, peak)
    # the balance residuals with a drift of 1e-3 J drawn in: the valid part's scale, not the tail's 1e20 J
    curves = {m: (r.t, r.series["E_kin"] + r.series["E_grav"] - 1.62 + 1e-3 * np.sin(6.0 * r.t))
              for m, r in (("modal", c.judged), ("fem", c.reference))}
    assert max(map(abs, figures.energy_balance(curves, invalid_from=c.valid_until).axes[0].get_ylim())) < 1.2e-3


def test_compare_says_over_which_span_it_judged_and_what_lies_beyond(tmp_path, capsys):
    scene, judged, reference = flagged_pair(tmp_path)
    assert main(["compare", str(scene.path), "--modal-result", str(judged), "--fem-result", str(reference)]) == 0
    out = capsys.readouterr().out
    assert "metrics taken over t from 0 to 0.5 s only, where the modal model left its validity" in out
    assert "Beyond validity (t > 0.5 s to 1 s), not judged: the modal model: " in out
    assert "not judged: the FE reference (itself still valid there): " in out
    assert "e+20" not in out.split("Beyond validity")[0].split("metrics taken")[1]     # the table is the valid part's


def test_a_static_path_is_drawn_faint_beyond_its_flag_and_its_axes_fit_the_steps_before(monkeypatch):
    """A load path flagged at step fraction 0.5 whose tip runs off by 1e6 m after: the axes span the
    valid steps (tip within 0.1 m, load factor within 0.5) and the steps beyond are drawn faint."""
    from comparisons.report import figures
    monkeypatch.setattr(figures, "_png", lambda fig: fig)
    s = np.linspace(0.0, 1.0, 21)
    dx = np.where(s <= 0.5, 0.1 * s, 1e6 * s)
    fig = figures.load_deflection({"modal model": (dx, 0.2 * dx, s, s), "FE reference": (0.1 * s, 0.02 * s, s, s)},
                                  "tip", invalid_from=0.5)
    x_axis, y_axis = fig.axes
    assert x_axis.get_xlim()[1] < 0.1 and x_axis.get_ylim()[1] < 0.55
    assert any(line.get_alpha() == 0.25 for line in x_axis.lines)
