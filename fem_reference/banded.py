"""Band LU without pivoting for the iteration matrix M + c K, stored as band[i, j - i + bw].

The matrix is symmetric positive definite in practice (mass plus a small multiple
of the stiffness), so no pivoting is needed; a zero or non-finite pivot is
reported as failure and the caller cuts the step.
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def scatter_element(band, bw, dofs, dof_free, Ke, scale, upper_only):
    """band += scale * Ke over the element's free DOFs; with upper_only, Ke holds only b >= a."""
    for a in range(dofs.shape[0]):
        fa = dof_free[dofs[a]]
        if fa < 0:
            continue
        for b in range(dofs.shape[0]):
            fb = dof_free[dofs[b]]
            if fb < 0:
                continue
            kab = Ke[b, a] if upper_only and b < a else Ke[a, b]
            band[fa, fb - fa + bw] += scale * kab


@njit(cache=True)
def band_factor(band, bw):
    """In-place LU factors (unit lower L below the diagonal, U on and above)."""
    n = band.shape[0]
    for k in range(n):
        piv = band[k, bw]
        if not (abs(piv) > 0.0) or not math.isfinite(piv):
            return False
        inv = 1.0 / piv
        iend = min(n, k + bw + 1)
        rowk = band[k]
        for i in range(k + 1, iend):
            rowi = band[i]
            off = k - i + bw
            lik = rowi[off] * inv
            rowi[off] = lik
            if lik != 0.0:
                for j in range(k + 1, iend):
                    rowi[j - i + bw] -= lik * rowk[j - k + bw]
    return True


@njit(cache=True)
def band_substitute(band, bw, rhs):
    """Solves with the factors of band_factor, rhs overwritten by the solution."""
    n = band.shape[0]
    for i in range(n):
        acc = rhs[i]
        for k in range(max(0, i - bw), i):
            acc -= band[i, k - i + bw] * rhs[k]
        rhs[i] = acc
    for k in range(n - 1, -1, -1):
        acc = rhs[k]
        for j in range(k + 1, min(n, k + bw + 1)):
            acc -= band[k, j - k + bw] * rhs[j]
        rhs[k] = acc / band[k, bw]


@njit(cache=True)
def band_solve(band, bw, rhs):
    if not band_factor(band, bw):
        return False
    band_substitute(band, bw, rhs)
    return True
