"""Closed-form inverse kinematics of one NAO leg by Pieper's method (Section 3.1, Eqs. 9-12).

CasADi SX throughout (differentiable, code-generatable): the free solve with its 8 angle branches,
the solve with the hip yaw-pitch given, and the leg geometry they need. The method and the branches
are described on the documentation's Kinematics page.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from .._validate import choice
from ..errors import ModelError
from ..models import LEGS, Robot


@dataclass(frozen=True)
class LegGeometry:
    """What the closed form needs of one leg; see :func:`leg_geometry`.

    Attributes:
        hip: The hip joint centre in the torso frame (m), shape (3,).
        yaw_axis: The hip yaw-pitch axis, unit, in the torso frame, shape (3,).
        thigh: Hip to knee (m).
        tibia: Knee to ankle (m).
        ankle_to_sole: The sole frame in the ankle-roll frame, 4x4 homogeneous transform (m).
    """

    hip: np.ndarray  # hip joint centre in the torso frame (m)
    yaw_axis: np.ndarray  # hip yaw-pitch axis (unit, in the torso frame)
    thigh: float  # hip to knee (m)
    tibia: float  # knee to ankle (m)
    ankle_to_sole: np.ndarray  # 4x4: sole frame in the ankle-roll frame


def leg_geometry(robot: Robot, leg: str) -> LegGeometry:
    """Check that a leg has NAO's structure and return what the closed-form IK needs of it.

    NAO's structure: the hip roll, hip pitch, knee, ankle pitch and ankle roll turn about x, y, y,
    y, x; no placement rotates; the three hip axes meet; knee and ankle lie straight below the
    hip; the yaw-pitch axis lies in the y-z plane; the sole is fixed to the ankle roll.

    Args:
        robot: The model.
        leg: ``"left"`` or ``"right"``.

    Returns:
        The hip centre and yaw-pitch axis in the torso frame, the thigh and tibia lengths (m) and
            the sole in the ankle-roll frame.

    Raises:
        UnknownNameError: ``leg`` is neither ``"left"`` nor ``"right"``.
        ModelError: The leg is not of NAO's form (hip axes not meeting, axes not x/y, offsets
            not along the leg), for which the closed form does not hold.
    """
    choice(leg, "leg", LEGS)
    j = robot.leg_chain(leg)
    axes = [(1, 0, 0), (0, 1, 0), (0, 1, 0), (0, 1, 0), (1, 0, 0)]
    for joint, axis in zip(j[1:], axes):
        if not np.allclose(joint.axis, axis, atol=1e-12):
            raise ModelError(f"closed-form IK: {joint.name} must turn about {axis}, not {joint.axis}")
    for joint in j:
        if not np.allclose(np.reshape(joint.placement.rotation, (3, 3)), np.eye(3), atol=1e-12):
            raise ModelError(f"closed-form IK: {joint.name}'s placement must not rotate")
    offsets = [np.array(joint.placement.xyz) for joint in j]
    if any(np.any(offsets[i]) for i in (1, 2, 5)) or np.any(offsets[3][:2]) or np.any(offsets[4][:2]):
        raise ModelError("closed-form IK: the hip joints must meet, and knee and ankle lie straight below them")
    a = np.array(j[0].axis)
    if abs(a[0]) > 1e-12:
        raise ModelError(f"closed-form IK: {j[0].name}'s axis must lie in the y-z plane, not {j[0].axis}")
    sole = robot.frame("l_sole" if leg == "left" else "r_sole")
    if sole.parent != j[5].name:
        raise ModelError(f"closed-form IK: the sole must be fixed to {j[5].name}")
    return LegGeometry(offsets[0], a, -offsets[3][2], -offsets[4][2], sole.placement.matrix)


def _rx_cs(c: ca.SX, s: ca.SX) -> ca.SX:
    """Rotation about x with cosine c and sine s."""
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def _ry_cs(c: ca.SX, s: ca.SX) -> ca.SX:
    """Rotation about y with cosine c and sine s."""
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def _rx(a: ca.SX) -> ca.SX:
    return _rx_cs(ca.cos(a), ca.sin(a))


def _ry(a: ca.SX) -> ca.SX:
    return _ry_cs(ca.cos(a), ca.sin(a))


def _yaw_frame(axis: np.ndarray) -> tuple[float, float]:
    """(sign, psi) with sign * axis = Rx(psi) e_z and |psi| <= pi/2."""
    sign = 1.0 if axis[2] >= 0 else -1.0
    return sign, float(np.arctan2(-sign * axis[1], sign * axis[2]))


def _ankle(g: LegGeometry, T: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Rotation and position of the ankle-roll frame for the sole pose ``T``."""
    Ta = T @ ca.DM(np.linalg.inv(g.ankle_to_sole))
    return Ta[:3, :3], Ta[:3, 3]


def _reach(g: LegGeometry, d2: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Knee cosine (clipped to [-1, 1]) and the reach margin (m) for hip-ankle distance^2 ``d2``."""
    lt, lb = g.thigh, g.tibia
    d = ca.sqrt(d2)
    margin = ca.fmin(lt + lb - d, d - abs(lt - lb))
    c4 = (d2 - lt**2 - lb**2) / (2 * lt * lb)
    return ca.fmin(1, ca.fmax(-1, c4)), margin


def _solve(g: LegGeometry, T: ca.SX, knee: float, roll: float, hip: float) -> tuple[ca.SX, ca.SX]:
    """One branch: (q (6), reach margin). knee, roll, hip are +1 or -1 branch selectors."""
    lt, lb = g.thigh, g.tibia
    R_f, p_a = _ankle(g, T)
    v = R_f.T @ (ca.DM(g.hip) - p_a)  # hip seen from the ankle (Eq. 9)
    c4, margin = _reach(g, ca.dot(v, v))
    q4 = knee * ca.acos(c4)  # Eqs. 10-11: the knee from the distance
    s4 = knee * ca.sqrt(1 - c4**2)
    wx, wz = -lt * s4, lt * c4 + lb  # (-lt sin q4, lt cos q4 + lb)
    branch, roll = roll, roll * ca.if_else(v[2] >= 0, 1, -1)  # roll = +1: the ankle roll within +-pi/2
    uz = roll * ca.sqrt(v[1] ** 2 + v[2] ** 2)
    # cos and sin of q6, and of q5 (the turn from w to u), as normalised vectors, so that Eq. 12
    # needs no trigonometric calls; with the hip on the ankle's x axis (uz = 0) the roll is free
    # and taken as 0 (pi on the other roll branch).
    flat = uz == 0
    c6, s6 = ca.if_else(flat, branch, v[2] / uz), ca.if_else(flat, 0, v[1] / uz)
    q6 = ca.atan2(s6, c6)
    y5, x5 = wx * uz - wz * v[0], wx * v[0] + wz * uz
    n5 = ca.sqrt(x5**2 + y5**2)
    c5, s5 = ca.if_else(n5 == 0, 1, x5 / n5), ca.if_else(n5 == 0, 0, y5 / n5)
    q5 = ca.atan2(s5, c5)  # in (-pi, pi]
    c45, s45 = c4 * c5 - s4 * s5, s4 * c5 + c4 * s5
    R_h = R_f @ _rx_cs(c6, s6).T @ _ry_cs(c45, s45).T
    sign, psi = _yaw_frame(g.yaw_axis)
    Rp = _rx(ca.DM(-psi)) @ R_h  # = Rz(sign q1) Rx(q2 - psi) Ry(q3)
    cb = hip * ca.sqrt(Rp[2, 0] ** 2 + Rp[2, 2] ** 2)  # cos(q2 - psi); sin(q2 - psi) = Rp[2, 1]
    q3 = ca.atan2(-hip * Rp[2, 0], hip * Rp[2, 2])
    q1 = sign * ca.atan2(-hip * Rp[0, 1], hip * Rp[1, 1])
    cp, sp_ = np.cos(psi), np.sin(psi)
    q2 = ca.atan2(Rp[2, 1] * cp + cb * sp_, cb * cp - Rp[2, 1] * sp_)  # (q2 - psi) + psi, in (-pi, pi]
    return ca.vertcat(q1, q2, q3, q4, q5, q6), margin


#: The 8 angle branches (knee, roll, hip), each +1 or -1: the knee bent forward (+1) or backward,
#: the ankle roll within +-pi/2 or beyond, the hip roll within +-pi/2 of the yaw-pitch frame's tilt
#: or beyond. The first, (1, 1, 1), is NAO's: it holds every pose of NAO's joint ranges with the
#: knee bent forward.
BRANCHES = tuple((k, r, h) for k in (1.0, -1.0) for r in (1.0, -1.0) for h in (1.0, -1.0))


@cache
def inverse(robot: Robot, leg: str, branches: bool = False) -> ca.Function:
    """Closed-form IK of one leg by Pieper's method, Eqs. 9-12.

    The hip seen from the ankle (Eq. 9) gives the knee (Eqs. 10-11), the ankle pitch and the ankle
    roll; the remaining rotation (Eq. 12) gives the three hip angles, a ZXY decomposition in the
    frame where the yaw-pitch axis is z. The rotations of Eq. 12 are built from the normalised
    atan2 arguments and angle-sum formulas, without trigonometry of the angles found. With the hip
    on the ankle's x axis the ankle roll is free and taken as 0 (pi on the other roll branch).

    Args:
        robot: A model with NAO's leg structure (all built-in models and NAO's URDF).
        leg: ``"left"`` or ``"right"``.
        branches: Also output every solution branch.

    Returns:
        ``casadi.Function`` ``ik_<leg>`` (``ik_<leg>_branches`` with ``branches``), built once and
            cached. Input ``T``: the sole's pose in the torso frame, 4x4 homogeneous transform (m).
            Outputs ``q``: the leg's angles (rad), shape (6,), HipYawPitch, HipRoll, HipPitch,
            KneePitch, AnklePitch, AnkleRoll, on NAO's branch; ``reach`` (m): >= 0 where the pose is
            reachable, else minus the distance by which the ankle is out of reach (``q`` is then the
            nearest stretched or folded leg and must not be used; never NaN); with ``branches=True``
            ``q_all``: shape (6, 8), one branch a column, in :data:`BRANCHES` order.

    Raises:
        UnknownNameError: ``leg`` is neither ``"left"`` nor ``"right"``.
        ModelError: The leg is not of NAO's form (:func:`leg_geometry`).
    """
    g = leg_geometry(robot, leg)
    T = ca.SX.sym("T", 4, 4)
    q, reach = _solve(g, T, *BRANCHES[0])
    outs, names = [q, reach], ["q", "reach"]
    if branches:
        outs.append(ca.horzcat(*[_solve(g, T, *b)[0] for b in BRANCHES]))
        names.append("q_all")
    return ca.Function(f"ik_{leg}" + ("_branches" if branches else ""), [T], outs, ["T"], names, {"cse": True})


@cache
def inverse_coupled(robot: Robot, leg: str) -> ca.Function:
    """IK of one leg with its HipYawPitch given (NAO's two yaw-pitch joints are one motor).

    With the yaw-pitch angle fixed, the hip roll, hip pitch and knee place the ankle exactly
    (where it is in reach) and the two ankle joints orient the foot; the one orientation
    component left, a turn about the sole's z axis, is the residual. The knee is bent forward.

    Args:
        robot: A model with NAO's leg structure.
        leg: ``"left"`` or ``"right"``.

    Returns:
        ``casadi.Function`` ``ik_<leg>_coupled``, built once and cached. Inputs ``T``: the sole's
            pose in the torso frame, 4x4 homogeneous transform (m); ``hip_yaw_pitch`` (rad). Outputs
            ``q``: the leg's 6 angles (rad), its first entry the given angle; ``residual`` (rad): the
            signed turn about the sole's z axis from the reached to the asked orientation, 0 when the
            pose is exactly reachable; ``reach`` (m), as in :func:`inverse`.

    Raises:
        UnknownNameError: ``leg`` is neither ``"left"`` nor ``"right"``.
        ModelError: The leg is not of NAO's form (:func:`leg_geometry`).
    """
    g = leg_geometry(robot, leg)
    lt, lb = g.thigh, g.tibia
    T = ca.SX.sym("T", 4, 4)
    q1 = ca.SX.sym("hip_yaw_pitch")
    a = g.yaw_axis
    K = ca.DM([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    R1 = ca.DM.eye(3) + ca.sin(q1) * K + (1 - ca.cos(q1)) * (K @ K)
    R_f, p_a = _ankle(g, T)
    d = R1.T @ (p_a - ca.DM(g.hip))  # ankle seen from the hip, after the yaw-pitch turn
    c4, margin = _reach(g, ca.dot(d, d))
    q4 = ca.acos(c4)
    q2 = ca.atan2(d[1], -d[2])
    rz = -ca.sqrt(d[1] ** 2 + d[2] ** 2)
    x0, z0 = -lb * ca.sqrt(1 - c4**2), -lt - lb * c4  # (-lb sin q4, -lt - lb cos q4)
    q3 = ca.atan2(d[0] * z0 - rz * x0, rz * z0 + d[0] * x0)  # the turn from (x0, z0) to (d_x, r_z)
    M = (R1 @ _rx(q2) @ _ry(q3 + q4)).T @ R_f  # = Ry(q5) Rx(q6) Rz(residual)
    q6 = ca.atan2(-M[1, 2], ca.sqrt(M[1, 0] ** 2 + M[1, 1] ** 2))
    q5 = ca.atan2(M[0, 2], M[2, 2])
    residual = ca.atan2(M[1, 0], M[1, 1])
    q = ca.vertcat(q1, q2, q3, q4, q5, q6)
    return ca.Function(
        f"ik_{leg}_coupled",
        [T, q1],
        [q, residual, margin],
        ["T", "hip_yaw_pitch"],
        ["q", "residual", "reach"],
        {"cse": True},
    )
