"""The first-order model is the full kinematics truncated at first order in p (MODEL.md section 2):
their mass matrices and forces must differ only at second order in the deformation."""
import numpy as np
import pytest

from modal_model import Beam, Clamp, EndLoad, ModalOptions, Pin, RotationHistory, System
from modal_model.equations import beam_mass_and_forces
from modal_model.records import borrowed
from numba import njit
from modal_model.model import build

from conftest import PAPER


@njit(cache=True)
def _beam_mass_and_forces(data, b, t, theta, p, theta_dot, p_dot, hist, work, M, Q):
    # with the arrays borrowed as the kernels pass them to one another, the call runs the
    # integrator's own compiled code instead of compiling it again for arrays owned by Python
    p_view, p_dot_view, M_view, Q_view = borrowed((p, p_dot, M, Q))
    beam_mass_and_forces(data, b, t, theta, p_view, theta_dot, p_dot_view, hist, work, M_view, Q_view, np.bool_(True))


def mass_and_forces(level, p, *, p_dot, theta=0.7, theta_dot=1.3):
    system = System(beams=(Beam(**PAPER),), joints=(Pin(0),), gravity=(0.3, -9.81))
    (data, hist, work, _), arrays, lay, _ = build(system, ModalOptions(stiffening=level, plasticity="none"))
    M, Q = np.zeros_like(arrays.work.Mi), np.zeros_like(arrays.work.Qi)
    _beam_mass_and_forces(data, 0, 0.0, theta, np.ascontiguousarray(p), theta_dot, np.ascontiguousarray(p_dot),
                          hist, work, M, Q)
    return M, Q


def test_first_order_terms_match_the_full_kinematics_to_second_order():
    rng = np.random.default_rng(1)
    direction = rng.normal(size=6) * np.array([1e-6, 1e-7, 1e-8, 1.0, 0.3, 0.1])
    velocity = rng.normal(size=6) * np.array([1e-6, 1e-7, 1e-8, 1.0, 0.3, 0.1])
    gaps = []
    for eps in (1e-2, 5e-3, 2.5e-3):
        p, v = eps * direction, eps * velocity
        M1, Q1 = mass_and_forces("first-order", p, p_dot=v)
        Mf, Qf = mass_and_forces("full", p, p_dot=v)
        gaps.append((np.abs(M1 - Mf).max(), np.abs(Q1 - Qf).max()))
    gaps = np.array(gaps)
    # halving the deformation must quarter the gap (second order); a first-order error would only halve it
    ratios = gaps[:-1] / gaps[1:]
    assert np.all(ratios > 3.6), ratios
    # and the zero-order model differs from the full one already at first order in p
    M0, Q0 = mass_and_forces("none", 1e-2 * direction, p_dot=1e-2 * velocity)
    M0h, Q0h = mass_and_forces("none", 5e-3 * direction, p_dot=5e-3 * velocity)
    Mf, Qf = mass_and_forces("full", 1e-2 * direction, p_dot=1e-2 * velocity)
    Mfh, Qfh = mass_and_forces("full", 5e-3 * direction, p_dot=5e-3 * velocity)
    assert np.abs(Q0 - Qf).max() / np.abs(Q0h - Qfh).max() < 2.5


def test_tip_moment_bends_a_clamped_beam_to_M_l_over_EI():
    """A static end moment on a cantilever (clamp with cantilever modes): tip slope M l / (E I),
    reached as the mean of the undamped oscillation about the static state."""
    from modal_model import simulate
    beam = Beam(**PAPER)
    EI, l = beam.youngs_modulus * beam.second_moment, beam.length
    moment = 0.02
    system = System(beams=(beam,), joints=(Clamp(0, (0.0, 0.0), RotationHistory("constant", 0.0)),),
                    loads=(EndLoad(0, "tip", (0.0, 0.0), moment, 0.0),), gravity=(0.0, 0.0))
    opts = ModalOptions(axial="rigid", transverse_family="cantilever", transverse_modes=4, plasticity="none")
    period = 2 * np.pi / (1.8751**2 * np.sqrt(EI / beam.mass_per_length) / l**2)
    res = simulate(system, 20 * period, period / 200, opts)
    # chord angle of a uniformly bent arc is half the tip slope: theta_chord = M l / (2 E I)
    assert np.mean(res.series["theta_1"][:4000]) == pytest.approx(moment * l / (2 * EI), rel=1e-2)
