"""What a solver evaluates: a model's kernel functions, by one evaluator (no model inside)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca


@dataclass(frozen=True, eq=False)
class Kernel:
    """A model's kernel functions as one evaluator computes them: what a solver evaluates.

    Attributes:
        model: The model's name.
        evaluator: ``"compiled"`` (the C library of :func:`functions`) or ``"casadi"`` (CasADi's
            functions of :func:`symbolic`, with their exact second derivatives).
        key: The model's identity (its ``parameter_hash``) and the evaluator: the solvers key the
            functions they build on it by this.
        functions: The kernel's functions by name (``nlp_y0``, ``nlp_y1``, ``nlp_j0``, ``nlp_j1``,
            ``nlp_gn``: :func:`kernel_functions`).
    """

    model: str
    evaluator: str
    key: str
    functions: Mapping[str, ca.Function]


__all__ = ["Kernel"]
