"""The C toolchain (internal): the compiler, its runs, the cache of compiled libraries.

Every compiler run of the package goes through here: the generated C library
(:mod:`naoopt.codegen`), the optimiser's kernel (:mod:`naoopt.optimise.kernel.sources`) and the
benchmarks' programs (:mod:`naoopt.bench.codegen`).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .errors import CompilerError


def compiler() -> str:
    """The C compiler to use.

    Returns:
        ``$CC``, else the first of ``cc``, ``gcc``, ``clang`` on the ``PATH``.

    Raises:
        CompilerError: None is found.
    """
    for cand in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cand and shutil.which(cand):
            return cand
    raise CompilerError("no C compiler found: install gcc or clang (e.g. 'apt-get install gcc') or set $CC")


def cache_dir() -> Path:
    """Where compiled libraries are cached (created if missing).

    Returns:
        ``$NAOOPT_CACHE``, else ``~/.cache/naoopt``.
    """
    path = Path(os.environ.get("NAOOPT_CACHE") or Path.home() / ".cache" / "naoopt")
    path.mkdir(parents=True, exist_ok=True)
    return path


def run(cmd: list[str], what: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run a compiler (or linker) command.

    Args:
        cmd: The command and its arguments.
        what: What it does, for the error message (e.g. ``"compiling loops.c"``).
        cwd: The folder to run it in (default: the current one).

    Returns:
        The finished process (its output captured as text).

    Raises:
        CompilerError: The command failed; the message holds it and the first 3,000 characters
            of its standard error.
    """
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if proc.returncode != 0:
        raise CompilerError(f"{what} failed ({' '.join(cmd)}): {proc.stderr.strip()[:3000]}")
    return proc


def _into_place(target: Path, build: Callable[[Path], object]) -> Path:
    """Run ``build(tmp)`` to write a temporary file beside ``target``, then rename it over ``target``."""
    tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    try:
        build(tmp)
        os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)
    return target


def compile_shared(source: Path, target: Path, flags: tuple[str, ...] = ("-O2",)) -> Path:
    """Compile one C source into a shared library.

    Args:
        source: The C file.
        target: The shared library to write (written to a temporary file, then renamed).
        flags: Compiler flags.

    Returns:
        ``target``.

    Raises:
        CompilerError: No compiler, or the compilation failed.
    """
    cc = compiler()
    return _into_place(
        target,
        lambda tmp: run(
            [cc, "-fPIC", "-shared", *flags, str(source), "-o", str(tmp), "-lm"], f"compiling {source.name}"
        ),
    )


def cached_shared(source: Path, flags: tuple[str, ...] = ("-O2",)) -> Path:
    """The shared library of ``source`` compiled with ``flags``, from the cache or compiled into it.

    Args:
        source: The C file.
        flags: Compiler flags.

    Returns:
        The library in :func:`cache_dir`, keyed by the hash of the source's text and the flags.
    """
    key = hashlib.sha256(source.read_bytes() + "\0".join(flags).encode()).hexdigest()[:24]
    target = cache_dir() / f"{source.stem}-{key}.so"
    return target if target.exists() else compile_shared(source, target, flags)


def link_shared(sources: list[Path], target: Path, flags: tuple[str, ...], jobs: int | None = None) -> Path:
    """Compile several C sources to object files in parallel, then link them into one shared library.

    Args:
        sources: The C files (compiled in this order; give the largest first).
        target: The shared library to write (a temporary file, then renamed).
        flags: Compiler flags of each compilation.
        jobs: Compilations at a time (default: one per core).

    Returns:
        ``target``.

    Raises:
        CompilerError: No compiler, or a compilation or the link failed.
    """
    cc = compiler()
    with tempfile.TemporaryDirectory() as tmp:
        objects = [str(Path(tmp) / f"{k}-{s.stem}.o") for k, s in enumerate(sources)]
        cmds = [[cc, "-fPIC", *flags, "-c", str(s), "-o", o] for s, o in zip(sources, objects)]
        with ThreadPoolExecutor(max_workers=jobs or os.cpu_count() or 1) as pool:
            list(pool.map(lambda cmd: run(cmd, f"compiling {Path(cmd[-3]).name}"), cmds))
        return _into_place(target, lambda out: run([cc, "-shared", *objects, "-o", str(out), "-lm"], "linking"))


__all__ = ["cache_dir", "cached_shared", "compile_shared", "compiler", "link_shared", "run"]
