"""SIGINT and SIGTERM stop `beamval run` cleanly and keep what was computed; a progress callback
that raises StopIteration stops either model; an --out that cannot be written is refused first."""
import os
import re
import signal
import subprocess
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import fem_reference
import modal_model
from comparisons.runs.results import read_result
from comparisons.runs.run import _SignalsStop, run_scene
from comparisons.scenes.reader import BUNDLED, load_scene
from comparisons.models.fem import fem_options_from, fem_system
from comparisons.models.modal import modal_options, modal_system

SCENE = BUNDLED / "paper_single_epp.toml"
PROGRESS = re.compile(r"(\d+\.\d+)/(\d+\.\d+) s")


def scene_file(folder: Path, duration: float) -> Path:
    text = SCENE.read_text()
    assert "\nduration = 2.0\n" in text
    path = folder / f"pendulum_{duration:g}s.toml"
    path.write_text(text.replace("\nduration = 2.0\n", f"\nduration = {duration!r}\n"))
    return path


def beamval(*args, cwd, **kw):
    # SIGINT at its default, whatever this process inherited: a background shell job ignores it
    return subprocess.Popen([sys.executable, "-m", "comparisons.cli", *args], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL), **kw)


def interrupt_once_integrating(proc, signum, timeout=180.0) -> tuple[str, float]:
    """Sends the signal as soon as the progress bar shows simulated time > 0; returns (stderr, t shown)."""
    chunks, started, shown = [], threading.Event(), [0.0]

    def read():
        while data := os.read(proc.stderr.fileno(), 4096):
            chunks.append(data.decode(errors="replace"))
            if not started.is_set():
                values = [float(m.group(1)) for m in PROGRESS.finditer("".join(chunks))]
                if values and max(values) > 0:
                    shown[0] = max(values)
                    started.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    if not started.wait(timeout):
        proc.kill()
        raise AssertionError("the run showed no progress: " + "".join(chunks)[-2000:])
    proc.send_signal(signum)
    proc.wait(60)
    reader.join(10)
    return "".join(chunks), shown[0]


@pytest.mark.parametrize("model, signum, duration", [("fem", signal.SIGINT, 2.0), ("modal", signal.SIGTERM, 40.0)])
def test_a_signal_keeps_the_samples_computed_so_far(tmp_path, model, signum, duration):
    path = scene_file(tmp_path, duration)
    out = tmp_path / "out" / f"partial.{model}.h5"
    out.parent.mkdir()
    out.write_bytes(b"a result of an earlier run")       # must not survive as if it were this run's
    proc = beamval("run", str(path), "--model", model, "--out", str(out), cwd=tmp_path)
    stderr, shown = interrupt_once_integrating(proc, signum)
    name = signal.Signals(signum).name
    assert proc.returncode == 128 + signum, stderr
    assert "Traceback" not in stderr
    message = stderr.replace("\r", "\n").strip().splitlines()[-1]
    assert f"interrupted by {name}" in message and str(out) in message, message

    partial = read_result(out)
    assert partial.status.startswith("interrupted at t =") and partial.status.endswith(f"({name})"), partial.status
    assert 0 < shown <= partial.t[-1] < duration
    assert partial.t_fail == pytest.approx(partial.t[-1], abs=scene_interval(path))

    # the uninterrupted run, as far as the partial one and a little more: the same steps up to there
    scene = load_scene(path)
    beyond = float(partial.t[-1]) + 20 * scene.output_interval
    _, full = run_scene(replace(scene, duration=beyond), model, out=tmp_path / f"full.{model}.h5", progress=False)
    assert full.ok
    n = len(partial.t)
    assert n < len(full.t)
    # a stop between two output times ends the series with the last state computed (the FE
    # reference's steps are finer than its samples): only the samples before it are the full run's
    on_grid = n if partial.t[-1] == full.t[n - 1] else n - 1
    if on_grid < n:
        assert full.t[n - 2] < partial.t[-1] < full.t[n - 1]
    np.testing.assert_array_equal(partial.t[:on_grid], full.t[:on_grid])
    for column, values in full.series.items():
        peak = np.max(np.abs(values))
        assert np.max(np.abs(partial.series[column][:on_grid] - values[:on_grid])) <= 1e-12 * peak, column


def scene_interval(path) -> float:
    return load_scene(path).output_interval


def stop_after(t_stop, calls):
    def progress(t, t_end):
        calls.append(t)
        if t > t_stop:
            raise StopIteration
    return progress


def at_end_only(t, t_end):
    if t >= t_end:
        raise StopIteration


def test_a_stopping_callback_stops_the_modal_model():
    scene = replace(load_scene(SCENE), duration=0.3, picture_times=())
    args = (modal_system(scene), scene.duration, scene.output_interval, modal_options(scene))
    calls = []
    res = modal_model.simulate(*args, progress=stop_after(0.1, calls), raise_on_failure=True)
    assert res.status == f"stopped at t = {res.t_fail:.6g} s by the caller"
    assert calls[-1] == res.t_fail and 0.1 < res.t_fail < 0.15          # pauses 3 ms apart
    assert res.t[-1] <= res.t_fail < res.t[-1] + scene.output_interval
    full = modal_model.simulate(*args, progress=at_end_only)           # nothing left to stop
    assert full.ok and full.t_fail is None and len(full.t) == 301
    n = len(res.t)
    for column, values in full.series.items():
        np.testing.assert_array_equal(res.series[column], values[:n], err_msg=column)


def test_a_stopping_callback_stops_the_fe_reference():
    scene = replace(load_scene(SCENE), duration=0.2, picture_times=())
    args = (fem_system(scene), scene.duration, scene.output_interval, fem_options_from(scene.options_of("fem")))
    calls = []
    res = fem_reference.simulate(*args, progress=stop_after(0.06, calls), raise_on_failure=True,
                                 probes=scene.probes)
    assert res.status == f"stopped at t = {res.t_fail:.6g} s by the caller"
    # a report after every block of 2000 steps of 25 us (0.05 s) and, within a block, after any
    # compiled call that ends a quarter second after the last report: the first past 0.06 s stops it
    assert pytest.approx(0.05) in calls and max(calls[:-1]) <= 0.06 < calls[-1] <= 0.1 + 1e-12
    assert res.t_fail == pytest.approx(calls[-1], abs=1e-12)
    steps = round(res.t_fail / 2.5e-5)
    assert res.t_fail == pytest.approx(steps * 2.5e-5, abs=1e-15)        # on a whole step
    sampled = steps // 40 + 1                                          # the samples at 0, 1, ... ms
    on_a_sample = steps % 40 == 0
    assert len(res.t) == sampled + (not on_a_sample) and res.t[-1] == pytest.approx(res.t_fail)
    full = fem_reference.simulate(*args, progress=at_end_only, probes=scene.probes)
    assert full.ok and full.t_fail is None and len(full.t) == 201
    np.testing.assert_array_equal(res.t[:sampled], full.t[:sampled])
    for column, values in full.series.items():
        np.testing.assert_array_equal(res.series[column][:sampled], values[:sampled], err_msg=column)


def refused(tmp_path, out) -> str:
    path = scene_file(tmp_path, 1000.0)           # minutes of computing if it were not refused first
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "comparisons.cli", "run", str(path), "--model", "modal",
                           "--quiet", "--out", str(out)], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert time.perf_counter() - t0 < 30
    assert "Traceback" not in proc.stderr and str(out) in proc.stderr, proc.stderr
    return proc.stderr


def test_an_out_that_is_a_folder_is_refused_before_computing(tmp_path):
    folder = tmp_path / "results"
    folder.mkdir()
    err = refused(tmp_path, folder)
    assert "folder" in err and "give a file name" in err, err
    assert list(folder.iterdir()) == []


def test_an_out_under_a_file_is_refused_before_computing(tmp_path):
    (tmp_path / "notes.txt").write_text("not a folder")
    err = refused(tmp_path, tmp_path / "notes.txt" / "run.h5")
    assert "notes.txt is a file" in err and "choose another output path" in err, err
    assert (tmp_path / "notes.txt").read_text() == "not a folder"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into any folder")
def test_an_out_in_a_read_only_folder_is_refused_before_computing(tmp_path):
    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        err = refused(tmp_path, folder / "run.h5")
    finally:
        folder.chmod(0o755)
    assert "not writable" in err, err


def test_the_handlers_are_there_only_during_the_run_and_an_ignored_sigint_stays_ignored():
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        with _SignalsStop(True) as caught:
            assert signal.getsignal(signal.SIGINT) == signal.SIG_IGN
            assert signal.getsignal(signal.SIGTERM) == caught._note
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)              # the handler runs at the next bytecode of the main thread
        assert caught.received == signal.SIGTERM
        assert signal.getsignal(signal.SIGTERM) == before[signal.SIGTERM]
        assert signal.getsignal(signal.SIGINT) == signal.SIG_IGN
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)


class Escaped(Exception):
    """A signal reached the handler that was there before the run's own."""


def test_a_second_signal_while_writing_waits_for_the_whole_file(tmp_path, monkeypatch):
    import comparisons.runs.run as runs
    scene = replace(load_scene(SCENE), duration=0.3)
    out = tmp_path / "partial.modal.h5"
    real_write = runs.write_result

    def write_with_a_second_signal(*args, **kw):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)                 # the handler in place runs here
        return real_write(*args, **kw)

    def signal_once_past(t, t_end):
        if t > 0.1 and not sent:
            sent.append(t)
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)

    def escaped(signum, frame):
        raise Escaped(signal.Signals(signum).name)

    sent = []
    monkeypatch.setattr(runs, "write_result", write_with_a_second_signal)
    before = {s: signal.signal(s, escaped) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        with pytest.raises(runs.RunInterrupted) as caught:
            run_scene(scene, "modal", out=out, progress=False, on_progress=signal_once_past, signals=True)
        assert signal.getsignal(signal.SIGINT) is escaped and signal.getsignal(signal.SIGTERM) is escaped
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)
    assert caught.value.signum == signal.SIGTERM and caught.value.exit_code == 143   # the first one counts
    res = read_result(out)
    assert res.status == f"interrupted at t = {res.t_fail:.6g} s (SIGTERM)"
    assert res.t_fail == sent[0]               # noticed in the very report it came in
    assert len(res.t) < 301 and list(tmp_path.iterdir()) == [out]
