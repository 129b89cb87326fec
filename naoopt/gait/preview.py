"""ZMP preview control on the cart-table model (Kajita et al. 2003), pure numpy/scipy.

The sampled cart-table model, Kajita's LQ preview controller (Katayama et al. 1985's servo with
integral action) and its runs; the equations are on the documentation's Preview control page.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.linalg import solve_discrete_are

from ..errors import InputError

G = 9.81  # m/s^2, as the dynamics


def _positive(name: str, value: object, strict: bool = True) -> float:
    ok = isinstance(value, int | float) and not isinstance(value, bool) and np.isfinite(value)
    if not ok or value < 0 or (strict and value == 0):  # type: ignore[operator]
        raise InputError(name, "a finite number " + ("> 0" if strict else ">= 0"), repr(value))
    return float(value)  # type: ignore[arg-type]


def cart_table(dt: float, z_c: float, g: float = G) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The cart-table model sampled with the jerk held over each interval (exact discretisation).

    A point mass at the constant height ``z_c`` whose ZMP is ``p = x - z_c / g x''`` (Kajita
    2003), per horizontal axis: with the state ``X = (x, x', x'')`` and the jerk ``u``,
    ``X(k+1) = A X(k) + B u(k)``, ``p(k) = C X(k)``.

    Args:
        dt: Sampling time (s).
        z_c: The cart's (CoM) height (m).
        g: Gravity (m/s^2).

    Returns:
        The matrices (A, B, C): ``A = [[1, dt, dt^2/2], [0, 1, dt], [0, 0, 1]]``,
            ``B = (dt^3/6, dt^2/2, dt)``, ``C = (1, 0, -z_c/g)``.
    """
    A = np.array([[1.0, dt, dt**2 / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([dt**3 / 6, dt**2 / 2, dt])
    C = np.array([1.0, 0.0, -z_c / g])
    return A, B, C


@dataclass(frozen=True)
class PreviewRun:
    """A simulated run of the controlled cart-table, over K samples and d axes.

    Attributes:
        dt: Sampling time (s).
        x: (K+1, 3, d): the states (position m, velocity m/s, acceleration m/s^2) at the samples
            0..K.
        u: (K, d): the jerk (m/s^3) held over each interval.
        zmp: (K, d): the cart-table ZMP ``C x`` (m) at the samples 0..K-1.
        ref: (K, d): the ZMP reference there (m).
    """

    dt: float
    x: np.ndarray = field(repr=False)
    u: np.ndarray = field(repr=False)
    zmp: np.ndarray = field(repr=False)
    ref: np.ndarray = field(repr=False)


@dataclass(frozen=True)
class PreviewController:
    """Kajita's LQ preview controller of the cart-table model.

    The LQ servo with integral action of Katayama et al. (1985) on the augmented system (e, dX),
    minimising ``sum Q e(i)^2 + R du(i)^2`` (``e = p - p_ref``, ``du`` the input's increment), with
    the reference previewed ``N`` samples ahead:
    ``u(k) = -G_i sum_{i<=k} e(i) - G_x X(k) - sum_{j=1..N} G_d(j) p_ref(k + j)``. The axes are
    independent and share the gains.

    Attributes:
        dt: Sampling time (s).
        z_c: The cart's (CoM) height (m).
        horizon: Preview time (s): ``round(horizon / dt)`` future reference samples.
        Q: Weight of the squared ZMP error (1/m^2 relative to R).
        R: Weight of the squared jerk increment.
        g: Gravity (m/s^2).

    Raises:
        InputError: A value that is not a finite number > 0, or a horizon shorter than ``dt``.
    """

    dt: float = 0.01
    z_c: float = 0.26
    horizon: float = 1.6
    Q: float = 1.0
    R: float = 1e-6
    g: float = G

    def __post_init__(self) -> None:
        for name in ("dt", "z_c", "horizon", "Q", "R", "g"):
            _positive(name, getattr(self, name))
        if self.horizon < self.dt:
            raise InputError("horizon", f"at least one sample (dt = {self.dt} s)", repr(self.horizon))

    @property
    def n_preview(self) -> int:
        """N, the number of previewed reference samples."""
        return int(round(self.horizon / self.dt))

    @cached_property
    def system(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C) of the sampled cart-table."""
        return cart_table(self.dt, self.z_c, self.g)

    @cached_property
    def gains(self) -> tuple[float, np.ndarray, np.ndarray]:
        """(G_i, G_x (3), G_d (N)) from the discrete algebraic Riccati equation of the augmented
        system (:func:`scipy.linalg.solve_discrete_are`)."""
        A, B, C = self.system
        At = np.zeros((4, 4))
        At[0, 0], At[0, 1:], At[1:, 1:] = 1.0, C @ A, A
        Bt = np.concatenate([[C @ B], B])[:, None]
        It = np.array([1.0, 0.0, 0.0, 0.0])
        Qt = np.diag([self.Q, 0.0, 0.0, 0.0])
        P = solve_discrete_are(At, Bt, Qt, np.array([[self.R]]))
        s = float(self.R + Bt[:, 0] @ P @ Bt[:, 0])
        K = (Bt.T @ P @ At).ravel() / s  # the state feedback on (e, dX): K[0] = G_i, K[1:] = G_x
        Ac = At - Bt @ K[None, :]
        Gd = np.empty(self.n_preview)
        X = -Ac.T @ P @ It
        Gd[0] = -K[0]
        for j in range(1, self.n_preview):
            Gd[j] = float(Bt[:, 0] @ X) / s
            X = Ac.T @ X
        return float(K[0]), K[1:], Gd

    def feedforward(self, ref: np.ndarray, steps: int) -> np.ndarray:
        """The preview term of the control law, ``sum_j G_d(j) p_ref(k + j)``, for k = 0..steps-1.

        Args:
            ref: The ZMP reference (m), shape (at least steps + N, d).
            steps: The number of samples k.

        Returns:
            The preview terms (m/s^3), shape (steps, d).

        Raises:
            InputError: ``ref`` holds fewer than ``steps + N`` samples.
        """
        Gd = self.gains[2]
        N = self.n_preview
        if len(ref) < steps + N:
            raise InputError("ref", f"at least steps + N = {steps + N} reference samples", len(ref))
        win = np.lib.stride_tricks.sliding_window_view(ref[1 : steps + N], N, axis=0)  # (steps, d, N)
        return win @ Gd

    def run(
        self,
        ref: np.ndarray,
        steps: int | None = None,
        x0: np.ndarray | None = None,
        integral0: np.ndarray | None = None,
    ) -> tuple[PreviewRun, np.ndarray]:
        """Simulate the controlled cart-table along ``ref`` ((K + N, d) or (K + N,), m).

        Args:
            ref: The ZMP reference at the samples (m), previewed N samples beyond the last step.
            steps: K (default: all that the reference allows).
            x0: Initial state (3, d) (default: at rest at the first reference point).
            integral0: The integral of the ZMP error before sample 0 (d, m) (default 0).

        Returns:
            The run, and the integral of the ZMP error after it (d, m: to continue a run).

        Raises:
            InputError: ``ref`` is shorter than ``steps + N`` samples.
        """
        ref = np.asarray(ref, dtype=float)
        one = ref.ndim == 1
        ref = ref[:, None] if one else ref
        K = len(ref) - self.n_preview if steps is None else steps
        A, B, C = self.system
        Gi, Gx, _ = self.gains
        ff = self.feedforward(ref, K)
        d = ref.shape[1]
        x = np.zeros((K + 1, 3, d))
        x[0] = np.vstack([ref[0], np.zeros(d), np.zeros(d)]) if x0 is None else np.asarray(x0, float).reshape(3, d)
        esum = np.zeros(d) if integral0 is None else np.asarray(integral0, dtype=float).reshape(d)
        u = np.empty((K, d))
        zmp = np.empty((K, d))
        for k in range(K):
            zmp[k] = C @ x[k]
            esum = esum + zmp[k] - ref[k]
            u[k] = -Gi * esum - Gx @ x[k] - ff[k]
            x[k + 1] = A @ x[k] + np.outer(B, u[k])
        run = PreviewRun(self.dt, x, u, zmp, ref[:K].copy())
        return run, esum

    def periodic(
        self, ref_cycle: np.ndarray, advance: np.ndarray, tol: float = 1e-10, max_cycles: int = 200
    ) -> tuple[PreviewRun, int]:
        """The periodic part of the run along a reference that repeats every cycle advanced by
        ``advance`` (``ref(k + n) = ref(k) + advance``): the run is repeated cycle after cycle,
        from rest at the reference's first point, until the state at a cycle's start (less the
        advance) and the error integral change by less than ``tol``; then one more cycle is
        returned, its samples 0..n (the last being the next cycle's first).

        Args:
            ref_cycle: (n, d) reference over one cycle (m).
            advance: (d,) what a cycle adds to the reference (m).
            tol: The change (m) below which the run is periodic.
            max_cycles: At most this many cycles are run.

        Returns:
            The run of that cycle (``x`` (n + 1, 3, d)), and the number of cycles run before it.

        Raises:
            InputError: The run is not periodic within ``max_cycles`` cycles.
        """
        ref_cycle = np.asarray(ref_cycle, dtype=float)
        advance = np.asarray(advance, dtype=float)
        n, d = ref_cycle.shape
        reps = -(-(n + self.n_preview) // n) + 1
        window = np.concatenate([ref_cycle + c * advance for c in range(reps)])[: n + self.n_preview]
        x = np.vstack([ref_cycle[0], np.zeros(d), np.zeros(d)])
        esum = np.zeros(d)
        shift = np.vstack([advance, np.zeros(d), np.zeros(d)])
        for cycle in range(max_cycles):
            run, esum_next = self.run(window, n, x, esum)
            x_next = run.x[-1]
            change = max(np.max(np.abs(x_next - shift - x)), np.max(np.abs(esum_next - esum)))
            x, esum = x_next - shift, esum_next
            if change < tol:
                return self.run(window, n, x, esum)[0], cycle + 1
        raise InputError("preview", f"a periodic run within {max_cycles} cycles (tol {tol} m)", f"change {change:.3g}")


def cubic_between(run: PreviewRun, t: np.ndarray, order: int = 0) -> np.ndarray:
    """The cart's motion between the samples of a run, exact (the jerk is constant between samples).

    Args:
        run: The run.
        t: The times (s), from the run's first sample, within its samples.
        order: 0 for the position (m), 1 the velocity (m/s), 2 the acceleration (m/s^2).

    Returns:
        The cart's position, velocity or acceleration, shape (len(t), d).
    """
    t = np.asarray(t, dtype=float)
    K = len(run.u)
    k = np.clip(np.floor(t / run.dt + 1e-9).astype(int), 0, K - 1)
    s = (t - k * run.dt)[:, None]
    x, v, a, j = run.x[k, 0], run.x[k, 1], run.x[k, 2], run.u[k]
    if order == 0:
        return x + v * s + a * s**2 / 2 + j * s**3 / 6
    if order == 1:
        return v + a * s + j * s**2 / 2
    return a + j * s
