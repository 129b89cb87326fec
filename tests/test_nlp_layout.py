"""The NLP's layout and numbers (naoopt.optimise.layout): a working set's numbers gathered from
the whole problem's equal those extracted for it directly, on three problems (double support
split, a slope, free feet), and a layout of other samples is not taken for a part."""

from __future__ import annotations

from dataclasses import replace

import known
import numpy as np
import pytest

from naoopt.gait import load_problem
from naoopt.optimise import Builder
from naoopt.optimise.layout import subset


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
