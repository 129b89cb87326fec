"""Piecewise cubic polynomials: the paper's published splines (Eqs. 1-5) and splines solved from
position constraints (Eqs. A.1-A.2) with C2 continuity.

A piece is ``a t^3 + b t^2 + c t + d`` in the absolute time ``t`` of its interval, as the paper
prints them. At a breakpoint the piece that starts there is used (right-continuous).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class Piece:
    """A cubic ``a t^3 + b t^2 + c t + d`` on ``[start, end)``, in the absolute time t (s).

    Attributes:
        start: Start of the interval (s).
        end: End of the interval (s).
        coeffs: (a, b, c, d).
    """

    start: float
    end: float
    coeffs: tuple[float, float, float, float]

    def value(self, t: object, order: int = 0) -> object:
        """The piece's value or derivative.

        Args:
            t: Time (s): numbers, an array or a CasADi expression.
            order: The derivative's order (0: the value); 4 and above give 0.

        Returns:
            The ``order``-th derivative at ``t``, of the type of ``t``.
        """
        a, b, c, d = self.coeffs
        if order == 0:
            return ((a * t + b) * t + c) * t + d
        if order == 1:
            return (3 * a * t + 2 * b) * t + c
        if order == 2:
            return 6 * a * t + 2 * b
        if order == 3:
            return 6 * a + 0 * t
        return 0 * t


@dataclass(frozen=True)
class Spline:
    """A piecewise cubic: consecutive pieces covering ``[pieces[0].start, pieces[-1].end)``.

    At a knot the piece starting there is used (right-continuous).

    Attributes:
        pieces: The pieces, each starting where the previous ends (to 1e-12 s).

    Raises:
        InputError: The pieces are not consecutive.
    """

    pieces: tuple[Piece, ...]

    def __post_init__(self) -> None:
        for p, q in zip(self.pieces, self.pieces[1:]):
            if abs(p.end - q.start) > 1e-12:
                raise InputError("pieces", "consecutive intervals", f"{p.end} then {q.start}")

    @property
    def knots(self) -> tuple[float, ...]:
        """Start of every piece, then the end of the last (s)."""
        return tuple(p.start for p in self.pieces) + (self.pieces[-1].end,)

    def sx(self, t: ca.SX, order: int = 0) -> ca.SX:
        """Symbolic evaluation (nested ``if_else`` on ``t``), differentiable by CasADi.

        Args:
            t: Time (s), symbolic.
            order: The derivative's order (0: the value).

        Returns:
            The ``order``-th derivative at ``t`` (SX); before the first knot the first piece, after
                the last the last piece.
        """
        out = self.pieces[-1].value(t, order)
        for p in reversed(self.pieces[:-1]):
            out = ca.if_else(t < p.end - 1e-12, p.value(t, order), out)  # rounding below a knot: the next piece
        return out

    def __call__(self, t: object, order: int = 0) -> np.ndarray:
        """Numeric evaluation at the times ``t`` (s)."""
        t = np.asarray(t, dtype=float)
        idx = np.clip(np.searchsorted(self.knots[1:-1], t, side="right"), 0, len(self.pieces) - 1)
        out = np.empty_like(t)
        for i, p in enumerate(self.pieces):
            sel = idx == i
            out[sel] = p.value(t[sel], order)
        return out

    def jumps(self) -> list[dict[str, float]]:
        """The value, slope and curvature jumps where consecutive pieces meet.

        Returns:
            One row per interior knot: ``t`` (s), and the right minus the left limit of the
                ``value``, the ``slope`` and the ``curvature``.
        """
        rows = []
        for p, q in zip(self.pieces, self.pieces[1:]):
            t = q.start
            rows.append(
                {
                    "t": t,
                    **{k: float(q.value(t, o) - p.value(t, o)) for o, k in enumerate(("value", "slope", "curvature"))},
                }
            )
        return rows


def _basis(t: float, order: int) -> np.ndarray:
    """Row of the derivative ``order`` of (t^3, t^2, t, 1)."""
    return np.array([[t**3, t**2, t, 1.0], [3 * t**2, 2 * t, 1.0, 0.0], [6 * t, 2.0, 0.0, 0.0]][order])


def _value_rows(knots: tuple[float, ...], values: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray, int]:
    """The 4n x 4n system with its first 2n rows set: each piece meets the values at its two ends."""
    n = len(knots) - 1
    A, rhs = np.zeros((4 * n, 4 * n)), np.zeros(4 * n)
    for i in range(n):
        for k, (t, v) in enumerate(((knots[i], values[i]), (knots[i + 1], values[i + 1]))):
            A[2 * i + k, 4 * i : 4 * i + 4], rhs[2 * i + k] = _basis(t, 0), v
    return A, rhs, 2 * n


def clamped(knots: tuple[float, ...], values: tuple[float, ...], v_start: float, v_end: float) -> Spline:
    """The C2 cubic spline through values at knots with the end slopes given (Eqs. A.1-A.2).

    Conditions: each piece meets the values at its two ends (2 n), slope and curvature are
    continuous at the interior knots (2 (n - 1)), and the two end slopes: 4 n in all.

    Args:
        knots: Increasing times (s), n + 1 of them.
        values: The values at the knots, n + 1.
        v_start: The slope at the first knot.
        v_end: The slope at the last knot.

    Returns:
        The spline of n pieces.

    Raises:
        InputError: Fewer than two knots, times not increasing, or not one value per knot.
    """
    n = len(knots) - 1
    if n < 1 or len(values) != n + 1 or any(b <= a for a, b in zip(knots, knots[1:])):
        raise InputError("knots", "increasing times, one value each", f"{knots}, {values}")
    A, rhs, r = _value_rows(knots, values)
    for i in range(n - 1):
        for order in (1, 2):
            A[r, 4 * i : 4 * i + 4] = _basis(knots[i + 1], order)
            A[r, 4 * i + 4 : 4 * i + 8] = -_basis(knots[i + 1], order)
            r += 1
    A[r, 0:4], rhs[r] = _basis(knots[0], 1), v_start
    A[r + 1, 4 * n - 4 :], rhs[r + 1] = _basis(knots[-1], 1), v_end
    x = np.linalg.solve(A, rhs)
    return Spline(tuple(Piece(knots[i], knots[i + 1], tuple(x[4 * i : 4 * i + 4])) for i in range(n)))


def periodic(knots: tuple[float, ...], values: tuple[float, ...]) -> Spline:
    """The periodic C2 cubic spline through values at knots.

    Conditions: the values (2 n), slope and curvature continuous at the interior knots and
    across the period (2 n).

    Args:
        knots: Increasing times (s), n + 1 of them (n >= 2), the last one period after the first.
        values: The values at the knots, n + 1, the first equal to the last.

    Returns:
        The spline of n pieces.

    Raises:
        InputError: Fewer than three knots, or the first and last values differ.
    """
    n = len(knots) - 1
    if n < 2 or abs(values[0] - values[-1]) > 1e-12:
        raise InputError("values", "a closed sequence (first value = last value)", f"{values}")
    A, rhs, r = _value_rows(knots, values)
    for i in range(n):
        j = (i + 1) % n
        for order in (1, 2):
            A[r, 4 * i : 4 * i + 4] = _basis(knots[i + 1], order)
            A[r, 4 * j : 4 * j + 4] -= _basis(knots[0] if j == 0 else knots[i + 1], order)
            r += 1
    x = np.linalg.solve(A, rhs)
    return Spline(tuple(Piece(knots[i], knots[i + 1], tuple(x[4 * i : 4 * i + 4])) for i in range(n)))


def constant(start: float, end: float, value: float) -> Piece:
    """A resting piece.

    Args:
        start: Start of the interval (s).
        end: End of the interval (s).
        value: The constant value.

    Returns:
        The piece ``0 t^3 + 0 t^2 + 0 t + value``.
    """
    return Piece(start, end, (0.0, 0.0, 0.0, value))


#: The paper's printed coefficients (a, b, c, d) per piece, on the breakpoints of the reading
#: notes: t1 = 0, t2 = 0.1, t3 = 0.25, t4 = 0.5 = T_step, T_cycle = 1 s. Lengths in metres.
PUBLISHED = {
    "x_f": ((0.1, 0.25, (-1.2848, 1.4202, -0.1938, -0.0435)), (0.25, 0.5, (-1.5144, 1.5855, -0.2334, -0.0404))),
    "z_f": ((0.1, 0.25, (-19.724, 10.2116, -1.2359, 0.0412)), (0.25, 0.5, (8.1169, -9.8338, 3.575, -0.3437))),
    "x_t": ((0.0, 0.1, (1.4687, -0.1762, 0.0554, -0.0228)), (0.1, 0.5, (-0.3672, 0.3745, 0.0003, -0.0209))),
    "y_t": (
        (0.0, 0.25, (1.3782, -0.0292, -0.239, 0.0)),
        (0.25, 0.5, (-1.2079, 1.8328, -0.6859, 0.0358)),
        (0.5, 0.75, (-1.3768, 2.0862, -0.8126, 0.0569)),
        (0.75, 1.0, (1.2066, -3.6491, 3.4353, -0.9928)),
    ),
    "z_t": ((0.0, 0.25, (-0.8413, 0.2436, 0.0317, 0.2)), (0.25, 0.5, (0.7766, -0.9214, 0.3113, 0.1776))),
}


def published(name: str) -> Spline:
    """One of the paper's splines, Eqs. 1-5, exactly as printed.

    Args:
        name: ``"x_f"``, ``"z_f"`` (the swing only, t2..t4), ``"x_t"``, ``"z_t"`` (one step) or
            ``"y_t"`` (the whole cycle).

    Returns:
        The spline (m), on the breakpoints of the reading notes.
    """
    return Spline(tuple(Piece(a, b, c) for a, b, c in PUBLISHED[name]))
