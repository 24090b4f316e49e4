"""Constant matrices of one beam (MODEL.md section 2), by Gauss-Legendre quadrature.

The modal vector is p = [axial modes, transverse modes, added transverse shapes]; phi1 (axial)
and phi2 (transverse) are rows over all of p with zeros in the other direction's slots. The added
shapes (static-correction and local shape functions, ``bases.py``) are piecewise polynomials: their
quadrature is a composite Gauss rule with pieces between the local functions' knots
(``ShapeFunctions.rule``), which integrates them to round-off where one rule on the whole beam
converges only algebraically across their kinks (tests/test_bases.py).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from . import bases, modes
from .system import Beam


@dataclass
class ShapeFunctions:
    """The shape functions phi1, phi2 and their derivatives as functions of x, each (len(x), n).

    Called at x (m), it returns (phi1, phi1', phi2, phi2', phi2''), each of shape (len(x), n),
    zero in the other direction's slots.

    Parameters
    ----------
    length : float
        The beam's length l (m).
    n_axial : int
        Axial modes (0 when they are rigid).
    n_transverse : int
        The transverse family's modes.
    axial_family : str
        The axial mode family (``modes.AXIAL_FAMILIES``).
    transverse_family : str
        The transverse mode family (``modes.TRANSVERSE_FAMILIES``).
    enrichment : bases.Enrichment or None, optional
        Shapes added after the transverse modes; None (the default) for the paper's basis.
    """
    length: float
    n_axial: int
    n_transverse: int
    axial_family: str
    transverse_family: str
    enrichment: bases.Enrichment | None = None

    @property
    def n_extra(self) -> int:
        """The number of added transverse shapes (0 for the paper's basis)."""
        return self.enrichment.n_extra if self.enrichment is not None else 0

    @property
    def n(self) -> int:
        """The length of the modal vector p: axial modes, transverse modes and added shapes."""
        return self.n_axial + self.n_transverse + self.n_extra

    def transverse(self, x):
        """Value, slope and curvature of every transverse shape (modes, then added shapes) at x (m).

        Parameters
        ----------
        x : ndarray
            Reference coordinates, m.

        Returns
        -------
        value, d1, d2 : ndarray
            Each (len(x), n_transverse + n_extra), in 1, 1/m, 1/m^2.
        """
        t = modes.transverse(self.transverse_family, x, self.length, self.n_transverse)
        if self.enrichment is None:
            return t
        e = self.enrichment.extra(x, self.length)
        return tuple(np.hstack([a, b]) for a, b in zip(t, e))

    def rule(self, points: int):
        """Nodes (m) and weights (m) of the beam's quadrature for a count ``points`` of the modes.

        Parameters
        ----------
        points : int
            Gauss points that integrate the modes' products on the whole beam.

        Returns
        -------
        x, w : ndarray
            The Gauss-Legendre rule on [0, l] for the paper's basis; with local functions, a composite
            rule between their knots (``bases.points_per_piece`` on each piece), so that the count
            grows with their number.
        """
        if self.enrichment is None or not self.enrichment.local:
            return gauss_on_beam(self.length, points)
        b = self.enrichment.breakpoints
        return bases.composite_rule(b * self.length, bases.points_per_piece(points, len(b) - 1))

    def __call__(self, x):
        x = np.atleast_1d(np.asarray(x, float))
        z = np.zeros((len(x), self.n))
        phi1, dphi1, ddphi1 = z.copy(), z.copy(), z.copy()
        phi2, dphi2, ddphi2 = z.copy(), z.copy(), z.copy()
        if self.n_axial:
            a = modes.axial(self.axial_family, x, self.length, self.n_axial)
            phi1[:, :self.n_axial], dphi1[:, :self.n_axial], ddphi1[:, :self.n_axial] = a
        t = self.transverse(x)
        phi2[:, self.n_axial:], dphi2[:, self.n_axial:], ddphi2[:, self.n_axial:] = t
        return phi1, dphi1, phi2, dphi2, ddphi2

    def foreshortening(self, x, points: int = 48):
        """H(x) = int_0^x phi2'^T phi2' dxi for every x, shape (len(x), n, n).

        Parameters
        ----------
        x : array_like
            Reference coordinates (m), shape (n_points,).
        points : int, optional
            Gauss points of the inner rule on each [0, x]; with local functions, the count that
            sets each piece's (``bases.points_per_piece``).

        Returns
        -------
        numpy.ndarray
            Shape (n_points, n, n), in 1/m; zero outside the transverse block.
        """
        x = np.atleast_1d(np.asarray(x, float))
        if self.enrichment is not None and self.enrichment.local:
            return self._piecewise_foreshortening(x, points)
        g, w = gauss_legendre(points)
        xi = 0.5 * (g[None, :] + 1.0) * x[:, None]                 # (len(x), points)
        wx = 0.5 * w[None, :] * x[:, None]
        # phi2' is zero in the axial modes' slots: only the transverse block of H is summed
        nt = self.n - self.n_axial
        d2 = self.transverse(xi.ravel())[1].reshape(len(x), points, nt)
        h = np.zeros((len(x), self.n, self.n))
        h[:, self.n_axial:, self.n_axial:] = np.einsum("ag,agi,agj->aij", wx, d2, d2)
        return h

    def _piecewise_foreshortening(self, x, points):
        """H(x) with local functions: the whole pieces below x by the composite rule, summed, plus the
        part of x's own piece up to x by ``points_per_piece`` Gauss points."""
        b = self.enrichment.breakpoints * self.length
        q = bases.points_per_piece(points, len(b) - 1)
        nt = self.n - self.n_axial
        xs, ws = bases.composite_rule(b, q)
        d = self.transverse(xs)[1].reshape(len(b) - 1, q, nt)
        piece = np.einsum("pg,pgi,pgj->pij", ws.reshape(len(b) - 1, q), d, d)
        below = np.concatenate([np.zeros((1, nt, nt)), np.cumsum(piece, axis=0)])    # H at each breakpoint
        k = np.clip(np.searchsorted(b, x, side="right") - 1, 0, len(b) - 2)
        g, w = gauss_legendre(q)
        half = 0.5 * (x - b[k])
        xi = b[k][:, None] + half[:, None] * (g[None, :] + 1.0)
        d2 = self.transverse(xi.ravel())[1].reshape(len(x), q, nt)
        h = np.zeros((len(x), self.n, self.n))
        h[:, self.n_axial:, self.n_axial:] = below[k] + np.einsum("ag,agi,agj->aij", half[:, None] * w[None, :],
                                                                   d2, d2)
        return h


@dataclass
class BeamInvariants:
    """The constant integrals of one beam (MODEL.md section 2), mu = rho b h, all over 0..l.

    Parameters
    ----------
    m : float
        The mass mu l (kg).
    E1 : float
        Its first moment about the first end, int mu x (kg m).
    J11 : float
        Its second moment, int mu x^2 (kg m^2).
    Y1, Y2 : numpy.ndarray
        Shape (n,): int mu phi1 and int mu phi2 (kg).
    Z11, Z12 : numpy.ndarray
        Shape (n,): int mu x phi1 and int mu x phi2 (kg m).
    W11, W12, W21, W22 : numpy.ndarray
        Shape (n, n): int mu phi_a^T phi_b for a, b in {1, 2} (kg).
    C : numpy.ndarray
        Shape (n, n): int mu (l - x) phi2'^T phi2' (kg/m).
    D : numpy.ndarray
        Shape (n, n): 1/2 int mu (l^2 - x^2) phi2'^T phi2' (kg).
    K : numpy.ndarray
        Shape (n, n): the modal stiffness int [E S phi1'^T phi1' + E I phi2''^T phi2''] (N/m).
    H_tip : numpy.ndarray
        Shape (n, n): the foreshortening matrix at the tip, H(l) = int phi2'^T phi2' (1/m).
    N : numpy.ndarray
        Shape (n, n, n): N[i, k, j] = int mu phi1_i H_kj, the foreshortening's share of M_pp (kg/m).
    """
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
    """Nodes and weights on [-1, 1], computed once per count: numpy's eigenvalue route is most of a build.

    Parameters
    ----------
    points : int
        The number of nodes.

    Returns
    -------
    nodes, weights : numpy.ndarray
        Each of shape (points,), read-only (they are cached and shared).
    """
    g, w = np.polynomial.legendre.leggauss(points)
    g.flags.writeable = False
    w.flags.writeable = False
    return g, w


def gauss_on_beam(length: float, points: int):
    """The Gauss-Legendre rule on [0, l].

    Parameters
    ----------
    length : float
        The beam's length l (m).
    points : int
        The number of nodes.

    Returns
    -------
    x, w : numpy.ndarray
        Nodes and weights (both m), each of shape (points,).
    """
    g, w = gauss_legendre(points)
    return 0.5 * length * (g + 1.0), 0.5 * length * w


def beam_invariants(beam: Beam, shapes: ShapeFunctions, points: int = 48,
                    inner_points: int | None = None) -> BeamInvariants:
    """Every constant of the mass matrix, the right-hand side and the stiffness.

    Parameters
    ----------
    beam : Beam
        The beam: length, section, Young's modulus and density.
    shapes : ShapeFunctions
        Its shape functions.
    points : int, optional
        Gauss points on the beam (``ModalOptions.gauss_points`` integrate every product to round-off).
    inner_points : int or None, optional
        Those of the foreshortening's inner rule on each [0, x]; as many as ``points`` if not
        given (``ModalOptions.foreshortening_points``).

    Returns
    -------
    BeamInvariants
        The beam's invariants.
    """
    l, mu = beam.length, beam.mass_per_length
    x, w = shapes.rule(points)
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
