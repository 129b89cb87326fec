"""A failed optimisation is carried through: recorded in its folder, refused by every consumer unless
``--force`` (whose outputs then say so), and a simulation's "walked" only where the plan held its limits."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from naoopt import models
from naoopt.cli import main
from naoopt.results.compare import verdicts
from naoopt.results.report import failure, plan_problem
from naoopt.simulate.replay import WALKED_OUTSIDE

ROOT = Path(__file__).resolve().parents[1]
REASON = "zmp by up to 0.0123"


@pytest.fixture()
def failed(tmp_path: Path) -> Path:
    """The committed paper_walk folder (no figures) as a failed optimisation's, with its problem file."""
    (tmp_path / "problems").mkdir()
    shutil.copy(ROOT / "problems" / "paper_walk.toml", tmp_path / "problems")
    folder = tmp_path / "results" / "paper_walk.failed"
    shutil.copytree(ROOT / "results" / "paper_walk", folder, ignore=shutil.ignore_patterns("*.png", "*.gif", "sim_*"))
    s = json.loads((folder / "summary.json").read_text())
    s.pop("simulation", None)
    (folder / "summary.json").write_text(json.dumps({**s, "failure": REASON}))
    return folder


def _one_line(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    return lines[0]


def test_the_failure_is_read_from_the_folder(failed: Path) -> None:
    assert failure(failed) == REASON
    assert failure(ROOT / "results" / "paper_walk") is None
    old = failed.with_name("older.failed")
    failed.rename(old)
    s = json.loads((old / "summary.json").read_text())
    s.pop("failure")
    (old / "summary.json").write_text(json.dumps(s))
    (old / "FAILED").write_text("Maximum_Iterations_Exceeded\nmore\n")
    assert failure(old) == "Maximum_Iterations_Exceeded"  # a folder of an older version


def test_export_naoqi_refuses_a_failed_plan_and_marks_a_forced_one(failed: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "walk.json"
    assert main(["export", "naoqi", str(failed), "--out", str(out)]) == 2
    line = _one_line(capsys.readouterr().err)
    assert line.startswith("naoopt: error: folder:") and REASON in line and "--force" in line
    assert not out.exists() and not (tmp_path / "play_naoqi.py").exists()
    assert main(["export", "naoqi", str(failed), "--out", str(out), "--force"]) == 0
    assert "made from a FAILED plan" in capsys.readouterr().out
    assert json.loads(out.read_text())["failed_plan"] == REASON
    good = tmp_path / "good.json"
    assert main(["export", "naoqi", str(ROOT / "results" / "paper_walk"), "--out", str(good)]) == 0
    assert json.loads(good.read_text())["failed_plan"] is None


def test_export_library_refuses_a_failed_gait_to_check_against(failed: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "lib"
    argv = ["export", "library", str(ROOT / "results" / "library_v5"), "--check", str(failed), "--out", str(out)]
    assert main(argv) == 2
    assert REASON in _one_line(capsys.readouterr().err) and not out.exists()


def test_simulate_refuses_a_failed_plan_and_marks_a_forced_one(failed: Path, capsys) -> None:
    argv = ["simulate", str(failed), "--gait", "optimised", "--cycles", "1", "--no-plots"]
    assert main(argv) == 2
    assert REASON in _one_line(capsys.readouterr().err)
    assert not (failed / "sim_optimised").exists()
    assert main([*argv, "--force"]) == 0
    assert "made from a FAILED plan" in capsys.readouterr().out
    sim = json.loads((failed / "sim_optimised" / "simulation.json").read_text())
    assert sim["from_failed_plan"] == REASON
    assert sim["verdict"] != "walked" and sim["plan_problem"].startswith("the optimisation failed")


def test_walked_only_where_the_plan_held_its_limits() -> None:
    """The paper's splines put the ZMP outside the soles: its replay's verdict is not 'walked'."""
    s = json.loads((ROOT / "results" / "paper_walk_v5" / "summary.json").read_text())
    effort = models.nao_v5().effort
    assert plan_problem(s, "optimised", effort) is None
    assert plan_problem(s, "baseline", effort).startswith("ZMP 11.9 mm outside")
    assert s["simulation"]["baseline"]["walked"] is True  # it walks, physically
    assert s["simulation"]["baseline"]["verdict"] == WALKED_OUTSIDE
    assert s["simulation"]["optimised"]["verdict"] == "walked"
    fast = json.loads(json.dumps(s))
    fast["optimised"]["speed"]["LKneePitch"]["ratio"] = 1.05
    assert plan_problem(fast, "optimised", effort) == "LKneePitch at 1.05x its speed limit"
    strong = json.loads(json.dumps(s))
    strong["optimised"]["torque"]["LHipRoll"]["peak"] = 2 * effort[1]
    assert plan_problem(strong, "optimised", effort) == "LHipRoll at 2.00x its torque limit"
    between = json.loads((ROOT / "results" / "fast_walk" / "summary.json").read_text())
    problem = plan_problem(between, "optimised", models.paper().effort)
    assert problem.startswith("ZMP 1.7 mm outside the support polygon between the solver's samples"), problem
    assert between["simulation"]["optimised"]["verdict"] == WALKED_OUTSIDE
    lines = verdicts(s, effort)
    assert lines[0].startswith("optimised: within every limit") and lines[0].endswith("safe to try in simulation")
    assert lines[1].startswith("published splines, the paper's (a baseline): breaks a limit: ZMP")
    assert all("(a baseline)" in line for line in lines[1:])
    assert np.isfinite(effort).all()
