"""A small mode study of the elasto-plastic single pendulum (0.1 s): the table reads back, its Pareto
flags follow from its rows, the deflection and moment errors fall with the modes, the store spares
a second run and recomputes a damaged entry, and the points run on Dask give the same table."""
import math
from pathlib import Path

import pytest

from comparisons.scenes.reader import BUNDLED, parse_scene
from comparisons.studies import design, study as study_module
from comparisons.studies.store import Store
from comparisons.studies.outputs import write_outputs
from comparisons.studies.study import read_csv, run_study

QUANTITIES = ("w_mid_1", "M_mid_1", "eps_p_bot_1")


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    folder = tmp_path_factory.mktemp("study")
    text = (BUNDLED / "paper_single_epp.toml").read_text().replace("duration = 2.0", "duration = 0.1")
    path = folder / "short_epp.toml"
    path.write_text(text)
    return parse_scene(text, path)


@pytest.fixture(scope="module")
def first(scene, tmp_path_factory):
    folder = tmp_path_factory.mktemp("first")
    points = design.sweep_points(scene, ["modal.transverse_modes=1,3,6"])
    store = Store(folder / "store")
    st = run_study(scene, points, folder, reference_resolution="default", jobs=2, store=store, progress=False)
    write_outputs(st, folder)
    return folder, points, store, st


def test_the_table_reads_back_with_its_pareto_flags(first):
    folder, _, _, st = first
    rows = read_csv(folder / "study.csv")
    assert [r["transverse_modes"] for r in rows] == [1, 3, 6] and all(r["model"] == "modal" for r in rows)
    for r, kept in zip(rows, st.rows):
        for q in QUANTITIES:
            assert r[f"{q}.rms_rel"] == kept[f"{q}.rms_rel"]          # repr round-trips a float
    for q in QUANTITIES:
        col = f"{q}.rms_rel"
        for r in rows:
            dominated = any(o is not r and o["wall_s"] <= r["wall_s"] and o[col] <= r[col]
                            and (o["wall_s"] < r["wall_s"] or o[col] < r[col]) for o in rows)
            assert r[f"pareto.{q}"] is (not dominated)
        assert any(r[f"pareto.{q}"] for r in rows)                   # the most accurate point always is
    assert all(r["pareto"] is any(r[f"pareto.{q}"] for q in st.quantities) for r in rows)
    page = (folder / "study.html").read_text()
    assert "Cheapest configuration" in page and "1 against 3 transverse modes" in page


def test_errors_fall_as_modes_are_added(first):
    """Galerkin with more modes of the same family: the deflection and moment errors fall (by a
    factor of two at least from 1 to 6 modes); the floor (the reference against its refinement) is
    below every one of them."""
    _, _, _, st = first
    for q in ("w_mid_1", "M_mid_1"):
        e = [r[f"{q}.rms_rel"] for r in st.rows]
        assert e[0] > e[1] > e[2] and e[2] < 0.5 * e[0], (q, e)
        assert st.floor[q] < e[2]
    assert st.unresolved == []


def test_a_second_study_computes_nothing(first, monkeypatch):
    folder, points, store, st = first
    monkeypatch.setattr(study_module, "run_tasks", lambda *a, **k: pytest.fail("a stored point ran again"))
    again = run_study(st.scene, points, folder, reference_resolution="default", store=store, progress=False)
    assert [r["wall_s"] for r in again.rows] == [r["wall_s"] for r in st.rows]


def test_a_damaged_store_entry_is_computed_again(first, monkeypatch):
    folder, points, store, st = first
    entry = store.path(st.scene, "modal", points[1].options)
    data = bytearray(entry.read_bytes())
    middle = len(data) // 2
    data[middle:middle + 4096] = bytes(4096)
    entry.write_bytes(bytes(data))
    assert store.usable(st.scene, "modal", points[1].options)[1].startswith("damaged")
    ran = []
    real = study_module.run_tasks

    def counting(tasks, *args, **kwargs):
        ran.extend(t.overrides for t in tasks)
        return real(tasks, *args, **kwargs)
    monkeypatch.setattr(study_module, "run_tasks", counting)
    again = run_study(st.scene, points, folder, reference_resolution="default", store=store, jobs=1, progress=False)
    assert ran == [points[1].overrides]
    for a, b in zip(again.rows, st.rows):
        assert a["w_mid_1.rms_rel"] == b["w_mid_1.rms_rel"]          # the model is deterministic


@pytest.mark.slow          # in benchmarks/run_slow.sh, to keep the default test run in its budget
def test_the_points_run_on_dask_give_the_same_table(first, tmp_path):
    distributed = pytest.importorskip("distributed")
    _, points, _, st = first
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_dask = run_study(st.scene, points, tmp_path, reference_resolution="default", store=Store(tmp_path / "store"),
                            progress=False, scheduler=cluster.scheduler_address)
    assert len(on_dask.rows) == len(st.rows)
    for a, b in zip(on_dask.rows, st.rows):
        for q in st.quantities:
            for m in ("max_rel", "rms_rel"):
                x, y = a[f"{q}.{m}"], b[f"{q}.{m}"]
                assert (math.isnan(x) and math.isnan(y)) or abs(x - y) <= 1e-12 * max(abs(y), 1e-300), (q, m, x, y)


@pytest.mark.parametrize("argv, words", [
    (["--sweep", "modal.transverse_modes=0,3"], "modal.transverse_modes: 0 must be >= 1"),
    (["--sweep", "modal.foo=1"], "modal.foo: unknown option"),
    (["--sweep", "transverse_modes=1"], "write KEY=V1,V2,..."),
    (["--sweep", "modal.grid=[20,10"], "not TOML values"),
    (["--sweep", "fem.dt=3e-4"], "must divide scene.output_interval"),
    (["--sweep", "modal.transverse_modes=1", "--target", "M_mid_1.freq_ref_hz=1"], "max_rel, rms_rel"),
    ([], "nothing to run"),
])
def test_a_bad_study_is_refused_before_any_run(tmp_path, capsys, monkeypatch, argv, words):
    from comparisons.cli import main
    monkeypatch.setattr(study_module, "run_tasks", lambda *a, **k: pytest.fail("a point ran"))
    assert main(["study", "paper_single_epp", "--no-store", "--out", str(tmp_path), "--quiet"] + argv) == 2
    assert words in capsys.readouterr().err
    assert not (tmp_path / "study.csv").exists()


def test_a_quantity_the_reference_does_not_resolve_is_judged_against_no_target(first):
    """A reference that moves by 5 % under refinement (the double pendulum's inner fibres) cannot say
    which configuration reaches 1 % or 10 %: none is named, and the findings say why."""
    from dataclasses import replace

    from comparisons.studies.page import findings
    _, _, _, st = first
    assert st.cheapest("w_mid_1", "rms_rel", 0.5) is not None
    shaky = replace(st, floor={**st.floor, "w_mid_1": 0.05})
    assert shaky.unresolved == ["w_mid_1"] and shaky.cheapest("w_mid_1", "rms_rel", 0.5) is None
    assert any("not converged" in f and "midspan deflection" in f for f in findings(shaky))


def test_the_study_page_loads_offline_in_a_browser(first):
    browser = pytest.importorskip("browser")
    if browser.chromium_path() is None:
        pytest.skip("Debian's chromium is not installed (.ci/run installs it)")
    folder, _, _, st = first
    check = browser.check_page(folder / "study.html", report_root=folder)
    assert check.ok and not check.external_links, check.problems()
    # an error-against-cost chart per main quantity, one against the modes, and figure 6
    assert check.figures >= 3 + 1 + 1, check.figures


def test_a_point_judged_on_a_shortened_span_says_so(first, tmp_path, capsys, monkeypatch):
    """Against a reference flagged at 0.05 s (its own series, the flag added), every point is judged
    up to 0.05 s only: study.csv says so in judged_until, and each metric is the one of the series
    cut there, recomputed here from the result files; --target says the span too. Nothing runs:
    the points are in the store."""
    from comparisons.cli import main
    from comparisons.metrics.compare import compare_scene
    from comparisons.runs.results import read_result, write_result
    folder, points, store, st = first
    ref = read_result(st.paths["reference"])
    flag = 0.05
    flagged = write_result(tmp_path / "flagged.fem.h5", model=ref.model, scene=st.scene, t=ref.t, series=ref.series,
                           options=ref.options, stats=ref.stats, metadata=ref.metadata,
                           validity=f"invalid from t = {flag} s: plastic strain 0.06 exceeds its limit 0.05",
                           violation={"t": flag, "quantity": "plastic strain", "value": 0.06, "limit": 0.05})
    monkeypatch.setattr(study_module, "run_tasks", lambda *a, **k: pytest.fail("a stored point ran again"))
    short = run_study(st.scene, points, tmp_path / "out", reference_file=flagged, store=store, progress=False)
    write_outputs(short, tmp_path / "out")
    rows = read_csv(tmp_path / "out" / "study.csv")
    assert [r["judged_until"] for r in rows] == [flag] * len(points)
    assert all(r["judged_until"] is None for r in read_csv(folder / "study.csv"))       # valid: the whole run
    keep = ref.t <= flag
    for p, row in zip(points, rows):
        res = read_result(st.paths[p])
        mine = res.t <= flag
        cut = compare_scene(st.scene, res.t[mine], {k: v[mine] for k, v in res.series.items()},
                            ref.t[keep], {k: v[keep] for k, v in ref.series.items()})
        for q in QUANTITIES:
            assert row[f"{q}.rms_rel"] == cut.row(q)["rms_rel"], (p, q)
    assert "judged up to where a run left its validity" in (tmp_path / "out" / "study.html").read_text()
    assert main(["study", str(st.scene.path), "--sweep", "modal.transverse_modes=1,3,6", "--reference", str(flagged),
                 "--store", str(store.root), "--out", str(tmp_path / "again"), "--quiet",
                 "--target", "w_mid_1.rms_rel=10"]) == 0
    assert f"judged up to t = {flag:.4g} s only" in capsys.readouterr().out


def test_the_error_charts_draw_the_floor_within_their_axes_and_name_the_front(first, monkeypatch):
    """The reference's floor lies inside each error chart's y-range (log axes: a horizontal line does
    not widen them by itself, and the floor sits below every point here), with a legend entry; the
    Pareto front's points carry their labels; and only the models the study ran have rows."""
    from comparisons.studies import page
    _, _, _, st = first
    monkeypatch.setattr(page, "_png", lambda fig: fig)
    for q in ("w_mid_1", "M_mid_1"):
        ax = page.cost_chart(st, q).axes[0]
        low, high = ax.get_ylim()
        assert low < st.floor[q] < high, (q, st.floor[q], ax.get_ylim())
        assert any("floor" in t.get_text() for t in ax.get_legend().get_texts())
        front = {page.point_name(r) for r in st.rows if r[f"pareto.{q}"]}
        assert front and front == {t.get_text() for t in ax.texts}
    ax = page.factor_chart(st, "transverse_modes", page.main_quantities(st)).axes[0]
    low, high = ax.get_ylim()
    assert all(low < st.floor[q] < high for q in page.main_quantities(st) if st.floor.get(q, 0) > 0)
    table = page.cheapest_table(st)
    assert ">modal<" in table and ">fem<" not in table
