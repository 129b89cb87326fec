"""The preview-control gaits' part of a results folder: their ``summary.json`` blocks, beside the
paper's and the optimised gait's."""

from __future__ import annotations

from ..errors import UnreachableError
from ..gait import PreviewGait, Problem, check_reachable, preview_gaits
from ..models import Robot


def preview_summary(problem: Problem, g: PreviewGait) -> dict[str, object]:
    """A preview gait's block of ``summary.json`` (the pipeline adds the optimiser's ``cost``).

    Args:
        problem: The problem the gait was planned for (:class:`naoopt.gait.Problem`).
        g: The preview gait (:class:`naoopt.gait.PreviewGait`).

    Returns:
        :meth:`Analysis.summary` of the gait, with ``zmp_error`` (the ZMP error against the planned
            reference, m), ``plan`` (z_c, hip height, the controller, the worst error after each
            pass under ``passes``) and ``unreachable``: where the model cannot follow the gait (a
            joint limit, the knee-bend margin, reach), what fails first, else None.
    """
    try:
        check_reachable(g.analysis.robot, problem, g.analysis.data)
        unreachable = None
    except UnreachableError as exc:
        unreachable = str(exc)
    return {
        **g.analysis.summary(),
        "zmp_error": g.zmp_error(),
        "plan": {**g.info, "passes": list(g.passes)},
        "unreachable": unreachable,
    }


def preview_blocks(problem: Problem, robot: Robot) -> dict[str, tuple[PreviewGait, dict[str, object]]]:
    """The preview-control gaits of a problem with their ``summary.json`` blocks.

    Args:
        problem: The problem (:class:`naoopt.gait.Problem`), with its ``[preview]`` options.
        robot: Its model (:class:`naoopt.models.Robot`).

    Returns:
        Summary key -> (gait, its block as :func:`preview_summary` makes it), for ``preview`` and,
            with ``[preview] multibody``, ``preview_multibody``.
    """
    gaits = [g for g in preview_gaits(problem, robot, check=False) if g is not None]
    return {g.name: (g, preview_summary(problem, g)) for g in gaits}
