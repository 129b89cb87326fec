"""``naoopt demo`` and ``naoopt codegen``: a model's kinematics shown, its C library written."""

from __future__ import annotations

import argparse

import numpy as np


def demo(args: argparse.Namespace) -> int:
    """``naoopt demo``: FK and the closed-form IK of a crouched pose of ``args.model``.

    Args:
        args: The parsed command line.

    Returns:
        The exit code.
    """
    from .. import kinematics, models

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


def codegen(args: argparse.Namespace) -> int:
    """``naoopt codegen``: writes a model's C library (or, with ``--nlp``, the optimiser's kernel).

    Args:
        args: The parsed command line.

    Returns:
        The exit code.
    """
    import time
    from pathlib import Path

    from .. import codegen, models

    robot = models.load(args.model)
    if args.nlp:
        from ..optimise.kernel import sources as library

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


__all__ = ["codegen", "demo"]
