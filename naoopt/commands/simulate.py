"""``naoopt simulate``: the gaits of a results folder replayed in MuJoCo."""

from __future__ import annotations

import argparse

_TEXTS = (
    ("--control", str, "position (servos only), feedforward (the planned torques added) or torque (computed "
     "torque: the inverse dynamics at the measured state, plus the servos' PD)"),
    ("--kp", float, "servo stiffness, N m/rad"),
    ("--kd", float, "servo damping on the velocity error, N m s/rad"),
    ("--friction", float, "sole-floor friction coefficient"),
    ("--timestep", float, "physics time step, s"),
    ("--command-period", float, "servo commands sampled and held this long, s (NAO's DCM: 0.01)"),
    ("--cycles", int, "gait cycles (two steps each) to replay"),
    ("--start", str, "orbit (the planned state at t = 0, velocities included) or rest"),
    ("--settle", float, "with --start rest: seconds held in the first pose"),
    ("--double-support", str, "feed-forward in double support: blend (the load shared by the ZMP) or stance"),
    ("--armature", str, "rotor inertia: model, nao_v5 or kg m^2 for every joint"),
    ("--damping", float, "passive joint damping, N m s/rad"),
)  # fmt: skip


def _default(option: str) -> object:
    from ..simulate.settings import SimSettings

    return getattr(SimSettings(), option[2:].replace("-", "_"))


#: ``naoopt simulate``'s setting options: (option, type, help); the defaults shown are
#: :class:`naoopt.simulate.settings.SimSettings`'s, which the problem file's ``[simulate]`` table
#: and then the option override.
OPTIONS = tuple(
    (opt, kind, f"{text} (default {_default(opt):g})" if isinstance(_default(opt), float) else
     f"{text} (default {_default(opt)})")
    for opt, kind, text in _TEXTS
)  # fmt: skip


def simulate(args: argparse.Namespace) -> int:
    """``naoopt simulate``: replays a results folder's gaits in MuJoCo and prints their figures.

    Args:
        args: The parsed command line.

    Returns:
        The exit code.
    """
    from ..simulate import replay, report

    options = {opt[2:].replace("-", "_"): getattr(args, opt[2:].replace("-", "_")) for opt, _, _ in OPTIONS}
    options["torque_speed"] = True if args.torque_speed else None
    summary, rollouts = replay.run_simulate(
        args.folder, args.gait, options, video=args.video, plots=not args.no_plots, force=args.force
    )
    print(report.table({**summary, "simulation": {k: summary["simulation"][k] for k in rollouts}}))
    for key in rollouts:
        print(f"wrote {args.folder.rstrip('/')}/sim_{key}/ and summary.json -> simulation -> {key}")
        if summary["simulation"][key].get("from_failed_plan"):
            print(f"  made from a FAILED plan ({summary['simulation'][key]['from_failed_plan']}): not a gait to play")
    return 0


__all__ = ["OPTIONS", "simulate"]
