"""The paper's Lagrangian derivation (Eqs. 17-25), by automatic differentiation in CasADi SX.

The energies of Eq. 19 from the torso-rooted kinematics, differentiated into M, C qd and B: the
reference that cross-checks the recursion of :mod:`naoopt.dynamics.rnea` (see the Dynamics page).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .. import _spatial as sp
from ..kinematics import frame_pose, link_poses
from ..models import Robot
from .rnea import G, Gravity, up


def _vee(S: ca.SX) -> ca.SX:
    return 0.5 * ca.vertcat(S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1])


def body_states(
    robot: Robot, support: str | None, q: ca.SX, qd: ca.SX
) -> list[tuple[float, ca.SX, ca.SX, ca.SX, np.ndarray, ca.SX]]:
    """The state of each body with mass (or inertia), from the torso-rooted tree.

    Args:
        robot: The model.
        support: The frame the states are expressed in: a sole, or ``None`` for the torso's.
        q: Joint angles (rad), symbolic, shape (12,).
        qd: Joint velocities (rad/s), symbolic, shape (12,).

    Returns:
        Per body: (mass (kg), CoM position (m), CoM velocity (m/s), angular velocity
            ``vee(dR/dt R^T)`` (rad/s, Eq. 22 summed), inertia about the CoM in body axes (kg m^2),
            rotation of the body in the support frame), all in the support frame.
    """
    tree = robot.tree("torso")
    poses = link_poses(tree, q)
    base = ca.SX.eye(4) if support is None else sp_inverse(frame_pose(tree, poses, support))
    out = []
    for link, T in zip(tree.links, poses):
        b = link.inertia
        if not (b.mass > 0 or np.any(b.matrix)):
            continue
        W = base @ T
        R = W[:3, :3]
        c = W[:3, :3] @ ca.SX(b.com) + W[:3, 3]
        v = ca.jtimes(c, q, qd)
        Rdot = ca.jtimes(R, q, qd)
        out.append((b.mass, c, v, _vee(Rdot @ R.T), b.matrix, R))
    return out


def sp_inverse(T: ca.SX) -> ca.SX:
    """Inverse of a symbolic rigid transform.

    Args:
        T: Homogeneous transform (SX), shape (4, 4).

    Returns:
        ``T^-1`` (SX), shape (4, 4).
    """
    R, p = T[:3, :3], T[:3, 3]
    return sp.homogeneous(R.T, -R.T @ p)


def energies(robot: Robot, support: str | None, q: ca.SX, qd: ca.SX, gravity: Gravity = G) -> tuple[ca.SX, ca.SX]:
    """Kinetic and potential energy (J) of all bodies, Eq. 19, and of the motors' rotors.

    Args:
        robot: The model.
        support: A sole, or ``None`` (the torso fixed): the frame the energies are measured in.
        q: Joint angles (rad), symbolic, shape (12,).
        qd: Joint velocities (rad/s), symbolic, shape (12,).
        gravity: Magnitude (m/s^2) along the support frame's -z, or the gravity vector in it.

    Returns:
        T (the links' and the rotors' ``0.5 armature qd^2``, each rotor spinning with its joint)
            and V (``sum m g . c``), SX scalars (J).
    """
    T, V = 0.5 * ca.dot(ca.DM(robot.armature) * qd, qd), ca.SX(0)
    g_up = up(gravity)
    for m, c, v, w, I, R in body_states(robot, support, q, qd):
        T += 0.5 * m * ca.dot(v, v) + 0.5 * ca.dot(w, R @ ca.SX(I) @ R.T @ w)
        V += m * ca.dot(g_up, c)
    return T, V


def terms(robot: Robot, support: str | None, gravity: Gravity = G) -> tuple[ca.SX, ...]:
    """The terms of Eq. 25 from the Lagrangian, by AD.

    ``M = d^2 T / d qd^2``, ``C qd = d/dq (dT/dqd) qd - dT/dq``, ``B = dV/dq``.

    Args:
        robot: The model.
        support: A sole, or ``None`` (the torso fixed).
        gravity: Magnitude (m/s^2) along the support frame's -z, or the gravity vector in it.

    Returns:
        The symbols ``q``, ``qd``, ``qdd`` (12 each) and the SX expressions M (12 x 12), C qd, B
            and ``tau = M qdd + C qd + B`` (12 each).
    """
    q, qd, qdd = ca.SX.sym("q", 12), ca.SX.sym("qd", 12), ca.SX.sym("qdd", 12)
    T, V = energies(robot, support, q, qd, gravity)
    dT_dqd = ca.gradient(T, qd)
    M = ca.jacobian(dT_dqd, qd)
    Cqd = ca.jtimes(dT_dqd, q, qd) - ca.gradient(T, q)
    B = ca.gradient(V, q)
    return q, qd, qdd, M, Cqd, B, M @ qdd + Cqd + B
