"""``naoopt simulate``: the gaits of a results folder replayed in MuJoCo."""

from __future__ import annotations

import argparse

#: ``naoopt simulate``'s setting options: (option, type, help); the defaults come from the problem
#: file's ``[simulate]`` table, then :class:`naoopt.simulate.settings.SimSettings`.
OPTIONS = (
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


def simulate(args: argparse.Namespace) -> int:
    from ..simulate import replay, report

    options = {opt[2:].replace("-", "_"): getattr(args, opt[2:].replace("-", "_")) for opt, _, _ in OPTIONS}
    options["torque_speed"] = True if args.torque_speed else None
    summary, rollouts = replay.run_simulate(args.folder, args.gait, options, video=args.video, plots=not args.no_plots)
    print(report.table({**summary, "simulation": {k: summary["simulation"][k] for k in rollouts}}))
    for key in rollouts:
        print(f"wrote {args.folder.rstrip('/')}/sim_{key}/ and summary.json -> simulation -> {key}")
    return 0


__all__ = ["OPTIONS", "simulate"]
