"""The equations of motion of rigid bars in absolute angles (chain.py names the arrays).

With theta the angles of all bars, the Lagrange equations of
T = 1/2 theta'^T M(theta) theta' and the potential of gravity and the end loads are

    M(theta) theta'' = Q(theta, t) - h(theta, theta'),
    M_ac = C_ac cos(theta_a - theta_c),   h_a = sum_c C_ac sin(theta_a - theta_c) theta_c'^2,
    Q_a  = K_a (g . n_a) + sum_k lambda_k (l_a [a moves load k's point] F_k . n_a + [k on bar a] M_k),

lambda_k the ramp of load k. The free angles' rows are solved with the clamped angles'
accelerations prescribed (their columns move to the right-hand side); a clamped bar's
own row is its clamp's reaction moment, not an equation.

Every function broadcasts over leading axes: ``theta`` of shape (..., n) gives results
with the same leading shape, so that the outputs of a whole run are computed at once.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dposv

from .chain import Chain


def load_factors(chain: Chain, t) -> np.ndarray:
    """The loads' ramps lambda_k(t) in [0, 1].

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    t : float or numpy.ndarray, shape (...)
        Times (s).

    Returns
    -------
    numpy.ndarray, shape (..., k)
        t / ramp_time clipped to [0, 1] per load; 1 for a load without a ramp.
    """
    t = np.asarray(t, dtype=float)[..., None]
    ramp = chain.load_ramp
    ramping = ramp > 0.0
    return np.where(ramping, np.clip(t / np.where(ramping, ramp, 1.0), 0.0, 1.0), 1.0)


def all_angles(chain: Chain, t, q, qd):
    """Every bar's angle and rate, and the clamped bars' prescribed accelerations.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    t : float or numpy.ndarray, shape (...)
        Times (s), for the clamps' rotation histories.
    q, qd : numpy.ndarray, shape (..., n_free)
        The free angles (rad) and their rates (rad/s), in the order of ``chain.free``.

    Returns
    -------
    theta, omega : numpy.ndarray, shape (..., n)
        Every bar's absolute angle (rad) and rate (rad/s).
    alpha_clamped : numpy.ndarray, shape (..., n_clamped)
        The clamped bars' prescribed angular accelerations (rad/s^2), in the order of ``chain.clamped``.
    """
    q = np.asarray(q, dtype=float)
    shape = np.broadcast_shapes(q.shape[:-1], np.shape(t))
    theta = np.empty(shape + (chain.n,))
    omega = np.empty(shape + (chain.n,))
    alpha = np.empty(shape + (len(chain.clamped),))
    theta[..., chain.free] = q
    omega[..., chain.free] = qd
    for k, (b, rotation) in enumerate(zip(chain.clamped, chain.rotations)):
        theta[..., b], omega[..., b], alpha[..., k] = rotation(t)
    return theta, omega, alpha


def directions(theta):
    """The unit vectors along and across every bar: e = (cos, sin) and n = (-sin, cos).

    Parameters
    ----------
    theta : numpy.ndarray, shape (..., n)
        The bars' angles (rad).

    Returns
    -------
    e, n : numpy.ndarray, shape (..., n, 2)
        Along each bar, and turned +90 degrees from it.
    """
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c, s], axis=-1), np.stack([-s, c], axis=-1)


def mass_matrix(chain: Chain, theta) -> np.ndarray:
    """The mass matrix M(theta) over all bars: M_ac = C_ac cos(theta_a - theta_c).

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta : numpy.ndarray, shape (..., n)
        The bars' angles (rad).

    Returns
    -------
    numpy.ndarray, shape (..., n, n)
        M (kg m^2).
    """
    return chain.C * np.cos(theta[..., :, None] - theta[..., None, :])


def velocity_forces(chain: Chain, theta, omega) -> np.ndarray:
    """The centripetal part of the equations, h_a = sum_c C_ac sin(theta_a - theta_c) theta_c'^2.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta, omega : numpy.ndarray, shape (..., n)
        The bars' angles (rad) and rates (rad/s).

    Returns
    -------
    numpy.ndarray, shape (..., n)
        h (N m).
    """
    return np.matmul(chain.C * np.sin(theta[..., :, None] - theta[..., None, :]), (omega * omega)[..., None])[..., 0]


def generalized_forces(chain: Chain, theta, gravity, lam) -> np.ndarray:
    """The generalised forces Q of gravity and the end loads on every bar's angle.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta : numpy.ndarray, shape (..., n)
        The bars' angles (rad).
    gravity : array_like, shape (..., 2)
        The acceleration of gravity, global components (m/s^2).
    lam : numpy.ndarray, shape (..., k)
        The loads' ramp factors (`load_factors`).

    Returns
    -------
    numpy.ndarray, shape (..., n)
        Q (N m).
    """
    c, s = np.cos(theta), np.sin(theta)
    gravity = np.asarray(gravity, dtype=float)
    Q = chain.K * (-gravity[..., 0, None] * s + gravity[..., 1, None] * c)
    if len(chain.load_beam):
        force = lam[..., :, None] * chain.load_force                        # (..., k, 2)
        along_n = -force[..., 0, None] * s[..., None, :] + force[..., 1, None] * c[..., None, :]   # F_k . n_a
        Q = Q + np.einsum("...ka,ka->...a", along_n, chain.load_lever)
        Q = Q + (lam * chain.load_moment) @ chain.load_onto
    return Q


def angular_accelerations(chain: Chain, theta, omega, alpha_clamped, gravity, lam) -> np.ndarray:
    """The angular accelerations of every bar: the free rows solved, the clamped ones as prescribed.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta, omega : numpy.ndarray, shape (..., n)
        The bars' angles (rad) and rates (rad/s).
    alpha_clamped : numpy.ndarray, shape (..., n_clamped)
        The clamped bars' prescribed accelerations (rad/s^2).
    gravity : array_like, shape (..., 2)
        The acceleration of gravity (m/s^2).
    lam : numpy.ndarray, shape (..., k)
        The loads' ramp factors.

    Returns
    -------
    numpy.ndarray, shape (..., n)
        theta'' (rad/s^2).
    """
    free, clamped = chain.free, chain.clamped
    M = mass_matrix(chain, theta)
    rhs = generalized_forces(chain, theta, gravity, lam) - velocity_forces(chain, theta, omega)
    alpha = np.empty(theta.shape)
    alpha[..., clamped] = alpha_clamped
    if len(free):
        rhs_free = rhs[..., free]
        if len(clamped):
            rhs_free = rhs_free - np.einsum("...fc,...c->...f", M[..., free[:, None], clamped[None, :]],
                                            alpha_clamped)
        M_free = M[..., free[:, None], free[None, :]]
        alpha[..., free] = np.linalg.solve(M_free, rhs_free[..., None])[..., 0]
    return alpha


def solve_positive_definite(M, b) -> np.ndarray:
    """The solution x of M x = b for one small symmetric positive definite M, by LAPACK's Cholesky (dposv).

    numpy.linalg.solve spends about 14 us on a 2 x 2 system in its checks and dispatch, dposv
    about 2 us: the difference is most of an evaluation of the right-hand side.

    Parameters
    ----------
    M : numpy.ndarray, shape (m, m)
        The matrix.
    b : numpy.ndarray, shape (m,)
        The right-hand side.

    Returns
    -------
    numpy.ndarray, shape (m,)
        x.

    Raises
    ------
    numpy.linalg.LinAlgError
        When M is not positive definite.
    """
    _, x, info = dposv(M, b)
    if info != 0:                                       # not positive definite: no rigid bar's mass matrix
        raise np.linalg.LinAlgError(f"the mass matrix is not positive definite (dposv info {info})")
    return x


def state_derivative(chain: Chain):
    """The right-hand side f(t, y) of y = [free angles, their rates] for scipy's integrators.

    The equations of ``angular_accelerations`` written out for one state, each product once
    (a 2-bar evaluation is a dozen small numpy operations and a Cholesky solve): no clamps
    means the free angles are all the angles, loads without a ramp have a constant factor,
    gravity's share of Q is K g.n with K g formed beforehand.

    Parameters
    ----------
    chain : Chain
        The system's arrays.

    Returns
    -------
    callable
        ``f(t, y) -> y'``, y = [free angles (rad), their rates (rad/s)], y' = [rates, angular
        accelerations (rad/s^2)].
    """
    nf = len(chain.free)
    free, clamped = chain.free, chain.clamped
    all_free = len(clamped) == 0
    loaded = len(chain.load_beam) > 0
    ramped = bool(np.any(chain.load_ramp > 0.0))
    full_loads = np.ones(len(chain.load_beam))
    free_free, free_clamped = np.ix_(free, free), np.ix_(free, clamped)
    C = chain.C
    Kgx, Kgy = chain.K * chain.gravity[0], chain.K * chain.gravity[1]
    lateral = chain.gravity[0] != 0.0

    def f(t, y):
        if all_free:
            theta, omega = y[:nf], y[nf:]
        else:
            theta, omega, alpha_clamped = all_angles(chain, t, y[:nf], y[nf:])
        c, s = np.cos(theta), np.sin(theta)
        difference = np.subtract.outer(theta, theta)
        M = C * np.cos(difference)
        rhs = Kgy * c - (C * np.sin(difference)) @ (omega * omega)
        if lateral:
            rhs -= Kgx * s
        if loaded:
            rhs += generalized_forces(chain, theta, (0.0, 0.0), load_factors(chain, t) if ramped else full_loads)
        if all_free:
            alpha = solve_positive_definite(M, rhs)
        else:
            alpha = solve_positive_definite(M[free_free], rhs[free] - M[free_clamped] @ alpha_clamped)
        return np.concatenate((y[nf:], alpha))

    return f


def root_accelerations(chain: Chain, theta, omega, alpha) -> np.ndarray:
    """The acceleration of every bar's first end, shape (..., n, 2).

    A bar's tip moves with sum over its path of l_a (theta_a'' n_a - theta_a'^2 e_a); a bar's
    first end moves with its ancestors' share of that sum (a pin or clamp point: zero).

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta, omega, alpha : numpy.ndarray, shape (..., n)
        The bars' angles (rad), rates (rad/s) and accelerations (rad/s^2).

    Returns
    -------
    numpy.ndarray, shape (..., n, 2)
        The accelerations, global components (m/s^2).
    """
    e, n = directions(theta)
    own = chain.length[:, None] * (alpha[..., None] * n - (omega**2)[..., None] * e)
    return np.einsum("ab,...ai->...bi", chain.ancestors, own)


def tip_positions(chain: Chain, theta) -> np.ndarray:
    """The global position of every bar's tip.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta : numpy.ndarray, shape (..., n)
        The bars' angles (rad).

    Returns
    -------
    numpy.ndarray, shape (..., n, 2)
        The tips' coordinates (m).
    """
    e, _ = directions(theta)
    return chain.base + np.einsum("ab,...ai->...bi", chain.path, chain.length[:, None] * e)


def kinetic_energy(chain: Chain, theta, omega) -> np.ndarray:
    """The kinetic energy 1/2 theta'^T M theta'.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta, omega : numpy.ndarray, shape (..., n)
        The bars' angles (rad) and rates (rad/s).

    Returns
    -------
    numpy.ndarray, shape (...)
        The energy (J).
    """
    return 0.5 * np.einsum("...a,...ac,...c->...", omega, mass_matrix(chain, theta), omega)


def gravity_potential(chain: Chain, theta, gravity) -> np.ndarray:
    """The gravitational potential -sum_b m_b g . r_G,b, the datum at the global origin.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta : numpy.ndarray, shape (..., n)
        The bars' angles (rad).
    gravity : array_like, shape (2,)
        The acceleration of gravity (m/s^2).

    Returns
    -------
    numpy.ndarray, shape (...)
        The potential (J).
    """
    e, _ = directions(theta)
    gravity = np.asarray(gravity, dtype=float)
    return -(np.einsum("i,...i->...", chain.mass @ chain.base, gravity)
             + np.einsum("a,...ai,...i->...", chain.K, e, gravity))


def load_potential(chain: Chain, theta, lam) -> np.ndarray:
    """The end loads' potential at their present size, -sum_k lambda_k (F_k . r_k + M_k theta_bk).

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    theta : numpy.ndarray, shape (..., n)
        The bars' angles (rad).
    lam : numpy.ndarray, shape (..., k)
        The loads' ramp factors.

    Returns
    -------
    numpy.ndarray, shape (...)
        The potential (J); zero without loads.
    """
    if not len(chain.load_beam):
        return np.zeros(np.shape(theta)[:-1])
    e, _ = directions(theta)
    points = chain.base[chain.load_beam] + np.einsum("ka,...ai->...ki", chain.load_lever, e)   # (..., k, 2)
    work = np.einsum("...ki,ki->...k", points, chain.load_force) + chain.load_moment * theta[..., chain.load_beam]
    return -np.sum(lam * work, axis=-1)
