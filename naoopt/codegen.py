"""C code generation of the kinematics and dynamics, compilation, caching and loading.

``generate(robot, out, support)`` writes one C source and header (CasADi's code generator, its
standard calling convention: ``<f>(arg, res, iw, w, mem)``, ``<f>_work``, ``<f>_n_in``,
``<f>_sparsity_in`` ...), a ``manifest.json``, a ``Makefile`` that builds a static and a shared
library and an example program with nothing beyond libm, and ``example.c``. Every C symbol is
prefixed ``naoopt_<model>_`` so two models link into one program.

Thread safety: the generated functions keep no global state besides constant data; each thread
must own its work arrays, ``iw`` of ``sz_iw`` ints and ``w`` of ``sz_w`` doubles as returned by
``<f>_work(&sz_arg, &sz_res, &sz_iw, &sz_w)`` (and ``arg``/``res`` pointer arrays of ``sz_arg``,
``sz_res``), and may then call any function concurrently with other threads.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import shutil
import subprocess
from pathlib import Path

import casadi as ca

from . import dynamics, kinematics
from ._files import atomic_folder
from .errors import CompilerError, InputError, ModelError
from .models import Robot

DEFAULT_FLAGS = ("-O2",)
#: The package files the library's code is generated from (a change makes committed sources stale).
GENERATOR_FILES = (
    "codegen.py",
    "kinematics/dh.py",
    "kinematics/forward.py",
    "kinematics/inverse.py",
    "dynamics/contact.py",
    "dynamics/derivatives.py",
    "dynamics/lagrange.py",
    "dynamics/rnea.py",
    "models/tree.py",
    "_spatial.py",
)
#: Relative tolerance on the numbers of two generated sources that are otherwise the same text.
SOURCE_RTOL = 1e-12
_NUMBER = re.compile(r"(?<![A-Za-z_0-9.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
UNITS = {
    "q": "rad",
    "qd": "rad/s",
    "qdd": "rad/s^2",
    "tau": "N m",
    "T": "4x4 homogeneous transform, m",
    "M": "kg m^2",
    "Cqd": "N m",
    "B": "N m",
    "J": "m/rad (positions), 1 (angles)",
    "r": "m",
    "zmp": "m",
    "fz": "N",
    "com": "m",
    "reach": "m",
    "residual": "rad",
    "hip_yaw_pitch": "rad",
    "dtau": "N m per unit of input",
}


def functions(robot: Robot, support: str = "r_sole") -> tuple[dict[str, ca.Function], dict[str, str]]:
    """The functions of the generated library by package name, and those left out with why."""
    support_fns = {
        "inverse_dynamics": dynamics.inverse(robot, support),
        "mass_matrix": dynamics.mass_matrix(robot, support),
        "bias": dynamics.bias(robot, support),
        "gravity": dynamics.gravity(robot, support),
        "jacobian": dynamics.jacobian(robot, support),
        "zmp": dynamics.zmp(robot, support),
        "com": dynamics.com(robot, support),
    }
    fns = {f"fk_{fr}": kinematics.forward(robot, fr) for fr in ("l_ankle", "r_ankle", "l_sole", "r_sole")}
    for leg in ("left", "right"):
        fns[f"ik_{leg}"] = kinematics.inverse(robot, leg)
        fns[f"ik_{leg}_coupled"] = kinematics.inverse_coupled(robot, leg)
    fns.update(support_fns)
    omitted = {}
    try:
        fns["forward_dynamics"] = dynamics.forward(robot, support)
    except ModelError as exc:
        omitted["forward_dynamics"] = str(exc)
    fns["inverse_dynamics_derivatives"] = dynamics.inverse_derivatives(robot, support)
    return fns, omitted


def _renamed(f: ca.Function, name: str) -> ca.Function:
    ins = [ca.SX.sym(f.name_in(i), f.sparsity_in(i)) for i in range(f.n_in())]
    return ca.Function(name, ins, f.call(ins), f.name_in(), f.name_out(), {"cse": True})


def _io(f: ca.Function, i: int, out: bool) -> dict[str, object]:
    name = f.name_out(i) if out else f.name_in(i)
    shape = [f.size1_out(i), f.size2_out(i)] if out else [f.size1_in(i), f.size2_in(i)]
    return {"name": name, "shape": shape, "units": UNITS.get(name, "")}


def generate(
    robot: Robot,
    out: object,
    support: str = "r_sole",
    compile_library: bool = True,
    flags: tuple[str, ...] = DEFAULT_FLAGS,
) -> Path:
    """Write the C library of ``robot`` into the folder ``out`` (replaced atomically).

    Returns:
        The output folder. It holds ``naoopt_<model>.c/.h``, ``manifest.json``, ``Makefile``,
        ``example.c`` and, with ``compile_library``, the shared library the manifest names.
    """
    if support not in ("r_sole", "l_sole"):
        raise InputError("support", "'r_sole' or 'l_sole'", repr(support))
    out = Path(os.fspath(out))  # type: ignore[arg-type]
    if not out.parent.is_dir():
        raise InputError("out", "a folder whose parent exists", str(out))
    prefix = f"naoopt_{_c_name(robot.name)}_"
    base = prefix.rstrip("_")
    fns, omitted = functions(robot, support)

    def fill(tmp: Path) -> None:
        cg = ca.CodeGenerator(f"{base}.c", {"with_header": True})
        manifest_fns = {}
        for key, f in fns.items():
            g = _renamed(f, prefix + key)
            cg.add(g)
            manifest_fns[key] = {
                "symbol": prefix + key,
                "inputs": [_io(g, i, False) for i in range(g.n_in())],
                "outputs": [_io(g, i, True) for i in range(g.n_out())],
                "instructions": int(g.n_instructions()),
            }
        cg.generate(str(tmp) + "/")
        source = (tmp / f"{base}.c").read_text()
        manifest = {
            "model": robot.name,
            "support": support,
            "library": f"lib{base}.so",
            "static_library": f"lib{base}.a",
            "source": f"{base}.c",
            "header": f"{base}.h",
            "source_sha256": hashlib.sha256(source.encode()).hexdigest(),
            "functions": manifest_fns,
            "omitted": omitted,
            "joint_names": list(robot.joint_names),
            "parameters": _parameters(robot),
            "parameters_sha256": robot.parameter_hash,
            "generator_sha256": generator_hash(GENERATOR_FILES),
            "casadi_version": ca.__version__,
            "flags": list(flags),
        }
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
        (tmp / "Makefile").write_text(makefile(base))
        (tmp / "example.c").write_text(_example(base, prefix))
        if compile_library:
            compile_shared(tmp / f"{base}.c", tmp / manifest["library"], flags)

    atomic_folder(out, fill)
    return out


def generator_hash(files: tuple[str, ...]) -> str:
    """The hash of CasADi's version and of the package files ``files`` (paths below ``naoopt/``):
    what a generated source depends on besides the model."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256(ca.__version__.encode())
    for name in files:
        h.update((root / name).read_bytes())
    return h.hexdigest()[:24]


def stale(folder: object, robot: Robot) -> list[str]:
    """Why the generated folder ``folder`` is not what :func:`generate` writes for ``robot`` today
    (empty when it is fresh), from its manifest alone: the model's identity, the generator's code
    and CasADi's version, and the source's hash. Fast: nothing is generated."""
    path = Path(os.fspath(folder)) / "manifest.json"  # type: ignore[arg-type]
    if not path.is_file():
        return [f"{path} is missing"]
    m = json.loads(path.read_text())
    reasons = []
    if m.get("model") != robot.name:
        reasons.append(f"model {m.get('model')!r}, not {robot.name!r}")
    if m.get("parameters_sha256") != robot.parameter_hash:
        reasons.append("the model's parameters changed (parameters_sha256)")
    if m.get("generator_sha256") != generator_hash(GENERATOR_FILES):
        reasons.append("the generator's code or CasADi's version changed (generator_sha256)")
    source = path.parent / str(m.get("source", ""))
    if not source.is_file() or hashlib.sha256(source.read_bytes()).hexdigest() != m.get("source_sha256"):
        reasons.append(f"{source.name} is not the source the manifest names (source_sha256)")
    return reasons


def same_source(a: str, b: str, rtol: float = SOURCE_RTOL) -> bool:
    """Whether two generated texts are the same but for the last digits of their numbers (each
    pair of numbers within ``rtol`` of each other, relative): the constants of a source computed
    on another machine (another numpy, another libm) differ in the last bits."""
    if a == b:
        return True
    if _NUMBER.sub("#", a) != _NUMBER.sub("#", b):
        return False
    xs, ys = _NUMBER.findall(a), _NUMBER.findall(b)
    return all(x == y or math.isclose(float(x), float(y), rel_tol=rtol, abs_tol=1e-300) for x, y in zip(xs, ys))


def _c_name(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name)


def _parameters(robot: Robot) -> dict[str, object]:
    return {
        "total_mass": robot.total_mass,
        "torso": {"mass": robot.torso.mass, "com": robot.torso.com, "inertia": robot.torso.inertia},
        "joints": [
            {
                "name": j.name,
                "parent": j.parent,
                "xyz": j.placement.xyz,
                "rotation": j.placement.rotation,
                "axis": j.axis,
                "lower": j.lower,
                "upper": j.upper,
                "effort": j.effort,
                "mass": j.body.mass,
                "com": j.body.com,
                "inertia": j.body.inertia,
            }
            for j in robot.joints
        ],
        "frames": [
            {"name": f.name, "parent": f.parent, "xyz": f.placement.xyz, "rotation": f.placement.rotation}
            for f in robot.frames
        ],
    }


def compiler() -> str:
    """The C compiler to use (``$CC``, else ``cc``/``gcc``/``clang`` on the PATH)."""
    for cand in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cand and shutil.which(cand):
            return cand
    raise CompilerError("no C compiler found: install gcc or clang (e.g. 'apt-get install gcc') or set $CC")


def compile_shared(source: Path, target: Path, flags: tuple[str, ...] = DEFAULT_FLAGS) -> Path:
    """Compile ``source`` into the shared library ``target`` (written to a temporary file, then renamed)."""
    tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    cmd = [compiler(), "-fPIC", "-shared", *flags, str(source), "-o", str(tmp), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        tmp.unlink(missing_ok=True)
        raise CompilerError(f"compiling {source.name} failed ({' '.join(cmd)}): {proc.stderr.strip()[:2000]}")
    os.replace(tmp, target)
    return target


def cache_dir() -> Path:
    """Where compiled libraries are cached: ``$NAOOPT_CACHE`` or ``~/.cache/naoopt``."""
    path = Path(os.environ.get("NAOOPT_CACHE") or Path.home() / ".cache" / "naoopt")
    path.mkdir(parents=True, exist_ok=True)
    return path


def compiled(source: Path, flags: tuple[str, ...] = DEFAULT_FLAGS) -> Path:
    """The shared library of ``source`` compiled with ``flags``, from the cache (keyed by the hash
    of the source text and the flags) or compiled into it."""
    key = hashlib.sha256(source.read_bytes() + "\0".join(flags).encode()).hexdigest()[:24]
    target = cache_dir() / f"{source.stem}-{key}.so"
    if not target.exists():
        compile_shared(source, target, flags)
    return target


def load(folder: object, flags: tuple[str, ...] | None = None, fallback: bool = True) -> dict[str, ca.Function]:
    """The compiled functions of a generated folder, by package name, as ``casadi.external``.

    The library the manifest names is used when it was built from the folder's source with
    the same flags; otherwise the source is compiled into the cache. Without a C compiler, and
    with ``fallback``, the symbolic functions are rebuilt and evaluated by CasADi instead (only
    for a built-in model whose parameters match the manifest's hash).
    """
    folder = Path(os.fspath(folder)).resolve()  # type: ignore[arg-type]
    path = folder / "manifest.json"
    if not path.is_file():
        raise InputError("folder", "a folder written by 'naoopt codegen' (with a manifest.json)", str(folder))
    manifest = json.loads(path.read_text())
    source = folder / manifest["source"]
    flags = tuple(manifest.get("flags", DEFAULT_FLAGS)) if flags is None else tuple(flags)
    lib = folder / manifest["library"]
    try:
        fresh = (
            lib.exists()
            and flags == tuple(manifest.get("flags", ()))
            and hashlib.sha256(source.read_bytes()).hexdigest() == manifest["source_sha256"]
            and lib.stat().st_mtime >= source.stat().st_mtime
        )
        lib = lib if fresh else compiled(source, flags)
    except CompilerError:
        if not fallback:
            raise
        return _symbolic_fallback(manifest)
    return {key: ca.external(spec["symbol"], str(lib)) for key, spec in manifest["functions"].items()}


def _symbolic_fallback(manifest: dict[str, object]) -> dict[str, ca.Function]:
    from . import models

    robot = models.load(str(manifest["model"])) if manifest["model"] in models.BUILTIN else None
    if robot is None or robot.parameter_hash != manifest["parameters_sha256"]:
        raise CompilerError("no C compiler, and the folder's model is not a built-in one to rebuild: install gcc")
    fns, _ = functions(robot, str(manifest["support"]))
    return fns


def makefile(base: str) -> str:
    """The Makefile of a generated C pair ``<base>.c``/``.h`` with an ``example.c`` (static and shared library)."""
    return f"""# Builds lib{base}.a, lib{base}.so and the example program; needs only a C compiler and libm.
CC ?= cc
CFLAGS ?= -O2
all: lib{base}.a lib{base}.so example

{base}.o: {base}.c {base}.h
\t$(CC) $(CFLAGS) -fPIC -c {base}.c -o $@

lib{base}.a: {base}.o
\t$(AR) rcs $@ $^

lib{base}.so: {base}.c {base}.h
\t$(CC) $(CFLAGS) -fPIC -shared {base}.c -o $@ -lm

example: example.c lib{base}.a
\t$(CC) $(CFLAGS) example.c lib{base}.a -o $@ -lm

clean:
\trm -f {base}.o lib{base}.a lib{base}.so example

.PHONY: all clean
"""


def _example(base: str, prefix: str) -> str:
    return f"""/* Calls the generated inverse dynamics and the left-leg IK, and prints the results.
   Work arrays are allocated per call here; a multi-threaded program gives each thread its own. */
#include <stdio.h>
#include <stdlib.h>
#include "{base}.h"

typedef int (*fn_t)(const casadi_real**, casadi_real**, casadi_int*, casadi_real*, int);
typedef int (*work_t)(casadi_int*, casadi_int*, casadi_int*, casadi_int*);

static int call(fn_t f, work_t work, const casadi_real** arg, casadi_real** res) {{
  casadi_int sz_arg, sz_res, sz_iw, sz_w;
  work(&sz_arg, &sz_res, &sz_iw, &sz_w);
  casadi_int* iw = malloc(sizeof(casadi_int) * (sz_iw + 1));
  casadi_real* w = malloc(sizeof(casadi_real) * (sz_w + 1));
  int flag = f(arg, res, iw, w, 0);
  free(iw);
  free(w);
  return flag;
}}

int main(void) {{
  casadi_real q[12] = {{0}}, qd[12] = {{0}}, qdd[12] = {{0}}, tau[12], T[16], qleg[6], reach;
  int i;
  for (i = 0; i < 12; ++i) {{ q[i] = 0.05 * (i + 1) - 0.3; qd[i] = 0.1 * i - 0.5; qdd[i] = 0.2 - 0.03 * i; }}
  q[3] = 0.9; q[9] = 0.9;
  const casadi_real* a_id[3] = {{q, qd, qdd}};
  casadi_real* r_id[1] = {{tau}};
  if (call({prefix}inverse_dynamics, {prefix}inverse_dynamics_work, a_id, r_id)) return 1;
  printf("tau");
  for (i = 0; i < 12; ++i) printf(" %.17g", tau[i]);
  printf("\\n");
  const casadi_real* a_fk[1] = {{q}};
  casadi_real* r_fk[1] = {{T}};
  if (call({prefix}fk_l_sole, {prefix}fk_l_sole_work, a_fk, r_fk)) return 1;
  const casadi_real* a_ik[1] = {{T}};
  casadi_real* r_ik[2] = {{qleg, &reach}};
  if (call({prefix}ik_left, {prefix}ik_left_work, a_ik, r_ik)) return 1;
  printf("ik_left");
  for (i = 0; i < 6; ++i) printf(" %.17g", qleg[i]);
  printf("\\nreach %.17g\\n", reach);
  return 0;
}}
"""
