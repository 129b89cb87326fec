"""The commands' work: one function per command of ``naoopt``, taking its parsed arguments and
returning its exit code (:mod:`naoopt.cli` parses the arguments and dispatches)."""

from __future__ import annotations
