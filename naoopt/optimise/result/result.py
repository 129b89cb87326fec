"""The outcome of a solve: status, iterations, timings, the torso parameters and what was violated."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...gait import Problem
from ...models import Robot
from ..problem.settings import Settings
from ..problem.swing import SwingSpline
from ..problem.torso import TorsoSpline
from .verification import VERIFY_FACTOR, verify


@dataclass
class Result:
    """The outcome of :func:`optimise`: ``params`` are the torso's (and free swing's) parameters,
    ``wrenches`` the double-support split's variables."""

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
    swing: SwingSpline | None = None
    #: The other sole's wrench at each double-support sample (n x 6: force, moment about its
    #: origin; N, N m; the split's variables), in sample order; empty without the split.
    wrenches: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))

    def motion(self) -> dict[str, object]:
        """The optimised torso (and free swing) as :func:`naoopt.gait.analyse` takes them:
        ``analyse(problem, robot, **result.motion())``."""
        return {"hips": (self.spline.hips, self.params), "swing": None if self.swing is None else self.swing.path}

    def verify(
        self, problem: Problem, robot: Robot, settings: Settings, factor: int = VERIFY_FACTOR
    ) -> dict[str, object]:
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
