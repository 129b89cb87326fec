"""The SQP's QP (:mod:`~naoopt.optimise.solvers.sqp`): ``min 1/2 d^T H d + grad^T d`` under bounds on
``[I; A] d``, over a block Cholesky of the Gauss-Newton Hessian (:class:`BlockFactor`), first on a
guessed active set (:func:`on_active_set`), else by DAQP, a dual active-set solver (:func:`solve`).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps

BIG = 1e30  # DAQP's stand-in for an infinite bound


class BlockFactor:
    """H = L L^T for a Hessian whose last variables come in independent 6 x 6 blocks.

    The blocks are the split's wrenches (a sample's wrench meets only its own sample's rows and
    cost); they are eliminated first: O(blocks) work, where a dense Cholesky is O(n^3). With it
    the QP becomes a least-distance problem, ``min 1/2 |z|^2 + v^T z  s.t.  bl <= A L^-T z <= bu``,
    ``d = L^-T z``, whose identity Hessian DAQP takes at almost no setup (see the benchmarks page).
    The factor's order puts the blocks' variables first, then the global ones.

    Args:
        H: The Hessian, positive definite, shape (n, n), the global variables first.
        n_global: The variables before the blocks (n - n_global must be a multiple of 6).

    Raises:
        numpy.linalg.LinAlgError: A block or the global variables' Schur complement is not
            positive definite.
    """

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
        """L^-1 B, in the factor's order (the blocks' variables, then the global ones).

        Args:
            B: A matrix of shape (n, k), in the variables' order (the global ones first).

        Returns:
            L^-1 B, shape (n, k).
        """
        ng, nb = self.ng, self.nb
        Yw = np.linalg.solve(self.Lw, B[ng:].reshape(nb, 6, -1))
        Yg = sla.solve_triangular(self.Lg, B[:ng] - np.einsum("bki,bkm->im", self.C, Yw), lower=True)
        return np.vstack([Yw.reshape(nb * 6, -1), Yg])

    def rows(self, A: sps.csr_matrix) -> tuple[np.ndarray, np.ndarray] | None:
        """The constraint rows in the least-distance problem's variables, on the columns they touch.

        O(k ng^2) work, where :meth:`forward` on A^T is O(k n).

        Args:
            A: k constraint rows, sparse, shape (k, n), in the variables' order, each touching at
                most one block.

        Returns:
            ``(M, cols)``: ``M = (A L^-T)[:, cols]``, dense, and ``cols`` the columns (the factor's
                order) where M can be nonzero: the blocks the rows touch and the global variables;
                None where a row touches two blocks.
        """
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
        """d = L^-T z, in the variables' own order.

        Args:
            z: The least-distance problem's point, shape (n,), in the factor's order.

        Returns:
            d, shape (n,), the global variables first.
        """
        nb = self.nb
        dg = sla.solve_triangular(self.Lg.T, z[nb * 6 :], lower=False)
        rhs = z[: nb * 6].reshape(nb, 6) - np.einsum("bki,i->bk", self.C, dg)
        dw = np.linalg.solve(self.Lw.transpose(0, 2, 1), rhs[:, :, None])[:, :, 0]
        return np.concatenate([dg, dw.ravel()])


def on_active_set(
    M: np.ndarray, v: np.ndarray, lo: np.ndarray, up: np.ndarray, guess: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """The least-distance QP ``min 1/2 |z|^2 + v^T z  s.t.  lo <= M z <= up`` on a guessed active set.

    ``z = -v - M_W^T lam_W`` with ``(M_W M_W^T) lam_W = -(b_W + M_W v)``, one Cholesky of the
    active rows' Gram matrix. It is the answer when its multipliers have the right signs and every
    other row holds (the KKT conditions of a convex QP). A warm SQP's active set rarely changes
    between iterations, and this costs |W|^2 n, where DAQP's warm start refactors the active set
    one row at a time (see the benchmarks page).

    Args:
        M: The rows, dense, shape (m, n).
        v: The linear term, shape (n,).
        lo: The rows' lower bounds, shape (m,) (``-BIG`` for none).
        up: Their upper bounds, shape (m,) (``BIG`` for none).
        guess: Multipliers whose nonzeros are the active set, in DAQP's signs (> 0: the upper bound
            holds, < 0: the lower one), shape (m,).

    Returns:
        ``(z, lam)``, lam the rows' multipliers in DAQP's signs; None where nothing is guessed, a row
            is held at an infinite bound, the active rows are (nearly) dependent, a multiplier has the
            wrong sign or another row is violated.
    """
    W = np.flatnonzero(guess)
    upper = guess[W] > 0
    b = np.where(upper, up[W], lo[W])
    if not W.size or np.any(np.abs(b) >= BIG):  # nothing guessed, or a row held at an infinite bound
        return None
    MW = M[W]
    try:
        lam_W = -sla.cho_solve(sla.cho_factor(MW @ MW.T), b + MW @ v)
    except (np.linalg.LinAlgError, ValueError):
        return None  # dependent active rows: DAQP's business
    z = -v - MW.T @ lam_W
    Mz = M @ z
    tol = 1e-10 * (1.0 + np.abs(Mz))
    if np.any(np.abs(Mz[W] - b) > tol[W]):  # the Gram system solved too roughly (rows nearly dependent)
        return None
    # a multiplier of the wrong sign, beyond round-off (of the row's own size, relative to its row)
    slack_sign = 1e-12 * (1.0 + np.abs(lam_W))
    equal = lo[W] == up[W]
    if not np.all(equal | np.where(upper, lam_W >= -slack_sign, lam_W <= slack_sign)):
        return None
    if np.any(Mz < lo - tol) or np.any(Mz > up + tol):
        return None
    lam = np.zeros(M.shape[0])
    lam[W] = np.where(equal, lam_W, np.where(upper, np.maximum(lam_W, 0.0), np.minimum(lam_W, 0.0)))
    return z, lam


def solve(
    H: np.ndarray,
    grad: np.ndarray,
    A: sps.csr_matrix,
    bu: np.ndarray,
    bl: np.ndarray,
    dual: np.ndarray,
    n_global: int,
    guess: bool = True,
) -> tuple[np.ndarray, int, dict]:
    """The QP ``min 1/2 d^T H d + grad^T d  s.t.  bl <= [I; A] d <= bu``.

    As a least-distance problem where the Hessian has the split's block structure
    (:class:`BlockFactor`; its rows built on the columns they touch, the blocks no row touches
    left out), first on the active set of ``dual`` (:func:`on_active_set`), else by DAQP
    warm-started with ``dual``; without the blocks (or where their factor fails), by DAQP on the QP
    as it is.

    Args:
        H: The Hessian, positive definite, shape (n, n).
        grad: The gradient, shape (n,).
        A: The constraint rows, sparse, shape (m, n).
        bu: The upper bounds of [I; A] d, shape (n + m,): the first n on d itself (``BIG`` and
            beyond: none).
        bl: Their lower bounds, likewise (``-BIG`` and below: none).
        dual: The multipliers of a warm start, shape (n + m,), in DAQP's signs (> 0 where an upper
            bound holds, < 0 where a lower one does).
        n_global: The variables before the 6-wide blocks (n: no blocks).
        guess: Try the active set of ``dual`` first (False: DAQP at once).

    Returns:
        ``(d, flag, info)``: the step, shape (n,); DAQP's exit flag (1: solved); ``info`` with the
            multipliers ``lam`` of [I; A]'s rows (DAQP's signs) and DAQP's ``iterations`` (0 where the
            guessed active set was the answer).
    """
    import daqp

    n = H.shape[0]
    if n_global < n:
        try:
            F = BlockFactor(H, n_global)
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
            fast = on_active_set(M, v[used], lo, up, start) if guess and np.any(start) else None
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
