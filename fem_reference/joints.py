"""DOF numbering from the joints, and the rigid initial state of the chain.

Every node carries (x, y, theta) with theta the absolute tangent angle. A hinge
child's root node reuses the parent's tip translation DOFs and keeps its own
rotation DOF; pins and clamps fix translations (and a clamp prescribes the
root rotation) by elimination.
"""
from __future__ import annotations

import numpy as np

from .api import Clamp, Hinge, Pin


def root_joints(system):
    """The joint that holds each beam's root.

    Parameters
    ----------
    system : System
        The system.

    Returns
    -------
    list of Pin, Hinge, Clamp or None
        Per beam index, its root's joint; None for a free root.

    Raises
    ------
    ValueError
        For a joint that names a beam the system lacks, a beam with two root joints, or a hinge
        whose parent is missing or the beam itself.
    TypeError
        For a joint that is none of the three kinds.
    """
    nb = len(system.beams)
    roots = [None] * nb
    for joint in system.joints:
        b = joint.child if isinstance(joint, Hinge) else joint.beam
        if not 0 <= b < nb:
            raise ValueError(f"joint {joint!r} refers to beam {b}, but there are {nb} beams")
        if roots[b] is not None:
            raise ValueError(f"beam {b} has two root joints: {roots[b]!r} and {joint!r}")
        if isinstance(joint, Hinge):
            if not 0 <= joint.parent < nb or joint.parent == b:
                raise ValueError(f"hinge {joint!r} has an invalid parent")
        elif not isinstance(joint, (Pin, Clamp)):
            raise TypeError(f"unknown joint type {type(joint).__name__}")
        roots[b] = joint
    return roots


def topological_order(roots):
    """Beams ordered so that every hinge parent comes before its child.

    Parameters
    ----------
    roots : list of Pin, Hinge, Clamp or None
        Each beam's root joint (`root_joints`).

    Returns
    -------
    list of int
        The beam indices in that order.

    Raises
    ------
    ValueError
        When hinges form a closed loop.
    """
    nb = len(roots)
    order, state = [], [0] * nb

    def visit(b):
        if state[b] == 2:
            return
        if state[b] == 1:
            raise ValueError("hinges form a loop; closed kinematic loops are not supported")
        state[b] = 1
        if isinstance(roots[b], Hinge):
            visit(roots[b].parent)
        state[b] = 2
        order.append(b)

    for b in range(nb):
        visit(b)
    return order


def number_dofs(system, n_elements):
    """The global DOF numbering of every node, from the joints.

    Parameters
    ----------
    system : System
        The system.
    n_elements : int
        Elements per beam.

    Returns
    -------
    node_dofs : list of ndarray, shape (n_nodes, 3)
        Per beam, each node's (x, y, theta) DOF indices; a hinge child's root shares its
        parent's tip translations.
    fixed : list of int
        The translation DOFs pins and clamps fix.
    prescribed : list of (int, Clamp)
        Each clamped root's rotation DOF and its clamp.
    ndof : int
        The number of DOFs.
    order : list of int
        The beams in the order numbered (parents first).
    roots : list
        Each beam's root joint (`root_joints`).
    """
    roots = root_joints(system)
    order = topological_order(roots)
    node_dofs = [None] * len(system.beams)
    ndof = 0
    fixed, prescribed = [], []
    for b in order:
        nn = n_elements + 1
        dofs = np.empty((nn, 3), dtype=np.int64)
        for k in range(nn):
            if k == 0 and isinstance(roots[b], Hinge):
                dofs[k, :2] = node_dofs[roots[b].parent][-1, :2]
            else:
                dofs[k, :2] = (ndof, ndof + 1)
                ndof += 2
            dofs[k, 2] = ndof
            ndof += 1
        node_dofs[b] = dofs
        j = roots[b]
        if isinstance(j, (Pin, Clamp)):
            fixed.extend(dofs[0, :2].tolist())
        if isinstance(j, Clamp):
            prescribed.append((int(dofs[0, 2]), j))
    return node_dofs, fixed, prescribed, ndof, order, roots


def rigid_initial_state(system, node_dofs, node_x, order, roots, ndof):
    """Straight beams at the initial absolute angles, with the velocities of the rigid chain.

    Parameters
    ----------
    system : System
        The system: its initial angles and angular velocities.
    node_dofs : list of ndarray, shape (n_nodes, 3)
        Each beam's node DOFs (`number_dofs`).
    node_x : list of ndarray, shape (n_nodes,)
        Each beam's nodes' material coordinates (m).
    order : list of int
        The beams, parents first.
    roots : list
        Each beam's root joint.
    ndof : int
        The number of DOFs.

    Returns
    -------
    q : ndarray, shape (ndof,)
        The node positions (m) and tangent angles (rad).
    v : ndarray, shape (ndof,)
        Their rates (m/s, rad/s).
    angles : ndarray, shape (n_beams,)
        The initial absolute angles (rad).

    Raises
    ------
    ValueError
        When the initial angles or velocities do not give one value per beam.
    """
    nb = len(system.beams)
    angles = np.zeros(nb) if system.initial_angles is None else np.asarray(system.initial_angles, float)
    omegas = np.zeros(nb) if system.initial_angular_velocities is None else \
        np.asarray(system.initial_angular_velocities, float)
    if angles.shape != (nb,) or omegas.shape != (nb,):
        raise ValueError("initial_angles and initial_angular_velocities need one value per beam")
    q = np.zeros(ndof)
    v = np.zeros(ndof)
    tip_pos, tip_vel = {}, {}
    for b in order:
        j = roots[b]
        if isinstance(j, Hinge):
            r0, v0 = tip_pos[j.parent], tip_vel[j.parent]
        elif isinstance(j, (Pin, Clamp)):
            r0, v0 = np.asarray(j.at, float), np.zeros(2)
        else:
            r0, v0 = np.zeros(2), np.zeros(2)
        t = np.array([np.cos(angles[b]), np.sin(angles[b])])
        n = np.array([-t[1], t[0]])
        for k, x in enumerate(node_x[b]):
            dofs = node_dofs[b][k]
            q[dofs[:2]] = r0 + x * t
            v[dofs[:2]] = v0 + omegas[b] * x * n
            q[dofs[2]] = angles[b]
            v[dofs[2]] = omegas[b]
        tip_pos[b] = r0 + node_x[b][-1] * t
        tip_vel[b] = v0 + omegas[b] * node_x[b][-1] * n
    return q, v, angles
