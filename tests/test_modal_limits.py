"""The modal model against analytic limits: frame held fixed, the stiff rigid pendulum, conservation."""
import numpy as np
import pytest
from scipy.special import ellipk

from modal_model import Beam, Clamp, ModalOptions, Pin, RotationHistory, System, simulate
from modal_model.model import build, initial_state
# the entry points callers in Python use: the integrator's compiled tree, not a second one
from modal_model.entry import commit, rhs

from conftest import PAPER, dominant_frequency


def linearised_frequencies(system, opts):
    """Natural frequencies (rad/s) of the model's own right-hand side, linearised by central differences at rest."""
    ctx, _, lay, _ = build(system, opts)
    y0 = initial_state(system, lay)
    commit(0.0, y0, ctx)
    n = len(y0)
    J = np.zeros((n, n))
    f_plus, f_minus = np.empty(n), np.empty(n)
    for k in range(n):
        h = 1e-9 if k < n // 2 else 1e-6
        yp, ym = y0.copy(), y0.copy()
        yp[k] += h
        ym[k] -= h
        rhs(0.0, yp, ctx, f_plus)
        rhs(0.0, ym, ctx, f_minus)
        J[:, k] = (f_plus - f_minus) / (2 * h)
    ev = np.linalg.eigvals(J)
    return np.sort(np.abs(ev.imag[ev.imag > 0]))


def test_frame_held_fixed_gives_simply_supported_and_rod_frequencies():
    beam = Beam(**PAPER)
    system = System(beams=(beam,), joints=(Clamp(0, (0.0, 0.0), RotationHistory("constant", 0.0)),), gravity=(0, 0))
    omega = linearised_frequencies(system, ModalOptions(axial_modes=3, transverse_modes=3))
    EI, mu, l = beam.youngs_modulus * beam.second_moment, beam.mass_per_length, beam.length
    bending = np.array([(k * np.pi / l) ** 2 * np.sqrt(EI / mu) for k in (1, 2, 3)])
    axial = np.array([(2 * k - 1) * np.pi / (2 * l) * np.sqrt(beam.youngs_modulus / beam.density) for k in (1, 2, 3)])
    expected = np.sort(np.concatenate([bending, axial]))
    # sine modes are exact eigenfunctions of both problems: only round-off and the difference step remain
    np.testing.assert_allclose(omega, expected, rtol=1e-6)


def test_static_midspan_deflection_under_gravity_approaches_5ql4_over_384EI():
    beam = Beam(**PAPER)
    system = System(beams=(beam,), joints=(Clamp(0, (0.0, 0.0), RotationHistory("constant", 0.0)),))
    res = simulate(system, 1.0, 1e-4, ModalOptions(axial="rigid", transverse_modes=3))
    EI, q, l = beam.youngs_modulus * beam.second_moment, beam.mass_per_length * 9.81, beam.length
    static = -5 * q * l**4 / (384 * EI)
    w = res.series["w_mid_1"]
    # undamped: w oscillates about the static deflection; the mean over whole periods is that centre.
    # three odd-mode truncation leaves 0.03 % (series 4ql^4/(EI pi^5) sum k^-5); the periodic mean of a
    # 9.4 Hz plus 85 Hz signal over 1 s (9.4 cycles) leaves well under 1 %.
    period = 2 * np.pi / ((np.pi / l) ** 2 * np.sqrt(EI / beam.mass_per_length))
    m = int(round(9 * period / 1e-4))
    assert np.mean(w[:m]) == pytest.approx(static, rel=5e-3)
    # released from the undeformed state, the first mode swings to twice the static value
    assert w.min() == pytest.approx(2 * static, rel=2e-2)
    assert dominant_frequency(res.t, w) == pytest.approx(np.pi / 2 * np.sqrt(EI / beam.mass_per_length) / l**2,
                                                         rel=1e-2)


def test_stiff_beam_swings_with_the_rigid_pendulum_period():
    beam = Beam(**{**PAPER, "youngs_modulus": 2.1e15})
    system = System(beams=(beam,), joints=(Pin(0),))
    l, g = beam.length, 9.81
    period = 4 * np.sqrt(2 * l / (3 * g)) * ellipk(0.5)        # amplitude pi/2, I = m l^2/3, pivot distance l/2
    res = simulate(system, 1.1 * period, 1e-4, ModalOptions(axial="rigid", transverse_modes=1, rtol=1e-10, atol=1e-12))
    omega = res.series["omega_1"]
    # omega changes sign at the far turning point (T/2) and back at the release point (T)
    s = np.where(np.diff(np.sign(omega[10:])) != 0)[0] + 10
    i = s[-1]
    t_cross = res.t[i] - omega[i] * (res.t[i + 1] - res.t[i]) / (omega[i + 1] - omega[i])
    assert t_cross == pytest.approx(period, rel=1e-4)


@pytest.mark.parametrize("stiffening", ["full"])
def test_full_kinematics_conserves_energy(stiffening):
    system = System(beams=(Beam(**PAPER),), joints=(Pin(0),))
    res = simulate(system, 2.0, 1e-3, ModalOptions(stiffening=stiffening, axial="rigid", rtol=1e-11, atol=1e-13))
    s = res.series
    drop = s["E_grav"][0] - s["E_grav"].min()
    drift = np.max(np.abs(s["E_total"] - s["E_total"][0]))
    assert drop > 0.5
    assert drift < 1e-6 * drop, f"drift {drift:.3e} J of a {drop:.3f} J potential drop"


def test_first_order_energy_error_is_small_but_not_zero():
    """The truncated model is not conservative; its error is of higher order in p (MODEL.md section 2)."""
    system = System(beams=(Beam(**PAPER),), joints=(Pin(0),))
    res = simulate(system, 2.0, 1e-3, ModalOptions(axial="rigid", rtol=1e-11, atol=1e-13))
    s = res.series
    drop = s["E_grav"][0] - s["E_grav"].min()
    drift = np.max(np.abs(s["E_total"] - s["E_total"][0]))
    print(f"first-order model: energy drift {drift:.3e} J = {drift / drop:.2e} of the potential drop")
    # the elastic energy is ~1e-3 J; an error of higher order in p stays well below it
    assert 1e-9 * drop < drift < 1e-4 * drop


@pytest.mark.slow          # 4 s: in benchmarks/run_slow.sh, to keep the default test run in its budget
def test_radau_and_dopri5_agree():
    """The stiff-capable integrator is selectable and integrates the same equations."""
    system = System(beams=(Beam(**PAPER),), joints=(Pin(0),))
    runs = [simulate(system, 0.3, 1e-3, ModalOptions(axial="rigid", integrator=name, rtol=1e-8, atol=1e-11))
            for name in ("dopri5", "radau")]
    w = [r.series["w_mid_1"] for r in runs]
    # both error-controlled to 1e-8 relative: their difference is set by the tolerances, far below 1e-4 of peak
    assert np.abs(w[0] - w[1]).max() < 1e-4 * np.abs(w[0]).max()
    assert runs[1].stats["steps"] > 0 and runs[1].ok
