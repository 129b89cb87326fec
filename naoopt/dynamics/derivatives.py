"""Analytical partial derivatives of the inverse dynamics, in CasADi SX.

Carpentier & Mansard's algorithm (RSS 2018) written out for revolute joints, every spatial quantity
in the root (world) frame; the formulas are on the documentation's Dynamics page.
"""

from __future__ import annotations

import casadi as ca

from ..models import Tree
from .rnea import Gravity, _skew, poses
from .rnea import up as gravity_up

Vec = tuple[ca.SX, ca.SX]  # a spatial vector: (angular, linear), 3 x 1 each


def _mcross(x: Vec, y: Vec) -> Vec:
    """Motion cross product ``x x y`` (y a motion)."""
    return ca.cross(x[0], y[0]), ca.cross(x[0], y[1]) + ca.cross(x[1], y[0])


def _fcross(x: Vec, f: Vec) -> Vec:
    """Force cross product ``x x* f`` (f a force)."""
    return ca.cross(x[0], f[0]) + ca.cross(x[1], f[1]), ca.cross(x[0], f[1])


def _dot(x: Vec, y: Vec) -> ca.SX:
    return ca.dot(x[0], y[0]) + ca.dot(x[1], y[1])


def _add(x: Vec, y: Vec) -> Vec:
    return x[0] + y[0], x[1] + y[1]


def _scale(x: Vec, s: ca.SX) -> Vec:
    return x[0] * s, x[1] * s


class _Inertia:
    """A world-frame spatial inertia: mass m, first moment h = m c, inertia Io about the origin.

    With ``m = 0`` the same form holds a time derivative ``Ydot = v x* Y - Y v x`` (h -> hdot,
    Io -> Iodot), which is again a symmetric matrix of this structure.
    """

    def __init__(self, m: ca.SX | float, h: ca.SX, Io: ca.SX) -> None:
        self.m, self.h, self.Io = m, h, Io

    def __add__(self, other: _Inertia) -> _Inertia:
        return _Inertia(self.m + other.m, self.h + other.h, self.Io + other.Io)

    def __mul__(self, x: Vec) -> Vec:
        """The force ``Y x`` for a motion x: (Io w + h x v, m v - h x w)."""
        w, v = x
        return self.Io @ w + ca.cross(self.h, v), self.m * v - ca.cross(self.h, w)

    def rate(self, x: Vec) -> _Inertia:
        """``x x* Y - Y x x`` for the motion x = (w, u)."""
        w, u = x
        X = _skew(w) @ self.Io
        hu = self.h @ u.T
        Iodot = _sym(X + X.T - hu - hu.T + 2 * ca.dot(u, self.h) * ca.SX.eye(3))
        return _Inertia(0.0, ca.cross(w, self.h) + self.m * u, Iodot)


def _sym(A: ca.SX) -> ca.SX:
    """The symmetric matrix with A's upper triangle (so that only 6 entries are computed)."""
    return ca.vertcat(
        ca.horzcat(A[0, 0], A[0, 1], A[0, 2]),
        ca.horzcat(A[0, 1], A[1, 1], A[1, 2]),
        ca.horzcat(A[0, 2], A[1, 2], A[2, 2]),
    )


def _sandwich(R: ca.SX, I: object) -> ca.SX:
    """``R I R^T`` for a symmetric I, its 6 distinct entries only."""
    return _sym(R @ ca.SX(I) @ R.T)


def rnea_derivatives(tree: Tree, q: ca.SX, qd: ca.SX, qdd: ca.SX, gravity: Gravity) -> tuple[ca.SX, ca.SX, ca.SX]:
    """``d tau/d q``, ``d tau/d qd`` and ``d tau/d qdd = M`` of the inverse dynamics (12 x 12 each).

    Without the armature: :func:`naoopt.dynamics.inverse_derivatives` adds it to M.

    Args:
        tree: The rooted tree (its root frame is the world: z up, gravity along -z).
        q: Joint angles (rad), symbolic, shape (12,).
        qd: Joint velocities (rad/s), symbolic, shape (12,).
        qdd: Joint accelerations (rad/s^2), symbolic, shape (12,).
        gravity: Magnitude of gravity (m/s^2), or its vector in the root frame (see
            :func:`naoopt.dynamics.rnea.rnea`).

    Returns:
        The three 12 x 12 blocks, rows and columns in the joint order of ``q`` (N m/rad,
            N m s/rad, kg m^2).
    """
    n = len(tree.links)
    zero = ca.SX.zeros(3)
    v: list[Vec] = []
    a: list[Vec] = []
    S: dict[int, Vec] = {}
    psi: dict[int, Vec] = {}
    psib: dict[int, Vec] = {}
    Y: list[_Inertia] = []
    Yd: list[_Inertia] = []
    H: list[Vec] = []
    F: list[Vec] = []
    for k, (link, (Rk, pk)) in enumerate(zip(tree.links, poses(tree, q), strict=True)):
        if link.parent < 0:
            vk, ak = (zero, zero), (zero, gravity_up(gravity))
        else:
            vk, ak = v[link.parent], a[link.parent]
            if link.axis is not None:
                i = link.q_index
                w = Rk @ ca.SX(link.axis)
                Sk = (w, ca.cross(pk, w))
                psi[k] = _mcross(vk, Sk)
                psib[k] = _add(_mcross(ak, Sk), _mcross(vk, psi[k]))
                S[k] = Sk
                vk = _add(vk, _scale(Sk, qd[i]))
                ak = _add(_add(ak, _scale(Sk, qdd[i])), _scale(psi[k], qd[i]))
        v.append(vk)
        a.append(ak)
        b = link.inertia
        c = pk + Rk @ ca.SX(b.com)
        Ic = _sandwich(Rk, b.matrix)
        Yk = _Inertia(b.mass, b.mass * c, _sym(Ic + b.mass * (ca.dot(c, c) * ca.SX.eye(3) - c @ c.T)))
        hk = Yk * vk
        Y.append(Yk)
        Yd.append(Yk.rate(vk))
        H.append(hk)
        F.append(_add(Yk * ak, _fcross(vk, hk)))
    for k in range(n - 1, 0, -1):  # composite (subtree) quantities
        par = tree.links[k].parent
        Y[par], Yd[par] = Y[par] + Y[k], Yd[par] + Yd[k]
        H[par], F[par] = _add(H[par], H[k]), _add(F[par], F[k])

    def D(k: int, x: Vec) -> Vec:
        return _add(Yd[k] * x, _fcross(x, H[k]))

    ancestors: dict[int, list[int]] = {}
    for k, link in enumerate(tree.links):
        up = ancestors[link.parent] if link.parent >= 0 else []
        ancestors[k] = up + [k] if k in S else up
    dq = [[ca.SX(0)] * 12 for _ in range(12)]
    dqd = [[ca.SX(0)] * 12 for _ in range(12)]
    M = [[ca.SX(0)] * 12 for _ in range(12)]
    for k in S:
        i = tree.links[k].q_index
        u = Y[k] * S[k]  # S_k^T Y_k, as a vector
        wt = _add(Yd[k] * S[k], _scale(_fcross(S[k], H[k]), -1.0))  # S_k^T D_k
        P = _add(_add(Y[k] * psib[k], D(k, psi[k])), _fcross(S[k], F[k]))
        Q = _add(_scale(Y[k] * psi[k], 2.0), D(k, S[k]))
        for j_link in ancestors[k]:
            j = tree.links[j_link].q_index
            Sj = S[j_link]
            dq[i][j] = _dot(u, psib[j_link]) + _dot(wt, psi[j_link])
            dqd[i][j] = 2 * _dot(u, psi[j_link]) + _dot(wt, Sj)
            M[i][j] = M[j][i] = _dot(u, Sj)
            if j_link != k:  # k is a descendant of j_link: row j, column i
                dq[j][i] = _dot(Sj, P)
                dqd[j][i] = _dot(Sj, Q)

    def mat(rows: list[list[ca.SX]]) -> ca.SX:
        return ca.vertcat(*[ca.horzcat(*r) for r in rows])

    return mat(dq), mat(dqd), mat(M)


__all__ = ["rnea_derivatives"]
