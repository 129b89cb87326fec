"""``naoopt bench simulate``: the simulation's speed, and how its verdicts depend on the servo gains.

1. Real-time factor (simulated seconds per wall-clock second, the rollout loop with its recording
   at every step) of a held stance and of the folder's gaits, at the default 1 ms step and at 2 ms.
2. The reference tasks the default gains were chosen on (:mod:`naoopt.simulate.tasks`: the slow
   gait's double-support start held 4 s, its single-support mid-swing pose held 4 s, the slow gait
   itself for one cycle of two 2 s steps) over a grid of kp x kd, under the three controls.
3. The verdicts of the folder's gaits (the paper's and the optimised) over a grid of gains, and
   at the default gains with one other setting changed at a time.

Nothing is asserted: the figures are printed.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from .. import models
from ..simulate import measure, plan, replay, robot, run, tasks
from ..simulate.settings import CONTROLS, SimSettings

TASK_KP = (10, 20, 40, 80, 160, 320)
TASK_KD = (0.3, 1.0, 3.0)
GAIT_KP = (40, 80, 160)
GAIT_KD = (0.3, 1.0, 3.0)
VERDICT = {"walked": "W", "fell": "F", "drifted": "D"}
#: One setting changed at a time from the defaults: (label, changes).
VARIANTS = (
    ("motors on their torque-speed line", {"torque_speed": True}),
    ("friction 0.5", {"friction": 0.5}),
    ("friction 0.7", {"friction": 0.7}),
    ("start at rest (1 s settle)", {"start": "rest"}),
    ("stance-foot torques in double support", {"double_support": "stance"}),
    ("commands every 1 ms", {"command_period": 0.001}),
    ("time step 2 ms", {"timestep": 0.002, "command_period": 0.01}),
    ("no armature", {"armature": 0.0}),
    ("passive damping 0.1 N m s/rad", {"damping": 0.1}),
    ("feed-forward open loop (kp = kd = 0)", {"kp": 0.0, "kd": 0.0}),
)


def _grid(title: str, kps: tuple, kds: tuple, cell: Callable[[float, float], str]) -> list[str]:
    lines = [title, "    kd \\ kp " + "".join(f"{kp:>8g}" for kp in kps)]
    for kd in kds:
        lines.append(f"    {kd:>8g} " + "".join(f"{cell(kp, kd):>8s}" for kp in kps))
    return lines


def bench_simulate(folder: str = "results/paper_walk_v5") -> str:
    """The three measurements above for the results folder ``folder``."""
    path, _, problem, base, keys = replay.prepare(folder)
    bot, poly = models.load(problem.model), problem.support_polygon
    gaits = {k: plan.load_plan(Path(path) / f"{k}.csv") for k in keys if k in ("baseline", "optimised")}
    slow = tasks.slow_gait(bot, poly)
    stand = tasks.hold(bot, slow, 0.0, "stand")

    def verdict(p: plan.Plan, **changes: object) -> dict:
        s = SimSettings(**{**base.as_dict(), **changes})
        return measure.measure(run.rollout(robot.build(bot, s, poly), p, s))

    lines = [
        f"simulate benchmark: {problem.name} ({bot.name}); defaults {base.control}, kp {base.kp:g} N m/rad, "
        f"kd {base.kd:g} N m s/rad, {base.cycles} cycles; W walked (or held), F fell, D drifted off the plan",
        "real-time factor (simulated s per wall s, recording included):",
    ]
    for dt in (0.001, 0.002):
        for name, p in [("held stance", stand), *gaits.items()]:
            m = verdict(p, timestep=dt, cycles=1 if p is stand else 3)
            lines.append(
                f"  dt {dt * 1e3:.0f} ms, {name:12s}: {m['real_time_factor']:6.1f}x "
                f"({m['simulated_time']:.1f} s in {m['wall_time']:.2f} s; {m['verdict']})"
            )
    lines.append(
        f"slow reference gait: 2 s steps of 3 cm, min planned ZMP margin {slow.info['min_zmp_margin'] * 1e3:.1f} mm, "
        f"peak joint speed {slow.info['peak_speed_ratio']:.2f} of the limits"
    )
    refs = ((tasks.hold(bot, slow, 0.0, "double"), 1), (tasks.hold(bot, slow, 1.4, "single"), 1), (slow, 1))
    for control in CONTROLS:
        lines += _grid(
            f"reference tasks, {control} control (double stance | single stance | slow gait):",
            TASK_KP,
            TASK_KD,
            lambda kp, kd, c=control: "".join(
                VERDICT[verdict(p, control=c, kp=kp, kd=kd, cycles=n)["verdict"]] for p, n in refs
            ),
        )
    for control in CONTROLS:
        lines += _grid(
            f"{problem.name} gaits ({' | '.join(gaits)}), {control} control:",
            GAIT_KP,
            GAIT_KD,
            lambda kp, kd, c=control: "".join(
                VERDICT[verdict(p, control=c, kp=kp, kd=kd)["verdict"]] for p in gaits.values()
            ),
        )
    lines += _grid(
        f"{problem.name} gaits ({' | '.join(gaits)}), feedforward control, motors on their torque-speed line:",
        GAIT_KP,
        GAIT_KD,
        lambda kp, kd: "".join(VERDICT[verdict(p, kp=kp, kd=kd, torque_speed=True)["verdict"]] for p in gaits.values()),
    )
    lines.append(f"at the default gains, one setting changed ({' | '.join(gaits)}: verdict, t_fall, CoP RMS mm):")
    for label, changes in (("defaults", {}), *VARIANTS):
        cells = []
        for p in gaits.values():
            m = verdict(p, **changes)
            cop = "-" if m["cop_error_rms"] is None else f"{m['cop_error_rms'] * 1e3:.1f}"
            cells.append(f"{m['verdict']:7s} {m['t_fall'] if m['t_fall'] is not None else '-':>6} {cop:>6}")
        lines.append(f"  {label:40s} " + " | ".join(cells))
    return "\n".join(lines)


__all__ = ["bench_simulate"]
