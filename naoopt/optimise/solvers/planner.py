"""Re-planning at the step rate: a :class:`Planner` keeps a problem's layout and compiled functions
and re-solves warm, with the Gauss-Newton SQP, after a change of the step length, the step time or
the torso's start state (the documentation's optimisation page, "Re-planning").
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ... import models
from ...errors import InputError
from ...gait import Problem
from ...models import Robot
from ..problem.builder import Builder
from ..problem.settings import Settings
from ..result.result import Result
from .rounds import SolveOptions, Start, evaluator_of, solve


class Planner:
    """Built once for a problem (its first, cold solve included); :meth:`replan` re-solves after a change.

    The printed gait (``source = "published"``) fixes the step length and time, so a planner works
    on its gait solved from the constraints (Eqs. A.1-A.2, ``source = "constraints"``; the same
    gait to ~1e-4 m). The NLP's structure does not change with a re-plan, so the layout and the
    compiled functions of the first solve are reused and only their numbers are new.

    Args:
        problem: The problem (:class:`naoopt.gait.Problem`).
        robot: The model (default: the problem's).
        settings: The ``[optimise]`` settings (default: the problem's table).
        evaluator: ``"compiled"`` (default) or ``"casadi"`` (IPOPT only).

    Attributes:
        problem: The problem of the last plan (its gait from the constraints).
        result: The last plan's :class:`~naoopt.optimise.Result`.
        robot: The model.
        settings: The settings.
        evaluator: The evaluator.

    Raises:
        InputError: ``problem`` is not a :class:`naoopt.gait.Problem`, the evaluator is unknown,
            the settings are invalid, or the first solve does not succeed.
    """

    def __init__(
        self,
        problem: Problem,
        robot: Robot | None = None,
        settings: Settings | None = None,
        evaluator: str = "compiled",
    ) -> None:
        if not isinstance(problem, Problem):
            raise InputError("problem", "a naoopt.gait.Problem", type(problem).__name__)
        self.evaluator = evaluator_of(evaluator, None)
        self.robot = robot or models.load(problem.model)
        self.settings = settings or Settings.from_table(problem.optimise, self.robot)
        gait = problem.gait if problem.gait.source == "constraints" else replace(problem.gait, source="constraints")
        self.problem = replace(problem, gait=gait)
        b = Builder(self.problem, self.robot, self.settings)
        self._layouts: dict[object, object] = {}  # the layouts of the plans (one structure)
        self.result: Result = solve(b, b.start(), SolveOptions(evaluator=self.evaluator), layouts=self._layouts)
        if not self.result.success:
            raise InputError("problem", "a problem whose first solve succeeds", self.result.status)

    def replan(
        self,
        step_length: float | None = None,
        step_time: float | None = None,
        start: tuple[object, object] | None = None,
    ) -> Result:
        """Solve again after a change, warm-started from the last plan.

        The last plan's point is the start, its torso's forward knots scaled with the step length
        and its slopes with the inverse of the step time, with its multipliers and working set;
        the Gauss-Newton SQP solves, IPOPT taking over where it does not converge. The result is
        checked like a full solve's: every row of the full problem on the solver's grid.

        Args:
            step_length: The new step length L (m; default: unchanged).
            step_time: The new step time (s; default: unchanged); the lift-off t2 and apex t3 scale
                with it, so that the samples keep their phases.
            start: ``(position, velocity)`` of the hip midpoint at the cycle's start (3 each, m and
                m/s, in the problem's world frame: the right sole at (0, -w, 0)); the torso's first
                knot is fixed to it (and so, by the mirrored periodicity, its last). Default: free.

        Returns:
            The new plan (also :attr:`result`); its ``stats.t_replan`` is the whole call's time (s),
                ``stats.rounds`` the working set's rounds.

        Raises:
            InputError: ``start`` is not two triples of finite numbers, or the change alters the
                number of variables.
        """
        t0 = time.perf_counter()
        g = self.problem.gait
        changes: dict[str, float] = {}
        if step_length is not None:
            changes["step_length"] = float(step_length)
        if step_time is not None:
            k = float(step_time) / g.step_time
            changes.update(step_time=float(step_time), t2=g.t2 * k, t3=g.t3 * k)
        problem = replace(self.problem, gait=replace(g, **changes)) if changes else self.problem
        b = Builder(problem, self.robot, self.settings)
        lbx = ubx = None
        if start is not None:
            pos, vel = (np.asarray(v, dtype=float).ravel() for v in start)
            if pos.shape != (3,) or vel.shape != (3,) or not (np.all(np.isfinite(pos)) and np.all(np.isfinite(vel))):
                raise InputError("start", "(position, velocity): 3 finite numbers each (m, m/s)", repr(start))
            lbx, ubx = np.full(b.n_params, -np.inf), np.full(b.n_params, np.inf)
            fixed = np.ravel(np.column_stack([pos, vel]))  # x, x', y, y', z, z' (the first knot's order)
            lbx[:6] = ubx[:6] = fixed
        last = self.result.stats
        x0 = np.array(last.x, dtype=float)
        if x0.shape != (b.n_params,):
            raise InputError("replan", f"a change that keeps the {x0.size} variables", str(b.n_params))
        # the predictor: the torso's forward knots scale with the step length, every slope with
        # the inverse of the step time
        n_t, old = b.spline.n_params, self.problem.gait
        x0[0:n_t:6] *= problem.gait.step_length / old.step_length
        x0[1:n_t:6] *= problem.gait.step_length / old.step_length
        for a in range(3):
            x0[2 * a + 1 : n_t : 6] *= old.step_time / problem.gait.step_time
        if lbx is not None:
            x0[:6] = lbx[:6]
        warm = Start(keep=np.asarray(last.keep), lam_g=last.lam_g, lam_x=last.lam_x, lbx=lbx, ubx=ubx)
        r = solve(b, x0, SolveOptions(evaluator=self.evaluator, first="sqp"), warm, layouts=self._layouts)
        r.stats.t_replan = time.perf_counter() - t0
        self.problem, self.result = problem, r
        return r

    def verify(self) -> dict[str, object]:
        """The dense re-check of the last plan (:func:`~naoopt.optimise.verify`), as ``naoopt optimise``
        makes it (not part of a re-plan's time).

        Returns:
            The re-check's figures (:func:`~naoopt.optimise.verify`).
        """
        return self.result.verify(self.problem, self.robot, self.settings)
