"""IPOPT on a layout's NLP (:mod:`~naoopt.optimise.problem.layout`), built once per layout, kernel
and options and kept for the process (:func:`solver`); the check of every row (:func:`all_rows`);
the filter that keeps IPOPT's iteration lines only (the default log of ``naoopt optimise``).
"""

from __future__ import annotations

import re
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

import casadi as ca

from ..kernel.handle import Kernel
from ..problem.functions import derivatives
from ..problem.layout import Built, Layout, graph
from ..problem.settings import Settings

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
    """Filter IPOPT's log on stdout while the block runs.

    Args:
        level: ``"iterations"``: only IPOPT's iteration table reaches stdout (no banner, no
            statistics); ``"verbose"`` or ``"quiet"``: as IPOPT prints it (nothing when the solver
            was built quiet).

    Yields:
        Nothing (stdout is filtered until the block ends, and restored then).
    """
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
    kernel: Kernel,
    settings: Settings,
    quiet: bool = False,
    jit: bool = False,
    expand: bool = False,
    options: dict[str, object] | None = None,
) -> ca.Function:
    """The IPOPT solver of a layout's NLP (built, or the one built before for the same layout,
    kernel and options).

    Args:
        lay: The NLP's layout (:meth:`Builder.layout_for`).
        kernel: The functions it evaluates (:meth:`Builder.kernel`): compiled, with the chain-rule
            derivatives and the Gauss-Newton Hessian, or CasADi's, with its exact Hessian.
        settings: The ``[optimise]`` settings (IPOPT's ``tol`` and ``max_iter``).
        quiet: No IPOPT output (``print_level`` 0; else 5).
        jit: Let CasADi compile the NLP's graph (impractical: minutes).
        expand: Expand the graph into one SX graph (the ``casadi`` evaluator only).
        options: More IPOPT options (e.g. :data:`WARM` for a warm start), over the defaults.

    Returns:
        A ``casadi.Function`` (``nlpsol``) whose parameter ``p`` takes :meth:`Builder.data`.
    """
    extra = dict(options or {})
    key = (lay.key(), kernel.key, quiet, jit, expand, settings.tol, settings.max_iter, repr(sorted(extra.items())))
    return _SOLVERS.get(key, lambda: _build_solver(lay, kernel, settings, quiet, jit, expand, extra))


def _build_solver(lay: Layout, kernel: Kernel, settings: Settings, quiet: bool, jit: bool,
                  expand: bool, extra: dict[str, object]) -> ca.Function:  # fmt: skip
    x, P = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", lay.n_p)
    fns = kernel.functions
    f, g = graph(lay, (fns["nlp_y0"], fns["nlp_y1"]), x, P)
    opts: dict[str, object] = {
        "ipopt": {
            "tol": settings.tol,
            "max_iter": settings.max_iter,
            "print_level": 0 if quiet else 5,
            "sb": "yes",
            "mu_strategy": "adaptive",
            # the quantities are already O(1) in SI units; IPOPT's gradient-based scaling took more
            # iterations to the same optimum (see the benchmarks page)
            "nlp_scaling_method": "none",
            **extra,
        },
        "print_time": False,
        "show_eval_warnings": False,  # IPOPT's trial points where a leg overstretches (NaN): it backtracks
        "expand": expand,
    }
    if jit:
        opts.update({"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"], "verbose": False}})
    if kernel.evaluator == "compiled":
        opts.update(derivatives(lay, fns, g.shape[0]))
        opts.update({"calc_lam_p": False, "calc_lam_x": False, "bound_consistency": False, "expand": False})
    return ca.nlpsol("torso", "ipopt", {"x": x, "p": P, "f": f, "g": g}, opts)


_ROWS = Built()


def all_rows(lay: Layout, kernel: Kernel) -> ca.Function:
    """The objective and every row of a layout's NLP (the working set's check).

    Args:
        lay: The NLP's layout.
        kernel: The functions it evaluates (:meth:`Builder.kernel`).

    Returns:
        A ``casadi.Function`` (x, p) -> (f, g), built once per layout and kernel.
    """

    def build() -> ca.Function:
        x, P = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", lay.n_p)
        fns = kernel.functions
        return ca.Function("rows", [x, P], list(graph(lay, (fns["nlp_y0"], fns["nlp_y1"]), x, P)))

    return _ROWS.get((lay.key(), kernel.key), build)
