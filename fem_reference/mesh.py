"""Reference mesh, quadrature and constant element data from scikit-fem.

The mesh lives on the undeformed material axis 0..l of each beam (a MeshLine1
cannot be embedded in 2D); the corotational kernel supplies the motion.
"""
from __future__ import annotations

import numpy as np
from numpy.polynomial import legendre
from skfem import Basis, ElementLineHermite, ElementLineP1, LinearForm, MeshLine1, asm


def gauss_lobatto(n: int):
    """Gauss-Lobatto points and weights on [0, 1] (ends included), n >= 2.

    Parameters
    ----------
    n : int
        The number of points; the rule is exact for polynomials of degree 2n - 3.

    Returns
    -------
    x : ndarray, shape (n,)
        The points, increasing, from 0 to 1.
    w : ndarray, shape (n,)
        Their weights, summing to 1.

    Raises
    ------
    ValueError
        When n is below 2.
    """
    if n < 2:
        raise ValueError("Gauss-Lobatto needs at least 2 points")
    # interior points are the roots of P'_{n-1}
    coeffs = np.zeros(n)
    coeffs[-1] = 1.0
    interior = legendre.legroots(legendre.legder(coeffs)) if n > 2 else np.array([])
    x = np.concatenate(([-1.0], np.sort(interior.real), [1.0]))
    p = legendre.legval(x, coeffs)
    w = 2.0 / (n * (n - 1) * p ** 2)
    return 0.5 * (x + 1.0), 0.5 * w


def beam_mesh(length: float, n_elements: int):
    """A line mesh of equal elements on the beam's material axis, 0 to `length`.

    Parameters
    ----------
    length : float
        The beam's length (m).
    n_elements : int
        The number of elements.

    Returns
    -------
    skfem.MeshLine1
        The mesh, with n_elements + 1 nodes.
    """
    return MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))


def curvature_operators(mesh, section_points: int):
    """Curvature per unit end rotation at the Lobatto sections.

    kappa(x_q) = B1[e, q] theta1_local + B2[e, q] theta2_local, from the hess of
    the Hermite slope functions (the local element has zero end deflections, so
    only the u_x shape functions survive).

    Parameters
    ----------
    mesh : skfem.MeshLine1
        The beam's mesh (`beam_mesh`).
    section_points : int
        Gauss-Lobatto sections per element, ends included.

    Returns
    -------
    B1, B2 : ndarray, shape (n_el, nq)
        Curvature per unit local end rotation at each section (1/m per rad).
    weights : ndarray, shape (n_el, nq)
        The section weights w_q L_e (m).
    x_sections : ndarray, shape (n_el, nq)
        The material coordinate of each section (m).
    xi, w : ndarray, shape (nq,)
        The rule's points and weights on [0, 1] (`gauss_lobatto`).
    """
    xi, w = gauss_lobatto(section_points)
    basis = Basis(mesh, ElementLineHermite(), quadrature=(xi[None, :], w))
    # local DOF order of ElementLineHermite: u@0, u_x@0, u@1, u_x@1
    B1 = np.array(basis.basis[1][0].hess[0, 0])
    B2 = np.array(basis.basis[3][0].hess[0, 0])
    weights = np.array(basis.dx)
    x_sections = np.array(basis.mapping.F(xi[None, :])[0])
    return B1, B2, weights, x_sections, xi, w


def lumped_node_weights(mesh):
    """The integrals int phi_i dx of the P1 hat functions: the row-sum lumped mass per unit line density.

    Parameters
    ----------
    mesh : skfem.MeshLine1
        The beam's mesh.

    Returns
    -------
    ndarray, shape (n_nodes,)
        Each node's share of the length (m).
    """
    basis = Basis(mesh, ElementLineP1())
    return np.asarray(asm(LinearForm(lambda v, w: v), basis))
