"""C code generation of the kinematics and dynamics, compilation, caching and loading.

:func:`generate` writes a model's functions as one plain C library (CasADi's calling convention,
every symbol prefixed ``naoopt_<model>_``) with its manifest; :func:`load` compiles and loads it.
The files, the calling convention and thread safety: the Code generation page of the documentation.
"""

from __future__ import annotations

import ast
import hashlib
import io
import json
import math
import os
import re
import tokenize
from pathlib import Path

import casadi as ca

from . import dynamics, kinematics, toolchain
from ._files import atomic_folder
from .errors import CompilerError, InputError, ModelError
from .models import Robot

#: The compiler flags of the generated library unless others are given.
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
#: The units of the functions' inputs and outputs by name, as ``manifest.json`` gives them.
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
    """The functions of the generated library by package name, and those left out with why.

    Args:
        robot: The model (:class:`naoopt.models.Robot`), with masses and NAO's leg structure.
        support: The sole on the ground, ``"r_sole"`` or ``"l_sole"``: the frame the dynamics,
            the Jacobian, the ZMP and the CoM are expressed in (the kinematics are in the torso
            frame whatever the support).

    Returns:
        ``(functions, omitted)``. ``functions`` maps ``fk_l_ankle``, ``fk_r_ankle``, ``fk_l_sole``,
            ``fk_r_sole``, ``ik_left``, ``ik_left_coupled``, ``ik_right``, ``ik_right_coupled``,
            ``inverse_dynamics``, ``mass_matrix``, ``bias``, ``gravity``, ``jacobian``, ``zmp``,
            ``com``, ``forward_dynamics`` and ``inverse_dynamics_derivatives`` to their symbolic
            ``casadi.Function`` (inputs and outputs named as in :data:`UNITS`; joint vectors of 12
            in ``joint_names`` order). ``omitted`` maps a function left out to why:
            ``forward_dynamics`` where the mass matrix is singular in this support (the paper's
            model, whose swing ankle moves no inertia); empty otherwise.

    Raises:
        ModelError: ``robot`` is not a model, has no masses, or its legs are not NAO's (the
            closed-form IK).
        UnknownNameError: ``support`` is not ``"r_sole"`` or ``"l_sole"``.
    """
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

    The folder is built beside ``out`` and swapped into place, so a failure leaves an earlier
    one as it was. ``manifest.json`` names the files, each function's C symbol, inputs and
    outputs (name, shape, units) and instruction count, the functions left out and why
    (:func:`functions`), the joint names, the model's parameters and their hash
    (``parameters_sha256``), the hashes of the source and of the generator
    (:func:`generator_hash`), CasADi's version and the flags. The C base name is
    ``naoopt_<model>``, every character of the model's name other than a letter or a digit made
    ``_``.

    Args:
        robot: The model (:class:`naoopt.models.Robot`).
        out: The folder to write (a path); its parent must exist.
        support: The sole on the ground for the dynamics, ``"r_sole"`` or ``"l_sole"``.
        compile_library: Also compile the shared library ``lib<base>.so`` into the folder (needs a
            C compiler); False writes the sources only, as for the committed ``codegen/<model>/``.
        flags: The compiler flags of the shared library, recorded in the manifest.

    Returns:
        The output folder. It holds ``naoopt_<model>.c/.h``, ``manifest.json``, ``Makefile``,
            ``example.c`` and, with ``compile_library``, the shared library the manifest names.

    Raises:
        InputError: ``support`` is not a sole, or the parent of ``out`` is not a folder.
        ModelError: The model lacks what the functions need (see :func:`functions`).
        CompilerError: With ``compile_library``: no C compiler, or the compilation failed
            (``out`` is then left as it was).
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


def code_text(path: Path) -> str:
    """The code of a Python file without its docstrings, comments and layout: its tokens, one
    space apart (so that editing a docstring or a comment does not make generated sources stale).

    Args:
        path: A Python source file.

    Returns:
        The text of its code tokens.
    """
    text = path.read_text()
    docs: set[tuple[int, int]] = set()
    for node in ast.walk(ast.parse(text)):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            value = body[0].value
            if isinstance(value, ast.Constant) and isinstance(value.value, str):
                docs.add((value.lineno, value.col_offset))
    skip = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT, tokenize.ENCODING}
    kept = [
        tok.string
        for tok in tokenize.generate_tokens(io.StringIO(text).readline)
        if tok.type not in skip and not (tok.type == tokenize.STRING and tok.start in docs)
    ]
    return " ".join(kept)


def generator_hash(files: tuple[str, ...]) -> str:
    """The hash of what a generated source depends on besides the model.

    Args:
        files: Package files (paths below ``naoopt/``) the source is generated from.

    Returns:
        24 hexadecimal digits of the SHA-256 of CasADi's version and the files' code
            (:func:`code_text`: docstrings and comments left out).
    """
    root = Path(__file__).resolve().parent
    h = hashlib.sha256(ca.__version__.encode())
    for name in files:
        h.update(code_text(root / name).encode())
    return h.hexdigest()[:24]


def stale(folder: object, robot: Robot) -> list[str]:
    """Why a generated folder is not what :func:`generate` writes for ``robot`` today.

    Read from the folder's manifest alone (fast: nothing is generated): the model's name and
    identity (``parameters_sha256``), the generator's code and CasADi's version
    (``generator_sha256``, :func:`generator_hash`) and the source's hash (``source_sha256``). The
    support and the flags are not compared.

    Args:
        folder: A folder written by :func:`generate` (a path).
        robot: The model it should be the library of (:class:`naoopt.models.Robot`).

    Returns:
        One sentence per reason (a missing ``manifest.json``, another model, changed parameters, a
            changed generator, a source missing or not the one the manifest names); empty when the
            folder is fresh.
    """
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
    """Whether two generated texts are the same but for the last digits of their numbers.

    The constants of a source computed on another machine (another numpy, another libm) differ in
    the last bits; everything else must be the same text.

    Args:
        a: One generated text (e.g. a C source).
        b: The other.
        rtol: The relative tolerance between each pair of numbers (default :data:`SOURCE_RTOL`).

    Returns:
        True where the texts are equal, or equal once every number is masked and each pair of
            numbers, in order, is the same text or within ``rtol`` of each other (relative).
    """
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


#: The compiler, its runs and the cache live in :mod:`naoopt.toolchain`; these names stay here.
compiler = toolchain.compiler
cache_dir = toolchain.cache_dir


def compile_shared(source: Path, target: Path, flags: tuple[str, ...] = DEFAULT_FLAGS) -> Path:
    """Compile ``source`` into the shared library ``target`` (a temporary file, then renamed).

    Args:
        source: The C file.
        target: The shared library to write.
        flags: Compiler flags (default :data:`DEFAULT_FLAGS`).

    Returns:
        ``target``.

    Raises:
        CompilerError: No compiler, or the compilation failed.
    """
    return toolchain.compile_shared(source, target, flags)


def compiled(source: Path, flags: tuple[str, ...] = DEFAULT_FLAGS) -> Path:
    """The shared library of ``source`` compiled with ``flags``, from the cache or compiled into it.

    Args:
        source: The C file.
        flags: Compiler flags (default :data:`DEFAULT_FLAGS`).

    Returns:
        The library in the cache (:func:`cache_dir`), keyed by the source's text and the flags.

    Raises:
        CompilerError: The library is not cached, and there is no compiler or the compilation
            failed.
    """
    return toolchain.cached_shared(source, flags)


def load(folder: object, flags: tuple[str, ...] | None = None, fallback: bool = True) -> dict[str, ca.Function]:
    """The compiled functions of a generated folder, by package name, as ``casadi.external``.

    The library the manifest names is used when it exists, was built with the same flags, is
    not older than the source and the source's hash is the manifest's; otherwise the source is
    compiled into the cache (:func:`compiled`). Without a C compiler, and with ``fallback``, the
    symbolic functions are rebuilt and evaluated by CasADi instead (only for a built-in model
    whose parameters match the manifest's hash).

    Args:
        folder: A folder written by :func:`generate` (``naoopt codegen``), with its
            ``manifest.json``.
        flags: The compiler flags (default: the manifest's).
        fallback: Rebuild the symbolic functions where the library cannot be compiled (no
            compiler, or a failed compilation); False raises instead.

    Returns:
        The functions by package name (the manifest's, as :func:`functions` names them), each a
            ``casadi.external`` of the compiled library; with the fallback, the symbolic
            ``casadi.Function`` of :func:`functions`.

    Raises:
        InputError: ``folder`` has no ``manifest.json``.
        CompilerError: The library had to be compiled and could not be, and ``fallback`` is
            False or the folder's model is not a built-in one with the manifest's parameters.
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
    """The Makefile of a generated C pair ``<base>.c``/``.h`` with an ``example.c``.

    Args:
        base: The C base name, ``naoopt_<model>``.

    Returns:
        The Makefile's text: ``make`` builds the static library ``lib<base>.a``, the shared library
            ``lib<base>.so`` and the ``example`` program with nothing beyond libm; ``make clean``
            removes them; ``CC`` and ``CFLAGS`` (default ``-O2``) may be set.
    """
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
