"""The commands' work: analyse a problem's gait, optimise it, verify it densely, write the results.

``results/<problem>/`` holds ``baseline.csv`` (the paper's splines through the model),
``preview.csv`` and ``preview_multibody.csv`` (the ZMP preview-control baseline on the same
footsteps, and after its two-stage correction), ``optimised.csv`` (after ``naoopt optimise``),
``summary.json`` and the plots. A failed optimisation is written to ``results/<problem>.failed/``
and never touches the earlier result.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import asdict
from pathlib import Path

import numpy as np

from .. import models
from ..errors import InputError
from ..gait import Analysis, PreviewGait, Problem, ProblemFileError, analysis, load_problem, trajectories
from ..models import JOINT_NAMES, Robot
from ..optimise import VERIFY_FACTOR, Result, Settings, dense_failures, optimise, verify
from . import report
from .keys import problem_key
from .previews import preview_blocks

#: What ``naoopt optimise`` adds to ``summary.json``; ``naoopt analyse`` keeps it.
OPTIMISED_KEYS = ("optimised", "settings", "solver", "verification", "violations")


def cost(a: Analysis, settings: Settings) -> float:
    """The optimiser's objective evaluated on an analysed gait (same grid, same weights)."""
    dt = a.t[1] - a.t[0]
    tau = a.data["tau"]
    if settings.cost == "torque":
        return float(np.sum(np.array(settings.weights) * tau**2) * dt)
    power = np.sum(tau * a.data["qd"], axis=1)
    return float(np.sum(np.sqrt(power**2 + settings.energy_smoothing**2)) * dt)


def _base_summary(problem: Problem, a: Analysis, settings: Settings, target: Path) -> dict[str, object]:
    return {
        "problem": problem.name,
        "problem_file": os.path.relpath(problem.path.resolve(), target.resolve()),  # from the folder
        "key": problem_key(problem, a.robot, settings),
        "model": a.robot.name,
        "samples": problem.samples,
        "gait": asdict(problem.gait),
        "baseline": a.summary(),
        "spline_jumps": trajectories.breakpoint_jumps(problem.gait),
        "constraints_vs_published": trajectories.published_vs_constraints(problem.gait),
    }


def _settings(problem: Problem, robot: Robot) -> Settings:
    try:
        return Settings.from_table(problem.optimise, robot)
    except ProblemFileError:
        raise
    except InputError as exc:
        raise ProblemFileError(problem.path, exc.argument, exc.expected, exc.got) from None


def _previews(problem: Problem, robot: Robot, settings: Settings) -> dict[str, tuple[PreviewGait, dict[str, object]]]:
    """The preview gaits and their summary blocks, with the optimiser's cost."""
    previews = preview_blocks(problem, robot)
    for g, block in previews.values():
        block["cost"] = cost(g.analysis, settings)
    return previews


def run_analyse(problem_path: object, out: object) -> tuple[Analysis, Path]:
    """``naoopt analyse``: the problem's gait and the preview-control gaits through its model,
    written to ``out/<problem>/``."""
    problem = load_problem(problem_path)
    robot = models.load(problem.model)
    settings = _settings(problem, robot)
    a = analysis.analyse(problem, robot, weights=settings.weights, limits=settings.torque_limits)
    previews = _previews(problem, robot, settings)
    target = Path(str(out)) / problem.name

    previous = target / "summary.json"

    def fill(folder: Path) -> None:
        report.write_csv(folder / "baseline.csv", a)
        summary = _base_summary(problem, a, settings, target)
        summary["baseline"]["cost"] = cost(a, settings)
        for key, (g, block) in previews.items():
            report.write_csv(folder / f"{key}.csv", g.analysis)
            summary[key] = block
        if previous.is_file():  # carry an earlier optimisation over (its CSV and figures of record)
            old = report.read_summary(target)
            if old.get("key") == summary["key"]:
                summary.update({k: old[k] for k in OPTIMISED_KEYS if k in old})
                if "timing" in old:
                    summary["timing"] = old["timing"]
                if (target / "optimised.csv").is_file():
                    shutil.copy2(target / "optimised.csv", folder / "optimised.csv")
            report.carry_simulations(target, folder, summary)
        report.write_summary(folder, summary)
        report.plot_all(folder, {"baseline": a, **{TITLES[k]: g.analysis for k, (g, _) in previews.items()}})

    report.atomic_folder(target, fill)
    return a, target


def violated(result: Result) -> list[dict[str, object]]:
    """The solver-grid violations grouped by constraint: samples (distinct times), times, largest amount."""
    groups: dict[str, list[dict[str, object]]] = {}
    for v in result.grid_violations:
        groups.setdefault(str(v["constraint"]), []).append(v)
    return [
        {
            "constraint": k,
            "samples": len({x["t"] for x in v}),
            "from_t": min(x["t"] for x in v),
            "to_t": max(x["t"] for x in v),
            "max_by": max(x["by"] for x in v),
        }
        for k, v in sorted(groups.items())
    ]


def run_optimise(problem_path: object, out: object, **options: object) -> tuple[dict, Path, bool]:
    """``naoopt optimise``: returns (summary, folder written, success); ``options`` as
    :func:`optimise_problem` takes them."""
    return optimise_problem(load_problem(problem_path), out, **options)  # type: ignore[arg-type]


def optimise_problem(
    problem: Problem,
    out: object,
    quiet: bool = False,
    jit: bool | None = None,
    compiled: bool | None = None,
    evaluator: str | None = None,
    verbose: bool = False,
    method: str = "sqp",
) -> tuple[dict, Path, bool]:
    """What ``naoopt optimise`` does, for a problem already read (e.g. a sweep's point): writes
    ``out/<problem.name>/`` (or ``<name>.failed/``) and returns (summary, folder written, success)."""
    robot = models.load(problem.model)
    settings = _settings(problem, robot)
    base = analysis.analyse(problem, robot, weights=settings.weights, limits=settings.torque_limits)
    previews = _previews(problem, robot, settings)
    start = previews.get("preview_multibody", previews.get("preview"))
    result = optimise(
        problem,
        quiet=quiet,
        jit=jit,
        robot=robot,
        compiled=compiled,
        preview=start[0] if start else None,
        evaluator=evaluator,
        verbose=verbose,
        method=method,
    )
    opt = analysis.analyse(
        problem, robot, check=False, weights=settings.weights, limits=settings.torque_limits, **result.motion()
    )  # type: ignore[arg-type]
    verification = verify(problem, settings, result, robot)
    problems = violated(result) + dense_failures(verification, problem.gait.cycle_time)
    ok = result.success and not problems
    target = Path(str(out)) / (problem.name if ok else f"{problem.name}.failed")
    summary = _base_summary(problem, base, settings, target)
    summary["baseline"]["cost"] = cost(base, settings)
    summary.update({k: block for k, (_, block) in previews.items()})
    summary["optimised"] = {**opt.summary(), "cost": cost(opt, settings)}
    summary["settings"] = {k: v for k, v in asdict(settings).items()}
    summary["solver"] = {
        "status": result.status,
        "success": result.success,
        "iterations": result.iterations,
        "objective": result.objective,
        "start": settings.start,
        "start_objective": result.initial_objective,
        "evaluator": result.stats.get("evaluator"),
        "rows": result.stats.get("rows"),
        "working_set": result.stats.get("rounds"),
        "torso_knots": list(result.spline.knots),
        "torso_parameters": list(result.params),
    }
    summary["verification"] = verification
    summary["violations"] = problems
    summary["timing"] = {"solver": {"wall_time": result.wall_time, "timings": result.timings()}}

    def fill(folder: Path) -> None:
        report.write_csv(folder / "baseline.csv", base)
        report.write_csv(folder / "optimised.csv", opt)
        for key, (g, _) in previews.items():
            report.write_csv(folder / f"{key}.csv", g.analysis)
        if target.is_dir():  # the simulations of the same plans stay (and only those)
            report.carry_simulations(target, folder, summary)
        report.write_summary(folder, summary)
        gaits = {"paper": base, **{TITLES[k]: g.analysis for k, (g, _) in previews.items()}, "optimised": opt}
        report.plot_all(folder, gaits)
        if not ok:
            (folder / "FAILED").write_text(f"{result.status}\n" + "".join(f"{v}\n" for v in problems))

    report.atomic_folder(target, fill)
    return summary, target, ok


def _g(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.3g}"


#: The gaits a summary may hold, in the order they are shown: (summary key, column title).
GAITS = (
    ("baseline", "paper"),
    ("preview", "preview"),
    ("preview_multibody", "preview+mb"),
    ("optimised", "optimised"),
)
TITLES = dict(GAITS)


def table(summary: dict) -> str:
    """The side-by-side comparison of the gaits of a results folder (the paper's first, the
    optimised last; the change is the optimised gait's against the paper's)."""
    if summary.get("optimised") is None:
        return "no optimised gait in this folder: run 'naoopt optimise' on its problem"
    gaits = [(k, title, summary[k]) for k, title in GAITS if summary.get(k) is not None]
    b = summary["baseline"]
    W = 11

    def pct(x: float, y: float) -> str:
        return f"{100 * (y - x) / x:+7.1f}%" if x else "    n/a"

    def row(label: str, values: list[float | None], fmt: str = "11.4f", change: bool = True) -> str:
        cells = "".join(f"{'n/a':>{W}s}" if v is None else f"{v:{fmt}}" for v in values)
        tail = pct(values[0], values[-1]) if change and values[0] is not None and values[-1] is not None else ""
        return f"{label:22s}{cells}{tail}"

    def get(g: dict, *keys: str) -> float | None:
        v: object = g
        for k in keys:
            if not isinstance(v, dict) or k not in v:
                return None
            v = v[k]
        return None if v is None else float(v)  # type: ignore[arg-type]

    def mm(x: float | None) -> float | None:
        return None if x is None else 1e3 * x

    def ratio(x: float | None, y: float | None) -> float | None:
        return None if x is None or not y else x / y

    sv = summary["solver"]
    wall = ((summary.get("timing") or {}).get("solver") or {}).get("wall_time")
    lines = [
        f"{summary['problem']} on {summary['model']}: {summary['samples']} samples, solver {sv['status']} "
        f"in {sv['iterations']} iterations" + ("" if wall is None else f", {wall:.2f} s"),
        f"{'':22s}" + "".join(f"{t:>{W}s}" for _, t, _ in gaits) + f"{'change':>9s}",
        row("cost (objective)", [get(g, "cost") for *_, g in gaits]),
        row("energy |tau.qd| (J)", [get(g, "energy") for *_, g in gaits]),
        row(
            "min ZMP margin (mm)",
            [None if (m := get(g, "zmp", "min_margin")) is None else m * 1e3 for *_, g in gaits],
            "11.2f",
            change=False,
        ),
        *(
            [
                row("ZMP error/plan max mm", [mm(get(g, "zmp_error", "max")) for *_, g in gaits], "11.2f", False),
                row("ZMP error/plan RMS mm", [mm(get(g, "zmp_error", "rms")) for *_, g in gaits], "11.2f", False),
            ]
            if any(get(g, "zmp_error", "max") is not None for *_, g in gaits)
            else []
        ),
        *(
            [row("cost / preview's", [ratio(get(g, "cost"), pv_cost) for *_, g in gaits], "11.3f", False)]
            if (pv_cost := get(summary.get("preview") or {}, "cost"))
            else []
        ),
        row("hip height min (m)", [get(g, "hip_height", "min") for *_, g in gaits], change=False),
        row("hip height max (m)", [get(g, "hip_height", "max") for *_, g in gaits], change=False),
        row("stance knee min (rad)", [get(g, "stance_knee", "min") for *_, g in gaits], change=False),
        row("peak speed / limit", [get(g, "peak_speed_ratio") for *_, g in gaits], "11.3f", change=False),
        f"{'RMS torque (N m)':22s}",
    ]
    for j in JOINT_NAMES:
        lines.append(row(f"  {j}", [get(g, "torque", j, "rms") for *_, g in gaits]))
    lines.append(f"{'peak torque (N m)':22s}")
    for j in JOINT_NAMES:
        lines.append(row(f"  {j}", [get(g, "torque", j, "peak") for *_, g in gaits]))
    lines.append(f"{'peak speed / limit':22s}")
    for j in JOINT_NAMES:
        lines.append(row(f"  {j}", [get(g, "speed", j, "ratio") for *_, g in gaits], "11.3f", change=False))
    lines.append(f"{'peak |qdd| (rad/s^2)':22s}")
    for j in JOINT_NAMES:
        lines.append(row(f"  {j}", [get(g, "acceleration", j, "peak") for *_, g in gaits], "11.1f", change=False))
    over = [t for k, t, g in gaits if k == "baseline" and (get(g, "peak_speed_ratio") or 0.0) > 1.0]
    if over:
        lines.append(
            f"the paper's gait exceeds a speed limit ({b['peak_speed_joint']} at "
            f"{get(b, 'peak_speed_ratio'):.2f}x): it stays the baseline, reported as it is"
        )
    for _, title, g in gaits:
        if g.get("unreachable"):
            lines.append(f"{title}: {g['unreachable']}")
    v = summary["verification"]
    lines.append(
        f"verified at {v['samples']} samples: min ZMP margin {(v['min_zmp_margin'] or float('nan')) * 1e3:.2f} mm "
        f"(required {v['required_zmp_margin'] * 1e3:.1f}), {v['samples_below_margin']} samples below it, "
        f"torque excess {_g(v['max_torque_excess'])} N m, joint-limit excess {_g(v['max_joint_limit_excess'])} rad, "
        f"speed excess {_g(v.get('max_speed_excess'))} rad/s, {v.get('samples_out_of_reach', 0)} samples out of reach"
    )
    return "\n".join(lines)


__all__ = [
    "GAITS",
    "VERIFY_FACTOR",
    "cost",
    "optimise_problem",
    "run_analyse",
    "run_optimise",
    "table",
    "verify",
    "violated",
]
