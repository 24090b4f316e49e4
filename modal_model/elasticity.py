"""Linear elastic restoring force of the modal coordinates, K_f p (MODEL.md eq. 24, corrected)."""
from numba import njit


@njit(cache=True)
def add_force(bd, b, p, Q):
    K = bd.K[b]
    n = p.shape[0]
    for k in range(n):
        s = 0.0
        for j in range(n):
            s += K[k, j] * p[j]
        Q[3 + k] -= s


@njit(cache=True)
def energy(bd, b, p):
    K = bd.K[b]
    n = p.shape[0]
    e = 0.0
    for k in range(n):
        for j in range(n):
            e += p[k] * K[k, j] * p[j]
    return 0.5 * e
