"""``naoopt bench codegen``: the generated C against Pinocchio's C++, both called in loops from C.

Both programs read the same random states from one file and time each function over all of
them, repeated; the medians (ns per call) and their ratios are printed. Pinocchio's model is
built in C++ with ``addJoint``/``appendBodyToJoint`` from the same re-rooted tree the generated
code comes from (the pip wheel has no URDF headers), with Pinocchio's fastest choices: RX, RY,
RZ joints where an axis allows (its URDF parser's choice) and ``crba`` in ``Convention::WORLD``
(2.1x faster here than its default). Its results are checked against the generated ones before
any time is reported.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

import numpy as np

from . import codegen
from .errors import CompilerError
from .models import Robot

REPEAT = 15
ROUNDS = 5

_C_MAIN = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "%(base)s.h"
typedef int (*fn_t)(const casadi_real**, casadi_real**, casadi_int*, casadi_real*, int);
typedef int (*work_t)(casadi_int*, casadi_int*, casadi_int*, casadi_int*);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
static int cmp(const void* a, const void* b) { double d = *(const double*)a - *(const double*)b; return (d > 0) - (d < 0); }
static double bench(fn_t f, work_t wk, int n_in, const double* in, int stride, int n, double* out, int n_out) {
  casadi_int a, r, iw_n, w_n; wk(&a, &r, &iw_n, &w_n);
  casadi_int* iw = malloc(sizeof(casadi_int) * (iw_n + 1)); double* w = malloc(sizeof(double) * (w_n + 1));
  double times[%(repeat)d]; const double* arg[4]; double* res[2];
  for (int rep = 0; rep < %(repeat)d; ++rep) {
    double t0 = now();
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < n_in; ++i) arg[i] = in + k * stride + 12 * i;
      res[0] = out + (k %% 8) * n_out; res[1] = out + (k %% 8) * n_out + n_out - 1;
      f(arg, res, iw, w, 0);
    }
    times[rep] = (now() - t0) / n * 1e9;
  }
  qsort(times, %(repeat)d, sizeof(double), cmp); free(iw); free(w);
  return times[%(repeat)d / 2];
}
int main(int argc, char** argv) {
  int n; FILE* f = fopen(argv[1], "r"); if (fscanf(f, "%%d", &n) != 1) return 1;
  double* x = malloc(sizeof(double) * n * 36); double* T = malloc(sizeof(double) * n * 16);
  for (int i = 0; i < n * 36; ++i) if (fscanf(f, "%%lf", x + i) != 1) return 1;
  for (int i = 0; i < n * 16; ++i) if (fscanf(f, "%%lf", T + i) != 1) return 1;
  fclose(f);
  static double out[8 * 12 * 36 + 8];
  double tau0[12];
  const double* a0[3] = {x, x + 12, x + 24}; double* r0[1] = {tau0};
  casadi_int sa, sr, si, sw; %(p)sinverse_dynamics_work(&sa, &sr, &si, &sw);
  casadi_int* iw = malloc(sizeof(casadi_int) * (si + 1)); double* w = malloc(sizeof(double) * (sw + 1));
  %(p)sinverse_dynamics(a0, r0, iw, w, 0);
  printf("check");
  for (int i = 0; i < 12; ++i) printf(" %%.17g", tau0[i]);
  printf("\n");
  printf("inverse_dynamics %%.1f\n", bench(%(p)sinverse_dynamics, %(p)sinverse_dynamics_work, 3, x, 36, n, out, 12));
  printf("mass_matrix %%.1f\n", bench(%(p)smass_matrix, %(p)smass_matrix_work, 1, x, 36, n, out, 144));
  printf("inverse_dynamics_derivatives %%.1f\n",
         bench(%(p)sinverse_dynamics_derivatives, %(p)sinverse_dynamics_derivatives_work, 3, x, 36, n, out, 432));
  printf("ik_left %%.1f\n", bench(%(p)sik_left, %(p)sik_left_work, 1, T, 16, n, out, 7));
  return 0;
}
"""

_CPP_MAIN = r"""
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/spatial.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>
using namespace pinocchio;
static double median(std::vector<double> v) { std::sort(v.begin(), v.end()); return v[v.size() / 2]; }
int main(int argc, char** argv) {
  Model model;
  std::vector<JointIndex> jid(%(n_links)d, 0);
  std::vector<SE3> in_joint(%(n_links)d, SE3::Identity());
%(build)s
  Data data(model);
  int n; FILE* f = std::fopen(argv[1], "r"); if (std::fscanf(f, "%%d", &n) != 1) return 1;
  std::vector<Eigen::VectorXd> q(n, Eigen::VectorXd(12)), v(n, Eigen::VectorXd(12)), a(n, Eigen::VectorXd(12));
  for (int k = 0; k < n; ++k) for (int part = 0; part < 3; ++part) for (int i = 0; i < 12; ++i) {
    double x; if (std::fscanf(f, "%%lf", &x) != 1) return 1;
    Eigen::VectorXd& t = part == 0 ? q[k] : part == 1 ? v[k] : a[k];
    t[%(perm)s[i]] = %(sign)s[i] * x;
  }
  std::vector<SE3> targets(n);
  for (int k = 0; k < n; ++k) {
    double T[16];
    for (int i = 0; i < 16; ++i) if (std::fscanf(f, "%%lf", T + i) != 1) return 1;
    Eigen::Matrix3d R; for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) R(r, c) = T[4 * c + r];
    targets[k] = SE3(R, Eigen::Vector3d(T[12], T[13], T[14]));
  }
  std::fclose(f);
  // iterative IK of the left sole on the torso-rooted model: damped least squares to 1e-10
  Model tm;
  std::vector<JointIndex> tjid(%(n_torso_links)d, 0);
  std::vector<SE3> tin(%(n_torso_links)d, SE3::Identity());
%(build_torso)s
  FrameIndex fid = tm.addFrame(Frame("l_sole", tjid[%(sole_link)d], tin[%(sole_link)d] * %(sole_placement)s, FrameType::OP_FRAME));
  Data td(tm);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(12);
  q0[2] = -0.4; q0[3] = 0.8; q0[4] = -0.4; q0[8] = -0.4; q0[9] = 0.8; q0[10] = -0.4;
  Data::Matrix6x J(6, 12);
  std::vector<int> iters(n);
  double worst = 0;
  auto dls = [&](int k) {
    Eigen::VectorXd qq = q0;
    for (int it = 1; it <= 100; ++it) {
      forwardKinematics(tm, td, qq);
      updateFramePlacement(tm, td, fid);
      Eigen::Matrix<double, 6, 1> e = log6(td.oMf[fid].actInv(targets[k])).toVector();
      if (e.norm() < 1e-10) { iters[k] = it; worst = std::max(worst, e.norm()); return; }
      J.setZero();
      computeFrameJacobian(tm, td, qq, fid, LOCAL, J);
      Eigen::Matrix<double, 6, 6> Jl = J.leftCols<6>();
      Eigen::Matrix<double, 6, 6> H = Jl.transpose() * Jl + 1e-12 * Eigen::Matrix<double, 6, 6>::Identity();
      qq.head<6>() += H.ldlt().solve(Jl.transpose() * e);
    }
    iters[k] = 100;
  };
  Eigen::VectorXd tau = rnea(model, data, q[0], v[0], a[0]);
  std::printf("check");
  for (int i = 0; i < 12; ++i) std::printf(" %%.17g", %(sign)s[i] * tau[%(perm)s[i]]);
  std::printf("\n");
  auto time = [&](auto fn) {
    std::vector<double> t;
    for (int rep = 0; rep < %(repeat)d; ++rep) {
      auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < n; ++k) fn(k);
      t.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n);
    }
    return median(t);
  };
  std::printf("rnea %%.1f\n", time([&](int k) { rnea(model, data, q[k], v[k], a[k]); }));
  std::printf("crba %%.1f\n", time([&](int k) { crba(model, data, q[k], Convention::WORLD); }));
  std::printf("dls_ik %%.1f\n", time([&](int k) { dls(k); }));
  std::vector<int> sorted_iters = iters; std::sort(sorted_iters.begin(), sorted_iters.end());
  std::printf("dls_iterations %%d\n", sorted_iters[n / 2]);
  std::printf("dls_worst_error %%.3g\n", worst);
  std::printf("computeRNEADerivatives %%.1f\n", time([&](int k) { computeRNEADerivatives(model, data, q[k], v[k], a[k]); }));
  return 0;
}
"""


def _se3(X: np.ndarray) -> str:
    R = ", ".join(repr(float(v)) for v in X[:3, :3].reshape(-1))
    p = ", ".join(repr(float(v)) for v in X[:3, 3])
    return f"SE3((Eigen::Matrix3d() << {R}).finished(), Eigen::Vector3d({p}))"


def _pinocchio_source(
    robot: Robot, support: str, model: str = "model", jid: str = "jid", in_joint: str = "in_joint"
) -> tuple[str, list[int], list[float]]:
    """C++ that builds the (re-rooted) tree in Pinocchio, and Pinocchio's q index of each of our joints."""
    tree = robot.tree(support)
    lines, order, signs = [], [], [1.0] * 12
    for k, link in enumerate(tree.links):
        if link.parent < 0:
            continue
        par = link.parent
        X = f"{in_joint}[{par}] * {_se3(link.placement)}"
        b = link.inertia
        I = ", ".join(repr(float(v)) for v in b.matrix.reshape(-1))
        inertia = f"Inertia({b.mass!r}, Eigen::Vector3d({', '.join(repr(c) for c in b.com)}), (Eigen::Matrix3d() << {I}).finished())"
        if link.axis is None:
            lines.append(f"  {jid}[{k}] = {jid}[{par}]; {in_joint}[{k}] = {X};")
            lines.append(f"  {model}.appendBodyToJoint({jid}[{k}], {inertia}, {in_joint}[{k}]);")
        else:
            kind, sign = _joint_type(link.axis)
            lines.append(f'  {jid}[{k}] = {model}.addJoint({jid}[{par}], {kind}, {X}, "{link.joint_name}");')
            lines.append(f"  {model}.appendBodyToJoint({jid}[{k}], {inertia}, SE3::Identity());")
            order.append(link.q_index)
            signs[link.q_index] = sign
    perm = [order.index(i) for i in range(12)]  # Pinocchio's index of our joint i
    return "\n".join(lines), perm, signs


def _joint_type(axis: np.ndarray) -> tuple[str, float]:
    """Pinocchio's fastest joint for ``axis``: RX/RY/RZ (a negated axis turns the angle's sign),
    else RevoluteUnaligned, as its URDF parser would choose."""
    for k, name in enumerate("XYZ"):
        e = np.zeros(3)
        e[k] = 1.0
        for sign in (1.0, -1.0):
            if np.allclose(axis, sign * e, atol=1e-15):
                return f"JointModelR{name}()", sign
    return f"JointModelRevoluteUnaligned(Eigen::Vector3d({', '.join(repr(float(v)) for v in axis)}))", 1.0


def _compile_pinocchio(source: str) -> Path:
    site = Path(sysconfig.get_paths()["purelib"])
    prefix = site / "cmeel.prefix"
    exe = codegen.cache_dir() / f"bench_pinocchio-{hashlib.sha256(source.encode()).hexdigest()[:16]}"
    if exe.exists():
        return exe
    src = exe.with_suffix(".cpp")
    src.write_text(source)
    cmd = [
        "g++",
        "-O2",
        "-std=c++17",
        "-DNDEBUG",
        "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION",
        "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
        "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
        "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
        f"-I{prefix / 'include'}",
        f"-I{site / 'casadi' / 'include' / 'eigen3'}",
        str(src),
        "-o",
        str(exe) + ".tmp",
        f"-L{prefix / 'lib'}",
        "-lpinocchio_default",
        f"-Wl,-rpath,{prefix / 'lib'}",
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise CompilerError(f"compiling the Pinocchio benchmark failed: {proc.stderr.strip()[:3000]}")
    Path(str(exe) + ".tmp").replace(exe)
    return exe


def _parse(out: str) -> dict[str, np.ndarray | float]:
    res: dict[str, np.ndarray | float] = {}
    for line in out.splitlines():
        key, *vals = line.split()
        res[key] = np.array([float(v) for v in vals]) if key == "check" else float(vals[0])
    return res


def bench_codegen(robot: Robot, support: str = "r_sole", n: int = 1000) -> str:
    """Generated C against Pinocchio C++ on the same model, support and random states."""
    from . import kinematics

    rng = np.random.default_rng(0)
    X = rng.uniform(-1.0, 1.0, (n, 36))
    qs = rng.uniform(robot.lower, robot.upper, (n, 12))
    qs[:, 3] = rng.uniform(0.05, robot.upper[3], n)
    Ts = np.array(kinematics.forward(robot, "l_sole").map(n)(qs.T)).reshape(4, n, 4).transpose(1, 2, 0)
    lines = [
        f"codegen benchmark: model {robot.name}, support {support}, {n} random states; medians of {REPEAT} "
        f"loops in each of {ROUNDS} alternating runs of the two programs; ratios: median of the per-run ratios"
    ]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        states = tmp / "states.txt"
        states.write_text(
            f"{n}\n"
            + "\n".join(" ".join(f"{v:.17g}" for v in row) for row in X)
            + "\n"
            + "\n".join(" ".join(f"{v:.17g}" for v in T.reshape(-1)) for T in Ts)
            + "\n"
        )
        t0 = time.perf_counter()
        folder = codegen.generate(robot, tmp / "lib", support, compile_library=False)
        t_gen = time.perf_counter() - t0
        manifest = json.loads((folder / "manifest.json").read_text())
        base = manifest["source"][:-2]
        t0 = time.perf_counter()
        codegen.compile_shared(folder / manifest["source"], folder / manifest["library"])
        t_cc = time.perf_counter() - t0
        (folder / "bench.c").write_text(_C_MAIN % {"base": base, "p": base + "_", "repeat": REPEAT})
        cc = codegen.compiler()
        subprocess.run([cc, "-O2", "bench.c", manifest["source"], "-o", "bench", "-lm"], cwd=folder, check=True)
        build, perm, signs = _pinocchio_source(robot, support)
        torso_tree = robot.tree("torso")
        src = _CPP_MAIN % {
            "n_links": len(robot.tree(support).links),
            "build": build,
            "repeat": REPEAT,
            "perm": "std::vector<int>{" + ", ".join(map(str, perm)) + "}",
            "sign": "std::vector<double>{" + ", ".join(map(repr, signs)) + "}",
            "n_torso_links": len(torso_tree.links),
            "build_torso": _pinocchio_source(robot, "torso", "tm", "tjid", "tin")[0],
            "sole_link": torso_tree.frames["l_sole"][0],
            "sole_placement": _se3(torso_tree.frames["l_sole"][1]),
        }
        print("compiling the Pinocchio benchmark (about a minute the first time) ...", file=sys.stderr)
        t0 = time.perf_counter()
        exe = _compile_pinocchio(src)
        t_pin = time.perf_counter() - t0
        runs_c, runs_p = [], []
        for _ in range(ROUNDS):  # alternate the two programs, so that load hits both alike
            for cmd, runs in (([str(folder / "bench"), str(states)], runs_c), ([str(exe), str(states)], runs_p)):
                runs.append(_parse(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout))
    c_out = {k: (runs_c[0][k] if k == "check" else float(np.median([r[k] for r in runs_c]))) for k in runs_c[0]}
    p_out = {k: (runs_p[0][k] if k == "check" else float(np.median([r[k] for r in runs_p]))) for k in runs_p[0]}
    diff = float(np.max(np.abs(c_out["check"] - p_out["check"])))
    if diff > 1e-9 * max(1.0, float(np.max(np.abs(p_out["check"])))):
        raise CompilerError(f"the generated inverse dynamics and Pinocchio's rnea disagree by {diff:.3g}")
    counts = {k: v["instructions"] for k, v in manifest["functions"].items()}
    rows = [
        ("inverse dynamics", "inverse_dynamics", "rnea", 0.25),
        ("mass matrix", "mass_matrix", "crba", 0.5),  # WORLD convention: Pinocchio's faster variant
        ("d tau / d(q, qd, qdd)", "inverse_dynamics_derivatives", "computeRNEADerivatives", 1.0),
    ]
    lines.append(f"  generated vs Pinocchio inverse dynamics at the first state: {diff:.1e} (checked)")
    for label, ours, theirs, target in rows:
        ratio = float(np.median([c[ours] / p[theirs] for c, p in zip(runs_c, runs_p)]))
        lines.append(
            f"  {label:22s}: generated C {c_out[ours]:8.1f} ns ({counts[ours]:6d} instr.) | Pinocchio {theirs} "
            f"{p_out[theirs]:8.1f} ns | ratio {ratio:5.2f} (target <= {target})"
        )
    ik_ratio = float(np.median([p["dls_ik"] / c["ik_left"] for c, p in zip(runs_c, runs_p)]))
    lines.append(
        f"  closed-form IK (left)  : generated C {c_out['ik_left']:8.1f} ns ({counts['ik_left']} instr.) | Pinocchio "
        f"damped least squares to 1e-10 {p_out['dls_ik']:8.1f} ns (median {p_out['dls_iterations']:.0f} iterations, "
        f"worst {p_out['dls_worst_error']:.1e}) | {ik_ratio:.0f}x (target: < 300 ns, >= 50x)"
    )
    lines.append(
        f"  whole library: generated in {t_gen:.1f} s, compiled (gcc -O2) in {t_cc:.1f} s "
        f"(target < 20 s together); Pinocchio benchmark build {t_pin:.0f} s (cached)"
    )
    return "\n".join(lines)
