"""The NLP's layout and numbers (naoopt.optimise.layout): a working set's numbers gathered from
the whole problem's equal those extracted for it directly, on three problems (double support
split, a slope, free feet) and across a change of the step length (a planner's reuse), and a
layout of other samples, or one that would lose numbers, is not taken for a part."""

from __future__ import annotations

from dataclasses import replace

import known
import numpy as np
import pytest
import scipy.sparse as sps

from naoopt.gait import load_problem
from naoopt.optimise import Builder
from naoopt.optimise.problem.layout import _pattern, subset


@pytest.mark.parametrize("name", ["paper_walk_v5", "uphill_v5", "free_feet_v5"])
def test_working_set_numbers_are_a_gather_of_the_whole(name):
    b = Builder(replace(load_problem(known.PROBLEMS / f"{name}.toml"), samples=40))
    n_rows = len(b.bounds()[0])
    keep = np.sort(np.random.default_rng(5).choice(n_rows, n_rows // 3, replace=False))
    full, lay = b.layout, b.layout_for(keep)
    idx = subset(full, lay)
    assert idx is not None and idx.shape == (lay.n_p,)
    gathered = np.where(idx >= 0, b.data(full)[np.maximum(idx, 0)], 0.0)
    assert np.array_equal(gathered, b.data(lay))


def test_a_layout_of_other_samples_is_not_a_part():
    p = load_problem(known.PROBLEMS / "paper_walk_v5.toml")
    full = Builder(replace(p, samples=40)).layout
    other = Builder(replace(p, samples=44)).layout_for(np.arange(10))
    assert subset(full, other) is None


def test_a_layout_of_an_earlier_problem_takes_the_new_numbers():
    """A planner keeps a working set's layout from the last plan: after a 1 cm change of the step
    length its numbers are gathered from the new problem's whole numbers."""
    p = replace(load_problem(known.PROBLEMS / "paper_walk_v5.toml"), samples=40)
    before = Builder(p)
    after = Builder(replace(p, gait=replace(p.gait, source="constraints", step_length=p.gait.step_length + 0.01)))
    n_rows = len(before.bounds()[0])
    keep = np.sort(np.random.default_rng(7).choice(n_rows, n_rows // 4, replace=False))
    lay = before.layout_for(keep)
    idx = subset(after.layout, lay)
    assert idx is not None
    gathered = np.where(idx >= 0, after.data(after.layout)[np.maximum(idx, 0)], 0.0)
    assert np.array_equal(gathered, after.data(lay))
    assert not np.array_equal(gathered, before.data(lay))  # the numbers did change


def test_a_layout_missing_a_nonzero_of_the_whole_is_not_a_part():
    b = Builder(replace(load_problem(known.PROBLEMS / "paper_walk_v5.toml"), samples=40))
    full = b.layout
    B = b.kernel_basis(0)[0].tocoo()
    keep = np.ones(B.nnz, dtype=bool)
    keep[0] = False  # one nonzero fewer: the gather would lose it
    smaller = _pattern(sps.csr_matrix((B.data[keep], (B.row[keep], B.col[keep])), shape=B.shape))
    lay = replace(full, basis=(smaller, full.basis[1]))
    assert subset(full, lay) is None
