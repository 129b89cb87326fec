"""What identifies a sweep point: the hash of its whole problem, its folder name, its problem file."""

from __future__ import annotations

import json
import math
import re
import tomllib

from ..gait import Problem
from ..models import Robot
from ..optimise import Settings
from ..results.keys import problem_key


def point_key(problem: Problem, robot: Robot, settings: Settings) -> str:
    """The hash of everything a point's result depends on.

    That is :func:`naoopt.results.keys.problem_key` without the ``[simulate]`` table: the model's
    identity, the sample count, the knee margin, the gait, the support polygon, contact, ground
    and preview options and the checked ``[optimise]`` settings, every float canonical. Not the
    problem's name or path.

    Args:
        problem: The point's checked problem.
        robot: The problem's model, loaded.
        settings: The problem's checked ``[optimise]`` settings (with their defaults).

    Returns:
        The hash, 20 hexadecimal digits.
    """
    return problem_key(problem, robot, settings, simulate=False)[:20]


def _short(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}" if float(f"{value:g}") == value else repr(value)
    if isinstance(value, list | tuple):
        return "_".join(_short(v) for v in value)
    if isinstance(value, dict):
        return "_".join(f"{k}_{_short(v)}" for k, v in value.items())
    text = str(value)
    if "/" in text:  # a URDF path: its stem
        text = text.rsplit("/", 1)[-1].rsplit(".", 1)[0]
    return text


def point_name(params: dict[str, object]) -> str:
    """A folder name from a point's values, e.g. ``step_length_0.05-step_time_0.5``.

    Args:
        params: The point's values by dotted problem key, in the sweep's order.

    Returns:
        ``<label>_<value>`` for each key, joined by ``-``: the label is the key's last part, or its
        whole dotted path (dots as ``_``) where two keys share a last part; a value is written
        shortly (a float as ``%g`` where that is exact, a list's entries joined by ``_``, a file
        path as its stem). Characters other than letters, digits and ``. _ = -`` become ``_``;
        ``point`` if nothing is left.
    """
    last = [k.rsplit(".", 1)[-1] for k in params]
    parts = []
    for key, short, value in zip(params, last, params.values()):
        label = short if last.count(short) == 1 else key.replace(".", "_")
        parts.append(f"{label}_{_short(value)}")
    return re.sub(r"[^A-Za-z0-9._=-]", "_", "-".join(parts)) or "point"


def _toml_key(key: str) -> str:
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return (
            repr(value) if math.isfinite(value) else ("nan" if math.isnan(value) else ("inf" if value > 0 else "-inf"))
        )
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"no TOML form for {type(value).__name__}")


def toml_text(data: dict[str, object], header: str = "") -> str:
    """TOML of a problem file's data (top-level keys, then its tables and their sub-tables).

    Args:
        data: A problem file's data, as :func:`tomllib.loads` returns it (booleans, integers,
            floats, strings, lists and tables).
        header: Text put first (e.g. comment lines); its trailing newlines are dropped.

    Returns:
        The TOML text, ending in a newline. It reads back (:func:`tomllib.loads`) as ``data``
        exactly; checked here.

    Raises:
        TypeError: A value has no TOML form.
        ValueError: The text does not read back as ``data`` (a bug, not an input error).
    """
    lines = [header.rstrip("\n")] if header else []

    def table(path: list[str], tbl: dict[str, object]) -> None:
        if path:
            lines.append(f"\n[{'.'.join(_toml_key(p) for p in path)}]")
        for k, v in tbl.items():
            if not isinstance(v, dict):
                lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
        for k, v in tbl.items():
            if isinstance(v, dict):
                table([*path, k], v)

    table([], data)
    text = "\n".join(lines) + "\n"
    if tomllib.loads(text) != data:
        raise ValueError("the TOML written does not read back as the data")  # a bug, not an input error
    return text
