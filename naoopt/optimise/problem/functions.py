"""The NLP's derivatives from the compiled kernel (the default ``compiled`` evaluator).

At every sample the rows and the cost depend on the variables only through the local state
``l = B_i x + c_i`` (:mod:`~naoopt.optimise.problem.layout`), so IPOPT's gradient and constraint Jacobian
are assembled exactly from the kernel's per-sample Jacobian dy/dl (:mod:`~naoopt.optimise.kernel`,
compiled C: :mod:`~naoopt.optimise.kernel.sources`) by the chain rule,

    grad f = dt sum_i B_i^T dy_i[cost]/dl,   J_g = S blockdiag(dy_i/dl) B,

and its Hessian of the Lagrangian is the cost's Gauss-Newton part, ``H = lambda_f dt sum_i B_i^T
G_i B_i`` (:func:`~naoopt.optimise.kernel.gauss_newton`), positive semi-definite, without the
constraints' curvature: no second derivatives of the dynamics are evaluated or compiled. Measured
on the committed problems it converges in as few or fewer iterations than the exact Hessian (its
inertia needs no correction), to the same optimum (the KKT conditions do not involve H).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import casadi as ca

from ..kernel.symbolic import N_D
from .layout import Layout, directions, local_states


def code_hash() -> str:
    """The hash of the package's Python code (sweep workers are checked against the client's)."""
    h = hashlib.sha256()
    for path in sorted(Path(__file__).parents[2].rglob("*.py")):  # naoopt/
        h.update(path.read_bytes())
    return h.hexdigest()


def _blocks(M: ca.MX, n: int) -> ca.MX:
    """The block diagonal of the n dense blocks of N_D columns side by side in ``M``: the same
    nonzeros in the same (column-major) order, so a new pattern on them and no copy (n slices and
    a concatenation cost 2.7x per doubling of the samples, measured)."""
    return ca.MX(ca.diagcat(*[ca.Sparsity.dense(M.shape[0], N_D)] * n), ca.vec(M))


def _assemble(lay: Layout, fns: dict[str, ca.Function], x: ca.MX, P: ca.MX) -> tuple[ca.MX, ...]:
    """(f, grad f, g, J_g, H) of layout ``lay`` as expressions of (x, P), the kernel's Jacobian
    evaluated once per sample (see the module docstring; H without lambda_f)."""
    parts = lay.split(P)
    dt = parts["dt"]
    f, grad, g, jac, hess = 0, 0, [], [], 0
    for s in (0, 1):
        n = lay.samples[s]
        L = local_states(lay, parts, x, s)
        A = ca.repmat(parts["a"], 1, n)
        Bd = directions(lay, parts, s)
        # the kernel's Jacobian, serially: CasADi's thread map measured slower here at every size
        # (100 samples: 4.4-5.3 ms a step against 2.8; 400: 14-17 ms against 11.3)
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
    """IPOPT's ``grad_f``, ``jac_g`` and ``hess_lag`` for layout ``lay`` from the kernel's compiled
    functions ``fns`` (:func:`naoopt.optimise.kernel.sources.functions`), for ``n_g`` constraint rows."""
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
    """(x, p) -> (f, grad f, g, nonzeros of J_g, nonzeros of the upper Gauss-Newton Hessian) in one
    call (the SQP's iteration, :mod:`~naoopt.optimise.solvers.sqp`), with the patterns of J_g and of H."""
    x, P = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", lay.n_p)
    f, grad, g, jac, hess = _assemble(lay, fns, x, P)
    fn = ca.Function("sqp_step", [x, P], [f, grad, g, jac.nz[:], hess.nz[:]], ["x", "p"], ["f", "grad", "g", "J", "H"])
    return fn, jac.sparsity(), hess.sparsity()
