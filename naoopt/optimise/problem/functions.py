"""The NLP's derivatives from the compiled kernel (the default ``compiled`` evaluator).

The gradient and the constraint Jacobian by the chain rule from the kernel's per-sample Jacobian,
and the cost's Gauss-Newton Hessian, for IPOPT (:func:`derivatives`) and the SQP
(:func:`step_function`); the formulas are on the documentation's optimisation page.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import casadi as ca

from ..kernel.symbolic import N_D
from .layout import Layout, directions, local_states


def code_hash() -> str:
    """The hash of the package's Python code (sweep workers are checked against the client's).

    Returns:
        The SHA-256 (hexadecimal) of every ``.py`` file below ``naoopt/``, in sorted order, as
            bytes (docstrings and comments included).
    """
    h = hashlib.sha256()
    for path in sorted(Path(__file__).parents[2].rglob("*.py")):  # naoopt/
        h.update(path.read_bytes())
    return h.hexdigest()


def _blocks(M: ca.MX, n: int) -> ca.MX:
    """The block diagonal of the n dense blocks of N_D columns side by side in ``M``: the same
    nonzeros in the same (column-major) order, so a new pattern on them and no copy (n slices and
    a concatenation grew faster than the samples: see the benchmarks page)."""
    return ca.MX(ca.diagcat(*[ca.Sparsity.dense(M.shape[0], N_D)] * n), ca.vec(M))


def _assemble(lay: Layout, fns: dict[str, ca.Function], x: ca.MX, P: ca.MX) -> tuple[ca.MX, ...]:
    """(f, grad f, g, J_g, H) of layout ``lay`` as expressions of (x, P), the kernel's Jacobian
    evaluated once per sample (:func:`derivatives`' formulas; H without lambda_f)."""
    parts = lay.split(P)
    dt = parts["dt"]
    f, grad, g, jac, hess = 0, 0, [], [], 0
    for s in (0, 1):
        n = lay.samples[s]
        L = local_states(lay, parts, x, s)
        A = ca.repmat(parts["a"], 1, n)
        Bd = directions(lay, parts, s)
        # the kernel's Jacobian, serially: CasADi's thread map was slower here at every size
        # (see the benchmarks page)
        y, J = fns[f"nlp_j{s}"].map(n)(L, A)
        f = f + dt * ca.sum2(y[y.shape[0] - 1, :])
        dc = J[J.shape[0] - 1, :]  # the cost's row of the Jacobian
        grad = grad + dt * ca.mtimes(Bd.T, ca.reshape(dc, N_D * n, 1))
        S = parts[f"S{s}"]
        g.append(ca.mtimes(S, ca.reshape(y, y.shape[0] * n, 1)) - parts[f"o{s}"])
        jac.append(ca.mtimes(ca.mtimes(S, _blocks(J, n)), Bd))
        H = fns["nlp_gn"].map(n)(J, y, A)
        hess = hess + ca.mtimes(ca.mtimes(Bd.T, _blocks(H, n)), Bd)
    g.append(ca.mtimes(parts["A"], x) + parts["cA"])
    jac.append(parts["A"])
    return f, grad, ca.vertcat(*g), ca.vertcat(*jac), ca.triu(dt * hess)


def derivatives(lay: Layout, fns: dict[str, ca.Function], n_g: int) -> dict[str, ca.Function]:
    """IPOPT's derivative functions of a layout's NLP from the kernel's compiled functions.

    ``grad f = dt sum_i B_i^T dy_i[cost]/dl``, ``J_g = S blockdiag(dy_i/dl) B`` (the path rows' A
    appended) and the Hessian of the Lagrangian ``lambda_f dt sum_i B_i^T G_i B_i`` with the
    Gauss-Newton blocks G_i (:func:`~naoopt.optimise.kernel.gauss_newton`): positive semi-definite,
    without the constraints' curvature.

    Args:
        lay: The NLP's layout.
        fns: The kernel's functions by name (``nlp_j0``, ``nlp_j1``, ``nlp_gn``:
            :func:`naoopt.optimise.kernel.sources.functions`).
        n_g: The NLP's constraint rows (the size of ``lam_g``).

    Returns:
        The options ``grad_f``, ``jac_g`` and ``hess_lag`` of ``casadi.nlpsol``: functions of
            (x, p) -> (f, grad f), (x, p) -> (g, J_g) and (x, p, lam_f, lam_g) -> the upper triangle
            of the Hessian.
    """
    x, P = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", lay.n_p)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", n_g)
    f, grad, g, jac, hess = _assemble(lay, fns, x, P)
    return {
        "grad_f": ca.Function("grad_f", [x, P], [f, grad], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("jac_g", [x, P], [g, jac], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function(
            "hess_lag", [x, P, lam_f, lam_g], [lam_f * hess], ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]
        ),
    }


def step_function(lay: Layout, fns: dict[str, ca.Function]) -> tuple[ca.Function, ca.Sparsity, ca.Sparsity]:
    """Everything an SQP iteration evaluates, in one call (:mod:`~naoopt.optimise.solvers.sqp`).

    Args:
        lay: The NLP's layout.
        fns: The kernel's compiled functions by name (``nlp_j0``, ``nlp_j1``, ``nlp_gn``).

    Returns:
        ``(fn, J_sparsity, H_sparsity)``: ``fn`` the ``casadi.Function`` (x, p) -> (f, grad f, g, the
            nonzeros of J_g, the nonzeros of the upper triangle of the Gauss-Newton Hessian H, without
            a multiplier), and the patterns of J_g and of H.
    """
    x, P = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", lay.n_p)
    f, grad, g, jac, hess = _assemble(lay, fns, x, P)
    fn = ca.Function("sqp_step", [x, P], [f, grad, g, jac.nz[:], hess.nz[:]], ["x", "p"], ["f", "grad", "g", "J", "H"])
    return fn, jac.sparsity(), hess.sparsity()
