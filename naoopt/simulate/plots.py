"""The figures of a replay, written to ``results/<problem>/sim_<gait>/`` by :func:`plot_rollout`:
``tracking.png``, ``cop.png``, ``torso.png`` and ``torques.png``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..models import JOINT_NAMES
from ..results.report import PNG_METADATA
from .measure import G, stance_frame_cop
from .run import Rollout


def _marks(ax: object, r: Rollout) -> None:
    t = r.t[r.t >= 0]
    double = r.plan.at(t)["double"]
    starts = np.flatnonzero(double & ~np.r_[False, double[:-1]])
    for i in starts:
        j = i
        while j + 1 < len(double) and double[j + 1]:
            j += 1
        ax.axvspan(t[i], t[j], color="0.92", lw=0)  # type: ignore[attr-defined]
    if r.t_fall is not None:
        ax.axvline(r.t_fall, color="r", lw=1)  # type: ignore[attr-defined]


def plot_rollout(r: Rollout, folder: Path, title: str) -> list[str]:
    """Write the figures of ``r`` into ``folder``.

    ``tracking.png``: every joint's planned angle against the simulated one; ``cop.png``: the
    measured CoP against the planned ZMP in the stance sole frame, and both in the world over the
    simulated footprints; ``torso.png``: the torso against its plan, its tilt, the soles' vertical
    forces; ``torques.png``: the motors' torques against the planned ones and the limits. The fall,
    if any, is a red line; grey bands are the plan's double support.

    Args:
        r: The rollout.
        folder: An existing folder (the gait's ``sim_<gait>/``, or its temporary stand-in).
        title: The figures' title.

    Returns:
        The names of the files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files: list[str] = []

    def save(fig: object, name: str) -> None:
        fig.suptitle(title, fontsize=10)  # type: ignore[attr-defined]
        fig.tight_layout()  # type: ignore[attr-defined]
        fig.savefig(folder / name, dpi=80, metadata=PNG_METADATA)  # type: ignore[attr-defined]
        plt.close(fig)  # type: ignore[arg-type]
        files.append(name)

    run = r.t >= 0
    t = r.t[run]
    ref = r.plan.at(t)
    fig, axes = plt.subplots(4, 3, figsize=(12, 9), sharex=True)
    for k, (ax, j) in enumerate(zip(axes.T.ravel(), JOINT_NAMES)):
        _marks(ax, r)
        ax.plot(t, ref["q"][:, k], "k--", lw=1, label="plan")
        ax.plot(t, r.q[run, k], lw=1, label="simulated")
        ax.set_title(j, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    save(fig, "tracking.png")

    fig, axes = plt.subplots(3, 1, figsize=(10, 8))
    cop = stance_frame_cop(r, np.where(run, r.plan.at(np.maximum(r.t, 0))["stance"], 0))[run]
    for k, (ax, c) in enumerate(zip(axes[:2], "xy")):
        _marks(ax, r)
        ax.plot(t, ref["zmp"][:, k] * 1e3, "k--", lw=1, label="planned ZMP")
        ax.plot(t, cop[:, k] * 1e3, lw=0.8, label="measured CoP")
        ax.set_ylabel(f"{c} in the stance sole frame (mm)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("t (s)")
    ax = axes[2]
    poly = r.sim.model.geom_size[r.sim.soles[0]][:2]
    offset = r.sim.model.geom_pos[r.sim.soles[0]][:2]
    for s, sign in ((0, 1), (1, -1)):
        on = r.fz[run, s] > 1.0
        stride = max(1, int(0.05 / r.settings.timestep))
        for i in np.flatnonzero(on)[::stride]:
            c, sn = np.cos(r.sole_yaw[run][i, s]), np.sin(r.sole_yaw[run][i, s])
            corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]]) * poly + offset * [1, sign]
            xy = corners @ np.array([[c, sn], [-sn, c]]) + r.soles[run][i, s, :2]
            ax.plot(xy[:, 0], xy[:, 1], color="0.8", lw=0.5)
    planned = np.where(ref["stance"][:, None] == 0, ref["r_sole"][:, :2], ref["l_sole"][:, :2]) + ref["zmp"]
    ax.plot(planned[:, 0], planned[:, 1], "k--", lw=1, label="planned ZMP (world)")
    ax.plot(r.cop[run, 0], r.cop[run, 1], lw=0.6, label="measured CoP (world)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    save(fig, "cop.png")

    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for k, (ax, c) in enumerate(zip(axes.ravel()[:3], "xyz")):
        _marks(ax, r)
        ax.plot(t, ref["torso"][:, k], "k--", lw=1, label="plan")
        ax.plot(t, r.torso[run, k], lw=1, label="simulated")
        ax.set_ylabel(f"torso {c} (m)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    ax = axes[1, 1]
    _marks(ax, r)
    weight = r.sim.robot.total_mass * G
    ax.plot(t, r.fz[run, 0] / weight, lw=0.8, label="left sole")
    ax.plot(t, r.fz[run, 1] / weight, lw=0.8, label="right sole")
    ax.plot(t, r.tilt[run], "r", lw=0.8, label="torso tilt (rad)")
    ax.set_ylabel("vertical force / weight")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    save(fig, "torso.png")

    fig, axes = plt.subplots(4, 3, figsize=(12, 9), sharex=True)
    effort = r.sim.robot.effort
    for ax, j in zip(axes.T.ravel(), JOINT_NAMES):
        k = JOINT_NAMES.index(j)
        _marks(ax, r)
        ax.plot(t, ref["tau"][:, k], "k--", lw=1, label="planned")
        if k in r.sim.actuated:
            ax.plot(t, r.force[run, r.sim.actuated.index(k)], lw=0.8, label="motor")
        else:
            ax.text(0.02, 0.85, "driven by the LHipYawPitch motor", transform=ax.transAxes, fontsize=7)
        for sign in (1, -1):
            ax.axhline(sign * effort[k], color="r", lw=0.5)
        ax.set_title(j, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    save(fig, "torques.png")
    return files


__all__ = ["plot_rollout"]
