"""The ``naoopt`` command line. Errors of the package become one line and exit code 2."""

from __future__ import annotations

import argparse
import sys

import numpy as np

from .errors import NaooptError


def _demo(args: argparse.Namespace) -> int:
    from . import kinematics, models

    robot = models.load(args.model)
    q = np.zeros(12)
    q[[2, 3, 4, 8, 9, 10]] = [-0.45, 0.9, -0.45, -0.45, 0.9, -0.45]  # a crouch
    print(f"model {robot.name}: {robot.total_mass:.4f} kg, joints {', '.join(robot.joint_names)}")
    for leg, frame, cols in (("left", "l_sole", slice(0, 6)), ("right", "r_sole", slice(6, 12))):
        T = np.array(kinematics.forward(robot, frame)(q))
        sol = kinematics.solve_ik(robot, leg, T, strict=True)
        print(f"{frame} in the torso frame (m): {np.round(T[:3, 3], 5).tolist()}")
        print(f"  IK ({leg}): {np.round(sol.q, 6).tolist()} rad, error {np.max(np.abs(sol.q - q[cols])):.1e}")
    return 0


def _bench(args: argparse.Namespace) -> int:
    from . import bench, models

    if args.what == "kinematics":
        print(bench.bench_kinematics(models.load(args.model or "nao_v5"), args.n))
    elif args.what == "codegen":
        from .bench.codegen import bench_codegen

        print(bench_codegen(models.load(args.model or "nao_v5"), args.support, args.n))
    elif args.what == "optimise":
        try:
            sizes = tuple(int(x) for x in args.sizes.split(","))
        except ValueError:
            from .errors import InputError

            raise InputError("--sizes", "sample counts separated by commas, e.g. 25,50,100", args.sizes) from None
        print(bench.bench_optimise(args.problem, sizes))
    elif args.what == "preview":
        from .bench.preview import bench_preview

        print(bench_preview(args.problem))
    elif args.what == "sweep":
        from .bench.sweep import bench_sweep

        print(bench_sweep(args.problem, args.points, args.samples))
    elif args.what == "dynamics":
        robots = [models.load(args.model)] if args.model else [models.paper(), models.nao_v5()]
        print(bench.bench_dynamics(robots, args.support, args.n))
    elif args.what == "simulate":
        from .bench.simulate import bench_simulate

        print(bench_simulate(args.folder))
    return 0


def _codegen(args: argparse.Namespace) -> int:
    import time
    from pathlib import Path

    from . import codegen, models

    robot = models.load(args.model)
    if args.nlp:
        from .optimise.kernel import sources as library

        out = Path(args.out) if args.out else library.COMMITTED / robot.name
        t0 = time.perf_counter()
        folder = library.generate(robot, out)
        if not args.no_compile:
            library.compile_folder(folder)
        print(f"wrote {folder} (the optimiser's kernel, {'generated' if args.no_compile else 'generated and compiled'} "
              f"in {time.perf_counter() - t0:.1f} s)")  # fmt: skip
        return 0
    out = Path(args.out) if args.out else Path("codegen") / robot.name
    flags = tuple(args.flags.split()) if args.flags else codegen.DEFAULT_FLAGS
    t0 = time.perf_counter()
    folder = codegen.generate(robot, out, args.support, compile_library=not args.no_compile, flags=flags)
    print(
        f"wrote {folder} ({'generated' if args.no_compile else 'generated and compiled'} in "
        f"{time.perf_counter() - t0:.1f} s)"
    )
    return 0


def _analyse(args: argparse.Namespace) -> int:
    import json

    from .results.pipeline import run_analyse

    a, target = run_analyse(args.problem, args.out)
    s = a.summary()
    print(f"{a.problem.name} on {a.robot.name}: {a.problem.samples} samples over {a.gait.cycle_time} s")
    print(
        f"  energy {s['energy']:.4f} J per cycle, min ZMP margin {s['zmp']['min_margin'] * 1000:.2f} mm "
        f"({s['zmp']['samples_outside']} samples outside), knees {s['knee']['min']:.3f}..{s['knee']['max']:.3f} rad"
    )
    summary = json.loads((target / "summary.json").read_text())
    for key, title in (("preview", "preview control"), ("preview_multibody", "two-stage correction")):
        if key in summary:
            g = summary[key]
            print(
                f"  {title}: worst full-model ZMP error {g['zmp_error']['max'] * 1000:.2f} mm against the plan, "
                f"min ZMP margin {g['zmp']['min_margin'] * 1000:.2f} mm, cost {g['cost']:.4f}"
            )
    print(f"  wrote {target}")
    return 0


def _optimise(args: argparse.Namespace) -> int:
    from .results.pipeline import run_optimise, table

    summary, target, ok = run_optimise(
        args.problem,
        args.out,
        quiet=args.quiet,
        jit=args.jit or None,
        evaluator=args.evaluator,
        verbose=args.verbose,
        method=args.method,
    )
    print(table(summary))
    if not ok:
        print(f"naoopt: optimisation failed: {summary['solver']['status']}", file=sys.stderr)
        for v in summary["violations"]:
            print(
                f"  {v['constraint']}: {v['samples']} samples, t = {v['from_t']:.3f}..{v['to_t']:.3f} s, "
                f"by up to {v['max_by']:.3g}",
                file=sys.stderr,
            )
        print(f"  the failed attempt is in {target}; earlier results are untouched", file=sys.stderr)
        return 1
    print(f"wrote {target}")
    return 0


def _sweep(args: argparse.Namespace) -> int:
    import signal

    from .sweep import run_sweep

    def say(line: str) -> None:
        print(line, flush=True)

    def stop(signum: int, frame: object) -> None:  # a batch system's SIGTERM: stop as Ctrl-C does
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)

    try:
        run = run_sweep(
            args.file,
            args.out,
            workers=args.workers,
            scheduler=args.scheduler,
            retry_failed=args.retry_failed,
            compiled=True if args.compiled else False if args.evaluator == "casadi" else None,
            progress=say,
        )
    except KeyboardInterrupt:
        print("naoopt: sweep interrupted; rerun the same command to resume", file=sys.stderr)
        return 130
    return 0 if run.ok else 1


def _export(args: argparse.Namespace) -> int:
    from . import export

    if args.what == "naoqi":
        path = export.export_naoqi(args.folder, args.out, gait=args.gait, cycles=args.cycles, lead_in=args.lead_in)
        print(f"wrote {path} and {path.parent / export.naoqi.PLAYER} ({args.cycles} cycle(s) of the {args.gait} gait)")
        return 0
    lib = export.load_library(args.folder)
    acc = export.accuracy(lib, export.check_gaits(args.check)) if args.check else None
    folder = export.write_library(lib, args.out, acc)
    how = "bilinear" if lib.grid else "barycentric"
    print(f"{lib.name}: {len(lib.gaits)} gaits, {lib.samples} phase samples each, {how} in (step length, step time)")
    if acc and acc["max_error"] is not None:
        for c in acc["checks"]:
            print(
                f"  at L = {c['step_length']:g} m, T = {c['step_time']:g} s: max |dq| {c['max_error']:.4f} rad "
                f"({c['joint']} at phase {c['phase']:.3f}), RMS {c['rms_error']:.4f} rad"
            )
        print(f"  accuracy: max |dq| {acc['max_error']:.4f} rad, RMS {acc['rms_error']:.4f} rad")
    if acc and acc["phase_error_half_samples"] is not None:
        print(
            f"  phase spline at half the samples: max |dq| {acc['phase_error_half_samples']:.2e} rad (an upper bound)"
        )
    print(f"wrote {folder}")
    return 0


def _compare(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from .errors import InputError
    from .results.pipeline import table
    from .results.report import read_summary

    if args.markdown:
        from .results.tables import markdown

        print(markdown([Path(f) for f in args.folder]))
        return 0
    if len(args.folder) != 1:
        raise InputError("folder", "one results folder (several only with --markdown)", " ".join(args.folder))
    path = Path(args.folder[0]) / "summary.json"
    if not path.is_file():
        raise InputError("folder", "a results folder with a summary.json (from 'naoopt optimise')", str(args.folder[0]))
    try:
        summary = read_summary(path.parent)
        print(table(summary))
        if summary.get("simulation"):
            from .simulate.report import table as simulation_table

            print(simulation_table(summary))
    except (json.JSONDecodeError, KeyError, TypeError) as exc:
        raise InputError("folder", f"a readable summary.json ({exc})", str(path)) from None
    return 0


def _regenerate(args: argparse.Namespace) -> int:
    from .regenerate import check, regenerate

    if args.check:
        stale = check(args.root)
        for s in stale:
            print(f"stale: {s}")
        print(f"{len(stale)} stale" if stale else "nothing is stale")
        return 1 if stale else 0
    ran = regenerate(args.root, everything=args.all, progress=lambda line: print(line, flush=True))
    print(f"regenerated {len(ran)}: " + ", ".join(ran) if ran else "nothing was stale (--all runs every step)")
    return 0


#: ``naoopt simulate``'s setting options: (option, type, help); the defaults come from the problem
#: file's ``[simulate]`` table, then :class:`naoopt.simulate.settings.SimSettings`.
SIMULATE_OPTIONS = (
    ("--control", str, "position, feedforward (the planned torques added; default) or torque (open loop)"),
    ("--kp", float, "servo stiffness, N m/rad (default 80)"),
    ("--kd", float, "servo damping on the velocity error, N m s/rad (default 1)"),
    ("--friction", float, "sole-floor friction coefficient (default 1)"),
    ("--timestep", float, "physics time step, s (default 0.001)"),
    ("--command-period", float, "servo commands sampled and held this long, s (default 0.01: NAO's DCM)"),
    ("--cycles", int, "gait cycles (two steps each) to replay (default 5)"),
    ("--start", str, "orbit (the planned state at t = 0, velocities included; default) or rest"),
    ("--settle", float, "with --start rest: seconds held in the first pose (default 1)"),
    ("--double-support", str, "feed-forward in double support: blend (load shared by the ZMP; default) or stance"),
    ("--armature", str, "rotor inertia: model (default), nao_v5 or kg m^2 for every joint"),
    ("--damping", float, "passive joint damping, N m s/rad (default 0)"),
)


def _simulate(args: argparse.Namespace) -> int:
    from .simulate import pipeline, report

    options = {opt[2:].replace("-", "_"): getattr(args, opt[2:].replace("-", "_")) for opt, _, _ in SIMULATE_OPTIONS}
    options["torque_speed"] = True if args.torque_speed else None
    summary, rollouts = pipeline.run_simulate(
        args.folder, args.gait, options, video=args.video, plots=not args.no_plots
    )
    print(report.table({**summary, "simulation": {k: summary["simulation"][k] for k in rollouts}}))
    for key in rollouts:
        print(f"wrote {args.folder.rstrip('/')}/sim_{key}/ and summary.json -> simulation -> {key}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every command."""
    p = argparse.ArgumentParser(prog="naoopt", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="kinematics demo: FK and closed-form IK of a crouched pose")
    d.add_argument("--model", default="paper", help="paper, nao_v5 or a URDF path (default: paper)")
    d.set_defaults(func=_demo)
    c = sub.add_parser("codegen", help="write the C library of a model (sources, manifest, Makefile, example)")
    c.add_argument("--model", default="paper", help="paper, nao_v5 or a URDF path (default: paper)")
    c.add_argument("--support", default="r_sole", choices=["r_sole", "l_sole"])
    c.add_argument("--out", default=None, help="output folder (default: codegen/<model>/)")
    c.add_argument("--flags", default=None, help="C compiler flags (default: -O2)")
    c.add_argument("--no-compile", action="store_true", help="write the sources only")
    c.add_argument(
        "--nlp",
        action="store_true",
        help="write the optimiser's per-sample kernel instead (default folder: codegen/nlp/<model>/)",
    )
    c.set_defaults(func=_codegen)
    a = sub.add_parser("analyse", help="the gait of a problem file: joint motion, torques, ZMP, plots under results/")
    a.add_argument("problem", help="a problem file, e.g. problems/paper_walk.toml")
    a.add_argument("--out", default="results", help="parent folder of the results (default: results)")
    a.set_defaults(func=_analyse)
    o = sub.add_parser("optimise", help="minimum-torque torso under ZMP limits; compares with the paper's gait")
    o.add_argument("problem", help="a problem file, e.g. problems/paper_walk.toml")
    o.add_argument("--out", default="results", help="parent folder of the results (default: results)")
    log = o.add_mutually_exclusive_group()
    log.add_argument("--quiet", action="store_true", help="no IPOPT log")
    log.add_argument("--verbose", action="store_true", help="IPOPT's whole log (banner, sizes, statistics)")
    o.add_argument(
        "--evaluator",
        choices=["compiled", "casadi"],
        default="compiled",
        help="compiled: the per-model kernel as C (default; compiled once per model, in seconds); "
        "casadi: CasADi's virtual machine and exact Hessian (the reference, ~10x slower)",
    )
    o.add_argument("--compiled", action="store_true", help="the default now (kept for scripts): --evaluator compiled")
    o.add_argument(
        "--method",
        choices=["sqp", "ipopt"],
        default="sqp",
        help="the first round's solver: the Gauss-Newton SQP (default; IPOPT where it does not converge) or IPOPT",
    )
    o.add_argument("--jit", action="store_true", help="let CasADi compile the whole NLP (impractical: > 10 min)")
    o.set_defaults(func=_optimise)
    sw = sub.add_parser("sweep", help="optimise every point of a sweep file on a Dask cluster (resumable by key)")
    sw.add_argument("file", help="a sweep file, e.g. problems/posture_sweep_v5.toml")
    sw.add_argument("--out", default="results", help="parent folder of the sweep's folder (default: results)")
    where = sw.add_mutually_exclusive_group()
    where.add_argument(
        "--workers", type=int, default=None, help="processes of the local cluster (default: one per core)"
    )
    where.add_argument("--scheduler", default=None, help="tcp://HOST:PORT: an existing Dask scheduler instead")
    sw.add_argument("--retry-failed", action="store_true", help="run the points recorded as failed again")
    sw.add_argument(
        "--compiled", action="store_true", help="the compiled kernel (the default unless the file says not)"
    )
    sw.add_argument("--evaluator", choices=["compiled", "casadi"], default=None, help="override the file's choice")
    sw.set_defaults(func=_sweep)
    ex = sub.add_parser("export", help="gaits for the robot: a C gait library, NAOqi angle lists")
    what = ex.add_subparsers(dest="what", required=True)
    el = what.add_parser("library", help="a sweep's gaits as C, interpolated in (step length, step time, phase)")
    el.add_argument("folder", help="a sweep's results over gait.step_length x gait.step_time, e.g. results/library_v5")
    el.add_argument("--out", required=True, help="the folder to write (a new one, or an earlier export: replaced)")
    el.add_argument(
        "--check",
        action="append",
        default=[],
        help="exactly optimised gaits between the library's (a sweep's or a problem's results folder; repeatable): "
        "the accuracy reported",
    )
    el.set_defaults(func=_export)
    en = what.add_parser("naoqi", help="a gait as ALMotion.angleInterpolation's names, angles and times (JSON)")
    en.add_argument("folder", help="a results folder, e.g. results/paper_walk_v5")
    en.add_argument("--gait", default="optimised", choices=["optimised", "baseline"])
    en.add_argument("--cycles", type=int, default=1, help="cycles (two steps each) to play (default: 1)")
    en.add_argument("--lead-in", type=float, default=1.0, help="s from the call to the first key (default: 1)")
    en.add_argument("--out", required=True, help="the JSON file to write (play_naoqi.py is written beside it)")
    en.set_defaults(func=_export)
    cmp = sub.add_parser("compare", help="re-print the comparison table of a results folder")
    cmp.add_argument("folder", nargs="+", help="e.g. results/paper_walk (several with --markdown)")
    cmp.add_argument("--markdown", action="store_true", help="one markdown table over every folder (the README's)")
    cmp.set_defaults(func=_compare)
    sim = sub.add_parser("simulate", help="replay the gaits of a results folder in MuJoCo: walked, CoP, tracking")
    sim.add_argument("folder", help="a results folder, e.g. results/paper_walk_v5")
    sim.add_argument(
        "--gait",
        action="append",
        default=None,
        help="baseline (or paper), optimised, preview, preview_multibody or all (default: every gait CSV); repeatable",
    )
    for opt, kind, text in SIMULATE_OPTIONS:
        sim.add_argument(opt, type=kind, default=None, help=text)
    sim.add_argument(
        "--video",
        nargs="?",
        const="",
        default=None,
        metavar="FILE",
        help="render off-screen to FILE (.gif, .mp4 with ffmpeg, or .png: a filmstrip; the gait's name is added "
        "when there are several), to sim_<gait>/replay.<FILE> if FILE is gif, mp4 or png, or to sim_<gait>/replay.gif",
    )
    sim.add_argument(
        "--torque-speed",
        action="store_true",
        help="motors on a DC torque-speed line: no torque at the joint's velocity limit (default: torque at any speed)",
    )
    sim.add_argument(
        "--no-plots", action="store_true", help="write no figures (the summary, and the video if asked, only)"
    )
    sim.set_defaults(func=_simulate)
    rg = sub.add_parser(
        "regenerate", help="regenerate results/, codegen/ and docs/img/ from the code (what is stale, or --all)"
    )
    rg.add_argument("--check", action="store_true", help="list what is stale and exit 1 if anything is; run nothing")
    rg.add_argument("--all", action="store_true", help="run every step, stale or not (sweeps from scratch)")
    rg.add_argument("--root", default=".", help="the repository's folder (default: the current folder)")
    rg.set_defaults(func=_regenerate)
    b = sub.add_parser("bench", help="benchmarks measured side by side")
    b.add_argument("what", choices=["kinematics", "dynamics", "codegen", "optimise", "preview", "simulate", "sweep"])
    b.add_argument("--model", default=None, help="paper, nao_v5 or a URDF (default: nao_v5; dynamics: both)")
    b.add_argument("--support", default="r_sole", choices=["r_sole", "l_sole"], help="dynamics: the support sole")
    b.add_argument("--n", type=int, default=200, help="random states per measurement")
    b.add_argument("--problem", default="problems/paper_walk.toml", help="optimise, preview, sweep: the problem file")
    b.add_argument("--points", type=int, default=8, help="sweep: points of the sweep")
    b.add_argument("--samples", type=int, default=60, help="sweep: samples per cycle of its points")
    b.add_argument("--sizes", default="25,50,100,200,400", help="optimise: sample counts, comma-separated")
    b.add_argument("--folder", default="results/paper_walk_v5", help="simulate: the results folder")
    b.set_defaults(func=_bench)
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except NaooptError as exc:
        print(f"naoopt: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (naoopt compare ... | head): end quietly
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes stdout at exit
        return 0
