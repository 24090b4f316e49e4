import os
from pathlib import Path

# The tests compile many model shapes, each once; LLVM at -O1 compiles about 20% faster than at
# -O3 (measured on the modal tests) and computes the same numbers (no fast-math). A cache of their
# own keeps these builds apart from the package's.
os.environ.setdefault("NUMBA_OPT", "1")
os.environ.setdefault("NUMBA_CACHE_DIR", str(Path(__file__).resolve().parent.parent / ".numba-cache-tests"))

import numpy as np
import pytest

from modal_model import Beam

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
