"""Constant matrices of one beam (MODEL.md section 2), by Gauss-Legendre quadrature.

The modal vector is p = [axial modes, transverse modes]; phi1 (axial) and phi2
(transverse) are rows over all of p with zeros in the other direction's slots.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from . import modes
from .system import Beam


@dataclass
class ShapeFunctions:
    """phi1, phi2 and their derivatives as functions of x, each returning (len(x), n)."""
    length: float
    n_axial: int
    n_transverse: int
    axial_family: str
    transverse_family: str

    @property
    def n(self) -> int:
        return self.n_axial + self.n_transverse

    def __call__(self, x):
        x = np.atleast_1d(np.asarray(x, float))
        z = np.zeros((len(x), self.n))
        phi1, dphi1, ddphi1 = z.copy(), z.copy(), z.copy()
        phi2, dphi2, ddphi2 = z.copy(), z.copy(), z.copy()
        if self.n_axial:
            a = modes.axial(self.axial_family, x, self.length, self.n_axial)
            phi1[:, :self.n_axial], dphi1[:, :self.n_axial], ddphi1[:, :self.n_axial] = a
        t = modes.transverse(self.transverse_family, x, self.length, self.n_transverse)
        phi2[:, self.n_axial:], dphi2[:, self.n_axial:], ddphi2[:, self.n_axial:] = t
        return phi1, dphi1, phi2, dphi2, ddphi2

    def foreshortening(self, x, points: int = 48):
        """H(x) = int_0^x phi2'^T phi2' dxi for every x, shape (len(x), n, n)."""
        x = np.atleast_1d(np.asarray(x, float))
        g, w = gauss_legendre(points)
        xi = 0.5 * (g[None, :] + 1.0) * x[:, None]                 # (len(x), points)
        wx = 0.5 * w[None, :] * x[:, None]
        # phi2' is zero in the axial modes' slots: only the transverse block of H is summed
        d2 = modes.transverse(self.transverse_family, xi.ravel(), self.length, self.n_transverse)[1]
        d2 = d2.reshape(len(x), points, self.n_transverse)
        h = np.zeros((len(x), self.n, self.n))
        h[:, self.n_axial:, self.n_axial:] = np.einsum("ag,agi,agj->aij", wx, d2, d2)
        return h


@dataclass
class BeamInvariants:
    m: float
    E1: float
    J11: float
    Y1: np.ndarray
    Y2: np.ndarray
    Z11: np.ndarray
    Z12: np.ndarray
    W11: np.ndarray
    W12: np.ndarray
    W21: np.ndarray
    W22: np.ndarray
    C: np.ndarray
    D: np.ndarray
    K: np.ndarray
    H_tip: np.ndarray
    N: np.ndarray            # N[i, k, j] = int mu phi1_i H_kj: the foreshortening's share of M_pp


@lru_cache(maxsize=None)
def gauss_legendre(points: int):
    """Nodes and weights on [-1, 1], computed once per count: numpy's eigenvalue route is most of a build."""
    g, w = np.polynomial.legendre.leggauss(points)
    g.flags.writeable = False
    w.flags.writeable = False
    return g, w


def gauss_on_beam(length: float, points: int):
    g, w = gauss_legendre(points)
    return 0.5 * length * (g + 1.0), 0.5 * length * w


def beam_invariants(beam: Beam, shapes: ShapeFunctions, points: int = 48,
                    inner_points: int | None = None) -> BeamInvariants:
    """Every constant of the mass matrix, the right-hand side and the stiffness.

    ``points`` Gauss points on the beam (ModalOptions.gauss_points integrate every product to
    round-off); ``inner_points`` those of the foreshortening's inner rule on each [0, x] (as many
    as ``points`` if not given; ModalOptions.foreshortening_points).
    """
    l, mu = beam.length, beam.mass_per_length
    x, w = gauss_on_beam(l, points)
    phi1, dphi1, phi2, dphi2, ddphi2 = shapes(x)
    wm = w * mu
    ES, EI = beam.youngs_modulus * beam.area, beam.youngs_modulus * beam.second_moment
    gram = lambda a, b, weight: np.einsum("g,gi,gj->ij", weight, a, b)
    return BeamInvariants(
        m=mu * l,
        E1=float(wm @ x),
        J11=float(wm @ x**2),
        Y1=wm @ phi1,
        Y2=wm @ phi2,
        Z11=(wm * x) @ phi1,
        Z12=(wm * x) @ phi2,
        W11=gram(phi1, phi1, wm),
        W12=gram(phi1, phi2, wm),
        W21=gram(phi2, phi1, wm),
        W22=gram(phi2, phi2, wm),
        C=gram(dphi2, dphi2, wm * (l - x)),
        D=gram(dphi2, dphi2, 0.5 * wm * (l**2 - x**2)),
        K=ES * gram(dphi1, dphi1, w) + EI * gram(ddphi2, ddphi2, w),
        H_tip=gram(dphi2, dphi2, w),
        N=_foreshortening_mass(wm, phi1, shapes.foreshortening(x, inner_points or points), shapes.n_axial),
    )


def _foreshortening_mass(wm, phi1, h, n_axial):
    """N[i, k, j] = int mu phi1_i H_kj, summed over the transverse block of H only (zero elsewhere)."""
    n = phi1.shape[1]
    N = np.zeros((n, n, n))
    N[:, n_axial:, n_axial:] = np.einsum("g,gi,gkj->ikj", wm, phi1, h[:, n_axial:, n_axial:])
    return N
