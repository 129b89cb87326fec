"""The trajectory optimiser: feasibility of the solved gait on a dense grid, its cost against the
paper's gait, periodicity of the torso by construction, the start point, the settings table and
the effect of the weights.

Solving is expensive, so the problems here are the repository's ``paper_walk`` with 60 samples
(instead of 200), written into a temporary folder, and every solve is shared by the tests of this
module (module-scoped fixtures). At 40 or 48 samples the solver's optimum stretches the stance
knee so far that the leg is out of reach *between* the samples (the dense re-evaluation is NaN
there): the sample count must be fine enough for the constraints at the samples to hold between
them, so 60 it is.
"""

from __future__ import annotations

from types import SimpleNamespace

import casadi as ca
import known
import numpy as np
import pytest

from naoopt import InputError, cli, models
from naoopt.gait import GaitParameters, analysis, motion, splines
from naoopt.gait.problem import Problem, load_problem
from naoopt.optimise import Builder, Result, Settings, TorsoSpline, optimise
from naoopt.results import folder as results_folder

N = 60  # solver samples per cycle
DENSE = 10 * N  # the dense re-evaluation (results_folder.VERIFY_FACTOR times N)
KNEES = [known.NAOQI_JOINTS.index(j) for j in ("LKneePitch", "RKneePitch")]


# --- shared solves ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory):
    return tmp_path_factory.mktemp("optimise_problems")


@pytest.fixture(scope="module")
def problem(folder) -> Problem:
    """The paper's problem (problems/paper_walk.toml) with N samples."""
    return load_problem(known.write_problem(folder, "paper_walk", known.problem_variant("paper_walk", N)))


@pytest.fixture(scope="module")
def paper_robot(problem) -> models.Robot:
    return models.load(problem.model)


@pytest.fixture(scope="module")
def settings(problem, paper_robot) -> Settings:
    return Settings.from_table(problem.optimise, paper_robot)


@pytest.fixture(scope="module")
def solved(problem, paper_robot) -> Result:
    return optimise(problem, quiet=True, robot=paper_robot)


@pytest.fixture(scope="module")
def on_grid(problem, paper_robot, solved) -> analysis.Analysis:
    """The optimised gait analysed on the solver's own N samples."""
    return analysis.analyse(problem, paper_robot, hips=(solved.spline.hips, solved.params), check=False)


@pytest.fixture(scope="module")
def dense(problem, paper_robot, solved) -> analysis.Analysis:
    """The optimised gait re-evaluated at 10 N samples (every 10th is a solver sample)."""
    return analysis.analyse(problem, paper_robot, hips=(solved.spline.hips, solved.params), samples=DENSE, check=False)


@pytest.fixture(scope="module")
def baseline(problem, paper_robot) -> analysis.Analysis:
    """The published gait on the same N samples."""
    return analysis.analyse(problem, paper_robot)


# --- the solve itself ------------------------------------------------------------------------------
def test_solver_reports_success(solved):
    assert solved.success, solved.status
    assert solved.status == "Solve_Succeeded"
    assert 0 < solved.iterations <= 300
    assert solved.wall_time > 0
    assert solved.grid_violations == []
    assert np.all(np.isfinite(solved.params)) and solved.params.shape == (solved.spline.n_params,)
    assert solved.objective < solved.initial_objective
    tm = solved.timings()
    assert {"total", "function_evaluations", "solver_and_linear_algebra"} <= set(tm)
    assert tm["total"] > 0 and 0 <= tm["function_evaluations"] <= tm["total"]
    assert tm["function_evaluations"] + tm["solver_and_linear_algebra"] == pytest.approx(tm["total"])


# --- 1. feasibility, re-evaluated densely ----------------------------------------------------------
def test_dense_zmp_inside_support_polygon(dense, settings):
    m = dense.margins
    assert len(m) == DENSE
    assert np.all(np.isfinite(m)), f"ZMP undefined (leg out of reach) at t = {dense.t[~np.isfinite(m)]}"
    assert np.min(m) >= 0.0, f"ZMP outside the support polygon by {-np.min(m) * 1e3:.3f} mm"
    # the solver's own samples keep the required margin
    np.testing.assert_allclose(dense.t[::10], np.arange(N) / N * dense.gait.cycle_time, rtol=0, atol=1e-12)
    assert np.min(m[::10]) >= settings.zmp_margin - 1e-6


def test_dense_joint_and_torque_limits(dense, paper_robot, problem, settings):
    q, tau = dense.data["q"], dense.data["tau"]
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(tau))
    assert np.min(dense.data["reach"]) >= 0.0  # both soles within reach everywhere
    assert np.all(q >= paper_robot.lower - 1e-9), np.max(paper_robot.lower - q)
    assert np.all(q <= paper_robot.upper + 1e-9), np.max(q - paper_robot.upper)
    effort = np.nan_to_num(paper_robot.effort, nan=np.inf)
    assert np.all(np.isfinite(effort))  # the paper's model has torque limits
    assert np.all(np.abs(tau) <= effort), np.max(np.abs(tau) - effort)
    # on the solver's samples: the knee-bend margin and the vertical reaction
    assert np.min(q[::10][:, KNEES]) >= problem.knee_margin - 1e-6
    assert np.min(dense.data["fz"][::10]) >= settings.min_vertical_reaction - 1e-6


# --- 2. the cost --------------------------------------------------------------------------------
def test_optimised_cost_below_paper_baseline(baseline, on_grid, solved, settings):
    paper = results_folder.cost(baseline, settings)
    optimised = results_folder.cost(on_grid, settings)
    assert paper > solved.objective
    assert optimised == pytest.approx(solved.objective, rel=1e-6)  # an independent re-evaluation
    # pipeline.cost by hand: the weighted squared torques integrated over the cycle
    tau, dt = on_grid.data["tau"], on_grid.t[1] - on_grid.t[0]
    assert optimised == pytest.approx(float(np.sum(tau**2 @ np.array(settings.weights)) * dt), rel=1e-12)
    assert dt * N == pytest.approx(on_grid.gait.cycle_time)


def test_initial_objective_is_the_start_point_cost(problem, paper_robot, solved, settings):
    """optimise starts from the paper's torso splines (TorsoSpline.fit of the problem's gait)."""
    p0 = solved.spline.fit(problem.gait)
    start = analysis.analyse(problem, paper_robot, hips=(solved.spline.hips, p0), check=False)
    assert results_folder.cost(start, settings) == pytest.approx(solved.initial_objective, rel=1e-6)


@pytest.mark.parametrize("cost", ["torque", "energy"])
def test_nlp_objective_matches_pipeline_cost(problem, paper_robot, cost):
    """The NLP's objective (built per step from local quadratics) against pipeline.cost on the
    whole-cycle analysis, at the start point, for both cost functions."""
    s = Settings.from_table({**problem.optimise, "cost": cost}, paper_robot)
    b = Builder(problem, paper_robot, s)
    nlp, lbg, ubg, labels = b.build()
    assert len(lbg) == len(ubg) == len(labels) == nlp["g"].shape[0]
    p0 = b.start()  # the torso's fit, and the double-support split of that gait as its wrenches
    assert p0.shape == (b.n_params,) and b.n_params == b.spline.n_params + 6 * len(b.wrench_index)
    f = float(ca.Function("f", [nlp["x"]], [nlp["f"]])(p0))
    torso = p0[: b.spline.n_params]
    a = analysis.analyse(problem, paper_robot, hips=(b.spline.hips, torso), check=False, weights=s.weights)
    assert f == pytest.approx(results_folder.cost(a, s), rel=1e-9)


# --- 3. periodicity by construction ---------------------------------------------------------------
def _hips_functions(spline: TorsoSpline) -> ca.Function:
    t = ca.SX.sym("t")
    p = ca.SX.sym("p", spline.n_params)
    h = spline.hips(t, p)
    return ca.Function("hips", [t, p], [h, ca.jacobian(h, t)])


def test_torso_continuous_across_support_change_and_cycle(solved, problem):
    f = _hips_functions(solved.spline)
    T, L, eps = problem.gait.step_time, problem.gait.step_length, 1e-9

    def at(t: float) -> tuple[np.ndarray, np.ndarray]:
        h, hd = f(t, solved.params)
        return np.array(h).ravel(), np.array(hd).ravel()

    (h_before, v_before), (h_at, v_at), (h_after, v_after) = at(T - eps), at(T), at(T + eps)
    np.testing.assert_allclose(h_before, h_at, rtol=0, atol=1e-8)
    np.testing.assert_allclose(h_after, h_at, rtol=0, atol=1e-8)
    np.testing.assert_allclose(v_before, v_at, rtol=0, atol=1e-6)
    np.testing.assert_allclose(v_after, v_at, rtol=0, atol=1e-6)
    # across the cycle end: the world advances two step lengths
    (h_0, v_0), (h_end, v_end), (h_2T, v_2T) = at(0.0), at(2 * T - eps), at(2 * T)
    np.testing.assert_allclose(h_2T, h_0 + [2 * L, 0, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(h_end, h_0 + [2 * L, 0, 0], rtol=0, atol=1e-8)
    np.testing.assert_allclose(v_end, v_0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(v_2T, v_0, rtol=0, atol=1e-12)
    # and the support change is the start mirrored, advanced by one step
    np.testing.assert_allclose(h_at, [h_0[0] + L, -h_0[1], h_0[2]], rtol=0, atol=1e-12)
    np.testing.assert_allclose(v_at, [v_0[0], -v_0[1], v_0[2]], rtol=0, atol=1e-12)


def _q(robot: models.Robot, gait: GaitParameters, solved: Result):
    f = motion.motion_function(robot, gait, hips=solved.spline.hips, n_params=solved.spline.n_params)

    def q(t: float) -> np.ndarray:
        o = f(t=t, p=solved.params)
        assert np.min(np.array(o["reach"])) >= 0, f"out of reach at t = {t}"
        return np.array(o["q"]).ravel()

    return q


def test_same_posture_at_the_support_change(paper_robot, problem, solved):
    """q just before T_step (right stance) equals q at T_step (left stance), and is the mirror of q
    at 0. The posture continuity needs feet that land exactly: the printed swing pieces end 25 um
    short of the step length and 37.5 um below the ground (gait.breakpoint_jumps), which alone moves
    the joints by about a mrad (0.94 mrad measured at the 0.24 m hip height, 3 mrad with the knees
    stretched to their margin, as before the hip-height limit) at the support change, so that part
    uses the constraint-solved feet (C2 splines meeting L and 0 exactly) at the paper's timing,
    with the same optimised torso."""
    T = problem.gait.step_time
    feet = GaitParameters(source="constraints")
    assert (feet.t2, feet.t3, feet.step_time) == (problem.gait.t2, problem.gait.t3, T)
    q = _q(paper_robot, feet, solved)
    np.testing.assert_allclose(q(T - 1e-9), q(T), rtol=0, atol=1e-6)
    np.testing.assert_allclose(q(2 * T - 1e-9), q(0.0), rtol=0, atol=1e-6)
    np.testing.assert_allclose(q(T), known.mirror_q(q(0.0)), rtol=0, atol=1e-9)
    # the problem's own (published) feet: the start and the support change are still mirror images
    qp = _q(paper_robot, problem.gait, solved)
    np.testing.assert_allclose(qp(T), known.mirror_q(qp(0.0)), rtol=0, atol=1e-9)
    jump = np.max(np.abs(qp(T - 1e-9) - qp(T)))
    assert 3e-4 < jump < 2e-2  # the printed feet's landing error, not the torso's


def test_mirror_helper():
    q = np.arange(1.0, 13.0)
    m = known.mirror_q(q)
    np.testing.assert_array_equal(m, [7, -8, 9, 10, 11, -12, 1, -2, 3, 4, 5, -6])
    np.testing.assert_array_equal(known.mirror_q(m), q)


# --- 4. the start point ---------------------------------------------------------------------------
def test_start_point_reproduces_the_papers_torso(problem, solved):
    spline = solved.spline
    p0 = spline.fit(GaitParameters())
    assert p0.shape == (spline.n_params,)
    f = _hips_functions(spline)
    T, L = problem.gait.step_time, problem.gait.step_length
    t = np.arange(200) / 200 * 2 * T  # the paper problem's 200 samples
    H = np.array(f.map(len(t))(t[None, :], np.repeat(p0[:, None], len(t), axis=1))[0]).T
    pub = {k: splines.published(k) for k in ("x_t", "y_t", "z_t")}
    k = (t >= T).astype(int)
    tau = t - k * T
    ref = np.stack([k * L + pub["x_t"](tau), pub["y_t"](t), pub["z_t"](tau)], axis=1)
    err = np.abs(H - ref)
    # Exact at the knots of step 0 (the fit takes the printed values there).
    knots = np.isin(np.round(t, 12), np.round(spline.knots[:-1], 12))
    assert knots.sum() == len(spline.knots) - 1
    assert np.max(err[knots]) < 1e-12
    # In between, the Hermite cannot follow the printed kinks: at the step end the printed x_t and
    # z_t change slope by 0.044 and 0.059 m/s (and x_t jumps 0.23 mm), and the fit's knot 0 (tied
    # to the step end by the mirroring) takes the mean slope. Measured: 0.58 mm (x, near t = 0.46 s),
    # 0.20 mm (y), 0.53 mm (z): more than the ~0.3 mm one might expect, all of it from the kinks.
    assert np.max(err[:, 0]) < 0.65e-3
    assert np.max(err[:, 1]) < 0.25e-3
    assert np.max(err[:, 2]) < 0.6e-3


# --- 6. the [optimise] table ----------------------------------------------------------------------
def test_settings_defaults(paper_robot):
    s = Settings.from_table({}, paper_robot)
    assert s.cost == "torque" and s.weights == (1.0,) * 12
    np.testing.assert_array_equal(s.torque_limits, paper_robot.effort)
    s = Settings.from_table({"weights": {"LKneePitch": 2}, "torque_limits": {"RKneePitch": 1.5}}, paper_robot)
    assert s.weights[3] == 2.0 and s.weights[9] == 1.0 and s.torque_limits[9] == 1.5
    s = Settings.from_table({"torque_limits": {"RKneePitch": 1e6}}, paper_robot)  # the model's limit applies
    assert s.torque_limits[9] == paper_robot.effort[9]


BAD_TABLES = [
    ({"speed": 1.0}, "optimise.speed", "speed"),
    ({"cost": "speed"}, "optimise.cost", "speed"),
    ({"weights": {"LKnee": 1.0}}, "optimise.weights", "LKnee"),
    ({"weights": {"LKneePitch": -1.0}}, "optimise.weights.LKneePitch", "-1.0"),
    ({"interior_knots": 0}, "optimise.interior_knots", "0"),
    ({"jit": "yes"}, "optimise.jit", "yes"),
]


@pytest.mark.parametrize("table,key,got", BAD_TABLES, ids=[c[1] for c in BAD_TABLES])
def test_bad_optimise_table(paper_robot, table, key, got):
    with pytest.raises(InputError) as exc:
        Settings.from_table(table, paper_robot)
    assert exc.value.argument == key
    assert str(exc.value).startswith(f"{key}: expected")
    assert got in str(exc.value)


def test_bad_optimise_table_fails_before_solving(tmp_path, monkeypatch, capsys):
    def must_not_run(*args, **kwargs):
        raise AssertionError("the optimiser ran on a bad [optimise] table")

    monkeypatch.setattr(results_folder, "optimise", must_not_run)
    path = known.write_problem(tmp_path, "bad_cost", known.problem_variant("paper_walk", N, {"cost": "speed"}))
    problem = load_problem(path)  # the file is well-formed; its [optimise] table is checked with the model
    assert problem.optimise["cost"] == "speed"
    out = tmp_path / "results"
    with pytest.raises(InputError) as exc:
        results_folder.run_optimise(path, out=out, quiet=True)
    assert exc.value.argument == "optimise.cost"
    assert not out.exists()
    assert cli.main(["optimise", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(f"naoopt: error: {path}: optimise.cost")  # names file and key
    assert not out.exists()


def test_interior_knots_counts_the_knots(problem, paper_robot):
    for k in (2, 3, 4, 5):
        s = Settings.from_table({"interior_knots": k}, paper_robot)
        knots = Builder(problem, paper_robot, s).spline.knots
        assert len(knots) - 2 == k  # the knots strictly inside the step
        assert knots[0] == 0.0 and knots[-1] == problem.gait.step_time
        assert {problem.gait.t2, problem.gait.t3} <= set(knots)
        assert all(a < b for a, b in zip(knots, knots[1:]))


def test_interior_knots_one_is_honoured_or_rejected(problem, paper_robot):
    try:
        s = Settings.from_table({"interior_knots": 1}, paper_robot)
    except InputError:
        return
    assert len(Builder(problem, paper_robot, s).spline.knots) - 2 == 1


# --- 9. the weights ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def knees_only(folder, paper_robot) -> tuple[Problem, Result]:
    weights = {j: 0.0 for j in known.NAOQI_JOINTS if "Knee" not in j}
    text = known.problem_variant("paper_walk", N, weights=weights)
    problem = load_problem(known.write_problem(folder, "knees_only", text))
    return problem, optimise(problem, quiet=True, robot=paper_robot)


def test_knee_weights_lower_the_knee_torque(knees_only, on_grid, paper_robot, solved):
    problem, result = knees_only
    s = Settings.from_table(problem.optimise, paper_robot)
    assert [w for w in s.weights] == [1.0 if i in KNEES else 0.0 for i in range(12)]
    assert result.success, result.status
    # the double-support split of the re-analysis minimises the same weighted torques
    a = analysis.analyse(problem, paper_robot, hips=(result.spline.hips, result.params), check=False, weights=s.weights)

    def knee_rms(x: analysis.Analysis) -> float:
        return float(np.sqrt(np.mean(x.data["tau"][:, KNEES] ** 2)))

    # the knees-only objective is the cycle time x 2 x (knee RMS)^2; in double support the NLP's
    # wrench variables are IPOPT's, to its tolerance (tol = 1e-6, absolute: 6e-7 here), while the
    # re-analysis solves each sample's split exactly (a QP): hence IPOPT's tolerance, twice
    assert result.objective == pytest.approx(2 * problem.gait.cycle_time * knee_rms(a) ** 2, rel=0, abs=2 * s.tol)
    assert knee_rms(a) <= knee_rms(on_grid) + 1e-6
    assert np.min(a.margins) >= s.zmp_margin - 1e-6


# --- the dense verification of the pipeline ----------------------------------------------------------
def _raised_torso(problem: Problem, robot: models.Robot, dz: float) -> tuple[Settings, SimpleNamespace]:
    """A stand-in Result (verify reads its spline and params) whose torso is the start point raised
    by ``dz``: beyond the legs' reach at some times."""
    s = Settings.from_table(problem.optimise, robot)
    spline = Builder(problem, robot, s).spline
    p = spline.fit(problem.gait)
    p[4::6] += dz  # the z value of every knot
    return s, SimpleNamespace(spline=spline, params=p)


def test_verify_reports_out_of_reach(problem, paper_robot):
    s, r = _raised_torso(problem, paper_robot, 0.035)
    v = results_folder.verify(problem, s, r, paper_robot)
    assert v["samples"] == DENSE
    assert v["min_reach"] < 0
    assert v["max_knee_margin_excess"] > 0


def test_verify_counts_undefined_zmp_as_violations(problem, paper_robot):
    s, r = _raised_torso(problem, paper_robot, 0.035)
    dense = analysis.analyse(problem, paper_robot, samples=DENSE, hips=(r.spline.hips, r.params), check=False)
    undefined = int(np.sum(np.isnan(dense.margins)))
    assert undefined > 0
    v = results_folder.verify(problem, s, r, paper_robot)
    assert v["samples_below_margin"] == int(np.sum(~(dense.margins >= s.zmp_margin - 1e-6)))


def test_the_two_evaluators_reach_one_optimum_with_one_compiled_library(folder, paper_robot, monkeypatch):
    """The default (compiled kernel, chain-rule derivatives, Gauss-Newton Hessian) against CasADi's
    virtual machine with its exact Hessian, on two problems that differ in gait (step length and
    time, solved from the constraints) and weights: the same optimum (cost to 1e-6 relative, torso
    to 1e-5), and no compilation for the second problem (one library per model)."""
    import subprocess

    from naoopt import toolchain  # every compiler run of the package

    first = load_problem(known.write_problem(folder, "ev_a", known.problem_variant("paper_walk", 50, {"tol": 1e-9})))
    text = known.problem_variant("paper_walk", 50, {"tol": 1e-9}, weights={"LHipRoll": 2.0, "RKneePitch": 0.5})
    text = text.replace('source = "published"', 'source = "constraints"\nstep_length = 0.055\nstep_time = 0.52\n'
                        "t2 = 0.104\nt3 = 0.26")  # fmt: skip
    second = load_problem(known.write_problem(folder, "ev_b", text))
    assert second.gait.step_length == 0.055 and second.optimise["weights"]["LHipRoll"] == 2.0
    optimise(first, quiet=True, robot=paper_robot)  # compiles the model's library if it is not cached
    calls = []
    real = subprocess.run
    monkeypatch.setattr(toolchain.subprocess, "run", lambda *a, **k: calls.append(a) or real(*a, **k))
    for p in (first, second):
        c = optimise(p, quiet=True, robot=paper_robot)
        v = optimise(p, quiet=True, robot=paper_robot, evaluator="casadi")
        assert c.success and v.success
        assert c.stats["evaluator"] == "compiled" and v.stats["evaluator"] == "casadi"
        assert c.objective == pytest.approx(v.objective, rel=1e-6)
        assert np.max(np.abs(c.params - v.params)) < 1e-5
    assert calls == [], "the second problem compiled something"


def test_the_working_set_reaches_the_full_problems_optimum(problem, paper_robot, monkeypatch):
    """With a coarse first grid (every third sample) the working set needs more than one round,
    and still ends at the optimum of the NLP holding every row."""
    from naoopt.optimise.solvers import working_set

    full = optimise(problem, quiet=True, robot=paper_robot, working_set=False)
    assert full.success and full.stats["rounds"][0]["rows"] == full.stats["rows"]
    monkeypatch.setattr(working_set, "SPACING", 0.05)
    ws = optimise(problem, quiet=True, robot=paper_robot)
    rounds = ws.stats["rounds"]
    assert ws.success and len(rounds) >= 2 and rounds[0]["rows"] < 0.6 * ws.stats["rows"]
    assert rounds[-1]["added"] == 0 and ws.grid_violations == []  # every row of the full problem holds
    assert ws.objective == pytest.approx(full.objective, rel=1e-6)
    assert np.max(np.abs(ws.params - full.params)) < 1e-5


def test_ipopt_log_keeps_the_iteration_lines_only(problem, paper_robot, capsys):
    optimise(problem, robot=paper_robot, method="ipopt")
    out = capsys.readouterr().out
    assert "iter    objective" in out and "\n   1  " in out
    assert "This is Ipopt" not in out and "Number of Iterations" not in out and "EXIT" not in out
    optimise(problem, robot=paper_robot, method="ipopt", verbose=True)
    out = capsys.readouterr().out
    assert "Number of Iterations" in out and "EXIT: Optimal Solution Found" in out
    r = optimise(problem, robot=paper_robot)  # the default: the SQP prints a table of its own
    out = capsys.readouterr().out
    assert all(x["method"] == "sqp" for x in r.stats["rounds"])
    assert out.count("(Gauss-Newton SQP)") == len(r.stats["rounds"]) and "This is Ipopt" not in out


def test_sqp_and_ipopt_first_reach_one_optimum(problem, paper_robot, solved):
    ip = optimise(problem, quiet=True, robot=paper_robot, method="ipopt")
    assert ip.success and ip.stats["rounds"][0]["method"] == "ipopt"
    assert solved.stats["rounds"][0]["method"] == "sqp"
    assert solved.objective == pytest.approx(ip.objective, rel=1e-6)
    assert np.max(np.abs(solved.params - ip.params)) < 1e-5


def test_an_unknown_evaluator_is_refused(problem):
    with pytest.raises(InputError, match="evaluator"):
        optimise(problem, evaluator="jit")
    with pytest.raises(InputError, match="compiled"):
        optimise(problem, evaluator="casadi", compiled=True)
    with pytest.raises(InputError, match="method"):
        optimise(problem, method="newton")
