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
