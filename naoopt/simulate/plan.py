"""A planned gait as the simulation reads it: one cycle of a results CSV, repeated.

:class:`Plan` holds the cycle's samples and gives the plan at any time (:meth:`Plan.at`);
:func:`load_plan` and :func:`from_columns` read it from a gait CSV or its columns.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..models import JOINT_NAMES

_KEYS = ("q", "qd", "qdd", "tau")


@dataclass(frozen=True, eq=False)
class Plan:
    """One cycle of a planned gait (arrays over the n samples; SI units; world frame as in the CSV).

    The cycle is two steps; repeated, the joint motion is periodic and the world positions advance
    by ``stride`` in x per cycle. Joint arrays are n x 12, in NAOqi joint order
    (:data:`~naoopt.models.JOINT_NAMES`).

    Attributes:
        name: The gait's name (the CSV's stem: ``baseline``, ``optimised``, ...).
        t: Sample times (n, s), uniformly spaced from 0.
        cycle_time: The cycle's duration (s): one sample period past the last sample.
        q: Planned joint angles (n x 12, rad).
        qd: Planned joint velocities (n x 12, rad/s).
        qdd: Planned joint accelerations (n x 12, rad/s^2).
        tau: Planned joint torques (n x 12, N m), the CSV's ``tau_<joint>`` columns.
        zmp: The planned ZMP in the stance sole frame (n x 2, m).
        fz: The planned vertical ground reaction (n, N).
        stance: 0 where the right sole stands (step 0), 1 the left (step 1) (n, integers).
        double: True in double support (n, booleans).
        torso: World position of the torso frame origin (n x 3, m).
        l_sole: World position of the left sole frame (n x 3, m).
        r_sole: World position of the right sole frame (n x 3, m).
        stride: How far (m, x) the world positions advance per cycle.
        info: Free-form figures of where the plan comes from (e.g. its ZMP margin).
    """

    name: str
    t: np.ndarray
    cycle_time: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    zmp: np.ndarray
    fz: np.ndarray
    stance: np.ndarray
    double: np.ndarray
    torso: np.ndarray
    l_sole: np.ndarray
    r_sole: np.ndarray
    stride: float
    info: dict[str, object] = field(default_factory=dict)

    @property
    def step_time(self) -> float:
        """Duration of one step (s): half the cycle."""
        return self.cycle_time / 2

    def _where(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        t = np.asarray(t, dtype=float)
        cycle = np.floor(t / self.cycle_time + 1e-12)
        local = np.clip(t - cycle * self.cycle_time, 0.0, None)
        dt = self.t[1] - self.t[0]
        i = np.minimum((local / dt + 1e-9).astype(int), len(self.t) - 1)
        s = np.clip((local - self.t[i]) / dt, 0.0, 1.0)
        return cycle, i, s, dt * np.ones_like(s)

    def lin(self, values: np.ndarray, t: object) -> np.ndarray:
        """Any per-sample array of the plan interpolated linearly at times ``t``, periodically.

        Between the last sample and the end of the cycle it goes to the first sample's value (the
        next cycle's); nothing is shifted by the stride (for joint-space and per-sample figures).

        Args:
            values: An array over the plan's samples (n x ...), e.g. :attr:`tau` or a feed-forward.
            t: Times (s from the start of the first cycle): a number or an array of any shape.

        Returns:
            The values at ``t``, shape ``t.shape + values.shape[1:]``.
        """
        _, i, s, _ = self._where(np.asarray(t, dtype=float))
        j = (i + 1) % len(self.t)
        w = s.reshape(s.shape + (1,) * (values.ndim - 1))
        return (1 - w) * values[i] + w * values[j]

    def at(self, t: object) -> dict[str, np.ndarray]:
        """The plan at times ``t``, the cycle repeated (before 0 and after the first cycle too).

        Between samples the joint angles are the cubic Hermite interpolant of the sampled angles
        and velocities (C1) and the velocities its derivative; the torques, ZMP, vertical reaction
        and world positions are linear; the support and phase are those of the last sample at or
        before ``t``. The world positions advance by :attr:`stride` (x) per cycle.

        Args:
            t: Times (s from the start of the first cycle): a number or an array of any shape,
                which becomes the leading axes of every value.

        Returns:
            The plan at ``t`` by name: ``q`` (rad) and ``qd`` (rad/s), ``t.shape + (12,)``;
            ``tau`` (N m, ``t.shape + (12,)``); ``zmp`` (m, stance sole frame, ``t.shape + (2,)``);
            ``fz`` (N, ``t.shape``); ``stance`` (0 right, 1 left) and ``double`` (``t.shape``);
            ``torso``, ``l_sole``, ``r_sole`` (m, world, ``t.shape + (3,)``).
        """
        cycle, i, s, dt = self._where(np.asarray(t, dtype=float))
        j = (i + 1) % len(self.t)  # the sample after the last is the next cycle's first
        s_, dt_ = s[..., None], dt[..., None]
        h00, h10 = 2 * s_**3 - 3 * s_**2 + 1, s_**3 - 2 * s_**2 + s_
        h01, h11 = -2 * s_**3 + 3 * s_**2, s_**3 - s_**2
        q = h00 * self.q[i] + h10 * dt_ * self.qd[i] + h01 * self.q[j] + h11 * dt_ * self.qd[j]
        g00, g10 = (6 * s_**2 - 6 * s_) / dt_, 3 * s_**2 - 4 * s_ + 1
        g01, g11 = (-6 * s_**2 + 6 * s_) / dt_, 3 * s_**2 - 2 * s_
        qd = g00 * self.q[i] + g10 * self.qd[i] + g01 * self.q[j] + g11 * self.qd[j]

        def lin(a: np.ndarray) -> np.ndarray:
            w = s.reshape(s.shape + (1,) * (a.ndim - 1))
            return (1 - w) * a[i] + w * a[j]

        shift = np.zeros(s.shape + (3,))
        shift[..., 0] = cycle * self.stride
        wrap = np.zeros(s.shape + (3,))
        wrap[..., 0] = np.where(j == 0, self.stride, 0.0)  # the next cycle's first sample lies a stride ahead
        pos = {}
        for name in ("torso", "l_sole", "r_sole"):
            a = getattr(self, name)
            w = s[..., None]
            pos[name] = (1 - w) * a[i] + w * (a[j] + wrap) + shift
        return {
            "q": q,
            "qd": qd,
            "tau": lin(self.tau),
            "zmp": lin(self.zmp),
            "fz": lin(self.fz),
            "stance": self.stance[i],
            "double": self.double[i],
            **pos,
        }


def load_plan(path: object) -> Plan:
    """Read a gait CSV of a results folder.

    Args:
        path: A gait CSV written by ``naoopt optimise`` (``results/<problem>/<gait>.csv``, see
            :mod:`naoopt.results.report`); its stem names the plan.

    Returns:
        The plan: one cycle of the gait (see :func:`from_columns`).

    Raises:
        InputError: The file does not exist, or its table is not a gait's (see
            :func:`from_columns`).
    """
    p = Path(str(path))
    if not p.is_file():
        raise InputError("gait", "an existing gait CSV of a results folder", str(p))
    with open(p, newline="") as fh:
        rows = list(csv.DictReader(fh))
    columns = {k: [r[k] for r in rows] for k in (rows[0] if rows else {})}
    return from_columns(p.stem, columns, str(p))


def from_columns(name: str, columns: dict[str, list[object]], source: str = "") -> Plan:
    """A plan from the columns of a gait CSV.

    Args:
        name: The plan's name (e.g. the CSV's stem).
        columns: The gait table by column name (:func:`naoopt.results.report.columns` gives them
            for an :class:`~naoopt.gait.Analysis`): ``t``, ``support`` (``r_sole`` or ``l_sole``),
            ``phase`` (``double`` in double support), ``zmp_x``, ``zmp_y``, ``fz``, ``q_<joint>``,
            ``qd_<joint>``, ``qdd_<joint>``, ``tau_<joint>`` for the 12 joints and ``torso_<c>``,
            ``l_sole_<c>``, ``r_sole_<c>`` for ``c`` in x, y, z; cells are numbers or their text.
        source: Names the table in errors (e.g. its file); default ``name``.

    Returns:
        The plan. Its ``cycle_time`` is one sample period past the last sample; its ``stride``
        twice the x distance from the right sole at t = 0 to the left sole where the left foot's
        stance begins.

    Raises:
        InputError: A column is missing, a numeric cell is not a number, the table has fewer than
            8 uniformly spaced samples from t = 0, or its support is not ``r_sole`` in step 0 and
            ``l_sole`` in step 1 (the error names ``gait``).
    """
    need = ["t", "support", "phase", "zmp_x", "zmp_y", "fz"] + [f"{k}_{j}" for k in _KEYS for j in JOINT_NAMES]
    need += [f"{b}_{c}" for b in ("torso", "l_sole", "r_sole") for c in "xyz"]
    missing = [c for c in need if c not in columns]
    if missing:
        raise InputError("gait", f"a gait table with the column {missing[0]}", source or name)
    try:

        def col(key: str) -> np.ndarray:
            return np.array([float(v) for v in columns[key]])  # type: ignore[arg-type]

        t = col("t")
        arrays = {k: np.stack([col(f"{k}_{j}") for j in JOINT_NAMES], axis=1) for k in _KEYS}
        pos = {b: np.stack([col(f"{b}_{c}") for c in "xyz"], axis=1) for b in ("torso", "l_sole", "r_sole")}
        zmp, fz = np.stack([col("zmp_x"), col("zmp_y")], axis=1), col("fz")
    except ValueError as exc:
        raise InputError("gait", f"numbers in every numeric column ({exc})", source or name) from None
    dt = np.diff(t)
    if len(t) < 8 or t[0] != 0 or dt[0] <= 0 or np.max(np.abs(dt - dt[0])) > 1e-9 * max(1.0, t[-1]):
        raise InputError("gait", "at least 8 uniformly spaced samples from t = 0", source or name)
    stance = np.array([{"r_sole": 0, "l_sole": 1}.get(str(v), -1) for v in columns["support"]])
    if np.any(stance < 0) or stance[0] != 0 or not np.any(stance == 1):
        raise InputError("gait", "support r_sole in step 0 and l_sole in step 1", source or name)
    first_left = int(np.argmax(stance == 1))
    return Plan(
        name=name,
        t=t,
        cycle_time=float(t[-1] + dt[0]),
        zmp=zmp,
        fz=fz,
        stance=stance,
        double=np.array([v == "double" for v in columns["phase"]]),
        stride=float(2.0 * (pos["l_sole"][first_left, 0] - pos["r_sole"][0, 0])),
        **arrays,
        **pos,
    )


__all__ = ["Plan", "from_columns", "load_plan"]
