"""The optimiser's per-model kernel and its compiled library.

Checked against what it replaces and what it stands for: the whole-cycle analysis (world
trajectories, IK, the recursive dynamics: a separate code path) at the solver's samples, central
finite differences of its Jacobian, numpy for the Gauss-Newton block, the symbolic functions for
the compiled ones, and the committed sources for staleness.
"""

from __future__ import annotations

import json
from dataclasses import replace

import casadi as ca
import known
import numpy as np
import pytest

from naoopt import models
from naoopt.gait import analysis, load_problem
from naoopt.optimise import Builder, kernel
from naoopt.optimise.kernel import sources as library
from naoopt.optimise.problem.samples import Y


@pytest.fixture(scope="module", params=["paper_walk_v5", "uphill_v5", "free_feet_v5"])
def case(request):
    problem = replace(load_problem(known.PROBLEMS / f"{request.param}.toml"), samples=40)
    b = Builder(problem)
    return problem, b


def _local_states(b, step, x):
    B, c = b.kernel_basis(step)
    return (B @ x + c).reshape(len(b.step_times(step)), kernel.N_L).T


def test_kernel_matches_the_analysis_at_the_samples(case):
    """q, qd, tau (the stance reading: the start's wrenches set to zero), ZMP, fz, the ground's
    wrench, hip height and swing height against naoopt.gait.analyse of the same torso (and swing),
    on flat ground, on a slope and with free feet."""
    problem, b = case
    x = b.start()
    x[b.n_motion :] = 0.0
    a = analysis.analyse(problem, b.robot, check=False, hips=(b.spline.hips, x[: b.n_motion]),
                         swing=None if b.swing is None else b.swing.path)  # fmt: skip
    y_fn = library.symbolic(b.robot)
    for step in (0, 1):
        ts = b.step_times(step)
        idx = [int(np.argmin(np.abs(a.t - t))) for t in ts]
        y = np.array(y_fn[f"nlp_y{step}"].map(len(ts))(_local_states(b, step, x), b.kernel_constants()))
        for name, key, k in (("q", "q", 12), ("qd", "qd", 12), ("tau", "tau_stance", 12), ("zmp", "zmp", 2)):
            np.testing.assert_allclose(y[Y[name] : Y[name] + k].T, a.data[key][idx], rtol=0, atol=1e-9)
        np.testing.assert_allclose(y[Y["fz"]], a.data["fz"][idx], rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(y[Y["hip_z"]], a.data["hips"][idx, 2], atol=1e-12)
        np.testing.assert_allclose(y[Y["swing_z"]], a.data["swing_z"][idx], atol=1e-12)
        np.testing.assert_allclose(y[Y["wrench"] : Y["wrench"] + 6].T, a.data["wrench"][idx], atol=1e-9)


def test_jacobian_against_central_differences(case):
    _, b = case
    rng = np.random.default_rng(3)
    x = b.start()
    f = library.symbolic(b.robot)
    a = b.kernel_constants()
    for step in (0, 1):
        L = _local_states(b, step, x)
        i = int(rng.integers(L.shape[1]))
        loc = L[:, i].copy()
        loc[18:24] = rng.normal(0, [1, 1, 5, 0.1, 0.1, 0.05])  # a wrench, also at single-support samples
        y, J = (np.array(v) for v in f[f"nlp_j{step}"](loc, a))
        np.testing.assert_array_equal(y.ravel(), np.array(f[f"nlp_y{step}"](loc, a)).ravel())
        h = 1e-6
        for k, d in enumerate(kernel.DIRS):
            e = np.zeros(kernel.N_L)
            e[d] = h
            fd = (np.array(f[f"nlp_y{step}"](loc + e, a)) - np.array(f[f"nlp_y{step}"](loc - e, a))) / (2 * h)
            # central differences: O(h^2) truncation and O(eps/h) round-off on O(1-100) outputs
            np.testing.assert_allclose(J[:, k], fd.ravel(), rtol=1e-6, atol=1e-6 * max(1.0, np.abs(fd).max()))


def test_gauss_newton_block_against_numpy():
    rng = np.random.default_rng(5)
    J, y = rng.normal(size=(len(Y) and 56, kernel.N_D)), rng.normal(size=56)
    w = rng.uniform(0.5, 2, 12)
    gn = kernel.gauss_newton()
    t, v = slice(Y["tau"], Y["tau"] + 12), slice(Y["qd"], Y["qd"] + 12)
    a = kernel.constants(9.81, np.eye(3), tuple(w), "torque", 1e-3)
    np.testing.assert_allclose(np.array(gn(J, y, a)), 2 * J[t].T @ np.diag(w) @ J[t], rtol=1e-12, atol=1e-12)
    a = kernel.constants(9.81, np.eye(3), tuple(w), "energy", 0.05)
    P = y[t] @ y[v]
    dP = J[t].T @ y[v] + J[v].T @ y[t]
    want = 0.05**2 / (P**2 + 0.05**2) ** 1.5 * np.outer(dP, dP)
    np.testing.assert_allclose(np.array(gn(J, y, a)), want, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("name", known.MODEL_NAMES)
def test_committed_kernel_sources_are_fresh_and_compiled_equals_symbolic(name):
    """codegen/nlp/<model>/ is what today's code generates (else: naoopt codegen --nlp --model
    <model>), and its compiled library computes what CasADi's functions compute."""
    robot = models.load(name)
    folder = library.COMMITTED / name
    assert library.fresh(folder, robot), f"stale: run 'naoopt codegen --nlp --model {name}'"
    manifest = json.loads((folder / "manifest.json").read_text())
    assert set(manifest["functions"]) == {f.name() for f in library.kernel_functions(robot)}
    compiled, symbolic = library.functions(robot), library.symbolic(robot)
    rng = np.random.default_rng(1)
    loc = np.concatenate([[-0.01, 0.05, 0.22], rng.normal(0, 0.1, 6), [0.02, 0.1, 0.01], rng.normal(0, 0.1, 6),
                          rng.normal(0, 1, 6)])  # fmt: skip
    a = kernel.constants((0.3, -0.2, -9.8), np.eye(3), tuple(rng.uniform(0.5, 2, 12)), "torque", 1e-3)
    for key in ("nlp_y0", "nlp_j1"):
        for got, want in zip(compiled[key].call([loc, a]), symbolic[key].call([loc, a])):
            np.testing.assert_allclose(np.array(got), np.array(want), rtol=1e-12, atol=1e-12)
    J = np.array(symbolic["nlp_j0"](loc, a)[1])
    y = np.array(symbolic["nlp_y0"](loc, a))
    np.testing.assert_allclose(np.array(compiled["nlp_gn"](J, y, a)), np.array(symbolic["nlp_gn"](J, y, a)),
                               rtol=1e-12, atol=1e-12)  # fmt: skip


def test_a_stale_source_folder_is_not_used(tmp_path):
    robot = models.paper()
    folder = library.generate(robot, tmp_path / "k")
    assert library.fresh(folder, robot)
    src = folder / "nlp_y0.c"
    src.write_text(src.read_text() + "\n/* edited */\n")
    assert not library.fresh(folder, robot)
    assert not library.fresh(folder, models.load("nao_v5"))


def test_kernel_rejects_a_bad_step():
    from naoopt import InputError

    with pytest.raises(InputError, match="step"):
        kernel.sample(models.paper(), 2)
    assert isinstance(kernel.jacobian(models.paper(), 0), ca.Function)


def test_the_committed_kernel_is_stale_for_a_changed_inertia():
    """One torso inertia changed by 1e-6 relative: the committed kernel of nao_v5 is not used for it."""
    robot = models.load("nao_v5")
    t = robot.torso
    other = replace(robot, torso=replace(t, inertia=(t.inertia[0] * (1 + 1e-6), *t.inertia[1:])))
    assert library.stale(library.COMMITTED / "nao_v5", robot) == []
    assert library.stale(library.COMMITTED / "nao_v5", other) == ["the model's parameters changed (parameters_sha256)"]
