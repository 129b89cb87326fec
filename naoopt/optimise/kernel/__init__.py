"""The compiled kernel: one per-sample function of a model, shared by every problem of it.

:mod:`~naoopt.optimise.kernel.symbolic` builds it in CasADi, :mod:`~naoopt.optimise.kernel.sources`
writes it as C, compiles it on first use and loads it; :class:`~naoopt.optimise.kernel.handle.Kernel`
is what a solver evaluates (:func:`kernel_of`).
"""

from __future__ import annotations

from . import sources, symbolic
from .handle import Kernel
from .sources import kernel_of
from .symbolic import DIRS, L_LAYOUT, N_A, N_D, N_L, N_Y, Y_LAYOUT, Y, constants, gauss_newton, jacobian, sample

__all__ = [
    "DIRS",
    "Kernel",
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
    "kernel_of",
    "sample",
    "sources",
    "symbolic",
]
