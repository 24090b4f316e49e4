"""Static equilibrium of rigid bars under gravity and dead end loads.

At rest the equations reduce to Q(theta) = 0, and each free angle's row holds only its own
angle (gravity is uniform and the loads keep their global direction):

    Q_a = G_a . n_a + m_a = |G_a| sin(phi_a - theta_a) + m_a,
    G_a = K_a g + sum_k l_a [a moves load k's point] F_k,   m_a = the moments of the loads on bar a,

phi_a the direction of G_a. Bar a has an equilibrium when |m_a| <= |G_a|; the stable one
(the potential's minimum, G_a . e_a >= 0) is theta_a = phi_a + asin(m_a / |G_a|), taken
here within pi of the bar's initial angle. With G_a = 0 and m_a = 0 every angle is an
equilibrium and the initial one is kept.
"""
from __future__ import annotations

import numpy as np

from .chain import Chain


class NoEquilibrium(ValueError):
    """A free bar's loads and weight have no static equilibrium.

    The message names the bar, the moment of its loads and the moment its weight and the
    forces on its path can balance.
    """


def equilibrium_angles(chain: Chain, q0) -> np.ndarray:
    """The stable equilibrium of every free angle under the full gravity and loads.

    Parameters
    ----------
    chain : Chain
        The system's arrays.
    q0 : numpy.ndarray, shape (n_free,)
        The initial free angles (rad): each answer is the equilibrium branch nearest to them.

    Returns
    -------
    numpy.ndarray, shape (n_free,)
        The equilibrium angles (rad), each within pi of its initial angle; an angle nothing
        acts on keeps its initial value.

    Raises
    ------
    NoEquilibrium
        When a free bar's moment exceeds what its weight and forces can balance.
    """
    free = chain.free
    G = chain.K[:, None] * chain.gravity[None, :]
    if len(chain.load_beam):
        G = G + np.einsum("ka,ki->ai", chain.load_lever, chain.load_force)
    moment = chain.load_moment @ chain.load_onto if len(chain.load_beam) else np.zeros(chain.n)
    q = np.array(q0, dtype=float)
    for k, a in enumerate(free):
        size = float(np.hypot(*G[a]))
        scale = size + abs(moment[a])
        if scale == 0.0:
            continue                                 # nothing acts on this angle: any angle is at rest
        if abs(moment[a]) > size * (1.0 + 1e-12):
            raise NoEquilibrium(
                f"bar {a} has no static equilibrium: the moment {moment[a]:.6g} N m of the loads on it exceeds the "
                f"{size:.6g} N m that its weight and the forces on its path can balance at any angle")
        phi = float(np.arctan2(G[a, 1], G[a, 0]))
        theta = phi + float(np.arcsin(np.clip(moment[a] / size, -1.0, 1.0)))
        q[k] = theta + 2.0 * np.pi * np.round((q[k] - theta) / (2.0 * np.pi))
    return q
