"""Re-planning at the step rate: one solver kept, re-solved warm after a change of the gait.

A :class:`Planner` is built once for a problem (its first, cold solve included). ``replan``
changes the step length, the step time (the lift-off ``t2`` and apex ``t3`` in proportion, so
that the samples keep their phases) or fixes the torso's start state, and solves again from the
last solution: its point (the torso's forward knots scaled with the step length, its slopes with
the step time), its multipliers and its working set of rows (:mod:`~naoopt.optimise.solvers.working_set`),
with the Gauss-Newton SQP (:mod:`~naoopt.optimise.solvers.sqp`: an active-set method keeps the last
active set; IPOPT, an interior-point method, walked 20-50 iterations from the same start), IPOPT
taking over where it does not converge. The NLP's structure does not change, so the layout and
the compiled functions of the first solve are reused and only their numbers are new.
Every re-plan's result is checked like a full
solve's: every row of the full problem on the solver's grid (``Result.grid_violations``), and on
request the dense re-check between the samples (:meth:`Planner.verify`).

The printed gait (``source = "published"``) fixes the step length and time, so a planner works on
its gait solved from the constraints (Eqs. A.1-A.2, ``source = "constraints"``; the same gait to
~1e-4 m).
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
from .rounds import evaluator_of, solve


class Planner:
    """Built once for ``problem``; :meth:`replan` re-solves after a change (see the module docstring).

    Attributes:
        problem: The problem of the last plan.
        result: The last plan's :class:`~naoopt.optimise.Result`.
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
        self.result: Result = solve(b, b.start(), self.evaluator, layouts=self._layouts)  # type: ignore[arg-type]
        if not self.result.success:
            raise InputError("problem", "a problem whose first solve succeeds", self.result.status)

    def replan(
        self,
        step_length: float | None = None,
        step_time: float | None = None,
        start: tuple[object, object] | None = None,
    ) -> Result:
        """Solve again after a change, warm-started from the last plan.

        Args:
            step_length: The new step length L (m).
            step_time: The new step time (s); the lift-off and apex times scale with it.
            start: ``(position, velocity)`` of the hip midpoint at the cycle's start (3 each, m and
                m/s, in the problem's world frame: the right sole at (0, -w, 0)); the torso's first
                knot is fixed to it (and so, by the mirrored periodicity, its last).

        Returns the new plan (also :attr:`result`); ``stats["t_replan"]`` is the whole call's time
        (s), ``stats["rounds"]`` the working set's rounds.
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
        last = self.result
        x0 = np.array(last.stats["x"], dtype=float)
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
        warm = {"lam_g": last.stats["lam_g"], "lam_x": last.stats["lam_x"]}
        r = solve(b, x0, self.evaluator, keep=np.asarray(last.stats["keep"]), warm=warm, lbx=lbx, ubx=ubx,
                  first="sqp", layouts=self._layouts)  # type: ignore[arg-type]  # fmt: skip
        r.stats["t_replan"] = time.perf_counter() - t0
        self.problem, self.result = problem, r
        return r

    def verify(self) -> dict[str, object]:
        """The dense re-check of the last plan (:func:`~naoopt.optimise.result.verification`), as ``naoopt
        optimise`` makes it (about a second: it is not part of a re-plan's time)."""
        return self.result.verify(self.problem, self.robot, self.settings)
