"""The optimiser's per-sample kernel in CasADi: one function per model and stance, shared by every problem.

A sample's outputs y (:func:`sample`) and their Jacobian (:func:`jacobian`) from its local state l
and a problem's numbers a, the cost's Gauss-Newton block (:func:`gauss_newton`) and the layouts of
l, a and y. Why one kernel serves every problem: the documentation's optimisation page.
"""

from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np

from ...dynamics import contact_jacobian
from ...dynamics.rnea import rnea
from ...errors import InputError
from ...kinematics import inverse, inverse_coupled
from ...models import Robot

#: The per-sample outputs y: (name, size), in order: the ZMP (x, y in the stance sole's frame, m),
#: q and qd (rad, rad/s, JOINT_NAMES' order), the torques (N m), the legs' reach margins (left, right; m,
#: >= 0 in reach), the vertical reaction (N), the hip midpoint's and the swing sole's heights (m),
#: the whole ground wrench at the stance sole's origin (force N, moment N m), the other sole's
#: wrench w (l's) and the cost's integrand.
Y_LAYOUT = (
    ("zmp", 2),
    ("q", 12),
    ("qd", 12),
    ("tau", 12),
    ("reach", 2),
    ("fz", 1),
    ("hip_z", 1),
    ("swing_z", 1),
    ("wrench", 6),
    ("w", 6),
    ("cost", 1),
)
N_Y = sum(n for _, n in Y_LAYOUT)
#: Index of the first entry of each output in y.
Y = {name: sum(n for _, n in Y_LAYOUT[:k]) for k, (name, _) in enumerate(Y_LAYOUT)}
#: The local state l: (name, size), in order, all in the stance sole's frame (the sole at the origin,
#: the ground z = 0): the hip midpoint's position, velocity and acceleration (m, m/s, m/s^2); the
#: other (swing) sole's origin, likewise; the other sole's wrench (force N, then moment N m about its
#: origin: the double-support split's; zero in single support).
L_LAYOUT = (("torso", 9), ("swing", 9), ("wrench", 6))
N_L = sum(n for _, n in L_LAYOUT)
#: The problem's numbers a: gravity (3, m/s^2, sole frame), the torso's axes in the ground frame
#: (9, column-major), the 12 cost weights, and (torque share, energy share, energy smoothing).
A_LAYOUT = (("gravity", 3), ("rotation", 9), ("weights", 12), ("cost", 3))
N_A = sum(n for _, n in A_LAYOUT)
#: The entries of l the Jacobian is taken against: the torso's 9, the swing sole's x, z (position,
#: velocity, acceleration) and the wrench's 6.
DIRS = (*range(9), 9, 11, 12, 14, 15, 17, *range(18, 24))
N_D = len(DIRS)
#: Stance and swing sole of each step (0: right stance, 1: left stance).
SOLES = (("r_sole", "l_sole"), ("l_sole", "r_sole"))


def _step(step: int) -> int:
    if step not in (0, 1):
        raise InputError("step", "0 (right stance) or 1 (left stance)", repr(step))
    return step


def _pose(p: ca.SX, R: ca.SX) -> ca.SX:
    return ca.vertcat(ca.horzcat(R, p), ca.horzcat(0, 0, 0, 1))


def _outputs(robot: Robot, step: int, loc: ca.SX, a: ca.SX) -> ca.SX:
    """y (:data:`~naoopt.optimise.problem.samples.Y_LAYOUT`) as SX of the local state and the numbers."""
    t = ca.SX.sym("t")
    hips = loc[0:3] + loc[3:6] * t + 0.5 * loc[6:9] * t**2
    swing = loc[9:12] + loc[12:15] * t + 0.5 * loc[15:18] * t**2
    w = loc[18:24]
    g, R = a[0:3], ca.reshape(a[3:12], 3, 3)
    weights, (share_t, share_e, eps) = a[12:24], (a[24], a[25], a[26])
    hip_z = robot.joints[0].placement.xyz[2]  # the hips below (NAO V5) or at (paper) the torso origin
    torso = hips - R @ ca.DM([0.0, 0.0, hip_z])
    T_stance = _pose(R.T @ (-torso), R.T)
    T_swing = _pose(R.T @ (swing - torso), R.T)
    stance_leg, swing_leg = ("right", "left") if step == 0 else ("left", "right")
    q_st, reach_st = inverse(robot, stance_leg)(T_stance)
    q_sw, _, reach_sw = inverse_coupled(robot, swing_leg)(T_swing, q_st[0])
    q = ca.vertcat(q_sw, q_st) if step == 0 else ca.vertcat(q_st, q_sw)
    reach = ca.vertcat(reach_sw, reach_st) if step == 0 else ca.vertcat(reach_st, reach_sw)
    qd = ca.jacobian(q, t)
    qdd = ca.jacobian(qd, t)
    stance, other = SOLES[step]
    tau, f, n = rnea(robot.tree(stance), q, qd, qdd, g)
    tau = tau + ca.DM(robot.armature) * qdd
    tau = tau - contact_jacobian(robot, stance, other)(q).T @ w
    cost = share_t * ca.dot(weights, tau**2) + share_e * ca.sqrt(ca.dot(tau, qd) ** 2 + eps**2)
    y = ca.vertcat(ca.vertcat(-n[1] / f[2], n[0] / f[2]), q, qd, tau, reach, f[2], hips[2], swing[2], f, n, w, cost)
    return ca.substitute(y, t, ca.SX(0.0))


@cache
def sample(robot: Robot, step: int) -> ca.Function:
    """The kernel's outputs at one sample, ``nlp_y<step>``: (l, a) -> y.

    The sample's motion is the local quadratic of its state (``hips(t) = p + v t + a t^2 / 2``, the
    swing sole likewise) through the closed-form IK (the stance leg's, the swing leg's coupled to
    its hip yaw-pitch: Section 3, Eqs. 9-12), so the joint velocities and accelerations are exact
    (AD in t at t = 0); the stance torques are the inverse dynamics (Eq. 25, by RNEA, the rotor
    inertia included) less ``J_other(q)^T w``, the other sole's wrench w mapped to the joints.

    Args:
        robot: The model (:class:`~naoopt.models.Robot`).
        step: 0 (right stance: the right sole is the stance sole) or 1 (left stance).

    Returns:
        A ``casadi.Function`` named ``nlp_y<step>`` (common subexpressions eliminated): ``l``
            (:data:`N_L` = 24, :data:`L_LAYOUT`, the stance sole's frame, SI units) and ``a``
            (:data:`N_A` = 27, :data:`A_LAYOUT`) -> ``y`` (:data:`N_Y` = 56, :data:`Y_LAYOUT`).

    Raises:
        InputError: ``step`` is not 0 or 1.
    """
    loc, a = ca.SX.sym("l", N_L), ca.SX.sym("a", N_A)
    y = _outputs(robot, _step(step), loc, a)
    return ca.Function(f"nlp_y{step}", [loc, a], [y], ["l", "a"], ["y"], {"cse": True})


@cache
def jacobian(robot: Robot, step: int) -> ca.Function:
    """The kernel's outputs at one sample and their Jacobian, ``nlp_j<step>``: (l, a) -> (y, J).

    Args:
        robot: The model (:class:`~naoopt.models.Robot`).
        step: 0 (right stance) or 1 (left stance).

    Returns:
        A ``casadi.Function`` named ``nlp_j<step>``: ``l`` (:data:`N_L`) and ``a`` (:data:`N_A`) ->
            ``y`` (:data:`N_Y`, as :func:`sample`) and ``J`` = dy/dl against the entries :data:`DIRS`
            of l, dense, :data:`N_Y` x :data:`N_D` (56 x 21).

    Raises:
        InputError: ``step`` is not 0 or 1.
    """
    loc, a = ca.SX.sym("l", N_L), ca.SX.sym("a", N_A)
    y = _outputs(robot, _step(step), loc, a)
    J = ca.jacobian(y, loc)[:, list(DIRS)]
    return ca.Function(f"nlp_j{step}", [loc, a], [y, ca.densify(J)], ["l", "a"], ["y", "J"], {"cse": True})


@cache
def gauss_newton() -> ca.Function:
    """The cost's Gauss-Newton Hessian block at one sample, ``nlp_gn``: (J, y, a) -> H.

    ``H = 2 s_t J_tau^T W J_tau`` for the squared torques plus ``s_e phi''(P) dP dP^T`` for the
    smoothed |power| ``phi(P) = sqrt(P^2 + eps^2)``, ``P = tau . qd`` (the convex outer function's
    curvature, the inner functions' dropped), with the shares ``s_t``, ``s_e``, the weights W and
    eps from ``a``. Positive semi-definite; exact where the torques are affine in l. It needs the
    Jacobian only: no second derivatives of the dynamics.

    Returns:
        A ``casadi.Function`` named ``nlp_gn``: ``J`` (:data:`N_Y` x :data:`N_D`, from
            :func:`jacobian`), ``y`` (:data:`N_Y`) and ``a`` (:data:`N_A`) -> ``H``
            (:data:`N_D` x :data:`N_D`, dense, against the entries :data:`DIRS` of l).
    """
    J, y, a = ca.SX.sym("J", N_Y, N_D), ca.SX.sym("y", N_Y), ca.SX.sym("a", N_A)
    Jt, Jv = J[Y["tau"] : Y["tau"] + 12, :], J[Y["qd"] : Y["qd"] + 12, :]
    tau, qd = y[Y["tau"] : Y["tau"] + 12], y[Y["qd"] : Y["qd"] + 12]
    weights, share_t, share_e, eps = a[12:24], a[24], a[25], a[26]
    H = 2 * share_t * (Jt.T @ (ca.repmat(weights, 1, N_D) * Jt))
    P = ca.dot(tau, qd)
    dP = Jt.T @ qd + Jv.T @ tau
    H = H + share_e * eps**2 / (P**2 + eps**2) ** 1.5 * (dP @ dP.T)
    return ca.Function("nlp_gn", [J, y, a], [H], ["J", "y", "a"], ["H"], {"cse": True})


def constants(
    gravity: object, rotation: np.ndarray, weights: tuple[float, ...], cost: str, smoothing: float
) -> np.ndarray:
    """The kernel's numbers ``a`` of a problem (:data:`A_LAYOUT`).

    Args:
        gravity: Its magnitude (m/s^2, along the sole frame's -z) or its vector in the stance
            sole's frame (3 numbers, m/s^2: a slope).
        rotation: The upright torso's axes in the ground frame, (3, 3) (or 9 numbers, row-major).
        weights: The 12 cost weights, in the joint order of :data:`~naoopt.models.JOINT_NAMES`.
        cost: ``"torque"`` (the weighted squared torques) or ``"energy"`` (the smoothed |power|);
            any other value is taken as ``"energy"``.
        smoothing: The energy's smoothing eps (W).

    Returns:
        ``a``, shape (:data:`N_A`,) = (27,): gravity (3), the rotation column-major (9), the
            weights (12), the torque share, the energy share (1 and 0, or 0 and 1) and the smoothing.
    """
    g = np.array([0.0, 0.0, -float(gravity)]) if np.ndim(gravity) == 0 else np.asarray(gravity, dtype=float)  # type: ignore[arg-type]
    shares = (1.0, 0.0) if cost == "torque" else (0.0, 1.0)
    R = np.asarray(rotation, dtype=float).reshape(3, 3)
    return np.concatenate([g, R.ravel(order="F"), np.asarray(weights, dtype=float), [*shares, smoothing]])
