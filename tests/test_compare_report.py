"""`beamval compare` gates on a scene's thresholds; `beamval report` writes pages whose numbers are the
result files' own, and that a browser shows without the network."""
from html.parser import HTMLParser

import h5py
import numpy as np
import pytest

from comparisons.cli import main
from test_results_cli import short_scene

# The first 50 ms of the elasto-plastic double pendulum: the models agree to a few percent of peak there
# (tests/test_results_cli.py); the limits leave a factor of about two over what is measured.
THRESHOLDS = """
[acceptance]
"theta_1.max_rel" = 0.01
"w_mid_1.max_rel" = 0.05
"w_mid_2.max_rel" = 0.05
"M_mid_1.max_rel" = 0.08
"""


def scene_with_thresholds(tmp_path):
    path = short_scene(tmp_path, "paper_double_epp")
    text = path.read_text().replace("elements_per_beam = 40\ndt = 2.5e-5", 'resolution = "default"')
    assert 'resolution = "default"' in text
    path.write_text(text + THRESHOLDS)
    return path


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("compare")
    scene = scene_with_thresholds(tmp)
    code = main(["compare", str(scene), "--out", str(tmp), "--jobs", "1", "--quiet"])
    return tmp, scene, code


def test_compare_meets_the_thresholds_of_an_agreeing_pair(compared, capsys):
    _, _, code = compared
    assert code == 0


def test_a_perturbed_modal_run_is_caught(compared, capsys):
    """Halving E in the modal run only doubles its static sag: w_mid is off by about its own size."""
    tmp, scene, _ = compared
    soft = tmp / "soft.toml"
    soft.write_text(scene.read_text().replace("youngs_modulus = 2.1e11", "youngs_modulus = 1.05e11"))
    assert main(["run", str(soft), "--model", "modal", "--out", str(tmp / "soft.modal.h5"), "--quiet"]) == 0
    capsys.readouterr()
    # the soft run is of another scene: refused, unless forced, and then said so
    args = ["compare", str(scene), "--modal-result", str(tmp / "soft.modal.h5"),
            "--fem-result", str(tmp / f"{scene.stem}.fem.h5")]
    assert main(args) == 2
    assert "soft.modal.h5" in capsys.readouterr().err
    code = main(args + ["--force"])
    captured = capsys.readouterr()
    assert code == 1
    assert "w_mid_1.max_rel" in captured.out and "w_mid_2.max_rel" in captured.out
    assert "forced" in captured.out and "warning" in captured.err


class _Tables(HTMLParser):
    """Every <table> as a list of rows of cell texts."""

    def __init__(self):
        super().__init__()
        self.tables, self._row, self._cell = [], None, None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._row is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.tables[-1].append(self._row)
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    scene = scene_with_thresholds(tmp)
    out = tmp / "reports"
    assert main(["report", str(scene), "--out", str(out), "--jobs", "1", "--quiet"]) == 0
    return out, scene


def test_report_tables_match_the_result_files(report):
    out, scene = report
    page = (out / f"{scene.stem}.html").read_text()
    parser = _Tables()
    parser.feed(page)
    metrics_table = next(t for t in parser.tables if t[0][:2] == ["quantity", "max |err|"])
    with h5py.File(out / "data" / f"{scene.stem}.modal.h5") as fm, h5py.File(out / "data" / f"{scene.stem}.fem.h5") as ff:
        np.testing.assert_allclose(fm["t"][()], ff["t"][()], atol=1e-12)      # one grid: no interpolation
        checked = 0
        for row in metrics_table[1:]:
            q = row[0]
            modal, fem = fm["series"][q][()], ff["series"][q][()]
            max_err = np.max(np.abs(modal - fem))
            assert float(row[1]) == pytest.approx(max_err, rel=1e-3, abs=1e-300), q   # 4 significant digits
            if np.max(np.abs(fem)) > 0:
                assert float(row[2]) == pytest.approx(max_err / np.max(np.abs(fem)), rel=1e-3), q
            checked += 1
    assert checked >= 8            # theta, omega, w, M and both fibres' eps_p of two beams


def test_report_pages_load_offline_in_a_browser(report):
    browser = pytest.importorskip("browser")
    if browser.chromium_path() is None:
        pytest.skip("Debian's chromium is not installed (.ci/run installs it)")
    out, scene = report
    index, page = browser.check_pages([out / "index.html", out / f"{scene.stem}.html"])
    assert index.ok and not index.external_links, index.problems()
    assert page.ok and not page.external_links, page.problems()
    # every series overlay and discrepancy plot, the alpha plot, three energy plots and the beam pictures
    assert page.figures >= 2 * 10 + 1 + 3 + 2, page.figures


def test_beam_snapshots_agree_with_the_series_they_were_taken_with(report):
    """The pictures' centre lines are the runs' own state: the chord of each snapshot gives theta_i
    (exactly, both define it as atan2 of tip - root), beams stay joined at the hinge, and the point at
    l/2 sits w_mid_i off the chord (a station of both: a node of the FE mesh, a probe of the modal model)."""
    from comparisons.runs.results import read_result

    out, scene = report
    for model in ("fem", "modal"):
        r = read_result(out / "data" / f"{scene.stem}.{model}.h5")
        snaps = r.snapshots
        assert len(snaps["t"]) == 3
        for k, ts in enumerate(snaps["t"]):
            i = int(np.argmin(np.abs(r.t - ts)))
            assert abs(r.t[i] - ts) < 1e-9
            for b in range(2):
                p, x = snaps["position"][b][k], snaps["x_ref"][b]
                chord = p[-1] - p[0]
                assert np.arctan2(chord[1], chord[0]) == pytest.approx(r.series[f"theta_{b + 1}"][i], abs=1e-12)
                normal = np.array([-chord[1], chord[0]]) / np.linalg.norm(chord)
                mid = np.array([np.interp(0.5, x, p[:, c]) for c in range(2)])
                w = r.series[f"w_mid_{b + 1}"][i]
                assert (mid - p[0]) @ normal == pytest.approx(w, rel=1e-9, abs=1e-15), (model, b, ts)
            np.testing.assert_allclose(snaps["position"][0][k][-1], snaps["position"][1][k][0], atol=1e-12)
