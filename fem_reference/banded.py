"""Band LU for the iteration matrix, stored as band[i, j - i + bw]."""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def band_solve(band, bw, rhs):
    """In-place LU without pivoting of a band matrix band[i, j - i + bw], then solves.

    The iteration matrix M + c K is dominated by its positive diagonal, so
    pivoting is not needed; a zero or non-finite pivot is reported as False.
    """
    n = band.shape[0]
    for k in range(n):
        piv = band[k, bw]
        if not (abs(piv) > 0.0) or not math.isfinite(piv):
            return False
        iend = min(n, k + bw + 1)
        for i in range(k + 1, iend):
            lik = band[i, k - i + bw] / piv
            if lik == 0.0:
                continue
            band[i, k - i + bw] = lik
            for j in range(k + 1, iend):
                band[i, j - i + bw] -= lik * band[k, j - k + bw]
            rhs[i] -= lik * rhs[k]
    for k in range(n - 1, -1, -1):
        acc = rhs[k]
        jend = min(n, k + bw + 1)
        for j in range(k + 1, jend):
            acc -= band[k, j - k + bw] * rhs[j]
        rhs[k] = acc / band[k, bw]
    return True
