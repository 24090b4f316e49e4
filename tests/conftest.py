import os
from pathlib import Path

# The tests compile many model shapes, each once; LLVM at -O1 compiles about 20% faster than at
# -O3 (measured on the modal tests) and computes the same numbers (no fast-math). A cache of their
# own keeps these builds apart from the package's.
os.environ.setdefault("NUMBA_OPT", "1")
os.environ.setdefault("NUMBA_CACHE_DIR", str(Path(__file__).resolve().parent.parent / ".numba-cache-tests"))

import subprocess
import sys
import time

import numpy as np
import pytest

from modal_model import Beam

# Scenes that call every kernel of a model between them: a chain, plasticity, a clamp, statics.
COMPILE_SCENES = ("paper_double_epp", "hard/spin_up_epp", "cantilever_end_moment_epp")
_COMPILE = r"""
import sys
from dataclasses import replace
from comparisons.runs.run import run_model
from comparisons.scenes.reader import load_scene
for name in sys.argv[2:]:
    scene = load_scene(name)
    run_model(replace(scene, duration=2 * scene.output_interval, picture_times=()), sys.argv[1])
if sys.argv[1] == "modal":            # Radau calls the right-hand side from Python
    scene = load_scene("paper_single_elastic")
    run_model(replace(scene, duration=2 * scene.output_interval, picture_times=()), "modal", integrator="radau")
"""
_compile_took: dict[str, float] = {}      # the session's start and its compile's seconds


def pytest_sessionstart(session):
    """Compile (or load) both models' kernels once, side by side, into the tests' cache before any
    test runs: every test, and every process a test starts, then loads them instead of compiling
    them in turn (on two cores a cold compile of one model takes about 20 s). With pytest-xdist
    this runs in the controlling process before it starts its workers, and not in them."""
    if hasattr(session.config, "workerinput"):
        return
    t0 = time.perf_counter()
    procs = [subprocess.Popen([sys.executable, "-c", _COMPILE, model, *COMPILE_SCENES])
             for model in ("modal", "fem")]
    if any(p.wait() for p in procs):
        raise pytest.UsageError("compiling the models' kernels failed (see above)")
    _compile_took.update(started=t0, seconds=time.perf_counter() - t0)


def pytest_terminal_summary(terminalreporter):
    # pytest's own figure starts after this compile: the whole run is said here too
    if _compile_took:
        terminalreporter.write_line(f"the models' kernels compiled or loaded in {_compile_took['seconds']:.1f} s "
                                    f"(cache {os.environ['NUMBA_CACHE_DIR']}); "
                                    f"{time.perf_counter() - _compile_took['started']:.1f} s in all")


def users_folder(tmp_path) -> Path:
    """The user's folder: a notes file and a sub-folder with a file."""
    out = tmp_path / "mine"
    (out / "sub").mkdir(parents=True)
    (out / "notes.txt").write_text("my notes")
    (out / "sub" / "data.csv").write_text("1,2,3")
    return out


PAPER = dict(length=1.0, width=0.004, height=0.004, youngs_modulus=2.1e11, density=7800.0)


@pytest.fixture
def paper_beam():
    return Beam(**PAPER)


@pytest.fixture
def paper_epp_beam():
    return Beam(**PAPER, yield_stress=5e6)


def dominant_frequency(t, x, above=0.0):
    """Peak above `above` Hz of the zero-padded spectrum of x (mean removed), refined by a parabola."""
    x = np.asarray(x) - np.mean(x)
    n = 16 * len(x)
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x)), n))
    freqs = np.fft.rfftfreq(n, t[1] - t[0])
    spec[freqs <= above] = 0.0
    k = int(np.argmax(spec[1:])) + 1
    a, b, c = spec[k - 1], spec[k], spec[k + 1]
    return freqs[k] + 0.5 * (a - c) / (a - 2 * b + c) * (freqs[1] - freqs[0])
