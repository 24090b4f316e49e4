"""Refinement studies of the paper's pendulums (MODEL.md section 1). Slow: run with -m slow."""
import numpy as np
import pytest

from fem_reference import Beam, FEOptions, Hinge, Pin, System, simulate

pytestmark = pytest.mark.slow

PAPER = dict(length=1.0, width=0.004, height=0.004, youngs_modulus=2.1e11, density=7800.0)


def _single(plastic=True):
    return System([Beam(**PAPER, yield_stress=5e6 if plastic else None)], [Pin(0)])


def _double(H=0.0):
    beams = [Beam(**PAPER, yield_stress=5e6, hardening_modulus=H) for _ in range(2)]
    return System(beams, [Pin(0), Hinge(0, 1)])


def _err(a, b, name):
    """max |a - b| over the history, relative to the peak of b."""
    return np.max(np.abs(a.series[name] - b.series[name])) / np.max(np.abs(b.series[name]))


def test_mass_formulations_converge_to_the_same_answer():
    system = _single(plastic=False)
    ref = simulate(system, 0.5, 1e-3, FEOptions(elements_per_beam=80, keep_snapshots=False))
    errs = {"consistent": [], "lumped": []}
    for n in (10, 20, 40):
        for mass in errs:
            r = simulate(system, 0.5, 1e-3, FEOptions(elements_per_beam=n, mass=mass,
                                                      rotary_inertia=mass == "lumped",
                                                      keep_snapshots=False))
            errs[mass].append(_err(r, ref, "theta_1"))
    # lumped: the chain's rotary inertia is O(h^2) wrong, so its angle error falls 4x per
    # halving towards the consistent solution; the consistent one is far closer already
    lumped = np.array(errs["lumped"])
    assert np.all(lumped[:-1] / lumped[1:] > 3.5)
    assert np.all(np.array(errs["consistent"]) < 0.01 * lumped)


def test_single_pendulum_mesh_and_step_refinement_converge():
    system = _single()
    runs = {}
    for n, dt in ((10, 1e-4), (20, 1e-4), (40, 1e-4), (20, 5e-5), (20, 2.5e-5)):
        runs[n, dt] = simulate(system, 2.0, 1e-3, FEOptions(elements_per_beam=n, dt=dt, keep_snapshots=False))
        assert runs[n, dt].ok
    for name in ("theta_1", "w_mid_1", "M_mid_1", "eps_p_bot_1"):
        # successive differences shrink (a Cauchy sequence) under mesh and under step refinement
        mesh = [_err(runs[10, 1e-4], runs[20, 1e-4], name), _err(runs[20, 1e-4], runs[40, 1e-4], name)]
        step = [_err(runs[20, 1e-4], runs[20, 5e-5], name), _err(runs[20, 5e-5], runs[20, 2.5e-5], name)]
        assert mesh[1] < mesh[0], (name, mesh)
        assert step[1] < step[0], (name, step)
    # angles and deflections are converged at the benchmark resolution already
    assert _err(runs[20, 1e-4], runs[20, 2.5e-5], "theta_1") < 1e-5
    assert _err(runs[20, 1e-4], runs[20, 2.5e-5], "w_mid_1") < 5e-3


def test_reference_resolution_within_one_percent_of_refined():
    system = _single()
    base = FEOptions.reference_resolution(keep_snapshots=False)
    fine = FEOptions.reference_resolution(elements_per_beam=2 * base.elements_per_beam,
                                          dt=base.dt / 2, keep_snapshots=False)
    a = simulate(system, 2.0, 1e-3, base)
    b = simulate(system, 2.0, 1e-3, fine)
    assert a.ok and b.ok
    for name in ("w_mid_1", "M_mid_1", "eps_p_bot_1", "eps_p_top_1"):
        assert _err(a, b, name) < 0.01, name


@pytest.mark.parametrize("H", [0.0, 2.1e9])
def test_double_pendulum_inner_plastic_zone(H):
    """Measured (1.2 s, dt = 2.5e-5 s, successive changes relative to peak, meshes
    10/20/40/80): H = 0: theta_2 7.9e-4/2.7e-4/5.7e-5, w_mid_1 2.4e-2/9.5e-3/2.4e-3,
    M_mid_1 0.11/0.046/0.018, but eps_p_bot_1 0.33/0.25/0.24 (no convergence);
    H = E/100: eps_p_bot_1 3.7e-2/1.3e-2/5.0e-3."""
    system = _double(H)
    runs = {n: simulate(system, 1.2, 1e-3, FEOptions(elements_per_beam=n, dt=2.5e-5,
                                                     keep_snapshots=False)) for n in (10, 20, 40)}
    assert all(r.ok for r in runs.values())
    # angles, deflections and moments converge under mesh refinement with or without hardening
    for name in ("theta_1", "theta_2", "w_mid_1", "M_mid_1"):
        d1, d2 = _err(runs[10], runs[20], name), _err(runs[20], runs[40], name)
        assert d2 < 0.6 * d1, (name, d1, d2)
    d1 = _err(runs[10], runs[20], "eps_p_bot_1")
    d2 = _err(runs[20], runs[40], "eps_p_bot_1")
    if H == 0.0:
        # perfect plasticity: the inner beam's midspan plastic strain keeps changing by
        # about a quarter of its peak with every refinement (MODEL.md section 3)
        assert d2 > 0.15 and d2 > 0.6 * d1
        assert "does not converge" in runs[40].metadata["convergence_notes"]
    else:
        # a small kinematic hardening regularises it: the changes shrink like the others'
        assert d2 < 0.5 * d1 and d2 < 0.03
