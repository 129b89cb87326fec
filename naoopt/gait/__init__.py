"""The gait stage: splines (Eqs. 1-5, A.1-A.2), world trajectories, problem files, support
polygons, and a gait put through the model (joint motion, torques, ZMP).

Modules, in the order data flows: :mod:`~naoopt.gait.splines` -> :mod:`~naoopt.gait.trajectories`
-> :mod:`~naoopt.gait.support` -> :mod:`~naoopt.gait.problem` -> :mod:`~naoopt.gait.motion` (the
symbolic map from a gait to joint motion) -> :mod:`~naoopt.gait.analysis`;
the preview-control baseline: :mod:`~naoopt.gait.preview` (the cart-table controller) ->
:mod:`~naoopt.gait.hips` (a torso through samples, the hip placement) ->
:mod:`~naoopt.gait.preview_gait` (the gait and its two-stage correction).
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
