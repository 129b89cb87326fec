"""The paper's Denavit-Hartenberg formulation of one leg (Table 1, frames 0-6, Eq. 8).

Craig's modified convention, read from the foot (frame 0) up to the hip; a cross-check of the
tree model, not used by the later stages. How Table 1 is read is on the documentation's
Kinematics page.
"""

from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np

from .. import _spatial as sp
from ..models import Robot
from .inverse import leg_geometry

_P = np.pi


def dh_table(robot: Robot, leg: str) -> tuple[tuple[str, float, float, float, float], ...]:
    """The paper's Table 1 for one leg, with the model's thigh and tibia lengths.

    Args:
        robot: A model with NAO's leg structure (see :func:`~naoopt.kinematics.leg_geometry`).
        leg: ``"left"`` or ``"right"`` (alpha_6 = -pi/4 left, +pi/4 right).

    Returns:
        Seven rows (frame, alpha_{i-1} (rad), a_{i-1} (m), d_i (m), theta offset (rad)), frames
            ``"1"``, ``"2"``, ``"3"``, ``"4_0"`` (the fixed thigh offset, theta = 0), ``"4"``, ``"5"``,
            ``"6"`` (offset -3 pi/4), foot to hip.

    Raises:
        UnknownNameError: ``leg`` is neither ``"left"`` nor ``"right"``.
        ModelError: The leg is not of NAO's form.
    """
    g = leg_geometry(robot, leg)
    alpha6 = -_P / 4 if leg == "left" else _P / 4
    return (
        ("1", -_P / 2, 0.0, 0.0, 0.0),
        ("2", _P / 2, 0.0, 0.0, 0.0),
        ("3", 0.0, g.tibia, 0.0, 0.0),
        ("4_0", 0.0, g.thigh, 0.0, 0.0),  # fixed: theta = 0
        ("4", 0.0, 0.0, 0.0, 0.0),
        ("5", -_P / 2, 0.0, 0.0, 0.0),
        ("6", alpha6, 0.0, 0.0, -3 * _P / 4),
    )


def _craig(alpha: float, a: float, d: float, theta: ca.SX) -> ca.SX:
    Rx = sp.homogeneous(ca.DM(sp.rot_x(alpha)), ca.DM([a, 0, 0]))
    return Rx @ sp.homogeneous(sp.axis_rotation(np.array([0.0, 0.0, 1.0]), theta), ca.vertcat(0, 0, d))


@cache
def dh_forward(robot: Robot, leg: str) -> ca.Function:
    """The leg's DH chain of Table 1, Eq. 8, in Craig's modified convention.

    Each row is ``T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``, with ``theta_i = -q`` of
    the NAOqi joint (the chain runs foot to hip, against NAOqi's direction). Interpretation: the
    table's extra rows ``4_2 = Rotx(-pi/2) Rotz(-pi/2)`` and ``6_0 = Rotx(pi/2) Rotz(pi/2)`` are the
    base rotation from the ankle-roll frame to frame 0 and a fixed rotation between frames 5 and 6;
    with them the printed rows give NAO's legs exactly. A last constant rotation aligns frame 6
    with the torso's axes at zero angles (the paper's frames are all aligned there).

    Args:
        robot: A model with NAO's leg structure (see :func:`~naoopt.kinematics.leg_geometry`).
        leg: ``"left"`` or ``"right"``.

    Returns:
        ``casadi.Function`` ``dh_<leg>``, built once per (model, leg) and cached. Input ``q``:
            the leg's 6 NAOqi angles (rad), shape (6,), HipYawPitch first. Outputs ``T06`` (4x4, m:
            frame 6 in frame 0, Eq. 8) and ``T`` (4x4, m: the hip centre with the torso's axes, in
            the ankle-roll frame, comparable with the tree model).

    Raises:
        UnknownNameError: ``leg`` is neither ``"left"`` nor ``"right"``.
        ModelError: The leg is not of NAO's form.
    """
    rows = dh_table(robot, leg)
    q = ca.SX.sym("q", 6)
    theta = [-q[5], -q[4], -q[3], None, -q[2], -q[1], -q[0]]  # foot to hip, theta_i = -q
    base = sp.transform(sp.rot_x(-_P / 2) @ sp.rot_z(-_P / 2), np.zeros(3))  # 4_2
    fixed_56 = sp.transform(sp.rot_x(_P / 2) @ sp.rot_z(_P / 2), np.zeros(3))  # 6_0

    def chain(th: list[ca.SX | None]) -> ca.SX:
        T = ca.SX.eye(4)
        for (frame, alpha, a, d, offset), t in zip(rows, th):
            if frame == "6":
                T = T @ ca.SX(fixed_56)
            T = T @ _craig(alpha, a, d, offset + (0 if t is None else t))
        return T

    T06 = chain(theta)
    R0 = np.array(ca.DM(chain([None] * 7)))[:3, :3]
    align = sp.transform((base[:3, :3] @ R0).T, np.zeros(3))  # all frames aligned at zero angles
    T = ca.SX(base) @ T06 @ ca.SX(align)
    return ca.Function(f"dh_{leg}", [q], [T06, T], ["q"], ["T06", "T"], {"cse": True})
