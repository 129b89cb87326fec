"""Kinematics: FK against Pinocchio, closed-form IK round trips, coupled IK, AD Jacobians, DH chain, bad input."""

from __future__ import annotations

import casadi as ca
import known
import numpy as np
import pinocchio as pin
import pytest

import naoopt
from naoopt import kinematics as K
from naoopt import models

EXACT = 1e-12  # FK / DH: products of a few rotations, rounding only (measured ~5e-16)
IK_TOL = 1e-9  # closed-form IK: acos/atan2 chains lose a few digits near singular poses (measured ~1e-15 / 3e-13)
N_FK = 200
N_IK = 10_000


# --- forward kinematics against Pinocchio ----------------------------------------------------------
@pytest.mark.parametrize("frame", ["l_ankle", "r_ankle", "l_sole", "r_sole"])
def test_fk_matches_pinocchio(robot, frame, pin_model):
    Q = known.random_q(robot, N_FK, seed=1)
    ref = known.pin_frame_poses(pin_model(robot, "torso"), (frame,), Q)[frame]
    T = known.fk_many(K.forward(robot, frame), Q)
    assert np.max(np.abs(T - ref)) < EXACT


def test_fk_joint_frames_match_pinocchio(robot, pin_model):
    """A joint name as frame: that joint's frame turned by its angle, Pinocchio's joint placement oMi."""
    m = pin_model(robot, "torso")
    Q = known.random_q(robot, 20, seed=2)
    data = m.createData()
    fks = {name: K.forward(robot, name) for name in known.NAOQI_JOINTS}
    for q in Q:
        pin.forwardKinematics(m, data, known.pin_configuration(m, q))
        for name, f in fks.items():
            assert np.max(np.abs(np.array(f(q)) - data.oMi[m.getJointId(name)].homogeneous)) < EXACT, name


@pytest.mark.parametrize("root", ["l_sole", "r_sole"])
@pytest.mark.parametrize("frame", ["l_ankle", "r_ankle", "l_sole", "r_sole"])
def test_fk_in_sole_frame_matches_pinocchio(robot, root, frame, pin_model):
    Q = known.random_q(robot, N_FK, seed=3)
    ref = known.pin_frame_poses(pin_model(robot, root), (frame,), Q)[frame]
    T = known.fk_many(K.forward(robot, frame, root=root), Q)
    assert np.max(np.abs(T - ref)) < EXACT


@pytest.mark.parametrize("root", ["l_sole", "r_sole"])
def test_fk_torso_in_sole_frame_matches_pinocchio_torso_link(robot, root, pin_model):
    Q = known.random_q(robot, N_FK, seed=4)
    ref = known.pin_frame_poses(pin_model(robot, root), ("torso",), Q)["torso"]
    T = known.fk_many(K.forward(robot, "torso", root=root), Q)
    assert np.max(np.abs(T - ref)) < EXACT


@pytest.mark.parametrize("root", ["l_sole", "r_sole"])
def test_fk_torso_in_sole_frame(robot, root, pin_model):
    """The torso seen from a sole is the inverse of the sole seen from the torso (package FK and Pinocchio)."""
    Q = known.random_q(robot, N_FK, seed=5)
    T = known.fk_many(K.forward(robot, "torso", root=root), Q)
    inv_fk = known.inverse_transforms(known.fk_many(K.forward(robot, root), Q))
    assert np.max(np.abs(T - inv_fk)) < EXACT
    ref = known.pin_frame_poses(pin_model(robot, "torso"), (root,), Q)[root]
    assert np.max(np.abs(T - known.inverse_transforms(ref))) < EXACT
    own = known.fk_many(K.forward(robot, root, root=root), Q)
    assert np.max(np.abs(own - np.eye(4))) < EXACT


def test_fk_other_sole_composes(robot):
    """l_sole in r_sole = inv(r_sole in torso) @ l_sole in torso."""
    Q = known.random_q(robot, N_FK, seed=6)
    T = known.fk_many(K.forward(robot, "l_sole", root="r_sole"), Q)
    r_sole = known.fk_many(K.forward(robot, "r_sole"), Q)
    ref = known.inverse_transforms(r_sole) @ known.fk_many(K.forward(robot, "l_sole"), Q)
    assert np.max(np.abs(T - ref)) < EXACT


def test_fk_at_zero_by_hand():
    """nao_v5 at q = 0: the sole is straight below the hip, HipOffsetZ + thigh + tibia + foot height lower."""
    T = np.array(K.forward(models.nao_v5(), "l_sole")(np.zeros(12)))
    ref = np.eye(4)
    ref[:3, 3] = (0.0, 0.05, -(0.085 + 0.100 + 0.1029 + 0.04519))
    assert np.max(np.abs(T - ref)) < EXACT


# --- inverse kinematics round trips (10,000 poses per leg per model) -----------------------------
IK_CASES = [(m, leg) for m in known.MODEL_NAMES for leg in known.LEGS]


@pytest.fixture(scope="module", params=IK_CASES, ids=lambda p: "-".join(p))
def ik_batch(request):
    """Random joint vectors within the limits, their sole poses, and the IK (all branches) of those poses."""
    name, leg = request.param
    robot = known.robot(name)
    Q = known.random_q(robot, N_IK, seed=100 + 2 * known.MODEL_NAMES.index(name) + known.LEGS.index(leg))
    fk = K.forward(robot, known.SOLE[leg])
    Ts = known.fk_many(fk, Q)
    out = known.ik_many(K.inverse(robot, leg, branches=True), Ts)
    # out: the IK's q (NAO's branch), reach and q_all
    return {"robot": robot, "leg": leg, "Q": Q, "q_true": Q[:, known.COLS[leg]], "T": Ts, "fk": fk, **out}


def test_rotation_angle_metric():
    """The error metric itself: the angle of Rz(a) against the identity is a, down to tiny angles."""
    a = np.array([1e-12, 1e-9, 0.5, 3.0])
    R = np.stack([known.rot_z(x) for x in a])
    np.testing.assert_allclose(known.rotation_angles(R, np.broadcast_to(np.eye(3), R.shape)), a, rtol=1e-12, atol=0)


def _pose_errors(fk: ca.Function, q6: np.ndarray, leg: str, Ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    T = known.fk_many(fk, known.leg_q(q6, leg))
    return np.linalg.norm(T[:, :3, 3] - Ts[:, :3, 3], axis=1), known.rotation_angles(T[:, :3, :3], Ts[:, :3, :3])


def test_ik_poses_are_reachable(ik_batch):
    assert np.all(ik_batch["reach"] >= 0)
    assert np.all(np.isfinite(ik_batch["q"])) and np.all(np.isfinite(ik_batch["q_all"]))


def test_fk_of_ik_is_identity(ik_batch):
    pos, rot = _pose_errors(ik_batch["fk"], ik_batch["q"], ik_batch["leg"], ik_batch["T"])
    assert pos.max() < IK_TOL and rot.max() < IK_TOL


def test_ik_primary_branch_recovers_angles(ik_batch):
    q_true = ik_batch["q_true"]
    bent = q_true[:, 3] >= 0.05  # the original knee
    assert bent.sum() > 0.9 * N_IK
    assert np.max(np.abs(ik_batch["q"][bent] - q_true[bent])) < IK_TOL


def test_ik_every_branch_solves_the_pose(ik_batch):
    q_all = ik_batch["q_all"]
    assert q_all.shape == (N_IK, 6, 8)
    np.testing.assert_array_equal(q_all[:, :, 0], ik_batch["q"])  # column 0 is NAO's branch
    for b, (knee, _, _) in enumerate(K.BRANCHES):
        assert np.all(knee * q_all[:, 3, b] >= 0), b  # the knee-branch selector is the knee's sign
        pos, rot = _pose_errors(ik_batch["fk"], q_all[:, :, b], ik_batch["leg"], ik_batch["T"])
        assert pos.max() < IK_TOL and rot.max() < IK_TOL, b
    # the branches are eight different solutions (pairwise apart by more than rounding)
    for a in range(8):
        for b in range(a + 1, 8):
            assert np.min(np.max(np.abs(q_all[:, :, a] - q_all[:, :, b]), axis=1)) > 1e-6, (a, b)


def _reachable_poses(robot, leg, n, seed):
    """Sole poses with a random orientation and the ankle at a random point 1 mm inside the leg's workspace."""
    rng = np.random.default_rng(seed)
    g = K.leg_geometry(robot, leg)
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    dist = rng.uniform(abs(g.thigh - g.tibia) + 1e-3, g.thigh + g.tibia - 1e-3, size=n)
    A = np.zeros((n, 4, 4))
    A[:, :3, :3], A[:, :3, 3], A[:, 3, 3] = known.random_rotations(rng, n), g.hip + u * dist[:, None], 1.0
    return A, A @ g.ankle_to_sole  # ankle-roll poses, sole poses


def test_every_branch_solves_arbitrary_reachable_poses(robot, leg):
    """Beyond NAO's joint ranges: any orientation, any ankle position in reach, all 8 branches exact."""
    _, Ts = _reachable_poses(robot, leg, 5000, seed=15)
    out = known.ik_many(K.inverse(robot, leg, branches=True), Ts)
    assert np.all(out["reach"] > 0)
    fk = K.forward(robot, known.SOLE[leg])
    for b in range(8):
        pos, rot = _pose_errors(fk, out["q_all"][:, :, b], leg, Ts)
        assert pos.max() < IK_TOL and rot.max() < IK_TOL, b


# --- coupled IK ----------------------------------------------------------------------------------
N_COUPLED = 2000


def _coupled(robot, leg, Ts, hyp):
    out = K.inverse_coupled(robot, leg).map(Ts.shape[0])(T=known.stack_to_blocks(Ts), hip_yaw_pitch=hyp)
    return np.asarray(out["q"]).T, np.asarray(out["residual"]).reshape(-1), np.asarray(out["reach"]).reshape(-1)


def test_coupled_ik_with_true_hip_yaw_pitch_is_exact(robot, leg):
    Q = known.random_q(robot, N_COUPLED, seed=7)
    fk = K.forward(robot, known.SOLE[leg])
    Ts = known.fk_many(fk, Q)
    q_true = Q[:, known.COLS[leg]]
    q, res, reach = _coupled(robot, leg, Ts, q_true[:, 0])
    assert np.all(reach >= 0)
    assert np.max(np.abs(res)) < IK_TOL
    np.testing.assert_array_equal(q[:, 0], q_true[:, 0])
    pos, rot = _pose_errors(fk, q, leg, Ts)
    assert pos.max() < IK_TOL and rot.max() < IK_TOL


def test_coupled_ik_with_wrong_hip_yaw_pitch_leaves_a_turn_about_the_sole_z(robot, leg):
    Q = known.random_q(robot, N_COUPLED, seed=8)
    Ts = known.fk_many(K.forward(robot, known.SOLE[leg]), Q)
    ankle = known.fk_many(K.forward(robot, known.ANKLE[leg]), Q)
    q, res, _ = _coupled(robot, leg, Ts, Q[:, known.COLS[leg]][:, 0] + 0.2)
    assert np.min(np.abs(res)) > 1e-6  # wrong by 0.2 rad: no pose of the batch is exact (measured min 3.8e-5)
    reached_ankle = known.fk_many(K.forward(robot, known.ANKLE[leg]), known.leg_q(q, leg))
    assert np.max(np.linalg.norm(reached_ankle[:, :3, 3] - ankle[:, :3, 3], axis=1)) < IK_TOL  # position exact
    reached = known.fk_many(K.forward(robot, known.SOLE[leg]), known.leg_q(q, leg))
    angle = known.rotation_angles(reached[:, :3, :3], Ts[:, :3, :3])
    assert np.max(np.abs(angle - np.abs(res))) < IK_TOL
    # signed: the asked orientation is the reached one turned by the residual about the sole's z axis
    Rz = np.stack([known.rot_z(a) for a in res])
    assert np.max(np.abs(reached[:, :3, :3] @ Rz - Ts[:, :3, :3])) < IK_TOL


def test_coupled_ik_single_pose_by_solve_ik(robot):
    q = np.zeros(12)
    q[:6] = (-0.3, 0.1, -0.5, 0.9, -0.4, 0.05)
    T = np.array(K.forward(robot, "l_sole")(q))
    good = K.solve_ik(robot, "left", T, hip_yaw_pitch=-0.3)
    assert good.ok and abs(good.residual) < IK_TOL and np.max(np.abs(good.q - q[:6])) < IK_TOL
    bad = K.solve_ik(robot, "left", T, hip_yaw_pitch=-0.1)
    assert bad.reachable and not bad.ok and abs(bad.residual) > 1e-3
    with pytest.raises(naoopt.UnreachableError, match="residual"):
        K.solve_ik(robot, "left", T, hip_yaw_pitch=-0.1, strict=True)


def test_coupled_ik_arbitrary_reachable_poses(robot, leg):
    """Any orientation, any yaw-pitch angle: the ankle position is exact, the rest a turn about the sole z."""
    A, Ts = _reachable_poses(robot, leg, 2000, seed=16)
    hyp = np.random.default_rng(17).uniform(-1.2, 1.2, size=Ts.shape[0])
    q, res, reach = _coupled(robot, leg, Ts, hyp)
    assert np.all(reach > 0)
    np.testing.assert_array_equal(q[:, 0], hyp)
    reached_ankle = known.fk_many(K.forward(robot, known.ANKLE[leg]), known.leg_q(q, leg))
    assert np.max(np.linalg.norm(reached_ankle[:, :3, 3] - A[:, :3, 3], axis=1)) < IK_TOL
    reached = known.fk_many(K.forward(robot, known.SOLE[leg]), known.leg_q(q, leg))
    Rz = np.stack([known.rot_z(a) for a in res])
    assert np.max(np.abs(reached[:, :3, :3] @ Rz - Ts[:, :3, :3])) < IK_TOL


# --- solve_ik: reach, limits, bad input ------------------------------------------------------------
def _below_hip(robot, leg, depth):
    T = np.eye(4)
    T[:3, 3] = np.array(robot.joints[known.HIP_JOINT[leg]].placement.xyz) - (0.0, 0.0, depth)
    return T


def test_solve_ik_reachable_pose(robot, leg):
    q = known.random_q(robot, 1, seed=9, margin=0.1)[0]
    T = np.array(K.forward(robot, known.SOLE[leg])(q))
    sol = K.solve_ik(robot, leg, T)
    assert sol.ok and sol.reachable and sol.reach > 0 and sol.violations == {}
    assert np.max(np.abs(sol.q - q[known.COLS[leg]])) < IK_TOL
    assert sol.branches.shape == (8, 6) and sol.within_limits[0]


def test_solve_ik_unreachable(robot, leg):
    T = _below_hip(robot, leg, 0.5)
    sol = K.solve_ik(robot, leg, T)
    assert sol.reachable is False and sol.q is None and sol.reach < 0
    g = K.leg_geometry(robot, leg)
    # the ankle is 0.5 - foot height below the hip: out of reach by that minus thigh + tibia
    assert sol.reach == pytest.approx(g.thigh + g.tibia - (0.5 + g.ankle_to_sole[2, 3]), abs=EXACT)
    with pytest.raises(naoopt.UnreachableError) as exc:
        K.solve_ik(robot, leg, T, strict=True)
    assert exc.value.details["leg"] == leg and exc.value.details["reach"] < 0


def test_solve_ik_knee_beyond_limit(robot, leg):
    name = ("L" if leg == "left" else "R") + "KneePitch"
    q = np.zeros(12)
    q[known.COLS[leg]] = (0.0, 0.0, -1.2, 2.3, -1.1, 0.0)  # knee 2.3 rad > 2.11255
    T = np.array(K.forward(robot, known.SOLE[leg])(q))
    sol = K.solve_ik(robot, leg, T)
    assert sol.reachable and not sol.ok
    assert list(sol.violations) == [name]
    assert sol.violations[name] == pytest.approx(2.3 - robot.joint(name).upper, abs=IK_TOL)
    assert sol.within_limits[0] is False
    with pytest.raises(naoopt.UnreachableError, match=name):
        K.solve_ik(robot, leg, T, strict=True)


def test_solve_ik_pose_with_a_joint_at_its_limit(robot, leg):
    """FK of angles within the limits (some exactly on one): the IK must report no violation, strict must pass."""
    chain = robot.leg_chain(leg)
    Q6 = known.random_q(robot, 120, seed=18, margin=0.05)[:, known.COLS[leg]]
    Q6[:, 3] = np.maximum(Q6[:, 3], 0.05)  # knee bent forward: NAO's branch gives back these angles
    cases = [(i, "upper") for i in range(6)] + [(i, "lower") for i in (0, 1, 2, 4, 5)]  # not the knee's negative lower
    for k, row in enumerate(Q6):
        i, side = cases[k % len(cases)]
        row[i] = getattr(chain[i], side)
    inconsistent = []
    for row in Q6:
        T = np.array(K.forward(robot, known.SOLE[leg])(known.leg_q(row[None, :], leg)[0]))
        sol = K.solve_ik(robot, leg, T)
        assert np.max(np.abs(sol.q - row)) < IK_TOL
        assert sol.within_limits[0]  # within 1e-12
        if sol.violations:
            inconsistent.append(sol.violations)
    assert inconsistent == []


@pytest.mark.parametrize("value", [np.nan, np.inf, "abc"])
def test_solve_ik_bad_hip_yaw_pitch(value):
    robot = models.nao_v5()
    T = np.array(K.forward(robot, "l_sole")(np.zeros(12)))
    with pytest.raises(naoopt.InputError) as exc:
        K.solve_ik(robot, "left", T, hip_yaw_pitch=value)
    assert exc.value.argument == "hip_yaw_pitch"


@pytest.mark.parametrize("kind", ["3x3", "nan", "scaled", "last_row", "text"])
def test_solve_ik_malformed_pose(kind):
    robot = models.nao_v5()
    T = np.array(K.forward(robot, "l_sole")(np.zeros(12)))
    bad = T.copy()
    if kind == "3x3":
        bad = T[:3, :3]
    elif kind == "nan":
        bad[1, 1] = np.nan
    elif kind == "scaled":
        bad[:3, :3] *= 1.1  # not a rotation
    elif kind == "last_row":
        bad[3, 0] = 0.1
    else:
        bad = "identity"
    with pytest.raises(naoopt.InputError) as exc:
        K.solve_ik(robot, "left", bad)
    assert exc.value.argument.startswith("T")
    assert str(exc.value).startswith("T")


def test_unknown_leg():
    robot = models.nao_v5()
    for call in (
        lambda: K.solve_ik(robot, "middle", np.eye(4)),
        lambda: K.inverse(robot, "middle"),
        lambda: K.inverse_coupled(robot, "middle"),
        lambda: K.dh_forward(robot, "middle"),
    ):
        with pytest.raises(naoopt.UnknownNameError) as exc:
            call()
        assert exc.value.argument == "leg" and exc.value.valid == ("left", "right")
        assert "'left'" in str(exc.value) and "'right'" in str(exc.value) and "'middle'" in str(exc.value)


def test_ik_never_nan(robot, leg):
    """Far, too close, degenerate and boundary poses: reach and q finite, reach the distance out of reach."""
    rng = np.random.default_rng(10)
    g = K.leg_geometry(robot, leg)
    n = 2000
    R = known.random_rotations(rng, n + 6)
    ankle = g.hip + rng.uniform(-1.0, 1.0, size=(n, 3))
    special = g.hip - np.array(
        [
            [0.0, 0.0, 0.0],  # the ankle in the hip
            [0.0, 0.0, g.thigh + g.tibia],  # stretched exactly
            [0.0, 0.0, abs(g.thigh - g.tibia)],  # folded exactly
            [0.0, 0.0, 0.5],
            [0.15, 0.0, 0.0],
            [0.0, 0.0, -0.15],
        ]
    )
    ankle = np.vstack([ankle, special])
    R[n:] = np.eye(3)
    A = np.zeros((n + 6, 4, 4))
    A[:, :3, :3], A[:, :3, 3], A[:, 3, 3] = R, ankle, 1.0
    Ts = A @ g.ankle_to_sole  # sole poses whose ankle is at `ankle`
    out = known.ik_many(K.inverse(robot, leg, branches=True), Ts)
    assert np.all(np.isfinite(out["reach"])) and np.all(np.isfinite(out["q"])) and np.all(np.isfinite(out["q_all"]))
    d = np.linalg.norm(ankle - g.hip, axis=1)
    expected = np.minimum(g.thigh + g.tibia - d, d - abs(g.thigh - g.tibia))
    assert np.max(np.abs(out["reach"] - expected)) < EXACT
    assert np.sum(out["reach"] < 0) > n // 2
    far = d > g.thigh + g.tibia
    assert np.all(out["q"][far, 3] == 0.0)  # the nearest is the stretched leg
    q, res, reach = _coupled(robot, leg, Ts, rng.uniform(-1, 1, size=n + 6))
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(res)) and np.all(np.isfinite(reach))
    assert np.max(np.abs(reach - expected)) < EXACT


def test_leg_geometry_rejects_non_nao_legs():
    r = models.paper()
    j = r.joints[1]  # LHipRoll turned about y instead of x
    bad = models.Joint(j.name, j.parent, j.placement, (0.0, 1.0, 0.0), j.lower, j.upper, j.effort, j.velocity, j.body)
    r2 = models.Robot("bent", r.torso, (r.joints[0], bad, *r.joints[2:]), r.frames)
    with pytest.raises(naoopt.ModelError, match="LHipRoll"):
        K.inverse(r2, "left")
    K.inverse(r2, "right")  # the other leg is still of NAO's form


# --- AD Jacobians against finite differences -------------------------------------------------------
# Central differences with h = 1e-6: truncation ~ h^2 |f'''| ~ 1e-12 * O(100) and roundoff ~ eps |f| / h ~ 1e-10,
# so about 1e-8 of the Jacobian's scale in the worst entries (measured < 3e-8): 1e-6 relative leaves a margin.
FD_H = 1e-6
FD_REL = 1e-6


def _fd_jacobian(f: ca.Function, x0: np.ndarray) -> np.ndarray:
    """Central differences of f's output entries wrt x0's entries (both column-major, as casadi's jacobian)."""
    x0 = np.atleast_2d(np.asarray(x0, dtype=float).T).T  # a vector becomes a column
    n = x0.size
    v0 = x0.ravel(order="F")
    points = [(v0 + s * FD_H * e).reshape(x0.shape, order="F") for s in (1.0, -1.0) for e in np.eye(n)]
    F = np.asarray(f.map(2 * n)(np.hstack(points)))  # 2n output blocks side by side
    blocks = np.split(F, 2 * n, axis=1)
    return np.stack([(blocks[k] - blocks[n + k]).ravel(order="F") / (2 * FD_H) for k in range(n)], axis=1)


def test_ik_jacobian_matches_finite_differences(robot, leg):
    f = K.inverse(robot, leg)
    T_sym = ca.MX.sym("T", 4, 4)
    q_sym = f(T=T_sym)["q"]
    jac = ca.Function("dq_dT", [T_sym], [ca.jacobian(q_sym, T_sym)])
    q_of_T = ca.Function("q_of_T", [T_sym], [q_sym])
    fk = K.forward(robot, known.SOLE[leg])
    for q in known.random_q(robot, 3, seed=12, margin=0.1):
        T0 = np.array(fk(q))
        J = np.array(jac(T0))
        assert J.shape == (6, 16)
        Jfd = _fd_jacobian(q_of_T, T0)
        assert np.max(np.abs(J - Jfd)) <= FD_REL * np.max(np.abs(J))
        # d q / d T is not trivially zero: the ankle position moves the knee
        assert np.max(np.abs(J[3, 12:15])) > 1.0


def test_fk_jacobian_matches_finite_differences(robot):
    for frame in ("l_sole", "r_sole"):
        fk = K.forward(robot, frame)
        jac = fk.jacobian()  # inputs q, T (nominal output); output jac_T_q (16 x 12)
        for q in known.random_q(robot, 3, seed=13):
            J = np.array(jac(q, fk(q)))
            assert J.shape == (16, 12)
            Jfd = _fd_jacobian(fk, q)
            assert np.max(np.abs(J - Jfd)) <= FD_REL * np.max(np.abs(J))
            leg = known.COLS["left" if frame == "l_sole" else "right"]
            other = np.ones(12, dtype=bool)
            other[leg] = False
            assert np.all(J[:, other] == 0.0) and np.max(np.abs(J[:, leg])) > 0.1


# --- Denavit-Hartenberg chain ----------------------------------------------------------------------
def test_dh_matches_tree_model(robot, leg):
    Q = known.random_q(robot, N_FK, seed=14)
    ankle = known.fk_many(K.forward(robot, known.ANKLE[leg]), Q)
    hip = np.eye(4)
    hip[:3, 3] = robot.joints[known.HIP_JOINT[leg]].placement.xyz
    expected = known.inverse_transforms(ankle) @ hip
    out = K.dh_forward(robot, leg).map(N_FK)(Q[:, known.COLS[leg]].T)
    T = known.blocks_to_stack(out[1], 4, 4)
    assert np.max(np.abs(T - expected)) < EXACT


def test_dh_table(robot, leg):
    rows = K.dh_table(robot, leg)
    assert len(rows) == 7
    assert [r[0] for r in rows] == ["1", "2", "3", "4_0", "4", "5", "6"]
    assert rows[6][1] == (-np.pi / 4 if leg == "left" else np.pi / 4)
    assert rows[6][4] == -3 * np.pi / 4
    tibia = -robot.leg_chain(leg)[4].placement.xyz[2]
    thigh = -robot.leg_chain(leg)[3].placement.xyz[2]
    assert rows[2][2] == pytest.approx(tibia, abs=EXACT) and rows[3][2] == pytest.approx(thigh, abs=EXACT)


# --- bad input -------------------------------------------------------------------------------------
def test_forward_unknown_frame(robot):
    with pytest.raises(naoopt.UnknownNameError) as exc:
        K.forward(robot, "nose")
    assert exc.value.argument == "frame" and "'nose'" in str(exc.value) and "'l_sole'" in str(exc.value)
    assert str(exc.value).startswith("frame")


def test_forward_unknown_root(robot):
    with pytest.raises(naoopt.UnknownNameError) as exc:
        K.forward(robot, "l_sole", root="l_ankle")
    assert exc.value.argument == "root"


def test_ik_with_the_hip_on_the_ankle_x_axis(robot, leg):
    """The ankle roll is undefined (atan2(0, 0)) when the hip lies on the ankle frame's x axis; the
    closed form takes it as 0 (pi on the other roll branch) and, where reachable, still solves the
    pose exactly, on every branch."""
    g = K.leg_geometry(robot, leg)
    fk = K.forward(robot, "l_sole" if leg == "left" else "r_sole")
    A = np.eye(4)
    A[:3, 3] = g.hip - np.array([0.15, 0.0, 0.0])  # 0.15 m straight ahead of the ankle, feet level
    Ts = (A @ g.ankle_to_sole)[None]
    out = known.ik_many(K.inverse(robot, leg, branches=True), Ts)
    assert out["reach"][0] > 0
    q6 = out["q_all"][0, 5]  # the ankle roll on each branch
    roll = np.array([r for _, r, _ in K.BRANCHES])
    np.testing.assert_array_equal(q6, np.where(roll > 0, 0.0, np.pi))
    for b in range(8):
        pos, rot = _pose_errors(fk, out["q_all"][:, :, b], leg, Ts)
        assert pos.max() < IK_TOL and rot.max() < IK_TOL, b
