"""A system's topology and inertia as arrays: what the equations read.

Bar b's first end sits at r0_b (a pin's or a clamp's point, or its parent's tip), its
points at r0_b + s e_b for s in [0, l_b], with e_b = (cos theta_b, sin theta_b) and
n_b = (-sin theta_b, cos theta_b). A bar's tip is the sum over the path from its tree's
root, r0 + sum_a l_a e_a over a in ``path[:, b]`` (its ancestors and itself), so all
positions, velocities and accelerations are sums over these paths.

Per bar, with m = mu l and D the mass of its descendants (the bars hinged beyond its tip):

    S = m l / 2           first moment about the first end
    J = m l^2 / 3         moment of inertia about the first end
    K = S + l D           the mass moment gravity acts on through theta_b

and the kinetic energy is 1/2 sum_ac C_ac cos(theta_a - theta_c) theta_a' theta_c' with
C_aa = J_a + l_a^2 D_a, C_ac = l_a K_c when a is an ancestor of c (and symmetric), and 0
between bars neither of which is the other's ancestor.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .system import Clamp, Hinge, Pin, System


@dataclass(frozen=True)
class Chain:
    """The arrays of a system (bars indexed as in ``System.beams``).

    Parameters
    ----------
    length, mu, mass : numpy.ndarray, shape (n,)
        Each bar's length l (m), mass per length mu (kg/m) and mass m = mu l (kg).
    S, J, K, D : numpy.ndarray, shape (n,)
        Each bar's first moment m l / 2 (kg m) and moment of inertia m l^2 / 3 (kg m^2) about
        its first end, the mass moment K = S + l D gravity acts on (kg m), and the mass D of
        its descendants (kg) (module docstring).
    C : numpy.ndarray, shape (n, n)
        The kinetic energy's coefficients (module docstring).
    parent : numpy.ndarray of int, shape (n,)
        The parent of a hinged bar, -1 for a pinned or clamped one.
    ancestors : numpy.ndarray, shape (n, n)
        ancestors[a, b] = 1 when bar a lies strictly between bar b and the ground.
    path : numpy.ndarray, shape (n, n)
        ancestors plus the identity: the bars whose angles move bar b's tip.
    children : numpy.ndarray, shape (n, n)
        children[a, c] = 1 when c is hinged to a's tip.
    base : numpy.ndarray, shape (n, 2)
        The fixed point of the pin or clamp at the root of bar b's tree.
    free, clamped : numpy.ndarray of int
        The bars whose angle is a coordinate (in the order of the coordinates) and the
        clamped ones.
    rotations : tuple
        The rotation history of each bar in ``clamped``.
    load_beam, load_at_tip : numpy.ndarray, shape (k,)
        Each load's bar, and whether it acts at the tip (else at the first end).
    load_force : numpy.ndarray, shape (k, 2)
        Each load's force, global components (N).
    load_moment, load_ramp : numpy.ndarray, shape (k,)
        Each load's moment (N m) and ramp time (s).
    load_onto : numpy.ndarray, shape (k, n)
        load_onto[k, b] = 1 for load k's bar b.
    load_lever : numpy.ndarray, shape (k, n)
        l_a where bar a's angle moves load k's point (its bar's path for a tip load, the
        bar's ancestors for a root load), else 0.
    gravity : numpy.ndarray, shape (2,)
        The acceleration of gravity, global components (m/s^2).
    """
    length: np.ndarray
    mu: np.ndarray
    mass: np.ndarray
    S: np.ndarray
    J: np.ndarray
    K: np.ndarray
    D: np.ndarray
    C: np.ndarray
    parent: np.ndarray
    ancestors: np.ndarray
    path: np.ndarray
    children: np.ndarray
    base: np.ndarray
    free: np.ndarray
    clamped: np.ndarray
    rotations: tuple
    load_beam: np.ndarray
    load_at_tip: np.ndarray
    load_force: np.ndarray
    load_moment: np.ndarray
    load_ramp: np.ndarray
    load_onto: np.ndarray
    load_lever: np.ndarray
    gravity: np.ndarray

    @property
    def n(self) -> int:
        """The number of bars."""
        return len(self.length)


def root_joints(system: System) -> list:
    """The joint holding each bar's first end; exactly one per bar.

    Parameters
    ----------
    system : System
        The system.

    Returns
    -------
    list of Pin, Hinge or Clamp
        Per bar, the joint holding its first end.

    Raises
    ------
    ValueError
        For a joint that is none of the three, one that names a bar the system lacks, a bar
        held by two joints or by none.
    """
    nb = len(system.beams)
    held: list = [None] * nb
    for joint in system.joints:
        if not isinstance(joint, (Pin, Hinge, Clamp)):
            raise ValueError(f"{joint!r} is not a Pin, Hinge or Clamp")
        b = joint.child if isinstance(joint, Hinge) else joint.beam
        if not 0 <= b < nb:
            raise ValueError(f"{joint!r} refers to bar {b}; the system has bars 0..{nb - 1}")
        if isinstance(joint, Hinge) and not 0 <= joint.parent < nb:
            raise ValueError(f"{joint!r} refers to parent bar {joint.parent}; the system has bars 0..{nb - 1}")
        if held[b] is not None:
            raise ValueError(f"bar {b}'s first end is held by two joints: {held[b]!r} and {joint!r}")
        held[b] = joint
    for b, joint in enumerate(held):
        if joint is None:
            raise ValueError(f"bar {b} has no joint holding its first end")
    return held


def _ancestry(parent: list[int]) -> np.ndarray:
    """ancestors[a, b] = 1 when a is on the way from b to the ground; ValueError on a closed loop."""
    nb = len(parent)
    anc = np.zeros((nb, nb))
    for b in range(nb):
        a, seen = parent[b], 0
        while a >= 0:
            if a == b or seen > nb:
                raise ValueError(f"the hinges through bar {b} form a closed loop; only open chains and trees are "
                                 "supported")
            anc[a, b] = 1.0
            a, seen = parent[a], seen + 1
    return anc


def build_chain(system: System) -> Chain:
    """The arrays of ``system`` (see ``Chain``).

    Parameters
    ----------
    system : System
        The system.

    Returns
    -------
    Chain
        Its topology, inertia, loads and gravity as arrays.

    Raises
    ------
    ValueError
        For a system without bars, joints that do not hold each bar once (`root_joints`), hinges
        that form a closed loop, a bar without a finite positive size and density, or a load on
        a bar the system lacks.
    """
    nb = len(system.beams)
    if nb == 0:
        raise ValueError("a system needs at least one bar")
    joints = root_joints(system)
    parent = [j.parent if isinstance(j, Hinge) else -1 for j in joints]
    anc = _ancestry(parent)
    path = anc + np.eye(nb)
    children = np.zeros((nb, nb))
    for c, p in enumerate(parent):
        if p >= 0:
            children[p, c] = 1.0
    length = np.array([float(bm.length) for bm in system.beams])
    mu = np.array([float(bm.mass_per_length) for bm in system.beams])
    if np.any(~np.isfinite(length)) or np.any(length <= 0) or np.any(~np.isfinite(mu)) or np.any(mu <= 0):
        raise ValueError("every bar needs a finite positive length, width, height and density")
    mass = mu * length
    S, J = mass * length / 2.0, mass * length**2 / 3.0
    D = anc @ mass                                        # the mass hinged beyond each bar's tip
    K = S + length * D
    coupling = length[:, None] * anc * K[None, :]         # [a, c]: l_a K_c where a is an ancestor of c
    C = np.diag(J + length**2 * D) + coupling + coupling.T
    base = np.zeros((nb, 2))
    for b in range(nb):
        r = b
        while parent[r] >= 0:
            r = parent[r]
        base[b] = joints[r].at
    free = np.array([b for b in range(nb) if not isinstance(joints[b], Clamp)], dtype=int)
    clamped = np.array([b for b in range(nb) if isinstance(joints[b], Clamp)], dtype=int)
    loads = system.loads
    for ld in loads:
        if not 0 <= ld.beam < nb:
            raise ValueError(f"{ld!r} acts on bar {ld.beam}; the system has bars 0..{nb - 1}")
    at_tip = np.array([ld.end == "tip" for ld in loads], dtype=bool)
    lever = np.array([length * (path[:, ld.beam] if ld.end == "tip" else anc[:, ld.beam]) for ld in loads])
    return Chain(
        length=length, mu=mu, mass=mass, S=S, J=J, K=K, D=D, C=C, parent=np.array(parent, dtype=int),
        ancestors=anc, path=path, children=children, base=base, free=free, clamped=clamped,
        rotations=tuple(joints[b].rotation for b in clamped),
        load_beam=np.array([ld.beam for ld in loads], dtype=int), load_at_tip=at_tip,
        load_force=np.array([ld.force for ld in loads], dtype=float).reshape(len(loads), 2),
        load_moment=np.array([ld.moment for ld in loads], dtype=float),
        load_ramp=np.array([ld.ramp_time for ld in loads], dtype=float),
        load_onto=np.eye(nb)[[ld.beam for ld in loads]].reshape(len(loads), nb),
        load_lever=lever.reshape(len(loads), nb), gravity=np.asarray(system.gravity, dtype=float))
