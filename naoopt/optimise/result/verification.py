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
    """The optimised gait re-evaluated at ``factor`` times the solver's sample count: the ZMP margin,
    torque, joint, speed and knee limits, reach, vertical reaction, hip height and (free feet) the
    swing's clearance between the solver's samples.

    ``speed_violations`` lists every joint whose dense |qd| exceeds its limit (by more than 1e-9
    rad/s), with the times: such a result is a failed one (:func:`dense_failures`)."""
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
    """What the dense re-check (:func:`verify`) finds that fails a result: a leg out of reach
    between the solver's samples, and every joint speed over its limit (joint and times named)."""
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
