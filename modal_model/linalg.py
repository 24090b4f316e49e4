"""Small dense solves without allocation (the reduced mass matrix is symmetric positive definite)."""
import numpy as np
from numba import njit


# reassociation lets the dot products run on vector units; no assumption about NaN or infinity
@njit(cache=True, fastmath={"reassoc", "contract", "nsz"})
def cholesky_solve(A, b, L, x, n):
    """Solve A[:n, :n] x = b[:n] for SPD A; L is scratch of A's shape. Returns False if A is not SPD.

    L's diagonal holds the reciprocals of the factor's, so that the solves multiply instead of divide.
    """
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        if not (s > 0.0 and s < np.inf):
            return False
        r = 1.0 / np.sqrt(s)
        L[j, j] = r
        for i in range(j + 1, n):
            s = A[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s * r
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * x[k]
        x[i] = s * L[i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s -= L[k, i] * x[k]
        x[i] = s * L[i, i]
    return True


# explicit loops: a slice assignment on an array of run-time shape compiles numba's general
# broadcasting loop, several times slower on the small arrays of these kernels
@njit(cache=True)
def zero_vector(x, start=0):
    """x[start:] = 0."""
    for i in range(start, x.shape[0]):
        x[i] = 0.0


@njit(cache=True)
def zero_matrix(A):
    """A[:, :] = 0."""
    for i in range(A.shape[0]):
        for j in range(A.shape[1]):
            A[i, j] = 0.0
