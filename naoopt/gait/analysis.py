"""A gait through the model: joint motion by the closed-form IK, torques and ZMP (Sections 2, 4).

The joint angles are a CasADi expression of time (splines -> torso and sole poses -> IK), so
their velocities and accelerations are exact (AD); the paper's numerical differentiation of the
sampled angles is computed beside them. The paper computes each step in single support on the
stance foot (right in step 0, left in step 1): so do the torques here; samples where the swing
foot still rests are named ``double``. The ZMP is independent of how the reaction is shared, so
it is exact in both phases; it is checked against the stance sole (single) or the hull of both
soles (double support).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import casadi as ca
import numpy as np

from .. import dynamics, kinematics, models
from ..errors import UnreachableError
from ..models import JOINT_NAMES, Robot
from . import double_support
from .ground import Ground
from .problem import Problem
from .support import margin, support_polygon
from .trajectories import GaitParameters, world_trajectories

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
    """``t`` (and ``p``) -> joint motion, dynamics and positions along the gait (all exact, by AD).

    Args:
        robot: The model.
        gait: The gait (its foot trajectories, and its torso unless ``hips``).
        step: Build one step only (0: right stance, 1: left stance) instead of the whole cycle.
        hips: ``(t, p)`` -> the hip midpoint in the world, replacing the torso splines; ``p``
            (``n_params``) becomes the function's second input (the optimiser's variables).
        swing: ``(t, p)`` -> (x, z) of the swing sole relative to the stance sole, replacing the
            gait's swing splines (the optimiser's free feet; the same ``p``).
        ground: A slope (:class:`~naoopt.gait.ground.Ground`): positions are in the ground frame,
            the torso upright in the world, gravity rotated into the soles' frames.

    Outputs besides the joint motion: ``tau`` (the stance sole's single-support torques),
    ``zmp``, ``fz``, ``wrench`` (6: the ground's force and moment at the stance sole's origin,
    stance sole frame), ``other_sole`` (3: the other sole's origin in the stance sole's frame).

    Built once per process for the same arguments (frozen dataclasses and callables; with an
    unhashable argument, every time).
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
    """``f`` mapped over ``n`` samples, on :data:`MAP_THREADS` threads where there are many (64 or
    more; for CasADi's virtual machine: the compiled kernel runs faster serially,
    :mod:`naoopt.optimise.compiled`)."""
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


@dataclass(frozen=True)
class Analysis:
    """A gait sampled through the model; arrays are (samples, ...) in SI units."""

    problem: Problem
    robot: Robot
    gait: GaitParameters
    data: dict[str, np.ndarray] = field(repr=False)

    @property
    def t(self) -> np.ndarray:
        """Sample times over one cycle (s)."""
        return self.data["t"]

    @property
    def support(self) -> list[str]:
        """The stance sole of each sample."""
        return [SUPPORTS[int(s)] for s in self.data["stance"]]

    @property
    def phase(self) -> list[str]:
        """``single`` or ``double`` support."""
        return ["double" if d else "single" for d in self.data["double"]]

    @cached_property
    def numerical(self) -> dict[str, np.ndarray]:
        """The paper's numerical differentiation: central differences of the sampled angles."""
        q, dt = self.data["q"], self.t[1] - self.t[0]
        qp, qm = np.roll(q, -1, axis=0), np.roll(q, 1, axis=0)  # the gait is periodic
        return {"qd": (qp - qm) / (2 * dt), "qdd": (qp - 2 * q + qm) / dt**2}

    @cached_property
    def margins(self) -> np.ndarray:
        """ZMP margin (m) to the active support polygon at each sample, positive inside."""
        d = self.data
        return np.array(
            [
                margin(
                    d["zmp"][i],
                    support_polygon(
                        self.problem.support_polygon,
                        int(d["stance"][i]),
                        bool(d["double"][i]),
                        d["l_sole"][i],
                        d["r_sole"][i],
                    ),
                )
                for i in range(len(self.t))
            ]
        )

    def summary(self) -> dict[str, object]:
        """Per-joint RMS and peak torque, energy, ZMP margins, and the checks of the motion."""
        d, dt = self.data, self.t[1] - self.t[0]
        tau = d["tau"]
        near = self.near_breakpoints()
        num = self.numerical
        diff = {
            k: {
                "max_abs": float(np.max(np.abs(num[k] - d[k]))),
                "max_abs_away_from_breakpoints": float(np.max(np.abs(num[k] - d[k])[~near])),
            }
            for k in ("qd", "qdd")
        }
        knees = d["q"][:, [3, 9]]
        vlim = self.robot.velocity
        qd_peak, qdd_peak = np.max(np.abs(d["qd"]), axis=0), np.max(np.abs(d["qdd"]), axis=0)
        ratio = qd_peak / vlim  # NaN where the model has no speed limit
        worst = int(np.nanargmax(ratio)) if np.any(np.isfinite(ratio)) else int(np.argmax(qd_peak))
        stance_knee = np.where(d["stance"] == 0, d["q"][:, 9], d["q"][:, 3])
        hip_height = d["hips"][:, 2] - np.where(d["stance"] == 0, d["r_sole"][:, 2], d["l_sole"][:, 2])
        return {
            "problem": self.problem.name,
            "model": self.robot.name,
            "samples": len(self.t),
            "cycle_time": self.gait.cycle_time,
            "torque": {
                j: {"rms": float(np.sqrt(np.mean(tau[:, i] ** 2))), "peak": float(np.max(np.abs(tau[:, i])))}
                for i, j in enumerate(JOINT_NAMES)
            },
            "energy": float(np.sum(np.abs(np.sum(tau * d["qd"], axis=1))) * dt),
            "zmp": {
                "min_margin": float(np.min(self.margins)),
                "peak_violation": float(max(0.0, -np.min(self.margins))),
                "samples_outside": int(np.sum(self.margins < 0)),
            },
            "min_vertical_reaction": float(np.min(d["fz"])),
            "knee": {"min": float(np.min(knees)), "max": float(np.max(knees))},
            "stance_knee": {"min": float(np.min(stance_knee)), "max": float(np.max(stance_knee))},
            "hip_height": {"min": float(np.min(hip_height)), "max": float(np.max(hip_height))},
            "speed": {
                j: {
                    "peak": float(qd_peak[i]),
                    "limit": None if not np.isfinite(vlim[i]) else float(vlim[i]),
                    "ratio": None if not np.isfinite(ratio[i]) else float(ratio[i]),
                    "t_peak": float(self.t[int(np.argmax(np.abs(d["qd"][:, i])))]),
                }
                for i, j in enumerate(JOINT_NAMES)
            },
            "peak_speed_ratio": None if not np.isfinite(ratio[worst]) else float(ratio[worst]),
            "peak_speed_joint": JOINT_NAMES[worst],
            "acceleration": {j: {"peak": float(qdd_peak[i])} for i, j in enumerate(JOINT_NAMES)},
            "max_coupled_ik_residual": float(np.max(np.abs(d["residual"]))),
            "min_reach": float(np.min(d["reach"])),
            "ad_vs_numerical_differentiation": diff,
            "double_support": {
                "mode": self.problem.contact.double_support,
                "samples": int(np.sum(np.asarray(d["double"], dtype=bool))),
                "infeasible_samples": int(np.sum(d["split_infeasible"])),
                "off_schedule_samples": int(np.sum(d["split_off_schedule"])),
                "max_torque_step": float(np.max(np.abs(np.diff(tau, axis=0, append=tau[:1])))),
            },
        }

    @cached_property
    def soles(self) -> dict[str, dict[str, np.ndarray]]:
        """Per sole (``l_sole``, ``r_sole``): the ground's force on it ``f`` (n x 3, N) in its own
        frame, its centre of pressure ``cop`` (n x 2, m, NaN where it carries no load) and the
        moment about its z axis at the CoP ``tz`` (n, N m); zero for a swinging sole."""
        d = self.data
        stance = np.asarray(d["stance"], dtype=int)
        out = {}
        for k, sole in enumerate(("r_sole", "l_sole")):  # stance sole of step 0, step 1
            w = np.where((stance == k)[:, None], d["wrench_stance"], d["wrench_other"])
            f, n = w[:, :3], w[:, 3:]
            loaded = f[:, 2] > 1e-6
            with np.errstate(divide="ignore", invalid="ignore"):
                cop = np.where(loaded[:, None], np.stack([-n[:, 1] / f[:, 2], n[:, 0] / f[:, 2]], axis=1), np.nan)
            tz = np.where(
                loaded, n[:, 2] - (np.nan_to_num(cop[:, 0]) * f[:, 1] - np.nan_to_num(cop[:, 1]) * f[:, 0]), 0.0
            )
            out[sole] = {"f": f, "cop": cop, "tz": tz}
        return out

    def near_breakpoints(self) -> np.ndarray:
        """Samples within one step of a spline breakpoint (where the published pieces kink)."""
        T, dt = self.gait.step_time, self.t[1] - self.t[0]
        bps = np.array([b + k * T for k in (0, 1) for b in (0.0, self.gait.t2, self.gait.t3)] + [2 * T])
        return np.min(np.abs(self.t[:, None] - bps[None, :]), axis=1) <= 1.0001 * dt


def analyse(
    problem: Problem,
    robot: Robot | None = None,
    gait: GaitParameters | None = None,
    samples: int | None = None,
    hips: tuple[Callable[[ca.SX, ca.SX], ca.SX], np.ndarray] | None = None,
    check: bool = True,
    swing: Callable[[ca.SX, ca.SX], ca.SX] | None = None,
    weights: object = None,
    limits: object = None,
) -> Analysis:
    """Sample the problem's gait through its model and check that the model can follow it.

    Args:
        problem: The problem (model, gait, samples, support polygon, knee margin).
        robot: Override the problem's model.
        gait: Override the problem's gait.
        samples: Override the problem's sample count (e.g. a denser check).
        hips: ``(fn, p)``: a torso trajectory ``fn(t, p)`` (hip midpoint in the world) with its
            parameters, replacing the gait's torso splines (an optimised gait).
        check: Raise where the model cannot follow the gait.
        swing: ``fn(t, p)``: the swing sole (x, z relative to the stance sole), taking the same
            parameters as ``hips`` (the optimiser's free feet).
        weights: The joint weights (12) of the double-support split's squared torques (default 1).
        limits: The torque limits (12, N m) the split holds (default the model's).

    Raises:
        UnreachableError: At some sample a sole is out of reach, a knee is bent less than the
            problem's ``knee_margin`` or a joint is beyond its limit; the message names the
            first such time and constraint, and how many samples fail.
    """
    robot = robot or models.load(problem.model)
    gait = gait or problem.gait
    data = sample_motion(problem, robot, gait, samples, hips, swing)
    if check:
        check_reachable(robot, problem, data)
    _split_double_support(robot, problem, data, weights, limits)
    return Analysis(problem, robot, gait, data)


def sample_motion(
    problem: Problem,
    robot: Robot,
    gait: GaitParameters,
    samples: int | None = None,
    hips: tuple[Callable[[ca.SX, ca.SX], ca.SX], np.ndarray] | None = None,
    swing: Callable[[ca.SX, ca.SX], ca.SX] | None = None,
) -> dict[str, np.ndarray]:
    """The outputs of :func:`motion_function` at the samples of :func:`analyse` (``t`` added),
    before any check or double-support split (arrays (samples, ...))."""
    n = samples or problem.samples
    t = np.arange(n) * gait.cycle_time / n
    ground = problem.ground or Ground()
    if hips is None:
        f = _once(_cached_mapped, robot, gait, n, None, 0, None, ground)
        out = f(t[None, :])
    else:
        fn, params = hips
        f = _once(_cached_mapped, robot, gait, n, fn, len(params), swing, ground)
        out = f(t[None, :], np.repeat(np.asarray(params, dtype=float)[:, None], n, axis=1))
    data = {k: np.array(v).T.squeeze() for k, v in zip(f.name_out(), out)}
    data["t"] = t
    return data


def _split_double_support(
    robot: Robot, problem: Problem, data: dict[str, np.ndarray], weights: object, limits: object
) -> None:
    """Replace the double-support torques by the split's (``problem.contact.double_support``),
    keeping the single-support reading as ``tau_stance``; add each sole's wrench."""
    data["tau_stance"] = data["tau"]
    n = len(data["t"])
    data["wrench_stance"], data["wrench_other"] = np.array(data["wrench"], dtype=float), np.zeros((n, 6))
    data["split_infeasible"], data["split_off_schedule"] = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    if problem.contact.double_support != "split":
        return
    ok = np.all(np.isfinite(data["q"]), axis=1) & np.all(np.isfinite(data["wrench"]), axis=1)
    sub = {k: v[ok] for k, v in data.items() if isinstance(v, np.ndarray) and len(v) == n}
    sp = double_support.split(robot, problem, sub, weights, limits=limits)
    for key, value in (
        ("tau", sp.tau),
        ("wrench_stance", sp.wrench_stance),
        ("wrench_other", sp.wrench_other),
        ("split_infeasible", sp.infeasible),
        ("split_off_schedule", sp.off_schedule),
    ):
        full = np.array(data[key], dtype=value.dtype, copy=True)
        full[ok] = value
        data[key] = full


def check_reachable(robot: Robot, problem: Problem, data: dict[str, np.ndarray]) -> None:
    """Raise :class:`UnreachableError` naming the first sample and constraint that fails."""
    t, q = data["t"], data["q"]
    fails: list[tuple[float, str]] = []
    for i, ti in enumerate(t):
        for leg, r in zip(("left", "right"), data["reach"][i]):
            if r < 0:
                fails.append((ti, f"the {leg} sole is {-r * 1000:.2f} mm out of reach"))
        for k in (3, 9):
            if q[i, k] < problem.knee_margin and data["reach"][i].min() >= 0:
                fails.append(
                    (ti, f"{JOINT_NAMES[k]} {q[i, k]:.4f} rad is below the knee-bend margin {problem.knee_margin}")
                )
        for k, j in enumerate(robot.joints):
            if data["reach"][i].min() >= 0 and not j.lower - 1e-12 <= q[i, k] <= j.upper + 1e-12:
                fails.append((ti, f"{j.name} {q[i, k]:.4f} rad is outside its limits [{j.lower}, {j.upper}]"))
    if fails:
        t0, why = fails[0]
        raise UnreachableError(
            f"model {robot.name} cannot follow the gait of {problem.name}: at t = {t0:.4f} s {why} "
            f"({len(fails)} violations at {len({f[0] for f in fails})} of {len(t)} samples)",
            time=t0,
            constraint=why,
            count=len(fails),
        )
