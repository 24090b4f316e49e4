"""The kernels' entry points for callers in Python: the right-hand side, commit and sample.

numba compiles a kernel once per type of its arguments. Inside the integrator the kernels pass
each other borrowed arrays (``records.borrowed``); an array from Python is an owned one, and a
kernel called with it would be compiled a second time, with every kernel below it. These
wrappers borrow their arrays first, so that the one compiled tree serves the integrator, the
initial commit, the statics and Radau alike. (For the same reason the kernels pass their flags
to one another as ``np.bool_(True)``, a run-time value: a literal True and a literal False are
two argument types to numba, and would compile the kernel they go to twice.)
"""
import numpy as np
from numba import njit

from . import equations, outputs
from .records import borrowed


@njit(cache=True)
def rhs(t, y, ctx, out):
    """``equations.rhs`` for arrays owned by the caller (both C-contiguous)."""
    y_view, out_view = borrowed((y, out))
    equations.rhs(t, y_view, ctx, out_view)


@njit(cache=True)
def commit(t, y, ctx):
    """``outputs.commit`` for an array owned by the caller."""
    (y_view,) = borrowed((y,))
    outputs.commit(t, y_view, ctx)


@njit(cache=True)
def reduced_system(d, t, q, v, hist, w):
    """``equations.reduced_system`` for coordinates and rates owned by the caller (the statics)."""
    q_view, v_view = borrowed((q, v))
    equations.reduced_system(d, t, q_view, v_view, hist, w)


@njit(cache=True)
def sample(t, y, ctx, row):
    """``outputs.sample`` for a state owned by the caller (the row is owned in the integrator too)."""
    (y_view,) = borrowed((y,))
    outputs.sample(t, y_view, ctx, row)


def contiguous_rhs(t, y, ctx, out):
    """``rhs`` of any array (scipy's Jacobian passes strided columns), through one C-contiguous layout.

    Parameters
    ----------
    t : float
        Time (s).
    y : numpy.ndarray
        The state [dynamic coordinates, their rates], shape (2 n_dyn,); any strides.
    ctx : tuple
        The kernels' context (``records.kernel_records``): model data, history and the two work records.
    out : numpy.ndarray
        Shape (2 n_dyn,), C-contiguous: receives y' = [rates, accelerations].
    """
    rhs(t, np.ascontiguousarray(y), ctx, out)
