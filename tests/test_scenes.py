"""Scene files are refused before any computation, with the file, the key and what is allowed."""
import os
from pathlib import Path

import pytest

from comparisons.scenes.reader import BUNDLED, SceneError, load_scene, parse_scene

SCENES = BUNDLED
BASE = (SCENES / "paper_single_epp.toml").read_text()


def test_shipped_scenes_load():
    for name in ("paper_single_elastic", "paper_single_epp", "paper_double_elastic", "paper_double_epp"):
        scene = load_scene(SCENES / f"{name}.toml")
        assert scene.duration == 2.0 and scene.output_interval == 0.001
    assert len(load_scene(SCENES / "paper_double_epp.toml").beams) == 2


@pytest.mark.parametrize("edit, key, words", [
    (lambda s: s.replace("length = 1.0", "lenght = 1.0"), "beams[0].lenght", "unknown key"),
    (lambda s: s.replace("length = 1.0", "length = -1.0"), "beams[0].length", "0 < x <= 1000 m"),
    (lambda s: s.replace("length = 1.0", 'length = "long"'), "beams[0].length", "number"),
    (lambda s: s.replace("grid = [20, 10]", "grid = [20, 0]"), "modal.grid", "1 <= n1, n2"),
    (lambda s: s.replace('axial = "dynamic"', 'axial = "wobbly"'), "modal.axial", "quasi-static"),
    (lambda s: s.replace('beam = "link"', 'beam = "missing"'), "joints[0].beam", "names no beam"),
    (lambda s: s.replace("duration = 2.0", ""), "scene.duration", "required"),
    # each valid, not together: DOPRI5 would let unresolved axial vibration grow
    (lambda s: s.replace('integrator = "rk4"', 'integrator = "dopri5"'), "modal.velocity_atol", "'rk4'"),
])
def test_bad_input_names_file_key_and_fix(tmp_path, edit, key, words):
    path = tmp_path / "bad.toml"
    path.write_text(edit(BASE))
    with pytest.raises(SceneError) as err:
        load_scene(path)
    assert err.value.key == key
    assert str(path) in str(err.value) and words in str(err.value)


def test_beam_without_joint_is_refused():
    text = BASE.replace('[[joints]]\ntype = "pin"\nbeam = "link"\nat = [0.0, 0.0]\n', "")
    with pytest.raises(SceneError, match="has no joint"):
        parse_scene(text, "x.toml")


def test_the_scene_reference_documents_every_option_and_range():
    from comparisons.scenes.reader import ranges_documentation
    from fem_reference.options import documentation as fem_documentation
    from modal_model.options import documentation as modal_documentation
    from rigid_model.options import documentation as rigid_documentation
    from comparisons.scenes.schema import expectations_documentation
    page = (Path(__file__).resolve().parent.parent / "docs" / "scenes.md").read_text()
    for table in (modal_documentation(), fem_documentation(), rigid_documentation(), ranges_documentation(),
                  expectations_documentation()):
        assert table in page


def test_a_bundled_scene_is_found_by_name(tmp_path, monkeypatch, capsys):
    from comparisons.cli import main
    from comparisons.scenes.reader import bundled_scenes
    monkeypatch.chdir(tmp_path)                 # from any folder, even one holding a folder of that name
    (tmp_path / "paper_single_epp").mkdir()
    assert load_scene("paper_single_epp").text == (SCENES / "paper_single_epp.toml").read_text()
    with pytest.raises(SceneError, match="no bundled scene has that name; the bundled ones are cantilever"):
        load_scene("paper_single_ep")
    assert main(["scenes"]) == 0
    listed = [line.split()[0] for line in capsys.readouterr().out.splitlines()[:-1]]
    from comparisons.scenes.reader import hard_scenes
    assert listed == list(bundled_scenes()) + list(hard_scenes()) and "paper_double_epp" in listed
    assert "hard/kane_spin_up_6" in listed and load_scene("hard/kane_spin_up_6").duration == 20.0


@pytest.mark.slow
def test_the_wheel_ships_the_bundled_scenes(tmp_path):
    """What a non-editable install gets: the package data of a built wheel (pip fetches the build
    backend, so this runs with the slow studies)."""
    import subprocess
    import sys
    import zipfile
    root = Path(__file__).resolve().parent.parent
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                    str(tmp_path), str(root)], check=True, capture_output=True)
    wheel, = tmp_path.glob("beamval-*.whl")
    shipped = {n for n in zipfile.ZipFile(wheel).namelist() if n.startswith("comparisons/scenes/bundled/")}
    assert shipped == {f"comparisons/scenes/bundled/{p.relative_to(SCENES)}" for p in SCENES.rglob("*.toml")}
    assert len(shipped) >= 15
    from comparisons.runs.baselines import DEFAULT
    names = zipfile.ZipFile(wheel).namelist()
    assert {n for n in names if n.startswith("comparisons/baselines/")} == {
        f"comparisons/baselines/{p.name}" for p in DEFAULT.glob("*.h5")}
    # a project that pip-installs the suite runs its regression from the installed copy, anywhere
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site), str(wheel)],
                   check=True, capture_output=True)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    proc = subprocess.run([sys.executable, "-c", "import comparisons, sys; from comparisons.cli import main; "
                           "print(comparisons.__file__); sys.exit(main(['regress', 'paper_single_elastic']))"],
                          cwd=elsewhere, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.splitlines()[0].startswith(str(site))
    assert proc.stdout.count("ok   paper_single_elastic") == 2
