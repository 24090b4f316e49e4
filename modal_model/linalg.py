"""Small dense solves without allocation (the reduced mass matrix is symmetric positive definite)."""
import numpy as np
from numba import njit


@njit(cache=True)
def cholesky_solve(A, b, L, x, n):
    """Solve A[:n, :n] x = b[:n] for SPD A; L is scratch of A's shape. Returns False if A is not SPD."""
    for i in range(n):
        for j in range(i + 1):
            s = A[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            if i == j:
                if s <= 0.0 or not np.isfinite(s):
                    return False
                L[i, i] = np.sqrt(s)
            else:
                L[i, j] = s / L[j, j]
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * x[k]
        x[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s -= L[k, i] * x[k]
        x[i] = s / L[i, i]
    return True
