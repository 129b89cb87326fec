"""The Dask cluster a sweep runs on: a ``LocalCluster`` started for it, or an existing scheduler.

:func:`connect` gives a :class:`Connection` to either, its workers checked to import naoopt before
any point is sent, and closes it (stopping a local cluster) when the sweep ends.
"""

from __future__ import annotations

import logging
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError


@dataclass
class Connection:
    """A connected client: the ``distributed.Client``, what it is connected to, its worker threads."""

    client: object
    description: str
    threads: int
    warnings: list[str]


def cores() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _pythonpath() -> None:
    """Put the folder naoopt was imported from first on ``PYTHONPATH`` (inherited by the workers)."""
    import naoopt

    root = str(Path(naoopt.__file__).resolve().parents[1])
    parts = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    if root not in parts:
        os.environ["PYTHONPATH"] = os.pathsep.join([root, *parts])


def _check_workers(client: object, where: str) -> list[str]:
    from ..optimise.problem import functions as compiled
    from .tasks import worker_info

    try:
        infos = client.run(worker_info)  # type: ignore[attr-defined]
    except Exception as exc:  # whatever the worker raised: its naoopt is missing or broken
        raise InputError(
            where, "workers that can import naoopt (install it on every worker, or set their PYTHONPATH)", str(exc)
        ) from None
    mine = compiled.code_hash()
    other = sorted(w for w, info in infos.items() if info["code"] != mine)
    if other:
        return [f"warning: {len(other)} worker(s) run other naoopt code than this client ({other[0]}, ...)"]
    return []


@contextmanager
def connect(workers: int | None = None, scheduler: str | None = None, tasks: int = 1) -> Iterator[Connection]:
    """A client on a new ``LocalCluster`` (``workers`` processes, default one per core, at most one
    per task) or on the scheduler at ``scheduler`` (``tcp://HOST:PORT``); closed (and the local
    cluster stopped) on exit."""
    import dask
    from distributed import Client, LocalCluster

    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError("--workers", "an integer >= 1", repr(workers))
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(
                "--scheduler", "the address of a running Dask scheduler, tcp://HOST:PORT", f"{scheduler} ({exc})"
            ) from None
        try:
            try:
                client.wait_for_workers(1, timeout=30)
            except TimeoutError:
                raise InputError(
                    "--scheduler", "a scheduler with at least one worker", f"none at {scheduler} within 30 s"
                ) from None
            warnings = _check_workers(client, "--scheduler")
            threads = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values())
            yield Connection(client, f"the cluster at {scheduler} ({threads} worker threads)", threads, warnings)
        finally:
            client.close()
        return
    n = max(1, min(workers or cores(), tasks))
    _pythonpath()
    with (
        tempfile.TemporaryDirectory(prefix="naoopt-dask-") as scratch,
        dask.config.set({"temporary-directory": scratch}),
    ):
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
            local_directory=scratch,
            silence_logs=logging.ERROR,
        )
        try:
            client = Client(cluster)
            try:
                warnings = _check_workers(client, "--workers")
                yield Connection(client, f"a LocalCluster of {n} worker{'s' * (n > 1)} on 127.0.0.1", n, warnings)
            finally:
                client.close()
        finally:
            cluster.close()
