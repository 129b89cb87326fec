"""Canonical numbers for identities (internal): hashes that do not depend on the last bit.

A model's or a problem's identity (:attr:`naoopt.models.Robot.parameter_hash`, the results and
sweep keys) must be the same on every machine, while the last bits of computed numbers (a lumped
inertia, a scaled spline slope) depend on the numpy build and the order of summation. The rule:

- every float is rounded to :data:`DIGITS` significant digits (``float(f"{x:.12g}")``);
- a float whose magnitude is below :data:`ZERO` (1e-15) is 0, and ``-0.0`` is ``0.0``;
- ``inf``, ``-inf`` and ``nan`` are kept as the strings ``"inf"``, ``"-inf"``, ``"nan"``.

Two numbers that differ by a relative 1e-11 or more always get different canonical forms;
rounding residue (a relative 1e-16) never does, except for a number that sits within a few ulp of
a 12-digit rounding boundary (a chance of about 1e-4 per computed number: data typed in, as every
built-in model's, is far from one).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from pathlib import PurePath

#: Significant digits kept of every float.
DIGITS = 12
#: Magnitudes below this are zero (residue of sums of numbers of order 1).
ZERO = 1e-15


def number(x: float) -> float | str:
    """The canonical form of one float (see the module docstring)."""
    x = float(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if abs(x) < ZERO:
        return 0.0
    return float(f"{x:.{DIGITS}g}") + 0.0  # + 0.0 turns -0.0 into 0.0


def canonical(value: object) -> object:
    """``value`` as JSON-able data with every float canonical: dataclasses as dicts of their
    fields, tuples as lists, paths as strings; numpy scalars and arrays as numbers and lists."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return number(value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {str(k): canonical(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [canonical(v) for v in value]
    if isinstance(value, PurePath):
        return str(value)
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return canonical(value.tolist())
    raise TypeError(f"no canonical form for {type(value).__name__}")


def digest(value: object) -> str:
    """SHA-256 (hex) of the canonical JSON of ``value`` (keys sorted)."""
    text = json.dumps(canonical(value), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


__all__ = ["DIGITS", "ZERO", "canonical", "digest", "number"]
