"""The metrics against analytic or hand-computed values, tolerances derived in place; and the registry
that lists them."""
import math
from pathlib import Path

import numpy as np
import pytest

from comparisons.metrics import energy, errors, events, grids, oscillation, registry, tables, thresholds

H = 1e-3                                  # the models' output interval
T_RUN = np.arange(2001) * H               # the paper's 2 s at 1 kHz, built as i * dt like the models


def hann_leakage(lam, w, L):
    """First-order bound eps on the decay ratio's relative error (amplitude_decay_ratio docstring):
    |K(-2 lam + 2 i w)| / K(-2 lam), K(s) = int_{-L/2}^{L/2} cos^2(pi tau / L) exp(s tau) d tau."""
    def K(s):
        k = 2 * np.pi / L
        return np.sinh(s * L / 2) * k**2 / (s * (s**2 + k**2))
    return abs(K(complex(-2 * lam, 2 * w))) / K(complex(-2 * lam, 0)).real


# ------------------------------------------------------------------ errors

def test_phase_shifted_sine_max_and_rms_errors():
    # model - ref = A sin(wt + p + d) - A sin(wt + p) = 2 A sin(d/2) cos(wt + p + d/2)
    A, f, p, d = 1.7, 5.0, 0.37, 0.3
    w = 2 * np.pi * f
    t = np.arange(3 * 400 + 1) * 0.2 / 400          # 3 whole periods, 400 samples each
    h = t[1] - t[0]
    ref, model = A * np.sin(w * t + p), A * np.sin(w * t + p + d)
    peak_err = 2 * A * abs(math.sin(d / 2))
    # the sampled max lies within h/2 of the true one: it is below it by a factor >= cos(w h / 2)
    sampling = math.cos(w * h / 2)
    assert peak_err * sampling <= errors.max_abs_error(ref, model) <= peak_err * (1 + 1e-12)
    # over whole periods the trapezoid rule integrates cos^2 of a sampled harmonic exactly
    assert errors.rms_error(t, ref, model) == pytest.approx(peak_err / math.sqrt(2), rel=1e-12)
    # relative to the sampled reference peak (itself within the same factor of A)
    rel = errors.relative_to_peak(errors.max_abs_error(ref, model), ref)
    assert 2 * abs(math.sin(d / 2)) * sampling <= rel <= 2 * abs(math.sin(d / 2)) / sampling
    assert errors.relative_to_peak(errors.rms_error(t, ref, model), ref) == pytest.approx(
        math.sqrt(2) * abs(math.sin(d / 2)), rel=1 - sampling)


def test_identical_inputs_give_exactly_zero_errors():
    x = 0.3 * np.sin(7 * T_RUN) + 0.01 * T_RUN**2
    t, xr, xm, how = grids.on_common_grid(T_RUN, x, T_RUN.copy(), x.copy())
    assert how == "same grid"
    assert errors.max_abs_error(xr, xm) == 0.0
    assert errors.rms_error(t, xr, xm) == 0.0
    assert errors.mean_error(t, xr, xm) == 0.0
    assert errors.relative_to_peak(errors.max_abs_error(xr, xm), xr) == 0.0
    row, = tables.compare_series(T_RUN, {"w_mid_1": x}, T_RUN, {"w_mid_1": x}, ["w_mid_1"])
    assert [row[k] for k in ("max_abs", "max_rel", "rms_abs", "rms_rel", "mean_error", "freq_diff_hz")] == [0.0] * 6
    assert row["decay_ref"] == row["decay_model"]


def test_relative_error_of_an_identically_zero_reference_is_nan():
    zero = np.zeros(11)
    assert math.isnan(errors.relative_to_peak(1e-7, zero))
    assert math.isnan(errors.relative_to_peak(0.0, zero))          # 0 / 0 too: not defined, not 0


def test_mean_error_of_an_offset_copy():
    ref = 0.5 * np.sin(2 * np.pi * 3.3 * T_RUN) - 0.2 * T_RUN
    assert errors.mean_error(T_RUN, ref, ref + 0.3) == pytest.approx(0.3, abs=1e-14)
    # time mean of a sine over whole periods (2 s of 2.5 Hz) is its offset, exactly by trapezoid
    assert errors.time_mean(T_RUN, 0.7 + np.sin(2 * np.pi * 2.5 * T_RUN)) == pytest.approx(0.7, abs=1e-14)


# ------------------------------------------------------------------ grids

def test_same_sine_on_two_grids_errs_by_at_most_the_linear_interpolation_bound():
    A, w = 1.0, 2 * np.pi * 5.0
    h_model = 1.3e-3                                   # not a multiple of the reference's 1 ms
    t_model = np.arange(int(2.0 / h_model) + 1) * h_model
    t, xr, xm, how = grids.on_common_grid(T_RUN, A * np.sin(w * T_RUN), t_model, A * np.sin(w * t_model))
    assert how == f"model interpolated linearly onto the reference's {len(t)} times in [0, {t_model[-1]:g}] s"
    assert t[0] == 0.0 and t[-1] <= t_model[-1] and np.all(np.isin(t, T_RUN))
    assert len(t) == int(t_model[-1] / H) + 1
    bound = h_model**2 * w**2 * A / 8                  # |x - linear interpolant| <= h^2 max|x''| / 8
    assert errors.max_abs_error(xr, xm) <= bound
    assert errors.rms_error(t, xr, xm) <= bound
    assert errors.max_abs_error(xr, xm) > 0.1 * bound       # the interpolation path was really taken


def test_non_finite_samples_restrict_the_common_span():
    x = np.sin(T_RUN)
    broken = x.copy()
    broken[1200:] = np.nan                             # a run that stopped at t = 1.2 s
    t, xr, xm, how = grids.on_common_grid(T_RUN, x, T_RUN, broken)
    assert t[-1] == T_RUN[1199] and np.all(np.isfinite(xm)) and how.startswith("same grid, restricted")
    assert errors.max_abs_error(xr, xm) == 0.0
    t2 = np.arange(1500) * 0.8e-3                      # other grid, stops at 1.1992 s
    x2 = np.sin(t2)
    x2[1000:] = np.inf                                 # non-finite from 0.8 s
    t, xr, xm, how = grids.on_common_grid(T_RUN, x, t2, x2)
    assert t[-1] <= t2[999] and t[-1] > t2[999] - H and how.startswith("model interpolated")
    t, xr, xm, how = grids.on_common_grid(T_RUN, x, T_RUN + 5.0, x)
    assert t.size == 0 and how.startswith("no common time span") and math.isnan(errors.max_abs_error(xr, xm))


# ------------------------------------------------------------------ oscillation

@pytest.mark.parametrize("f, lam", [(9.4, 0.8), (14.77, 0.2), (4.3, 1.5)])
def test_decay_ratio_of_a_damped_sine(f, lam):
    w = 2 * np.pi * f
    x = 2e-3 * np.exp(-lam * T_RUN) * np.sin(w * T_RUN + 0.9) + 0.4 - 0.3 * T_RUN
    exact = math.exp(-lam * (1.75 - 0.25))             # quarter windows centred at 0.25 s and 1.75 s
    # first-order bound eps, plus second-order terms (eps^2 and the detrend's removal of the
    # oscillation's projection on a line) that are below a tenth of eps for these w L >= 13
    eps = hann_leakage(lam, w, 0.5)
    assert abs(oscillation.amplitude_decay_ratio(T_RUN, x) / exact - 1) <= 1.1 * eps


def test_oscillation_amplitude_of_a_sine_about_a_trend():
    w = 2 * np.pi * 9.4
    t = T_RUN[:501]
    x = 0.8 * np.sin(w * t + 0.2) + 3.0 + 2.0 * t
    # relative error of the amplitude <= eps / 2 (half the variance's leakage)
    assert oscillation.oscillation_amplitude(t, x) == pytest.approx(0.8, rel=0.55 * hann_leakage(0.0 + 1e-12, w, 0.5))
    assert math.isnan(oscillation.amplitude_decay_ratio(T_RUN, np.ones_like(T_RUN)))   # nothing oscillates


def test_dominant_frequency_of_sines_with_non_integer_periods():
    bin_width = 1 / (len(T_RUN) * H)
    # the accuracy stated in dominant_frequency's docstring: 1e-4 bin from 10 periods in the
    # record, 3e-3 bin with 4; a sine decaying by e over 2 s keeps >= 10 periods of weight
    for f0, decay, tol_bins in ((7.3, 0.0, 1e-4), (11.2, 0.5, 1e-4), (2.13, 0.0, 3e-3)):  # 14.6, 22.4, 4.26 periods
        x = 0.8 * np.exp(-decay * T_RUN) * np.sin(2 * np.pi * f0 * T_RUN + 1.1) + 0.2 + 0.05 * T_RUN
        assert abs(oscillation.dominant_frequency(T_RUN, x) - f0) < tol_bins * bin_width


def test_dominant_frequency_band_skips_a_slow_swing():
    # like the pendulum's w_mid: a slow swing ten times the vibration's amplitude
    x = 1.0 * np.sin(2 * np.pi * 0.4 * T_RUN) + 0.1 * np.sin(2 * np.pi * 14.7 * T_RUN)
    assert oscillation.dominant_frequency(T_RUN, x) < 1.0
    # 28 bins away the swing's Hann leakage is ~1e-5 of its peak, 1e-4 of the vibration's:
    # the vibration keeps the single-sine accuracy, 1e-3 bin is ample
    bin_width = 1 / (len(T_RUN) * H)
    assert oscillation.dominant_frequency(T_RUN, x, min_hz=1.5) == pytest.approx(14.7, abs=1e-3 * bin_width)


def test_dominant_frequency_rejects_a_non_uniform_grid():
    t = np.sort(np.r_[T_RUN, 0.5005])
    with pytest.raises(ValueError, match="uniform"):
        oscillation.dominant_frequency(t, np.sin(30 * t))
    assert math.isnan(oscillation.dominant_frequency(T_RUN, np.zeros_like(T_RUN)))


# ------------------------------------------------------------------ timing

def test_peak_time_and_shift_of_a_shifted_peak():
    bump = lambda c: np.exp(-((T_RUN - c) / 0.05) ** 2)
    # the samples are i * 1 ms, so peaks centred on samples are found exactly there
    assert events.peak_time(T_RUN, bump(0.8)) == T_RUN[800]
    shift = events.peak_time(T_RUN, -3 * bump(0.837)) - events.peak_time(T_RUN, bump(0.8))
    assert shift == pytest.approx(0.037, abs=1e-12)
    assert math.isnan(events.peak_time(T_RUN, np.zeros_like(T_RUN)))


def test_plastic_strain_peak_and_fastest_growth_times():
    i = np.arange(len(T_RUN))
    ramp = -2e-4 * np.clip((i - 500) / 100, 0, 1)     # grows on [0.5, 0.6] s, then stays
    assert events.peak_time(T_RUN, ramp) == T_RUN[600]       # the first sample at the final value
    step = lambda c: 1e-4 * (1 + np.tanh((T_RUN - c) / 0.02))
    # a symmetric step centred on a sample: its central-difference slope peaks at that sample
    assert events.fastest_growth_time(T_RUN, step(0.7)) == T_RUN[700]
    rows = tables.compare_series(T_RUN, {"eps_p_bot_1": step(0.7)}, T_RUN, {"eps_p_bot_1": step(0.75)}, ["eps_p_bot_1"])
    assert rows[0]["growth_time_shift"] == pytest.approx(0.05, abs=1e-12)
    assert rows[0]["freq_ref_hz"] is None and rows[0]["decay_model"] is None
    assert math.isnan(events.fastest_growth_time(T_RUN, np.zeros_like(T_RUN)))


def test_angular_acceleration_is_second_order():
    omega = np.sin(3 * T_RUN) + 0.5 * T_RUN**2
    err = np.abs(events.angular_acceleration(T_RUN, omega) - (3 * np.cos(3 * T_RUN) + T_RUN))
    # |omega'''| <= 27: central differences err by h^2 omega''' / 6, one-sided (edges) by h^2 omega''' / 3
    assert err[1:-1].max() <= 27 * H**2 / 6 * 1.01
    assert max(err[0], err[-1]) <= 27 * H**2 / 3 * 1.01


def test_fastest_change_times_of_two_steep_steps_under_vibration():
    t = T_RUN[:1501]
    # steps in alpha at 0.6 s and 0.91 s (jerk peaks 1000 and 500 rad/s^3) under a 63 Hz vibration
    # whose own jerk (3 * 2 pi * 63 = 1188) is larger than either
    alpha = 20 * np.tanh((t - 0.6) / 0.02) - 15 * np.tanh((t - 0.91) / 0.03) + 3 * np.sin(2 * np.pi * 63 * t)
    # smoothing by 10 ms leaves 8e-4 of the 63 Hz jerk and keeps each step's jerk symmetric
    # about its centre: the peaks stay within one sample
    found = events.fastest_change_times(t, alpha, count=2, min_separation=0.1)
    assert found == pytest.approx([0.6, 0.91], abs=H)
    raw = events.fastest_change_times(t, alpha, count=2, min_separation=0.1, smoothing_s=0)
    assert np.max(np.abs(raw - [0.6, 0.91])) >= 2 * H    # why the smoothing is there
    assert events.fastest_change_times(t, alpha, count=1) == pytest.approx([0.6], abs=H)


# ------------------------------------------------------------------ energy

def energy_set(t):
    swing = 0.6 * np.sin(3 * t) ** 2                   # energy gravity hands to the beam and back
    elastic = 0.01 * np.sin(20 * t) ** 2
    plastic = 0.002 * t
    return {"E_grav": -swing, "E_kin": swing - elastic - plastic, "E_elastic": elastic, "E_plastic": plastic}


def test_energy_residual_of_a_conserving_set_is_zero():
    s = energy_set(T_RUN)
    b = energy.energy_balance_residual(T_RUN, s)
    assert b.residual <= 1e-15 and b.exchanged_by == "E_grav"
    assert b.exchanged == np.max(0.6 * np.sin(3 * T_RUN) ** 2)


def test_energy_residual_of_a_leak_equals_the_leak():
    s = energy_set(T_RUN)
    leak = 0.003 * (1 - np.exp(-T_RUN))
    s["E_kin"] = s["E_kin"] - leak
    b = energy.energy_balance_residual(T_RUN, s)
    assert b.residual == pytest.approx(leak.max(), abs=1e-15)
    assert b.relative == pytest.approx(leak.max() / b.exchanged, rel=1e-12)


def test_energy_sign_conventions_of_load_potential_and_fe_closure():
    s = energy_set(T_RUN)
    work = 0.1 * T_RUN                                  # work done on the system by an end load
    loaded = {**s, "E_kin": s["E_kin"] + work, "E_load": -work}   # modal: E_load is the load's potential
    assert energy.energy_balance_residual(T_RUN, loaded).residual <= 1e-15
    # FE: E_numerical = E_mech(0) + W_ext - E_mech, so E_total = E_mech(0) + W_ext
    mech = {**s, "E_kin": s["E_kin"] + work - 0.004 * T_RUN}          # and the integrator dissipates 0.004 t
    e_mech = sum(mech.values())
    fe = {**mech, "E_numerical": e_mech[0] + work - e_mech}
    assert energy.energy_balance_residual(T_RUN, fe).residual == pytest.approx(work.max(), abs=1e-14)
    assert energy.energy_balance_residual(T_RUN, {**fe, "W_ext": work}).residual <= 1e-14
    drift = energy.energy_balance_residual(T_RUN, {**fe, "W_ext": work}, include_numerical=False)
    assert drift.residual == pytest.approx(0.004 * T_RUN[-1], abs=1e-14)


def test_energy_scale_without_gravity_is_the_largest_exchange():
    s = energy_set(T_RUN)
    del s["E_grav"]
    s["E_kin"] = 1.0 - s["E_elastic"] - s["E_plastic"]   # a vibrating beam in space, yielding
    b = energy.energy_balance_residual(T_RUN, s)
    assert b.exchanged_by == "E_kin" and b.residual <= 1e-15
    assert b.exchanged == pytest.approx(np.max(s["E_elastic"] + s["E_plastic"]), rel=1e-14)  # both 0 at t = 0


# ------------------------------------------------------------------ tables and thresholds

def test_rows_have_stable_keys_and_thresholds_flag_exactly_the_failures():
    ref = {"w_mid_1": 1e-3 * np.sin(2 * np.pi * 9.4 * T_RUN), "eps_p_top_1": np.zeros_like(T_RUN),
           "E_kin": 0.3 * T_RUN}
    model = {"w_mid_1": 1.2e-3 * np.sin(2 * np.pi * 9.4 * T_RUN), "eps_p_top_1": np.zeros_like(T_RUN),
             "E_kin": 0.3 * T_RUN + 0.01}
    rows = tables.compare_series(T_RUN, ref, T_RUN, model, ["w_mid_1", "eps_p_top_1", "E_kin"])
    assert all(set(r) == set(tables.ROW_KEYS) for r in rows)
    w, eps, kin = rows
    assert w["max_rel"] == pytest.approx(0.2, rel=1e-12)          # model - ref = 0.2 ref, sample by sample
    assert w["freq_diff_hz"] == pytest.approx(0.0, abs=1e-9)
    assert math.isnan(eps["max_rel"]) and eps["max_abs"] == 0.0 and eps["decay_ref"] is None
    assert kin["mean_error"] == pytest.approx(0.01, abs=1e-14) and kin["peak_time_shift"] is None
    failures = thresholds.check_thresholds(rows, {
        "w_mid_1.max_rel": 0.1,               # 0.2: exceeded
        "w_mid_1.freq_diff_hz": 0.01,         # met
        "w_mid_1.decay_model": 1.1,           # met (1 within 4e-4)
        "eps_p_top_1.max_abs": 1e-9,          # met
        "eps_p_top_1.max_rel": 0.1,           # nan: fails
        "eps_p_top_1.freq_ref_hz": 1.0,       # not computed for plastic strain: fails
        "E_kin.mean_error": 0.02,             # met
        "E_kin.max_abs": 0.005,               # 0.01: exceeded
        "M_mid_1.max_rel": 0.1,               # no such row: fails
    })
    assert {(f["quantity"], f["metric"]) for f in failures} == {
        ("w_mid_1", "max_rel"), ("eps_p_top_1", "max_rel"), ("eps_p_top_1", "freq_ref_hz"),
        ("E_kin", "max_abs"), ("M_mid_1", "max_rel")}
    exceeded = next(f for f in failures if f["metric"] == "max_rel" and f["quantity"] == "w_mid_1")
    assert exceeded["value"] == w["max_rel"] and exceeded["limit"] == 0.1
    assert "nan" in next(f for f in failures if f["quantity"] == "eps_p_top_1" and f["metric"] == "max_rel")["reason"]
    # limits bound |value|: a negative shift within the limit passes, beyond it fails
    limit = {"q.peak_time_shift": 0.005}
    assert thresholds.check_thresholds([{"quantity": "q", "peak_time_shift": -0.004}], limit) == []
    assert len(thresholds.check_thresholds([{"quantity": "q", "peak_time_shift": -0.006}], limit)) == 1


# ------------------------------------------------------------------ the registry

def test_the_registry_names_each_metric_once():
    assert len(set(registry.names())) == len(registry.METRICS)
    assert all(m.header and m.unit and m.doc for m in registry.METRICS)
    assert {m.role for m in registry.BALANCE_METRICS} == {registry.JUDGED, registry.REFERENCE}


@pytest.mark.parametrize("static", [False, True])
def test_a_row_holds_the_metrics_the_registry_applies_to_its_column(static):
    columns = {"w_mid_1": "oscillating", "eps_p_bot_1": "plastic", "E_kin": "energy", "x_tip_1": "other"}
    ramp = 1e-3 * T_RUN * (1 + np.sin(2 * np.pi * 9.4 * T_RUN))
    rows = tables.compare_series(T_RUN, {c: ramp for c in columns}, T_RUN, {c: 1.1 * ramp for c in columns},
                                 list(columns), curves=static)
    for row, kind in zip(rows, columns.values()):
        assert set(row) == set(tables.ROW_KEYS)
        computed = {k for k in registry.names(registry.SERIES_METRICS) if row[k] is not None}
        assert computed == set(registry.names(registry.series_metrics(kind, static)))
        assert computed == {m.name for m in registry.SERIES_METRICS
                            if kind in m.kinds and ("static" in m.analyses or not static)}


def test_the_metric_table_of_the_command_reference_is_the_registrys():
    page = (Path(__file__).resolve().parent.parent / "docs" / "commands.md").read_text()
    section = page.split("\n## Metrics and reports\n", 1)[1].split("\n## ", 1)[0]
    assert [block for block in section.split("\n\n") if block.startswith("|")] == [registry.markdown_table()]


def test_a_study_tabulates_and_targets_the_registrys_study_metrics():
    from comparisons.scenes.reader import SceneError
    from comparisons.studies.answer import parse_target
    from comparisons.studies.study import METRICS, PARETO_METRIC
    assert METRICS == registry.names(registry.STUDY_METRICS) == ("max_rel", "rms_rel") and PARETO_METRIC in METRICS
    assert parse_target("M_mid_1.rms_rel=0.05") == ("M_mid_1", "rms_rel", 0.05)
    with pytest.raises(SceneError, match="max_rel, rms_rel"):
        parse_target("M_mid_1.max_abs=0.05")


def test_the_old_energy_metric_names_are_read_as_the_new_ones(tmp_path):
    """energy.modal_/fem_ abs_/rel_residual, the names from before the keys were named by role,
    load as energy.judged_/reference_..., and bound the same values: a judged residual of 2e-4
    fails a bound of 1e-4 under either name, and the failure names the registry's metric."""
    from comparisons.metrics.thresholds import acceptance_problem, check_thresholds
    from comparisons.scenes.reader import BUNDLED, parse_scene
    old = {"energy.modal_rel_residual": 1e-4, "energy.modal_abs_residual": 1.0, "energy.fem_rel_residual": 0.05,
           "energy.fem_abs_residual": 2.0}
    text = (BUNDLED / "paper_single_elastic.toml").read_text() + "\n[acceptance]\n" + "".join(
        f'"{k}" = {v}\n' for k, v in old.items())
    scene = parse_scene(text, tmp_path / "old_names.toml")
    assert scene.acceptance == {"energy.judged_rel_residual": 1e-4, "energy.judged_abs_residual": 1.0,
                                "energy.reference_rel_residual": 0.05, "energy.reference_abs_residual": 2.0}
    assert set(registry.ALIASES.values()) == set(registry.names(registry.BALANCE_METRICS))
    rows = [{"quantity": "energy", "judged_rel_residual": 2e-4, "reference_rel_residual": 0.01}]
    for key in ("energy.modal_rel_residual", "energy.judged_rel_residual"):
        assert acceptance_problem(key, []) is None
        failure, = check_thresholds(rows, {key: 1e-4})
        assert (failure["metric"], failure["value"]) == ("judged_rel_residual", 2e-4)
    assert check_thresholds(rows, {"energy.fem_rel_residual": 0.05}) == []
    assert "modal_rel_residual" in acceptance_problem("energy.drift", [])        # the refusal lists the aliases
    for m in registry.BALANCE_METRICS:
        assert m.role in ("judged", "reference") and m.name.startswith(m.role + "_")
