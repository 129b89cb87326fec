"""The working set: the NLP holds the rows that can bind, the others are checked after each solve.

:func:`initial` picks the first set (every row on a coarse grid of the samples, and the rows the
start violates); :func:`grow` adds the violated rows and their neighbours after a round.
"""

from __future__ import annotations

import numpy as np

#: Time between the samples whose every row is held from the start (s): the fastest of the spacings
#: tried (a finer grid holds more rows, a coarser one leaves more to add; see the benchmarks page).
SPACING = 0.06
#: A violated row brings the rows of its kind within this time of it (s).
SPREAD = 0.015


def initial(labels: list[tuple[str, float]], g0: np.ndarray, lbg: np.ndarray, ubg: np.ndarray, dt: float,
            cycle: float) -> np.ndarray:  # fmt: skip
    """The first working set: every row of the samples on a coarse grid, and the rows the start violates.

    Args:
        labels: Each row's (kind, time (s)) (:meth:`~naoopt.optimise.Builder.bounds`).
        g0: Each row's value at the start (NaN where not defined there).
        lbg: The rows' lower bounds.
        ubg: The rows' upper bounds.
        dt: The time between samples (s).
        cycle: The cycle time (s), the scale of the grid's tolerance.

    Returns:
        The indices of the rows held, sorted: those at the times on the grid of :data:`SPACING`
            (rounded to whole samples) and those violated, or not defined, at the start.
    """
    t = np.array([lab[1] for lab in labels])
    every = max(1, int(round(SPACING / dt)))
    on_grid = np.abs(np.round(t / (every * dt)) * every * dt - t) < 1e-9 * max(1.0, cycle)
    with np.errstate(invalid="ignore"):
        bad = ~(np.minimum(g0 - lbg, ubg - g0) >= 0)  # violated, or not defined at the start (NaN)
    return np.flatnonzero(on_grid | bad)


def grow(keep: np.ndarray, violated: np.ndarray, labels: list[tuple[str, float]]) -> np.ndarray:
    """The working set grown by the violated rows and their neighbours.

    Args:
        keep: The rows held (indices).
        violated: The rows found violated outside it (indices).
        labels: Each row's (kind, time (s)).

    Returns:
        The indices of ``keep``, the ``violated`` rows and every row of the same kind within
            :data:`SPREAD` of one of them, sorted and unique.
    """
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
