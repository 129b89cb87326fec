"""The optimiser's torso: a cubic Hermite spline of the hip midpoint over one step, mirrored into
the next; each sample sees it through :func:`naoopt.gait.local_quadratic` (position, velocity, acceleration).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...gait import GaitParameters, Problem
from .settings import Settings


def hermite(u: np.ndarray, h: np.ndarray) -> np.ndarray:
    """The cubic Hermite basis on pieces of length ``h`` at the fractions ``u``: (derivative 0-2,
    basis, time), the bases weighting the start value, start slope, end value and end slope, the
    derivatives with respect to time (the slopes' bases carry the factor h)."""
    return np.stack(
        [
            [2 * u**3 - 3 * u**2 + 1, h * (u**3 - 2 * u**2 + u), -2 * u**3 + 3 * u**2, h * (u**3 - u**2)],
            [(6 * u**2 - 6 * u) / h, 3 * u**2 - 4 * u + 1, (-6 * u**2 + 6 * u) / h, 3 * u**2 - 2 * u],
            [(12 * u - 6) / h**2, (6 * u - 4) / h, (-12 * u + 6) / h**2, (6 * u - 2) / h],
        ]
    )


@dataclass(frozen=True)
class TorsoSpline:
    """Cubic Hermite torso over one step, mirrored into the next (see the module docstring).

    Parameters ``p``: for knots 0..K-1 (the last knot is the first mirrored) and axes x, y, z, a
    value (m) and a slope (m/s): ``p[6 k + 2 a]`` and ``p[6 k + 2 a + 1]``.
    """

    knots: tuple[float, ...]
    step_length: float
    step_time: float

    @property
    def n_params(self) -> int:
        """Number of parameters."""
        return 6 * (len(self.knots) - 1)

    def _knot(self, p: ca.SX, k: int) -> list[tuple[ca.SX, ca.SX]]:
        K = len(self.knots) - 1
        if k < K:
            return [(p[6 * k + 2 * a], p[6 * k + 2 * a + 1]) for a in range(3)]
        (x, vx), (y, vy), (z, vz) = self._knot(p, 0)
        return [(x + self.step_length, vx), (-y, -vy), (z, vz)]

    def step0(self, tau: ca.SX, p: ca.SX) -> ca.SX:
        """The hip midpoint in step 0's frame (the right sole at the origin) at step time ``tau``."""
        out = None
        for k in range(len(self.knots) - 2, -1, -1):
            t0, t1 = self.knots[k], self.knots[k + 1]
            h, s = t1 - t0, (tau - t0) / (t1 - t0)
            h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
            a, b = self._knot(p, k), self._knot(p, k + 1)
            piece = ca.vertcat(
                *[h00 * a[i][0] + h10 * h * a[i][1] + h01 * b[i][0] + h11 * h * b[i][1] for i in range(3)]
            )
            out = piece if out is None else ca.if_else(tau < t1, piece, out)
        return out

    def hips(self, t: ca.SX, p: ca.SX) -> ca.SX:
        """The hip midpoint in the world at cycle time ``t`` (step 1 mirrored from step 0)."""
        T = self.step_time
        first = self.step0(t, p)
        second = self.step0(t - T, p)
        mirrored = ca.vertcat(second[0] + self.step_length, -second[1], second[2])
        return ca.if_else(t < T, first, mirrored)

    def basis(self, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, c) with B p + c = (hips, hips', hips'') at each time of ``ts``, stacked (9 N): the torso
        is affine in p (the mirrored last knot adds the step length). Closed form (numpy): the
        Hermite basis polynomials and their derivatives, as :meth:`hips` builds them."""
        ts = np.asarray(ts, dtype=float).ravel()
        K, T, L = len(self.knots) - 1, self.step_time, self.step_length
        kn = np.array(self.knots)
        second = ts >= T
        tau = np.where(second, ts - T, ts)
        k = np.clip(np.searchsorted(kn, tau, side="right") - 1, 0, K - 1)  # the piece (as if_else picks it)
        h = kn[k + 1] - kn[k]
        u = (tau - kn[k]) / h
        H = hermite(u, h)
        n = len(ts)
        B = np.zeros((n, 3, 3, self.n_params))  # time, derivative, axis, parameter
        c = np.zeros((n, 3, 3))
        i = np.arange(n)
        last = k + 1 == K
        mirror = np.array([1.0, -1.0, 1.0])  # the last knot is the first mirrored: x + L, -y, z
        for a in range(3):
            for d in range(3):
                B[i, d, a, 6 * k + 2 * a] += H[d, 0]
                B[i, d, a, 6 * k + 2 * a + 1] += H[d, 1]
                j = np.where(last, 0, 6 * (k + 1))
                sgn = np.where(last, mirror[a], 1.0)
                B[i, d, a, j + 2 * a] += sgn * H[d, 2]
                B[i, d, a, j + 2 * a + 1] += sgn * H[d, 3]
                if a == 0:
                    c[:, d, 0] += np.where(last, L * H[d, 2], 0.0)
        # the second step: x advanced by L, y negated
        flip = np.where(second, -1.0, 1.0)
        B[:, :, 1] *= flip[:, None, None]
        c[:, :, 1] *= flip[:, None]
        c[:, 0, 0] += np.where(second, L, 0.0)
        return B.reshape(9 * n, self.n_params), c.reshape(9 * n)

    def fit(self, gait: GaitParameters) -> np.ndarray:
        """Parameters reproducing the gait's torso splines at the knots (their values, and the
        mean of the left and right slopes: where the paper's pieces kink, the Hermite cannot)."""
        sp = gait.splines()
        p = []
        for t in self.knots[:-1]:
            for name in ("x_t", "y_t", "z_t"):
                s = sp[name]
                before = t - 1e-9 if t > 0 else s.knots[-1] - 1e-9  # at 0: the end of the previous step
                slope = 0.5 * (s(np.array([t]), 1)[0] + s(np.array([before]), 1)[0])
                p += [float(s(np.array([t]))[0]), float(slope)]
        return np.array(p)

    def fit_samples(self, t: np.ndarray, hips: np.ndarray) -> np.ndarray:
        """Parameters of the least-squares fit (over the positions, m) to hip midpoints ``hips``
        ((n, 3), world) sampled at the cycle times ``t``: the mirrored second step fits the
        samples of both steps at once."""
        B, c = self.basis(np.asarray(t, dtype=float))
        rows = np.concatenate([9 * i + np.arange(3) for i in range(len(t))])
        target = np.asarray(hips, dtype=float).ravel() - c[rows]
        return np.linalg.lstsq(B[rows], target, rcond=None)[0]


def torso_spline(problem: Problem, settings: Settings) -> TorsoSpline:
    """Knots at the gait's breakpoints 0, t2, t3, T_step, with ``interior_knots`` in all."""
    g = problem.gait
    base = [0.0, g.t2, g.t3, g.step_time]
    extra = max(0, settings.interior_knots - 2)
    mids = list(np.linspace(g.t3, g.step_time, extra + 2)[1:-1])
    return TorsoSpline(tuple(sorted(base + mids)), g.step_length, g.step_time)
