"""A Gauss-Newton SQP for solves that start next to their answer: re-plans and a working set's
later rounds.

IPOPT is an interior-point method: from a point next to the optimum, after a centimetre's change
of the step length, it still walks the barrier path (20-50 iterations measured). An SQP with an
active-set QP takes the solution's active set with it. Each iteration here evaluates the NLP's
gradient, constraint rows and Jacobian and the Gauss-Newton Hessian in one compiled call
(:mod:`~naoopt.optimise.compiled`), and solves

    min_d  1/2 d^T H d + grad^T d   s.t.  lbg - g <= J d <= ubg - g,  lbx - x <= d <= ubx - x,

holding only the rows within reach of the step (their slack below ``REACH`` times the change the
last step made to them, or active): the others are checked on the linearisation after the QP and
join it when it breaks them, with every row that step moves near its bound. The QP is solved as a
least-distance problem over a block Cholesky of H (:class:`_Factor`: the split's 6x6 wrench blocks
eliminated first; the blocks no held row touches leave the QP), first on the last active set (one
Cholesky of its rows' Gram matrix, kept where the KKT conditions hold: :func:`_on_active_set`),
else by DAQP (a dual active-set QP solver, warm-started with the last multipliers). Full steps,
with a backtracking on the l1 merit function when it does not decrease. The Gauss-Newton Hessian
gives linear convergence (a rate of about 0.15 per iteration measured on paper_walk_v5; the exact
Hessian, tried through CasADi's evaluator from a re-plan's warm start, converged quadratically but
took 4 iterations to the GN's 6, at the price of the dynamics' second derivatives compiled and
evaluated at every sample, and of an indefinite QP to convexify), so it stops when what is left
of the variables, estimated as rate / (1 - rate) times the last step, is below ``STEP_TOL`` of the
largest (the wrenches, N). When it does not converge, the caller falls back to IPOPT.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
from threadpoolctl import ThreadpoolController

from ..models import Robot
from . import library
from .compiled import step_function
from .layout import Built, Layout

MAX_ITER = 40
STEP_TOL = 2e-6
REACH = 2.0
BIG = 1e30  # DAQP's stand-in for an infinite bound
FEASIBLE = 1e-8  # the largest violation of a held row at an answer (the rows' own units)


@dataclass
class SqpResult:
    """The outcome of :func:`solve`: the point, its multipliers (rows, variables), iterations."""

    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray
    f: float
    iterations: int
    success: bool
    status: str
    qp_rows: list[int] = field(default_factory=list)
    #: Where the time went (s): the compiled evaluations, the QPs (their setup included).
    times: dict[str, float] = field(default_factory=dict)


class _Step:
    """(x, p) -> (f, grad, g, J, H) of a layout in one call, with J and H as scipy matrices."""

    def __init__(self, lay: Layout, robot: Robot) -> None:
        self.fn, J_sp, H_sp = step_function(lay, library.functions(robot))
        self.J_index = (np.array(J_sp.row()), np.array(J_sp.colind()), J_sp.shape)
        self.H_index = (np.array(H_sp.row()), np.array(H_sp.colind()), H_sp.shape)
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
        f, grad, g, J, H = (r.copy() for r in self.res)
        r, c, shape = self.J_index
        J = sps.csc_matrix((J, r, c), shape=shape)
        r, c, shape = self.H_index
        Hd = sps.csc_matrix((H, r, c), shape=shape).toarray()
        Hd = Hd + np.triu(Hd, 1).T
        return float(f[0]), grad, g, J.tocsr(), Hd

    def blocks_from(self, n_global: int) -> int:
        """``n_global`` if the Hessian's pattern couples no two of the 6-wide blocks after it (the
        factor's premise, :class:`_Factor`), else the whole size (no blocks)."""
        rows, colind, (n, _) = self.H_index
        cols = np.repeat(np.arange(n), np.diff(colind))
        local = (rows >= n_global) & (cols >= n_global)
        apart = (rows[local] - n_global) // 6 != (cols[local] - n_global) // 6
        return n if (n - n_global) % 6 or apart.any() else n_global


_STEPS = Built()


class _Factor:
    """H = L L^T for a Hessian whose last variables come in independent 6 x 6 blocks (the split's
    wrenches: a sample's wrench meets only its own sample's rows and cost), the blocks eliminated
    first: O(blocks) work, where a dense Cholesky is O(n^3). With it the QP becomes a least-distance
    problem, ``min 1/2 |z|^2 + v^T z  s.t.  bl <= A L^-T z <= bu``, ``d = L^-T z``, whose identity
    Hessian DAQP takes at no cost (measured: 0.9 ms of setup at 498 variables against 41 ms)."""

    def __init__(self, H: np.ndarray, n_global: int) -> None:
        n, ng = H.shape[0], n_global
        nb = (n - ng) // 6
        self.ng, self.nb = ng, nb
        i = np.arange(nb)
        blocks = H[ng:, ng:].reshape(nb, 6, nb, 6)[i, :, i, :]
        self.Lw = np.linalg.cholesky(blocks)  # (nb, 6, 6), lower
        Hgw = H[:ng, ng:].reshape(ng, nb, 6).transpose(1, 2, 0)  # (nb, 6, ng)
        self.C = np.linalg.solve(self.Lw, Hgw)  # L_gw's blocks, transposed: (nb, 6, ng)
        self.Lg = np.linalg.cholesky(H[:ng, :ng] - np.einsum("bki,bkj->ij", self.C, self.C))

    def forward(self, B: np.ndarray) -> np.ndarray:
        """L^-1 B for B (n x k), in the factor's order (the blocks' variables, then the global ones)."""
        ng, nb = self.ng, self.nb
        Yw = np.linalg.solve(self.Lw, B[ng:].reshape(nb, 6, -1))
        Yg = sla.solve_triangular(self.Lg, B[:ng] - np.einsum("bki,bkm->im", self.C, Yw), lower=True)
        return np.vstack([Yw.reshape(nb * 6, -1), Yg])

    def rows(self, A: sps.csr_matrix) -> tuple[np.ndarray, np.ndarray] | None:
        """(M, cols): M = (A L^-T)[:, cols] for constraint rows ``A`` (variables' order) that each
        touch at most one block, ``cols`` the columns (the factor's order) where M can be nonzero:
        the blocks the rows touch and the global variables. O(k) work, where :meth:`forward` on A^T
        is O(k n). None where a row touches two blocks."""
        ng, nb = self.ng, self.nb
        k = A.shape[0]
        A = A.tocoo()
        A.sum_duplicates()
        inblock = A.col >= ng
        block = np.full(k, -1)
        b_of = (A.col[inblock] - ng) // 6
        block[A.row[inblock]] = b_of
        if np.any(block[A.row[inblock]] != b_of):  # a row with entries in two blocks
            return None
        aw = np.zeros((k, 6))
        aw[A.row[inblock], (A.col[inblock] - ng) % 6] = A.data[inblock]
        ag = np.zeros((k, ng))
        ag[A.row[~inblock], A.col[~inblock]] = A.data[~inblock]
        has = np.flatnonzero(block >= 0)
        b = block[has]
        Yw = np.linalg.solve(self.Lw[b], aw[has][:, :, None])[:, :, 0]  # (rows, 6): each row's own block
        ag[has] -= np.einsum("rki,rk->ri", self.C[b], Yw)
        touched = np.unique(b)
        at = np.zeros(nb, dtype=np.int64)
        at[touched] = np.arange(touched.size)
        M = np.zeros((k, 6 * touched.size + ng))
        M[has[:, None], 6 * at[b][:, None] + np.arange(6)] = Yw
        M[:, 6 * touched.size :] = sla.solve_triangular(self.Lg, ag.T, lower=True).T
        return M, np.concatenate([(6 * touched[:, None] + np.arange(6)).ravel(), nb * 6 + np.arange(ng)])

    def back(self, z: np.ndarray) -> np.ndarray:
        """d = L^-T z, in the variables' own order."""
        nb = self.nb
        dg = sla.solve_triangular(self.Lg.T, z[nb * 6 :], lower=False)
        rhs = z[: nb * 6].reshape(nb, 6) - np.einsum("bki,i->bk", self.C, dg)
        dw = np.linalg.solve(self.Lw.transpose(0, 2, 1), rhs[:, :, None])[:, :, 0]
        return np.concatenate([dg, dw.ravel()])


def _on_active_set(
    M: np.ndarray, v: np.ndarray, lo: np.ndarray, up: np.ndarray, guess: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """The least-distance QP ``min 1/2 |z|^2 + v^T z  s.t.  lo <= M z <= up`` solved on the active
    set of the multipliers ``guess`` (DAQP's signs: > 0 an upper bound holds, < 0 a lower one):
    ``z = -v - M_W^T lam_W`` with ``(M_W M_W^T) lam_W = -(b_W + M_W v)``, one Cholesky of the
    active rows' Gram matrix. It is the answer, (z, lam), when its multipliers have the right signs
    and every other row holds (the KKT conditions of a convex QP); else None. A warm SQP's active set
    rarely changes between iterations, and this costs |W|^2 n, where DAQP's warm start refactors
    the active set one row at a time (measured: 400 samples, 186 active rows, 5.5 ms against ~0.6)."""
    W = np.flatnonzero(guess)
    upper = guess[W] > 0
    b = np.where(upper, up[W], lo[W])
    MW = M[W]
    try:
        lam_W = -sla.cho_solve(sla.cho_factor(MW @ MW.T), b + MW @ v)
    except (np.linalg.LinAlgError, ValueError):
        return None  # dependent active rows: DAQP's business
    scale = 1e-12 * max(1.0, float(np.max(np.abs(lam_W), initial=0.0)))
    equal = lo[W] == up[W]
    if not np.all(equal | np.where(upper, lam_W >= -scale, lam_W <= scale)):
        return None
    z = -v - MW.T @ lam_W
    Mz = M @ z
    tol = 1e-10 * (1.0 + np.abs(Mz))
    if np.any(Mz < lo - tol) or np.any(Mz > up + tol):
        return None
    lam = np.zeros(M.shape[0])
    lam[W] = np.where(equal, lam_W, np.where(upper, np.maximum(lam_W, 0.0), np.minimum(lam_W, 0.0)))
    return z, lam


def _qp(H: np.ndarray, grad: np.ndarray, A: sps.csr_matrix, bu: np.ndarray, bl: np.ndarray, dual: np.ndarray,
        n_global: int) -> tuple[np.ndarray, int, dict]:  # fmt: skip
    """The QP ``min 1/2 d^T H d + grad^T d  s.t.  bl <= [I; A] d <= bu`` (the first n bounds on d
    itself) by DAQP, as a least-distance problem where the Hessian has the split's block structure
    (:class:`_Factor`), else as it is; ``dual`` warm-starts it."""
    import daqp

    n = H.shape[0]
    if n_global < n:
        try:
            F = _Factor(H, n_global)
        except np.linalg.LinAlgError:
            F = None
        if F is not None:
            bounded = np.flatnonzero((bl[:n] > -BIG) | (bu[:n] < BIG))
            rows = sps.vstack([sps.eye(n, format="csr")[bounded], A], format="csr") if bounded.size else A
            # z's entries no row touches (the blocks of samples without rows here) are free, z = -v;
            # DAQP gets the others (its work grows with the variables it holds)
            out = F.rows(rows)
            if out is None:
                M = F.forward(rows.toarray().T).T
                used = np.flatnonzero(np.any(M != 0.0, axis=0))
                M = M[:, used]
            else:
                M, used = out
            v = F.forward(grad[:, None]).ravel()
            lo = np.concatenate([bl[:n][bounded], bl[n:]])
            up = np.concatenate([bu[:n][bounded], bu[n:]])
            sense = np.where(lo == up, 5, 0).astype(np.int32)  # a fixed variable: an equality
            z = -v
            start = np.concatenate([dual[:n][bounded], dual[n:]])
            fast = _on_active_set(M, v[used], lo, up, start) if np.any(start) else None
            if fast is not None:
                z[used], flag, info = fast[0], 1, {"lam": fast[1], "iterations": 0}
            else:
                z[used], _, flag, info = daqp.solve(np.eye(used.size), v[used], M, up, lo, sense,
                                                    dual_start=start, primal_tol=1e-11)  # fmt: skip
            lam = np.zeros(n + A.shape[0])
            lam[bounded] = info["lam"][: bounded.size]
            lam[n:] = info["lam"][bounded.size :]
            return F.back(z), flag, {**info, "lam": lam}
    d, _, flag, info = daqp.solve(H, grad, A.toarray(), bu, bl, dual_start=dual, eps_prox=-1, primal_tol=1e-11)
    return d, flag, info


def _violation(g: np.ndarray, lbg: np.ndarray, ubg: np.ndarray) -> np.ndarray:
    return np.maximum(np.maximum(lbg - g, g - ubg), 0.0)


def prepare(lay: Layout, robot: Robot) -> None:
    """Build the compiled step of layout ``lay`` (kept for the process: :data:`_STEPS`) ahead of a
    :func:`solve`."""
    _step(lay, robot)


def _step(lay: Layout, robot: Robot) -> _Step:
    return _STEPS.get((lay.key(), robot.parameter_hash), lambda: _Step(lay, robot))


@cache
def _blas() -> ThreadpoolController:
    return ThreadpoolController()


def solve(*args: object, **kwargs: object) -> SqpResult:
    """Run the SQP (:func:`_solve`, with the same arguments) with numpy's and scipy's BLAS on one
    thread: its matrices are small, and OpenBLAS's threads, spinning on after each call, took the
    core the kernel's evaluation runs on (measured at 400 samples: 18 against 5.6 ms a QP, and
    the evaluations 8 against 5.5 ms at 200)."""
    with _blas().limit(limits=1, user_api="blas"):
        return _solve(*args, **kwargs)  # type: ignore[arg-type]


def _solve(
    lay: Layout,
    robot: Robot,
    P: np.ndarray,
    x0: np.ndarray,
    lbg: np.ndarray,
    ubg: np.ndarray,
    lbx: np.ndarray | None = None,
    ubx: np.ndarray | None = None,
    lam_g: np.ndarray | None = None,
    printer: Callable[[str], None] | None = None,
    max_iter: int = MAX_ITER,
    n_global: int | None = None,
) -> SqpResult:
    """Run the SQP on layout ``lay`` with numbers ``P`` from ``x0`` (see the module docstring);
    ``printer`` gets a header and a line per iteration (objective, largest violation, step, QP rows,
    step length), as IPOPT's iteration table does; ``max_iter`` caps the iterations (at ``MAX_ITER``).
    ``n_global``: the variables before the split's 6-wide wrench blocks (default: all of them)."""

    step = _step(lay, robot)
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
        for _ in range(20):  # the QP on the rows within reach; rows it breaks join it
            A = J[rows]
            bu = np.concatenate([np.minimum(ubx - x, BIG), np.minimum(ubg[rows] - g[rows], BIG)])
            bl = np.concatenate([np.maximum(lbx - x, -BIG), np.maximum(lbg[rows] - g[rows], -BIG)])
            clock = time.perf_counter()
            d, flag, info = _qp(H, grad, A, bu, bl, dual, n_global)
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
