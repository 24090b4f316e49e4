"""`beamval study` writes its outputs and its store only into folders of their own
(comparisons/runs/folders.py): a folder holding files of the user's is refused with exit 2 before
any run and left as it was; a new or empty folder, or one a study made, is written, and what else
lies in a study's folder stays; an earlier beamval's store, unmarked, is used as it is. The points'
runs are copies of two short runs, so the tests time the folders, not the models."""
import shutil
from pathlib import Path

import pytest

from comparisons.cli import main
from comparisons.runs import folders
from comparisons.runs.parallel import Outcome
from comparisons.runs.run import run_scene
from comparisons.scenes.reader import BUNDLED, parse_scene
from comparisons.studies import study as study_module
from comparisons.studies.store import Store

from conftest import users_folder

SWEEP = ["--sweep", "modal.transverse_modes=1,3"]


@pytest.fixture(scope="module")
def short(tmp_path_factory):
    """A 0.02 s elasto-plastic pendulum and one run of each model on it."""
    folder = tmp_path_factory.mktemp("short")
    text = (BUNDLED / "paper_single_epp.toml").read_text().replace("duration = 2.0", "duration = 0.02")
    path = folder / "short_epp.toml"
    path.write_text(text)
    scene = parse_scene(text, path)
    return path, {m: run_scene(scene, m, out=folder / f"short.{m}.h5", progress=False)[0] for m in ("modal", "fem")}


@pytest.fixture
def copied_runs(short, monkeypatch):
    """Every point's run is a copy of the short run of its model."""
    _, made = short

    def copy(tasks, *args, **kwargs):
        for t in tasks:
            Path(t.out).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(made[t.model], t.out)
        return [Outcome(t, "ok", 0.02, 0.0) for t in tasks], []
    monkeypatch.setattr(study_module, "run_tasks", copy)


def files_in(folder: Path) -> dict:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


@pytest.mark.parametrize("option", ["--out", "--store"])
def test_a_folder_of_the_users_is_refused_before_any_run_and_kept(short, tmp_path, monkeypatch, capsys, option):
    path, _ = short
    mine = users_folder(tmp_path)
    before = files_in(mine)
    monkeypatch.setattr(study_module, "run_tasks", lambda *a, **k: pytest.fail("a point ran"))
    other = {"--out": ["--store", str(tmp_path / "store")], "--store": ["--out", str(tmp_path / "out")]}[option]
    assert main(["study", str(path), *SWEEP, option, str(mine), *other, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith(f"beamval: {mine}: ")
    assert "2 files (notes.txt, sub/data.csv)" in err and f"give another {option}" in err
    assert files_in(mine) == before
    assert not (tmp_path / "out").exists() and not (tmp_path / "store").exists()


@pytest.mark.slow          # in benchmarks/run_slow.sh, to keep the default test run in its budget
def test_a_new_folder_is_written_and_written_again_with_what_else_lies_there(short, tmp_path, copied_runs, capsys):
    path, _ = short
    out, store = tmp_path / "new" / "study", tmp_path / "store"
    argv = ["study", str(path), *SWEEP, "--out", str(out), "--store", str(store), "--quiet"]
    assert main(argv) == 0
    assert (out / ".beamval-study").exists() and (store / ".beamval-store").exists()
    (out / "notes.txt").write_text("my notes")
    (out / "study.csv").write_text("the first table")
    assert main(argv) == 0
    assert (out / "notes.txt").read_text() == "my notes"          # a study deletes nothing
    assert (out / "study.csv").read_text().startswith("model,")
    assert "2 points" in capsys.readouterr().out


def test_an_empty_folder_takes_a_study_with_a_store_of_its_own(short, tmp_path, copied_runs):
    path, _ = short
    out = tmp_path / "empty"
    out.mkdir()
    assert main(["study", str(path), *SWEEP, "--out", str(out), "--no-store", "--quiet"]) == 0
    assert (out / "study.csv").exists() and (out / "runs" / ".beamval-store").exists()


def test_an_earlier_beamvals_unmarked_store_is_used_and_one_holding_more_refused(tmp_path):
    root = tmp_path / "store"
    key = "ab" + "0" * 62
    entry = root / "ab" / f"{key}.h5"
    entry.parent.mkdir(parents=True)
    entry.write_bytes(b"an entry")
    (root / "ab" / f"{key}.mesh.xdmf").write_text("<Xdmf/>")
    (root / "cd").mkdir()
    Store(root).claim()
    assert (root / ".beamval-store").exists() and entry.read_bytes() == b"an entry"

    (root / ".beamval-store").unlink()
    (root / "notes.txt").write_text("my notes")
    with pytest.raises(folders.FolderError, match=r"1 file \(notes.txt\)"):
        Store(root).check()
