"""``naoopt bench sweep``: one sweep on 1 and on 2 Dask workers (wall time, speed-up), and the
overhead per point against ``naoopt optimise`` run alone on each point.

The sweep is ``points`` values of ``optimise.zmp_margin`` (5 to 25 mm) on a problem file at
``samples`` samples, run into temporary folders (nothing of the repository is written). The
overhead of the sweep is its wall time on one worker less the time its points took inside the
worker (starting the cluster, sending the tasks, returning and writing the folders); the command
alone is timed as a user runs it, one process per point (Python's start and imports included).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ..sweep import read_table, run_sweep
from ..sweep.cluster import cores


def _sweep_file(folder: Path, problem: Path, points: int, samples: int) -> Path:
    path = folder / "bench_sweep.toml"
    path.write_text(
        f'base = "{problem.resolve()}"\n[grid]\nsamples = [{samples}]\n'
        f'"optimise.zmp_margin" = {{ start = 0.005, stop = 0.025, num = {points} }}\n'
    )
    return path


def bench_sweep(
    problem: object = "problems/paper_walk.toml", points: int = 8, samples: int = 60, workers: tuple[int, ...] = (1, 2)
) -> str:
    """Run the benchmark; returns its report."""
    problem = Path(str(problem))
    lines = [
        f"naoopt bench sweep: {points} points (optimise.zmp_margin 0.005..0.025 m) of {problem.stem} at {samples} "
        f"samples; {cores()} cores here (load: the 1-minute load average at the end of each run)"
    ]
    with tempfile.TemporaryDirectory(prefix="naoopt-bench-sweep-") as tmp:
        root = Path(tmp)
        path = _sweep_file(root, problem, points, samples)
        walls, inside, solved, load = {}, {}, {}, {}
        for w in workers:
            t0 = time.perf_counter()
            run = run_sweep(path, root / f"w{w}", workers=w, progress=lambda line: None)
            walls[w] = time.perf_counter() - t0
            load[w] = os.getloadavg()[0]
            rows = read_table(run.folder / "timing.csv")  # the wall times (sweep.csv holds none)
            inside[w] = sum(float(r["point_time"]) for r in rows)
            solved[w] = run.solved
        t0 = time.perf_counter()
        ok = 0
        for r in read_table(root / f"w{workers[0]}" / path.stem / "sweep.csv"):
            toml = root / f"w{workers[0]}" / path.stem / r["folder"] / f"{r['point']}.toml"
            cmd = [sys.executable, "-m", "naoopt", "optimise", str(toml), "--out", str(root / "alone"), "--quiet"]
            ok += subprocess.run(cmd, capture_output=True).returncode == 0
        alone, load_alone = time.perf_counter() - t0, os.getloadavg()[0]
    base = walls[workers[0]]
    head = ("wall (s)", "per point (s)", "speed-up", "in worker (s)", "solved", "load")
    lines.append(f"{'':34s}" + "".join(f"{h:>15s}" for h in head))
    for w in workers:
        label = f"sweep, {w} worker{'s' * (w > 1)}"
        cells = (walls[w], walls[w] / points, base / walls[w], inside[w] / points)
        lines.append(f"{label:34s}" + "".join(f"{c:15.2f}" for c in cells) + f"{solved[w]:15d}{load[w]:15.2f}")
    cells = (alone, alone / points, base / alone)
    lines.append(
        f"{'naoopt optimise alone, one by one':34s}" + "".join(f"{c:15.2f}" for c in cells) + f"{'':>15s}{ok:15d}"
        f"{load_alone:15.2f}"
    )
    w0 = workers[0]
    over = (walls[w0] - inside[w0]) / points
    lines.append(
        f"overhead per point of the sweep on {w0} worker: {over:.2f} s (its wall time less the points' time inside "
        f"the worker: cluster start, tasks, results, writing); against 'naoopt optimise' alone: "
        f"{(walls[w0] - alone) / points:+.2f} s a point (the command starts Python each time; a busier host "
        "in one run than the other moves this figure, see the load)"
    )
    return "\n".join(lines)
