"""The results stage: what a results folder holds (``results/<problem>/``: CSV, ``summary.json``,
plots, written atomically), how it is written (:mod:`~naoopt.results.folder`), its key
(:mod:`~naoopt.results.keys`) and the comparison of its gaits (:mod:`~naoopt.results.compare`)."""

from __future__ import annotations

from . import compare, folder, keys, report
from .compare import GAITS, table
from .folder import cost, optimise_problem, run_analyse, run_optimise, violated

__all__ = [
    "GAITS",
    "compare",
    "cost",
    "folder",
    "keys",
    "optimise_problem",
    "report",
    "run_analyse",
    "run_optimise",
    "table",
    "violated",
]
