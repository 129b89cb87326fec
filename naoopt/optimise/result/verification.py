"""The dense re-check of an optimised gait, between the solver's samples."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...gait import Problem, analyse
from ...models import JOINT_NAMES, Robot
from ..problem.settings import Settings

if TYPE_CHECKING:
    from .result import Result

#: Dense re-check: this many times the solver's samples.
VERIFY_FACTOR = 10


def verify(
    problem: Problem, settings: Settings, result: Result, robot: Robot, factor: int = VERIFY_FACTOR
) -> dict[str, object]:
    """The optimised gait re-evaluated at ``factor`` times the solver's sample count.

    The ZMP margin, torque, joint, speed and knee limits, reach, vertical reaction, hip height and
    (free feet) the swing's clearance between the solver's samples, through
    :func:`naoopt.gait.analyse`. ``speed_violations`` lists every joint whose dense |qd| exceeds its
    limit (by more than 1e-9 rad/s), with the times: such a result is a failed one
    (:func:`dense_failures`).

    Args:
        problem: The problem solved.
        settings: The ``[optimise]`` settings it was solved with (weights, limits, margins, feet).
        result: The :class:`~naoopt.optimise.Result` (its torso spline, parameters and swing).
        robot: The model.
        factor: How many times the problem's samples are taken (default :data:`VERIFY_FACTOR`).

    Returns:
        ``samples``; ``samples_out_of_reach`` and ``min_reach`` (m; the ZMP, limit, reaction and
            speed figures leave out the samples where a leg is out of reach); ``min_zmp_margin``,
            ``required_zmp_margin`` (m), ``samples_below_margin``, ``samples_outside_polygon``; the
            largest excess over the torque limits (N m), the joint limits and the knee margin
            (rad): ``max_torque_excess``, ``max_joint_limit_excess``, ``max_knee_margin_excess``
            (negative within them); ``min_vertical_reaction`` (N); ``max_speed_excess`` (rad/s)
            and ``max_speed_ratio`` (|qd| over its limit); ``speed_violations`` (per joint over its
            limit: ``constraint``, ``samples``, ``from_t``, ``to_t`` (s), ``max_by`` (rad/s), the
            first 20 ``times``); ``hip_height``: ``min``, ``max`` (m) and ``max_excess`` over the
            range (None without one); ``min_foot_clearance`` and ``required_foot_clearance`` (m;
            None with fixed feet). A figure without a sample to take it from is None.
    """
    n = factor * problem.samples
    swing = getattr(result, "swing", None)
    hips = (result.spline.hips, result.params)
    dense = analyse(
        problem,
        robot,
        samples=n,
        hips=hips,
        check=False,
        swing=None if swing is None else swing.path,
        weights=settings.weights,
        limits=settings.torque_limits,
    )
    q, tau = dense.data["q"], dense.data["tau"]
    lim = np.array(settings.torque_limits)
    reach = np.min(dense.data["reach"], axis=1)
    defined = reach >= 0  # where a leg is out of reach, nothing else is defined
    m = np.where(defined, dense.margins, -np.inf)
    joint_excess = np.maximum(robot.lower - q, q - robot.upper)[defined]
    knee_excess = (problem.knee_margin - q[:, [3, 9]])[defined]
    torque_excess = (np.abs(tau) - lim)[defined]
    t = dense.t
    speed = np.abs(dense.data["qd"]) - np.array(settings.velocity_limits)
    speed_violations = []
    for k, j in enumerate(JOINT_NAMES):
        bad = defined & (speed[:, k] > 1e-9)
        if bad.any():
            speed_violations.append(
                {
                    "constraint": f"speed limit {j}",
                    "samples": int(bad.sum()),
                    "from_t": float(t[bad].min()),
                    "to_t": float(t[bad].max()),
                    "max_by": float(speed[bad, k].max()),
                    "times": [float(x) for x in t[bad][:20]],
                }
            )
    hip = dense.data["hips"][:, 2]
    hip_excess = None
    if settings.hip_height is not None and defined.any():
        lo, hi = settings.hip_height
        hip_excess = float(np.max(np.maximum(lo - hip, hip - hi)[defined]))
    clearance = None
    if settings.feet == "free":
        g = problem.gait
        tau_step = t - np.where(t < g.step_time, 0.0, g.step_time)
        a, b = (g.t2 + f * (g.step_time - g.t2) for f in settings.clearance_window)
        window = (tau_step >= a) & (tau_step <= b)
        clearance = float(np.min(dense.data["swing_z"][window]))

    def worst(x: np.ndarray, fn: object) -> float | None:
        return float(fn(x)) if x.size else None  # type: ignore[operator]

    return {
        "samples": n,
        "samples_out_of_reach": int(np.sum(~defined)),
        "min_reach": float(np.min(reach)),
        "min_zmp_margin": worst(m[defined], np.min),
        "required_zmp_margin": settings.zmp_margin,
        "samples_below_margin": int(np.sum(m < settings.zmp_margin - 1e-6)),
        "samples_outside_polygon": int(np.sum(m < 0)),
        "max_torque_excess": worst(torque_excess, np.max),
        "max_joint_limit_excess": worst(joint_excess, np.max),
        "max_knee_margin_excess": worst(knee_excess, np.max),
        "min_vertical_reaction": worst(dense.data["fz"][defined], np.min),
        "max_speed_excess": worst(speed[defined], np.max),
        "max_speed_ratio": worst((np.abs(dense.data["qd"]) / np.array(settings.velocity_limits))[defined], np.max),
        "speed_violations": speed_violations,
        "hip_height": {"min": float(np.min(hip)), "max": float(np.max(hip)), "max_excess": hip_excess},
        "min_foot_clearance": clearance,
        "required_foot_clearance": settings.foot_clearance if settings.feet == "free" else None,
    }


def dense_failures(check: dict[str, object], cycle_time: float) -> list[dict[str, object]]:
    """What the dense re-check (:func:`verify`) finds that fails a result.

    A leg out of reach between the solver's samples, and every joint speed over its limit (joint
    and times named).

    Args:
        check: The figures of :func:`verify`.
        cycle_time: The gait's cycle time (s): the span reported for the reach.

    Returns:
        One record per failure: ``constraint`` (the speed limit's marked ``(dense re-check)``),
            ``samples``, ``from_t``, ``to_t`` (s) and ``max_by`` (m for the reach, rad/s for a speed,
            whose ``times`` are kept); empty where the result passes.
    """
    out: list[dict[str, object]] = []
    if check["samples_out_of_reach"]:
        out.append(
            {
                "constraint": "reach between samples",
                "samples": check["samples_out_of_reach"],
                "from_t": 0.0,
                "to_t": cycle_time,
                "max_by": -float(check["min_reach"]),  # type: ignore[arg-type]
            }
        )
    for v in check["speed_violations"]:  # type: ignore[attr-defined]
        out.append({**v, "constraint": f"{v['constraint']} (dense re-check)"})
    return out
