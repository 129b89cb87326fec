"""The outcome of a solve: the :class:`~.result.Result` and its dense re-check (:mod:`~.verification`)."""

from __future__ import annotations

from .result import Result
from .verification import VERIFY_FACTOR, dense_failures, verify

__all__ = ["VERIFY_FACTOR", "Result", "dense_failures", "verify"]
