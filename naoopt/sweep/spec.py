"""Sweep files: a base problem and a grid (or a list) of points, each point a problem with keys replaced.

:func:`load_sweep` reads a sweep file into a :class:`Sweep` of :class:`Point` objects, every point
built and checked as a problem file is before any runs; the file's keys are described on the
Sweeps page of the documentation and in the problem-file reference.
"""

from __future__ import annotations

import copy
import os
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

from .. import models
from ..errors import InputError
from ..gait import Problem, load_problem, problem_from_data
from ..optimise import Settings
from . import derived as derived_keys
from .axes import SweepFileError, axis_values, check_path, flatten, get_key, set_key
from .keys import point_key, point_name, toml_text

TOP = ("base", "compiled", "grid", "points", "derived")


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its own keys, its whole problem and the hash that keys its result.

    Attributes:
        name: The point's folder name under the sweep's folder, from its values.
        params: The keys the sweep sets at this point (the axes' values, or a list point's keys).
        data: The point's whole problem, as the data of a problem file.
        problem: The checked problem (named ``name``, its file ``<folder>/<name>.toml``).
        key: The hash of the whole problem (model parameters, gait, samples, settings).
    """

    name: str
    params: dict[str, object]
    data: dict[str, object]
    problem: Problem
    key: str

    @property
    def toml(self) -> str:
        """The point's problem file: ``naoopt optimise`` on it solves the same problem."""
        head = (
            f"# Point {self.name} of a sweep (key {self.key}): "
            + ", ".join(f"{k} = {v!r}" for k, v in self.params.items())
            + f".\n# The whole problem; 'naoopt optimise {self.name}.toml --out DIR' solves it alone.\n"
        )
        return toml_text(self.data, head)


@dataclass(frozen=True)
class Sweep:
    """A parsed sweep file.

    Attributes:
        name: The sweep's name (the file's stem): results go to ``<out>/<name>/``.
        path: The sweep file.
        base: The base problem file.
        axes: The keys that vary from point to point, in the file's order.
        grid: Each grid axis's values (empty for a list of points).
        derived: Keys computed from each point's values (key -> expression).
        compiled: Whether the points are solved with the compiled kernel (the default evaluator),
            else with CasADi's (``evaluator="casadi"``).
        points: The points, in order (the grid's last axis varying fastest).
    """

    name: str
    path: Path
    base: Path
    axes: tuple[str, ...]
    grid: dict[str, tuple[object, ...]]
    derived: dict[str, str]
    compiled: bool
    points: tuple[Point, ...]

    def folder(self, out: object) -> Path:
        """Where the sweep's results go.

        Args:
            out: The parent folder of the results (e.g. ``results``).

        Returns:
            ``<out>/<name>/``.
        """
        return Path(str(out)) / self.name

    def describe(self, folder: Path | None = None) -> dict[str, object]:
        """The sweep as JSON data (``sweep.json``).

        Args:
            folder: The sweep's results folder: the file and the base are given relative to it;
                None: as absolute paths.

        Returns:
            ``sweep`` (the name), ``file``, ``base``, ``axes``, ``grid`` (axis -> values),
            ``derived`` (key -> expression), ``compiled`` and ``points`` (each point's ``name``,
            ``key`` and ``params``).
        """

        def where(p: Path) -> str:
            return os.path.relpath(p.resolve(), folder.resolve()) if folder is not None else str(p.resolve())

        return {
            "sweep": self.name,
            "file": where(self.path),
            "base": where(self.base),
            "axes": list(self.axes),
            "grid": {k: list(v) for k, v in self.grid.items()},
            "derived": dict(self.derived),
            "compiled": self.compiled,
            "points": [{"name": p.name, "key": p.key, "params": p.params} for p in self.points],
        }


def load_sweep(path: object, out: object = "results") -> Sweep:
    """Read a sweep file and build and check every point (nothing runs, nothing is written).

    Args:
        path: The sweep file (TOML).
        out: The parent folder of the results: point ``p`` is written to ``<out>/<sweep>/<p>/``,
            and its problem is named for that folder.

    Returns:
        The sweep, every point built (the base's data with the point's keys, then the derived
        keys, replaced) and checked as a problem file is, and keyed by :func:`point_key`.

    Raises:
        SweepFileError: The file is unreadable, a key is unknown, an axis is empty, a value has
            the wrong type or makes a point's problem invalid; the message names the sweep file's key.
    """
    p = Path(str(path))
    if not p.is_file():
        raise SweepFileError(p, "path", "an existing TOML sweep file", str(p))
    try:
        data = tomllib.loads(p.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise SweepFileError(p, "path", "valid TOML", str(exc)) from None
    if "base" not in data and "model" in data:  # a problem file given to naoopt sweep
        raise SweepFileError(
            p,
            "base",
            "a sweep file: 'base = \"<problem>.toml\"' (the problem it varies) and a [grid] or [[points]] of "
            "the keys to vary (this is a problem file: run 'naoopt optimise' on it)",
            "a problem file",
        )
    for key in data:
        if key not in TOP:
            raise SweepFileError(p, key, "one of the keys " + ", ".join(TOP), "an unknown key")
    if not isinstance(data.get("base"), str) or not data["base"]:
        raise SweepFileError(
            p, "base", "the base problem file, a path relative to the sweep file", repr(data.get("base"))
        )
    base = (p.parent / data["base"]).resolve()
    if not base.is_file():
        raise SweepFileError(p, "base", "an existing problem file (relative to the sweep file)", repr(data["base"]))
    load_problem(base)  # the base alone is valid (its errors name its own keys)
    base_data = tomllib.loads(base.read_text())
    if base_data.get("model") not in (None, *models.BUILTIN) and isinstance(base_data.get("model"), str):
        base_data["model"] = str((base.parent / base_data["model"]).resolve())  # the point files live elsewhere
    compiled = data.get("compiled", True)
    if not isinstance(compiled, bool):
        raise SweepFileError(p, "compiled", "true or false", repr(compiled))
    if ("grid" in data) == ("points" in data):
        raise SweepFileError(p, "grid", "either a [grid] of axes or a list of [[points]], not both or neither")
    grid: dict[str, tuple[object, ...]] = {}
    if "grid" in data:
        if not isinstance(data["grid"], dict) or not data["grid"]:
            raise SweepFileError(p, "grid", "a table of axes: key = [values] or {start, stop, num}", repr(data["grid"]))
        for key, value in flatten(data["grid"], ranges=True).items():
            check_path(p, f"grid.{key}", key)
            grid[key] = axis_values(p, key, value)
        sets = [dict(zip(grid, combo)) for combo in _product(list(grid.values()))]
        names: list[str | None] = [None] * len(sets)
        where = {k: f"grid.{k}" for k in grid}
    else:
        raw = data["points"]
        if not isinstance(raw, list) or not raw or not all(isinstance(x, dict) for x in raw):
            raise SweepFileError(p, "points", "a non-empty list of tables of problem keys", repr(raw))
        sets, names = [], []
        for i, point in enumerate(raw):
            point = dict(point)
            name = point.pop("name", None)
            if name is not None and (
                not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._=-]*", name)
            ):
                raise SweepFileError(p, f"points[{i}].name", "a folder name (letters, digits, . _ = -)", repr(name))
            flat = flatten(point)
            if not flat:
                raise SweepFileError(p, f"points[{i}]", "at least one problem key", "an empty table")
            for key in flat:
                check_path(p, f"points[{i}].{key}", key)
            sets.append(flat)
            names.append(name)
        where = {}
    derived = data.get("derived", {})
    if not isinstance(derived, dict):
        raise SweepFileError(p, "derived", "a table: key = 'expression of the point's keys'", repr(derived))
    derived = flatten(derived)
    for key, expr in derived.items():
        check_path(p, f"derived.{key}", key)
        if not isinstance(expr, str):
            raise SweepFileError(
                p, f"derived.{key}", "an expression as a string, e.g. '0.2 * gait.step_time'", repr(expr)
            )
    axes = tuple(grid) if grid else tuple(dict.fromkeys(k for s in sets for k in s))
    points = _points(p, out, base, base_data, sets, names, where, derived)
    return Sweep(p.stem, p, base, axes, grid, dict(derived), compiled, points)


def _product(axes: list[tuple[object, ...]]) -> list[tuple[object, ...]]:
    combos: list[tuple[object, ...]] = [()]
    for values in axes:
        combos = [(*c, v) for c in combos for v in values]
    return combos


def _points(
    sweep: Path,
    out: object,
    base: Path,
    base_data: dict[str, object],
    sets: list[dict[str, object]],
    names: list[str | None],
    where: dict[str, str],
    derived: dict[str, str],
) -> tuple[Point, ...]:
    folder = (Path(str(out)) / sweep.stem).resolve()
    robots: dict[str, models.Robot] = {}
    points: list[Point] = []
    for i, (params, name) in enumerate(zip(sets, names)):
        at = f" (point {i + 1} of {len(sets)}: {', '.join(f'{k} = {v!r}' for k, v in params.items())})"
        data = copy.deepcopy(base_data)
        for key, value in params.items():
            set_key(data, key, value)
        for key, expr in derived.items():
            try:
                value = derived_keys.evaluate(expr, lambda k: get_key(data, k), f"derived.{key}")  # noqa: B023
            except InputError as exc:  # a derived key's expression, or a swept value it uses
                arg = exc.argument
                named = where.get(arg) or (f"points[{i}].{arg}" if arg in params else arg)
                raise SweepFileError(sweep, named, exc.expected, f"{exc.got}{at}") from None
            set_key(data, key, value)
        source = get_key(data, "gait.source") or "published"
        gait_keys = [k for k in (*params, *derived) if k.startswith("gait.") and k != "gait.source"]
        if gait_keys and source == "published":
            key = gait_keys[0]
            raise SweepFileError(
                sweep,
                where.get(key, f"derived.{key}" if key in derived else f"points[{i}].{key}"),
                "a base problem with [gait] source = 'constraints' (the published pieces fix the gait's "
                "parameters; e.g. problems/library_base_v5.toml)",
                f"source = 'published' in {base.name}",
            )
        name = name or point_name(params)
        file = folder / name / f"{name}.toml"
        try:
            problem = problem_from_data(data, file)
            if problem.model not in robots:
                robots[problem.model] = models.load(problem.model)
            robot = robots[problem.model]
            settings = Settings.from_table(problem.optimise, robot)
        except InputError as exc:
            key = exc.argument
            named = where.get(key) or (f"derived.{key}" if key in derived else None)
            if named is None:
                named = f"points[{i}].{key}" if key in params else key
            got = "" if exc.got is None else str(exc.got)
            raise SweepFileError(sweep, named, exc.expected, f"{got}{at}".strip()) from None
        points.append(Point(name, dict(params), data, problem, point_key(problem, robot, settings)))
    seen: dict[str, int] = {}
    for i, pt in enumerate(points):
        if pt.name in seen:
            raise SweepFileError(
                sweep,
                "points" if not where else "grid",
                "distinct points",
                f"points {seen[pt.name] + 1} and {i + 1} are both {pt.name}",
            )
        seen[pt.name] = i
    return tuple(points)
