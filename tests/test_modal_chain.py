"""Chains: a stiff double pendulum swings as the rigid one; the paper's double-pendulum claim."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from modal_model import Beam, Hinge, ModalOptions, Pin, System, simulate

from conftest import PAPER


def rigid_double_pendulum(t_eval, l, g=9.81):
    """Two uniform rods, absolute angles from +x, released horizontal: Lagrange's equations."""
    def f(t, y):
        a, b, da, db = y
        c, s = np.cos(a - b), np.sin(a - b)
        M = np.array([[4 / 3, c / 2], [c / 2, 1 / 3]])
        rhs = np.array([-1.5 * g / l * np.cos(a) - 0.5 * s * db**2, -0.5 * g / l * np.cos(b) + 0.5 * s * da**2])
        return [da, db, *np.linalg.solve(M, rhs)]
    sol = solve_ivp(f, (0, t_eval[-1]), [0, 0, 0, 0], t_eval=t_eval, rtol=1e-11, atol=1e-12, method="DOP853")
    return sol.y


def test_stiff_double_pendulum_follows_the_rigid_one():
    beam = Beam(**{**PAPER, "youngs_modulus": 2.1e15})
    system = System(beams=(beam, beam), joints=(Pin(0), Hinge(0, 1)))
    res = simulate(system, 1.0, 1e-3, ModalOptions(axial="rigid", transverse_modes=1, rtol=1e-10, atol=1e-12))
    a, b, da, db = rigid_double_pendulum(res.t, beam.length)
    # E 1e4 times the paper's: static deflections ~1e-7 l, so the rigid limit holds to ~1e-5 rad;
    # the chaotic motion amplifies differences, so compare over the first second only
    np.testing.assert_allclose(res.series["theta_1"], a, atol=2e-4)
    np.testing.assert_allclose(res.series["theta_2"], b, atol=2e-4)
    np.testing.assert_allclose(res.series["omega_2"], db, atol=2e-3)
    # the tips: the inner one at l (cos a, sin a), the outer one a further l (cos b, sin b) on
    s = res.series
    l = beam.length
    np.testing.assert_allclose(s["x_tip_1"], l * np.cos(a), atol=2e-4 * l)
    np.testing.assert_allclose(s["y_tip_1"], l * np.sin(a), atol=2e-4 * l)
    np.testing.assert_allclose(s["x_tip_2"], l * (np.cos(a) + np.cos(b)), atol=4e-4 * l)
    np.testing.assert_allclose(s["y_tip_2"], l * (np.sin(a) + np.sin(b)), atol=4e-4 * l)


def test_inner_beam_yields_more_than_the_outer_one():
    """The paper: the inner beam's midspan plastic strain is clearly larger than the outer beam's."""
    beam = Beam(**PAPER, yield_stress=5e6)
    system = System(beams=(beam, beam), joints=(Pin(0), Hinge(0, 1)))
    res = simulate(system, 1.0, 1e-3, ModalOptions(axial="quasi-static"))
    s = res.series
    inner = max(np.abs(s["eps_p_bot_1"]).max(), np.abs(s["eps_p_top_1"]).max())
    outer = max(np.abs(s["eps_p_bot_2"]).max(), np.abs(s["eps_p_top_2"]).max())
    assert inner > 1.5 * outer
