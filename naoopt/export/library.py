"""A gait library: the joint angles of a sweep's optimised gaits, interpolated in (step length, step
time, phase).

:func:`load_library` reads a sweep's solved gaits into a :class:`GaitLibrary`, periodic cubic in
phase and blended over the step lengths and times; :func:`accuracy` measures it against gaits
optimised exactly between them.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..models import JOINT_NAMES
from ..results.report import failure

AXES = ("gait.step_length", "gait.step_time")


@dataclass(frozen=True)
class Gait:
    """One optimised gait: its step length and time, and its joint angles over one cycle.

    Attributes:
        name: The gait's name: its results folder's name (a sweep point's name).
        step_length: Step length (m).
        step_time: Step time (s); a cycle (two steps) is twice as long.
        t: Sample times (n, s), uniform over one cycle from 0.
        q: Joint angles at ``t`` (n x 12, rad, NAOqi joint order).
        folder: The results folder it was read from ("" if none).
        failure: Why its optimisation failed, where it was read with ``force``; None otherwise.
    """

    name: str
    step_length: float
    step_time: float
    t: np.ndarray
    q: np.ndarray
    folder: str = ""
    failure: str | None = None


def read_gait(folder: object, gait: str = "optimised", force: bool = False) -> Gait:
    """A results folder's gait, from its CSV and ``summary.json``.

    Args:
        folder: A results folder written by ``naoopt optimise`` (``results/<problem>/``), or a
            sweep point's folder.
        gait: ``optimised`` or ``baseline``: the CSV read.
        force: Read the gait of a failed optimisation too (the gait records its failure).

    Returns:
        The gait, named for the folder, its step length and time from ``summary.json -> gait``.

    Raises:
        InputError: The folder holds a failed optimisation (without ``force``), ``gait`` is
            neither, the CSV or ``summary.json`` is missing, the CSV lacks the
            columns ``t`` and ``q_<joint>`` or holds other than numbers, or it is not sampled
            uniformly over one cycle from t = 0 (at least 4 samples).
    """
    f = Path(str(folder))
    failed = failure(f)
    if failed and not force:
        raise InputError("folder", "a results folder of a successful optimisation (or --force)", f"{f}: {failed}")
    path = f / f"{gait}.csv"
    if gait not in ("optimised", "baseline") or not path.is_file() or not (f / "summary.json").is_file():
        raise InputError("folder", f"a results folder with {gait}.csv and summary.json", str(f))
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    try:
        t = np.array([float(r["t"]) for r in rows])
        q = np.array([[float(r[f"q_{j}"]) for j in JOINT_NAMES] for r in rows])
    except (KeyError, ValueError) as exc:
        raise InputError("folder", f"a {gait}.csv with columns t and q_<joint>", f"{path}: {exc}") from None
    g = json.loads((f / "summary.json").read_text())["gait"]
    n, cycle = len(t), 2 * float(g["step_time"])
    if n < 4 or not np.allclose(t, np.arange(n) * cycle / n, atol=1e-9, rtol=0):
        raise InputError("folder", "a gait sampled uniformly over one cycle from t = 0", str(path))
    return Gait(f.name, float(g["step_length"]), float(g["step_time"]), t, q, str(f), failed)


def periodic_moments(y: np.ndarray) -> np.ndarray:
    """Second derivatives (per sample^2) at the samples of the periodic C2 cubic spline through the
    rows of ``y`` (n x m): the circulant system M[k-1] + 4 M[k] + M[k+1] = 6 (y[k+1] - 2 y[k] + y[k-1])."""
    n = y.shape[0]
    rhs = 6.0 * (np.roll(y, -1, axis=0) - 2.0 * y + np.roll(y, 1, axis=0))
    eig = 4.0 + 2.0 * np.cos(2.0 * np.pi * np.arange(n) / n)
    return np.real(np.fft.ifft(np.fft.fft(rhs, axis=0) / eig[:, None], axis=0))


def spline_at(y: np.ndarray, m: np.ndarray, phase: float) -> np.ndarray:
    """The periodic spline (samples ``y``, moments ``m``, n x 12) at ``phase`` (cycles, wrapped)."""
    n = y.shape[0]
    u = (phase - np.floor(phase)) * n
    k = min(int(u), n - 1)
    b = u - k
    a = 1.0 - b
    k1 = 0 if k + 1 == n else k + 1
    return a * y[k] + b * y[k1] + ((a * a * a - a) * m[k] + (b * b * b - b) * m[k1]) / 6.0


@dataclass(frozen=True)
class GaitLibrary:
    """The gaits of a library and how they are blended.

    Attributes:
        name: The library's name (the sweep's).
        model: The robot model of its gaits.
        gaits: The solved gaits (nodes), in the sweep's order.
        lengths: The grid's step lengths (m), sorted.
        times: The grid's step times (s), sorted.
        grid: Every grid point is a node (bilinear blending); else ``triangles`` are used.
        triangles: Node indices (k x 3) of a Delaunay triangulation in normalised coordinates.
        missing: The grid points that are not nodes (failed or unsolved), by name.
    """

    name: str
    model: str
    gaits: tuple[Gait, ...]
    lengths: tuple[float, ...]
    times: tuple[float, ...]
    grid: bool
    triangles: np.ndarray
    missing: tuple[str, ...] = ()

    @property
    def samples(self) -> int:
        """Phase samples per cycle."""
        return self.gaits[0].q.shape[0]

    @property
    def moments(self) -> np.ndarray:
        """Each gait's spline moments (nodes x n x 12)."""
        return np.array([periodic_moments(g.q) for g in self.gaits])

    def normalised(self, step_length: float, step_time: float) -> np.ndarray:
        """A step length and time scaled to the library's range, [0, 1] x [0, 1].

        Args:
            step_length: Step length L (m).
            step_time: Step time T (s).

        Returns:
            ``[(L - L_min) / (L_max - L_min), (T - T_min) / (T_max - T_min)]`` over :attr:`lengths`
            and :attr:`times` (outside [0, 1] outside the range).
        """
        (l0, l1), (t0, t1) = (self.lengths[0], self.lengths[-1]), (self.times[0], self.times[-1])
        return np.array([(step_length - l0) / (l1 - l0), (step_time - t0) / (t1 - t0)])

    def weights(self, step_length: float, step_time: float) -> tuple[np.ndarray, bool]:
        """The nodes' blending weights at a step length and time.

        On a grid, the bilinear weights of the four corners of the cell that holds (L, T)
        (clamped to the grid's edge outside it); else the barycentric weights of
        :meth:`barycentric`'s triangle.

        Args:
            step_length: Step length L (m).
            step_time: Step time T (s).

        Returns:
            ``(weights, inside)``: a weight for each node of :attr:`gaits` (summing to 1), and
            whether (L, T) lies within the library.
        """
        w = np.zeros(len(self.gaits))
        if self.grid:
            (i, s, in_l), (j, r, in_t) = _cell(self.lengths, step_length), _cell(self.times, step_time)
            index = {(g.step_length, g.step_time): k for k, g in enumerate(self.gaits)}
            nl = len(self.lengths)
            for di, dj, wk in ((0, 0, (1 - s) * (1 - r)), (1, 0, s * (1 - r)), (0, 1, (1 - s) * r), (1, 1, s * r)):
                if i + di < nl and j + dj < len(self.times):
                    w[index[(self.lengths[i + di], self.times[j + dj])]] += wk
            return w, in_l and in_t
        lam, tri, inside = self.barycentric(step_length, step_time)
        w[self.triangles[tri]] = lam
        return w, inside

    def barycentric(self, step_length: float, step_time: float) -> tuple[np.ndarray, int, bool]:
        """The barycentric coordinates of a step length and time in the library's triangulation.

        The triangle chosen is the one whose smallest coordinate is largest (computed in
        :meth:`normalised` coordinates); outside every triangle its negative coordinates are
        clipped to 0 and the others scaled to sum to 1.

        Args:
            step_length: Step length L (m).
            step_time: Step time T (s).

        Returns:
            ``(weights, triangle, inside)``: the weights of the triangle's 3 nodes, its index
            into :attr:`triangles`, and whether (L, T) lies in it.
        """
        x = self.normalised(step_length, step_time)
        p = np.array([self.normalised(g.step_length, g.step_time) for g in self.gaits])
        best, best_lam = -1, np.zeros(3)
        best_min = -np.inf
        for k, (a, b, c) in enumerate(self.triangles):
            inv = _inverse(p[b] - p[a], p[c] - p[a])
            d = x - p[a]
            l1 = inv[0] * d[0] + inv[1] * d[1]
            l2 = inv[2] * d[0] + inv[3] * d[1]
            lam = np.array([1.0 - l1 - l2, l1, l2])
            if lam.min() > best_min:
                best, best_lam, best_min = k, lam, lam.min()
        inside = best_min >= -1e-12
        if not inside:
            best_lam = np.maximum(best_lam, 0.0)
            best_lam = best_lam / best_lam.sum()
        return best_lam, best, bool(inside)

    def angles(self, step_length: float, step_time: float, phase: float) -> tuple[np.ndarray, bool]:
        """The library's joint angles at a step length, step time and phase.

        Each node's periodic cubic spline in phase, blended with the :meth:`weights` at (L, T).
        This is the reference the generated C (:mod:`~naoopt.export.c_library`) reproduces.

        Args:
            step_length: Step length L (m).
            step_time: Step time T (s).
            phase: Phase in cycles (one cycle = two steps; 0 where the right foot's stance
                begins; wrapped to [0, 1)).

        Returns:
            ``(q, inside)``: the 12 joint angles (rad, NAOqi order), and whether (L, T) lies
            within the library (else the nearest gaits were used).
        """
        w, inside = self.weights(step_length, step_time)
        m = self.moments
        q = np.zeros(12)
        for k in np.flatnonzero(w):
            q += w[k] * spline_at(self.gaits[k].q, m[k], phase)
        return q, inside


def _cell(values: tuple[float, ...], x: float) -> tuple[int, float, bool]:
    """(i, s, inside): x between values[i] and values[i + 1] at the fraction s (clamped to the ends)."""
    v, n = values, len(values)
    if x <= v[0]:
        return 0, 0.0, x >= v[0] - 1e-12
    if x >= v[-1]:
        return n - 2, 1.0, x <= v[-1] + 1e-12
    i = int(np.searchsorted(v, x, side="right")) - 1
    return i, (x - v[i]) / (v[i + 1] - v[i]), True


def _inverse(e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
    """The inverse of the 2 x 2 matrix [e1 e2] (columns), row-major."""
    det = e1[0] * e2[1] - e2[0] * e1[1]
    return np.array([e2[1], -e2[0], -e1[1], e1[0]]) / det


def load_library(sweep_folder: object, exclude: tuple[str, ...] = ()) -> GaitLibrary:
    """The gait library of a sweep's results folder: its solved points as nodes.

    Args:
        sweep_folder: A sweep's results folder written by ``naoopt sweep`` over exactly
            ``gait.step_length`` and ``gait.step_time`` (``results/<sweep>/``, with ``sweep.json``
            and ``sweep.csv``).
        exclude: Points left out of the library, by name (they count as missing).

    Returns:
        The library. Its step lengths and times are the sweep grid's values and the solved
        gaits'; it blends bilinearly when every grid point is a node (two values or more on each
        axis), else over a Delaunay triangulation of the nodes in :meth:`GaitLibrary.normalised`
        coordinates.

    Raises:
        InputError: The folder lacks a readable ``sweep.json`` or ``sweep.csv``, its axes are not
            exactly the two, fewer than 3 points are solved, the gaits differ in sample count, the
            solved points lie on one line, or a point's folder holds no readable gait
            (:func:`read_gait`).
    """
    from ..sweep import SOLVED, read_table

    folder = Path(str(sweep_folder))
    try:
        desc = json.loads((folder / "sweep.json").read_text())
        rows = read_table(folder / "sweep.csv")
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(
            "folder", "a sweep's results folder (with sweep.json and sweep.csv)", f"{folder}: {exc}"
        ) from None
    if sorted(desc["axes"]) != sorted(AXES):
        raise InputError("folder", f"a sweep over exactly {' and '.join(AXES)}", f"{folder}: axes {desc['axes']}")
    gaits, missing = [], []
    for r in rows:
        if r["status"] != SOLVED or r["point"] in exclude:
            missing.append(r["point"])
            continue
        gaits.append(read_gait(folder / r["folder"]))
    if len(gaits) < 3:
        raise InputError("folder", "a sweep with at least 3 solved points", f"{folder}: {len(gaits)}")
    if len({g.q.shape for g in gaits}) != 1:
        raise InputError("folder", "gaits with one sample count per cycle", str({g.q.shape[0] for g in gaits}))
    lengths = tuple(sorted({g.step_length for g in gaits} | {float(v) for v in desc["grid"].get(AXES[0], [])}))
    times = tuple(sorted({g.step_time for g in gaits} | {float(v) for v in desc["grid"].get(AXES[1], [])}))
    nodes = {(g.step_length, g.step_time) for g in gaits}
    grid = bool(desc["grid"]) and len(nodes) == len(lengths) * len(times) and len(lengths) > 1 and len(times) > 1
    triangles = np.zeros((0, 3), dtype=int)
    summary = json.loads((Path(gaits[0].folder) / "summary.json").read_text())
    lib = GaitLibrary(desc["sweep"], summary["model"], tuple(gaits), lengths, times, grid, triangles, tuple(missing))
    if not grid:
        from scipy.spatial import Delaunay

        pts = np.array([lib.normalised(g.step_length, g.step_time) for g in gaits])
        try:
            triangles = np.asarray(Delaunay(pts).simplices, dtype=int)
        except Exception as exc:  # scipy's QhullError: the points are collinear
            raise InputError("folder", "solved points that span an area (not all on one line)", str(exc)) from None
        lib = GaitLibrary(lib.name, lib.model, lib.gaits, lengths, times, False, triangles, lib.missing)
    return lib


def accuracy(lib: GaitLibrary, checks: list[Gait]) -> dict[str, object]:
    """The library against exactly optimised gaits at held-out step lengths and times.

    Args:
        lib: The library.
        checks: Exactly optimised gaits, e.g. between the library's (:func:`check_gaits`).

    Returns:
        ``checks``: per gait, its ``gait`` name, ``step_length``, ``step_time``, ``inside``, and the
        largest (``max_error``) and RMS (``rms_error``) angle difference (rad) over its samples
        and joints, with the ``joint`` and ``phase`` of the largest; ``max_error`` and
        ``rms_error`` over every check (None without checks); ``phase_error_half_samples``: the
        phase spline's own error (rad), the largest difference at the skipped samples of each
        library gait's spline fitted to every other sample (an upper bound; None if no gait has
        an even sample count).
    """
    per = []
    for g in checks:
        interp = np.array([lib.angles(g.step_length, g.step_time, t / (2 * g.step_time))[0] for t in g.t])
        err = np.abs(interp - g.q)
        k, j = np.unravel_index(int(np.argmax(err)), err.shape)
        per.append(
            {
                "gait": g.name,
                "step_length": g.step_length,
                "step_time": g.step_time,
                "inside": lib.angles(g.step_length, g.step_time, 0.0)[1],
                "max_error": float(err.max()),
                "rms_error": float(np.sqrt(np.mean(err**2))),
                "joint": JOINT_NAMES[j],
                "phase": float(g.t[k] / (2 * g.step_time)),
            }
        )
    half = []
    for g in lib.gaits:
        if g.q.shape[0] % 2 == 0:
            even = g.q[0::2]
            m = periodic_moments(even)
            odd = np.array([spline_at(even, m, (2 * k + 1) / g.q.shape[0]) for k in range(even.shape[0])])
            half.append(float(np.max(np.abs(odd - g.q[1::2]))))
    return {
        "checks": per,
        "max_error": max((c["max_error"] for c in per), default=None),
        "rms_error": float(np.sqrt(np.mean([c["rms_error"] ** 2 for c in per]))) if per else None,
        "phase_error_half_samples": max(half, default=None),
    }


def check_gaits(folders: list[object]) -> list[Gait]:
    """Exactly optimised gaits to check a library against.

    Args:
        folders: Sweep results folders (with a ``sweep.csv``: every solved point's optimised
            gait) or results folders written by ``naoopt optimise`` (their optimised gait).

    Returns:
        The gaits, in the folders' order.

    Raises:
        InputError: A folder holds no readable optimised gait (:func:`read_gait`).
    """
    from ..sweep import SOLVED, read_table

    gaits = []
    for f in map(lambda x: Path(str(x)), folders):
        if (f / "sweep.csv").is_file():
            gaits += [read_gait(f / r["folder"]) for r in read_table(f / "sweep.csv") if r["status"] == SOLVED]
        else:
            gaits.append(read_gait(f))
    return gaits
