"""The optimiser's torso: a cubic Hermite spline of the hip midpoint over one step, mirrored into
the next; each sample sees it through :func:`naoopt.gait.local_quadratic` (position, velocity, acceleration).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from ..gait import GaitParameters, Problem
from .settings import Settings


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
        is affine in p (the mirrored last knot adds the step length)."""
        f = _basis_function(self)
        ts = np.asarray(ts, dtype=float).ravel()
        J, c = f.map(len(ts))(ts[None, :], np.zeros((self.n_params, 1)))
        J = np.array(J).T.reshape(len(ts), self.n_params, 9).transpose(0, 2, 1)
        return J.reshape(9 * len(ts), self.n_params), np.array(c).T.ravel()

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


@cache
def _basis_function(spline: TorsoSpline) -> ca.Function:
    """(t, p) -> (vec dE/dp, E), E = (hips, hips', hips''): built once per spline."""
    p, t = ca.SX.sym("p", spline.n_params), ca.SX.sym("t")
    h = spline.hips(t, p)
    hd = ca.jacobian(h, t)
    e = ca.vertcat(h, hd, ca.jacobian(hd, t))
    return ca.Function("B", [t, p], [ca.vec(ca.jacobian(e, p)), e])


def torso_spline(problem: Problem, settings: Settings) -> TorsoSpline:
    """Knots at the gait's breakpoints 0, t2, t3, T_step, with ``interior_knots`` in all."""
    g = problem.gait
    base = [0.0, g.t2, g.t3, g.step_time]
    extra = max(0, settings.interior_knots - 2)
    mids = list(np.linspace(g.t3, g.step_time, extra + 2)[1:-1])
    return TorsoSpline(tuple(sorted(base + mids)), g.step_length, g.step_time)
