"""The symbolic map from a gait to joint motion: ``t`` (and the optimiser's ``p``) -> the joint
angles by the closed-form IK, their exact derivatives (AD), the torques, the ZMP and the positions.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from functools import lru_cache

import casadi as ca

from .. import dynamics, kinematics
from ..models import Robot
from .ground import Ground
from .trajectories import GaitParameters, world_trajectories

#: The stance sole of step 0 and of step 1 (an output ``stance`` of 0 or 1 indexes it).
SUPPORTS = ("r_sole", "l_sole")  # stance of step 0 and step 1


def _pose(p: ca.SX, R: ca.DM | None = None) -> ca.SX:
    return ca.vertcat(ca.horzcat(ca.SX.eye(3) if R is None else ca.SX(R), p), ca.horzcat(0, 0, 0, 1))


def motion_function(
    robot: Robot,
    gait: GaitParameters,
    step: int | None = None,
    hips: Callable[[ca.SX, ca.SX], ca.SX] | None = None,
    n_params: int = 0,
    swing: Callable[[ca.SX, ca.SX], ca.SX] | None = None,
    ground: Ground | None = None,
) -> ca.Function:
    """The symbolic map from a gait to joint motion, dynamics and positions (all exact, by AD).

    The torso and the soles in the world (:func:`~naoopt.gait.world_trajectories`) give the soles'
    poses in the torso frame; the stance leg is solved by the closed-form IK
    (:func:`naoopt.kinematics.inverse`), the swing leg with the stance leg's hip yaw-pitch
    (:func:`naoopt.kinematics.inverse_coupled`). The velocities and accelerations are CasADi's
    derivatives in ``t`` through the splines and the IK; the torques are single support on the
    stance sole, as the paper computes every sample.

    Built once per process for the same arguments (frozen dataclasses and callables; with an
    unhashable argument, every time).

    Args:
        robot: The model.
        gait: The gait (its foot trajectories, and its torso unless ``hips``).
        step: Build one step only (0: right stance, 1: left stance) instead of the whole cycle.
        hips: ``(t, p)`` -> the hip midpoint in the world (m, 3), replacing the torso splines;
            ``p`` (``n_params``) becomes the function's second input (the optimiser's variables).
        n_params: The length of ``p`` (0 without ``hips`` and ``swing``).
        swing: ``(t, p)`` -> (x, z) of the swing sole relative to the stance sole (m), replacing
            the gait's swing splines (the optimiser's free feet; the same ``p``).
        ground: A slope (:class:`~naoopt.gait.ground.Ground`): positions are in the ground frame,
            the torso upright in the world, gravity rotated into the soles' frames. Default flat.

    Returns:
        ``casadi.Function`` ``gait_motion``. Inputs ``t``, the cycle time (s), and with ``hips``
            or ``swing`` ``p`` (``n_params``). Outputs, in the world (or ground) frame, m and s:
            ``q``, ``qd``, ``qdd`` (12 each: rad, rad/s, rad/s^2, ``JOINT_NAMES`` order); ``reach``
            (2: the left and right legs' IK margins, m); ``residual`` (rad: the coupled swing leg's
            IK residual); ``torso`` (3: the torso frame's origin); ``hips`` (3: the hip midpoint);
            ``l_sole``, ``r_sole`` (3 each); ``stance`` (0 or 1, indexing :data:`SUPPORTS`);
            ``double`` (1 in double support); ``tau`` (12, N m: single support on the stance sole);
            ``zmp`` (2, m, stance sole frame); ``fz`` (N); ``wrench`` (6: the ground's force, N, and
            moment, N m, at the stance sole's origin, stance sole frame); ``other_sole`` (3: the other
            sole's origin in the stance sole's frame); ``acc_m2``, ``acc_m3`` (3 each, m/s^2: the
            accelerations of the paper's masses m2, the right thigh, and m3, the torso, for its
            Figs. 8-9, computed with the torso frame's axes as the world's); ``swing_z`` (m: the
            swing sole's height).

    Raises:
        ModelError: The model has no masses, or a leg is not of NAO's form.
    """
    return _once(_cached_motion_function, robot, gait, step, hips, n_params, swing, ground or Ground())


def _once(cached: Callable[..., ca.Function], *key: object) -> ca.Function:
    """``cached(*key)`` (an ``lru_cache``), built anew where an argument is unhashable."""
    try:
        hash(key)
    except TypeError:
        return cached.__wrapped__(*key)  # type: ignore[attr-defined]
    return cached(*key)


#: Threads of a mapped evaluation over many samples (each sample is evaluated alone, as serially).
MAP_THREADS = min(2, os.cpu_count() or 1)


def mapped(f: ca.Function, n: int) -> ca.Function:
    """A function mapped over samples, on :data:`MAP_THREADS` threads where there are many.

    For CasADi's virtual machine; the optimiser's compiled kernel runs faster serially
    (:mod:`naoopt.optimise.problem.functions`).

    Args:
        f: The per-sample function.
        n: The number of samples; threads from 64 on.

    Returns:
        ``f`` mapped over ``n`` samples (its inputs and outputs gain a column per sample).
    """
    return f.map(n, "thread", MAP_THREADS) if MAP_THREADS > 1 and n >= 64 else f.map(n)


@lru_cache(maxsize=32)
def _cached_mapped(  # motion_function (the whole cycle) mapped over n samples
    robot: Robot,
    gait: GaitParameters,
    n: int,
    hips: Callable[[ca.SX, ca.SX], ca.SX] | None,
    n_params: int,
    swing: Callable[[ca.SX, ca.SX], ca.SX] | None,
    ground: Ground,
) -> ca.Function:
    return mapped(motion_function(robot, gait, None, hips, n_params, swing, ground), n)


def _motion_function(
    robot: Robot,
    gait: GaitParameters,
    step: int | None,
    hips: Callable[[ca.SX, ca.SX], ca.SX] | None,
    n_params: int,
    swing: Callable[[ca.SX, ca.SX], ca.SX] | None,
    ground: Ground,
) -> ca.Function:
    """The body of :func:`motion_function` (uncached)."""
    t = ca.SX.sym("t")
    par = ca.SX.sym("p", n_params)
    w = world_trajectories(
        gait,
        t,
        step,
        None if hips is None else (lambda tt: hips(tt, par)),
        None if swing is None else (lambda tt: swing(tt, par)),
    )
    hip_z = robot.joints[0].placement.xyz[2]  # hips below (NAO V5) or at (paper) the torso origin
    if ground.flat:
        torso = w["torso_hips"] - ca.vertcat(0, 0, hip_z)
        T_l, T_r = _pose(w["l_sole"] - torso), _pose(w["r_sole"] - torso)
    else:  # the torso upright in the world, tilted in the ground frame; the soles flat on the ground
        R = ca.DM(ground.torso_rotation)
        torso = w["torso_hips"] - R @ ca.DM([0.0, 0.0, hip_z])
        T_l, T_r = (_pose(R.T @ (w[k] - torso), R.T) for k in ("l_sole", "r_sole"))
    ik_l, ik_r = kinematics.inverse(robot, "left"), kinematics.inverse(robot, "right")
    ikc_l, ikc_r = kinematics.inverse_coupled(robot, "left"), kinematics.inverse_coupled(robot, "right")
    q_r, reach_r = ik_r(T_r)  # step 0: the right leg stands, the left follows its hip yaw-pitch
    q_lc, res_l, reach_lc = ikc_l(T_l, q_r[0])
    q_l, reach_l = ik_l(T_l)  # step 1: the other way round
    q_rc, res_r, reach_rc = ikc_r(T_r, q_l[0])
    s0 = w["stance"] == 0

    def sel(a: ca.SX, b: ca.SX) -> ca.SX:
        return (a if step == 0 else b) if step is not None else ca.if_else(s0, a, b)

    q = sel(ca.vertcat(q_lc, q_r), ca.vertcat(q_l, q_rc))
    reach = sel(ca.vertcat(reach_lc, reach_r), ca.vertcat(reach_l, reach_rc))
    residual = sel(res_l, res_r)
    qd = ca.jacobian(q, t)
    qdd = ca.jacobian(qd, t)
    out = {
        "q": q,
        "qd": qd,
        "qdd": qdd,
        "reach": reach,
        "residual": residual,
        "torso": torso,
        "hips": w["torso_hips"],
        "l_sole": w["l_sole"],
        "r_sole": w["r_sole"],
        "stance": w["stance"],
        "double": w["double"],
    }
    g = ground.gravity()
    taus, zmps, wrenches = [], [], []
    for k, support in enumerate(SUPPORTS):
        if step is None or step == k:
            taus.append(dynamics.inverse(robot, support, g=g)(q, qd, qdd))
            zmps.append(ca.vertcat(*dynamics.zmp(robot, support, g)(q, qd, qdd)))
            wrenches.append(ca.vertcat(*dynamics.contact_wrench(robot, support, g)(q, qd, qdd)))
    out["tau"] = taus[0] if step is not None else sel(taus[0], taus[1])
    zf = zmps[0] if step is not None else sel(zmps[0], zmps[1])
    out["zmp"], out["fz"] = zf[:2], zf[2]
    out["wrench"] = wrenches[0] if step is not None else sel(wrenches[0], wrenches[1])
    out["other_sole"] = sel(w["l_sole"] - w["r_sole"], w["r_sole"] - w["l_sole"])  # soles share the ground's axes
    # the paper's Figs. 8-9: accelerations of m2 (right thigh) and m3 (torso) in the world
    thigh = kinematics.forward(robot, "RHipPitch")(q)
    c2 = torso + thigh[:3, :3] @ ca.DM(robot.joint("RHipPitch").body.com) + thigh[:3, 3]
    c3 = torso + ca.DM(robot.torso.com)
    out["acc_m2"] = ca.jacobian(ca.jacobian(c2, t), t)
    out["acc_m3"] = ca.jacobian(ca.jacobian(c3, t), t)
    out["stance"] = ca.SX(out["stance"]) if step is not None else out["stance"]
    swing_z = (
        w["r_sole"][2] if step == 1 else w["l_sole"][2] if step == 0 else ca.if_else(s0, w["l_sole"][2], w["r_sole"][2])
    )
    out["swing_z"] = ca.SX(swing_z) if isinstance(swing_z, float) else swing_z
    ins, names = ([t], ["t"]) if hips is None and swing is None else ([t, par], ["t", "p"])
    return ca.Function("gait_motion", ins, list(out.values()), names, list(out.keys()))


_cached_motion_function = lru_cache(maxsize=32)(_motion_function)


__all__ = ["MAP_THREADS", "SUPPORTS", "mapped", "motion_function"]
