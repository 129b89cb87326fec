"""What identifies a result: the key of a problem (its whole content and its model's identity).

A results folder stores the key of the problem it was computed from (``summary.json -> key``), a
sweep point its own (``point.json -> key``). ``naoopt regenerate --check`` recomputes both from
the problem files and lists what differs. Every float enters through :mod:`naoopt._canonical`
(12 significant digits), so the key is the same on every machine.
"""

from __future__ import annotations

from dataclasses import asdict

from .._canonical import digest
from ..gait import Problem
from ..models import Robot
from ..optimise import Settings

#: The parts of a problem an optimisation depends on (besides the model and the settings).
SOLVE_PARTS = ("samples", "knee_margin", "gait", "support_polygon", "contact", "ground", "preview")


def problem_key(problem: Problem, robot: Robot, settings: Settings, simulate: bool = True) -> str:
    """The key of a problem: the SHA-256 of everything its results depend on.

    That is the model's name and identity (:attr:`~naoopt.models.Robot.parameter_hash`), the
    problem's sample count, knee margin, gait, support polygon, contact, ground and preview
    options (:data:`SOLVE_PARTS`), the checked ``[optimise]`` settings (defaults filled in, so
    writing a default out changes nothing) and, with ``simulate``, its ``[simulate]`` table. Not
    its name or its path.

    Args:
        problem: A problem file as read (:func:`naoopt.gait.load_problem`).
        robot: Its model.
        settings: Its checked ``[optimise]`` settings.
        simulate: Include the ``[simulate]`` table (a results folder's key); a sweep point,
            which is never simulated, leaves it out.

    Returns:
        64 hexadecimal digits.
    """
    whole: dict[str, object] = {"model": robot.name, "model_parameters": robot.parameter_hash}
    whole.update({part: getattr(problem, part) for part in SOLVE_PARTS})
    whole["settings"] = asdict(settings)
    if simulate:
        whole["simulate"] = dict(problem.simulate)
    return digest(whole)


__all__ = ["SOLVE_PARTS", "problem_key"]
