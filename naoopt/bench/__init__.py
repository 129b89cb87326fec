"""Benchmarks: figures measured side by side in one run (medians, and ratios), never asserted.

``naoopt bench kinematics`` times the closed-form IK beside an iterative damped-least-squares IK
on Pinocchio reaching the same accuracy.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import casadi as ca
import numpy as np

from .. import kinematics
from ..models import Robot


def median_time(fn: Callable[[], object], repeat: int = 7, number: int = 1) -> float:
    """Median over ``repeat`` runs of the time per call (s) of ``number`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def random_poses(robot: Robot, leg: str, n: int, seed: int = 0) -> tuple[np.ndarray, list[np.ndarray]]:
    """``n`` random joint vectors within the limits and the sole poses of ``leg`` they give."""
    rng = np.random.default_rng(seed)
    qs = rng.uniform(robot.lower, robot.upper, size=(n, 12))
    qs[:, 3] = rng.uniform(0.05, robot.upper[3], n)  # knees bent forward: NAO's branch
    qs[:, 9] = rng.uniform(0.05, robot.upper[9], n)
    fk = kinematics.forward(robot, "l_sole" if leg == "left" else "r_sole")
    return qs, [np.array(fk(q)) for q in qs]


def dls_ik(
    model: object,
    data: object,
    frame_id: int,
    target: object,
    q0: np.ndarray,
    cols: slice,
    tol: float = 1e-10,
    max_iter: int = 200,
) -> tuple[np.ndarray, int]:
    """Damped least-squares IK on Pinocchio for one leg (the reference iterative method)."""
    import pinocchio as pin

    q = q0.copy()
    for it in range(1, max_iter + 1):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacement(model, data, frame_id)
        err = pin.log6(data.oMf[frame_id].actInv(target)).vector
        if np.linalg.norm(err) < tol:
            return q, it
        J = pin.computeFrameJacobian(model, data, q, frame_id, pin.LOCAL)[:, cols]
        q[cols] += np.linalg.solve(J.T @ J + 1e-12 * np.eye(6), J.T @ err)
    return q, max_iter


def bench_kinematics(robot: Robot, n: int = 200) -> str:
    """Closed-form IK (CasADi's evaluator) against Pinocchio DLS IK, both to 1e-9 accuracy."""
    import pinocchio as pin

    lines = [f"kinematics benchmark: model {robot.name}, {n} random reachable poses per leg"]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "robot.urdf"
        robot.to_urdf(path)
        model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    for leg, cols, frame in (("left", slice(0, 6), "l_sole"), ("right", slice(6, 12), "r_sole")):
        qs, Ts = random_poses(robot, leg, n)
        ik = kinematics.inverse(robot, leg)
        fk = kinematics.forward(robot, frame)
        DTs = [ca.DM(T) for T in Ts]
        t_call = median_time(lambda: [ik(T) for T in DTs]) / n
        mapped = ik.map(n)
        Tcat = ca.DM(np.hstack(Ts))
        t_map = median_time(lambda: mapped(Tcat), number=5) / n
        fid = model.getFrameId(frame)
        targets = [pin.SE3(T[:3, :3], T[:3, 3]) for T in Ts]
        q0 = np.zeros(12)
        q0[[2, 3, 4, 8, 9, 10]] = [-0.4, 0.8, -0.4, -0.4, 0.8, -0.4]
        iters: list[int] = []

        def run_dls() -> None:
            iters.clear()
            for tg in targets:
                iters.append(dls_ik(model, data, fid, tg, q0, cols)[1])

        t_dls = median_time(run_dls, repeat=3) / n
        worst = 0.0
        for q, T in zip(qs, Ts):
            qq = q.copy()
            qq[cols] = np.array(ik(T)[0]).ravel()
            worst = max(worst, float(np.max(np.abs(np.array(fk(qq)) - T))))
        lines += [
            f"  {leg} leg: closed form {ik.n_instructions()} instructions, FK(IK) worst error {worst:.1e}",
            f"    closed form, one call from Python : {t_call * 1e6:9.2f} us/pose",
            f"    closed form, mapped over {n:4d}     : {t_map * 1e6:9.2f} us/pose",
            f"    Pinocchio DLS to 1e-10 (Python)  : {t_dls * 1e6:9.2f} us/pose, "
            f"median {statistics.median(iters)} iterations",
            f"    ratio DLS / closed form           : {t_dls / t_call:9.1f}x (per call), {t_dls / t_map:.1f}x (mapped)",
        ]
    return "\n".join(lines)


def bench_dynamics(robots: list[Robot], support: str = "r_sole", n: int = 200) -> str:
    """Both formulations' size and derivation time, and time per call against Pinocchio from Python."""
    import pinocchio as pin

    from .. import dynamics
    from ..models.urdf import urdf_string

    lines = [f"dynamics benchmark: support {support}, {n} random states, medians of 7 runs"]
    for robot in robots:
        lines.append(f"  model {robot.name}:")
        fns = {}
        for method in dynamics.METHODS:
            dynamics._terms.cache_clear()
            t0 = time.perf_counter()
            fid = dynamics.inverse.__wrapped__(robot, support, method)
            fM = dynamics.mass_matrix.__wrapped__(robot, support, method)
            t_build = time.perf_counter() - t0
            fns[method] = (fid, fM)
            lines.append(
                f"    {method:8s}: inverse dynamics {fid.n_instructions():7d} instructions, "
                f"M {fM.n_instructions():7d}, derived in {t_build:.2f} s"
            )
        model = pin.buildModelFromXML(urdf_string(robot, support or "torso"))
        data = model.createData()
        rng = np.random.default_rng(0)
        X = [tuple(ca.DM(v) for v in rng.uniform(-1, 1, (3, 12))) for _ in range(n)]
        P = [tuple(np.array(v).ravel() for v in x) for x in X]
        t_pin_id = median_time(lambda: [pin.rnea(model, data, *p) for p in P]) / n
        t_pin_M = median_time(lambda: [pin.crba(model, data, p[0]) for p in P]) / n
        for method, (fid, fM) in fns.items():
            t_id = median_time(lambda fid=fid: [fid(*x) for x in X]) / n
            t_M = median_time(lambda fM=fM: [fM(x[0]) for x in X]) / n
            lines.append(
                f"    {method:8s} (CasADi evaluator): tau {t_id * 1e6:8.1f} us ({t_id / t_pin_id:6.1f}x rnea), "
                f"M {t_M * 1e6:8.1f} us ({t_M / t_pin_M:6.1f}x crba)"
            )
        lines.append(f"    Pinocchio from Python  : rnea {t_pin_id * 1e6:8.2f} us, crba {t_pin_M * 1e6:8.2f} us")
    return "\n".join(lines)


def bench_optimise(
    problem_path: str,
    sizes: tuple[int, ...] = (25, 50, 100, 200, 400),
    n_variants: int = 100,
    replans: int = 20,
) -> str:
    """The optimiser side by side in one run.

    1. At ``n_variants`` samples: CasADi's evaluator (exact Hessian by AD), the compiled kernel
       holding every row, and the default (compiled, working set).
    2. Growth with the sample count (the default), and where the solve's time goes (the compiled
       evaluations, the QPs, the rest).
    3. Solver alternatives on the same NLP (the compiled kernel, every row): IPOPT with MUMPS, with
       MUMPS unscaled, with SPRAL, and CasADi's ``sqpmethod`` with qpOASES.
    4. Re-planning (:class:`~naoopt.optimise.Planner`) at ``n_variants`` samples: ``replans``
       step-length changes of +-1 cm (alternating), warm-started; the median time of the whole call.
    """
    from dataclasses import replace

    from ..gait import load_problem
    from ..models import load
    from ..optimise import Builder, Planner, optimise
    from ..optimise.solvers.ipopt import solver

    base = load_problem(problem_path)
    robot = load(base.model)
    lines = [f"optimise benchmark: {base.name} on {robot.name}"]

    def line(label: str, r: object) -> str:
        it = max(1, r.iterations)  # type: ignore[attr-defined]
        rounds = r.stats.get("rounds", [{}])  # type: ignore[attr-defined]
        held = "/".join(str(x.get("rows", "?")) for x in rounds)
        how = "+".join(str(x.get("method", "?")).split(" ")[0] for x in rounds)
        return (
            f"  {label}: {r.status}, {r.iterations:3d} it ({how}), setup {r.stats['t_build']:5.2f} s "  # type: ignore[attr-defined]
            f"+ {r.stats.get('t_prepare', 0.0):4.2f} s building solvers, "  # type: ignore[attr-defined]
            f"solve {r.wall_time:6.3f} s, {r.wall_time / it * 1e3:6.1f} ms per iteration; "  # type: ignore[attr-defined]
            f"rows held {held} of {r.stats.get('rows')}; objective {r.objective:.7f}"  # type: ignore[attr-defined]
        )

    problem = replace(base, samples=n_variants)
    lines.append(f"1. evaluators at {n_variants} samples")
    for label, kw in (
        ("casadi (VM, exact Hessian) ", {"evaluator": "casadi", "working_set": False}),
        ("compiled, every row        ", {"working_set": False}),
        ("compiled, working set (dflt)", {}),
    ):
        r = optimise(problem, quiet=True, robot=robot, **kw)  # type: ignore[arg-type]
        lines.append(line(label, r))
    lines.append("2. growth (the default); where the solve's time goes")
    for n in sizes:
        r = optimise(replace(base, samples=n), quiet=True, robot=robot)
        lines.append(line(f"{n:4d} samples", r))
        ev, qp = r.stats.get("t_sqp_evaluations", 0.0), r.stats.get("t_sqp_qp", 0.0)
        lines.append(
            f"        the compiled evaluations {ev:6.3f} s, the QPs {qp:6.3f} s, the rest (the SQP's own work, "
            f"any IPOPT round) {r.wall_time - ev - qp:6.3f} s; per sample {r.wall_time / n * 1e3:.2f} ms"
        )
    lines.append(f"3. solvers on the same NLP ({n_variants} samples, compiled, every row)")
    b = Builder(problem, robot)
    x0 = b.start()
    for label, opts in (
        ("ipopt + MUMPS          ", {}),
        ("ipopt + MUMPS unscaled ", {"mumps_permuting_scaling": 0, "mumps_scaling": 0}),
        ("ipopt + SPRAL          ", {"linear_solver": "spral"}),
    ):
        S = solver(b.layout, b.kernel("compiled"), b.settings, True, options=opts)
        t0 = time.perf_counter()
        sol = S(x0=x0, p=b.data(), lbg=b.bounds()[0], ubg=b.bounds()[1])
        st = S.stats()
        lines.append(
            f"  {label}: {st['return_status']}, {st['iter_count']:3d} it, solve {time.perf_counter() - t0:6.3f} s, "
            f"objective {float(sol['f']):.7f}"
        )
    from ..optimise.solvers import sqp

    lbg, ubg, _ = b.bounds()
    t0 = time.perf_counter()
    r = sqp.solve(b.layout, b.kernel("compiled"), b.data(), x0, sqp.Bounds(lbg, ubg))
    lines.append(
        f"  Gauss-Newton SQP + DAQP: {r.status}, {r.iterations:3d} it, solve {time.perf_counter() - t0:6.3f} s, "
        f"objective {r.f:.7f} (cold, from the same start)"
    )
    try:
        lines.append("  " + _sqp(b, robot, x0))
    except Exception as exc:  # a solver CasADi ships but that does not take this NLP: reported, not fatal
        lines.append(f"  sqpmethod + qpOASES    : failed: {str(exc).splitlines()[0][:160]}")
    lines.append("  fatrop                 : not applicable (it needs a stage-wise OCP; the torso's knots are global)")
    lines.append(f"4. re-planning at {n_variants} samples: {replans} step-length changes of +-1 cm, warm-started")
    t0 = time.perf_counter()
    planner = Planner(problem, robot)
    first = time.perf_counter() - t0
    L0 = planner.problem.gait.step_length
    times, its, solves, ok = [], [], [], 0
    for k in range(replans):  # each a 1 cm change: L0 + 1 cm, L0, L0 + 1 cm, ...
        r = planner.replan(step_length=L0 + (0.01 if k % 2 == 0 else 0.0))
        times.append(r.stats["t_replan"])
        solves.append(r.wall_time)
        its.append(r.iterations)
        ok += r.success and not r.grid_violations
    cold = optimise(planner.problem, quiet=True, robot=robot)
    lines += [
        f"  first plan (cold, solver built): {first:.2f} s",
        f"  re-plan: median {statistics.median(times) * 1e3:.1f} ms "
        f"(of which the solve {statistics.median(solves) * 1e3:.1f} ms), median {statistics.median(its):.0f} "
        f"iterations (min {min(its)}, max {max(its)}); {ok}/{replans} verified",
        f"  last re-plan against a cold solve: objective {planner.result.objective:.7f} vs {cold.objective:.7f} "
        f"({cold.iterations} iterations, {cold.wall_time:.3f} s)",
    ]
    return "\n".join(lines)


def _sqp(b: object, robot: Robot, x0: np.ndarray) -> str:
    """CasADi's sqpmethod with qpOASES on the NLP with CasADi's evaluator (exact AD Hessian: the
    method takes no custom derivative functions), every row."""
    import casadi as ca

    from ..optimise.kernel import sources as library
    from ..optimise.problem.layout import graph

    lay = b.layout  # type: ignore[attr-defined]
    x, P = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", lay.n_p)
    fns = library.symbolic(robot)
    f, g = graph(lay, (fns["nlp_y0"], fns["nlp_y1"]), x, P)
    opts = {"qpsol": "qpoases", "print_time": False, "print_header": False, "print_iteration": False,
            "qpsol_options": {"printLevel": "none", "error_on_fail": False}, "max_iter": 50}  # fmt: skip
    S = ca.nlpsol("sqp", "sqpmethod", {"x": x, "p": P, "f": f, "g": g}, opts)
    lbg, ubg, _ = b.bounds()  # type: ignore[attr-defined]
    t0 = time.perf_counter()
    sol = S(x0=x0, p=b.data(), lbg=lbg, ubg=ubg)  # type: ignore[attr-defined]
    st = S.stats()
    return (
        f"sqpmethod + qpOASES    : {st['return_status']}, {st['iter_count']:3d} it, solve "
        f"{time.perf_counter() - t0:6.3f} s, objective {float(sol['f']):.7f}"
    )
