"""The kernel as compiled C: one library per model, generated once, committed, compiled on first use.

``generate(robot, folder)`` writes one C file per kernel function (:mod:`~naoopt.optimise.kernel`:
``nlp_y0/1`` the outputs, ``nlp_j0/1`` with their Jacobian, ``nlp_gn`` the Gauss-Newton block)
and a ``manifest.json``. For the built-in models they are committed under ``codegen/nlp/<model>/``
(``naoopt codegen --nlp --model <model>``). :func:`functions` compiles them on first use into the
cache (the files in parallel, one gcc per core, ``-O1``: -O2 takes four times as long and runs no
faster here) and loads them. A model without committed sources, or whose sources are stale
(generated from other kernel code or other model parameters), has them generated into the cache
first.

Nothing in the library depends on the gait, the feet, the knots, the weights, the limits or the
ground: those are inputs (see :mod:`~naoopt.optimise.kernel`), so every problem of a model shares it.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from functools import cache
from pathlib import Path

import casadi as ca

from ... import codegen
from ..._files import atomic_folder
from ...errors import CompilerError, InputError
from ...models import Robot
from . import symbolic as kernel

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
    """The hash of the code that generates the kernel, and of CasADi's version."""
    return codegen.generator_hash(GENERATOR_FILES)


def kernel_functions(robot: Robot) -> list[ca.Function]:
    """The kernel's functions as CasADi builds them (symbolic, evaluated by its virtual machine)."""
    out = []
    for step in (0, 1):
        out += [kernel.sample(robot, step), kernel.jacobian(robot, step)]
    return [*out, kernel.gauss_newton()]


def generate(robot: Robot, folder: object) -> Path:
    """Write the kernel's C sources and ``manifest.json`` into ``folder`` (replaced atomically)."""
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
    """Why ``folder`` does not hold the kernel sources of ``robot`` from today's generator,
    unchanged (empty when it does)."""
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
    """Whether ``folder`` holds the kernel sources of ``robot`` from today's generator, unchanged."""
    return not stale(folder, robot)


def sources(robot: Robot) -> Path:
    """The folder of ``robot``'s kernel sources: the committed one when fresh, else generated into
    the cache (once per model and generator)."""
    committed = COMMITTED / robot.name
    if fresh(committed, robot):
        return committed
    cached = codegen.cache_dir() / f"nlp-src-{robot.parameter_hash[:16]}-{generator_hash()}"
    if not fresh(cached, robot):
        generate(robot, cached)
    return cached


def compile_folder(folder: Path, jobs: int | None = None) -> Path:
    """The shared library of a kernel folder, from the cache or compiled into it (each source to an
    object file in parallel, ``jobs`` at a time, default one per core; then linked)."""
    m = json.loads((folder / "manifest.json").read_text())
    h = hashlib.sha256(" ".join(FLAGS).encode())
    for spec in sorted(m["functions"].values(), key=lambda s: s["source"]):
        h.update(spec["sha256"].encode())
    target = codegen.cache_dir() / f"nlp-{m['model']}-{h.hexdigest()[:24]}.so"
    if target.exists():
        return target
    cc = codegen.compiler()
    jobs = jobs or os.cpu_count() or 1
    specs = sorted(m["functions"].values(), key=lambda s: -s["instructions"])  # the largest first
    with tempfile.TemporaryDirectory() as tmp:
        objects = [str(Path(tmp) / (Path(s["source"]).stem + ".o")) for s in specs]
        cmds = [[cc, "-fPIC", *FLAGS, "-c", str(folder / s["source"]), "-o", o] for s, o in zip(specs, objects)]
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            procs = list(pool.map(lambda cmd: subprocess.run(cmd, capture_output=True, text=True), cmds))
        for cmd, proc in zip(cmds, procs):
            if proc.returncode != 0:
                raise CompilerError(f"compiling {cmd[-3]} failed ({' '.join(cmd)}): {proc.stderr.strip()[:2000]}")
        tmp_lib = target.with_name(f".{target.name}.{os.getpid()}.tmp")
        cmd = [cc, "-shared", *objects, "-o", str(tmp_lib), "-lm"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise CompilerError(f"linking the kernel failed ({' '.join(cmd)}): {proc.stderr.strip()[:2000]}")
        os.replace(tmp_lib, target)
    return target


@cache
def functions(robot: Robot) -> dict[str, ca.Function]:
    """The kernel of ``robot`` compiled (see the module docstring), by function name."""
    folder = sources(robot)
    lib = compile_folder(folder)
    names = json.loads((folder / "manifest.json").read_text())["functions"]
    # finite differences only so that CasADi can build its (unused: calc_lam_x, calc_lam_p off)
    # post-processing gradient of an NLP that calls the kernel; the solver uses the exact derivatives
    return {name: ca.external(name, str(lib), {"enable_fd": True}) for name in names}


@cache
def symbolic(robot: Robot) -> dict[str, ca.Function]:
    """The same functions evaluated by CasADi's virtual machine (the ``casadi`` evaluator)."""
    return {f.name(): f for f in kernel_functions(robot)}
