"""Every mode family at every count the option table allows: orthonormal, with the stiffness of its
eigenvalue, on its boundary conditions, and integrated by the model's Gauss rule to round-off."""
import numpy as np
import pytest

from modal_model import Beam, ModalOptions, modes
from modal_model.invariants import ShapeFunctions, beam_invariants
from modal_model.options import MAX_MODES

from conftest import PAPER

COUNTS = range(1, MAX_MODES + 1)
REFERENCE_POINTS = 400          # Gauss-Legendre, exact to round-off for 40 modes' invariants (the floor is 116)


def _family(name):
    return {"simply-supported": modes.simply_supported, "cantilever": modes.cantilever,
            "fixed-free": modes.fixed_free_rod}[name]


def _wavenumbers(name, n, length):
    k = np.arange(1, n + 1)
    if name == "simply-supported":
        return k * np.pi / length
    if name == "fixed-free":
        return (2 * k - 1) * np.pi / (2 * length)
    return modes.cantilever_roots(n) / length


# (1/l) int phi_k^2 dx: 1/2 for a sine, 1 for the clamped-free shape normalised to tip value 2
MEAN_SQUARE = {"simply-supported": 0.5, "fixed-free": 0.5, "cantilever": 1.0}


def _gauss(points, length):
    g, w = np.polynomial.legendre.leggauss(points)
    return 0.5 * length * (g + 1.0), 0.5 * length * w


def test_clamped_free_roots_agree_with_newton_in_extended_precision_to_1e_14():
    """modes.cantilever_roots (a fixed point in double precision) against Newton's method on
    cos z + 1 / cosh z = 0 in numpy's extended precision (double where the platform has no wider
    type: Newton's root is then within an ulp of z), and the classical first four."""
    z = modes.cantilever_roots(MAX_MODES)
    newton = z.astype(np.longdouble)
    for _ in range(6):
        newton = newton - (np.cos(newton) + 1 / np.cosh(newton)) / (-np.sin(newton) - np.tanh(newton) / np.cosh(newton))
    assert np.max(np.abs((z - newton) / newton)) < 1e-14
    # Blevins, Formulas for natural frequency and mode shape, table 8-1
    np.testing.assert_allclose(z[:4], [1.87510406871196, 4.69409113297418, 7.85475743823761, 10.9955407348755],
                               rtol=1e-14)
    for n in COUNTS:
        assert np.array_equal(modes.cantilever_roots(n), z[:n])


@pytest.mark.parametrize("name", ["simply-supported", "cantilever", "fixed-free"])
def test_every_family_is_orthonormal_with_its_eigenvalue_stiffness_at_every_count(name):
    """G_ij = (1/l) int phi_i phi_j dx against its analytic diagonal, within 1e-12, and the stiffness
    integral (int phi_i'' phi_j'' for bending, int phi_i' phi_j' for the rod) against
    diag(k_i^4 or k_i^2) times the same, within 1e-12 relative; l = 1.7 so that no length scale is 1."""
    length = 1.7
    x, w = _gauss(REFERENCE_POINTS, length)
    for n in COUNTS:
        value, d1, d2 = _family(name)(x, length, n)
        k = _wavenumbers(name, n, length)
        gram = np.einsum("g,gi,gj->ij", w, value, value) / length
        assert np.max(np.abs(gram / MEAN_SQUARE[name] - np.eye(n))) < 1e-12, (name, n)
        slope, power = (d1, 2) if name == "fixed-free" else (d2, 4)
        stiffness = np.einsum("g,gi,gj->ij", w, slope, slope) / (length * MEAN_SQUARE[name])
        scale = np.sqrt(np.outer(k**power, k**power))
        assert np.max(np.abs(stiffness - np.diag(k**power)) / scale) < 1e-12, (name, n)


def test_clamped_free_shapes_meet_their_boundary_conditions_at_every_count():
    """phi(0) = phi'(0) = 0, phi''(l) = 0 and tip value (-1)^(k+1) 2, to 1e-12 of each derivative's scale."""
    length = 0.8
    for n in COUNTS:
        value, d1, d2 = modes.cantilever(np.array([0.0, length]), length, n)
        beta = modes.cantilever_roots(n) / length
        tip = np.where(np.arange(1, n + 1) % 2 == 1, 2.0, -2.0)
        np.testing.assert_allclose(value[1], tip, rtol=0, atol=1e-12)
        assert np.max(np.abs(value[0])) < 1e-12
        assert np.max(np.abs(d1[0] / beta)) < 1e-12
        assert np.max(np.abs(d2[1] / beta**2)) < 1e-12


@pytest.mark.parametrize("family", ["simply-supported", "cantilever"])
def test_the_models_gauss_rule_integrates_every_invariant_to_round_off(family):
    """The invariants with ModalOptions.gauss_points (at least 3 n + 12 for n modes) against those of a
    rule 24 points longer, within 1e-12 of each matrix's largest entry, for n transverse and n axial
    modes at counts from 1 to the largest (the nested rule of the foreshortening costs points^2 n^2:
    every count would take minutes); and the 48 points that were the rule for every count leave
    40 modes' stiffness 1e-3 off, so that the comparison sees a rule that is too short."""
    beam = Beam(**PAPER)
    for n in (1, 2, 3, 5, 8, 12, 13, 20, 40):
        opts = ModalOptions(axial_modes=n, transverse_modes=n, transverse_family=family, quadrature_points=8)
        shapes = ShapeFunctions(beam.length, n, n, "fixed-free", family)
        used = beam_invariants(beam, shapes, opts.gauss_points, opts.foreshortening_points)
        longer = beam_invariants(beam, shapes, opts.gauss_points + 24)
        for key in ("Y1", "Y2", "Z11", "Z12", "W11", "W12", "W22", "C", "D", "K", "H_tip", "N"):
            a, b = getattr(used, key), getattr(longer, key)
            assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b)), (family, n, key)
    old_rule = beam_invariants(beam, shapes, 48)
    assert np.max(np.abs(old_rule.K - longer.K)) > 1e-3 * np.max(np.abs(longer.K))


def test_the_foreshortenings_inner_rule_needs_no_more_points_than_the_modes_ask():
    """With 200 outer points the inner rule of H(x) on each [0, x] keeps the modes' count (60 for
    16 + 16 modes): N and the full kinematics' H at the nodes agree with the 200-point inner rule
    to 1e-12 of their largest entry."""
    beam = Beam(**PAPER)
    opts = ModalOptions(axial_modes=16, transverse_modes=16, transverse_family="cantilever", quadrature_points=200)
    assert opts.foreshortening_points == 60 < opts.gauss_points == 200
    shapes = ShapeFunctions(beam.length, 16, 16, "fixed-free", "cantilever")
    inner = beam_invariants(beam, shapes, opts.gauss_points, opts.foreshortening_points)
    full = beam_invariants(beam, shapes, opts.gauss_points)
    assert np.max(np.abs(inner.N - full.N)) <= 1e-12 * np.max(np.abs(full.N))
    x, _ = _gauss(opts.gauss_points, beam.length)
    h_inner, h_full = shapes.foreshortening(x, opts.foreshortening_points), shapes.foreshortening(x, opts.gauss_points)
    assert np.max(np.abs(h_inner - h_full)) <= 1e-12 * np.max(np.abs(h_full))
