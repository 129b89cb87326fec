"""The SQP's QP (naoopt.optimise.qp): the block factor's constraint rows against a dense
Cholesky, the least-distance QP and its active-set shortcut against DAQP on the QP as it is.
Seeded random data of the split's shape: global variables, then independent 6-wide wrench
blocks."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sps

from naoopt.optimise.solvers import qp

NG, NB = 18, 7  # global variables, wrench blocks
N = NG + 6 * NB


def _hessian(rng: np.random.Generator) -> np.ndarray:
    """Positive definite, with no coupling between two blocks (the factor's premise)."""
    G = rng.standard_normal((N, N))
    H = G @ G.T + N * np.eye(N)
    for a in range(NB):
        for b in range(NB):
            if a != b:
                H[NG + 6 * a : NG + 6 * a + 6, NG + 6 * b : NG + 6 * b + 6] = 0.0
    return H


def _rows(rng: np.random.Generator, k: int) -> sps.csr_matrix:
    """Rows touching a few global variables and at most one block (every third none; the last
    block none: its variables are free in the QP)."""
    A = np.zeros((k, N))
    for r in range(k):
        A[r, rng.choice(NG, 5, replace=False)] = rng.standard_normal(5)
        if r % 3:
            b = rng.integers(NB - 1)
            A[r, NG + 6 * b + rng.choice(6, 3, replace=False)] = rng.standard_normal(3)
    return sps.csr_matrix(A)


def test_block_rows_equal_a_dense_cholesky():
    rng = np.random.default_rng(3)
    H, A = _hessian(rng), _rows(rng, 40)
    F = qp.BlockFactor(H, NG)
    order = np.r_[NG:N, 0:NG]  # the factor's order: the blocks' variables, then the global ones
    L = np.linalg.cholesky(H[np.ix_(order, order)])
    M_dense = np.linalg.solve(L, A.toarray()[:, order].T).T  # A L^-T, independently
    out = F.rows(A)
    assert out is not None
    M, cols = out
    assert np.max(np.abs(M - M_dense[:, cols])) <= 1e-12 * np.max(np.abs(M_dense))
    others = np.setdiff1d(np.arange(N), cols)  # the columns left out: the untouched block's, all zero
    assert others.size == 6 and not np.any(M_dense[:, others])
    assert np.max(np.abs(F.forward(A.toarray().T).T - M_dense)) <= 1e-12 * np.max(np.abs(M_dense))
    z = rng.standard_normal(N)  # back: d = L^-T z, in the variables' order
    d = np.zeros(N)
    d[order] = np.linalg.solve(L.T, z)
    assert np.max(np.abs(F.back(z) - d)) <= 1e-12 * np.max(np.abs(d))


def test_a_row_across_two_blocks_takes_the_general_route():
    rng = np.random.default_rng(4)
    F = qp.BlockFactor(_hessian(rng), NG)
    A = _rows(rng, 5).toarray()
    A[2, NG + 1], A[2, NG + 6 + 1] = 1.0, 1.0  # blocks 0 and 1
    assert F.rows(sps.csr_matrix(A)) is None


@pytest.mark.parametrize("seed", [0, 1])
def test_least_distance_qp_equals_the_qp_as_it_is(seed):
    import daqp

    rng = np.random.default_rng(seed)
    H, A = _hessian(rng), _rows(rng, 60)
    grad = rng.standard_normal(N)
    bu = np.concatenate([np.full(N, 1e30), np.abs(rng.standard_normal(60)) * 0.1])
    bl = np.concatenate([np.full(N, -1e30), np.full(60, -1e30)])
    bu[NG + 2], bl[NG + 2] = 0.05, -0.05  # one bounded wrench variable
    d, flag, info = qp.solve(H, grad, A, bu, bl, np.zeros(N + 60), NG)
    d_ref, _, flag_ref, info_ref = daqp.solve(H, grad, A.toarray(), bu, bl, primal_tol=1e-12)
    assert flag == 1 and flag_ref == 1
    assert np.max(np.abs(d - d_ref)) <= 1e-9 * (1 + np.max(np.abs(d_ref)))
    assert np.max(np.abs(info["lam"] - info_ref["lam"])) <= 1e-8 * (1 + np.max(np.abs(info_ref["lam"])))
    # at least one row binds, or the test tests nothing
    assert np.count_nonzero(info_ref["lam"]) >= 1


def _ldp(seed: int, k: int = 50) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    M = rng.standard_normal((k, 30))
    v = rng.standard_normal(30)
    up = np.abs(rng.standard_normal(k)) * 0.2
    lo = -np.abs(rng.standard_normal(k)) * 0.2
    return M, v, lo, up


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_active_set_solve_equals_daqp_when_the_guess_is_right(seed):
    import daqp

    M, v, lo, up = _ldp(seed)
    z_ref, _, flag, info = daqp.solve(np.eye(30), v, M, up, lo, np.zeros(len(up), dtype=np.int32), primal_tol=1e-12)
    assert flag == 1 and np.any(info["lam"] > 0) and np.any(info["lam"] < 0)  # both sides bind
    out = qp.on_active_set(M, v, lo, up, info["lam"])
    assert out is not None
    z, lam = out
    assert np.max(np.abs(z - z_ref)) <= 1e-9 * (1 + np.max(np.abs(z_ref)))
    assert np.max(np.abs(lam - info["lam"])) <= 1e-8 * (1 + np.max(np.abs(info["lam"])))


def test_a_wrong_active_set_is_refused_and_the_qp_still_solved():
    import daqp

    M, v, lo, up = _ldp(3)
    _, _, _, info = daqp.solve(np.eye(30), v, M, up, lo, np.zeros(len(up), dtype=np.int32), primal_tol=1e-12)
    wrong = info["lam"].copy()
    active = np.flatnonzero(wrong)
    wrong[active[0]] = 0.0  # a binding row dropped: the answer breaks it
    assert qp.on_active_set(M, v, lo, up, wrong) is None
    wrong = info["lam"].copy()
    wrong[np.flatnonzero(wrong == 0)[0]] = 1.0  # an inactive row held at its upper bound
    assert qp.on_active_set(M, v, lo, up, wrong) is None


def test_the_qp_takes_the_shortcut_on_the_right_active_set_and_daqp_on_a_wrong_one():
    import daqp

    rng = np.random.default_rng(6)
    H, A = _hessian(rng), _rows(rng, 60)
    grad = rng.standard_normal(N)
    bu = np.concatenate([np.full(N, 1e30), np.abs(rng.standard_normal(60)) * 0.1])
    bl = np.concatenate([np.full(N, -1e30), -np.abs(rng.standard_normal(60)) * 0.1])
    bu[NG + 2] = bl[NG + 2] = 0.01  # a fixed wrench variable: an equality
    sense = np.zeros(N + 60, dtype=np.int32)
    sense[NG + 2] = 5
    d_ref, _, flag, ref = daqp.solve(H, grad, A.toarray(), bu, bl, sense, primal_tol=1e-12)
    assert flag == 1 and ref["lam"][NG + 2] != 0
    d, flag, info = qp.solve(H, grad, A, bu, bl, ref["lam"], NG)
    assert flag == 1 and info["iterations"] == 0  # the guessed active set was the answer
    assert np.max(np.abs(d - d_ref)) <= 1e-9 * (1 + np.max(np.abs(d_ref)))
    assert np.max(np.abs(info["lam"] - ref["lam"])) <= 1e-8 * (1 + np.max(np.abs(ref["lam"])))
    wrong = ref["lam"].copy()
    wrong[N + np.flatnonzero(wrong[N:])[0]] = 0.0  # a binding row dropped from the guess
    d, flag, info = qp.solve(H, grad, A, bu, bl, wrong, NG)
    assert flag == 1 and info["iterations"] > 0  # DAQP from the guess
    assert np.max(np.abs(d - d_ref)) <= 1e-9 * (1 + np.max(np.abs(d_ref)))
