"""Re-planning: a warm re-solve after a change of the gait reaches the cold solve's optimum."""

from __future__ import annotations

from dataclasses import replace

import known
import numpy as np
import pytest

from naoopt import InputError
from naoopt.gait import load_problem
from naoopt.optimise import Planner, optimise


@pytest.fixture(scope="module")
def planner() -> Planner:
    problem = replace(load_problem(known.PROBLEMS / "paper_walk.toml"), samples=60)
    return Planner(problem)


def test_a_warm_replan_after_a_step_length_change_equals_a_cold_solve(planner):
    L = planner.problem.gait.step_length
    r = planner.replan(step_length=L + 0.01)
    assert r.success and r.grid_violations == []
    assert planner.problem.gait.step_length == pytest.approx(L + 0.01)
    cold = optimise(planner.problem, quiet=True)
    assert cold.success
    assert r.objective == pytest.approx(cold.objective, rel=1e-6)
    assert np.max(np.abs(r.params - cold.params)) < 1e-5
    assert r.stats["t_replan"] > 0 and r.iterations >= 1


def test_a_step_time_change_scales_the_phases_and_the_start_state_is_held(planner):
    g = planner.problem.gait
    x, vx, y, vy, z, vz = planner.result.params[:6]  # the plan's start state, measured 2 mm and 2 cm/s off
    pos, vel = [x + 0.002, y, z - 0.002], [vx + 0.02, vy, vz]
    r = planner.replan(step_time=g.step_time * 1.04, start=(pos, vel))
    g2 = planner.problem.gait
    assert r.success, r.status
    assert g2.t2 / g2.step_time == pytest.approx(g.t2 / g.step_time) and g2.t3 == pytest.approx(g.t3 * 1.04)
    np.testing.assert_allclose(r.params[:6], [pos[0], vel[0], pos[1], vel[1], pos[2], vel[2]], atol=1e-12)
    check = planner.verify()
    assert check["samples_out_of_reach"] == 0 and check["speed_violations"] == []


def test_bad_replans_are_refused(planner):
    with pytest.raises(InputError, match="start"):
        planner.replan(start=([0.0, 0.0], [0.0, 0.0, 0.0]))
    with pytest.raises(InputError, match="problem"):
        Planner("paper_walk")
