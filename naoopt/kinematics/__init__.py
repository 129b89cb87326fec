"""Kinematics of NAO's legs: symbolic forward and closed-form inverse kinematics.

Example:
    >>> import numpy as np
    >>> from naoopt import models, kinematics
    >>> robot = models.nao_v5()
    >>> T = kinematics.forward(robot, "l_sole")(np.zeros(12))  # 4x4, torso frame
    >>> sol = kinematics.solve_ik(robot, "left", T)
    >>> bool(sol.reachable), np.allclose(sol.q, 0)
    (True, True)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validate import choice, finite_array, pose
from ..errors import UnreachableError
from ..models import LEGS, Robot
from .dh import dh_forward, dh_table
from .forward import forward, frame_pose, link_poses
from .inverse import BRANCHES, inverse, inverse_coupled, leg_geometry

#: Rounding allowed at a joint limit (rad): a pose reached exactly at a limit is within it.
LIMIT_TOL = 1e-12


@dataclass(frozen=True)
class IKSolution:
    """The numeric outcome of :func:`solve_ik` for one leg.

    Attributes:
        leg: ``"left"`` or ``"right"``.
        reachable: Whether the pose is in the leg's workspace (``reach >= 0``).
        reach: Margin (m) to the workspace boundary, negative outside.
        q: The six angles of NAO's branch (rad), HipYawPitch to AnkleRoll, ``None`` when unreachable.
        branches: Every branch's six angles (8x6, in :data:`BRANCHES` order; 1x6 for a coupled
            solve), ``None`` when unreachable.
        within_limits: Per branch, whether all six angles are within the joint limits (to
            :data:`LIMIT_TOL`).
        violations: For NAO's branch, joint name -> angle beyond its limit (rad).
        residual: Orientation residual (rad) of a coupled solve (0 for a free solve).
    """

    leg: str
    reachable: bool
    reach: float
    q: np.ndarray | None
    branches: np.ndarray | None = None
    within_limits: tuple[bool, ...] = ()
    violations: dict[str, float] = field(default_factory=dict)
    residual: float = 0.0

    @property
    def ok(self) -> bool:
        """Reachable, exact, and within the joint limits."""
        return self.reachable and not self.violations and abs(self.residual) < 1e-9


def solve_ik(robot: Robot, leg: str, T: object, hip_yaw_pitch: float | None = None, strict: bool = False) -> IKSolution:
    """Solve the IK of one leg numerically for a sole pose, checking reach and joint limits.

    Evaluates :func:`inverse` (every branch) or, with ``hip_yaw_pitch``, :func:`inverse_coupled`.

    Args:
        robot: The model, with NAO's leg structure.
        leg: ``"left"`` or ``"right"``.
        T: The sole's pose in the torso frame: 4x4 homogeneous transform (m), shape (4, 4).
        hip_yaw_pitch: If given, the coupled solve with this HipYawPitch angle (rad).
        strict: Raise :class:`~naoopt.errors.UnreachableError` instead of returning an
            unreachable, inexact or out-of-limits solution.

    Returns:
        The solution: reachability and the reach margin (m), NAO's branch and every branch (rad),
            each branch's joint-limit verdict, the limit violations of NAO's branch by joint (rad),
            and the coupled solve's residual (rad). ``ok`` when reachable, within the limits and exact.

    Raises:
        InputError: ``T`` is not a 4x4 homogeneous transform of finite numbers with a rotation
            block, or ``hip_yaw_pitch`` is not a finite number.
        UnknownNameError: ``leg`` is neither ``"left"`` nor ``"right"``.
        ModelError: The leg is not of NAO's form.
        UnreachableError: With ``strict``, the solution is not ``ok``; the message says why
            (out of reach by how much, the joints beyond their limits, or the residual).
    """
    choice(leg, "leg", LEGS)
    T = pose(T, "T")
    chain = robot.leg_chain(leg)
    lower = np.array([j.lower for j in chain])
    upper = np.array([j.upper for j in chain])
    residual = 0.0
    if hip_yaw_pitch is None:
        out = inverse(robot, leg, True)(T=T)
        reach = float(out["reach"])
        branches = np.array(out["q_all"]).T
        q = np.array(out["q"]).reshape(-1)
    else:
        hyp = finite_array(hip_yaw_pitch, "hip_yaw_pitch", ())
        out = inverse_coupled(robot, leg)(T=T, hip_yaw_pitch=float(hyp))
        reach, residual = float(out["reach"]), float(out["residual"])
        q = np.array(out["q"]).reshape(-1)
        branches = q[None, :]
    reachable = reach >= -1e-12
    if not reachable:
        sol = IKSolution(leg, False, reach, None)
    else:
        within = tuple(bool(np.all((b >= lower - LIMIT_TOL) & (b <= upper + LIMIT_TOL))) for b in branches)
        viol = {
            j.name: float(max(j.lower - a, a - j.upper))
            for j, a in zip(chain, q)
            if not j.lower - LIMIT_TOL <= a <= j.upper + LIMIT_TOL
        }
        sol = IKSolution(leg, True, reach, q, branches, within, viol, residual)
    if strict and not sol.ok:
        why = (
            f"out of reach by {-reach:.6g} m"
            if not reachable
            else f"joint limits exceeded: {sol.violations}"
            if sol.violations
            else f"orientation residual {residual:.3g} rad"
        )
        raise UnreachableError(
            f"{leg} leg: pose not reachable ({why})", leg=leg, reach=reach, violations=sol.violations
        )
    return sol


__all__ = [
    "BRANCHES",
    "IKSolution",
    "dh_forward",
    "dh_table",
    "forward",
    "frame_pose",
    "inverse",
    "inverse_coupled",
    "leg_geometry",
    "link_poses",
    "solve_ik",
]
