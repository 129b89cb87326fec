"""Gaits a NAO can execute: joint speed limits, the hip-height posture, and the swing foot as a
variable (``[optimise] feet = "free"``).

The solves are the repository's ``paper_walk`` at 60 samples (as in test_optimise.py, where the
sample count is explained), shared by the tests of this module. The checks are made on a dense
re-evaluation (10x the samples) and, where it matters, against finite differences of the dense
positions rather than the AD derivatives the solver used.
"""

from __future__ import annotations

import casadi as ca
import known
import numpy as np
import pytest

from naoopt import InputError, cli, kinematics, models
from naoopt.gait import analysis
from naoopt.gait.problem import load_problem
from naoopt.optimise import Settings, optimise
from naoopt.results import folder as results_folder

N = 60
DENSE = 10 * N
HIP = (0.205, 0.235)
CLEARANCE = 0.015
#: Between the solver's samples a bound that is active on them is exceeded by the curvature of
#: the path over half a sample (~ (5 ms)^2 x 0.5 m/s^2 / 8 and the like): micrometres. Measured
#: 7 um on the hip height of paper_walk_v5 at 200 samples; this bound is 3x that.
BETWEEN_SAMPLES = 2e-5


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory):
    return tmp_path_factory.mktemp("executable_problems")


def _problem(folder, name: str, options: dict[str, object]):
    return load_problem(known.write_problem(folder, name, known.problem_variant("paper_walk", N, options)))


@pytest.fixture(scope="module")
def fixed(folder):
    problem = _problem(folder, "limits", {"hip_height": list(HIP)})
    robot = models.load(problem.model)
    result = optimise(problem, quiet=True, robot=robot)
    dense = analysis.analyse(problem, robot, samples=DENSE, check=False, **result.motion())
    return problem, robot, result, dense


@pytest.fixture(scope="module")
def free(folder):
    options = {"hip_height": list(HIP), "feet": "free", "foot_clearance": CLEARANCE}
    problem = _problem(folder, "free_feet", options)
    robot = models.load(problem.model)
    result = optimise(problem, quiet=True, robot=robot)
    dense = analysis.analyse(problem, robot, samples=DENSE, check=False, **result.motion())
    return problem, robot, result, dense


def _numerical_qd(a: analysis.Analysis) -> np.ndarray:
    return a.numerical["qd"]


# --- speed limits --------------------------------------------------------------------------------
@pytest.mark.parametrize("which", ["fixed", "free"])
def test_dense_speeds_within_the_limits(which, request):
    problem, robot, result, dense = request.getfixturevalue(which)
    assert result.success, result.status
    limit = robot.velocity
    assert np.all(np.isfinite(limit))
    ad = np.max(np.abs(dense.data["qd"]), axis=0)
    assert np.all(ad <= limit + 1e-9), dict(zip(known.NAOQI_JOINTS, ad / limit))
    # the same from central differences of the dense angles (independent of the AD derivatives)
    num = np.max(np.abs(_numerical_qd(dense)), axis=0)
    assert np.all(num <= limit * (1 + 1e-3)), dict(zip(known.NAOQI_JOINTS, num / limit))
    v = results_folder.verify(problem, Settings.from_table(problem.optimise, robot), result, robot)
    assert v["speed_violations"] == [] and v["max_speed_ratio"] <= 1.0


def test_the_limits_bind_the_speed(fixed):
    """Without a speed limit the optimum asks for more than NAO's knees can do (issue 10's table):
    here the limit is what holds the swing knee (within 2% of its limit on the grid)."""
    problem, robot, result, dense = fixed
    ratio = np.max(np.abs(dense.data["qd"]), axis=0) / robot.velocity
    assert ratio.max() > 0.97


def test_tightened_speed_limit_fails_naming_joint_and_times(folder, capsys):
    limits = {"LKneePitch": 0.5, "RKneePitch": 0.5}  # rad/s: the paper's gait alone needs ~6
    path = known.write_problem(
        folder, "too_slow", known.problem_variant("paper_walk", N, {"velocity_limits": limits, "max_iter": 25})
    )
    out = folder / "results_slow"
    assert cli.main(["optimise", str(path), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "speed limit LKneePitch" in err and "speed limit RKneePitch" in err
    assert "t = " in err  # the times are named
    failed = out / "too_slow.failed"
    assert (failed / "FAILED").is_file() and not (out / "too_slow").exists()
    names = (failed / "FAILED").read_text()
    assert "speed limit LKneePitch" in names


# --- posture -------------------------------------------------------------------------------------
@pytest.mark.parametrize("which", ["fixed", "free"])
def test_hip_height_held_densely(which, request):
    problem, robot, result, dense = request.getfixturevalue(which)
    stance_z = np.where(dense.data["stance"] == 0, dense.data["r_sole"][:, 2], dense.data["l_sole"][:, 2])
    assert np.max(np.abs(stance_z)) < 1e-12
    hip = dense.data["hips"][:, 2]
    assert hip.min() >= HIP[0] - BETWEEN_SAMPLES and hip.max() <= HIP[1] + BETWEEN_SAMPLES, (hip.min(), hip.max())
    # the hip midpoint, recomputed from the forward kinematics of the dense angles on the stance leg
    for i in range(0, DENSE, 37):
        support = "r_sole" if dense.data["stance"][i] == 0 else "l_sole"
        T = np.array(kinematics.forward(robot, support)(dense.data["q"][i]))
        hip_mid_above_sole = -T[2, 3] + robot.joints[0].placement.xyz[2]
        assert abs(hip_mid_above_sole - hip[i]) < 1e-9


@pytest.mark.parametrize(
    "options, key",
    [
        ({"hip_height": [0.24, 0.2]}, "optimise.hip_height"),
        ({"hip_height": 0.23}, "optimise.hip_height"),
        ({"hip_height": [0.2, "high"]}, "optimise.hip_height"),
        ({"velocity_limits": {"LKnee": 3.0}}, "optimise.velocity_limits"),
        ({"velocity_limits": {"LKneePitch": -1.0}}, "optimise.velocity_limits.LKneePitch"),
        ({"feet": "loose"}, "optimise.feet"),
        ({"foot_clearance": -0.01}, "optimise.foot_clearance"),
        ({"foot_clearance": "high"}, "optimise.foot_clearance"),
        ({"clearance_window": [0.8, 0.2]}, "optimise.clearance_window"),
    ],
)
def test_malformed_keys_refused_before_any_computation(folder, monkeypatch, capsys, options, key):
    def must_not_run(*args, **kwargs):
        raise AssertionError("computed on a bad [optimise] table")

    monkeypatch.setattr(results_folder.analysis, "analyse", must_not_run)
    monkeypatch.setattr(results_folder, "optimise", must_not_run)
    name = "bad_" + key.replace(".", "_")
    path = known.write_problem(folder, name, known.problem_variant("paper_walk", N, options))
    out = folder / f"results_{name}"
    with pytest.raises(InputError) as exc:
        results_folder.run_optimise(path, out=out, quiet=True)
    assert exc.value.argument == key
    assert cli.main(["optimise", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(f"naoopt: error: {path}: {key}")
    assert not out.exists()


# --- free feet -----------------------------------------------------------------------------------
def test_free_swing_rests_at_lift_off_and_touch_down(free):
    problem, robot, result, dense = free
    g = problem.gait
    t = ca.SX.sym("t")
    p = ca.DM(result.params)
    xz = result.swing.path(t, p)
    f = ca.Function("v", [t], [ca.jacobian(xz, t)])
    for tt in (g.t2 + 1e-9, g.step_time - 1e-9, g.step_time + g.t2 + 1e-9, 2 * g.step_time - 1e-9):
        assert np.max(np.abs(np.array(f(tt)))) < 1e-6
    # one-sided differences of the dense sole positions at lift-off and touch-down: at rest there,
    # they are no more than the acceleration over one dense sample (the published feet lift off
    # at 0.21 m/s and land at -0.17 m/s)
    dt = dense.t[1] - dense.t[0]
    for name, k in (("l_sole", 0), ("r_sole", 1)):
        pos = dense.data[name]
        acc = np.max(np.abs(np.diff(pos, 2, axis=0))) / dt**2
        i_off, i_down = int(round((k * g.step_time + g.t2) / dt)), int(round((k + 1) * g.step_time / dt)) % DENSE
        v_off = np.abs(pos[i_off + 1] - pos[i_off]) / dt
        v_down = np.abs(pos[i_down - 1] - pos[i_down - 2]) / dt
        for v in (v_off, v_down):
            assert np.max(v) <= 1.5 * acc * dt and np.max(v) < 0.05, (name, v, acc * dt)


def test_free_swing_clearance_and_step_length(free):
    problem, robot, result, dense = free
    g, s = problem.gait, Settings.from_table(problem.optimise, robot)
    tau = dense.t % g.step_time
    a, b = (g.t2 + f * (g.step_time - g.t2) for f in s.clearance_window)
    window = (tau >= a) & (tau <= b)
    swing_z = np.where(dense.data["stance"] == 0, dense.data["l_sole"][:, 2], dense.data["r_sole"][:, 2])
    assert swing_z[window].min() >= CLEARANCE - BETWEEN_SAMPLES
    assert swing_z.min() >= -BETWEEN_SAMPLES  # never below the ground
    L = g.step_length
    # touch-down: the swing path ends at the file's step length, on the ground
    end = np.array(ca.evalf(result.swing.path(g.step_time - 1e-12, ca.DM(result.params)))).ravel()
    assert abs(end[0] - L) < 1e-9 and abs(end[1]) < 1e-9
    # and the dense world soles: the left foot lands L ahead of the right (stance) sole at the end
    # of step 0, the right one 2 L at the end of the cycle (within one dense sample of motion)
    dt = dense.t[1] - dense.t[0]
    left_end = dense.data["l_sole"][int(round(g.step_time / dt)) - 1]
    assert abs(left_end[0] - L) < 1e-4 and abs(left_end[2]) < 1e-4
    assert abs(dense.data["r_sole"][-1][0] - 2 * L) < 1e-4 and abs(dense.data["r_sole"][-1][2]) < 1e-4
    # the soles stay level: the IK solves them flat; the feet and the torso do not turn
    assert np.max(np.abs(dense.data["residual"])) < 1e-9


def test_joint_speeds_continuous_across_the_support_change(free, fixed):
    """With free feet the swing foot lands at rest, so the joint velocities are continuous when it
    becomes the stance foot (the jump is no larger than the sampling error, qdd dt); the
    published feet land at -0.17 m/s and the joint velocities jump there."""
    problem, robot, result, dense = free
    g = problem.gait
    dt = dense.t[1] - dense.t[0]
    qd, qdd = dense.data["qd"], dense.data["qdd"]
    i = int(round(g.step_time / dt))
    jump = np.max(np.abs(qd[i] - qd[i - 1]))
    bound = 2 * dt * np.max(np.abs(qdd[[i - 1, i]]))
    assert jump <= bound, (jump, bound)
    fixed_dense = fixed[3]
    fixed_jump = np.max(np.abs(fixed_dense.data["qd"][i] - fixed_dense.data["qd"][i - 1]))
    assert fixed_jump > 5 * jump, (fixed_jump, jump)
