"""The walking-engine baseline: Kajita's ZMP preview control on the problem's footsteps, put
through the full model, with the two-stage multibody correction (:func:`preview_gaits`). The four
steps (ZMP reference, cart-table plan, hip placement, correction) are on the Preview control page.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .. import models
from ..models import Robot
from .analysis import Analysis, analyse, sample_motion
from .hips import PeriodicHips, com_function, place_hips
from .motion import mapped
from .preview import PreviewController, PreviewRun, cubic_between
from .problem import PreviewOptions, Problem
from .trajectories import GaitParameters


def zmp_offset(problem: Problem) -> tuple[float, float]:
    """The ZMP reference's point in the left sole's frame (mirrored for the right).

    Args:
        problem: The problem.

    Returns:
        The point (x, y) (m): ``[preview] zmp_offset``, or the centre of the support polygon.
    """
    if problem.preview.zmp_offset is not None:
        return problem.preview.zmp_offset
    poly = problem.support_polygon
    return (0.5 * (poly.x[0] + poly.x[1]), 0.5 * (poly.y[0] + poly.y[1]))


def zmp_reference(gait: GaitParameters, offset: tuple[float, float], t: np.ndarray) -> np.ndarray:
    """The planned ZMP of the preview baseline (step 1 of its construction).

    In single support the stance sole's point (``offset``; mirrored for the right foot); in double
    support (the first t2 of a step) moving linearly from the previous stance sole's point to the
    new one's. Step k stands on the right sole at (k L, -w) for even k, on the left at (k L, +w)
    for odd k, w half the foot separation.

    Args:
        gait: The gait (step length and time, t2, foot separation).
        offset: The reference point (x, y) (m) in the left sole's frame.
        t: Times (s), any (the cycles repeat advanced by 2 L), shape (n,).

    Returns:
        The planned ZMP (m), shape (n, 2), world x and y.
    """
    t = np.asarray(t, dtype=float)
    L, T, w = gait.step_length, gait.step_time, gait.foot_separation / 2
    k = np.floor(t / T + 1e-12).astype(int)
    ts = t - k * T

    def point(step: np.ndarray) -> np.ndarray:
        side = np.where(step % 2 == 0, -1.0, 1.0)  # right (even), left (odd)
        return np.column_stack([step * L + offset[0], side * (w + offset[1])])

    a = np.clip(ts / gait.t2, 0.0, 1.0)[:, None]
    return (1 - a) * point(k - 1) + a * point(k)


def hip_height(problem: Problem) -> float:
    """The preview gait's constant hip height above the ground.

    Args:
        problem: The problem.

    Returns:
        ``[preview] hip_height`` (m), or the mean of the gait's z_t over a step (exact, per piece).
    """
    if problem.preview.hip_height is not None:
        return float(problem.preview.hip_height)
    total = 0.0
    for piece in problem.gait.splines()["z_t"].pieces:
        c = np.array(piece.coeffs) / np.array([4.0, 3.0, 2.0, 1.0])  # the antiderivative's
        total += float(np.polyval(np.append(c, 0.0), piece.end) - np.polyval(np.append(c, 0.0), piece.start))
    return total / problem.gait.step_time


def com_height(problem: Problem, robot: Robot, z_hips: float, samples: int | None = None) -> float:
    """The cart-table's CoM height.

    Args:
        problem: The problem.
        robot: The model.
        z_hips: The hips' height above the ground (m).
        samples: The samples over the cycle (default the problem's).

    Returns:
        ``[preview] z_c`` (m), or the model's mean CoM height over the cycle in the problem's
            posture: the gait's own horizontal torso (x_t, y_t), the hips at ``z_hips``, the problem's
            feet.
    """
    if problem.preview.z_c is not None:
        return float(problem.preview.z_c)
    d = sample_motion(problem, robot, problem.gait, samples)  # analyse's motion, without its split
    t, n = d["t"], len(d["t"])
    hips = np.column_stack([d["hips"][:, :2], np.full(n, z_hips)])
    local = np.vstack([hips.T, np.zeros((6, n)), t[None, :]])
    com = np.array(mapped(com_function(robot, problem.gait), n)(t[None, :], local)[0])
    return float(np.mean(com[2]))


@dataclass(frozen=True)
class PreviewGait:
    """A preview-control gait through the full model.

    Attributes:
        name: ``preview`` (the cart-table plan) or ``preview_multibody`` (after the correction).
        analysis: The gait sampled through the model (the problem's samples).
        spline: The torso's spline (``analyse(problem, hips=(spline.hips, params))``).
        params: Its parameters, shape (9 n,).
        zmp_ref: The planned ZMP at the samples (n, 2, m, world).
        com_plan: The planned CoM at the samples (n, 2, m, world; the full model's, by placement).
        passes: The worst full-model ZMP error (m) of the plan, then after each correction kept.
        info: The plan's figures (z_c, hip height, the controller's options, cycles run until
            periodic, the cart-table's own worst ZMP error, every correction tried).
    """

    name: str
    analysis: Analysis
    spline: PeriodicHips
    params: np.ndarray = field(repr=False)
    zmp_ref: np.ndarray = field(repr=False)
    com_plan: np.ndarray = field(repr=False)
    passes: tuple[float, ...] = ()
    info: dict[str, object] = field(default_factory=dict, repr=False)

    @property
    def zmp_world(self) -> np.ndarray:
        """The full model's ZMP (n, 2, m) in the world."""
        d = self.analysis.data
        stance = np.where(d["stance"][:, None] == 0, d["r_sole"], d["l_sole"])
        return stance[:, :2] + d["zmp"]

    def zmp_error(self) -> dict[str, float]:
        """The full model's ZMP against the planned reference.

        Returns:
            ``max`` and ``rms`` of the distance, ``max_x`` and ``max_y`` of each axis (m).
        """
        e = self.zmp_world - self.zmp_ref
        dist = np.linalg.norm(e, axis=1)
        return {
            "max": float(np.max(dist)),
            "rms": float(np.sqrt(np.mean(dist**2))),
            "max_x": float(np.max(np.abs(e[:, 0]))),
            "max_y": float(np.max(np.abs(e[:, 1]))),
        }


def controller(options: PreviewOptions, z_c: float) -> PreviewController:
    """The preview controller of the options.

    Args:
        options: The ``[preview]`` options (``dt``, ``horizon``, ``Q``, ``R``).
        z_c: The cart-table's CoM height (m).

    Returns:
        The controller, with standard gravity.
    """
    return PreviewController(float(options.dt), z_c, float(options.horizon), float(options.Q), float(options.R))


def _plan_at(run: PreviewRun, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return cubic_between(run, t, 0), cubic_between(run, t, 1), cubic_between(run, t, 2)


def preview_gaits(
    problem: Problem, robot: Robot | None = None, samples: int | None = None, check: bool = True
) -> tuple[PreviewGait, PreviewGait | None]:
    """The preview-control baseline gaits of a problem.

    1. The ZMP reference (:func:`zmp_reference`), repeated every cycle advanced by 2 L.
    2. The cart-table plan (:class:`~naoopt.gait.PreviewController`) at ``z_c``, run cycle after
       cycle until periodic, one cycle taken.
    3. At every sample, the hips that give the full model's CoM the plan's horizontal position,
       velocity and acceleration (:func:`~naoopt.gait.place_hips`) at the constant hip height;
       the torso is the periodic quintic Hermite through them
       (:class:`~naoopt.gait.PeriodicHips`), the feet the problem's, the joints by the IK.
    4. With ``[preview] multibody``, Kajita's two-stage correction (jrl-walkgen's
       ``ZMPPreviewControlWithMultiBodyZMP``): the full model's ZMP error is the reference of a
       second periodic preview run, whose cart motion is added to the planned CoM; the hips are
       placed again. Repeated up to ``iterations`` times while the worst error falls.

    Args:
        problem: The problem (its gait, sole and ``[preview]`` options).
        robot: Override the problem's model.
        samples: Override the problem's sample count.
        check: Raise where the model cannot follow a gait (see :func:`~naoopt.gait.analyse`).

    Returns:
        The ``preview`` gait and the ``preview_multibody`` gait after the correction (``None``
            with ``[preview] multibody = false``); a correction pass that does not lower the worst
            error is dropped.

    Raises:
        UnreachableError: A sole is out of reach from the placed hips, the placement does not
            converge, or (with ``check``) the model cannot follow a gait.
        InputError: The cart-table run is not periodic.
    """
    robot = robot or models.load(problem.model)
    opts, gait = problem.preview, problem.gait
    n = samples or problem.samples
    Tc = gait.cycle_time
    t = np.arange(n) * Tc / n
    z_hips = hip_height(problem)
    z_c = com_height(problem, robot, z_hips, n)
    ctrl = controller(opts, z_c)
    offset = zmp_offset(problem)
    grid = np.arange(int(round(Tc / opts.dt))) * opts.dt
    plan, cycles = ctrl.periodic(zmp_reference(gait, offset, grid), np.array([2 * gait.step_length, 0.0]))
    ref = zmp_reference(gait, offset, t)
    spline = PeriodicHips(n, Tc, (2 * gait.step_length, 0.0, 0.0))
    info: dict[str, object] = {
        "z_c": z_c,
        "hip_height": z_hips,
        "zmp_offset": list(offset),
        "dt": opts.dt,
        "horizon": opts.horizon,
        "Q": opts.Q,
        "R": opts.R,
        "cycles_to_periodic": cycles,
        "cart_table_zmp_error_max": float(np.max(np.linalg.norm(plan.zmp - plan.ref, axis=1))),
    }

    def through_model(name: str, com: tuple[np.ndarray, ...], passes: tuple[float, ...]) -> PreviewGait:
        p = spline.params(*place_hips(robot, gait, t, com, z_hips))
        a = analyse(problem, robot, samples=n, hips=(spline.hips, p), check=check)
        g = PreviewGait(name, a, spline, p, ref, com[0], passes, dict(info))
        return replace(g, passes=(*passes, g.zmp_error()["max"]))

    com = _plan_at(plan, t)
    first = through_model("preview", com, ())
    if not opts.multibody:
        return first, None
    best, tried = replace(first, name="preview_multibody"), []
    for _ in range(opts.iterations):
        e = ref - best.zmp_world  # the second preview pass tracks the error (periodic, no advance)
        e_grid = np.column_stack([np.interp(grid, t, e[:, k], period=Tc) for k in range(2)])
        corr, _ = ctrl.periodic(e_grid, np.zeros(2))
        trial_com = tuple(a + b for a, b in zip(com, _plan_at(corr, t)))
        trial = through_model("preview_multibody", trial_com, best.passes)
        tried.append(trial.passes[-1])
        if trial.passes[-1] >= best.passes[-1]:  # the error stopped falling: keep the previous pass
            break
        best, com = trial, trial_com
    best.info["corrections_tried"] = tried
    return first, best
