"""The optimiser's free feet (``feet = "free"``): the swing sole's forward and vertical paths as
cubic Hermite pieces from lift-off to touch-down, the second step mirroring the first.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...gait import EPS, GaitParameters
from .torso import hermite


def _hermite(s: ca.SX, h: float, a: tuple[ca.SX, ca.SX], b: tuple[ca.SX, ca.SX]) -> ca.SX:
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * a[0] + h10 * h * a[1] + h01 * b[0] + h11 * h * b[1]


@dataclass(frozen=True)
class SwingSpline:
    """The swing sole's path over [t2, T_step], relative to the stance sole.

    Over a step the swing sole rests at x = -L, z = 0 until lift-off at t2; it then follows cubic
    Hermite pieces in x and z through the interior knots to touch-down at x = +L, z = 0 at T_step,
    with zero velocity at lift-off and touch-down (so the joint velocities do not jump when the
    foot becomes the stance foot); its sole stays level. The second step mirrors the first (the
    same x and z paths for the other foot). The parameters follow the torso's in the optimiser's
    vector: ``p[offset + 4 k + 2 a]`` (value, m) and ``p[offset + 4 k + 2 a + 1]`` (slope, m/s) for
    interior knot k (from 0) and axis a (0: x, 1: z). Built by :func:`swing_spline`.

    Attributes:
        knots: Step times (s) from lift-off t2 to touch-down T_step, interior knots between.
        step_length: L (m): the swing travels from -L to +L relative to the stance sole.
        step_time: T_step (s).
        offset: Index of the first swing parameter in the optimiser's vector.
    """

    knots: tuple[float, ...]
    step_length: float
    step_time: float
    offset: int = 0

    @property
    def n_params(self) -> int:
        """Number of parameters (4 per interior knot)."""
        return 4 * (len(self.knots) - 2)

    def _knot(self, p: ca.SX, k: int) -> list[tuple[ca.SX, ca.SX]]:
        L = self.step_length
        if k == 0:
            return [(ca.SX(-L), ca.SX(0.0)), (ca.SX(0.0), ca.SX(0.0))]
        if k == len(self.knots) - 1:
            return [(ca.SX(L), ca.SX(0.0)), (ca.SX(0.0), ca.SX(0.0))]
        i = self.offset + 4 * (k - 1)
        return [(p[i], p[i + 1]), (p[i + 2], p[i + 3])]

    def step_path(self, tau: ca.SX, p: ca.SX) -> ca.SX:
        """The swing sole's x and z at a step time, as CasADi expressions (at rest before lift-off).

        Args:
            tau: The step time (s), symbolic (``casadi.SX``).
            p: The optimiser's whole vector (``casadi.SX``: this spline's parameters from
                :attr:`offset`).

        Returns:
            ``(x, z)`` (m), shape (2,): x relative to the stance sole, z above the ground.
        """
        out = ca.vertcat(-self.step_length, 0.0)
        for k in range(len(self.knots) - 2, -1, -1):
            t0, t1 = self.knots[k], self.knots[k + 1]
            s = (tau - t0) / (t1 - t0)
            a, b = self._knot(p, k), self._knot(p, k + 1)
            piece = ca.vertcat(_hermite(s, t1 - t0, a[0], b[0]), _hermite(s, t1 - t0, a[1], b[1]))
            out = ca.if_else(tau < t1, piece, out) if k < len(self.knots) - 2 else piece
        return ca.if_else(tau >= self.knots[0] - EPS, out, ca.vertcat(-self.step_length, 0.0))

    def path(self, t: ca.SX, p: ca.SX) -> ca.SX:
        """The swing sole's x and z relative to the stance sole at a cycle time (both steps).

        Args:
            t: The cycle time (s), symbolic (``casadi.SX``), in [0, 2 T_step).
            p: The optimiser's whole vector (``casadi.SX``).

        Returns:
            ``(x, z)`` (m), shape (2,), as :meth:`step_path` within the current step.
        """
        T = self.step_time
        return ca.if_else(t < T, self.step_path(t, p), self.step_path(t - T, p))

    def basis(self, ts: np.ndarray, n_params: int) -> tuple[np.ndarray, np.ndarray]:
        """The swing as an affine map of the optimiser's vector at given times (numpy, closed form).

        As :meth:`path` builds it.

        Args:
            ts: Cycle times (s), N of them.
            n_params: The length of the optimiser's whole vector (B's columns; zeros outside this
                spline's parameters).

        Returns:
            ``(B, c)``, ``B p + c`` = at each time (x, z, x', z', x'', z'') of the swing sole (m, m/s,
                m/s^2), stacked: B of shape (6 N, ``n_params``), c of shape (6 N,).
        """
        ts = np.asarray(ts, dtype=float).ravel()
        kn, L, T = np.array(self.knots), self.step_length, self.step_time
        K = len(kn) - 1
        tau = np.where(ts < T, ts, ts - T)
        moving = tau >= kn[0] - EPS
        k = np.clip(np.searchsorted(kn, tau, side="right") - 1, 0, K - 1)
        h = kn[k + 1] - kn[k]
        u = (tau - kn[k]) / h
        H = hermite(u, h)
        n = len(ts)
        B = np.zeros((n, 3, 2, n_params))
        c = np.zeros((n, 3, 2))
        ends = np.array([-L, L])  # x at lift-off and at touch-down (z = 0, slopes 0 at both)
        for end, w_val, w_slope in ((0, 0, 1), (1, 2, 3)):  # the piece's start and end knot
            kk = k + end
            fixed = (kk == 0) | (kk == K)
            col = self.offset + 4 * (kk - 1)
            for a in range(2):
                for d in range(3):
                    rows = np.flatnonzero(moving & ~fixed)
                    B[rows, d, a, col[rows] + 2 * a] += H[d, w_val, rows]
                    B[rows, d, a, col[rows] + 2 * a + 1] += H[d, w_slope, rows]
                    if a == 0:
                        rows = np.flatnonzero(moving & fixed)
                        c[rows, d, 0] += H[d, w_val, rows] * ends[np.minimum(kk[rows], 1)]
        c[~moving, 0, 0] = -L  # at rest before lift-off
        return B.reshape(6 * n, n_params), c.reshape(6 * n)

    def fit(self, gait: GaitParameters) -> np.ndarray:
        """Parameters taking the gait's swing splines' values and slopes at the interior knots.

        Args:
            gait: The gait whose swing splines ``x_f`` and ``z_f`` (Eqs. 1-2) are taken.

        Returns:
            This spline's parameters, shape (:attr:`n_params`,) (to follow the torso's).
        """
        sp = gait.splines()
        p = []
        for t in self.knots[1:-1]:
            for name in ("x_f", "z_f"):
                s = sp[name]
                p += [float(s(np.array([t]))[0]), float(s(np.array([t]), 1)[0])]
        return np.array(p)


def swing_spline(gait: GaitParameters, interior: int, offset: int) -> SwingSpline:
    """The free swing's spline of a gait.

    ``interior`` knots spread evenly over the swing, the one nearest the apex time t3 moved onto
    it, between lift-off t2 and touch-down T_step.

    Args:
        gait: The gait (its t2, t3, step time and step length).
        interior: The interior knots (``[optimise] swing_knots``, >= 1).
        offset: Where its parameters start in the optimiser's vector (after the torso's).

    Returns:
        The :class:`SwingSpline`.
    """
    mids = list(np.linspace(gait.t2, gait.step_time, interior + 2)[1:-1])
    mids = [float(m) for m in mids]
    mids[int(np.argmin(np.abs(np.array(mids) - gait.t3)))] = gait.t3
    return SwingSpline(tuple([gait.t2, *sorted(mids), gait.step_time]), gait.step_length, gait.step_time, offset)
