"""The compared quantities (MODEL.md section 4) of rigid bars, for a whole run at once.

Per bar i (from 1): theta_i (a rigid bar's chord angle is its angle), omega_i, for every
probe x = p l the deflection w (zero), the bending moment M and the two surface fibres'
plastic strains (zero), then the tip's global x_tip_i, y_tip_i; for the system E_kin,
E_grav (datum: the global origin), E_elastic and E_plastic (zero), E_load (the end loads'
potential at their present size, -F . r - M theta), E_numerical (zero: the integrator has no
designed dissipation) and E_total = E_kin + E_grav + E_elastic + E_plastic + E_load, constant
but for the work of a turning clamp or of a load while it ramps.

The bending moment of a rigid bar is what equilibrium asks of its section. MODEL.md's M =
b int sigma y dy is the couple the part [0, x) applies to the part [x, l] (for an elastic
beam -E I u2''), so Newton-Euler of the outboard part, moments about the section's centre P
(CCW positive, r - r_P = (s - x) e), gives

    M(x) = int_x^l (r - r_P) x (a - g) dm - (l - x) e x F_tip - M_tip
         = mu (l - x)^2 / 2  e x (a0 - g) + mu theta'' (l^3/3 - x l^2/2 + x^3/6)
           - (l - x) e x F_tip - M_tip,

a0 the acceleration of the bar's first end, F_tip the tip loads' force less the reactions
of the bars hinged to the tip, M_tip the tip loads' moment. A root load acts at x = 0, on
the inboard side of every probe. The hinge reactions follow from the outermost bar
inward: the force R_b on bar b at its first end is sum over b and its descendants d of
m_d (a_G,d - g) - F_d (F_d the loads on bar d).
"""
from __future__ import annotations

import numpy as np

from .chain import Chain
from .dynamics import directions, gravity_potential, kinetic_energy, load_potential, root_accelerations, tip_positions

ENERGY_COLUMNS = ("E_kin", "E_grav", "E_elastic", "E_plastic", "E_load")


def probe_tag(p: float) -> str:
    """The tag of a probe in column names: ``mid`` for x/l = 0.5, ``at_{p:g}`` for any other.

    Parameters
    ----------
    p : float
        The probe's position x / l.

    Returns
    -------
    str
        The tag.
    """
    return "mid" if p == 0.5 else f"at_{p:g}"


def beam_column_names(i: int, probes) -> list[str]:
    """The columns of bar i (numbered from 1), in order.

    Parameters
    ----------
    i : int
        The bar's number, from 1.
    probes : sequence of float
        x / l of the probe sections.

    Returns
    -------
    list of str
        theta_i, omega_i, per probe w, M and the two plastic strains, then x_tip_i and y_tip_i.
    """
    names = [f"theta_{i}", f"omega_{i}"]
    for p in probes:
        tag = probe_tag(p)
        fibres = ("bot", "top")
        names += [f"w_{tag}_{i}", f"M_{tag}_{i}"] + [
            f"eps_p_{f}_{i}" if tag == "mid" else f"eps_p_{f}_{tag}_{i}" for f in fibres]
    return names + [f"x_tip_{i}", f"y_tip_{i}"]


def column_names(n_beams: int, probes) -> list[str]:
    """Every column of a result, ``t`` aside.

    Parameters
    ----------
    n_beams : int
        The number of bars.
    probes : sequence of float
        x / l of the probe sections.

    Returns
    -------
    list of str
        Every bar's columns (`beam_column_names`), then the energies, E_numerical and E_total.
    """
    names = []
    for i in range(1, n_beams + 1):
        names += beam_column_names(i, probes)
    return names + list(ENERGY_COLUMNS) + ["E_numerical", "E_total"]


def _cross(a, b):
    """The planar cross product a_x b_y - a_y b_x over the last axis."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def bar_loads(chain: Chain, lam, tip_only: bool = False) -> np.ndarray:
    """The end loads' force on each bar; only the tip loads with ``tip_only``.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    lam : numpy.ndarray, shape (..., k)
        The loads' ramp factors.
    tip_only : bool, optional
        Count the tip loads only.

    Returns
    -------
    numpy.ndarray, shape (..., n, 2)
        The sum of the loads' forces on each bar, global components (N).
    """
    force = lam[..., :, None] * chain.load_force
    if tip_only:
        force = force * chain.load_at_tip[:, None]
    return np.einsum("...ki,kb->...bi", force, chain.load_onto)


def joint_reactions(chain: Chain, theta, omega, alpha, gravity, lam) -> np.ndarray:
    """The force on each bar at its first end from its pin, clamp or parent.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta, omega, alpha : numpy.ndarray, shape (..., n)
        The bars' angles (rad), rates (rad/s) and angular accelerations (rad/s^2).
    gravity : array_like, shape (..., 2)
        The acceleration of gravity (m/s^2).
    lam : numpy.ndarray, shape (..., k)
        The loads' ramp factors.

    Returns
    -------
    numpy.ndarray, shape (..., n, 2)
        The reactions, global components (N).
    """
    e, n = directions(theta)
    a0 = root_accelerations(chain, theta, omega, alpha)
    a_centre = a0 + (chain.length / 2)[:, None] * (alpha[..., None] * n - (omega**2)[..., None] * e)
    gravity = np.asarray(gravity, dtype=float)[..., None, :]
    own = chain.mass[:, None] * (a_centre - gravity) - bar_loads(chain, lam)
    return np.einsum("bd,...di->...bi", chain.path, own)


def section_moments(chain: Chain, probes, theta, omega, alpha, gravity, lam) -> np.ndarray:
    """The bending moment M at x = p l of every bar for every probe p (module docstring).

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    probes : sequence of float
        x / l of the probe sections.
    theta, omega, alpha : numpy.ndarray, shape (..., n)
        The bars' angles (rad), rates (rad/s) and angular accelerations (rad/s^2).
    gravity : array_like, shape (..., 2)
        The acceleration of gravity (m/s^2).
    lam : numpy.ndarray, shape (..., k)
        The loads' ramp factors.

    Returns
    -------
    numpy.ndarray, shape (..., n, n_probes)
        The moments (N m), MODEL.md's sign.
    """
    e, _ = directions(theta)
    a0 = root_accelerations(chain, theta, omega, alpha)
    reactions = joint_reactions(chain, theta, omega, alpha, gravity, lam)
    f_tip = bar_loads(chain, lam, tip_only=True) - np.einsum("bc,...ci->...bi", chain.children, reactions)
    m_tip = (lam * chain.load_moment * chain.load_at_tip) @ chain.load_onto
    l, mu = chain.length[:, None], chain.mu[:, None]
    x = l * np.asarray(probes, dtype=float)[None, :]                             # (n, P)
    gravity = np.asarray(gravity, dtype=float)[..., None, :]
    return (mu * (l - x)**2 / 2 * _cross(e, a0 - gravity)[..., None]
            + mu * alpha[..., None] * (l**3 / 3 - x * l**2 / 2 + x**3 / 6)
            - (l - x) * _cross(e, f_tip)[..., None] - m_tip[..., None])


def columns(chain: Chain, probes, theta, omega, alpha, gravity, lam) -> dict:
    """Every column of ``column_names`` from the bars' angles, rates and accelerations.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    probes : sequence of float
        x / l of the probe sections.
    theta, omega, alpha : numpy.ndarray, shape (N, n)
        Angles, rates and angular accelerations at N instants.
    gravity : numpy.ndarray, shape (2,) or (N, 2)
        The acceleration of gravity (m/s^2); per instant in a static solve, which scales it.
    lam : numpy.ndarray, shape (N, k)
        The loads' factors.

    Returns
    -------
    dict of name -> numpy.ndarray of shape (N,)
        Every column, SI units.
    """
    moments = section_moments(chain, probes, theta, omega, alpha, gravity, lam)
    tips = tip_positions(chain, theta)
    zero = np.zeros(theta.shape[:-1])
    out = {}
    for b in range(chain.n):
        i = b + 1
        out[f"theta_{i}"], out[f"omega_{i}"] = theta[..., b].copy(), omega[..., b].copy()
        for k, p in enumerate(probes):
            tag = probe_tag(p)
            out[f"w_{tag}_{i}"] = zero.copy()
            out[f"M_{tag}_{i}"] = moments[..., b, k].copy()
            for f in ("bot", "top"):
                out[f"eps_p_{f}_{i}" if tag == "mid" else f"eps_p_{f}_{tag}_{i}"] = zero.copy()
        out[f"x_tip_{i}"], out[f"y_tip_{i}"] = tips[..., b, 0].copy(), tips[..., b, 1].copy()
    out["E_kin"] = kinetic_energy(chain, theta, omega)
    out["E_grav"] = gravity_potential(chain, theta, gravity)
    out["E_elastic"] = zero.copy()
    out["E_plastic"] = zero.copy()
    out["E_load"] = load_potential(chain, theta, lam)
    out["E_numerical"] = zero.copy()
    out["E_total"] = sum(out[k] for k in ENERGY_COLUMNS)
    return out
