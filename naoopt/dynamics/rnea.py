"""Recursive Newton-Euler inverse dynamics of a rooted tree in CasADi SX: the O(n) formulation.

Each link's velocities and accelerations are propagated from the root outwards in the link's
own frame, the body wrenches are accumulated inwards, and a joint's torque is the moment
across it about its axis. Gravity enters as an upward acceleration of the root. The wrench
left at the root is what the ground must supply: the ZMP follows from it.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .. import _spatial as sp
from ..models import Tree

#: Standard gravity (m/s^2).
G = 9.81

Gravity = float | tuple[float, float, float]


def up(gravity: Gravity) -> ca.SX:
    """The root's upward acceleration that stands for gravity.

    Args:
        gravity: A magnitude g (m/s^2) along the root's -z, or a gravity vector in the root frame
            (a slope: a tuple of 3 numbers, or a symbolic 3-vector: the optimiser's per-model
            kernel takes it as an input).

    Returns:
        (0, 0, g) for a magnitude, else minus the gravity vector (SX, m/s^2, shape (3,)).
    """
    if isinstance(gravity, ca.SX):
        return -gravity
    if isinstance(gravity, tuple):
        return -ca.SX(list(gravity))
    return ca.SX([0.0, 0.0, gravity])


def _rotation(link: object, q: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Rotation (child in parent) and translation of a link's frame at angle q."""
    R = ca.SX(link.placement[:3, :3])  # type: ignore[attr-defined]
    if link.axis is not None:  # type: ignore[attr-defined]
        R = R @ sp.axis_rotation(link.axis, q[link.q_index])  # type: ignore[attr-defined]
    return R, ca.SX(link.placement[:3, 3])  # type: ignore[attr-defined]


def rnea(tree: Tree, q: ca.SX, qd: ca.SX, qdd: ca.SX, gravity: Gravity = G) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Joint torques and the root wrench for the motion (q, qd, qdd).

    Args:
        tree: The rooted tree (its root frame is the world: z up, gravity along -z).
        q: Joint angles (rad), symbolic, shape (12,).
        qd: Joint velocities (rad/s), symbolic, shape (12,).
        qdd: Joint accelerations (rad/s^2), symbolic, shape (12,).
        gravity: Magnitude of gravity (m/s^2) along the root's -z, 0 for none, or the gravity
            vector in the root frame (3 numbers: a sole on a slope).

    Returns:
        ``tau`` (12, N m, in the joint order of ``q``), and the wrench the root must apply to
            the tree: force ``f0`` (3, N) and moment ``n0`` about the root origin (3, N m), both in
            the root frame (Eq. 25's T, and the ground reaction in single support).
    """
    n = len(tree.links)
    Rs, ps, w, dw, a = [], [], [], [], []
    for link in tree.links:
        if link.parent < 0:
            R, p = ca.SX.eye(3), ca.SX.zeros(3)
            wk, dwk, ak = ca.SX.zeros(3), ca.SX.zeros(3), up(gravity)
        else:
            R, p = _rotation(link, q)
            wp, dwp, ap = w[link.parent], dw[link.parent], a[link.parent]
            ak = R.T @ (ap + ca.cross(dwp, p) + ca.cross(wp, ca.cross(wp, p)))
            wk, dwk = R.T @ wp, R.T @ dwp
            if link.axis is not None:
                s = ca.SX(link.axis)
                dwk = dwk + ca.cross(wk, s * qd[link.q_index]) + s * qdd[link.q_index]
                wk = wk + s * qd[link.q_index]
        Rs.append(R)
        ps.append(p)
        w.append(wk)
        dw.append(dwk)
        a.append(ak)
    f = [ca.SX.zeros(3) for _ in range(n)]
    m_ = [ca.SX.zeros(3) for _ in range(n)]
    tau = [ca.SX(0)] * 12
    for k in range(n - 1, -1, -1):
        link = tree.links[k]
        b = link.inertia
        if b.mass > 0 or np.any(b.matrix):
            c, I = ca.SX(b.com), ca.SX(b.matrix)
            F = b.mass * (a[k] + ca.cross(dw[k], c) + ca.cross(w[k], ca.cross(w[k], c)))
            f[k] = f[k] + F
            m_[k] = m_[k] + I @ dw[k] + ca.cross(w[k], I @ w[k]) + ca.cross(c, F)
        if link.axis is not None:
            tau[link.q_index] = ca.dot(ca.SX(link.axis), m_[k])
        if link.parent >= 0:
            fp = Rs[k] @ f[k]
            f[link.parent] = f[link.parent] + fp
            m_[link.parent] = m_[link.parent] + Rs[k] @ m_[k] + ca.cross(ps[k], fp)
    return ca.vertcat(*tau), f[0], m_[0]


def poses(tree: Tree, q: ca.SX) -> list[tuple[ca.SX, ca.SX]]:
    """Each link's frame in the root frame.

    Args:
        tree: The rooted tree.
        q: Joint angles (rad), symbolic, shape (12,).

    Returns:
        Per link, in link order: (rotation (3x3), origin (3, m)), SX.
    """
    out: list[tuple[ca.SX, ca.SX]] = []
    for link in tree.links:
        if link.parent < 0:
            out.append((ca.SX.eye(3), ca.SX.zeros(3)))
        else:
            Rl, pl = _rotation(link, q)
            Rp, pp = out[link.parent]
            out.append((Rp @ Rl, pp + Rp @ pl))
    return out


def bodies(tree: Tree, q: ca.SX) -> list[tuple[float, ca.SX, ca.SX, np.ndarray]]:
    """The links with mass (or inertia), in the root frame.

    Args:
        tree: The rooted tree.
        q: Joint angles (rad), symbolic, shape (12,).

    Returns:
        Per such link: (mass (kg), CoM position (3, m), rotation (3x3), inertia about the CoM in
            the link's axes (3x3, kg m^2)).
    """
    out = []
    for link, (R, p) in zip(tree.links, poses(tree, q), strict=True):
        b = link.inertia
        if b.mass > 0 or np.any(b.matrix):
            out.append((b.mass, p + R @ ca.SX(b.com), R, b.matrix))
    return out


def _skew(v: ca.SX) -> ca.SX:
    return ca.vertcat(ca.horzcat(0, -v[2], v[1]), ca.horzcat(v[2], 0, -v[0]), ca.horzcat(-v[1], v[0], 0))


def crba(tree: Tree, q: ca.SX) -> ca.SX:
    """Joint-space inertia matrix by the composite rigid body algorithm (12 x 12, kg m^2).

    Each link's composite body (itself and everything beyond it) is accumulated inwards as a
    mass m, first moment h = m c and inertia about the link origin I_o; column i of M is the
    moment about each ancestor's axis of the force ``I^c_i S_i`` that joint i's unit
    acceleration demands (Featherstone's CRBA, with 3x3 rotations instead of 6x6 transforms).
    Without the armature: :func:`naoopt.dynamics.mass_matrix` adds it.

    Args:
        tree: The rooted tree.
        q: Joint angles (rad), symbolic, shape (12,).

    Returns:
        M (SX), shape (12, 12), in the joint order of ``q``.
    """
    n = len(tree.links)
    R, p = [], []
    for link in tree.links:
        Rk, pk = (ca.SX.eye(3), ca.SX.zeros(3)) if link.parent < 0 else _rotation(link, q)
        R.append(Rk)
        p.append(pk)
    m = [float(link.inertia.mass) for link in tree.links]
    h: list[ca.SX] = []
    Io: list[ca.SX] = []
    for link in tree.links:
        b = link.inertia
        c = np.array(b.com)
        h.append(ca.SX(b.mass * c))
        Io.append(ca.SX(b.matrix + b.mass * (c @ c * np.eye(3) - np.outer(c, c))))
    for k in range(n - 1, 0, -1):  # composite bodies, expressed in the parent's frame and added
        par = tree.links[k].parent
        Rh = R[k] @ h[k]
        Sp, Sh = _skew(p[k]), _skew(Rh)
        Io[par] = Io[par] + R[k] @ Io[k] @ R[k].T - m[k] * (Sp @ Sp) - Sp @ Sh - Sh @ Sp
        h[par] = h[par] + Rh + m[k] * p[k]
        m[par] += m[k]
    M = [[ca.SX(0)] * 12 for _ in range(12)]
    for k, link in enumerate(tree.links):
        if link.axis is None:
            continue
        a = ca.SX(link.axis)
        f, nm = ca.cross(a, h[k]), Io[k] @ a
        i = link.q_index
        M[i][i] = ca.dot(a, nm)
        j = k
        while tree.links[j].parent >= 0:
            f = R[j] @ f
            nm = R[j] @ nm + ca.cross(p[j], f)
            j = tree.links[j].parent
            anc = tree.links[j]
            if anc.axis is not None:
                M[i][anc.q_index] = M[anc.q_index][i] = ca.dot(ca.SX(anc.axis), nm)
    return ca.vertcat(*[ca.horzcat(*row) for row in M])
