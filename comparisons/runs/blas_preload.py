"""Spare a run numba's import of all of ``scipy.linalg``, which it makes only to find BLAS.

When numba first loads a kernel it imports ``numba.np.arraymath``, whose ``_check_blas`` imports
``scipy.linalg.cython_blas`` to learn whether BLAS is there. That name's parent package runs
``scipy/linalg/__init__.py``, which imports the whole of ``scipy.linalg`` and, through scipy's
array-API layer, ``numpy.f2py``: 0.17-0.33 s of every modal process on a 2-core AMD EPYC, more
than the rest of numba's own start-up (benchmarks/bench_startup.py prints both). numba needs
only the two Cython modules (their ``__pyx_capi__`` function tables, which its helper library
reads by name when a kernel calls BLAS or LAPACK), so loading those two extension modules
under their own names answers the check, and a run that needs no more of scipy.linalg imports
no more. A later ``import scipy.linalg`` runs as usual, finds these two modules in place, and
gets them as its attributes as an ordinary import would have bound them (``_BindOnImport``).

Where they cannot be found as expected (another scipy layout), nothing is done and numba
imports scipy.linalg as before: this changes only how long a process takes to start.
"""
from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import sys
from pathlib import Path

PACKAGE = "scipy.linalg"
MODULES = ("scipy.linalg.cython_blas", "scipy.linalg.cython_lapack")


class _BindOnImport(importlib.abc.MetaPathFinder):
    """Finds nothing itself: when ``scipy.linalg`` is imported, it lets the usual finders find it,
    and once the package has run, binds the preloaded modules as its attributes (an import of a
    module already in ``sys.modules`` binds nothing on its parent); then it leaves ``sys.meta_path``."""

    def find_spec(self, name, path=None, target=None):
        if name != PACKAGE:
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        run_package = spec.loader.exec_module

        def exec_module(module):
            run_package(module)
            for full_name in MODULES:
                if full_name in sys.modules:
                    setattr(module, full_name.rsplit(".", 1)[1], sys.modules[full_name])
        spec.loader.exec_module = exec_module
        return spec


def _extension_path(folder: Path, stem: str) -> Path | None:
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / f"{stem}{suffix}"
        if path.is_file():
            return path
    return None


def preload_cython_blas() -> bool:
    """Load scipy's Cython BLAS and LAPACK modules without importing ``scipy.linalg``.

    Idempotent, and a no-op once ``scipy.linalg`` is imported.

    Returns
    -------
    bool
        Whether both modules are now in ``sys.modules``.
    """
    if all(name in sys.modules for name in MODULES):
        return True
    if PACKAGE in sys.modules:
        return False        # then numba's own import of them costs nothing
    parent, _, leaf = PACKAGE.partition(".")
    spec = importlib.util.find_spec(parent)
    if spec is None or not spec.submodule_search_locations:
        return False
    folder = Path(next(iter(spec.submodule_search_locations))) / leaf
    paths = {name: _extension_path(folder, name.rsplit(".", 1)[1]) for name in MODULES}
    if any(path is None for path in paths.values()):
        return False
    for name, path in paths.items():
        if name in sys.modules:
            continue
        module_spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(module_spec)
        try:
            module_spec.loader.exec_module(module)
        except Exception:           # an unexpected build: leave the import to numba
            return False
        sys.modules[name] = module
    sys.meta_path.insert(0, _BindOnImport())
    return True
