"""Fibre plasticity: the return map's loop, the plastic moment bound, the energy balance, the paper's claims."""
import numpy as np
import pytest

from modal_model import Beam, ModalOptions, Pin, System, simulate
from modal_model.plasticity import plastic_work, return_map

from conftest import PAPER, dominant_frequency

E, SY = 2.1e11, 5e6


def test_cyclic_strain_reproduces_the_elastic_perfectly_plastic_loop():
    eps_y = SY / E
    amp = 4 * eps_y
    eps = amp * np.sin(np.linspace(0, 4 * np.pi, 4001))
    ep, work, sig = 0.0, 0.0, []
    for e in eps:
        new = return_map(e, ep, E, SY, 0.0)
        work += plastic_work(ep, new, SY, 0.0)
        ep = new
        sig.append(E * (e - ep))
    sig = np.array(sig)
    assert np.max(np.abs(sig)) <= SY * (1 + 1e-12)
    # at eps = 0 the section is yielding: in compression on the way down (phase pi), tension on the way up (2 pi)
    assert sig[1000] == pytest.approx(-SY) and sig[2000] == pytest.approx(SY)
    # plastic work, by hand: first quarter amp - eps_y, three half cycles 2 (amp - eps_y) each,
    # the last quarter from -amp up to 0 yields over amp - 2 eps_y
    expected = SY * (7 * (amp - eps_y) + (amp - 2 * eps_y))
    assert work == pytest.approx(expected, rel=1e-3)        # the sampled path misses the peaks by < 1e-6 amp


@pytest.fixture(scope="module")
def single_runs():
    beam_el = Beam(**PAPER)
    beam_pl = Beam(**PAPER, yield_stress=SY)
    opts = ModalOptions(axial="quasi-static")
    el = simulate(System(beams=(beam_el,), joints=(Pin(0),)), 2.0, 1e-3, opts)
    pl = simulate(System(beams=(beam_pl,), joints=(Pin(0),)), 2.0, 1e-3, opts)
    return el, pl


def test_midspan_moment_never_exceeds_the_plastic_moment(single_runs):
    _, pl = single_runs
    Mp = SY * PAPER["width"] * PAPER["height"] ** 2 / 4
    assert np.max(np.abs(pl.series["M_mid_1"])) <= Mp * (1 + 1e-9)
    assert np.max(np.abs(pl.series["eps_p_bot_1"])) > 0          # the paper's scene does yield


def test_paper_claims_for_the_single_pendulum(single_runs):
    el, pl = single_runs
    assert abs(np.mean(pl.series["w_mid_1"])) > abs(np.mean(el.series["w_mid_1"]))      # a permanent sag
    w = pl.series["w_mid_1"] - np.mean(pl.series["w_mid_1"])
    assert np.ptp(w[-500:]) < 0.8 * np.ptp(w[:500])                                    # amplitude decays
    # the beam's own vibration (above the 0.5 Hz swing): plasticity barely moves it
    f_el = dominant_frequency(el.t, el.series["w_mid_1"], above=2.0)
    f_pl = dominant_frequency(pl.t, pl.series["w_mid_1"], above=2.0)
    assert f_el > 5.0
    assert f_pl == pytest.approx(f_el, rel=0.1)


@pytest.mark.xfail(strict=True, reason="finding: over the full 2 s swing the modal model's elasto-plastic "
                   "|mean(M_mid)| is below the elastic one (the swing's sign change dominates the mean); "
                   "the paper's claim holds here only over the first second")
def test_paper_claim_mean_moment_grows_over_two_seconds(single_runs):
    el, pl = single_runs
    assert abs(np.mean(pl.series["M_mid_1"])) > abs(np.mean(el.series["M_mid_1"]))


def test_energy_balance_with_plastic_work():
    """Full kinematics, no axial modes: the only energy error left is the integrator's and the
    stage-wise return map's (plastic strain frozen at the last accepted step inside a step)."""
    system = System(beams=(Beam(**PAPER, yield_stress=SY),), joints=(Pin(0),))
    res = simulate(system, 2.0, 1e-3, ModalOptions(stiffening="full", axial="rigid", rtol=1e-9, atol=1e-11))
    s = res.series
    drop = s["E_grav"][0] - s["E_grav"].min()
    drift = np.max(np.abs(s["E_total"] - s["E_total"][0]))
    assert s["E_plastic"][-1] > 1e-5 * drop                  # plastic work is really being done
    # between accepted steps a sample maps from the step's start, so a sample may see up to one step's
    # increment that the accepted step then does not make: far below the balance tolerance
    assert np.min(np.diff(s["E_plastic"])) > -1e-6 * drop
    print(f"elasto-plastic energy balance: drift {drift:.3e} J = {drift / drop:.2e} of the potential drop")
    assert drift < 1e-4 * drop, f"energy balance off by {drift:.3e} J of {drop:.3f} J"
