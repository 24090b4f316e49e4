"""A folder that cannot take a result (full, read-only, failing disk) fails the command with one
line naming the file and the reason, exit 1, and leaves no partial file: the suite's HDF5 files
are made in memory and written in one piece (comparisons/runs/files.py)."""
import dataclasses
import errno
import os
import shutil
import subprocess
import sys
import time
import types
from pathlib import Path

import h5py
import numpy as np
import pytest

from comparisons.cli import main
from comparisons.runs import baselines, files
from comparisons.runs.results import ResultWriteError, read_result, write_result
from comparisons.scenes.reader import BUNDLED, load_scene

REASONS = {errno.ENOSPC: "No space left on device", errno.EIO: "Input/output error",
           errno.EACCES: "Permission denied"}


def short_scene(folder: Path, duration: float = 0.02) -> Path:
    text = (BUNDLED / "paper_single_elastic.toml").read_text()
    assert "\nduration = 2.0\n" in text
    path = folder / "short.toml"
    path.write_text(text.replace("\nduration = 2.0\n", f"\nduration = {duration!r}\n"))
    return path


@pytest.fixture
def failing(monkeypatch):
    """failing(call, code, when): in files.py, os.<call> ("open", "write" or "fsync") fails with
    errno ``code`` on the temporary files whose path ``when`` picks (default: all); a failing
    write first writes half of what it is given, as a disk that fills part-way."""

    def install(call, code, when=lambda path: True):
        error = OSError(code, os.strerror(code))
        picked = {}                            # file descriptor -> the writes to it so far

        def open_(path, flags, mode=0o777):
            pick = str(path).endswith(".part") and when(path)
            if pick and call == "open":
                raise error
            fd = os.open(path, flags, mode)
            if pick:
                picked[fd] = 0
            return fd

        def write(fd, data):
            if call == "write" and fd in picked:
                picked[fd] += 1
                if picked[fd] > 1:
                    raise error
                return os.write(fd, data[:len(data) // 2])
            return os.write(fd, data)

        def fsync(fd):
            if call == "fsync" and fd in picked:
                raise error
            return os.fsync(fd)

        def close(fd):
            picked.pop(fd, None)
            return os.close(fd)

        fake = {**vars(os), "open": open_, "write": write, "fsync": fsync, "close": close}
        monkeypatch.setattr(files, "os", types.SimpleNamespace(**fake))

    return install


def one_line(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.mark.parametrize("call, code", [("write", errno.ENOSPC), ("fsync", errno.EIO), ("open", errno.EACCES)])
def test_run_that_cannot_write_its_result_exits_1_with_one_line_and_no_file(tmp_path, capsys, failing, call, code):
    scene = short_scene(tmp_path)
    folder = tmp_path / "out"
    folder.mkdir()
    out = folder / "x.h5"
    failing(call, code)
    assert main(["run", str(scene), "--out", str(out), "--quiet"]) == 1
    line = one_line(capsys.readouterr().err)
    assert str(out) in line and REASONS[code] in line and "samples computed are lost" in line, line
    assert list(folder.iterdir()) == []


def test_fem_run_whose_paraview_files_cannot_be_written_keeps_its_result_and_says_so(tmp_path, capsys, failing):
    scene = short_scene(tmp_path)
    folder = tmp_path / "out"
    folder.mkdir()
    out = folder / "x.h5"
    failing("write", errno.ENOSPC, when=lambda path: ".mesh.h5" in str(path))      # the .xdmf is written first
    assert main(["run", str(scene), "--model", "fem", "--out", str(out), "--quiet"]) == 1
    line = one_line(capsys.readouterr().err)
    assert str(folder / "x.mesh.h5") in line and REASONS[errno.ENOSPC] in line, line
    assert f"the result itself is in {out}" in line, line
    assert [p.name for p in folder.iterdir()] == ["x.h5"]        # no .xdmf pointing into a missing .h5
    assert read_result(out).model == "fem"


def test_a_result_that_cannot_be_written_leaves_the_file_there_as_it_was(tmp_path, failing):
    scene = load_scene(short_scene(tmp_path))
    out = tmp_path / "r.h5"
    kw = dict(model="modal", scene=scene, series={"theta_1": np.zeros(3)}, options={}, stats={}, metadata={})
    write_result(out, t=np.arange(3.0), **kw)
    before = out.read_bytes()
    failing("write", errno.ENOSPC)
    with pytest.raises(ResultWriteError) as e:
        write_result(out, t=np.arange(5.0), **kw)
    assert e.value.path == str(out) and REASONS[errno.ENOSPC] in e.value.message
    assert "the 5 samples computed are lost" in e.value.message and f"free space in {tmp_path}" in e.value.message
    assert out.read_bytes() == before and sorted(tmp_path.iterdir()) == [out, tmp_path / "short.toml"]


def test_a_result_made_in_memory_reads_back_with_its_checksums(tmp_path):
    scene = load_scene(short_scene(tmp_path))
    out = write_result(tmp_path / "r.h5", model="modal", scene=scene, t=np.arange(4.0),
                       series={"theta_1": np.linspace(0, 1, 4)}, options={"n": 3}, stats={"steps": 7}, metadata={})
    res = read_result(out)
    np.testing.assert_array_equal(res.series["theta_1"], np.linspace(0, 1, 4))
    with h5py.File(out) as f:
        checked = []
        f.visititems(lambda name, obj: checked.append(obj.fletcher32) if isinstance(obj, h5py.Dataset) else None)
    assert len(checked) == 3 and all(checked)
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask          # as a file made by open()


def baseline() -> baselines.Baseline:
    """A small baseline; a field these values do not name gets a neutral value of its type."""
    values = dict(scene_name="short", model="modal", scene_text="[scene]\n", t=np.arange(3.0), columns=["theta_1"],
                  samples=np.ones((3, 1)), tolerance={"theta_1": 1e-9}, derivation={"theta_1": {}})
    neutral = {"str": "", "float": 0.0, "int": 0, "dict": {}, "list": []}
    return baselines.Baseline(**{f.name: values.get(f.name, neutral.get(str(f.type)))
                                 for f in dataclasses.fields(baselines.Baseline)
                                 if f.name in values or f.default is f.default_factory is dataclasses.MISSING})


def test_a_baseline_is_written_whole_or_not_at_all(tmp_path, failing):
    path = baselines.write(baseline(), tmp_path)
    with h5py.File(path) as f:
        assert f["samples"].fletcher32 and f["samples"][()].tolist() == [[1.0]] * 3
    path.unlink()
    failing("write", errno.ENOSPC)
    with pytest.raises(ResultWriteError) as e:
        baselines.write(baseline(), tmp_path)
    assert e.value.path == str(path) and REASONS[errno.ENOSPC] in e.value.message
    assert "not blessed" in e.value.message and list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- a real small file system

@pytest.fixture
def small_tmpfs(tmp_path):
    """mount(options) -> a folder on a tmpfs of its own; skipped where mounting is not permitted."""
    mounted = []

    def mount(options: str) -> Path:
        folder = tmp_path / f"mnt{len(mounted)}"
        folder.mkdir()
        if shutil.which("mount") is None or os.geteuid() != 0:
            pytest.skip("mounting a tmpfs needs root and mount(8)")
        proc = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)],
                              capture_output=True, text=True)
        if proc.returncode != 0:
            pytest.skip(f"a tmpfs cannot be mounted here: {proc.stderr.strip()}")
        mounted.append(folder)
        return folder

    yield mount
    for folder in mounted:
        subprocess.run(["umount", str(folder)], check=True)


def beamval(*args, cwd) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "comparisons.cli", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


@pytest.mark.parametrize("model", ["modal", "fem"])
def test_run_on_a_full_file_system_exits_1_without_crashing(tmp_path, small_tmpfs, model):
    folder = small_tmpfs("size=300k")
    (folder / "filler").write_bytes(b"\0" * 290_000)     # room for an empty file, not for a result
    out = folder / "x.h5"
    proc = beamval("run", str(short_scene(tmp_path)), "--model", model, "--out", str(out), "--quiet", cwd=tmp_path)
    assert proc.returncode == 1, proc.stderr              # not -11: HDF5 never writes to the full disk
    line = one_line(proc.stderr)
    assert str(out) in line and REASONS[errno.ENOSPC] in line and "samples computed are lost" in line, line
    assert [p.name for p in folder.iterdir()] == ["filler"]


def test_run_into_a_read_only_file_system_is_refused_before_computing(tmp_path, small_tmpfs):
    folder = small_tmpfs("size=300k,ro")
    t0 = time.perf_counter()
    proc = beamval("run", str(short_scene(tmp_path, 1000.0)), "--out", str(folder / "x.h5"), "--quiet",
                   cwd=tmp_path)                        # minutes of computing if it were not refused first
    assert proc.returncode == 2 and time.perf_counter() - t0 < 60, proc.stderr
    line = one_line(proc.stderr)
    assert str(folder / "x.h5") in line and "is not writable" in line, line
    assert list(folder.iterdir()) == []


def test_compare_that_cannot_write_its_runs_exits_1_with_one_line(tmp_path, capsys, failing):
    scene = short_scene(tmp_path)
    folder = tmp_path / "out"
    failing("write", errno.ENOSPC)
    assert main(["compare", str(scene), "--out", str(folder), "--jobs", "1", "--quiet"]) == 1
    line = one_line(capsys.readouterr().err)
    assert str(folder / "short.") in line and REASONS[errno.ENOSPC] in line and "samples computed are lost" in line
    assert list(folder.iterdir()) == []


def test_study_whose_reference_cannot_be_written_says_so(tmp_path, capsys, failing):
    scene = short_scene(tmp_path)
    failing("write", errno.ENOSPC)
    assert main(["study", str(scene), "--sweep", "modal.transverse_modes=1,3", "--store", str(tmp_path / "store"),
                 "--out", str(tmp_path / "study"), "--jobs", "1", "--quiet"]) == 1
    line = one_line(capsys.readouterr().err)
    assert str(tmp_path / "store") in line and REASONS[errno.ENOSPC] in line and "samples computed are lost" in line
    assert not list((tmp_path / "store").rglob("*.h5*"))


def test_report_whose_runs_cannot_be_written_shows_why_and_exits_1(tmp_path, capsys, failing):
    scene = short_scene(tmp_path)
    failing("write", errno.ENOSPC)
    assert main(["report", str(scene), "--out", str(tmp_path / "report"), "--jobs", "1", "--quiet"]) == 1
    assert "1 scene(s) failed" in one_line(capsys.readouterr().err)
    index = (tmp_path / "report" / "index.html").read_text()
    assert "cannot be written, so the 21 samples computed are lost (No space left on device)" in index
    assert not list((tmp_path / "report").rglob("*.h5*"))
