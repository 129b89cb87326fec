"""A Gauss-Newton SQP for solves that start next to their answer: re-plans and a working set's
later rounds.

Each iteration evaluates the NLP's values and derivatives in one compiled call, solves a QP on the
rows within reach of the step (:mod:`~naoopt.optimise.solvers.qp`) and takes a full step unless the
l1 merit function rises; the method and its convergence are on the documentation's optimisation page.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache, wraps
from typing import ParamSpec, TypeVar

import numpy as np
import scipy.sparse as sps
from threadpoolctl import ThreadpoolController

from ...errors import InputError
from ..kernel.handle import Kernel
from ..problem.functions import step_function
from ..problem.layout import Built, Layout
from . import qp
from .qp import BIG

Args = ParamSpec("Args")
R = TypeVar("R")

#: Iterations at most of a solve.
MAX_ITER = 40
#: The solve has converged when what is left of the variables is below this fraction of the
#: largest (1 + max |x|).
STEP_TOL = 2e-6
#: A row joins the QP when its slack is below this many times the change the last step made to it.
REACH = 2.0
RETRIES = 20  # QPs an iteration may take for the rows its steps break
FEASIBLE = 1e-8  # the largest violation of a held row at an answer (the rows' own units)


@dataclass
class SqpResult:
    """The outcome of :func:`solve`: the point, its multipliers (rows, variables), iterations.

    Attributes:
        x: The last point, ``lay.n_x`` variables.
        lam_g: The held rows' multipliers (DAQP's signs: > 0 at an upper bound, < 0 at a lower one).
        lam_x: The variables' bounds' multipliers.
        f: The objective at ``x``.
        iterations: The iterations taken.
        success: Whether it converged (with every held row within :data:`FEASIBLE`).
        status: ``"Solve_Succeeded"`` (IPOPT's name), ``"Maximum_Iterations_Exceeded"``,
            ``"QP rows did not settle"`` or ``"QP failed (DAQP exit flag <flag>)"``.
        qp_rows: The rows each iteration's QP held.
        times: Where the time went (s): ``evaluations`` (the compiled evaluations) and ``qp`` (the
            QPs, their setup included).
    """

    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray
    f: float
    iterations: int
    success: bool
    status: str
    qp_rows: list[int] = field(default_factory=list)
    times: dict[str, float] = field(default_factory=dict)


class _Step:
    """(x, p) -> (f, grad, g, J, H) of a layout in one call, with J and H as scipy matrices."""

    def __init__(self, lay: Layout, kernel: Kernel) -> None:
        self.fn, J_sp, H_sp = step_function(lay, kernel.functions)
        self.H_index = (np.array(H_sp.row()), np.array(H_sp.colind()), H_sp.shape)
        # J's nonzeros come in CasADi's column order: its CSR pattern and the permutation into it
        # once (sorting them at every call cost a CSC matrix and its conversion)
        ones = sps.csc_matrix((np.arange(1.0, J_sp.nnz() + 1), J_sp.row(), J_sp.colind()), shape=J_sp.shape).tocsr()
        self.J_csr = (ones.indices, ones.indptr, J_sp.shape)
        self.J_order = ones.data.astype(np.int64) - 1
        rows, colind, _ = self.H_index
        self.H_at = (rows, np.repeat(np.arange(H_sp.size2()), np.diff(colind)))  # upper triangle
        # evaluated in place on numpy arrays (CasADi's buffer interface: no conversions)
        self.args = [np.zeros(self.fn.nnz_in(i)) for i in range(2)]
        self.res = [np.zeros(self.fn.nnz_out(i)) for i in range(5)]
        self.buffer, self.run = self.fn.buffer()
        for i, a in enumerate(self.args):
            self.buffer.set_arg(i, memoryview(a))
        for i, r in enumerate(self.res):
            self.buffer.set_res(i, memoryview(r))

    def __call__(
        self, x: np.ndarray, P: np.ndarray
    ) -> tuple[float, np.ndarray, np.ndarray, sps.csr_matrix, np.ndarray]:
        self.args[0][:] = x
        self.args[1][:] = P
        self.run()
        f, grad, g, J, H = self.res
        indices, indptr, shape = self.J_csr
        Jr = sps.csr_matrix((J[self.J_order], indices, indptr), shape=shape)
        Hd = np.zeros(self.H_index[2])
        Hd[self.H_at] = H
        Hd.T[self.H_at] = H  # the lower triangle (the diagonal written twice, the same)
        return float(f[0]), grad.copy(), g.copy(), Jr, Hd

    def blocks_from(self, n_global: int) -> int:
        """``n_global`` if the Hessian's pattern couples no two of the 6-wide blocks after it (the
        factor's premise, :class:`~naoopt.optimise.solvers.qp.BlockFactor`), else the whole size (no blocks)."""
        rows, colind, (n, _) = self.H_index
        cols = np.repeat(np.arange(n), np.diff(colind))
        local = (rows >= n_global) & (cols >= n_global)
        apart = (rows[local] - n_global) // 6 != (cols[local] - n_global) // 6
        return n if (n - n_global) % 6 or apart.any() else n_global


_STEPS = Built()


def _violation(g: np.ndarray, lbg: np.ndarray, ubg: np.ndarray) -> np.ndarray:
    return np.maximum(np.maximum(lbg - g, g - ubg), 0.0)


def prepare(lay: Layout, kernel: Kernel) -> None:
    """Build the compiled step of a layout (kept for the process: :data:`_STEPS`) ahead of a :func:`solve`.

    Args:
        lay: The NLP's layout.
        kernel: The compiled kernel it evaluates (:meth:`Builder.kernel`).

    Raises:
        InputError: ``lay`` is not a layout, or ``kernel`` not a compiled kernel.
    """
    if not isinstance(lay, Layout):
        raise InputError("lay", "a naoopt.optimise.problem.layout.Layout", type(lay).__name__)
    _step(lay, kernel)


def _step(lay: Layout, kernel: Kernel) -> _Step:
    if not isinstance(kernel, Kernel) or kernel.evaluator != "compiled":
        got = kernel.evaluator if isinstance(kernel, Kernel) else type(kernel).__name__
        raise InputError("kernel", "the compiled kernel (Builder.kernel('compiled'))", got)
    return _STEPS.get((lay.key(), kernel.key), lambda: _Step(lay, kernel))


@cache
def _blas() -> ThreadpoolController:
    return ThreadpoolController()


def _one_blas_thread(f: Callable[Args, R]) -> Callable[Args, R]:
    """``f`` with numpy's and scipy's BLAS on one thread: the SQP's matrices are small, and
    OpenBLAS's threads, spinning on after each call, took the core the kernel's evaluation runs on
    (slower QPs and evaluations: see the benchmarks page)."""

    @wraps(f)
    def limited(*args: Args.args, **kwargs: Args.kwargs) -> R:
        with _blas().limit(limits=1, user_api="blas"):
            return f(*args, **kwargs)

    return limited


@dataclass(frozen=True)
class Bounds:
    """The bounds of an SQP's held rows and of its variables.

    Attributes:
        lbg: Lower bounds of the held rows, one per row of the layout's ``keep``.
        ubg: Upper bounds of the held rows.
        lbx: Lower bounds of the variables (None: none).
        ubx: Upper bounds of the variables (None: none).
    """

    lbg: np.ndarray
    ubg: np.ndarray
    lbx: np.ndarray | None = None
    ubx: np.ndarray | None = None


@dataclass(frozen=True)
class SqpOptions:
    """How the SQP runs and reports.

    Attributes:
        printer: Gets a header and a line per iteration (objective, largest violation, step, QP
            rows, step length), as IPOPT's iteration table does (None: nothing printed).
        max_iter: Iterations at most (capped at :data:`MAX_ITER`).
        n_global: The variables before the split's 6-wide wrench blocks (None: all of them;
            taken as all where the Hessian's pattern couples two blocks).
    """

    printer: Callable[[str], None] | None = None
    max_iter: int = MAX_ITER
    n_global: int | None = None


@_one_blas_thread
def solve(
    lay: Layout,
    kernel: Kernel,
    P: np.ndarray,
    x0: np.ndarray,
    bounds: Bounds,
    lam_g: np.ndarray | None = None,
    options: SqpOptions = SqpOptions(),
) -> SqpResult:
    """Run the Gauss-Newton SQP on a layout's NLP; numpy's BLAS runs on one thread meanwhile.

    Each iteration solves the QP on the rows within :data:`REACH` of the step (rows it breaks join
    it, up to :data:`RETRIES` times), then takes the full step unless the l1 merit function rises
    (halved, 12 trials at most). The convergence is linear: the solve stops when what is left of the
    variables, estimated as rate / (1 - rate) times the last full step, is below :data:`STEP_TOL` of
    the largest (1 + max |x|) and every held row holds to :data:`FEASIBLE`. Where it does not
    converge, the caller falls back to IPOPT.

    Args:
        lay: The NLP's layout.
        kernel: The compiled kernel it evaluates (:meth:`Builder.kernel`).
        P: The NLP's numbers, ``lay.n_p`` (:meth:`Builder.data`).
        x0: The start, ``lay.n_x`` variables (the torso's Hermite values and slopes, m and m/s,
            the free swing's likewise, then the split's wrenches, N and N m), clipped to the
            variables' bounds.
        bounds: The held rows' bounds and the variables' (:class:`Bounds`).
        lam_g: The held rows' multipliers of a warm start, in DAQP's signs (default: zeros;
            those below 1e-6 of the largest, an interior point's inactive rows, are dropped).
        options: The iteration log, the iteration limit and the wrench blocks (:class:`SqpOptions`).

    Returns:
        The :class:`SqpResult`: the point, the multipliers, the objective, the iterations, whether
            it converged and why not, the QPs' rows and where the time went.

    Raises:
        InputError: A vector of the wrong size (named), or not a compiled kernel.
    """
    if not isinstance(bounds, Bounds):
        raise InputError("bounds", "a naoopt.optimise.solvers.sqp.Bounds", type(bounds).__name__)
    lbg, ubg, lbx, ubx = bounds.lbg, bounds.ubg, bounds.lbx, bounds.ubx
    printer, max_iter, n_global = options.printer, options.max_iter, options.n_global
    sizes = {"P": (P, lay.n_p), "x0": (x0, lay.n_x), "bounds.lbg": (lbg, len(lay.keep)),
             "bounds.ubg": (ubg, len(lay.keep)), "bounds.lbx": (lbx, lay.n_x), "bounds.ubx": (ubx, lay.n_x),
             "lam_g": (lam_g, len(lay.keep))}  # fmt: skip
    for name, (v, size) in sizes.items():
        if v is not None and np.shape(v) != (size,):
            raise InputError(name, f"{size} numbers (the layout's)", f"shape {np.shape(v)}")
    step = _step(lay, kernel)
    n, m = lay.n_x, len(lay.keep)
    n_global = n if n_global is None else step.blocks_from(int(n_global))
    lbx = np.full(n, -np.inf) if lbx is None else np.asarray(lbx, dtype=float)
    ubx = np.full(n, np.inf) if ubx is None else np.asarray(ubx, dtype=float)
    x = np.clip(np.asarray(x0, dtype=float), lbx, ubx)
    lam = np.zeros(m) if lam_g is None else np.asarray(lam_g, dtype=float).copy()
    lam[np.abs(lam) <= 1e-6 * max(1.0, float(np.max(np.abs(lam), initial=0.0)))] = (
        0.0  # an interior point's inactive rows
    )
    lam_x = np.zeros(n)
    d_last: np.ndarray | None = None
    last = np.inf
    times = {"evaluations": 0.0, "qp": 0.0}
    clock = time.perf_counter()
    f, grad, g, J, H = step(x, P)
    times["evaluations"] += time.perf_counter() - clock
    qp_rows: list[int] = []
    if printer:
        printer("iter    objective    inf_pr   ||d||   qp rows  alpha  (Gauss-Newton SQP)")
        printer(f"{0:4d}  {f:.7e} {float(np.max(_violation(g, lbg, ubg), initial=0.0)):.2e}")
    max_iter = min(MAX_ITER, max_iter)
    for it in range(1, max_iter + 1):
        slack = np.minimum(g - lbg, ubg - g)
        # the rows the last step moved to within REACH times its own move of their bound (first: the
        # active and the violated ones)
        moved = REACH * np.abs(J @ d_last) if d_last is not None else np.zeros(m)
        rows = np.flatnonzero((slack <= moved) | (lam != 0))
        dual = np.concatenate([lam_x, lam[rows]])
        for retry in range(RETRIES + 1):  # the QP on the rows within reach; rows it breaks join it
            if retry == RETRIES:
                return SqpResult(x, lam, lam_x, f, it, False, "QP rows did not settle", qp_rows, times)
            A = J[rows]
            bu = np.concatenate([np.minimum(ubx - x, BIG), np.minimum(ubg[rows] - g[rows], BIG)])
            bl = np.concatenate([np.maximum(lbx - x, -BIG), np.maximum(lbg[rows] - g[rows], -BIG)])
            clock = time.perf_counter()
            # a retry's guess is the last QP's answer, which breaks the joined rows: DAQP at once
            d, flag, info = qp.solve(H, grad, A, bu, bl, dual, n_global, guess=retry == 0)
            times["qp"] += time.perf_counter() - clock
            if flag < 1 or not np.all(np.isfinite(d)):
                return SqpResult(x, lam, lam_x, f, it, False, f"QP failed (DAQP exit flag {flag})", qp_rows, times)
            lin = g + J @ d
            broken = np.setdiff1d(np.flatnonzero(_violation(lin, lbg, ubg) > 1e-9 * (1 + np.abs(lin))), rows)
            if not broken.size:
                break
            # the broken rows join, with every row this step moves to within REACH times its move
            # of its bound (fewer retries: each costs DAQP a new factor of its active set); the next
            # QP starts from this one's active set
            near = np.flatnonzero(np.minimum(lin - lbg, ubg - lin) <= REACH * np.abs(lin - g))
            joined = np.union1d(np.union1d(rows, broken), near)
            lam_rows = np.zeros(joined.size)
            lam_rows[np.searchsorted(joined, rows)] = info["lam"][n:]
            dual = np.concatenate([info["lam"][:n], lam_rows])
            rows = joined
        qp_rows.append(int(rows.size))
        dual = np.asarray(info["lam"], dtype=float)
        lam_x = dual[:n]
        lam = np.zeros(m)
        lam[rows] = dual[n:]
        # l1 merit with a penalty above the multipliers: a full step unless it does not decrease
        mu = 2.0 * max(1.0, float(np.max(np.abs(lam), initial=0.0)))
        merit0 = f + mu * float(np.sum(_violation(g, lbg, ubg)))
        t = 1.0
        for _ in range(12):
            xt = x + t * d
            clock = time.perf_counter()
            ft, gradt, gt, Jt, Ht = step(xt, P)
            times["evaluations"] += time.perf_counter() - clock
            if np.isfinite(ft) and ft + mu * float(np.sum(_violation(gt, lbg, ubg))) <= merit0 + 1e-12 * abs(merit0):
                break
            if t == 1.0 and np.isfinite(ft) and np.max(np.abs(d)) < 1e-4:  # next to the answer: the merit is round-off
                break
            t *= 0.5
        x, f, grad, g, J, H = xt, ft, gradt, gt, Jt, Ht
        full = float(np.max(np.abs(d)))  # the QP's step: what convergence is judged on (not a shortened one)
        rate = min(0.9, full / last) if np.isfinite(last) and last > 0 else 0.9
        d_last, last = t * d, full
        # linear convergence: what is left is about rate / (1 - rate) of the last step
        if printer:
            viol = float(np.max(_violation(g, lbg, ubg), initial=0.0))
            printer(f"{it:4d}  {f:.7e} {viol:.2e} {full:.2e} {rows.size:8d}  {t:.2e}")
        small = t == 1.0 and rate / (1.0 - rate) * last <= STEP_TOL * (1.0 + float(np.max(np.abs(x))))
        if small and float(np.max(_violation(g, lbg, ubg), initial=0.0)) <= FEASIBLE:
            return SqpResult(x, lam, lam_x, f, it, True, "Solve_Succeeded", qp_rows, times)
    return SqpResult(x, lam, lam_x, f, max_iter, False, "Maximum_Iterations_Exceeded", qp_rows, times)
