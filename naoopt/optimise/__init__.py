"""The optimisation stage: the minimum-torque torso under ZMP limits, its compiled derivatives,
and the dense verification of a solution.

Modules, in the order data flows: :mod:`~naoopt.optimise.settings` (the ``[optimise]`` table) ->
:mod:`~naoopt.optimise.torso` and :mod:`~naoopt.optimise.swing` (the Hermite torso and swing) ->
:mod:`~naoopt.optimise.kernel` (the per-sample function of a model, shared by every problem) and
:mod:`~naoopt.optimise.library` (it as compiled C, one library per model) ->
:mod:`~naoopt.optimise.samples` (its outputs and the constraint rows on them) ->
:mod:`~naoopt.optimise.nlp` (a problem's numbers) -> :mod:`~naoopt.optimise.layout` (the NLP's
structure and parameters) and :mod:`~naoopt.optimise.compiled` (its chain-rule derivatives) ->
:mod:`~naoopt.optimise.working_set` (which rows a solve holds) -> :mod:`~naoopt.optimise.qp` (the
SQP's QP) -> :mod:`~naoopt.optimise.sqp` (the Gauss-Newton SQP) and :mod:`~naoopt.optimise.ipopt`
(IPOPT on the same NLP) -> :mod:`~naoopt.optimise.solve` (the working set's rounds, by either) and
:mod:`~naoopt.optimise.planner` (warm re-planning) -> :mod:`~naoopt.optimise.result`,
whose re-check is :mod:`~naoopt.optimise.verify`.
"""

from __future__ import annotations

from ..gait import SUPPORTS, local_quadratic
from .nlp import Builder
from .planner import Planner
from .result import Result
from .settings import OPTIONS, Settings
from .solve import EVALUATORS, optimise
from .swing import SwingSpline
from .torso import TorsoSpline, torso_spline
from .verify import VERIFY_FACTOR, dense_failures, verify

__all__ = [
    "OPTIONS",
    "SUPPORTS",
    "VERIFY_FACTOR",
    "Builder",
    "EVALUATORS",
    "Planner",
    "Result",
    "Settings",
    "SwingSpline",
    "TorsoSpline",
    "dense_failures",
    "local_quadratic",
    "optimise",
    "torso_spline",
    "verify",
]
