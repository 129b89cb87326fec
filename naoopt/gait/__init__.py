"""The gait stage: the paper's splines (Eqs. 1-5, A.1-A.2), world trajectories, support polygons,
problem files, a gait put through the model (joint motion, torques, ZMP), and the preview-control
baseline. The order of its modules is on the documentation's Package layout page.
"""

from __future__ import annotations

from . import analysis, hips, preview, preview_gait, problem, splines, support, trajectories
from .analysis import Analysis, analyse, check_reachable
from .hips import PeriodicHips, place_hips
from .motion import SUPPORTS, motion_function
from .preview import PreviewController, PreviewRun, cart_table
from .preview_gait import PreviewGait, preview_gaits, zmp_reference
from .problem import PreviewOptions, Problem, ProblemFileError, load_problem, problem_from_data
from .support import SupportPolygon, convex_hull, halfplanes, margin, support_polygon
from .trajectories import (
    EPS,
    PAPER_TIMING,
    GaitParameters,
    breakpoint_jumps,
    local_quadratic,
    published_vs_constraints,
    world_trajectories,
)

__all__ = [
    "EPS",
    "PAPER_TIMING",
    "SUPPORTS",
    "Analysis",
    "GaitParameters",
    "PeriodicHips",
    "PreviewController",
    "PreviewGait",
    "PreviewOptions",
    "PreviewRun",
    "Problem",
    "ProblemFileError",
    "SupportPolygon",
    "analyse",
    "analysis",
    "breakpoint_jumps",
    "cart_table",
    "check_reachable",
    "convex_hull",
    "halfplanes",
    "hips",
    "load_problem",
    "local_quadratic",
    "margin",
    "motion_function",
    "place_hips",
    "preview",
    "preview_gait",
    "preview_gaits",
    "problem",
    "problem_from_data",
    "published_vs_constraints",
    "splines",
    "support",
    "support_polygon",
    "trajectories",
    "world_trajectories",
    "zmp_reference",
]
