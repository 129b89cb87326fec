"""A torso given by samples: the periodic C2 cubic spline of the hip midpoint through its samples
over one cycle, as a CasADi expression of the cycle time (what :func:`~naoopt.gait.analyse`
takes as ``hips``), and the hip placement that makes the full model's CoM follow a plan.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from .. import dynamics
from ..errors import UnreachableError
from ..models import Robot
from .motion import mapped, motion_function
from .trajectories import GaitParameters, local_quadratic


@dataclass(frozen=True)
class PeriodicHips:
    """The hip midpoint through ``n`` samples at ``t_i = i T / n`` of a cycle of period ``T`` (s),
    advancing by ``advance`` (m) a cycle (``h(t + T) = h(t) + advance``): the quintic Hermite
    through a value, a slope and a curvature per sample and axis, so C2, and each piece depends
    on the six numbers of its two ends only.

    Parameters ``p`` (9 n): for axis a (x, y, z), ``p[3 n a : 3 n a + n]`` the values (m),
    then the slopes (m/s), then the curvatures (m/s^2).

    Attributes:
        n: The number of samples (knots) over a cycle.
        period: The cycle's period T (s).
        advance: What a cycle adds to the hip midpoint (m), (x, y, z): (2 L, 0, 0) for a gait.
    """

    n: int
    period: float
    advance: tuple[float, float, float]

    @property
    def knots(self) -> np.ndarray:
        """The sample times (s)."""
        return np.arange(self.n) * self.period / self.n

    @property
    def n_params(self) -> int:
        """9 n."""
        return 9 * self.n

    def params(self, h: np.ndarray, hd: np.ndarray, hdd: np.ndarray) -> np.ndarray:
        """The parameter vector of knot data.

        Args:
            h: The hip midpoint at the knots (m), shape (n, 3).
            hd: Its velocity there (m/s), shape (n, 3).
            hdd: Its acceleration there (m/s^2), shape (n, 3).

        Returns:
            ``p``, shape (9 n,), in the order of the class's description.
        """
        return np.concatenate([np.concatenate([h[:, a], hd[:, a], hdd[:, a]]) for a in range(3)])

    def hips(self, t: ca.SX, p: ca.SX) -> ca.SX:
        """The hip midpoint at a cycle time (what :func:`~naoopt.gait.analyse` takes as ``hips``).

        The quintic Hermite piece of the interval holding ``t`` (at a knot: the piece starting
        there), its end data selected by piecewise constants (no branches to differentiate). With
        ``h = T / n`` and ``s = (t - t_i) / h``, the piece is
        ``y0 H0 + h y0' H1 + h^2 y0'' H2 + y1 H3 + h y1' H4 + h^2 y1'' H5``, with
        ``H0 = 1 - 10 s^3 + 15 s^4 - 6 s^5``, ``H1 = s - 6 s^3 + 8 s^4 - 3 s^5``,
        ``H2 = (s^2 - 3 s^3 + 3 s^4 - s^5) / 2``, ``H3 = 1 - H0``, ``H4 = -4 s^3 + 7 s^4 - 3 s^5``,
        ``H5 = (s^3 - 2 s^4 + s^5) / 2``. The last interval ends on the first knot's data, its value
        advanced by ``advance``.

        Args:
            t: The cycle time (s), symbolic, 0 <= t < T.
            p: The parameters (SX), shape (9 n,).

        Returns:
            The hip midpoint (SX, m), shape (3,).
        """
        n, h = self.n, self.period / self.n
        tval = ca.DM(self.knots[1:])
        s = (t - ca.pw_const(t, tval, ca.DM(self.knots))) / h
        s2, s3, s4, s5 = s**2, s**3, s**4, s**5
        H0 = 1 - 10 * s3 + 15 * s4 - 6 * s5
        basis = (
            H0,
            h * (s - 6 * s3 + 8 * s4 - 3 * s5),
            h**2 * (s2 - 3 * s3 + 3 * s4 - s5) / 2,
            1 - H0,
            h * (-4 * s3 + 7 * s4 - 3 * s5),
            h**2 * (s3 - 2 * s4 + s5) / 2,
        )
        out = []
        for a in range(3):
            y, m, c = (p[3 * n * a + k * n : 3 * n * a + (k + 1) * n] for k in range(3))
            ends = (
                y,
                m,
                c,
                ca.vertcat(y[1:], y[0] + self.advance[a]),
                ca.vertcat(m[1:], m[0]),
                ca.vertcat(c[1:], c[0]),
            )
            out.append(sum(b * ca.pw_const(t, tval, v) for b, v in zip(basis, ends)))
        return ca.vertcat(*out)

    def __call__(self, p: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Numeric evaluation at the cycle times ``t``: (len(t), 3)."""
        ts, ps = ca.SX.sym("t"), ca.SX.sym("p", self.n_params)
        f = ca.Function("hips", [ts, ps], [self.hips(ts, ps)]).map(len(t))
        return np.array(f(np.asarray(t, dtype=float)[None, :], np.repeat(np.asarray(p)[:, None], len(t), 1))).T


@cache
def com_function(robot: Robot, gait: GaitParameters) -> ca.Function:
    """The full model's CoM in the world for a hip motion given locally.

    Every body counted (the arms and head with the torso, both legs), the feet where the gait has
    them at the cycle time ``t``, the hips moving as ``l`` says about ``t``.

    Args:
        robot: The model.
        gait: The gait (its feet).

    Returns:
        ``casadi.Function`` ``com_world``, cached. Inputs ``t`` (s) and ``l``, shape (10,): the
            hips' position (m), velocity (m/s), acceleration (m/s^2) and the time ``t`` again (see
            :func:`~naoopt.gait.local_quadratic`). Outputs ``com``, ``com_d``, ``com_dd`` (3 each: the
            CoM in the world, m, its velocity and acceleration), ``J`` (d com_xy / d hips_xy, 2 x 2)
            and ``reach`` (2, m: the legs' IK margins).
    """
    f = motion_function(robot, gait, hips=local_quadratic, n_params=10)
    t, loc = ca.SX.sym("t"), ca.SX.sym("l", 10)
    out = dict(zip(f.name_out(), f(t, loc)))
    q = out["q"]
    com_r = dynamics.com(robot, "r_sole")(q) + out["r_sole"]  # sole frames are the world's axes
    com_l = dynamics.com(robot, "l_sole")(q) + out["l_sole"]
    com = ca.if_else(out["stance"] == 0, com_r, com_l)
    com_d = ca.jacobian(com, t)
    com_dd = ca.jacobian(com_d, t)
    J = ca.jacobian(com[:2], loc[:2])
    return ca.Function(
        "com_world",
        [t, loc],
        [com, com_d, com_dd, J, out["reach"]],
        ["t", "l"],
        ["com", "com_d", "com_dd", "J", "reach"],
    )


def place_hips(
    robot: Robot,
    gait: GaitParameters,
    t: np.ndarray,
    com: tuple[np.ndarray, np.ndarray, np.ndarray],
    hip_z: float,
    tol: float = 1e-10,
    max_iter: int = 30,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The hip placement that gives the full model's CoM a planned horizontal motion.

    The position by Newton's method on the 2 x 2 CoM Jacobian J (every sample at once, to
    ``tol``, m); then, the CoM's velocity being ``J h' + d com / dt`` and its acceleration
    ``J h'' + (what h' and the feet give)``, both linear in the unknown, one solve each.

    Args:
        robot: The model.
        gait: The gait (its feet).
        t: The cycle times (s), shape (n,).
        com: The planned CoM's horizontal position (m), velocity (m/s) and acceleration (m/s^2)
            at ``t``, shape (n, 2) each, in the world.
        hip_z: The hips' constant height above the ground (m).
        tol: Newton's tolerance on the CoM position (m).
        max_iter: Newton's largest number of steps.

    Returns:
        The hip midpoint's position (m), velocity (m/s) and acceleration (m/s^2), shape (n, 3)
            each, in the world.

    Raises:
        UnreachableError: A leg cannot reach its sole from the hips found, or Newton does not
            converge within ``max_iter`` steps.
    """
    t = np.asarray(t, dtype=float)
    n = len(t)
    c, cd, cdd = (np.asarray(x, dtype=float) for x in com)
    f = mapped(com_function(robot, gait), n)
    h, hd, hdd = np.column_stack([c, np.full(n, hip_z)]), np.zeros((n, 3)), np.zeros((n, 3))

    def ev() -> tuple[np.ndarray, ...]:
        loc = np.vstack([h.T, hd.T, hdd.T, t[None, :]])
        out = [np.array(v) for v in f(t[None, :], loc)]
        bad = np.flatnonzero(np.min(out[4], axis=0) < 0)
        if bad.size:
            raise UnreachableError(
                f"preview gait: placing the hips ({hip_z:.4f} m high) under the planned CoM: at t = "
                f"{t[bad[0]]:.4f} s a sole is out of reach ({bad.size} of {n} samples); see [preview] hip_height",
                time=float(t[bad[0]]),
            )
        return out[0][:2].T, out[1][:2].T, out[2][:2].T, out[3].reshape(2, n, 2).transpose(1, 0, 2)

    def solve(J: np.ndarray, r: np.ndarray) -> np.ndarray:
        return np.linalg.solve(J, r[:, :, None])[:, :, 0]

    for _ in range(max_iter):
        p, _, _, J = ev()
        if np.max(np.abs(p - c)) < tol:
            break
        h[:, :2] -= solve(J, p - c)
    else:
        raise UnreachableError(
            f"preview gait: placing the hips under the planned CoM: no convergence to {tol} m in {max_iter} steps"
        )
    _, v, _, J = ev()  # with h' = 0: the feet's part of the CoM velocity
    hd[:, :2] = solve(J, cd - v)
    _, _, a, J = ev()  # with h'' = 0
    hdd[:, :2] = solve(J, cdd - a)
    return h, hd, hdd
