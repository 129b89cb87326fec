"""The compiled kernel: one per-sample function of a model, shared by every problem of it.

:mod:`~naoopt.optimise.kernel.symbolic` builds it in CasADi (the outputs and their Jacobian at
one sample, from the sample's local state and the problem's numbers);
:mod:`~naoopt.optimise.kernel.sources` writes it as C, compiles it on first use and loads it.
"""

from __future__ import annotations

from . import sources, symbolic
from .symbolic import DIRS, L_LAYOUT, N_A, N_D, N_L, N_Y, Y_LAYOUT, Y, constants, gauss_newton, jacobian, sample

__all__ = [
    "DIRS",
    "L_LAYOUT",
    "N_A",
    "N_D",
    "N_L",
    "N_Y",
    "Y",
    "Y_LAYOUT",
    "constants",
    "gauss_newton",
    "jacobian",
    "sample",
    "sources",
    "symbolic",
]
