"""``naoopt sweep``: a 4-point sweep on a LocalCluster equals ``naoopt optimise`` on its points; a
rerun solves nothing, a deleted point alone is solved again; a point made infeasible is recorded as
failed while the others finish; ``--scheduler`` runs the points on a real scheduler and workers;
malformed sweep files are refused before anything runs, naming the key.

The solves are the session's (tests/conftest.py: ``grid_sweep``, 4 points of the paper's model at
60 samples on 2 workers; ``held_out_sweep``, 2 points on a scheduler and workers started as
processes); every cluster, scheduler and worker binds to 127.0.0.1, has no dashboard, and is
stopped by the fixture or test that started it.
"""

from __future__ import annotations

import csv
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import known
import numpy as np
import pytest
import sweeps

from naoopt import cli, models
from naoopt.sweep import FIGURES, load_sweep, read_table, run_sweep, toml_text
from naoopt.sweep.derived import evaluate
from naoopt.sweep.run import _compiled_keys
from naoopt.sweep.tasks import install_library

POINTS = (
    "step_length_0.04-step_time_0.45",
    "step_length_0.04-step_time_0.55",
    "step_length_0.06-step_time_0.45",
    "step_length_0.06-step_time_0.55",
)
#: sweep.csv's figures and where naoopt optimise's summary.json has them.
SUMMARY = {
    "cost": ("optimised", "cost"),
    "baseline_cost": ("baseline", "cost"),
    "energy": ("optimised", "energy"),
    "peak_speed_ratio": ("optimised", "peak_speed_ratio"),
    "zmp_margin": ("optimised", "zmp", "min_margin"),
    "zmp_margin_dense": ("verification", "min_zmp_margin"),
    "hip_height_min": ("optimised", "hip_height", "min"),
    "hip_height_max": ("optimised", "hip_height", "max"),
    "stance_knee_min": ("optimised", "stance_knee", "min"),
}


def _get(d: dict, *keys: str) -> object:
    for k in keys:
        d = d[k]
    return d


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def reference(grid_sweep, tmp_path_factory) -> Path:
    """``naoopt optimise`` on each point's problem file (the command, two at a time)."""
    out = tmp_path_factory.mktemp("reference")
    procs = []
    for name in POINTS:
        cmd = [sys.executable, "-m", "naoopt", "optimise", str(grid_sweep.folder / name / f"{name}.toml")]
        procs.append(
            subprocess.Popen([*cmd, "--out", str(out), "--quiet"], env=sweeps.env(), stdout=subprocess.DEVNULL)
        )
        if len(procs) % 2 == 0:
            assert [p.wait() for p in procs[-2:]] == [0, 0]
    return out


# --- a 4-point sweep on a LocalCluster -------------------------------------------------------------
def test_a_sweep_writes_a_folder_per_point_a_table_and_plots(grid_sweep):
    folder = grid_sweep.folder
    assert grid_sweep.run.ok and sorted(grid_sweep.run.ran) == sorted(POINTS)
    for name in POINTS:
        info = json.loads((folder / name / "point.json").read_text())
        timing = json.loads((folder / name / "timing.json").read_text())
        assert info["status"] == "solved" and timing["worker"].startswith("tcp://127.0.0.1:")
        assert "worker" not in info and "point_time" not in info and timing["point_time"] > 0
        for f in ("summary.json", "optimised.csv", "baseline.csv", "zmp.png", f"{name}.toml"):
            assert (folder / name / f).is_file(), f
    with open(folder / "sweep.csv", newline="") as fh:
        header = next(csv.reader(fh))
    assert header == ["point", "gait.step_length", "gait.step_time", "status", *FIGURES]
    rows = read_table(folder / "sweep.csv")
    assert [r["point"] for r in rows] == list(POINTS)
    assert [(float(r["gait.step_length"]), float(r["gait.step_time"])) for r in rows] == [
        (0.04, 0.45),
        (0.04, 0.55),
        (0.06, 0.45),
        (0.06, 0.55),
    ]
    assert {r["status"] for r in rows} == {"solved"}
    assert grid_sweep.run.plots == ["sweep_step_length__step_time.png"]
    assert known.is_png(folder / grid_sweep.run.plots[0])
    assert not list(folder.glob(".*")), "no temporary files left"


def test_the_figures_equal_those_of_naoopt_optimise_on_the_same_points(grid_sweep, reference):
    effort = models.paper().effort
    for r in read_table(grid_sweep.folder / "sweep.csv"):
        ref = json.loads((reference / r["point"] / "summary.json").read_text())
        for col, keys in SUMMARY.items():
            assert math.isclose(float(r[col]), _get(ref, *keys), rel_tol=1e-9), (r["point"], col)
        peak = max(ref["optimised"]["torque"][j]["peak"] / e for j, e in zip(known.NAOQI_JOINTS, effort))
        assert math.isclose(float(r["peak_torque_ratio"]), peak, rel_tol=1e-9)
        assert int(r["iterations"]) == ref["solver"]["iterations"]
        assert r["solver_status"] == ref["solver"]["status"] == "Solve_Succeeded"
        mine = grid_sweep.folder / r["point"]
        assert set(_snapshot(mine)) == set(_snapshot(reference / r["point"])) | {"point.json", f"{r['point']}.toml"}
        a = np.loadtxt(mine / "optimised.csv", delimiter=",", skiprows=1, usecols=range(3, 51))
        b = np.loadtxt(reference / r["point"] / "optimised.csv", delimiter=",", skiprows=1, usecols=range(3, 51))
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12)


def test_progress_lines_count_done_failed_running_and_time_left(grid_sweep):
    lines = grid_sweep.lines
    assert lines[0].startswith("sweep grid: 4 points over gait.step_length, gait.step_time; 0 solved earlier")
    assert "a LocalCluster of 2 workers on 127.0.0.1" in lines[1]
    steps = [line for line in lines if line.startswith("[")]
    assert [s.split("]")[0] for s in steps] == ["[1/4", "[2/4", "[3/4", "[4/4"]
    assert all("done" in s and "failed 0" in s and "running" in s for s in steps)
    assert all("left" in s for s in steps[:-1]) and "left" not in steps[-1]
    assert lines[-1].startswith("sweep grid: 4 solved, 0 failed of 4 (4 run in")


def test_a_rerun_solves_nothing(grid_sweep):
    before = {name: _snapshot(grid_sweep.folder / name) for name in POINTS}
    lines: list[str] = []
    run = run_sweep(grid_sweep.path, grid_sweep.out, progress=lines.append)
    assert run.ran == [] and run.ok
    assert lines[0].endswith("4 solved earlier, 0 failed earlier; 0 to run")
    assert not any("LocalCluster" in line for line in lines), "no cluster is started for nothing"
    assert {name: _snapshot(grid_sweep.folder / name) for name in POINTS} == before


def test_deleting_a_point_reruns_only_that_point(grid_sweep):
    gone = POINTS[1]
    old = {r["point"]: r for r in read_table(grid_sweep.folder / "sweep.csv")}
    others = {name: _snapshot(grid_sweep.folder / name) for name in POINTS if name != gone}
    shutil.rmtree(grid_sweep.folder / gone)
    run = run_sweep(grid_sweep.path, grid_sweep.out, workers=1, progress=lambda line: None)
    assert run.ran == [gone] and run.ok
    assert {name: _snapshot(grid_sweep.folder / name) for name in POINTS if name != gone} == others
    new = {r["point"]: r for r in read_table(grid_sweep.folder / "sweep.csv")}
    for col in ("cost", "energy", "peak_speed_ratio", "zmp_margin", "iterations"):
        assert math.isclose(float(new[gone][col]), float(old[gone][col]), rel_tol=1e-9), col
    assert {k: new[k] for k in new if k != gone} == {k: old[k] for k in old if k != gone}


def test_the_key_is_the_whole_problem(grid_sweep, tmp_path):
    """Writing a default out keeps every key; changing the base changes every key; names stay."""
    keys = [p.key for p in load_sweep(grid_sweep.path).points]
    assert len(set(keys)) == 4
    problems = tmp_path / "problems"
    sweeps.write(problems, "grid", sweeps.GRID)
    (problems / "base.toml").write_text(sweeps.base_text().replace("[optimise]", "[optimise]\ntol = 1e-6"))
    same = load_sweep(problems / "grid.toml")
    assert [p.key for p in same.points] == keys
    (problems / "base.toml").write_text(sweeps.base_text().replace("knee_margin = 0.05", "knee_margin = 0.06"))
    other = load_sweep(problems / "grid.toml")
    assert [p.name for p in other.points] == list(POINTS)
    assert not set(p.key for p in other.points) & set(keys)


# --- an existing cluster, and a point made infeasible ----------------------------------------------
def test_scheduler_runs_the_points_on_the_clusters_workers(held_out_sweep):
    s = held_out_sweep
    assert f"on the cluster at {s.address} (2 worker threads)" in s.stdout
    assert s.address.startswith("tcp://127.0.0.1:") and all(w.startswith("tcp://127.0.0.1:") for w in s.workers)
    for name in ("centre", "infeasible.failed"):
        assert json.loads((s.folder / name / "timing.json").read_text())["worker"] in s.workers
    assert all(code is not None for code in s.stopped), "the scheduler and worker processes were stopped"


def test_an_infeasible_point_is_recorded_as_failed_and_the_others_finish(held_out_sweep):
    s = held_out_sweep
    assert s.code == 1
    rows = {r["point"]: r for r in read_table(s.folder / "sweep.csv")}
    assert rows["centre"]["status"] == "solved" and (s.folder / "centre" / "optimised.csv").is_file()
    bad = rows["infeasible"]
    assert bad["status"] == "failed" and bad["folder"] == "infeasible.failed"
    assert bad["solver_status"] != "Solve_Succeeded" and "zmp" in bad["failure"].lower()
    assert (s.folder / "infeasible.failed" / "FAILED").is_file() and not (s.folder / "infeasible").exists()
    assert "sweep held_out: 1 solved, 1 failed of 2" in s.stdout


def test_failed_points_are_kept_unless_retried(held_out_sweep):
    s = held_out_sweep
    lines: list[str] = []
    assert run_sweep(s.path, s.out, progress=lines.append).ran == []
    assert "1 failed earlier (kept: --retry-failed runs them again); 0 to run" in lines[0]
    run = run_sweep(s.path, s.out, workers=1, retry_failed=True, progress=lines.append)
    assert run.ran == ["infeasible"] and run.failed == 1 and run.solved == 1


# --- malformed sweep files -------------------------------------------------------------------------
BAD = {
    "unknown key path": ('"gait.stepp_length" = [0.04, 0.06]', "grid.gait.stepp_length"),
    "unknown table": ('"walk.speed" = [0.1]', "grid.walk.speed"),
    "empty axis": ('"gait.step_length" = []', "grid.gait.step_length"),
    "wrong type": ('"gait.step_length" = [0.04, "long"]', "grid.gait.step_length"),
    "wrong type in optimise": ('"optimise.zmp_margin" = [0.005, true]', "grid.optimise.zmp_margin"),
    "bad range": ('"gait.step_time" = { start = 0.4, stop = 0.6, num = 0 }', "grid.gait.step_time.num"),
    "range keys": ('"gait.step_time" = { start = 0.4, stop = 0.6 }', "grid.gait.step_time"),
    "invalid point": ('"gait.step_time" = [0.5, -0.2]', "grid.gait.step_time"),
}


def _cli(argv: list[str], capsys) -> tuple[int, str]:
    code = cli.main(argv)
    return code, capsys.readouterr().err


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_malformed_sweep_is_refused_naming_the_key(tmp_path, capsys, case):
    line, key = BAD[case]
    path = sweeps.write(tmp_path / "problems", "bad", f'base = "base.toml"\n[grid]\n{line}\n' + sweeps.DERIVED)
    code, err = _cli(["sweep", str(path), "--out", str(tmp_path / "results")], capsys)
    assert code == 2 and err.count("\n") == 1 and err.startswith("naoopt: error: ")
    assert f"{path}: {key}: expected" in err
    assert not (tmp_path / "results").exists(), "nothing written"


@pytest.mark.parametrize(
    "text, key",
    [
        ('base = "paper_walk.toml"\n[grid]\n"gait.step_length" = [0.04, 0.06]\n', "grid.gait.step_length"),
        ('base = "nothing.toml"\n[grid]\nknee_margin = [0.1]\n', "base"),
        ('base = "base.toml"\nworkers = 2\n[grid]\nknee_margin = [0.1]\n', "workers"),
        (
            'base = "base.toml"\n[grid]\nknee_margin = [0.1]\n[derived]\n"gait.t2" = "0.2 * gait.pace"\n',
            "derived.gait.t2",
        ),
        (
            'base = "base.toml"\n[grid]\nknee_margin = [0.1]\n[derived]\n"gait.t2" = "__import__(\'os\')"\n',
            "derived.gait.t2",
        ),
        ('base = "base.toml"\n[[points]]\n"optimise.cost" = "speed"\n', "points[0].optimise.cost"),
        ('base = "base.toml"\npoints = []\n', "points"),
        ('base = "base.toml"\n[grid]\nknee_margin = [0.1]\n[[points]]\nknee_margin = 0.1\n', "grid"),
    ],
    ids=[
        "published base",
        "missing base",
        "unknown top key",
        "derived key",
        "derived code",
        "point value",
        "no points",
        "both",
    ],
)
def test_malformed_sweeps_name_the_key(tmp_path, capsys, text, key):
    problems = tmp_path / "problems"
    path = sweeps.write(problems, "bad", text)
    (problems / "paper_walk.toml").write_text((known.PROBLEMS / "paper_walk.toml").read_text())
    code, err = _cli(["sweep", str(path), "--out", str(tmp_path / "results")], capsys)
    assert code == 2 and f": {key}: expected" in err and err.count("\n") == 1, err
    assert not (tmp_path / "results").exists()


def test_a_published_base_names_the_swept_gait_key(tmp_path):
    problems = tmp_path / "problems"
    (problems).mkdir()
    (problems / "paper_walk.toml").write_text((known.PROBLEMS / "paper_walk.toml").read_text())
    (problems / "s.toml").write_text('base = "paper_walk.toml"\n[grid]\n"gait.step_time" = [0.4, 0.5]\n')
    with pytest.raises(
        Exception, match=r"grid\.gait\.step_time: expected a base problem with \[gait\] source = 'constraints'"
    ):
        load_sweep(problems / "s.toml")


# --- the pieces --------------------------------------------------------------------------------------
def test_ranges_lists_and_names():
    s = load_sweep(known.PROBLEMS / "posture_sweep_v5.toml")
    bands = [p.params["optimise.hip_height"] for p in s.points]
    assert len(bands) == 10 and bands[0] == [0.1975, 0.2025] and bands[-1] == [0.2425, 0.2475]
    assert np.allclose(np.diff(np.mean(bands, axis=1)), 0.005)
    assert s.points[0].name == "hip_height_0.1975_0.2025"
    assert s.points[3].problem.optimise["hip_height"] == [0.2125, 0.2175]
    lib = load_sweep(known.PROBLEMS / "library_v5.toml")
    p = lib.points[0]
    assert p.name == "step_length_0.03-step_time_0.4" and p.problem.gait.t2 == 0.08 and p.problem.gait.t3 == 0.2
    assert p.problem.gait.l_max == pytest.approx(0.5348 * 0.03, abs=1e-12)


def test_derived_expressions_are_arithmetic_only():
    values = {"gait.step_time": 0.4, "optimise.hip_height": [0.2, 0.21]}
    assert evaluate("0.2 * gait.step_time", values.get, "w") == 0.08
    assert evaluate("[gait.step_time / 2, -1 ** 2]", values.get, "w") == [0.2, -1.0]
    assert evaluate("optimise.hip_height[1] + 0.01", values.get, "w") == 0.22
    for bad in ("gait.step_time.__class__", "open('x')", "1 / 0", "gait.nothing", "lambda: 1"):
        with pytest.raises(Exception, match="^w: expected"):
            evaluate(bad, values.get, "w")


def test_point_files_read_back_as_their_problem(grid_sweep):
    import tomllib

    for p in load_sweep(grid_sweep.path).points:
        assert tomllib.loads(p.toml) == p.data
    data = {"a": 1, "b": {"c": [0.1, 1e-7, float("inf")], "d": {"e": 'x"y'}}, "f": True}
    assert tomllib.loads(toml_text(data)) == data


def test_compiled_libraries_are_one_per_model_and_installed_once(tmp_path, monkeypatch):
    """Hip heights, limits and gaits (the library's 9 step lengths and times) share the model's kernel."""
    posture = load_sweep(known.PROBLEMS / "posture_sweep_v5.toml")
    assert posture.compiled and set(_compiled_keys(list(posture.points)).values()) == {"nao_v5"}
    lib = load_sweep(known.PROBLEMS / "library_v5.toml")
    assert len({p.problem.gait for p in lib.points}) == 9
    assert set(_compiled_keys(list(lib.points)).values()) == {"nao_v5"}
    monkeypatch.setenv("NAOOPT_CACHE", str(tmp_path))
    install_library(("nlp-x.so", b"first"))
    install_library(("nlp-x.so", b"second"))
    assert (tmp_path / "nlp-x.so").read_bytes() == b"first" and sorted(p.name for p in tmp_path.iterdir()) == [
        "nlp-x.so"
    ]


def test_naoopt_optimise_on_a_sweep_file_points_to_naoopt_sweep(capsys):
    code, err = _cli(["optimise", str(known.PROBLEMS / "library_v5.toml")], capsys)
    assert code == 2 and "this is a sweep file: run it with 'naoopt sweep'" in err
