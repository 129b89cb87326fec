"""Reference tasks for choosing servo gains, independent of the gaits under test.

:func:`slow_gait` (a slow, quasi-static walk) and :func:`hold` (a pose of a plan held still) come
out as :class:`~naoopt.simulate.plan.Plan` objects, like the gaits of a results folder.
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache
from pathlib import Path

import casadi as ca
import numpy as np

from .. import dynamics
from ..gait import GaitParameters, Problem, SupportPolygon, analyse
from ..models import Robot
from ..results.report import columns
from .plan import Plan, from_columns

#: The slow gait: 2 s steps with 0.8 s of double support, 3 cm steps, 2 cm foot lift, no velocity kinks.
SLOW_GAIT = GaitParameters(
    source="constraints",
    step_length=0.03,
    step_time=2.0,
    t2=0.8,
    t3=1.4,
    foot_lift=0.02,
    l_max=0.03,
    swing_x_slopes=(0.0, 0.0),
    swing_z_slopes=(0.0, 0.0),
    torso_x_slopes=(0.0, 0.0),
    torso_z_slopes=(0.0, 0.0),
)
#: Hip height above the ground (m) and the lateral shift over the stance ankle (fraction of w).
SLOW_HIP_HEIGHT, SLOW_SWAY = 0.23, 0.8


def _hips(gait: GaitParameters):  # noqa: ANN202 - a casadi expression builder
    L, T, w, shift = gait.step_length, gait.step_time, gait.foot_separation / 2, gait.t2

    def hips(t: ca.SX, p: ca.SX) -> ca.SX:
        k = ca.if_else(t < T, 0, 1)
        s = ca.fmin((t - k * T) / shift, 1.0)
        s = 10 * s**3 - 15 * s**4 + 6 * s**5  # minimum jerk from 0 to 1, at rest at both ends
        x0, x1 = ca.if_else(k == 0, -L, 0.0), ca.if_else(k == 0, 0.0, L)  # previous and new stance ankle
        y1 = ca.if_else(k == 0, -w, w) * SLOW_SWAY
        return ca.vertcat(x0 + (x1 - x0) * s, -y1 + 2 * y1 * s, SLOW_HIP_HEIGHT)

    return hips


@cache
def slow_gait(robot: Robot, polygon: SupportPolygon | None = None, samples: int = 800) -> Plan:
    """The slow quasi-static walk on ``robot``: :data:`SLOW_GAIT` with the hips at
    :data:`SLOW_HIP_HEIGHT`.

    In each step's double support (its first 0.8 s) the hips move with a minimum-jerk profile
    from over the previous stance ankle to over the new one (shifted sideways by :data:`SLOW_SWAY`
    of the half foot separation), then stay there while the other foot swings. The gait is
    checked by :func:`naoopt.gait.analyse` like every gait; its ``info`` holds its smallest ZMP
    margin (``min_zmp_margin``, m) and ``peak_speed_ratio``.
    """
    problem = Problem("slow_gait", Path("slow_gait"), robot.name, samples, 0.05, SLOW_GAIT, polygon or SupportPolygon())
    a = analyse(problem, robot, hips=(_hips(SLOW_GAIT), np.zeros(0)))
    plan = from_columns("slow_gait", columns(a))
    plan.info.update(min_zmp_margin=float(np.min(a.margins)), peak_speed_ratio=a.summary()["peak_speed_ratio"])
    return plan


def hold(robot: Robot, plan: Plan, t: float, name: str = "hold") -> Plan:
    """The pose of ``plan`` at time ``t`` held still, with the static torques and ZMP on the stance
    foot of that time (the same foot through the whole cycle, and the same sole frame)."""
    at = plan.at(t)
    stance = int(at["stance"])
    support = ("r_sole", "l_sole")[stance]
    q, zero = ca.DM(at["q"]), ca.DM.zeros(12)
    tau = np.array(dynamics.inverse(robot, support)(q, zero, zero)).ravel()
    zmp, fz = (np.array(v).ravel() for v in dynamics.zmp(robot, support)(q, zero, zero))
    n = len(plan.t)

    def tile(v: np.ndarray) -> np.ndarray:
        return np.tile(np.asarray(v, dtype=float), (n, 1))

    return replace(
        plan,
        name=name,
        q=tile(at["q"]),
        qd=np.zeros((n, 12)),
        qdd=np.zeros((n, 12)),
        tau=tile(tau),
        zmp=tile(zmp[:2]),
        fz=np.full(n, float(fz[0])),
        stance=np.full(n, stance),
        double=np.full(n, bool(at["double"])),
        torso=tile(at["torso"]),
        l_sole=tile(at["l_sole"]),
        r_sole=tile(at["r_sole"]),
        stride=0.0,
    )


__all__ = ["SLOW_GAIT", "SLOW_HIP_HEIGHT", "SLOW_SWAY", "hold", "slow_gait"]
