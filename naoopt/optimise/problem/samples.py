"""What the optimiser sees at one sample: the kernel's outputs y and the constraint rows on them.

Every row of a sample is a linear map of its y, ``g_i = S_i y_i - o_i`` (:func:`rows`); the hip
height and the swing's clearance are linear in the variables (:func:`path_rows`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps

from ...gait import double_support
from ...models import JOINT_NAMES
from ..kernel.symbolic import N_Y, Y_LAYOUT, Y  # noqa: F401  (the outputs y, defined with the kernel)


def _selection(name: str) -> np.ndarray:
    size = dict(Y_LAYOUT)[name]
    E = np.zeros((size, N_Y))
    E[:, Y[name] : Y[name] + size] = np.eye(size)
    return E


#: The rows of y of each output (a selection matrix per name).
_PICK = {name: _selection(name) for name, _ in Y_LAYOUT}


@dataclass(frozen=True)
class Rows:
    """The constraint rows of one step: ``g = S vec(Y) - offset`` with ``lower <= g <= upper``.

    ``vec(Y)`` stacks the kernel's outputs y (:data:`N_Y` each) of the step's samples in turn.

    Attributes:
        S: The rows' map, sparse (rows x :data:`N_Y` samples), block diagonal by sample, without
            explicit zeros.
        offset: Subtracted from ``S vec(Y)``, one per row (the support polygon's edge offsets, m;
            zero elsewhere).
        lower: The rows' lower bounds (``-inf`` for none), in the rows' own units.
        upper: Their upper bounds (``inf`` for none).
        labels: (kind, time (s)) of each row, e.g. ``("torque limit LKneePitch", 0.12)``.
    """

    S: sps.csr_matrix  # rows x (N_Y samples), block diagonal, no explicit zeros
    offset: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    labels: list[tuple[str, float]]


def rows(builder: object, step: int) -> Rows:
    """The constraint rows of every sample of a step, in sample order.

    At each sample: the ZMP inside the support polygon by ``zmp_margin`` (one row per edge), the
    joint limits (the knees' lower limit raised to the problem's ``knee_margin``), the speed
    limits held ``velocity_margin`` below the finite ones, the torque limits, the legs' reach
    (>= 0) and the vertical reaction (>= ``min_vertical_reaction``); at a double-support sample of
    the split, the contact wrench cones of both soles and the two rows of the load-transfer
    funnel (:func:`naoopt.gait.double_support.share_bounds`).

    Args:
        builder: The problem's :class:`~naoopt.optimise.problem.builder.Builder` (its settings,
            model, support polygons, cones and samples are read).
        step: 0 (right stance) or 1 (left stance).

    Returns:
        The step's :class:`Rows`.
    """
    b = builder
    s, r, pr = b.settings, b.robot, b.problem  # type: ignore[attr-defined]
    lower, upper = r.lower.copy(), r.upper.copy()
    for k in (3, 9):
        lower[k] = max(lower[k], pr.knee_margin)
    tlim, vlim = np.array(s.torque_limits), (1.0 - s.velocity_margin) * np.array(s.velocity_limits)
    fast = np.flatnonzero(np.isfinite(vlim))
    A_all, b_all, _ = b.polygons(step)  # type: ignore[attr-defined]

    def pick(name: str, idx: object = None) -> np.ndarray:
        E = _PICK[name]
        return E if idx is None else E[idx]

    # the rows every sample has, the same at each: joints, speeds, torques, reach, vertical reaction
    parts = [
        (pick("q"), np.zeros(12), lower, upper, [f"joint limit {j}" for j in JOINT_NAMES]),
        (
            pick("qd", fast),
            np.zeros(fast.size),
            -vlim[fast],
            vlim[fast],
            [f"speed limit {JOINT_NAMES[k]}" for k in fast],
        ),
        (pick("tau"), np.zeros(12), -tlim, tlim, [f"torque limit {j}" for j in JOINT_NAMES]),
        (pick("reach"), np.zeros(2), np.zeros(2), np.full(2, np.inf), ["reach left", "reach right"]),
        (pick("fz"), [0.0], [s.min_vertical_reaction], [np.inf], ["vertical reaction"]),
    ]
    common_S = np.vstack([p[0] for p in parts])
    common = [common_S, *(np.concatenate([np.asarray(p[k], dtype=float) for p in parts]) for k in (1, 2, 3)),
              sum((p[4] for p in parts), [])]  # fmt: skip
    W, w = pick("wrench"), pick("w")
    ez = np.zeros(6)
    ez[2] = 1.0
    stance, other = ("r_sole", "l_sole") if step == 0 else ("l_sole", "r_sole")
    C = b.cones  # type: ignore[attr-defined]
    made: dict[tuple[object, ...], tuple[np.ndarray, ...]] = {}

    def block(i: int, double: bool) -> tuple[np.ndarray, ...]:
        """Sample i's rows but the load transfer's: (rows, cols, values, offset, lower, upper,
        kinds), the same for every sample with the same polygon (and other sole)."""
        A, bb = A_all[i], b_all[i]
        where = tuple(np.round(b.other_sole(step, i), 12)) if double else ()  # type: ignore[attr-defined]
        key = (id(A), id(bb), double, *where)
        if key not in made:
            mats = [A @ pick("zmp"), common[0]]
            off = [np.asarray(bb, dtype=float), common[1]]
            lo = [np.full(len(bb), -np.inf), common[2]]
            up = [np.full(len(bb), -s.zmp_margin), common[3]]
            kinds = ["zmp"] * len(bb) + common[4]
            if double:
                T = double_support.transfer(b.other_sole(step, i))  # type: ignore[attr-defined]
                rows_c = np.vstack([C[other] @ w, C[stance] @ (W - T @ w)])
                mats.append(rows_c)
                off.append(np.zeros(len(rows_c)))
                lo.append(np.zeros(len(rows_c)))
                up.append(np.full(len(rows_c), np.inf))
                kinds += [f"contact cone {other}"] * len(C[other]) + [f"contact cone {stance}"] * len(C[stance])
            M = np.vstack(mats)
            r, c = np.nonzero(M)
            made[key] = (r, c, M[r, c], *(np.concatenate(v) for v in (off, lo, up)), kinds, M.shape[0])
        return made[key]

    rr, cc, vv, off_all, lo_all, up_all, labels, row0 = [], [], [], [], [], [], [], 0
    for i, ti in enumerate(b.step_times(step)):  # type: ignore[attr-defined]
        double = b.split and b.is_double(step, i)  # type: ignore[attr-defined]
        r, c, v, off, lo, up, kinds, n_rows = block(i, double)
        rr.append(r + row0)
        cc.append(c + i * N_Y)
        vv.append(v)
        off_all.append(off)
        lo_all.append(lo)
        up_all.append(up)
        labels.extend([(k, ti) for k in kinds])
        row0 += n_rows
        if double:  # the other sole's share of the vertical load within its funnel at this phase
            lo_s, hi_s = double_support.share_bounds((ti - step * pr.gait.step_time) / pr.gait.t2)
            share = np.vstack([ez @ w - lo_s * (ez @ W), hi_s * (ez @ W) - ez @ w])
            r, c = np.nonzero(share)
            rr.append(r + row0)
            cc.append(c + i * N_Y)
            vv.append(share[r, c])
            off_all.append(np.zeros(2))
            lo_all.append(np.zeros(2))
            up_all.append(np.full(2, np.inf))
            labels.extend([("load transfer", ti)] * 2)
            row0 += 2
    shape = (row0, N_Y * len(b.step_times(step)))  # type: ignore[attr-defined]
    S = sps.csr_matrix((np.concatenate(vv), (np.concatenate(rr), np.concatenate(cc))), shape=shape)
    S.eliminate_zeros()  # a load-transfer bound of 0 at the funnel's ends: no entry (the layout's pattern)
    return Rows(S, np.concatenate(off_all), np.concatenate(lo_all), np.concatenate(up_all), labels)


#: The linear path constraints (hip height, foot clearance) are held on a grid this many times
#: finer than the solver's samples: they are affine in the variables, so the extra rows cost
#: nothing to evaluate, and the dense re-check between the samples holds them too.
PATH_FACTOR = 10


def path_rows(
    builder: object,
) -> tuple[sps.csr_matrix, np.ndarray, np.ndarray, np.ndarray, list[tuple[str, float]]]:
    """The linear path rows: the hip height range and, with free feet, the swing sole's clearance.

    Held on a grid :data:`PATH_FACTOR` times finer than the samples (the clearance only within the
    ``clearance_window`` of each swing).

    Args:
        builder: The problem's :class:`~naoopt.optimise.problem.builder.Builder`.

    Returns:
        ``(A, c, lower, upper, labels)`` with ``lower <= A p + c <= upper`` (m): A sparse CSR (rows x
            the Builder's ``n_params``: each row touches a few knots), c, lower and upper one per row,
            labels (kind, time (s)) per row (``"hip height"``, ``"foot clearance"``).
    """
    b = builder
    s, g = b.settings, b.problem.gait  # type: ignore[attr-defined]
    n_p = b.n_params  # type: ignore[attr-defined]
    t = np.arange(PATH_FACTOR * b.problem.samples) * g.cycle_time / (PATH_FACTOR * b.problem.samples)  # type: ignore[attr-defined]
    A, c, lo, up, labels = [sps.csr_matrix((0, n_p))], [np.zeros(0)], [np.zeros(0)], [np.zeros(0)], []
    if s.hip_height is not None:
        B, cc = b.spline.basis(t)  # type: ignore[attr-defined]
        Bz = sps.csr_matrix(B[2::9])
        Bz.resize((len(t), n_p))
        A.append(Bz)
        c.append(cc[2::9])
        lo.append(np.full(len(t), s.hip_height[0]))
        up.append(np.full(len(t), s.hip_height[1]))
        labels += [("hip height", float(x)) for x in t]
    if b.swing is not None:  # type: ignore[attr-defined]
        tau = t - np.where(t < g.step_time, 0.0, g.step_time)
        a0, a1 = (g.t2 + f * (g.step_time - g.t2) for f in s.clearance_window)
        window = t[(tau >= a0 - 1e-12) & (tau <= a1 + 1e-12)]
        B, cc = b.swing.basis(window, b.n_motion)  # type: ignore[attr-defined]
        Bz = sps.csr_matrix(B[1::6])
        Bz.resize((len(window), n_p))
        A.append(Bz)
        c.append(cc[1::6])
        lo.append(np.full(len(window), s.foot_clearance))
        up.append(np.full(len(window), np.inf))
        labels += [("foot clearance", float(x)) for x in window]
    return sps.vstack(A, format="csr"), np.concatenate(c), np.concatenate(lo), np.concatenate(up), labels
