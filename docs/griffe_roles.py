"""A griffe extension for the API reference: the package's docstrings cross-reference with Sphinx
roles (:class:`~naoopt.gait.Problem`, :mod:`naoopt.gait.splines`, ...), which Markdown would print
as they are. This rewrites each role as inline code (``Problem``, ``naoopt.gait.splines``: the last
part only where the target starts with ``~``, as Sphinx shows it). Only the rendered text changes;
the package's sources are not touched. Loaded by ``mkdocs.yml`` (``extensions:`` of the python handler).
"""

from __future__ import annotations

import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:py:)?(?:class|func|meth|mod|data|attr|exc|obj|const):`(~?)([^`<]+?)(?:\s*<([^`>]+)>)?`")


def _code(match: re.Match[str]) -> str:
    tilde, text, target = match.group(1), match.group(2).strip(), match.group(3)
    if target:  # :class:`text <target>`
        return f"`{text}`"
    return f"`{text.rsplit('.', 1)[-1] if tilde else text}`"


class SphinxRoles(griffe.Extension):
    """Sphinx cross-reference roles in docstrings shown as inline code."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        if obj.docstring is not None and ":" in obj.docstring.value:
            obj.docstring.value = ROLE.sub(_code, obj.docstring.value)
