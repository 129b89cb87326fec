"""IPOPT on a layout's NLP (:mod:`~naoopt.optimise.problem.layout`), built once per layout, model,
evaluator and options and kept for the process, and the check of every row; the filter that
keeps IPOPT's iteration lines only (the default log of ``naoopt optimise``).

Evaluators: ``"compiled"`` evaluates the per-sample kernel as compiled C, one library per model
(:mod:`~naoopt.optimise.kernel.sources`), with the chain-rule derivatives and the Gauss-Newton Hessian of
:mod:`~naoopt.optimise.problem.functions`; ``"casadi"`` evaluates the same NLP with CasADi's virtual machine
and its exact AD Hessian (the reference: both reach the same optimum).
"""

from __future__ import annotations

import re
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

import casadi as ca

from ...models import Robot
from ..kernel import sources as library
from ..problem.functions import derivatives
from ..problem.layout import Built, Layout, graph
from ..problem.settings import Settings

_SOLVERS = Built()  # one per layout, model, evaluator and options


def kernel(robot: Robot, evaluator: str) -> dict[str, ca.Function]:
    """The model's kernel functions as the evaluator runs them: compiled, or CasADi's."""
    return library.functions(robot) if evaluator == "compiled" else library.symbolic(robot)


#: IPOPT's iteration table (its header and rows): what the log keeps unless verbose.
_ITERATION = re.compile(r"^\s*(iter\s+objective|\d+[rR]?\s+[-+0-9.eE]+\s)")
_SOLVERS = Built()  # one per layout, model, evaluator and options


class _IterationLines:
    """A stand-in for ``sys.stdout`` that passes IPOPT's iteration lines only."""

    def __init__(self, out: TextIO) -> None:
        self.out, self.buffer = out, ""

    def write(self, text: str) -> int:
        self.buffer += text
        *lines, self.buffer = self.buffer.split("\n")
        for line in lines:
            if _ITERATION.match(line):
                self.out.write(line + "\n")
        return len(text)

    def flush(self) -> None:
        self.out.flush()


@contextmanager
def ipopt_log(level: str) -> Iterator[None]:
    """``"iterations"``: only IPOPT's iteration table reaches stdout (no banner, no statistics);
    ``"verbose"`` or ``"quiet"``: as IPOPT prints it (nothing when quiet)."""
    if level != "iterations":
        yield
        return
    old = sys.stdout
    sys.stdout = _IterationLines(old)  # type: ignore[assignment]
    try:
        yield
    finally:
        sys.stdout = old


#: IPOPT's options of a warm start (a re-plan, a working set's next round): the multipliers of the
#: last solution are kept and its point is barely pushed into the interior.
WARM = {
    "warm_start_init_point": "yes",
    "warm_start_bound_push": 1e-9,
    "warm_start_bound_frac": 1e-9,
    "warm_start_slack_bound_push": 1e-9,
    "warm_start_slack_bound_frac": 1e-9,
    "warm_start_mult_bound_push": 1e-9,
    "mu_init": 1e-6,
}


def solver(
    lay: Layout,
    robot: Robot,
    settings: Settings,
    evaluator: str = "compiled",
    quiet: bool = False,
    jit: bool = False,
    expand: bool = False,
    options: dict[str, object] | None = None,
) -> ca.Function:
    """The IPOPT solver of layout ``lay`` (built, or the one built before for the same layout,
    model, evaluator and options). Its parameter ``p`` takes :meth:`Builder.data`."""
    extra = dict(options or {})
    key = (lay.key(), robot.parameter_hash, evaluator, quiet, jit, expand, settings.tol, settings.max_iter,
           repr(sorted(extra.items())))  # fmt: skip
    return _SOLVERS.get(key, lambda: _build_solver(lay, robot, settings, evaluator, quiet, jit, expand, extra))


def _build_solver(lay: Layout, robot: Robot, settings: Settings, evaluator: str, quiet: bool, jit: bool,
                  expand: bool, extra: dict[str, object]) -> ca.Function:  # fmt: skip
    x, P = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", lay.n_p)
    fns = kernel(robot, evaluator)
    f, g = graph(lay, (fns["nlp_y0"], fns["nlp_y1"]), x, P)
    opts: dict[str, object] = {
        "ipopt": {
            "tol": settings.tol,
            "max_iter": settings.max_iter,
            "print_level": 0 if quiet else 5,
            "sb": "yes",
            "mu_strategy": "adaptive",
            # the quantities are already O(1) in SI units; IPOPT's gradient-based scaling doubled
            # the iterations on the paper's problem (29 -> 15 without it, same optimum)
            "nlp_scaling_method": "none",
            **extra,
        },
        "print_time": False,
        "show_eval_warnings": False,  # IPOPT's trial points where a leg overstretches (NaN): it backtracks
        "expand": expand,
    }
    if jit:
        opts.update({"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"], "verbose": False}})
    if evaluator == "compiled":
        opts.update(derivatives(lay, fns, g.shape[0]))
        opts.update({"calc_lam_p": False, "calc_lam_x": False, "bound_consistency": False, "expand": False})
    return ca.nlpsol("torso", "ipopt", {"x": x, "p": P, "f": f, "g": g}, opts)


_ROWS = Built()


def all_rows(lay: Layout, robot: Robot, evaluator: str = "compiled") -> ca.Function:
    """(x, p) -> (f, g): the objective and every row of layout ``lay`` (the working set's check)."""

    def build() -> ca.Function:
        x, P = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", lay.n_p)
        fns = kernel(robot, evaluator)
        return ca.Function("rows", [x, P], list(graph(lay, (fns["nlp_y0"], fns["nlp_y1"]), x, P)))

    return _ROWS.get((lay.key(), robot.parameter_hash, evaluator), build)
