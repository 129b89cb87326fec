"""The keys and values of a sweep file: which problem keys a sweep may set, its axes' values
(lists and ``{start, stop, num}`` ranges), dotted keys in nested tables, and the file's error."""

from __future__ import annotations

import copy
import math
from dataclasses import fields
from pathlib import Path

from ..errors import InputError
from ..gait import GaitParameters
from ..models import JOINT_NAMES
from ..optimise import OPTIONS

#: Problem keys a sweep may set: top-level ones, and the tables' keys.
SCALAR_KEYS = ("model", "samples", "knee_margin")
TABLE_KEYS = {
    "gait": tuple(f.name for f in fields(GaitParameters)),
    "support_polygon": ("x", "y"),
    "optimise": tuple(OPTIONS),
}
PER_JOINT = ("weights", "torque_limits", "velocity_limits")


class SweepFileError(InputError):
    """A sweep file is missing or malformed; ``argument`` is the key (e.g. ``grid.gait.step_length``).

    The message is ``<path>: <key>: expected <expected>, got <got>``.

    Args:
        path: The sweep file.
        key: The sweep file's key at fault, e.g. ``grid.gait.step_length`` or ``points[2].name``.
        expected: What was expected there, in words.
        got: What was found (None: not said).

    Attributes:
        path: The sweep file, as a string.
    """

    def __init__(self, path: object, key: str, expected: str, got: object = None) -> None:
        self.path = str(path)
        super().__init__(key, expected, got)
        self.args = (f"{path}: {self.args[0]}",)


def check_path(sweep: Path, where: str, key: str) -> None:
    """Raise unless ``key`` is a problem key a sweep may set (``where`` names it in the file)."""
    parts = key.split(".")
    ok = (len(parts) == 1 and key in SCALAR_KEYS) or (len(parts) == 2 and parts[1] in TABLE_KEYS.get(parts[0], ()))
    ok = ok or (len(parts) == 3 and parts[0] == "optimise" and parts[1] in PER_JOINT and parts[2] in JOINT_NAMES)
    if ok:
        return
    if parts[0] in TABLE_KEYS and len(parts) == 2:
        expected = f"one of the keys of [{parts[0]}]: " + ", ".join(TABLE_KEYS[parts[0]])
    elif parts[0] == "optimise" and len(parts) == 3 and parts[1] in PER_JOINT:
        expected = f"optimise.{parts[1]}.<joint>, a NAOqi joint name: " + ", ".join(JOINT_NAMES)
    else:
        expected = (
            "a problem key by its dotted path: "
            + ", ".join(SCALAR_KEYS)
            + ", gait.<parameter>, support_polygon.x|y, optimise.<option>, optimise.weights.<joint>, ..."
        )
    raise SweepFileError(sweep, where, expected, "an unknown key")


def flatten(table: dict[str, object], prefix: str = "", ranges: bool = False) -> dict[str, object]:
    """Nested tables -> dotted keys (``[grid.gait]`` or ``gait.step_length = ...`` as well as quoted
    ``"gait.step_length"``); with ``ranges``, a table with ``start`` is a value (a range)."""
    out: dict[str, object] = {}
    for k, v in table.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and not (ranges and "start" in v):
            out.update(flatten(v, key + ".", ranges))
        else:
            out[key] = v
    return out


def _round(x: float) -> float:
    """12 significant digits: 0.2 * 0.4 is written 0.08, a range's steps come out as typed."""
    return float(f"{x:.12g}")


def _number(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def axis_values(sweep: Path, key: str, value: object) -> tuple[object, ...]:
    where = f"grid.{key}"
    if isinstance(value, dict):
        if set(value) != {"start", "stop", "num"}:
            extra = sorted(set(value) - {"start", "stop", "num"}) or sorted({"start", "stop", "num"} - set(value))
            raise SweepFileError(sweep, where, "a list of values or a range {start, stop, num}", f"keys {extra}")
        start, stop, num = value["start"], value["stop"], value["num"]
        if not isinstance(num, int) or isinstance(num, bool) or num < 1:
            raise SweepFileError(sweep, f"{where}.num", "an integer >= 1", repr(num))
        if _number(start) and _number(stop):
            pairs = [(start, stop)]
        elif isinstance(start, list) and isinstance(stop, list) and len(start) == len(stop) > 0:
            pairs = list(zip(start, stop))
            if not all(_number(a) and _number(b) for a, b in pairs):
                raise SweepFileError(sweep, where, "start and stop: numbers, or lists of numbers", repr(value))
        else:
            raise SweepFileError(
                sweep, where, "start and stop: numbers, or lists of numbers of one length", repr(value)
            )
        steps = [[_round(a + (b - a) * i / (num - 1)) if num > 1 else a for a, b in pairs] for i in range(num)]
        values = [s[0] if _number(start) else s for s in steps]
    elif isinstance(value, list):
        values = value
    else:
        raise SweepFileError(sweep, where, "a list of values or a range {start, stop, num}", repr(value))
    if not values:
        raise SweepFileError(sweep, where, "at least one value (an empty axis has no points)", "[]")
    if any(values.count(v) > 1 for v in values):
        raise SweepFileError(sweep, where, "distinct values", repr(values))
    return tuple(values)


def set_key(data: dict[str, object], key: str, value: object) -> None:
    *tables, leaf = key.split(".")
    d = data
    for t in tables:
        d = d.setdefault(t, {})  # type: ignore[assignment]
        if not isinstance(d, dict):
            raise InputError(key, "a table on the way to the key", repr(d))
    d[leaf] = copy.deepcopy(value)


def get_key(data: dict[str, object], key: str) -> object:
    d: object = data
    for part in key.split("."):
        if not isinstance(d, dict) or part not in d:
            return None
        d = d[part]
    return d
