"""The sweep stage: a family of problems (a grid or a list of points over any problem keys), each
point optimised as a task on a Dask cluster, resumable by the hash of its problem, with a table
(``sweep.csv``) and plots (``naoopt sweep``).
"""

from __future__ import annotations

from .keys import point_key, point_name, toml_text
from .run import SweepRun, run_sweep, write_point
from .spec import Point, Sweep, SweepFileError, load_sweep
from .table import FAILED, FIGURES, PENDING, SOLVED, read_table, status

__all__ = [
    "FAILED",
    "FIGURES",
    "PENDING",
    "SOLVED",
    "Point",
    "Sweep",
    "SweepFileError",
    "SweepRun",
    "load_sweep",
    "point_key",
    "point_name",
    "read_table",
    "run_sweep",
    "status",
    "toml_text",
    "write_point",
]
