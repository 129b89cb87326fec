"""Minimum-torque torso trajectory under ZMP limits (IPOPT through CasADi, exact derivatives).

Decision variables: the torso's (hip midpoint's) x, y, z as cubic Hermite splines over one step,
a value and a slope per knot and axis. The second step is the first mirrored (x advanced by one
step length, y negated), and the last knot of a step is the first knot mirrored, so the gait is
periodic by construction: the state at the end of a step is the mirrored state at its start,
advanced by one step, and the torso's velocity has no kink at the support change. The feet keep
the problem file's trajectories.

Through the symbolic IK and the recursive dynamics, at every sample of the cycle: cost = the
integral of the weighted squared joint torques (or of |tau . qd|, smoothed), subject to the ZMP
inside the active support polygon with a margin, joint limits, torque limits, the IK's reach, a
knee-bend margin and a positive vertical ground reaction. The whole NLP is CasADi expressions
(the per-sample function mapped over the samples), evaluated by CasADi's virtual machine or
compiled (``jit``); IPOPT never calls back into Python.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from . import models
from .analysis import SUPPORTS, analyse, motion_function, support_polygon
from .errors import InputError
from .gait import GaitParameters, world_trajectories
from .models import JOINT_NAMES, Robot
from .problem import Problem

#: Dense re-check: this many times the solver's samples.
VERIFY_FACTOR = 10
OPTIONS = {
    "cost": "torque",
    "weights": {},
    "zmp_margin": 0.005,
    "torque_limits": {},
    "min_vertical_reaction": 1.0,
    "interior_knots": 3,
    "tol": 1e-6,
    "max_iter": 300,
    "jit": False,
    "energy_smoothing": 1e-3,
}


@dataclass(frozen=True)
class Settings:
    """The ``[optimise]`` table of a problem file (defaults in :data:`OPTIONS`)."""

    cost: str = "torque"
    weights: tuple[float, ...] = (1.0,) * 12
    zmp_margin: float = 0.005
    torque_limits: tuple[float, ...] = (np.inf,) * 12
    min_vertical_reaction: float = 1.0
    interior_knots: int = 3
    tol: float = 1e-6
    max_iter: int = 300
    jit: bool = False
    energy_smoothing: float = 1e-3

    @classmethod
    def from_table(cls, table: dict[str, object], robot: Robot) -> Settings:
        """Check and read the table (keys as in :data:`OPTIONS`; ``weights`` and
        ``torque_limits`` are tables joint -> value; the model's torque limits always apply)."""
        for key in table:
            if key not in OPTIONS:
                raise InputError(f"optimise.{key}", "one of " + ", ".join(OPTIONS), "an unknown key")
        kw = {**OPTIONS, **table}
        if kw["cost"] not in ("torque", "energy"):
            raise InputError("optimise.cost", "'torque' or 'energy'", repr(kw["cost"]))
        per_joint = {}
        for key in ("weights", "torque_limits"):
            tbl = kw[key]
            if not isinstance(tbl, dict) or any(j not in JOINT_NAMES for j in tbl):
                raise InputError(f"optimise.{key}", "a table of NAOqi joint names -> numbers", repr(tbl))
            for j, v in tbl.items():
                if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v) or v < 0:
                    raise InputError(f"optimise.{key}.{j}", "a finite number >= 0", repr(v))
            per_joint[key] = tbl
        weights = tuple(float(per_joint["weights"].get(j, 1.0)) for j in JOINT_NAMES)
        eff = np.nan_to_num(robot.effort, nan=np.inf)
        limits = tuple(float(min(e, per_joint["torque_limits"].get(j, np.inf))) for j, e in zip(JOINT_NAMES, eff))
        for key, lo in (
            ("zmp_margin", 0.0),
            ("min_vertical_reaction", 0.0),
            ("tol", 1e-12),
            ("energy_smoothing", 1e-12),
        ):
            v = kw[key]
            if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v) or v < lo:
                raise InputError(f"optimise.{key}", f"a finite number >= {lo}", repr(v))
        for key, lo in (("interior_knots", 2), ("max_iter", 1)):
            if not isinstance(kw[key], int) or isinstance(kw[key], bool) or kw[key] < lo:
                what = " (the breakpoints t2 and t3 are always knots)" if key == "interior_knots" else ""
                raise InputError(f"optimise.{key}", f"an integer >= {lo}{what}", repr(kw[key]))
        if not isinstance(kw["jit"], bool):
            raise InputError("optimise.jit", "true or false", repr(kw["jit"]))
        return cls(
            str(kw["cost"]),
            weights,
            float(kw["zmp_margin"]),
            limits,
            float(kw["min_vertical_reaction"]),
            int(kw["interior_knots"]),
            float(kw["tol"]),
            int(kw["max_iter"]),
            bool(kw["jit"]),
            float(kw["energy_smoothing"]),
        )


@dataclass(frozen=True)
class TorsoSpline:
    """Cubic Hermite torso over one step, mirrored into the next (see the module docstring).

    Parameters ``p``: for knots 0..K-1 (the last knot is the first mirrored) and axes x, y, z, a
    value (m) and a slope (m/s): ``p[6 k + 2 a]`` and ``p[6 k + 2 a + 1]``.
    """

    knots: tuple[float, ...]
    step_length: float
    step_time: float

    @property
    def n_params(self) -> int:
        """Number of parameters."""
        return 6 * (len(self.knots) - 1)

    def _knot(self, p: ca.SX, k: int) -> list[tuple[ca.SX, ca.SX]]:
        K = len(self.knots) - 1
        if k < K:
            return [(p[6 * k + 2 * a], p[6 * k + 2 * a + 1]) for a in range(3)]
        (x, vx), (y, vy), (z, vz) = self._knot(p, 0)
        return [(x + self.step_length, vx), (-y, -vy), (z, vz)]

    def step0(self, tau: ca.SX, p: ca.SX) -> ca.SX:
        """The hip midpoint in step 0's frame (the right sole at the origin) at step time ``tau``."""
        out = None
        for k in range(len(self.knots) - 2, -1, -1):
            t0, t1 = self.knots[k], self.knots[k + 1]
            h, s = t1 - t0, (tau - t0) / (t1 - t0)
            h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
            a, b = self._knot(p, k), self._knot(p, k + 1)
            piece = ca.vertcat(
                *[h00 * a[i][0] + h10 * h * a[i][1] + h01 * b[i][0] + h11 * h * b[i][1] for i in range(3)]
            )
            out = piece if out is None else ca.if_else(tau < t1, piece, out)
        return out

    def hips(self, t: ca.SX, p: ca.SX) -> ca.SX:
        """The hip midpoint in the world at cycle time ``t`` (step 1 mirrored from step 0)."""
        T = self.step_time
        first = self.step0(t, p)
        second = self.step0(t - T, p)
        mirrored = ca.vertcat(second[0] + self.step_length, -second[1], second[2])
        return ca.if_else(t < T, first, mirrored)

    def basis(self, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, c) with B p + c = (hips, hips', hips'') at each time of ``ts``, stacked (9 N): the torso
        is affine in p (the mirrored last knot adds the step length)."""
        p = ca.SX.sym("p", self.n_params)
        t = ca.SX.sym("t")
        h = self.hips(t, p)
        hd = ca.jacobian(h, t)
        e = ca.vertcat(h, hd, ca.jacobian(hd, t))
        f = ca.Function("B", [t, p], [ca.jacobian(e, p), e])
        rows = [f(ti, np.zeros(self.n_params)) for ti in ts]
        return np.vstack([np.array(B) for B, _ in rows]), np.concatenate([np.array(c).ravel() for _, c in rows])

    def fit(self, gait: GaitParameters) -> np.ndarray:
        """Parameters reproducing the gait's torso splines at the knots (their values, and the
        mean of the left and right slopes: where the paper's pieces kink, the Hermite cannot)."""
        sp = gait.splines()
        p = []
        for t in self.knots[:-1]:
            for name in ("x_t", "y_t", "z_t"):
                s = sp[name]
                before = t - 1e-9 if t > 0 else s.knots[-1] - 1e-9  # at 0: the end of the previous step
                slope = 0.5 * (s(np.array([t]), 1)[0] + s(np.array([before]), 1)[0])
                p += [float(s(np.array([t]))[0]), float(slope)]
        return np.array(p)


def _local_quadratic(t: ca.SX, par: ca.SX) -> ca.SX:
    """The torso about the sample time ``par[9]``: position ``par[0:3]``, velocity, acceleration."""
    dt = t - par[9]
    return par[0:3] + par[3:6] * dt + 0.5 * par[6:9] * dt**2


def torso_spline(problem: Problem, settings: Settings) -> TorsoSpline:
    """Knots at the gait's breakpoints 0, t2, t3, T_step, with ``interior_knots`` in all."""
    g = problem.gait
    base = [0.0, g.t2, g.t3, g.step_time]
    extra = max(0, settings.interior_knots - 2)
    mids = list(np.linspace(g.t3, g.step_time, extra + 2)[1:-1])
    return TorsoSpline(tuple(sorted(base + mids)), g.step_length, g.step_time)


@dataclass
class Result:
    """The outcome of :func:`optimise` (see :meth:`violations`)."""

    status: str
    success: bool
    iterations: int
    wall_time: float
    objective: float
    initial_objective: float
    params: np.ndarray
    initial_params: np.ndarray
    spline: TorsoSpline
    stats: dict[str, object] = field(repr=False)
    grid_violations: list[dict[str, object]] = field(default_factory=list)

    def verify(self, problem: Problem, robot: Robot, settings: Settings, factor: int = 10) -> dict[str, object]:
        """Re-check this result at ``factor`` times the problem's samples (see :func:`verify`)."""
        return verify(problem, settings, self, robot, factor)

    def timings(self) -> dict[str, float]:
        """Seconds spent in function evaluations and in IPOPT (linear solver included)."""
        s = self.stats
        evals = sum(
            float(s.get(f"t_wall_{k}", 0.0)) for k in ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l")
        )
        total = float(s.get("t_wall_total", self.wall_time))
        return {"total": total, "function_evaluations": evals, "solver_and_linear_algebra": total - evals}


class Builder:
    """The NLP of a problem: variables, cost, constraints with their names and bounds."""

    def __init__(self, problem: Problem, robot: Robot | None = None, settings: Settings | None = None) -> None:
        self.problem = problem
        self.robot = robot or models.load(problem.model)
        self.settings = settings or Settings.from_table(problem.optimise, self.robot)
        self.spline = torso_spline(problem, self.settings)
        g, n = problem.gait, problem.samples
        self.t = np.arange(n) * g.cycle_time / n
        self.dt = g.cycle_time / n
        self._polygon_cache: dict[int, tuple[list[np.ndarray], list[np.ndarray]]] = {}

    def build(self) -> tuple[dict[str, ca.MX], np.ndarray, np.ndarray, list[tuple[str, float]]]:
        """(nlp, lbg, ubg, labels): the label of each constraint row is (kind, time)."""
        s, r, g = self.settings, self.robot, self.problem.gait
        p = ca.MX.sym("p", self.spline.n_params)
        J = 0
        rows, lbg, ubg, labels = [], [], [], []
        lower, upper = r.lower.copy(), r.upper.copy()
        for k in (3, 9):
            lower[k] = max(lower[k], self.problem.knee_margin)
        lim = np.array(s.torque_limits)
        for step in (0, 1):
            ts = self.step_times(step)
            # Per sample, the torso enters as its position, velocity and acceleration (linear in p):
            # a local quadratic in time, so the mapped function has 9 inputs to differentiate, not all of p.
            f = motion_function(r, g, step, _local_quadratic, 10)
            m = f.map(f"m{step}", "serial", len(ts), [], [])
            B, c = self.spline.basis(ts)
            H = ca.mtimes(ca.DM(B), p) + ca.DM(c)  # (9 N) x 1: hips, hips', hips'' at each sample
            local = ca.vertcat(ca.reshape(H, 9, len(ts)), ca.DM(ts[None, :]))
            out = dict(zip(f.name_out(), m(ts[None, :], local)))
            tau, qd = out["tau"], out["qd"]
            if s.cost == "torque":
                J += self.dt * ca.sum2(ca.sum1(ca.DM(s.weights) * tau**2))
            else:
                power = ca.sum1(tau * qd)
                J += self.dt * ca.sum2(ca.sqrt(power**2 + s.energy_smoothing**2))
            zmp, fz, q, reach = out["zmp"], out["fz"], out["q"], out["reach"]
            A_all, b_all = self.polygons(step)
            for i, ti in enumerate(ts):
                A, b = A_all[i], b_all[i]
                rows.append(ca.mtimes(ca.DM(A), zmp[:, i]) - ca.DM(b))
                lbg += [-np.inf] * len(b)
                ubg += [-s.zmp_margin] * len(b)
                labels += [("zmp", ti)] * len(b)
                rows += [q[:, i], tau[:, i], reach[:, i], fz[i]]
                lbg += list(lower) + list(-lim) + [0.0, 0.0] + [s.min_vertical_reaction]
                ubg += list(upper) + list(lim) + [np.inf, np.inf] + [np.inf]
                labels += [(f"joint limit {j}", ti) for j in JOINT_NAMES] + [
                    (f"torque limit {j}", ti) for j in JOINT_NAMES
                ]
                labels += [("reach left", ti), ("reach right", ti), ("vertical reaction", ti)]
        nlp = {"x": p, "f": J, "g": ca.vertcat(*rows)}
        return nlp, np.array(lbg), np.array(ubg), labels

    def polygons(self, step: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Edge normals and offsets (A zmp <= b) of the support polygon at each sample of ``step``
        (the feet are fixed, so these are numbers; computed once per step)."""
        if step not in self._polygon_cache:
            t = ca.SX.sym("t")
            w = world_trajectories(self.problem.gait, t, step)
            feet = ca.Function("feet", [t], [w["l_sole"], w["r_sole"], w["double"]])
            A_all, b_all = [], []
            for ti in self.step_times(step):
                l_sole, r_sole, double = (np.array(v).ravel() for v in feet(ti))
                poly = support_polygon(self.problem.support_polygon, step, bool(double[0]), l_sole, r_sole)
                edges = np.roll(poly, -1, axis=0) - poly
                normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1) / np.linalg.norm(edges, axis=1)[:, None]
                A_all.append(normals)
                b_all.append(np.sum(normals * poly, axis=1))
            self._polygon_cache[step] = (A_all, b_all)
        return self._polygon_cache[step]

    def step_times(self, step: int) -> np.ndarray:
        """The sample times (s) of ``step`` (0: right stance, 1: left stance)."""
        return self.t[(self.t >= self.problem.gait.step_time - 1e-12) == bool(step)]


def optimise(
    problem: Problem,
    quiet: bool = False,
    jit: bool | None = None,
    robot: Robot | None = None,
    expand: bool = False,
    compiled: bool = False,
) -> Result:
    """Solve the problem's NLP from the paper's torso splines.

    Args:
        problem: The problem, with its ``[optimise]`` settings.
        quiet: No IPOPT iteration log.
        jit: Compile the NLP's functions (overrides the file's ``optimise.jit``).
        robot: Override the problem's model.
        expand: Expand the NLP into one SX graph before solving (2.5x faster iterations, but
            a longer build: worth it for repeated solves).
        compiled: Evaluate the per-sample functions and their exact derivatives as generated C
            (:mod:`naoopt.optimise_compiled`; compiled once per model and settings, then cached).
    """
    b = Builder(problem, robot)
    nlp, lbg, ubg, labels = b.build()
    use_jit = b.settings.jit if jit is None else jit
    opts: dict[str, object] = {
        "ipopt": {
            "tol": b.settings.tol,
            "max_iter": b.settings.max_iter,
            "print_level": 0 if quiet else 5,
            "sb": "yes",
            "mu_strategy": "adaptive",
            # the quantities are already O(1) in SI units; IPOPT's gradient-based scaling doubled
            # the iterations on the paper's problem (29 -> 15 without it, same optimum)
            "nlp_scaling_method": "none",
        },
        "print_time": False,
        "show_eval_warnings": False,  # IPOPT's trial points where a leg overstretches (NaN): it backtracks
        "expand": expand,
    }
    if use_jit:
        opts.update({"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"], "verbose": False}})
    t_build = time.perf_counter()
    if compiled:
        from . import optimise_compiled

        nlp, extra = optimise_compiled.build(b, len(lbg))
        opts.update(extra)
        opts.update({"calc_lam_p": False, "calc_lam_x": False, "bound_consistency": False, "expand": False})
    solver = ca.nlpsol("torso", "ipopt", nlp, opts)
    t_build = time.perf_counter() - t_build
    p0 = b.spline.fit(problem.gait)
    f0 = float(ca.Function("f", [nlp["x"]], [nlp["f"]])(p0))
    t0 = time.perf_counter()
    sol = solver(x0=p0, lbg=lbg, ubg=ubg)  # IPOPT's log (unless quiet) shows iteration, objective, inf_pr
    wall = time.perf_counter() - t0
    stats = solver.stats()
    p = np.array(sol["x"]).ravel()
    gval = np.array(sol["g"]).ravel()
    viol = np.maximum(lbg - gval, gval - ubg)
    bad = [
        {"constraint": labels[i][0], "t": float(labels[i][1]), "by": float(viol[i])}
        for i in np.flatnonzero(viol > max(1e-6, 10 * b.settings.tol))
    ]
    stats["t_build"] = t_build
    return Result(
        str(stats["return_status"]),
        bool(stats["success"]),
        int(stats["iter_count"]),
        wall,
        float(sol["f"]),
        f0,
        p,
        p0,
        b.spline,
        dict(stats),
        bad,
    )


def verify(
    problem: Problem, settings: Settings, result: Result, robot: Robot, factor: int = VERIFY_FACTOR
) -> dict[str, object]:
    """The optimised gait re-evaluated at ``factor`` times the solver's sample count: the ZMP margin,
    torque, joint and knee limits, reach and vertical reaction between the solver's samples."""
    n = factor * problem.samples
    dense = analyse(problem, robot, samples=n, hips=(result.spline.hips, result.params), check=False)
    q, tau = dense.data["q"], dense.data["tau"]
    lim = np.array(settings.torque_limits)
    reach = np.min(dense.data["reach"], axis=1)
    defined = reach >= 0  # where a leg is out of reach, nothing else is defined
    m = np.where(defined, dense.margins, -np.inf)
    joint_excess = np.maximum(robot.lower - q, q - robot.upper)[defined]
    knee_excess = (problem.knee_margin - q[:, [3, 9]])[defined]
    torque_excess = (np.abs(tau) - lim)[defined]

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
    }


__all__ = ["OPTIONS", "SUPPORTS", "VERIFY_FACTOR", "Builder", "Result", "Settings", "TorsoSpline", "optimise", "verify"]
