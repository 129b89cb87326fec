"""Support polygons: the sole rectangle of a problem file, the active polygon of a gait sample,
and the signed distance of a point (the ZMP) inside it.

Soles are flat and the feet do not turn, so a polygon is the stance sole's rectangle in single
support and the convex hull of both soles in double support, in the stance sole's frame. Both
the analysis (margins) and the optimiser (linear ZMP constraints A zmp <= b) take it from here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SupportPolygon:
    """The sole's rectangle around the ankle, for the left foot; the right foot mirrors y.

    The ``[support_polygon]`` table of a problem file; the defaults are NAO's sole.

    Attributes:
        x: (back, front) edges (m) along the sole frame's x (forward), around the ankle.
        y: (right, left) edges (m) along the sole frame's y (left), for the left foot.
    """

    x: tuple[float, float] = (-0.047, 0.110)
    y: tuple[float, float] = (-0.038, 0.050)

    def corners(self, foot: str) -> list[tuple[float, float]]:
        """The corners of one foot's rectangle.

        Args:
            foot: ``"left"``, or ``"right"`` (y mirrored); any other value is taken as the left.

        Returns:
            The four corners (x, y) (m) in that foot's sole frame, counter-clockwise.
        """
        (x0, x1), (y0, y1) = self.x, self.y
        if foot == "right":
            y0, y1 = -y1, -y0
        return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    """z of the cross product of two 2D vectors."""
    return float(a[0] * b[1] - a[1] * b[0])


def convex_hull(points: list[tuple[float, float]]) -> np.ndarray:
    """The convex hull of 2D points (Andrew's monotone chain).

    Args:
        points: The points (x, y); duplicates are dropped.

    Returns:
        The hull's vertices, shape (k, 2), counter-clockwise, without collinear points.
    """
    pts = sorted(set(points))

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2 and _cross(np.subtract(out[-1], out[-2]), np.subtract(p, out[-2])) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def margin(point: np.ndarray, polygon: np.ndarray) -> float:
    """The signed distance of a point (the ZMP) inside a convex polygon.

    Args:
        point: The point (x, y) (m), shape (2,).
        polygon: A convex polygon's vertices (m), shape (k, 2), counter-clockwise.

    Returns:
        The distance (m) to the nearest edge line, positive inside; outside, minus the largest
            excursion beyond an edge line.
    """
    d = []
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0)):
        e = b - a
        d.append(float(_cross(e, point - a) / np.linalg.norm(e)))
    return min(d)


def support_polygon(
    poly: SupportPolygon, stance: int, double: bool, l_sole: np.ndarray, r_sole: np.ndarray
) -> np.ndarray:
    """The active support polygon of a gait sample, in the stance sole's frame.

    The stance sole's rectangle in single support, the convex hull of both soles in double support
    (soles flat, no turning).

    Args:
        poly: The sole rectangle.
        stance: 0 (the right sole stands, step 0) or 1 (the left, step 1).
        double: Whether both soles are on the ground.
        l_sole: The left sole's position (m), shape (3,) (only x and y are read).
        r_sole: The right sole's position (m), shape (3,), in the same frame.

    Returns:
        The polygon's vertices (m), shape (k, 2), counter-clockwise.
    """
    feet = [("right", r_sole), ("left", l_sole)]
    stance_foot, stance_pos = feet[stance]
    pts = list(poly.corners(stance_foot))
    if double:
        other, pos = feet[1 - stance]
        dx, dy = (pos - stance_pos)[:2]
        pts += [(x + dx, y + dy) for x, y in poly.corners(other)]
    return convex_hull(pts)


def halfplanes(polygon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The half-planes of a convex polygon: the linear ZMP constraints ``A p <= b``.

    Args:
        polygon: A convex polygon's vertices (m), shape (k, 2), counter-clockwise.

    Returns:
        The rows (A, b): A, shape (k, 2), the edges' unit outward normals; b (m), shape (k,);
            ``A p <= b`` exactly inside, and ``b - A p`` is each edge's signed distance (m).
    """
    edges = np.roll(polygon, -1, axis=0) - polygon
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1) / np.linalg.norm(edges, axis=1)[:, None]
    return normals, np.sum(normals * polygon, axis=1)
