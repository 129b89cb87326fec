"""``naoopt optimise`` and ``naoopt compare`` end to end: the results folder of a successful run,
a failed run as a result (its own folder, the earlier result untouched), and the command line.

Every run writes into a temporary folder (never the repository's results/). The feasible problem
is the repository's ``paper_walk`` with 60 samples; the infeasible one asks for a 60 mm ZMP margin,
more than half the sole's width (88 mm), which no ZMP in single support can keep.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from types import SimpleNamespace

import known
import numpy as np
import pytest

from naoopt import cli
from naoopt.gait.problem import load_problem
from naoopt.results import compare, folder

N = 60
NAME = "walk"
HALF_SOLE_WIDTH = (0.050 + 0.038) / 2  # the paper_walk support polygon's y extent, halved
INFEASIBLE_MARGIN = 0.06
INFEASIBLE = {"zmp_margin": INFEASIBLE_MARGIN, "max_iter": 20}


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> SimpleNamespace:
    """A successful run of ``walk.toml``, then the same file made infeasible and run again."""
    base = tmp_path_factory.mktemp("pipeline")
    problems, out = base / "problems", base / "results"
    problems.mkdir()
    path = known.write_problem(problems, NAME, known.problem_variant("paper_walk", N))
    summary, target, ok = folder.run_optimise(path, out=out, quiet=True)
    before = _snapshot(target)
    path.write_text(known.problem_variant("paper_walk", 40, INFEASIBLE))
    bad_summary, bad_target, bad_ok = folder.run_optimise(path, out=out, quiet=True)
    return SimpleNamespace(
        path=path,
        out=out,
        summary=summary,
        target=target,
        ok=ok,
        before=before,
        bad_summary=bad_summary,
        bad_target=bad_target,
        bad_ok=bad_ok,
    )


# --- 8. the results of a successful run ------------------------------------------------------------
def test_successful_run_folder(runs):
    assert runs.ok
    assert runs.target == runs.out / NAME
    files = set(runs.before)
    assert {"summary.json", "baseline.csv", "optimised.csv"} <= files
    assert "FAILED" not in files
    assert any(f.endswith(".png") for f in files)


def test_summary_json(runs):
    s = json.loads((runs.target / "summary.json").read_text())
    returned = json.loads(json.dumps(runs.summary))
    timing = returned.pop("timing")  # the wall times go to timing.json, not to summary.json
    assert s == returned  # what run_optimise returned is what it wrote
    assert json.loads((runs.target / "timing.json").read_text()) == timing
    assert timing["solver"]["wall_time"] > 0
    assert s["problem"] == NAME and s["samples"] == N
    sv = s["solver"]
    assert sv["status"] == "Solve_Succeeded" and sv["success"] is True
    assert isinstance(sv["iterations"], int) and sv["iterations"] > 0
    assert "wall_time" not in sv and "timings" not in sv
    assert math.isfinite(sv["objective"])
    assert s["violations"] == []
    for which in ("baseline", "optimised"):
        g = s[which]
        assert set(g["torque"]) == set(known.NAOQI_JOINTS)
        for j in known.NAOQI_JOINTS:
            rms, peak = g["torque"][j]["rms"], g["torque"][j]["peak"]
            assert 0 <= rms <= peak and math.isfinite(peak)
        assert g["energy"] > 0
        assert math.isfinite(g["zmp"]["min_margin"])
        assert g["samples"] == N
    assert s["optimised"]["cost"] == pytest.approx(sv["objective"], rel=1e-6)
    assert s["baseline"]["cost"] > s["optimised"]["cost"]
    assert s["optimised"]["zmp"]["min_margin"] >= s["settings"]["zmp_margin"] - 1e-6
    assert s["baseline"]["zmp"]["min_margin"] < s["optimised"]["zmp"]["min_margin"]  # the paper's ZMP leaves the sole
    v = s["verification"]
    assert v["samples"] == folder.VERIFY_FACTOR * N == 10 * N
    assert v["required_zmp_margin"] == s["settings"]["zmp_margin"]
    assert 0 <= v["min_zmp_margin"] and v["samples_outside_polygon"] == 0
    assert v["max_torque_excess"] <= 0 and v["max_joint_limit_excess"] <= 0
    assert v["min_reach"] >= 0


def _read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def test_optimised_csv_matches_baseline_columns(runs):
    head_b, rows_b = _read_csv(runs.target / "baseline.csv")
    head_o, rows_o = _read_csv(runs.target / "optimised.csv")
    assert head_o == head_b
    assert len(rows_o) == len(rows_b) == N
    assert all(len(r) == len(head_o) for r in rows_o)
    # the torque columns agree with the summary's RMS (the CSV holds 10 significant digits)
    col = {h: i for i, h in enumerate(head_o)}
    for j in known.NAOQI_JOINTS:
        tau = np.array([float(r[col[f"tau_{j}"]]) for r in rows_o])
        assert np.sqrt(np.mean(tau**2)) == pytest.approx(runs.summary["optimised"]["torque"][j]["rms"], rel=1e-8)
    np.testing.assert_array_equal([r[col["support"]] for r in rows_o], [r[col["support"]] for r in rows_b])


# --- 5. failure is a result ---------------------------------------------------------------------------
def test_infeasible_run_is_a_failed_result(runs):
    assert runs.bad_ok is False
    assert runs.bad_target == runs.out / f"{NAME}.failed"
    s = json.loads((runs.bad_target / "summary.json").read_text())
    assert s["solver"]["status"] == runs.bad_summary["solver"]["status"]
    assert s["samples"] == 40 and s["settings"]["zmp_margin"] == INFEASIBLE_MARGIN
    assert s["solver"]["iterations"] <= INFEASIBLE["max_iter"]
    kinds = {v["constraint"] for v in s["violations"]}
    assert "zmp" in kinds
    for v in s["violations"]:
        assert 0 <= v["from_t"] <= v["to_t"] < 1.0  # within the cycle
        assert v["max_by"] > 0 and v["samples"] >= 1
    zmp = next(v for v in s["violations"] if v["constraint"] == "zmp")
    # in single support the ZMP can be at most half the sole's width inside it
    assert zmp["max_by"] >= INFEASIBLE_MARGIN - HALF_SOLE_WIDTH - 1e-6
    assert zmp["from_t"] <= 0.1 + 1e-9  # by the first single-support sample
    failed = (runs.bad_target / "FAILED").read_text().splitlines()
    assert failed[0] == s["solver"]["status"]
    assert any("zmp" in line for line in failed[1:])
    assert {"baseline.csv", "optimised.csv"} <= {p.name for p in runs.bad_target.iterdir()}


def test_infeasible_run_leaves_the_earlier_result_untouched(runs):
    assert _snapshot(runs.target) == runs.before
    # nothing else left behind (temporary folders are swapped in or removed)
    assert {p.name for p in runs.out.iterdir()} == {NAME, f"{NAME}.failed"}


def test_violation_sample_counts(runs):
    s = runs.bad_summary
    for v in s["violations"]:
        assert v["samples"] <= s["samples"], v


def test_cli_optimise_failure(tmp_path, capsys):
    path = known.write_problem(tmp_path, NAME, known.problem_variant("paper_walk", 40, INFEASIBLE))
    out = tmp_path / "results"
    assert cli.main(["optimise", str(path), "--out", str(out), "--quiet"]) == 1
    captured = capsys.readouterr()
    s = json.loads((out / f"{NAME}.failed" / "summary.json").read_text())
    # CasADi's own warnings (NaN trial points of IPOPT) may come first on stderr
    err = captured.err.splitlines()
    start = next(i for i, line in enumerate(err) if line.startswith("naoopt: "))
    err = err[start:]
    assert err[0] == f"naoopt: optimisation failed: {s['solver']['status']}"
    assert any(line.strip().startswith("zmp:") for line in err[1:])
    for v in s["violations"]:  # every violated kind, with its times and amount
        line = next(x for x in err if x.strip().startswith(f"{v['constraint']}:"))
        assert f"t = {v['from_t']:.3f}..{v['to_t']:.3f} s" in line and "by up to" in line
    assert str(out / f"{NAME}.failed") in captured.err
    assert not (out / NAME).exists()
    assert "paper" in captured.out and "optimised" in captured.out  # the verdict lines name every gait


# --- 7. naoopt compare -------------------------------------------------------------------------------
def test_cli_compare(runs, capsys):
    assert cli.main(["compare", str(runs.target)]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    lines = captured.out.splitlines()
    assert captured.out == compare.table(runs.summary) + "\n"
    header = ["published", "preview", "preview+mb", "optimised", "change"]  # the file's own: the paper's
    assert [line.split() for line in lines].count(header) == 1  # the column header: all four gaits
    for j in known.NAOQI_JOINTS:
        assert sum(line.split()[0] == j for line in lines if line.split()) == 4  # RMS, peak torque, speed, qdd
    assert lines[0].startswith(f"{NAME} on paper: {N} samples, solver Solve_Succeeded")


# --- the preview-control gaits beside them ------------------------------------------------------------
def test_preview_gaits_are_written_beside_the_others(runs):
    head_b, rows_b = _read_csv(runs.target / "baseline.csv")
    s = json.loads((runs.target / "summary.json").read_text())
    for key in ("preview", "preview_multibody"):
        head, rows = _read_csv(runs.target / f"{key}.csv")
        assert head == head_b and len(rows) == N
        g = s[key]
        assert set(g["torque"]) == set(known.NAOQI_JOINTS) and g["samples"] == N
        assert math.isfinite(g["cost"]) and g["cost"] > 0
        assert 0 < g["zmp_error"]["rms"] <= g["zmp_error"]["max"]
        assert g["plan"]["passes"][-1] == pytest.approx(g["zmp_error"]["max"], rel=1e-12)
        col = {h: i for i, h in enumerate(head)}
        tau = np.array([[float(r[col[f"tau_{j}"]]) for j in known.NAOQI_JOINTS] for r in rows])
        assert np.sum(tau**2) / N == pytest.approx(g["cost"], rel=1e-8)  # unit weights, 1 s cycle
    assert s["preview_multibody"]["zmp_error"]["max"] < s["preview"]["zmp_error"]["max"]
    assert s["solver"]["start"] == "paper"


def test_table_shows_the_preview_rows_only_where_there_are_preview_gaits(runs):
    s = runs.summary
    lines = compare.table(s).splitlines()
    row = next(line for line in lines if line.startswith("ZMP error/plan max mm"))
    cells = row[22:].split()
    assert cells[0] == "n/a" and cells[3] == "n/a"
    assert float(cells[1]) == pytest.approx(1e3 * s["preview"]["zmp_error"]["max"], abs=0.006)
    assert float(cells[2]) == pytest.approx(1e3 * s["preview_multibody"]["zmp_error"]["max"], abs=0.006)
    ratio = next(line for line in lines if line.startswith("cost / preview's"))[22:].split()
    assert float(ratio[1]) == 1.0
    assert float(ratio[3]) == pytest.approx(s["optimised"]["cost"] / s["preview"]["cost"], abs=6e-4)
    old = {k: v for k, v in s.items() if k not in ("preview", "preview_multibody")}  # an older folder
    old_lines = compare.table(old).splitlines()
    assert [line.split() for line in old_lines].count(["published", "optimised", "change"]) == 1
    assert not any(line.startswith(("ZMP error/plan", "cost / preview")) for line in old_lines)


def test_cli_compare_without_summary(tmp_path, capsys):
    assert cli.main(["compare", str(tmp_path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err.splitlines()
    assert len(err) == 1 and captured.err.endswith("\n")
    assert err[0].startswith("naoopt: error: ") and str(tmp_path) in err[0]


def test_cli_compare_unreadable_summary(tmp_path, capsys):
    (tmp_path / "summary.json").write_text("{not json")
    assert cli.main(["compare", str(tmp_path)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("naoopt: error: ")


def test_problem_variant_is_the_paper_problem(tmp_path):
    """The helper changes only what it is asked to (the rest is problems/paper_walk.toml)."""
    ref = load_problem(known.PROBLEMS / "paper_walk.toml")
    p = load_problem(known.write_problem(tmp_path, "v", known.problem_variant("paper_walk", N, INFEASIBLE)))
    assert (p.model, p.gait, p.support_polygon, p.knee_margin) == (
        ref.model,
        ref.gait,
        ref.support_polygon,
        ref.knee_margin,
    )
    assert p.samples == N and p.optimise == {**ref.optimise, **INFEASIBLE}
