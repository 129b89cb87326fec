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
        q: The six angles of NAO's branch (rad), ``None`` when unreachable.
        branches: Every branch's six angles (8x6), ``None`` when unreachable.
        within_limits: Per branch, whether all six angles are within the joint limits.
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
    """Solve the IK of ``leg`` for the sole pose ``T`` (4x4, torso frame), checking everything.

    Args:
        robot: The model.
        leg: ``"left"`` or ``"right"``.
        T: The sole's pose in the torso frame (4x4 homogeneous, metres).
        hip_yaw_pitch: If given, the coupled solve with this HipYawPitch angle (rad).
        strict: Raise :class:`~naoopt.errors.UnreachableError` instead of returning an
            unreachable, inexact or out-of-limits solution.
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
