"""The simulated robot: a MuJoCo model built from a naoopt :class:`~naoopt.models.Robot`, checked
against it before it is used.

:func:`build` adds the floor, the sole boxes, collision shapes, the motors' armature, the hip
yaw-pitch coupling and one actuator a motor to the URDF naoopt writes; :func:`check` compares the
compiled model with the naoopt model.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cache

import casadi as ca
import mujoco
import numpy as np

from .. import dynamics, kinematics, models
from ..errors import ModelError
from ..gait import SupportPolygon
from ..models import JOINT_NAMES, Robot
from ..models.urdf_writer import urdf_string
from .settings import SimSettings

#: MuJoCo's compiler options for naoopt's URDF: keep every body, take no inertia from geometry.
COMPILER = '<mujoco><compiler fusestatic="false" discardvisual="false" inertiafromgeom="false"/></mujoco>'
#: Contact softness of the soles and the floor (time constant s, damping ratio).
SOLREF = (0.004, 1.0)
#: Half-thickness of the sole boxes (m): they reach this far into the foot above the sole plane.
SOLE_HALF_HEIGHT = 0.005
#: Mass (kg) and inertia (kg m^2) given to moving links the model leaves massless.
TINY_MASS, TINY_INERTIA = 1e-12, 1e-14
#: Relative tolerance of the build-time checks.
CHECK_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class SimRobot:
    """A compiled MuJoCo model of a naoopt robot, and where its parts are.

    Attributes:
        model: The compiled model (a template: :func:`naoopt.simulate.run.rollout` copies it).
        robot: The naoopt model it equals (with the armature simulated).
        joints: The 12 joints' ids (:data:`JOINT_NAMES` order).
        qpos: The 12 joints' addresses in MuJoCo's ``qpos`` (:data:`JOINT_NAMES` order).
        dof: The 12 joints' addresses in MuJoCo's ``qvel`` (:data:`JOINT_NAMES` order).
        actuated: Indices (into :data:`JOINT_NAMES`) of the 11 motors' joints (RHipYawPitch follows
            LHipYawPitch).
        soles: Geom ids of the left and the right sole box.
        sole_bodies: Body ids of ``l_sole`` and ``r_sole``.
        torso: Body id of the torso (the free base).
        floor: Geom id of the floor.
        check: The build-time check's figures: the largest differences by name (see :func:`check`).
        torso_quat: The upright torso's orientation in the simulation's frame, a quaternion
            (w, x, y, z): the identity on flat ground, tilted on a slope (:func:`on_ground`).
    """

    model: mujoco.MjModel
    robot: Robot
    joints: np.ndarray
    qpos: np.ndarray
    dof: np.ndarray
    actuated: tuple[int, ...]
    soles: tuple[int, int]
    sole_bodies: tuple[int, int]
    torso: int
    floor: int
    check: dict[str, float] = field(default_factory=dict)
    #: The upright torso's orientation in the simulation's frame, a quaternion (w, x, y, z): the
    #: identity on flat ground; on a slope the simulation runs in the ground frame (the floor its
    #: plane z = 0, gravity rotated into it: :func:`on_ground`) and the torso is tilted in it.
    torso_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


def on_ground(sim: SimRobot, ground: object) -> SimRobot:
    """``sim`` on the problem's ground (:class:`naoopt.gait.ground.Ground`): unchanged on flat
    ground; on a slope a copy whose gravity is the slope's in the ground frame and whose torso
    starts upright in the world."""
    if ground.flat:  # type: ignore[attr-defined]
        return sim
    import copy

    model = copy.copy(sim.model)
    model.opt.gravity[:] = ground.gravity(float(-sim.model.opt.gravity[2]))  # type: ignore[attr-defined]
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(ground.torso_rotation).ravel())  # type: ignore[attr-defined]
    return replace(sim, model=model, torso_quat=tuple(float(x) for x in quat))


def simulated_robot(robot: Robot, armature: str | float = "model") -> Robot:
    """The naoopt model with the armature the simulation uses (see :class:`SimSettings`)."""
    if armature == "model":
        return robot
    if armature == "nao_v5":
        return robot.with_armature(models.nao_v5().armature)
    return robot.with_armature(float(armature))


def _spec(robot: Robot, polygon: SupportPolygon, friction: float, timestep: float) -> mujoco.MjSpec:
    text = urdf_string(robot).replace(">", ">\n" + COMPILER, 1)
    spec = mujoco.MjSpec.from_string(text)
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.body("torso").add_freejoint(name="base")
    for j, a in zip(robot.joints, robot.armature):
        spec.joint(j.name).armature = float(a)
    for b in spec.bodies[1:]:
        if b.name.endswith("_link") and b.mass == 0.0:
            b.mass, b.inertia, b.explicitinertial = TINY_MASS, [TINY_INERTIA] * 3, True
    contact = {"solref": list(SOLREF), "condim": 3, "friction": [friction, 0.005, 0.0001]}
    spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                     rgb1=[0.82, 0.82, 0.78], rgb2=[0.68, 0.68, 0.64], width=64, height=64)  # fmt: skip
    spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
                     rgb1=[0.9, 0.93, 0.97], rgb2=[0.55, 0.62, 0.72], width=64, height=64)  # fmt: skip
    floor = spec.add_material(name="floor", texrepeat=[10, 10], texuniform=True)
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
    spec.worldbody.add_light(name="sun", pos=[0, 0, 3], dir=[0, 0.3, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05], material="floor", **contact
    )
    for foot, body in (("left", "l_sole"), ("right", "r_sole")):
        xs, ys = zip(*polygon.corners(foot))
        (x0, x1), (y0, y1) = (min(xs), max(xs)), (min(ys), max(ys))
        spec.body(body).add_geom(
            name=f"{body}_box",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[(x1 - x0) / 2, (y1 - y0) / 2, SOLE_HALF_HEIGHT],
            pos=[(x0 + x1) / 2, (y0 + y1) / 2, SOLE_HALF_HEIGHT],
            rgba=[0.2, 0.3, 0.8, 1],
            conaffinity=0,
            **contact,
        )
    shape = {"conaffinity": 0, "rgba": [0.85, 0.85, 0.9, 1]}
    hip_z = robot.joints[0].placement.xyz[2]  # the hips below the torso origin (0 on the paper's model)
    torso = spec.body("torso")
    torso.add_geom(name="torso_box", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.07, 0.09],
                   pos=[0, 0, hip_z + 0.105], **shape)  # fmt: skip
    torso.add_geom(
        name="head", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.055, 0, 0], pos=[0, 0, hip_z + 0.29], **shape
    )
    for side in (1, -1):
        torso.add_geom(name=f"arm_{'l' if side > 0 else 'r'}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.025, 0, 0],
                       fromto=[0, side * 0.1, hip_z + 0.185, 0.2, side * 0.1, hip_z + 0.185], **shape)  # fmt: skip
    for leg in ("L", "R"):
        for link, child in (("HipPitch", "KneePitch"), ("KneePitch", "AnklePitch")):
            end = robot.joint(leg + child).placement.xyz
            spec.body(f"{leg}{link}_link").add_geom(
                name=f"{leg}{link}_box", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.025, 0.025, 0],
                fromto=[0, 0, 0, *end], **shape,
            )  # fmt: skip
    spec.add_equality(
        name="hip_yaw_pitch", type=mujoco.mjtEq.mjEQ_JOINT, name1="RHipYawPitch", name2="LHipYawPitch",
        data=[0, 1, 0, 0, 0] + [0] * 7, solref=[2 * timestep, 1.0],
    )  # fmt: skip
    for j, effort in zip(JOINT_NAMES, robot.effort):
        if j == "RHipYawPitch":
            continue
        if not np.isfinite(effort) or effort <= 0:
            raise ModelError(f"{robot.name}: joint {j} has no torque limit (effort): the servo needs one")
        spec.add_actuator(
            name=j, target=j, trntype=mujoco.mjtTrn.mjTRN_JOINT, gaintype=mujoco.mjtGain.mjGAIN_FIXED,
            biastype=mujoco.mjtBias.mjBIAS_AFFINE, gainprm=[1] + [0] * 9, biasprm=[0] * 10,
            forcelimited=True, forcerange=[-effort, effort],
        )  # fmt: skip
    return spec


@cache
def _build(robot: Robot, polygon: SupportPolygon, friction: float, timestep: float) -> SimRobot:
    subtree = {j.name: j.body.mass for j in robot.joints}
    for j in reversed(robot.joints):  # children come after their parents
        if j.parent is not None:
            subtree[j.parent] += subtree[j.name]
    unsupported = [j.name for j, a in zip(robot.joints, robot.armature) if a == 0 and subtree[j.name] == 0]
    if unsupported:
        raise ModelError(
            f"{robot.name}: joints {', '.join(unsupported)} move no mass and have no armature, which MuJoCo cannot "
            "integrate; simulate with an armature (simulate.armature / --armature: 'nao_v5' or kg m^2)"
        )
    try:
        model = _spec(robot, polygon, friction, timestep).compile()
    except ValueError as exc:
        raise ModelError(f"{robot.name}: MuJoCo refused the model: {exc}") from None
    jid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in JOINT_NAMES]

    def gid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)

    def bid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)

    sim = SimRobot(
        model=model,
        robot=robot,
        joints=np.array(jid),
        qpos=np.array([model.jnt_qposadr[i] for i in jid]),
        dof=np.array([model.jnt_dofadr[i] for i in jid]),
        actuated=tuple(k for k, j in enumerate(JOINT_NAMES) if j != "RHipYawPitch"),
        soles=(gid("l_sole_box"), gid("r_sole_box")),
        sole_bodies=(bid("l_sole"), bid("r_sole")),
        torso=bid("torso"),
        floor=gid("floor"),
    )
    sim.check.update(check(sim, robot))
    return sim


def build(robot: Robot, settings: SimSettings | None = None, polygon: SupportPolygon | None = None) -> SimRobot:
    """The simulated ``robot`` (cached): built, compiled and checked (:func:`check`).

    Args:
        robot: The naoopt model.
        settings: Friction, time step and armature (:class:`SimSettings`; defaults if None).
        polygon: The sole outline around the ankle (m; the problem's support polygon; default
            :class:`~naoopt.gait.SupportPolygon`'s): the sole boxes' outline.

    Returns:
        The simulated robot, on flat ground (:func:`on_ground` puts it on the problem's ground).

    Raises:
        ModelError: A joint that moves no mass has no armature either (the paper's model without
            ``armature``), a joint has no torque limit, MuJoCo refuses the model, or the compiled
            model differs from ``robot`` (:func:`check`).
    """
    s = settings or SimSettings()
    return _build(simulated_robot(robot, s.armature), polygon or SupportPolygon(), s.friction, s.timestep)


def place(sim: SimRobot, data: mujoco.MjData, q: np.ndarray, torso: np.ndarray) -> None:
    """Set ``data`` to the joint angles ``q`` (12) with the torso upright at ``torso`` (m, world)."""
    data.qpos[:] = 0.0
    data.qpos[:3] = torso
    data.qpos[3:7] = sim.torso_quat
    data.qpos[sim.qpos] = q


def check(sim: SimRobot, robot: Robot, states: int = 20, seed: int = 0) -> dict[str, float]:
    """Compare the compiled model with ``robot``; raise :class:`ModelError` naming what differs.

    Checked: total mass, armature, joint ranges, the actuators' effort limits, and at ``states``
    random states the CoM (MuJoCo's against :func:`naoopt.dynamics.com`), the soles' placements in
    the torso frame (MuJoCo's forward kinematics against :func:`naoopt.kinematics.forward`) and
    the joint torques of MuJoCo's inverse dynamics with the torso held (free base at rest,
    constraints and contacts off) against :func:`naoopt.dynamics.inverse` with ``support=None``.

    Args:
        sim: The compiled model and its ids.
        robot: The naoopt model it should equal (with the armature simulated).
        states: How many random states: angles uniform within the joint ranges, velocities
            within +-3 rad/s, accelerations within +-30 rad/s^2.
        seed: Seed of the random states.

    Returns:
        The largest differences by name: ``total_mass`` (relative), ``armature`` (kg m^2),
        ``joint_range`` (rad), ``effort`` (N m), ``inverse_dynamics`` (relative to the larger of
        1 N m and the largest torque), ``sole_placement`` (m, and rotation matrix entries) and
        ``com`` (m).

    Raises:
        ModelError: A difference exceeds :data:`CHECK_TOL`.
    """
    m = sim.model
    hold = m.opt.disableflags
    diffs: dict[str, float] = {}
    try:
        m.opt.disableflags = hold | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT | mujoco.mjtDisableBit.mjDSBL_CONTACT
        d = mujoco.MjData(m)
        diffs["total_mass"] = abs(float(m.body_subtreemass[sim.torso]) - robot.total_mass) / robot.total_mass
        diffs["armature"] = float(np.max(np.abs(m.dof_armature[sim.dof] - robot.armature)))
        diffs["joint_range"] = float(np.max(np.abs(m.jnt_range[sim.joints] - np.c_[robot.lower, robot.upper])))
        effort = np.delete(robot.effort, JOINT_NAMES.index("RHipYawPitch"))
        diffs["effort"] = float(np.max(np.abs(m.actuator_forcerange[:, 1] - effort)))
        tau_fn = dynamics.inverse(robot, None)
        fk = {b: kinematics.forward(robot, n) for b, n in zip(sim.sole_bodies, ("l_sole", "r_sole"))}
        com_fn = dynamics.com(robot, None)
        rng = np.random.default_rng(seed)
        worst_tau, worst_pos, worst_com = 0.0, 0.0, 0.0
        for _ in range(states):
            q = rng.uniform(robot.lower, robot.upper)
            qd, qdd = rng.uniform(-3, 3, 12), rng.uniform(-30, 30, 12)
            place(sim, d, q, np.zeros(3))
            d.qvel[:] = 0.0
            d.qvel[sim.dof] = qd
            d.qacc[:] = 0.0
            d.qacc[sim.dof] = qdd
            mujoco.mj_inverse(m, d)
            com = np.array(com_fn(ca.DM(q))).ravel()
            worst_com = max(worst_com, float(np.max(np.abs(d.subtree_com[sim.torso] - com))))
            tau = np.array(tau_fn(ca.DM(q), ca.DM(qd), ca.DM(qdd))).ravel()
            worst_tau = max(
                worst_tau, float(np.max(np.abs(d.qfrc_inverse[sim.dof] - tau)) / max(1.0, np.max(np.abs(tau))))
            )
            for b, f in fk.items():
                T = np.array(f(ca.DM(q)))
                worst_pos = max(worst_pos, float(np.max(np.abs(d.xpos[b] - T[:3, 3]))))
                worst_pos = max(worst_pos, float(np.max(np.abs(d.xmat[b].reshape(3, 3) - T[:3, :3]))))
        diffs["inverse_dynamics"] = worst_tau
        diffs["sole_placement"] = worst_pos
        diffs["com"] = worst_com
    finally:
        m.opt.disableflags = hold
    bad = {k: v for k, v in diffs.items() if not v <= CHECK_TOL}
    if bad:
        raise ModelError(
            f"the simulated robot differs from the model {robot.name}: "
            + ", ".join(f"{k} by {v:.3g}" for k, v in bad.items())
            + f" (tolerance {CHECK_TOL:g}, relative for the mass and the torques)"
        )
    return diffs


__all__ = ["CHECK_TOL", "COMPILER", "SOLREF", "SimRobot", "build", "check", "place", "simulated_robot"]
