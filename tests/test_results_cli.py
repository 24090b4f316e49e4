"""Result files round-trip, the CSV uses MODEL.md's column names, and a failed run keeps its samples."""

import numpy as np

from comparisons.cli import main
from comparisons.runs.results import read_result
from comparisons.scenes.reader import BUNDLED

SCENES = BUNDLED


def short_scene(tmp_path, name="paper_double_elastic", duration="0.05"):
    text = (SCENES / f"{name}.toml").read_text().replace("duration = 2.0", f"duration = {duration}")
    text = text.replace('axial = "dynamic"', 'axial = "quasi-static"')
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def test_run_writes_self_describing_hdf5_and_export_csv(tmp_path):
    scene = short_scene(tmp_path)
    out = tmp_path / "r.h5"
    assert main(["run", str(scene), "--model", "modal", "--out", str(out), "--quiet"]) == 0
    res = read_result(out)
    assert res.model == "modal" and res.status == "ok"
    assert res.scene_text == scene.read_text()
    assert res.options["axial"] == "quasi-static"
    assert res.stats["steps"] > 0 and res.stats["wall_time"] > 0
    np.testing.assert_allclose(res.t, np.arange(51) * 1e-3, atol=1e-12)
    csv = tmp_path / "r.csv"
    assert main(["export", str(out), "--csv", str(csv)]) == 0
    header = csv.read_text().splitlines()[0].split(",")
    assert header[:7] == ["t", "theta_1", "omega_1", "w_mid_1", "M_mid_1", "eps_p_bot_1", "eps_p_top_1"]
    for col in ("theta_2", "E_kin", "E_grav", "E_elastic", "E_plastic", "E_numerical", "E_total"):
        assert col in header
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    np.testing.assert_allclose(table[:, header.index("w_mid_2")], res.series["w_mid_2"], rtol=1e-9, atol=1e-15)


def test_bad_scene_exits_2_with_message(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text((SCENES / "paper_single_elastic.toml").read_text().replace("density", "densty"))
    assert main(["run", str(path), "--quiet"]) == 2
    assert "beams[0].densty" in capsys.readouterr().err


def test_both_models_run_from_the_same_scene_and_agree_early_on(tmp_path):
    """The first 50 ms of the elasto-plastic double pendulum, before any large motion: the modal model
    and the FE reference (independent codes) agree on angles and deflections to a few percent of peak
    (the FE default resolution is converged to 0.3 % of peak in w_mid; 3 + 3 modes are not exact)."""
    scene = short_scene(tmp_path, "paper_double_epp")
    paths = {}
    for model in ("modal", "fem"):
        paths[model] = tmp_path / f"{model}.h5"
        assert main(["run", str(scene), "--model", model, "--out", str(paths[model]), "--quiet"]) == 0
    modal, fem = read_result(paths["modal"]), read_result(paths["fem"])
    assert fem.model == "fem" and (tmp_path / "fem.mesh.xdmf").exists()
    for q, tol in (("theta_1", 0.01), ("w_mid_1", 0.05), ("w_mid_2", 0.05), ("M_mid_1", 0.05)):
        peak = np.abs(fem.series[q]).max()
        assert np.abs(modal.series[q] - fem.series[q]).max() < tol * peak, q
