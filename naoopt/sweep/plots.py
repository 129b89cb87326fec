"""A sweep's plots: a sweep over one axis, its figures as lines against it; over more, for each pair
of axes, heat maps of the cost and of the feasibility (the other axes' points folded in: the lowest
cost, the fraction solved).

A list-valued axis (e.g. a hip-height band ``[lo, hi]``) is plotted at its midpoint.
"""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

import numpy as np

from ..results.report import PNG_METADATA
from .spec import Sweep
from .table import SOLVED, param_value


def _coordinate(value: object) -> object:
    if isinstance(value, list) and value and all(isinstance(v, int | float) for v in value):
        return float(np.mean(value))
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(value)
    return str(value)


def _label(key: str, values: list[object]) -> str:
    return f"{key} (midpoint of the range)" if any(isinstance(v, list) for v in values) else key


def _num(r: dict[str, object], key: str, scale: float = 1.0) -> float:
    v = r.get(key, "")
    return float(v) * scale if isinstance(v, int | float) and not isinstance(v, bool) else np.nan


def plot_sweep(sweep: Sweep, rows: list[dict[str, object]], folder: Path) -> list[str]:
    """Write the sweep's plots into ``folder``; returns the file names."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files: list[str] = []
    raw = {k: [param_value(p, k) for p in sweep.points] for k in sweep.axes}
    coords = {k: [_coordinate(v) for v in vals] for k, vals in raw.items()}
    solved = np.array([r["status"] == SOLVED for r in rows])
    short = {k: k.rsplit(".", 1)[-1] for k in sweep.axes}
    for key in sweep.axes if len(sweep.axes) == 1 else ():
        x = coords[key]
        if not all(isinstance(v, float) for v in x):
            continue
        order = np.argsort(x)
        xs = np.array(x, dtype=float)[order]
        ok = solved[order]
        panels = (
            ("cost", 1.0, "cost (N^2 m^2 s)", None),
            ("peak_speed_ratio", 1.0, "peak speed / limit", 1.0),
            ("peak_torque_ratio", 1.0, "peak torque / limit", 1.0),
            ("zmp_margin_dense", 1e3, "min ZMP margin (mm), 10x samples", 0.0),
        )
        fig, axes = plt.subplots(len(panels), 1, figsize=(7, 8.5), sharex=True)
        for ax, (col, scale, title, limit) in zip(axes, panels):
            y = np.array([_num(rows[i], col, scale) for i in order])
            ax.plot(xs[ok], y[ok], "o-", color="tab:blue", label="solved")
            if np.any(~ok):
                ax.plot(xs[~ok], y[~ok], "x", color="tab:red", ms=9, mew=2, label="failed (the attempt)")
                for xv in xs[~ok]:
                    ax.axvspan(xv - 0.25 * _step(xs), xv + 0.25 * _step(xs), color="tab:red", alpha=0.08, lw=0)
            if limit is not None:
                ax.axhline(limit, color="0.4", ls="--", lw=1)
            ax.set_ylabel(title, fontsize=9)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8)
        axes[-1].set_xlabel(_label(key, raw[key]))
        fig.suptitle(f"sweep {sweep.name}: {sum(solved)} of {len(rows)} points solved")
        fig.tight_layout()
        name = f"sweep_{short[key]}.png"
        fig.savefig(folder / name, dpi=90, metadata=PNG_METADATA)
        plt.close(fig)
        files.append(name)
    for a, b in combinations(sweep.axes, 2):
        files.append(_heat_maps(plt, sweep, rows, folder, a, b, coords, raw, solved))
    return files


def _step(xs: np.ndarray) -> float:
    d = np.diff(np.unique(xs))
    return float(d.min()) if len(d) else 1.0


def _heat_maps(
    plt: object,
    sweep: Sweep,
    rows: list[dict[str, object]],
    folder: Path,
    a: str,
    b: str,
    coords: dict[str, list[object]],
    raw: dict[str, list[object]],
    solved: np.ndarray,
) -> str:
    """The cost and feasibility heat maps over the axes ``a`` and ``b``; returns the file name."""
    ua = sorted(set(coords[a]), key=lambda v: (isinstance(v, str), v))
    ub = sorted(set(coords[b]), key=lambda v: (isinstance(v, str), v))
    cost = np.full((len(ub), len(ua)), np.nan)
    tried = np.zeros((len(ub), len(ua)))
    good = np.zeros((len(ub), len(ua)))
    for i, r in enumerate(rows):
        ia, ib = ua.index(coords[a][i]), ub.index(coords[b][i])
        tried[ib, ia] += r["status"] != "pending"
        if solved[i]:
            good[ib, ia] += 1
            c = _num(r, "cost")
            cost[ib, ia] = c if np.isnan(cost[ib, ia]) else min(cost[ib, ia], c)
    frac = np.where(tried > 0, good / np.maximum(tried, 1), np.nan)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, data, title, cmap in (
        (axes[0], cost, "cost (lowest over the other axes), N^2 m^2 s", "viridis"),
        (axes[1], frac, "feasible: fraction of points solved", "RdYlGn"),
    ):
        im = ax.imshow(
            data,
            origin="lower",
            cmap=cmap,
            aspect="auto",
            vmin=0 if data is frac else None,
            vmax=1 if data is frac else None,
        )
        fig.colorbar(im, ax=ax)
        finite = data[np.isfinite(data)]
        mid = 0.5 * (finite.min() + finite.max()) if finite.size else 0.0
        for ib in range(len(ub)):
            for ia in range(len(ua)):
                if not tried[ib, ia]:
                    continue
                if data is frac:
                    text = ("solved" if good[ib, ia] else "failed") if tried[ib, ia] == 1 else f"{data[ib, ia]:.2f}"
                else:
                    text = "failed" if not good[ib, ia] else f"{data[ib, ia]:.3g}"
                dark = data is cost and np.isfinite(data[ib, ia]) and data[ib, ia] < mid
                ax.text(ia, ib, text, ha="center", va="center", fontsize=8, color="w" if dark else "k")
        ax.set_xticks(range(len(ua)), [f"{v:g}" if isinstance(v, float) else v for v in ua])
        ax.set_yticks(range(len(ub)), [f"{v:g}" if isinstance(v, float) else v for v in ub])
        ax.set_xlabel(_label(a, raw[a]))
        ax.set_ylabel(_label(b, raw[b]))
        ax.set_title(title, fontsize=10)
    fig.suptitle(f"sweep {sweep.name}: {int(sum(solved))} of {len(rows)} points solved")
    fig.tight_layout()
    name = f"sweep_{a.rsplit('.', 1)[-1]}__{b.rsplit('.', 1)[-1]}.png"
    fig.savefig(folder / name, dpi=90, metadata=PNG_METADATA)
    plt.close(fig)
    return name
