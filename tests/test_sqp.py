"""The Gauss-Newton SQP (naoopt.optimise.sqp): its input checks (the solves themselves are checked
against IPOPT and the NLP holding every row in tests/test_optimise.py and tests/test_planner.py)."""

from __future__ import annotations

from dataclasses import replace

import known
import numpy as np
import pytest

from naoopt import InputError
from naoopt.gait import load_problem
from naoopt.optimise import Builder
from naoopt.optimise.solvers import sqp


@pytest.fixture(scope="module")
def builder():
    return Builder(replace(load_problem(known.PROBLEMS / "paper_walk_v5.toml"), samples=24))


@pytest.mark.parametrize("name", ["P", "x0", "lbg", "ubg", "lbx", "lam_g"])
def test_a_vector_of_the_wrong_size_is_named(builder, name):
    b = builder
    lay = b.layout
    lbg, ubg, _ = b.bounds()
    args = {"P": b.data(lay), "x0": b.start(), "lbg": lbg, "ubg": ubg}
    if name in ("lbx", "lam_g"):
        args[name] = np.zeros(3)
    else:
        args[name] = args[name][:-1]
    bounds = sqp.Bounds(args.pop("lbg"), args.pop("ubg"), args.pop("lbx", None))
    with pytest.raises(InputError, match=name):
        sqp.solve(lay, b.kernel("compiled"), args["P"], args["x0"], bounds, args.get("lam_g"))


def test_prepare_wants_a_layout(builder):
    with pytest.raises(InputError, match="lay"):
        sqp.prepare("layout", builder.kernel("compiled"))  # type: ignore[arg-type]
