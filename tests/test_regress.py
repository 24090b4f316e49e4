"""Golden baselines guard both models: the scenes as they are now match their baselines, and a
deliberate small change (Young's modulus up 1 %) is caught and named."""
import shutil

import numpy as np
import pytest

from comparisons.cli import main
from comparisons.runs import baselines
from comparisons.scenes.reader import BUNDLED


def test_every_baselined_scene_still_gives_its_answer(capsys):
    assert main(["regress"]) == 0
    out = capsys.readouterr().out
    assert out.count("ok   ") == len(list(baselines.DEFAULT.glob("*.h5"))) >= 10


def test_a_one_percent_stiffer_beam_is_caught(tmp_path, capsys):
    changed = tmp_path / "paper_single_epp.toml"
    changed.write_text((BUNDLED / "paper_single_epp.toml").read_text().replace("youngs_modulus = 2.1e11",
                                                                                "youngs_modulus = 2.121e11"))
    for model in ("modal", "fem"):
        moved, same_scene = baselines.regress(str(changed), model)
        assert not same_scene
        names = {s.column for s in moved}
        # a stiffer beam vibrates faster and sags less: its deflection and moment move, the swing barely
        assert {"w_mid_1", "M_mid_1"} <= names, (model, names)
        w = next(s for s in moved if s.column == "w_mid_1")
        assert w.size > 100 * w.tolerance and 0 < w.time <= baselines.DURATION
    assert main(["regress", str(changed)]) == 1
    assert "FAIL paper_single_epp [modal] (the scene's text differs" in capsys.readouterr().out


def test_bless_reports_what_changed(tmp_path, monkeypatch, capsys):
    """Blessing twice changes nothing; after an edit of the scene it says what moved (the other
    build is this build here: the tolerance derivation is not what this tests)."""
    monkeypatch.setattr(baselines, "compute_other_build",
                        lambda path, model: baselines.compute(baselines.load_scene(path), model)[1])
    folder = tmp_path / "baselines"
    scene = tmp_path / "paper_single_elastic.toml"
    shutil.copy(BUNDLED / "paper_single_elastic.toml", scene)
    assert main(["bless", str(scene), "--baselines", str(folder)]) == 0
    assert main(["bless", str(scene), "--baselines", str(folder)]) == 0
    assert capsys.readouterr().out.count("unchanged") == 2
    scene.write_text(scene.read_text().replace("density = 7800.0", "density = 7900.0"))
    assert main(["bless", str(scene), "--baselines", str(folder)]) == 0
    out = capsys.readouterr().out
    assert out.count("what changed:") == 2 and "the scene text changed" in out and "w_mid_1: moved by" in out
    b = baselines.read(folder / "paper_single_elastic.modal.h5")
    assert b.tolerance["w_mid_1"] == pytest.approx(baselines.SAFETY * baselines.ROUND_OFF
                                                   * np.max(np.abs(b.samples[:, b.columns.index("w_mid_1")])))
