"""The documented API's docstrings describe their arguments (Google style, read with ``inspect``).

The documented API is every name of each stage's ``__all__`` (``naoopt.codegen``: its public
functions): each function, and each public method a documented class defines, lists every
parameter under ``Args:`` and has a ``Returns:`` section unless it returns None; each class lists
its constructor's parameters under ``Args:`` or ``Attributes:`` (a dataclass's fields).
"""

from __future__ import annotations

import importlib
import inspect
import re
from collections.abc import Iterator

import pytest

import naoopt

SECTIONS = "Args|Arguments|Returns|Yields|Raises|Attributes|Example|Examples|Note|Notes|Warning|See Also"


def _section(doc: str, names: str) -> str | None:
    """The text of the first section headed by one of ``names`` (a regex alternation), or None."""
    m = re.search(rf"^\s*(?:{names}):\s*$(.*?)(?=^\s*(?:{SECTIONS}):\s*$|\Z)", doc, re.S | re.M)
    return None if m is None else m.group(1)


def _missing(section: str | None, params: list[str]) -> list[str]:
    if section is None:
        return params
    return [p for p in params if not re.search(rf"^\s+\*{{0,2}}{re.escape(p)}\s*(\([^)]*\))?:", section, re.M)]


def _documented() -> Iterator[tuple[str, object]]:
    for stage in naoopt.STAGES:
        mod = importlib.import_module(f"naoopt.{stage}")
        names = getattr(mod, "__all__", None)
        if names is None:  # naoopt.codegen: a module of functions
            names = [n for n, v in vars(mod).items() if inspect.isfunction(v) and v.__module__ == mod.__name__]
            names = [n for n in names if not n.startswith("_")]
        for name in names:
            obj = getattr(mod, name)
            if inspect.isfunction(obj) or (inspect.isclass(obj) and obj.__module__.startswith("naoopt")):
                yield f"naoopt.{stage}.{name}", obj
            if inspect.isclass(obj) and obj.__module__.startswith("naoopt"):
                for key, member in vars(obj).items():
                    if not key.startswith("_") and (inspect.isfunction(member) or isinstance(member, classmethod)):
                        yield f"naoopt.{stage}.{name}.{key}", getattr(obj, key)


def _params(fn: object) -> list[str]:
    sig = inspect.signature(fn)  # type: ignore[arg-type]
    return [p for p in sig.parameters if p not in ("self", "cls")]


def _returns_something(fn: object) -> bool:
    ann = inspect.signature(fn).return_annotation  # type: ignore[arg-type]
    return ann not in (None, "None", inspect.Signature.empty)


DOCUMENTED = sorted(dict(_documented()).items())


@pytest.mark.parametrize("name, obj", DOCUMENTED, ids=[n for n, _ in DOCUMENTED])
def test_the_docstring_describes_every_argument(name: str, obj: object) -> None:
    doc = inspect.getdoc(obj) or ""
    assert doc.strip(), f"{name}: no docstring"
    if inspect.isclass(obj):
        params = _params(obj)
        section = _section(doc, "Args|Attributes")
        missing = _missing(section, params)
        if missing and obj.__init__ is not object.__init__:  # or in the constructor's own docstring
            missing = _missing(_section(inspect.getdoc(obj.__init__) or "", "Args"), missing)
        assert not missing, f"{name}: Args:/Attributes: lacks {missing}"
        return
    missing = _missing(_section(doc, "Args|Arguments"), _params(obj))
    assert not missing, f"{name}: Args: lacks {missing}"
    if _returns_something(obj):
        assert _section(doc, "Returns|Yields") is not None, f"{name}: no Returns: section"


def test_the_check_can_fail() -> None:
    def f(a: int, b: int) -> int:
        """Adds.

        Args:
            a: One number.
        """
        return a + b

    assert _missing(_section(inspect.getdoc(f) or "", "Args"), _params(f)) == ["b"]
    assert _section(inspect.getdoc(f) or "", "Returns") is None
    assert len(DOCUMENTED) > 100  # the documented API was found
