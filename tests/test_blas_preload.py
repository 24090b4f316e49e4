"""comparisons.runs.blas_preload: numba's BLAS found without importing scipy.linalg, and right."""
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# in a fresh process, as a run starts: the preload, then a kernel that calls BLAS (dgemm through
# numba's helper library, which looks the function up in scipy.linalg.cython_blas by name), then
# scipy.linalg imported after all, which must find the preloaded modules and work as usual
_SCRIPT = r"""
import sys
import numpy as np
from comparisons.runs.blas_preload import MODULES, preload_cython_blas
assert preload_cython_blas()
assert all(name in sys.modules for name in MODULES)
import numba

@numba.njit
def product(a, b):
    return a @ b

rng = np.random.default_rng(3)
a, b = rng.standard_normal((7, 5)), rng.standard_normal((5, 4))
exact = np.einsum("ik,kj->ij", a, b)        # no BLAS: a sum numpy forms itself
print("linalg before=" + str("scipy.linalg" in sys.modules))
print("error=" + str(float(np.max(np.abs(product(a, b) - exact)))))
blas = sys.modules["scipy.linalg.cython_blas"]
import scipy.linalg
print("same=" + str(scipy.linalg.cython_blas is blas))
m = np.array([[4.0, 1.0], [1.0, 3.0]])
print("solve=" + str(float(np.max(np.abs(scipy.linalg.solve(m, m @ np.array([1.0, -2.0])) - [1.0, -2.0])))))
print("again=" + str(preload_cython_blas()))
"""


def test_numba_finds_blas_without_scipy_linalg_and_scipy_linalg_still_works(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", _SCRIPT], env=env, capture_output=True, text=True,
                         check=True).stdout.split("\n")
    figures = dict(line.split("=", 1) for line in out if line)
    assert figures["linalg before"] == "False"          # the import this module exists to spare
    # a 5-term dot product of standard normals: round-off below 1e-14
    assert float(figures["error"]) < 1e-14
    assert figures["same"] == "True"
    assert float(figures["solve"]) < 1e-14
    assert figures["again"] == "True"
