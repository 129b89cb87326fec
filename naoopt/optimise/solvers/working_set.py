"""The working set: the NLP holds the rows that can bind, the others are checked after each solve.

At the optimum of a committed problem about 200 of its 12,120 rows bind (at 200 samples: the
double-support split's contact cones and load transfer, a few knee-speed samples, the hip-height
bound, the swing's clearance); the joint and torque limits, the reach and the ZMP keep clear of
their bounds. IPOPT's work per iteration grows with the rows, so the solve holds a working set:
every row on a coarse grid of the samples (``SPACING`` apart) and the rows the start violates.
(Holding also the rows near their bounds at the start, or every double-support row, made it
slower: the start is far from the optimum, and the rows that bind are few.) After a solve every
row is evaluated; the violated ones and their neighbours (same kind, within ``SPREAD`` of their
time) join the set and the solve goes on from the last point with the Gauss-Newton SQP
(:mod:`~naoopt.optimise.solvers.sqp`), until no dropped row is violated.

The answer is the full problem's: a point that solves the reduced NLP and satisfies every dropped
row is a KKT point of the full NLP with zero multipliers on the dropped rows.
"""

from __future__ import annotations

import numpy as np

#: Time between the samples whose every row is held from the start (s). Measured at 200 samples on
#: the committed problems (solve time, s): 0.02 s 1.0-1.2 (with every double-support row held too),
#: 0.04 s 0.40-0.65, 0.06 s 0.37-0.58, 0.08 s 0.41-0.98 (more rows to add, a round more).
SPACING = 0.06
#: A violated row brings the rows of its kind within this time of it (s).
SPREAD = 0.015


def initial(labels: list[tuple[str, float]], g0: np.ndarray, lbg: np.ndarray, ubg: np.ndarray, dt: float,
            cycle: float) -> np.ndarray:  # fmt: skip
    """The first working set (indices of rows) for rows labelled ``labels`` with values ``g0`` at the start."""
    t = np.array([lab[1] for lab in labels])
    every = max(1, int(round(SPACING / dt)))
    on_grid = np.abs(np.round(t / (every * dt)) * every * dt - t) < 1e-9 * max(1.0, cycle)
    with np.errstate(invalid="ignore"):
        bad = ~(np.minimum(g0 - lbg, ubg - g0) >= 0)  # violated, or not defined at the start (NaN)
    return np.flatnonzero(on_grid | bad)


def grow(keep: np.ndarray, violated: np.ndarray, labels: list[tuple[str, float]]) -> np.ndarray:
    """``keep`` with the ``violated`` rows and their neighbours (same kind within ``SPREAD`` s)."""
    t = np.array([lab[1] for lab in labels])
    _, kind = np.unique([lab[0] for lab in labels], return_inverse=True)
    add = np.zeros(len(labels), dtype=bool)
    add[violated] = True
    for k in np.unique(kind[violated]):
        tv = np.sort(t[violated[kind[violated] == k]])
        mine = np.flatnonzero(kind == k)
        j = np.clip(np.searchsorted(tv, t[mine]), 1, len(tv)) - 1  # the nearest violated time below, and above
        near = np.minimum(np.abs(t[mine] - tv[j]), np.abs(t[mine] - tv[np.minimum(j + 1, len(tv) - 1)]))
        add[mine[near <= SPREAD + 1e-12]] = True
    return np.union1d(keep, np.flatnonzero(add))
