"""Shapes beside the modes: static-correction and local shape functions, mass-orthonormal to the modes.

The paper's basis is a family of global modes (``modes.py``). Two options enrich it (docs/bases.md):

- ``static_correction``: the static deflection of the frame under a unit end load, one shape per kind
  of load the scene can put on a beam. Each is the double integral of its curvature from the root,
  w(0) = w'(0) = 0, and on a simply-supported frame less the chord x w(l) / l, which keeps the
  tip on the frame's axis (a linear term: no curvature):

  =========================  ==========================  =============================================
  load                       clamped-free frame          simply-supported frame
  =========================  ==========================  =============================================
  tip moment                 kappa = 1                   kappa = x / l
  tip transverse force       kappa = 1 - x / l           kappa = x/l (1 - x^2/l^2): the tip is on the
                                                         axis, so the force turns the frame, and the
                                                         beam bends under that rotation's inertia
                                                         (the inertia-relieved deflection about the
                                                         root)
  root moment (a clamp, or   taken by the frame          kappa = 1 - x / l
  a moment at the root)
  root force                 taken by the frame          taken by the frame
  =========================  ==========================  =============================================

- ``local_functions = N``: N hat functions of curvature centred at the midpoints c_j = (j + 1/2) l / N
  of N equal intervals, the first and the last held constant out to the beam's ends (together a
  partition of unity, so that their span holds the uniform curvature of an end moment), integrated
  to deflections the same way. Their span is the cubic splines with knots c_j: as N grows the basis
  approaches a Hermite finite-element interpolation of the deflection.

Every shape is a function of x / l alone, so one orthogonalisation on a unit beam serves every beam:
Householder QR of the shapes sampled on a composite Gauss rule (modes first, then static shapes, then
local ones), done twice, orthogonalises each new shape against the modes and against those before it; a shape
whose remainder is below ``DEPENDENT`` of its own norm adds nothing the basis lacks and is dropped.
The remainders are scaled to (1/l) int phi^2 dx = 1, so that, like a mode's, their coordinate is a
deflection in metres; with the uniform mass per length of a beam they are mass-orthonormal up to
that common factor m = mu l.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.polynomial import Polynomial

from . import modes
from .system import Clamp, Hinge, System

# a shape whose part orthogonal to the shapes before it is below this fraction of its norm is dropped:
# its direction would be resolved to no better than round-off / DEPENDENT
DEPENDENT = 1e-6

STATIC_LOADS = ("tip force", "tip moment", "root moment")

# the curvature of each static shape on a unit beam, as polynomial coefficients in xi = x / l
_CURVATURE = {
    ("cantilever", "tip moment"): (1.0,),
    ("cantilever", "tip force"): (1.0, -1.0),
    ("simply-supported", "tip moment"): (0.0, 1.0),
    ("simply-supported", "tip force"): (0.0, 1.0, 0.0, -1.0),
    ("simply-supported", "root moment"): (1.0, -1.0),
}


def static_loads(system: System, family: str) -> tuple[str, ...]:
    """The kinds of end load (``STATIC_LOADS``) the scene can put on a beam that deform the frame.

    Parameters
    ----------
    system : System
        The beams, joints and loads.
    family : str
        The transverse mode family (``modes.TRANSVERSE_FAMILIES``), which sets the frame's boundary
        conditions.

    Returns
    -------
    tuple of str
        In the order of ``STATIC_LOADS``; the same for every beam, so that every beam's modal vector
        has the same length (one record layout for all beams). A shape a beam's own loads do not
        excite is still a valid Ritz function of it.
    """
    tip_force = any(isinstance(j, Hinge) for j in system.joints) or any(
        ld.end == "tip" and any(f != 0.0 for f in ld.force) for ld in system.loads)
    tip_moment = any(ld.end == "tip" and ld.moment != 0.0 for ld in system.loads)
    root_moment = any(isinstance(j, Clamp) for j in system.joints) or any(
        ld.end == "root" and ld.moment != 0.0 for ld in system.loads)
    wanted = {"tip force": tip_force, "tip moment": tip_moment, "root moment": root_moment}
    return tuple(k for k in STATIC_LOADS if wanted[k] and (family, k) in _CURVATURE)


def _static_polynomials(family: str, loads) -> list[tuple[Polynomial, Polynomial, Polynomial]]:
    out = []
    for load in loads:
        kappa = Polynomial(_CURVATURE[family, load])
        w = kappa.integ(2)                      # w(0) = w'(0) = 0
        if family == "simply-supported":
            w = w - Polynomial([0.0, w(1.0)])   # back onto the frame's axis at the tip
        out.append((w, w.deriv(), w.deriv(2)))
    return out


def _local_knots(n: int) -> np.ndarray:
    return (np.arange(n) + 0.5) / n


def _local_shapes(xi, n: int, family: str):
    """Value, slope and curvature of the n integrated hat functions on a unit beam, each (len(xi), n)."""
    c, h = _local_knots(n), 1.0 / n
    e = np.eye(n)
    slopes = np.zeros((n + 1, n))               # the curvature's slope left of c_0, between knots, right of c_n-1
    slopes[1:n] = (e[1:] - e[:-1]) / h
    kinks = slopes[1:] - slopes[:-1]            # (n knots, n hats): the change of slope at each knot
    start = e[0]                                # the curvature at xi = 0, held from there to c_0
    r = np.maximum(xi[:, None] - c[None, :], 0.0)
    d2 = start[None, :] + r @ kinks
    d1 = np.outer(xi, start) + (r**2 / 2) @ kinks
    v = np.outer(xi**2 / 2, start) + (r**3 / 6) @ kinks
    if family == "simply-supported":
        tip = 0.5 * start + ((np.maximum(1.0 - c, 0.0) ** 3 / 6) @ kinks)
        v = v - np.outer(xi, tip)
        d1 = d1 - tip[None, :]
    return v, d1, d2


def composite_rule(breakpoints, points_per_piece: int):
    """Gauss-Legendre nodes and weights on each piece between consecutive breakpoints.

    Parameters
    ----------
    breakpoints : array_like
        Increasing abscissae (m or dimensionless), the rule's pieces between them.
    points_per_piece : int
        Gauss points on each piece.

    Returns
    -------
    x, w : ndarray
        Nodes and weights, in the units of ``breakpoints``, piece after piece.
    """
    from .invariants import gauss_legendre
    b = np.asarray(breakpoints, float)
    g, w = gauss_legendre(points_per_piece)
    half = 0.5 * np.diff(b)
    x = (b[:-1, None] + half[:, None] * (g[None, :] + 1.0)).ravel()
    return x, (half[:, None] * w[None, :]).ravel()


def points_per_piece(points: int, pieces: int) -> int:
    """Gauss points on each of ``pieces`` pieces for a rule of about ``points`` on the whole beam.

    Parameters
    ----------
    points : int
        The count that integrates the modes' products on the whole beam (ModalOptions.gauss_points).
    pieces : int
        The pieces between the local functions' knots and the ends.

    Returns
    -------
    int
        ceil(points / pieces) + 4, at least 6: the modes' share of the whole beam's count, plus the
        4 points that integrate a product of two cubics (degree 6) on a piece exactly.
    """
    return max(6, math.ceil(points / pieces) + 4)


@dataclass(frozen=True)
class Enrichment:
    """The shapes added to a family's first ``n_modes`` transverse modes, on a unit beam.

    Parameters
    ----------
    family : str
        The transverse mode family (``modes.TRANSVERSE_FAMILIES``).
    n_modes : int
        The modes the shapes are orthonormalised against.
    static : tuple of str
        The static loads whose raw shapes were offered (``static_loads``), one each.
    local : int
        The local functions offered (0 for none).
    kept : tuple of int
        Indices of the raw shapes kept (static ones first, then local ones): a raw shape that is
        numerically dependent on the modes and the shapes before it is dropped.
    coefficients : numpy.ndarray
        Shape (n_modes + len(kept), n_extra): each added shape as a combination of the modes and
        the kept raw shapes, all evaluated at xi = x / l.
    """
    family: str
    n_modes: int
    static: tuple
    local: int
    kept: tuple                  # indices of the raw shapes kept, static ones first
    coefficients: np.ndarray

    @property
    def n_extra(self) -> int:
        """The number of shapes added."""
        return self.coefficients.shape[1]

    @property
    def breakpoints(self) -> np.ndarray:
        """The unit beam's pieces: its ends and, with local functions, their knots."""
        return np.concatenate([[0.0], _local_knots(self.local), [1.0]]) if self.local else np.array([0.0, 1.0])

    @property
    def kept_static(self) -> tuple:
        """The static loads whose shapes were kept, in the order of ``static``."""
        return tuple(self.static[i] for i in self.kept if i < len(self.static))

    @property
    def kept_local(self) -> int:
        """The number of local functions kept."""
        return sum(1 for i in self.kept if i >= len(self.static))

    def raw(self, xi):
        """Value, slope and curvature of every raw static and local shape at xi, on the unit beam.

        Parameters
        ----------
        xi : numpy.ndarray
            Shape (n_points,): fractions x / l of the length.

        Returns
        -------
        value, slope, curvature : numpy.ndarray
            Each of shape (n_points, len(static) + local), the static shapes first; derivatives by xi.
        """
        cols = [[], [], []]
        for polys in _static_polynomials(self.family, self.static):
            for k, p in enumerate(polys):
                cols[k].append(p(xi)[:, None])
        if self.local:
            for k, a in enumerate(_local_shapes(xi, self.local, self.family)):
                cols[k].append(a)
        return tuple(np.hstack(c) if c else np.zeros((len(xi), 0)) for c in cols)

    def extra(self, x, length: float):
        """The added shapes' value, first and second x-derivatives at x (m) on a beam of that length.

        Parameters
        ----------
        x : ndarray
            Reference coordinates along the beam, m.
        length : float
            The beam's length l, m.

        Returns
        -------
        value, d1, d2 : ndarray
            Each (len(x), n_extra); value dimensionless, d1 in 1/m, d2 in 1/m^2.
        """
        xi = np.asarray(x, float) / length
        m = modes.transverse(self.family, xi, 1.0, self.n_modes)
        r = self.raw(xi)
        c = self.coefficients
        return tuple(np.hstack([mk, rk[:, list(self.kept)]]) @ c / length**k
                     for k, (mk, rk) in enumerate(zip(m, r)))


def enrichment(family: str, n_modes: int, static: tuple = (), local: int = 0) -> Enrichment | None:
    """The static and local shapes beside ``n_modes`` modes of ``family``, orthonormalised; None if none.

    Parameters
    ----------
    family : str
        Transverse mode family.
    n_modes : int
        The modes kept, against which the new shapes are orthogonalised.
    static : tuple of str
        Static loads (``static_loads``), each one shape.
    local : int
        Local functions (0 for none).

    Returns
    -------
    Enrichment or None
        The added shapes (cached per arguments); None when neither static nor local shapes are asked for.
    """
    if not static and not local:
        return None
    return _enrichment(family, int(n_modes), tuple(static), int(local))


@lru_cache(maxsize=64)
def _enrichment(family, n_modes, static, local):
    # here, not at the top: a run on the paper's basis then imports nothing of scipy.linalg
    # (0.2-0.3 s of every process; comparisons.runs.blas_preload says why that counts)
    from scipy.linalg import solve_triangular

    pieces = local + 1 if local else 1
    breakpoints = np.concatenate([[0.0], _local_knots(local), [1.0]]) if local else np.array([0.0, 1.0])
    # twice the modes' own count, so that the orthogonality holds to round-off, not to the rule
    xi, w = composite_rule(breakpoints, points_per_piece(2 * (3 * n_modes + 12), pieces))
    probe = Enrichment(family, n_modes, static, local, (), np.zeros((0, 0)))
    raw = probe.raw(xi)[0]
    root_w = np.sqrt(w)[:, None]
    a_modes = root_w * modes.transverse(family, xi, 1.0, n_modes)[0]
    a_raw = root_w * raw
    kept = list(range(raw.shape[1]))
    while True:
        _, r = np.linalg.qr(np.hstack([a_modes, a_raw[:, kept]]))
        remainder = np.abs(np.diag(r))[n_modes:]
        dependent = np.nonzero(remainder < DEPENDENT * np.linalg.norm(a_raw[:, kept], axis=0))[0]
        if not len(dependent):
            break
        del kept[int(dependent[0])]             # the first: those after it are then judged without it
    n = n_modes + len(kept)
    if not kept:
        return Enrichment(family, n_modes, static, local, (), np.zeros((n, 0)))
    coefficients = solve_triangular(r, np.eye(n)[:, n_modes:])
    # once more on the shapes just made ("twice is enough"): a nearly dependent shape's remainder,
    # a difference of nearly equal functions, comes out of one pass orthogonal only to round-off
    # times its amplification 1 / DEPENDENT; of a second, to round-off
    basis = np.hstack([a_modes, a_raw[:, kept]])
    _, r2 = np.linalg.qr(np.hstack([a_modes, basis @ coefficients]))
    lift = np.eye(n)
    lift[:, n_modes:] = coefficients            # [modes, shapes] = [modes, raw] @ lift
    coefficients = lift @ solve_triangular(r2, np.eye(n)[:, n_modes:])
    return Enrichment(family, n_modes, static, local, tuple(kept), coefficients)


def coordinate_frequencies(K, M, n_axial: int, augmented: bool) -> np.ndarray:
    """A natural frequency for each modal coordinate of one beam, rad/s.

    Parameters
    ----------
    K, M : ndarray
        The beam's modal stiffness (N/m) and mass (kg) matrices, (n, n), axial coordinates first.
    n_axial : int
        How many of the coordinates are axial.
    augmented : bool
        Whether the transverse shapes include static or local ones.

    Returns
    -------
    ndarray
        (n,). For the paper's modes sqrt(K_ii / M_ii), each mode's own frequency. An augmented basis's
        shapes are not modes: the eigenvalues of the reduced problem K v = omega^2 M v of each block
        (axial, transverse), in ascending order, are given to its coordinates in order (the lowest to
        the modes, whose frequencies they approximate from above).
    """
    K, M = np.asarray(K), np.asarray(M)
    if not augmented:
        return np.sqrt(np.diag(K) / np.diag(M))
    from scipy.linalg import eigh
    out = np.empty(K.shape[0])
    for block in (slice(0, n_axial), slice(n_axial, K.shape[0])):
        if block.stop > block.start:
            out[block] = np.sqrt(np.maximum(eigh(K[block, block], M[block, block], eigvals_only=True), 0.0))
    return out
