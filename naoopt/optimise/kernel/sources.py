"""The kernel as compiled C: one library per model, generated once, committed, compiled on first use.

:func:`generate` writes its C sources and ``manifest.json`` (committed under ``codegen/nlp/<model>/``
for the built-in models), :func:`functions` compiles them into the cache and loads them, and
:func:`kernel_of` hands them to the solvers. Every problem of a model shares the library.
"""

from __future__ import annotations

import hashlib
import json
import os
from functools import cache
from pathlib import Path

import casadi as ca

from ... import codegen, toolchain
from ..._files import atomic_folder
from ...errors import InputError
from ...models import Robot
from . import symbolic as kernel
from .handle import Kernel

#: The compiler's flags for the kernel's sources (-O1 rather than -O2: see the benchmarks page).
FLAGS = ("-O1",)
#: The package files the kernel's code is generated from (a change makes committed sources stale).
GENERATOR_FILES = (
    "optimise/kernel/symbolic.py",
    "dynamics/rnea.py",
    "dynamics/contact.py",
    "kinematics/inverse.py",
    "_spatial.py",
)
#: Where the built-in models' generated kernels are committed.
COMMITTED = Path(__file__).resolve().parents[3] / "codegen" / "nlp"


def generator_hash() -> str:
    """The hash of the code that generates the kernel, and of CasADi's version.

    Returns:
        24 hexadecimal digits (:func:`naoopt.codegen.generator_hash` of :data:`GENERATOR_FILES`:
            their code without docstrings and comments).
    """
    return codegen.generator_hash(GENERATOR_FILES)


def kernel_functions(robot: Robot) -> list[ca.Function]:
    """The kernel's functions as CasADi builds them (symbolic, evaluated by its virtual machine).

    Args:
        robot: The model.

    Returns:
        ``nlp_y0``, ``nlp_j0``, ``nlp_y1``, ``nlp_j1`` (:func:`~naoopt.optimise.kernel.symbolic.sample`
            and :func:`~naoopt.optimise.kernel.symbolic.jacobian` of each stance) and ``nlp_gn``
            (:func:`~naoopt.optimise.kernel.symbolic.gauss_newton`), in this order.
    """
    out = []
    for step in (0, 1):
        out += [kernel.sample(robot, step), kernel.jacobian(robot, step)]
    return [*out, kernel.gauss_newton()]


def generate(robot: Robot, folder: object) -> Path:
    """Write the kernel's C sources and ``manifest.json`` into ``folder`` (replaced atomically).

    One C file per function of :func:`kernel_functions`; the manifest names the model, its
    ``parameters_sha256``, the ``generator_sha256`` (:func:`generator_hash`), CasADi's version, the
    flags and, per function, its source, SHA-256, instruction count, inputs and outputs.

    Args:
        robot: The model.
        folder: The folder to write (a path; its parent must exist). An existing one is replaced.

    Returns:
        The folder's path.

    Raises:
        InputError: The folder's parent does not exist.
    """
    out = Path(os.fspath(folder))  # type: ignore[arg-type]
    if not out.parent.is_dir():
        raise InputError("out", "a folder whose parent exists", str(out))

    def fill(tmp: Path) -> None:
        files = {}
        for f in kernel_functions(robot):
            cg = ca.CodeGenerator(f"{f.name()}.c", {"with_header": False})
            cg.add(f)
            cg.generate(str(tmp) + "/")
            files[f.name()] = {
                "source": f"{f.name()}.c",
                "sha256": hashlib.sha256((tmp / f"{f.name()}.c").read_bytes()).hexdigest(),
                "instructions": int(f.n_instructions()),
                "inputs": f.name_in(),
                "outputs": f.name_out(),
            }
        manifest = {
            "model": robot.name,
            "parameters_sha256": robot.parameter_hash,
            "generator_sha256": generator_hash(),
            "casadi": ca.__version__,
            "flags": list(FLAGS),
            "functions": files,
        }
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")

    atomic_folder(out, fill)
    return out


def stale(folder: Path, robot: Robot) -> list[str]:
    """Why ``folder`` does not hold the kernel sources of ``robot`` from today's generator, unchanged.

    Read from the manifest and the sources' hashes (nothing is generated).

    Args:
        folder: A folder written by :func:`generate`.
        robot: The model it should hold the kernel of.

    Returns:
        One sentence per reason (a missing ``manifest.json``, changed model parameters, a changed
            generator or CasADi version, a source that is missing or not the one the manifest names);
            empty when the sources are fresh.
    """
    path = folder / "manifest.json"
    if not path.is_file():
        return [f"{path} is missing"]
    m = json.loads(path.read_text())
    reasons = []
    if m.get("parameters_sha256") != robot.parameter_hash:
        reasons.append("the model's parameters changed (parameters_sha256)")
    if m.get("generator_sha256") != generator_hash():
        reasons.append("the kernel's code or CasADi's version changed (generator_sha256)")
    for spec in m.get("functions", {}).values():
        src = folder / spec["source"]
        if not src.is_file() or hashlib.sha256(src.read_bytes()).hexdigest() != spec["sha256"]:
            reasons.append(f"{spec['source']} is not the source the manifest names")
    return reasons


def fresh(folder: Path, robot: Robot) -> bool:
    """Whether ``folder`` holds the kernel sources of ``robot`` from today's generator, unchanged.

    Args:
        folder: A folder written by :func:`generate`.
        robot: The model.

    Returns:
        True where :func:`stale` finds no reason.
    """
    return not stale(folder, robot)


def sources(robot: Robot) -> Path:
    """The folder of a model's kernel sources: the committed one when fresh, else the cache's.

    A model without committed sources, or whose committed sources are stale (generated from other
    kernel code or other model parameters), has them generated into the cache first (once per
    model and generator).

    Args:
        robot: The model.

    Returns:
        ``codegen/nlp/<model>/``, or ``nlp-src-<parameters>-<generator>`` in the cache
            (:func:`naoopt.toolchain.cache_dir`).
    """
    committed = COMMITTED / robot.name
    if fresh(committed, robot):
        return committed
    cached = toolchain.cache_dir() / f"nlp-src-{robot.parameter_hash[:16]}-{generator_hash()}"
    if not fresh(cached, robot):
        generate(robot, cached)
    return cached


def compile_folder(folder: Path, jobs: int | None = None) -> Path:
    """The shared library of a kernel folder, from the cache or compiled into it.

    Each source is compiled to an object file with :data:`FLAGS`, in parallel, the largest first,
    then they are linked. The library is named by the model, the flags and the sources' hashes, so
    a compiled one is reused by any folder with the same sources.

    Args:
        folder: A folder written by :func:`generate` (its ``manifest.json`` is read).
        jobs: Compilations at a time (default: one per core).

    Returns:
        The path of the shared library in the cache.

    Raises:
        CompilerError: No C compiler, or a compilation or the link failed.
    """
    m = json.loads((folder / "manifest.json").read_text())
    h = hashlib.sha256(" ".join(FLAGS).encode())
    for spec in sorted(m["functions"].values(), key=lambda s: s["source"]):
        h.update(spec["sha256"].encode())
    target = toolchain.cache_dir() / f"nlp-{m['model']}-{h.hexdigest()[:24]}.so"
    if target.exists():
        return target
    specs = sorted(m["functions"].values(), key=lambda s: -s["instructions"])  # the largest first
    return toolchain.link_shared([folder / s["source"] for s in specs], target, FLAGS, jobs)


@cache
def functions(robot: Robot) -> dict[str, ca.Function]:
    """The kernel of a model compiled, by function name (built once per model and process).

    The sources (:func:`sources`) are compiled into the cache on first use (:func:`compile_folder`)
    and loaded as CasADi external functions.

    Args:
        robot: The model.

    Returns:
        ``nlp_y0``, ``nlp_y1``, ``nlp_j0``, ``nlp_j1`` and ``nlp_gn`` (as :func:`kernel_functions`)
            as ``casadi.Function`` objects of the compiled library.

    Raises:
        CompilerError: No C compiler, or compiling the sources failed.
    """
    folder = sources(robot)
    lib = compile_folder(folder)
    names = json.loads((folder / "manifest.json").read_text())["functions"]
    # finite differences only so that CasADi can build its (unused: calc_lam_x, calc_lam_p off)
    # post-processing gradient of an NLP that calls the kernel; the solver uses the exact derivatives
    return {name: ca.external(name, str(lib), {"enable_fd": True}) for name in names}


@cache
def symbolic(robot: Robot) -> dict[str, ca.Function]:
    """The same functions evaluated by CasADi's virtual machine (the ``casadi`` evaluator).

    Args:
        robot: The model.

    Returns:
        The functions of :func:`kernel_functions` by name (built once per model and process).
    """
    return {f.name(): f for f in kernel_functions(robot)}


#: How a kernel is evaluated: the compiled C library, or CasADi's virtual machine (the reference).
EVALUATORS = ("compiled", "casadi")


@cache
def kernel_of(robot: Robot, evaluator: str = "compiled") -> Kernel:
    """The kernel of ``robot`` as ``evaluator`` computes it (built once per model and evaluator).

    Args:
        robot: The model.
        evaluator: ``"compiled"`` (default: the C library, compiled into the cache on first use:
            :func:`functions`) or ``"casadi"`` (CasADi's virtual machine: :func:`symbolic`).

    Returns:
        The :class:`Kernel` a solver evaluates.

    Raises:
        InputError: An unknown evaluator.
        CompilerError: The compiled evaluator, and compiling its sources failed.
    """
    if evaluator not in EVALUATORS:
        raise InputError("evaluator", " or ".join(repr(e) for e in EVALUATORS), repr(evaluator))
    fns = functions(robot) if evaluator == "compiled" else symbolic(robot)
    return Kernel(robot.name, evaluator, f"{robot.parameter_hash}-{evaluator}", fns)
