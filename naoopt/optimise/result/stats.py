"""A solve's statistics and the working set's rounds, as typed records (``Result.stats``)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields

import numpy as np


class _Keyed:
    """Read access by key as well as by attribute (``stats["rows"]``, ``stats.get("rows")``), for
    the scripts that read the statistics as the dict they once were."""

    def __getitem__(self, key: str) -> object:
        if key in {f.name for f in fields(self)}:  # type: ignore[arg-type]
            return getattr(self, key)
        raise KeyError(key)

    def get(self, key: str, default: object = None) -> object:
        """The value of ``key``, or ``default`` where there is none.

        Args:
            key: A field's name.
            default: What to return for a name that is not a field.

        Returns:
            The field's value, or ``default``.
        """
        try:
            return self[key]
        except KeyError:
            return default


@dataclass(frozen=True)
class Round(_Keyed):
    """One round of the working set: the rows it held and how it was solved.

    Attributes:
        rows: Constraint rows held in this round.
        method: ``"sqp"``, ``"ipopt"``, or ``"ipopt (after the sqp: <why>)"``.
        iterations: Iterations of the round's solver.
        status: Its return status (IPOPT's names; the SQP's ``Solve_Succeeded``).
        added: Rows found violated after it, which join the next round.
        sqp_iterations: The SQP's iterations before IPOPT took over (0 where it did not run).
    """

    rows: int
    method: str
    iterations: int
    status: str
    added: int
    sqp_iterations: int = 0

    def as_dict(self) -> dict[str, object]:
        """The round as JSON data (``summary.json -> solver -> working_set``).

        Returns:
            Its fields by name, in their order.
        """
        return asdict(self)


@dataclass
class SolveStats(_Keyed):
    """What a solve did and where its time went (``Result.stats``).

    Attributes:
        evaluator: ``"compiled"`` or ``"casadi"``.
        rows: Constraint rows of the whole problem.
        rounds: The working set's rounds, in order.
        iter_count: Iterations of every round together.
        return_status: The last round's status.
        success: Whether the last round's solver converged.
        t_wall_total: Seconds in the rounds' solvers (the solve's time, without setup).
        t_build: Seconds building the problem's numbers and the start, before the first round.
        t_prepare: Seconds building the rounds' solvers (once per layout and process).
        sqp_times: Seconds of the SQP in its compiled evaluations and its QPs (``evaluations``,
            ``qp``), over every round.
        ipopt_counters: IPOPT's own timers and call counts (``t_wall_nlp_f``, ``n_call_nlp_g``
            ...), summed over the rounds it ran.
        lam_g: The multipliers of every row (zero where not held), for a warm start.
        lam_x: The multipliers of the variables' bounds.
        keep: The rows the last round held (indices into :meth:`Builder.bounds`).
        x: The last point (every variable, the split's wrenches included).
        t_replan: Seconds of a whole re-plan (:meth:`~naoopt.optimise.Planner.replan`), or None.
    """

    evaluator: str
    rows: int
    rounds: tuple[Round, ...]
    iter_count: int
    return_status: str
    success: bool
    t_wall_total: float
    t_build: float
    t_prepare: float
    lam_g: np.ndarray = field(repr=False)
    lam_x: np.ndarray | None = field(repr=False)
    keep: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    sqp_times: dict[str, float] = field(default_factory=dict)
    ipopt_counters: dict[str, float] = field(default_factory=dict)
    t_replan: float | None = None

    def __getitem__(self, key: str) -> object:
        if key.startswith("t_sqp_") and key[6:] in self.sqp_times:
            return self.sqp_times[key[6:]]
        if key in self.ipopt_counters:
            return self.ipopt_counters[key]
        return super().__getitem__(key)


__all__ = ["Round", "SolveStats"]
