"""Double support: the ground wrench shared between the two soles (the paper's future work (b)).

Per double-support sample, the other sole's wrench is the solution of a small convex QP (DAQP):
the weighted squared torques, both soles' contact wrench cones, the torque limits and a funnel for
the load transfer. The formulation is on the documentation's Double support and slopes page.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .. import dynamics
from ..models import Robot
from .support import SupportPolygon

SOLES = ("r_sole", "l_sole")  # stance of step 0, step 1 (the other sole is the next one)
SLACK_PENALTY = 1e6  # per N (or N m) of a violated contact wrench cone
FUNNEL_PENALTY = 1.0  # per N of load transfer off its schedule: relaxed long before any cone


def cone_rows(poly: SupportPolygon, foot: str, mu: float, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """The contact wrench cone of one sole (Caron, Pham & Nakamura, RSS 2015), as linear rows.

    For the rectangle of half-sizes X, Y shrunk by ``margin``, about its centre: f_z >= 0,
    |f_x|, |f_y| <= mu f_z, the centre of pressure inside (|n_x| <= Y f_z, |n_y| <= X f_z), and the
    torsional moment within its friction bounds (8 rows).

    Args:
        poly: The sole rectangle.
        foot: ``"left"`` or ``"right"``.
        mu: The friction coefficient.
        margin: How far (m) the centre of pressure stays inside the rectangle; a sole shrunk to
            nothing carries no load (its rows then force the wrench to 0).

    Returns:
        The rows (C, d): ``C (f, n) >= d`` for the sole's wrench (f, n) (N, N m) at the sole
            frame's origin in the sole's axes; C shape (17, 6), d = 0.
    """
    corners = np.array(poly.corners(foot))
    (x0, y0), (x1, y1) = corners.min(axis=0), corners.max(axis=0)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    X, Y = (x1 - x0) / 2 - margin, (y1 - y0) / 2 - margin
    if X <= 0 or Y <= 0:  # a sole shrunk to nothing by the margin carries no load at all
        rows = np.vstack([np.eye(6), -np.eye(6), np.zeros((5, 6))])
        return rows, np.zeros(17)
    # the moment about the rectangle's centre c = (cx, cy, 0): n_c = n - c x f
    to_centre = np.hstack([-_skew(np.array([cx, cy, 0.0])), np.eye(3)])  # (f, n) -> n_c
    F = np.hstack([np.eye(3), np.zeros((3, 3))])
    fx, fy, fz = F
    nx, ny, nz = to_centre
    rows = [fz, mu * fz - fx, mu * fz + fx, mu * fz - fy, mu * fz + fy]
    rows += [Y * fz - nx, Y * fz + nx, X * fz - ny, X * fz + ny]
    for sx in (1.0, -1.0):
        for sy in (1.0, -1.0):  # tau_min <= n_z <= tau_max, the absolute values unfolded
            rows.append(nz + mu * (X + Y) * fz - sx * (Y * fx - mu * nx) - sy * (X * fy - mu * ny))
            rows.append(-nz + mu * (X + Y) * fz - sx * (Y * fx + mu * nx) - sy * (X * fy + mu * ny))
    C = np.array(rows)
    return C, np.zeros(len(C))


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def transfer(p_other: np.ndarray) -> np.ndarray:
    """The map that moves the other sole's wrench to the stance sole's origin.

    Args:
        p_other: The other sole's origin in the stance sole's frame (m), shape (3,).

    Returns:
        T, shape (6, 6): the stance sole's wrench is ``W - T w_o`` (``f_s = f - f_o``,
            ``n_s = n - n_o - p_o x f_o``), W the whole body's ground wrench.
    """
    T = np.eye(6)
    T[3:, :3] = _skew(p_other)
    return T


def share_bounds(s: float) -> tuple[float, float]:
    """The funnel of the other (old stance) sole's share of the vertical load.

    ``[1 - 4 s^2, 1]`` in the first half of double support, ``[0, 4 (1 - s)^2]`` in the second, so
    the share meets 1 and 0 with zero slope and a sample next to a support change differs from
    single support by O(dt^2).

    Args:
        s: The phase of double support: 0 at touch-down of the stance foot, 1 at lift-off of the
            other.

    Returns:
        (lower, upper) bounds of the share f_oz / f_z.
    """
    return max(0.0, 1.0 - 4.0 * s * s), min(1.0, 4.0 * (1.0 - s) ** 2)


@dataclass(frozen=True)
class Split:
    """The split of every double-support sample (arrays over the samples; zeros elsewhere).

    Attributes:
        tau: (n, 12) torques with the split (N m; the stance torques in single support).
        wrench_stance: (n, 6) the stance sole's ground wrench (N, N m) at its origin, its frame.
        wrench_other: (n, 6) the other sole's, at its origin, in the stance sole's axes (the soles
            share the ground's axes).
        infeasible: (n,) bool: no wrench within both soles' cones exists there.
        off_schedule: (n,) bool: the load transfer had to leave its funnel.
    """

    tau: np.ndarray  # (n, 12) torques with the split (the stance torques where single support)
    wrench_stance: np.ndarray  # (n, 6) at the stance sole's origin, its frame
    wrench_other: np.ndarray  # (n, 6) at the other sole's origin, its frame
    infeasible: np.ndarray  # (n,) bool: no wrench within both soles' cones exists there
    off_schedule: np.ndarray  # (n,) bool: the load transfer had to leave its funnel


class Splitter:
    """The per-sample QP of a model and problem, built once (DAQP through ``casadi.conic``).

    Args:
        robot: The model.
        poly: The sole rectangle.
        friction: The friction coefficient mu at the soles.
        margin: The centre of pressure's margin inside each sole (m).
        weights: The joint weights (12) of the squared torques (default 1).
        margins: Per sole (``"l_sole"``, ``"r_sole"``), a margin overriding ``margin`` (m).
        limits: The torque limits (12, N m) the split holds (default the model's; 1e6 where the
            model has none).
    """

    def __init__(
        self,
        robot: Robot,
        poly: SupportPolygon,
        friction: float,
        margin: float,
        weights: object = None,
        margins: dict[str, float] | None = None,
        limits: object = None,
    ) -> None:
        self.robot = robot
        self.W = np.diag(np.asarray(weights, dtype=float)) if weights is not None else np.eye(12)
        lim = robot.effort if limits is None else np.asarray(limits, dtype=float)
        self.limits = np.where(np.isfinite(lim), lim, 1e6)  # |tau| <= limit (N m), as the optimiser holds it
        self.cones = {}
        for sole, foot in (("l_sole", "left"), ("r_sole", "right")):
            self.cones[sole] = cone_rows(poly, foot, friction, (margins or {}).get(sole, margin))[0]
        n_c = len(self.cones["l_sole"])
        self.n_rows = 2 * n_c + 24 + 2  # both cones, the torque limits, the funnel (last)
        n_x = 6 + self.n_rows  # the wrench and one slack per row
        self.qp = ca.conic(
            "split",
            "daqp",
            {"h": ca.Sparsity.dense(n_x, n_x), "a": ca.Sparsity.dense(self.n_rows, n_x)},
            {"error_on_fail": False, "daqp": {"primal_tol": 1e-12}},
        )
        # the same QP fed its wrench block only (H_w 6 x 6, A_w n_rows x 6): the slacks' blocks are
        # constants, so each call converts a few small arrays instead of two dense 66-wide matrices
        # (what costs most of a call); the QP, its data and its solution are the same
        H_w, A_w = ca.MX.sym("H_w", 6, 6), ca.MX.sym("A_w", self.n_rows, 6)
        g, b, ubx = ca.MX.sym("g", n_x), ca.MX.sym("b", self.n_rows), ca.MX.sym("ubx", n_x)
        H = ca.blockcat(
            [[H_w, ca.DM.zeros(6, self.n_rows)], [ca.DM.zeros(self.n_rows, 6), ca.DM(1e-6 * np.eye(self.n_rows))]]
        )
        lbx = ca.DM(np.concatenate([np.full(6, -np.inf), np.zeros(self.n_rows)]))
        sol = self.qp(
            h=H,
            g=g,
            a=ca.horzcat(A_w, ca.DM(np.eye(self.n_rows))),  # A w + slack >= b
            lba=b,
            uba=ca.DM(np.full(self.n_rows, np.inf)),
            lbx=lbx,
            ubx=ubx,
        )
        self._qp = ca.Function("split_wrench", [H_w, A_w, g, b, ubx], [sol["x"]])

    def solve(
        self, tau0: np.ndarray, J: np.ndarray, W: np.ndarray, p_other: np.ndarray, stance: str, s: float
    ) -> tuple[np.ndarray, bool, bool]:
        """Solve one sample's split.

        Minimises ``|tau0 - J^T w|_W^2 + 1e-9 |w|^2`` over the other sole's wrench w, both soles'
        cones, the torque limits and the funnel hard; where that has no solution, again with the
        funnel relaxed, then with every row relaxed (heavily penalised). At touch-down (s = 0) the
        old stance foot takes the whole wrench where its cone allows.

        Args:
            tau0: The single-support torques on the stance sole (N m), shape (12,).
            J: The other sole's contact Jacobian in the stance sole's frame, shape (6, 12).
            W: The whole body's ground wrench at the stance sole's origin (N, N m), shape (6,).
            p_other: The other sole's origin in the stance sole's frame (m), shape (3,).
            stance: The stance sole, ``"r_sole"`` or ``"l_sole"``.
            s: The phase of double support (see :func:`share_bounds`).

        Returns:
            The other sole's wrench (6: N, N m, at its origin, in the stance sole's axes), whether
                a cone needed slack (infeasible) and whether the load transfer left its funnel.
        """
        other = SOLES[1 - SOLES.index(stance)]
        C_o, C_s = self.cones[other], self.cones[stance]
        T = transfer(p_other)
        lo, hi = share_bounds(s)
        if lo >= 1.0:  # touch-down: the old foot carries everything, the one split there may be
            w_all = np.linalg.solve(T, W)
            if np.all(C_o @ w_all >= -1e-9 * max(1.0, abs(W[2]))):
                return w_all, False, False
        ez = np.zeros(6)
        ez[2] = 1.0
        # rows A w >= b: the other sole's cone; the stance sole's cone on W - T w; the share funnel
        # rows A w >= b: the other sole's cone; the stance sole's on W - T w; the torque limits on
        # tau0 - J^T w; the share funnel
        Jt = J.T
        A = np.vstack([C_o, -C_s @ T, Jt, -Jt, ez, -ez])
        b = np.concatenate(
            [np.zeros(len(C_o)), -C_s @ W, tau0 - self.limits, -tau0 - self.limits, [lo * W[2]], [-hi * W[2]]]
        )
        H_w = J @ self.W @ J.T + 1e-9 * np.eye(6)  # the slacks': 1e-6 I (self._qp)
        # first with every constraint hard, then with the funnel relaxed, then with everything
        # (a slack that is not free is fixed at 0 and has no cost: it would only upset the solver)
        tau_cost = -J @ self.W @ tau0
        for free in (0, 2, self.n_rows):
            penalty = np.zeros(self.n_rows)
            penalty[self.n_rows - free :] = SLACK_PENALTY
            penalty[-2:] = FUNNEL_PENALTY if free else 0.0
            g = np.concatenate([tau_cost, penalty])
            ubx = np.concatenate([np.full(6, np.inf), np.zeros(self.n_rows - free), np.full(free, np.inf)])
            x = self._qp(H_w, A, g, b, ubx)
            if self._qp.stats()["success"]:
                break
        x = np.array(x).ravel()
        return x[:6], free == self.n_rows, free >= 2


def split(
    robot: Robot,
    problem: object,
    data: dict[str, np.ndarray],
    weights: object = None,
    margins: dict[str, float] | None = None,
    limits: object = None,
) -> Split:
    """The double-support split of sampled gait motion.

    Args:
        robot: The model.
        problem: The problem (its contact keys, ground, sole rectangle and gait are read).
        data: The samples, as :func:`~naoopt.gait.analysis.sample_motion` returns them.
        weights: The joint weights (12) of the squared torques (default 1).
        margins: Per sole, a CoP margin overriding the problem's (m; larger than the sole: it
            carries nothing).
        limits: The torque limits (12, N m) the split torques are held within (default the model's).

    Returns:
        The split torques and both soles' wrenches at every sample (the stance sole's reading
            where single support), and which samples needed slack.
    """
    c = problem.contact  # type: ignore[attr-defined]
    g = problem.ground.gravity()  # type: ignore[attr-defined]
    n = len(data["t"])
    tau = np.array(data["tau"], dtype=float).copy()
    w_s = np.array(data["wrench"], dtype=float).copy()
    w_o = np.zeros((n, 6))
    bad, off = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    double = np.flatnonzero(np.asarray(data["double"], dtype=bool))
    if not double.size:
        return Split(tau, w_s, w_o, bad, off)
    splitter = Splitter(robot, problem.support_polygon, c.friction, c.cop_margin, weights, margins, limits)  # type: ignore[attr-defined]
    gait = problem.gait  # type: ignore[attr-defined]
    for i in double:
        stance = SOLES[int(data["stance"][i])]
        other = SOLES[1 - int(data["stance"][i])]
        q, qd, qdd = data["q"][i], data["qd"][i], data["qdd"][i]
        J = np.array(dynamics.contact_jacobian(robot, stance, other)(q))
        s = (data["t"][i] % gait.step_time) / gait.t2
        w, bad[i], off[i] = splitter.solve(tau[i], J, w_s[i], data["other_sole"][i], stance, s)
        tau[i] = np.array(dynamics.inverse_with_contact(robot, stance, other, g)(q, qd, qdd, w)).ravel()
        w_s[i] = w_s[i] - transfer(data["other_sole"][i]) @ w
        w_o[i] = w
    return Split(tau, w_s, w_o, bad, off)
