"""Minimum-torque torso trajectory under ZMP limits: the problem's numbers (the Builder).

Decision variables: the torso's (hip midpoint's) x, y, z as cubic Hermite splines over one step,
a value and a slope per knot and axis. The second step is the first mirrored (x advanced by one
step length, y negated), and the last knot of a step is the first knot mirrored, so the gait is
periodic by construction: the state at the end of a step is the mirrored state at its start,
advanced by one step, and the torso's velocity has no kink at the support change. The feet keep
the problem file's trajectories, or (``feet = "free"``) the swing sole's path is a variable too
(:mod:`~naoopt.optimise.problem.swing`).

Through the symbolic IK and the recursive dynamics, at every sample of the cycle: cost = the
integral of the weighted squared joint torques (or of |tau . qd|, smoothed), subject to the ZMP
inside the active support polygon with a margin, joint position, speed and torque limits, the
IK's reach, a knee-bend margin, a positive vertical ground reaction, the hip height range and the
free swing foot's clearance (:mod:`~naoopt.optimise.problem.samples`). The Builder computes the numbers
of a problem: the affine map from the variables to every sample's local state
(:meth:`Builder.kernel_basis`), the kernel's constants, the constraint rows and their bounds; the
NLP itself is the model's kernel mapped over the samples (:mod:`~naoopt.optimise.problem.layout`), solved
by :mod:`~naoopt.optimise.solvers.rounds`.
"""

from __future__ import annotations

from functools import cached_property

import casadi as ca
import numpy as np
import scipy.sparse as sps

from ... import models
from ...gait import EPS, Problem, analyse, double_support, halfplanes, support_polygon
from ...models import Robot
from ..kernel import sources as library
from ..kernel import symbolic as kernel
from ..kernel.symbolic import N_L
from .layout import Layout, data, graph, layout
from .samples import Rows, path_rows, rows
from .settings import Settings
from .swing import SwingSpline, swing_spline
from .torso import torso_spline


class Builder:
    """The NLP of a problem: variables, cost, constraints with their names and bounds."""

    def __init__(self, problem: Problem, robot: Robot | None = None, settings: Settings | None = None) -> None:
        self.problem = problem
        self.robot = robot or models.load(problem.model)
        self.settings = settings or Settings.from_table(problem.optimise, self.robot)
        self.spline = torso_spline(problem, self.settings)
        g, n = problem.gait, problem.samples
        self.swing: SwingSpline | None = None
        if self.settings.feet == "free":
            self.swing = swing_spline(g, self.settings.swing_knots, self.spline.n_params)
        self.t = np.arange(n) * g.cycle_time / n
        self.dt = g.cycle_time / n
        self._polygon_cache: dict[int, tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]] = {}
        self._rows: dict[int, Rows] = {}
        self._feet_cache: dict[int, np.ndarray] = {}
        self._basis_cache: dict[int, tuple[sps.csr_matrix, np.ndarray]] = {}
        #: Double support split: the other sole's wrench is a variable at each double-support sample.
        self.split = problem.contact.double_support == "split"
        c = problem.contact
        self.cones = {
            sole: double_support.cone_rows(problem.support_polygon, foot, c.friction, c.cop_margin)[0]
            for sole, foot in (("l_sole", "left"), ("r_sole", "right"))
        }
        self.n_motion = self.spline.n_params + (self.swing.n_params if self.swing else 0)
        #: Each double-support sample's index among them (its wrench's place in p), by (step, i).
        self.wrench_index: dict[tuple[int, int], int] = {}
        if self.split:
            for step in (0, 1):
                for i in range(len(self.step_times(step))):
                    if self.is_double(step, i):
                        self.wrench_index[(step, i)] = len(self.wrench_index)

    @property
    def n_params(self) -> int:
        """Variables: the torso's, then (free feet) the swing sole's, then (split double support)
        the other sole's wrench at each double-support sample (6 each)."""
        return self.n_motion + 6 * len(self.wrench_index)

    def start(self, torso: np.ndarray | None = None) -> np.ndarray:
        """The start point: the Hermite fit of the paper's torso (or the given ``torso``
        parameters) and swing splines, and the double-support split of that start gait
        (:func:`naoopt.gait.double_support.split`)."""
        p0 = self.spline.fit(self.problem.gait) if torso is None else np.asarray(torso, dtype=float)
        if self.swing is not None:
            p0 = np.concatenate([p0, self.swing.fit(self.problem.gait)])
        if not self.wrench_index:
            return p0
        swing = None if self.swing is None else self.swing.path
        a = analyse(self.problem, self.robot, hips=(self.spline.hips, p0), swing=swing, check=False,
                    weights=self.settings.weights, limits=self.settings.torque_limits)  # fmt: skip
        w0 = np.zeros((len(self.wrench_index), 6))
        for (step, i), k in self.wrench_index.items():
            j = int(np.flatnonzero(np.abs(self.t - self.step_times(step)[i]) < 1e-12)[0])
            w0[k] = np.nan_to_num(a.data["wrench_other"][j])
        return np.concatenate([p0, w0.ravel()])

    def is_double(self, step: int, i: int) -> bool:
        """Whether sample ``i`` of ``step`` is in double support."""
        return bool(self.polygons(step)[2][i][2])

    def other_sole(self, step: int, i: int) -> np.ndarray:
        """The other sole's origin in the stance sole's frame at sample ``i`` of ``step`` (m)."""
        return self.polygons(step)[2][i][1 - step] - self.polygons(step)[2][i][step]

    def kernel_basis(self, step: int) -> tuple[sps.csr_matrix, np.ndarray]:
        """(B, c): the kernel's local state (:data:`~naoopt.optimise.kernel.L_LAYOUT`, in the stance
        sole's frame) of every sample of ``step``, ``B p + c`` stacked by sample: the torso's
        position, velocity and acceleration, the swing sole's (the problem's numbers, or with free
        feet its x and z from the variables), the other sole's wrench (the variables of a
        double-support sample, else zero). B is sparse: its size grows with the samples squared
        (the wrench variables are per sample), its nonzeros linearly."""
        if step in self._basis_cache:
            return self._basis_cache[step]
        ts = self.step_times(step)
        n, m = len(ts), self.n_motion
        B = np.zeros((n, N_L, m))  # the motion's columns (the torso's, the swing sole's)
        c = np.zeros((n, N_L))
        Bt, ct = self.spline.basis(ts)
        B[:, 0:9, : Bt.shape[1]] = Bt.reshape(n, 9, -1)
        feet = self.feet_states(step)  # (n, 2 soles, 9): position, velocity, acceleration in the world
        stance = feet[:, step, 0:3]  # step 0 stands on the right sole (index 0), step 1 on the left
        c[:, 0:9] = ct.reshape(n, 9)
        c[:, 0:3] -= stance
        c[:, 9:18] = feet[:, 1 - step]
        c[:, 9:12] -= stance
        if self.swing is not None:
            Bs, cs = self.swing.basis(ts, m)
            Bs, cs = Bs.reshape(n, 6, -1), cs.reshape(n, 6)
            for k, row in enumerate((9, 11, 12, 14, 15, 17)):  # x, z, x', z', x'', z''
                B[:, row] = Bs[:, k]
                c[:, row] = cs[:, k]
        B = B.reshape(n * N_L, m)
        r, k = np.nonzero(B)
        # the wrench's rows: the identity on the sample's own variables
        split = [(i, w) for (s, i), w in self.wrench_index.items() if s == step]
        i, w = (np.array(v, dtype=np.int64) for v in zip(*split)) if split else (np.zeros(0, np.int64),) * 2
        rw = (N_L * i[:, None] + 18 + np.arange(6)).ravel()
        kw = (m + 6 * w[:, None] + np.arange(6)).ravel()
        values, at = np.concatenate([B[r, k], np.ones(rw.size)]), (np.concatenate([r, rw]), np.concatenate([k, kw]))
        B = sps.csr_matrix((values, at), shape=(n * N_L, self.n_params))
        self._basis_cache[step] = (B, c.ravel())
        return self._basis_cache[step]

    def feet_states(self, step: int) -> np.ndarray:
        """The problem's soles at every sample of ``step``: (n, 2, 9), the right then the left sole's
        position, velocity and acceleration in the ground frame (m, m/s, m/s^2), as
        :func:`naoopt.gait.world_trajectories` lays them out (numpy: the gait's splines)."""
        if step not in self._feet_cache:
            g = self.problem.gait
            sp = g.splines()
            L, w = g.step_length, g.foot_separation / 2
            tau = self.step_times(step) - step * g.step_time
            swinging = tau >= g.t2 - EPS
            n = len(tau)
            swing = np.zeros((n, 9))  # x, y, z; x', y', z'; x'', y'', z'' of the swing sole
            for axis, name in ((0, "x_f"), (2, "z_f")):
                for d in range(3):
                    v = sp[name](np.where(swinging, tau, g.t2), d)
                    rest = -L if (axis == 0 and d == 0) else 0.0
                    swing[:, 3 * d + axis] = np.where(swinging, v, rest)
            if step == 0:  # right stance at (0, -w, 0); the left swings from -L to L
                right = np.zeros((n, 9))
                right[:, 1] = -w
                left = swing.copy()
                left[:, 1] = w
            else:  # left stance at (L, w, 0); the right swings from 0 to 2 L
                left = np.zeros((n, 9))
                left[:, 0], left[:, 1] = L, w
                right = swing.copy()
                right[:, 0] += L
                right[:, 1] = -w
            self._feet_cache[step] = np.stack([right, left], 1)
        return self._feet_cache[step]

    def kernel_constants(self) -> np.ndarray:
        """The kernel's numbers ``a`` of this problem (:func:`~naoopt.optimise.kernel.constants`)."""
        g = self.problem.ground
        s = self.settings
        return kernel.constants(g.gravity(), g.torso_rotation, s.weights, s.cost, s.energy_smoothing)

    @cached_property
    def layout(self) -> Layout:
        """The structure of the NLP with all its rows (:class:`~naoopt.optimise.problem.layout.Layout`)."""
        return layout(self)

    def layout_for(self, keep: np.ndarray | None) -> Layout:
        """The structure of the NLP holding the rows ``keep`` (a working set; None: all)."""
        return self.layout if keep is None else layout(self, keep)

    def data(self, lay: Layout | None = None) -> np.ndarray:
        """The NLP's numbers in ``lay`` (default :attr:`layout`): its parameter vector."""
        return data(self, lay or self.layout)

    def rows(self, step: int) -> Rows:
        """The constraint rows of ``step`` (numbers; computed once)."""
        if step not in self._rows:
            self._rows[step] = rows(self, step)
        return self._rows[step]

    @cached_property
    def path_rows(self) -> tuple[sps.csr_matrix, np.ndarray, np.ndarray, np.ndarray, list[tuple[str, float]]]:
        """The linear path constraints on a fine grid (:func:`~naoopt.optimise.problem.samples.path_rows`)."""
        return path_rows(self)

    def bounds(self) -> tuple[np.ndarray, np.ndarray, list[tuple[str, float]]]:
        """(lbg, ubg, labels) of every constraint row: step 0's, step 1's, the path's; the label of
        a row is (kind, time)."""
        R0, R1 = self.rows(0), self.rows(1)
        _, _, lo, up, path_labels = self.path_rows
        return (
            np.concatenate([R0.lower, R1.lower, lo]),
            np.concatenate([R0.upper, R1.upper, up]),
            [*R0.labels, *R1.labels, *path_labels],
        )

    def build(self) -> tuple[dict[str, ca.MX], np.ndarray, np.ndarray, list[tuple[str, float]]]:
        """(nlp, lbg, ubg, labels): the NLP of CasADi expressions with this problem's numbers as
        constants and the kernel evaluated by CasADi (:func:`~naoopt.optimise.problem.layout.graph`)."""
        x = ca.MX.sym("x", self.n_params)
        k = library.symbolic(self.robot)
        f, g = graph(self.layout, (k["nlp_y0"], k["nlp_y1"]), x, ca.DM(self.data()))
        lbg, ubg, labels = self.bounds()
        return {"x": x, "f": f, "g": g}, lbg, ubg, labels

    def polygons(self, step: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Edge normals and offsets (A zmp <= b) of the support polygon at each sample of ``step``
        (the feet are fixed, so these are numbers; computed once per step)."""
        if step not in self._polygon_cache:
            g = self.problem.gait
            soles = self.feet_states(step)[:, :, 0:3]  # right, left
            double = self.step_times(step) - step * g.step_time < g.t2 - EPS  # the swing sole still rests
            # the polygon's key: double support and both soles, or the stance sole alone
            key = np.column_stack([double, soles[:, 1], soles[:, 0]])
            key[~double, 1:] = 0.0
            key[~double, 1 + 3 * (1 - step) : 4 + 3 * (1 - step)] = soles[~double, step]  # the stance sole
            _, first, which = np.unique(np.round(key, 12), axis=0, return_index=True, return_inverse=True)
            made = [
                halfplanes(
                    support_polygon(self.problem.support_polygon, step, bool(double[i]), soles[i, 1], soles[i, 0])
                )
                for i in first
            ]
            A_all = [made[j][0] for j in which.ravel()]
            b_all = [made[j][1] for j in which.ravel()]
            feet_all = [
                (soles[i, 0], soles[i, 1], bool(double[i])) for i in range(len(double))
            ]  # stance of step 0, of step 1
            self._polygon_cache[step] = (A_all, b_all, feet_all)
        return self._polygon_cache[step]

    def step_times(self, step: int) -> np.ndarray:
        """The sample times (s) of ``step`` (0: right stance, 1: left stance)."""
        return self.t[(self.t >= self.problem.gait.step_time - 1e-12) == bool(step)]
