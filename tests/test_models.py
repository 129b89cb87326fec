"""Models: masses, names, limits, URDF round trips, Pinocchio loading, inertia algebra, URDF reading."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import known
import numpy as np
import pinocchio as pin
import pytest

import naoopt
from naoopt import models
from naoopt.models.urdf import urdf_string

TOL = 1e-12


# --- masses, names, limits -----------------------------------------------------------------------
def test_paper_total_mass_is_table_4():
    assert models.paper().total_mass == pytest.approx(sum(known.PAPER_MASSES_G) / 1000.0, abs=TOL)
    assert models.paper().total_mass == pytest.approx(3.10968, abs=TOL)


def test_paper_masses_ride_where_the_paper_puts_them():
    r = models.paper()
    m = {j.name: j.body.mass for j in r.joints}
    assert r.torso.mass == pytest.approx(1.02628, abs=TOL)  # m3
    assert m["RKneePitch"] == m["LKneePitch"] == pytest.approx(0.43598, abs=TOL)  # m1, m5 (shank and foot)
    assert m["RHipPitch"] == m["LHipPitch"] == pytest.approx(0.60572, abs=TOL)  # m2, m4 (thighs)
    assert sum(v > 0 for v in m.values()) == 4


def test_nao_v5_total_mass_is_legs_plus_lumped_torso():
    r = models.nao_v5()
    assert sum(j.body.mass for j in r.joints) == pytest.approx(known.V5_LEG_MASS, abs=TOL)
    upper = known.V5_TORSO_MASS + known.V5_HEAD_MASS + known.V5_ARMS_MASS
    assert r.torso.mass == pytest.approx(upper, abs=TOL)
    assert r.total_mass == pytest.approx(known.V5_LEG_MASS + upper, abs=TOL)
    assert r.total_mass == pytest.approx(5.30535, abs=TOL)


def test_joint_names_are_naoqi_in_order(robot):
    assert robot.joint_names == known.NAOQI_JOINTS
    assert tuple(j.name for j in robot.joints) == known.NAOQI_JOINTS
    assert models.JOINT_NAMES == known.NAOQI_JOINTS


def test_limits_and_effort_arrays(robot):
    for arr in (robot.lower, robot.upper, robot.effort):
        assert isinstance(arr, np.ndarray) and arr.shape == (12,)
    assert np.all(robot.lower < robot.upper)
    assert np.all(np.isfinite(robot.effort)) and np.all(robot.effort > 0)
    np.testing.assert_array_equal(robot.lower, [j.lower for j in robot.joints])
    np.testing.assert_array_equal(robot.upper, [j.upper for j in robot.joints])
    # NAO's knee: documented range -5.29 deg .. 121.04 deg
    assert robot.joint("LKneePitch").lower == pytest.approx(np.radians(-5.29), abs=1e-4)  # 1e-4: rounded degrees
    assert robot.joint("RKneePitch").upper == pytest.approx(np.radians(121.04), abs=1e-4)


def test_effort_is_nan_where_unknown():
    r = models.paper()
    j = r.joints[1]
    joints = (r.joints[0], models.Joint(j.name, j.parent, j.placement, j.axis, -1.0, 1.0), *r.joints[2:])
    r2 = models.Robot("x", r.torso, joints, r.frames)
    assert np.isnan(r2.effort[1]) and np.all(np.isfinite(np.delete(r2.effort, 1)))


# --- URDF round trips ------------------------------------------------------------------------------
def _close(a: object, b: object, tol: float = TOL) -> bool:
    return bool(np.max(np.abs(np.asarray(a, float) - np.asarray(b, float))) <= tol)


def assert_same_inertia(a: models.Inertia, b: models.Inertia, what: str) -> None:
    assert a.mass == pytest.approx(b.mass, abs=TOL), what
    assert _close(a.com, b.com), what
    assert _close(a.inertia, b.inertia), what


def assert_same_model(a: models.Robot, b: models.Robot) -> None:
    """Every number of the two models equal to 1e-12 (frames compared by name)."""
    assert_same_inertia(a.torso, b.torso, "torso")
    for ja, jb in zip(a.joints, b.joints, strict=True):
        assert ja.name == jb.name and ja.parent == jb.parent
        assert _close(ja.placement.xyz, jb.placement.xyz), ja.name
        assert _close(ja.placement.rotation, jb.placement.rotation), ja.name
        assert _close(ja.axis, jb.axis), ja.name
        assert ja.lower == pytest.approx(jb.lower, abs=TOL) and ja.upper == pytest.approx(jb.upper, abs=TOL)
        assert ja.effort == pytest.approx(jb.effort, abs=TOL), ja.name
        assert ja.velocity == pytest.approx(jb.velocity, abs=TOL), ja.name
        assert_same_inertia(ja.body, jb.body, ja.name)
    fa, fb = {f.name: f for f in a.frames}, {f.name: f for f in b.frames}
    assert set(fa) == set(fb)
    for name in fa:
        assert fa[name].parent == fb[name].parent, name
        assert _close(fa[name].placement.matrix, fb[name].placement.matrix), name


def test_urdf_round_trip(robot, tmp_path):
    path = tmp_path / "m.urdf"
    robot.to_urdf(path)
    back = models.from_urdf(path)
    assert back.name == robot.name
    assert_same_model(back, robot)
    assert back.total_mass == pytest.approx(robot.total_mass, abs=TOL)


def test_round_trip_check_can_fail(tmp_path):
    """The comparison above notices a 1e-9 change of one number."""
    r = models.paper()
    j = r.joints[3]
    xyz = (0.0, 0.0, -0.1 - 1e-9)
    moved = models.Joint(
        j.name, j.parent, models.Placement(xyz), j.axis, j.lower, j.upper, j.effort, j.velocity, j.body
    )
    r2 = models.Robot(r.name, r.torso, r.joints[:3] + (moved,) + r.joints[4:], r.frames)
    with pytest.raises(AssertionError):
        assert_same_model(r2, r)


@pytest.mark.parametrize("root", ["torso", "l_sole", "r_sole"])
def test_urdf_loads_in_pinocchio(robot, root, pin_model):
    m = pin_model(robot, root)
    assert m.nq == 12 and m.nv == 12 and m.njoints == 13
    assert set(m.names[1:]) == set(known.NAOQI_JOINTS)
    assert sum(I.mass for I in m.inertias) == pytest.approx(robot.total_mass, abs=TOL)
    for name in ("torso", "l_sole", "r_sole", "l_ankle", "r_ankle"):
        assert m.existFrame(name), name
    # limits are carried over (matched by name, the sole-rooted chains are reordered)
    for j in robot.joints:
        jm = m.joints[m.getJointId(j.name)]
        assert m.lowerPositionLimit[jm.idx_q] == pytest.approx(j.lower, abs=TOL)
        assert m.upperPositionLimit[jm.idx_q] == pytest.approx(j.upper, abs=TOL)
        assert m.effortLimit[jm.idx_v] == pytest.approx(j.effort, abs=TOL)


@pytest.mark.parametrize("root", ["l_sole", "r_sole"])
def test_sole_rooted_urdf_has_the_same_mass_distribution(robot, root, pin_model):
    """CoM and centroidal inertia of the re-rooted model equal the torso-rooted one's, moved into the sole frame."""
    mt, ms = pin_model(robot, "torso"), pin_model(robot, root)
    dt, ds = mt.createData(), ms.createData()
    Q = known.random_q(robot, 20, seed=11)
    sole = mt.getFrameId(root)
    for q in Q:
        xt, xs = known.pin_configuration(mt, q), known.pin_configuration(ms, q)
        pin.framesForwardKinematics(mt, dt, xt)
        pin.framesForwardKinematics(ms, ds, xs)
        X = dt.oMf[sole].inverse()  # torso frame -> sole frame
        m_t, c_t, I_t = known.pin_mass_distribution(mt, dt)
        m_s, c_s, I_s = known.pin_mass_distribution(ms, ds)
        assert m_s == pytest.approx(robot.total_mass, abs=TOL) and m_t == pytest.approx(robot.total_mass, abs=TOL)
        np.testing.assert_allclose(c_s, X.rotation @ c_t + X.translation, rtol=0, atol=TOL)
        np.testing.assert_allclose(I_s, X.rotation @ I_t @ X.rotation.T, rtol=0, atol=TOL)


def test_to_urdf_into_missing_folder(tmp_path):
    with pytest.raises(naoopt.InputError) as exc:
        models.paper().to_urdf(tmp_path / "no" / "such" / "m.urdf")
    assert exc.value.argument == "path"


# --- inertia algebra -------------------------------------------------------------------------------
def test_inertia_addition_two_point_masses():
    # 2 kg at (1, 0, 0) and 1 kg at (0, 2, 0): CoM (2/3, 2/3, 0); about it, with r = p1 - p2 = (1, -2, 0) and
    # the reduced mass mu = 2/3, I = mu (|r|^2 E - r r^T): Ixx = 8/3, Iyy = 2/3, Izz = 10/3, Ixy = +4/3.
    a = models.Inertia(2.0, (1.0, 0.0, 0.0))
    b = models.Inertia(1.0, (0.0, 2.0, 0.0))
    s = a + b
    assert s.mass == 3.0
    assert _close(s.com, (2 / 3, 2 / 3, 0.0), 1e-15)
    assert _close(s.inertia, (8 / 3, 4 / 3, 0.0, 2 / 3, 0.0, 10 / 3), 1e-15)
    assert _close((b + a).inertia, s.inertia, 1e-15)


def test_inertia_addition_keeps_own_inertia_and_zero_mass_is_neutral():
    own = (0.1, 0.01, 0.0, 0.2, 0.0, 0.3)
    a = models.Inertia(2.0, (1.0, 0.0, 0.0), own)
    b = models.Inertia(1.0, (0.0, 2.0, 0.0))
    s = a + b
    assert _close(s.inertia, np.add(own, (8 / 3, 4 / 3, 0.0, 2 / 3, 0.0, 10 / 3)), 1e-15)
    z = a + models.Inertia()
    assert z.mass == a.mass and _close(z.com, a.com, 0) and _close(z.inertia, a.inertia, 0)


def test_inertia_transformed_by_hand():
    # A body rotated 90 deg about z and moved by (1, 2, 3): com (1, 0, 0) -> (1, 3, 3); Ixx and Iyy swap.
    b = models.Inertia(1.5, (1.0, 0.0, 0.0), (0.1, 0.0, 0.0, 0.2, 0.0, 0.3))
    T = np.eye(4)
    T[:3, :3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    T[:3, 3] = (1.0, 2.0, 3.0)
    t = b.transformed(T)
    assert t.mass == 1.5
    assert _close(t.com, (1.0, 3.0, 3.0), 1e-15)
    assert _close(t.inertia, (0.2, 0.0, 0.0, 0.1, 0.0, 0.3), 1e-15)


def test_invalid_model_data_raises_model_error():
    with pytest.raises(naoopt.ModelError, match="mass"):
        models.Inertia(-1.0)
    with pytest.raises(naoopt.ModelError, match="positive semi-definite"):
        models.Inertia(1.0, (0, 0, 0), (-1.0, 0, 0, 1.0, 0, 1.0))
    with pytest.raises(naoopt.ModelError, match="rotation"):
        models.Placement((0, 0, 0), (2.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0))
    with pytest.raises(naoopt.ModelError, match="unit"):
        models.Joint("LHipRoll", None, models.Placement(), (2.0, 0.0, 0.0), -1.0, 1.0)
    r = models.paper()
    with pytest.raises(naoopt.ModelError, match="l_sole"):
        models.Robot("x", r.torso, r.joints, tuple(f for f in r.frames if f.name != "l_sole"))
    with pytest.raises(naoopt.ModelError, match="joints must be"):
        models.Robot("x", r.torso, r.joints[::-1], r.frames)


# --- reading description files ---------------------------------------------------------------------
def _sub(parent: ET.Element, tag: str, **attrs: str) -> ET.Element:
    return ET.SubElement(parent, tag, {k: str(v) for k, v in attrs.items()})


def _add_body(xml: ET.Element, link: str, joint: str, parent: str, xyz, rpy, mass, com, inertia, kind="revolute"):
    el = _sub(xml, "link", name=link)
    if mass is not None:
        inertial = _sub(el, "inertial")
        _sub(inertial, "origin", xyz=" ".join(map(repr, com)), rpy="0 0 0")
        _sub(inertial, "mass", value=repr(mass))
        keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        _sub(inertial, "inertia", **dict(zip(keys, map(repr, inertia), strict=True)))
    j = _sub(xml, "joint", name=joint, type=kind)
    _sub(j, "parent", link=parent)
    _sub(j, "child", link=link)
    _sub(j, "origin", xyz=" ".join(map(repr, xyz)), rpy=" ".join(map(repr, rpy)))
    if kind == "revolute":
        _sub(j, "axis", xyz="0 1 0")
        _sub(j, "limit", lower="-1", upper="1", effort="1", velocity="1")
    return j


def _paper_xml() -> ET.Element:
    return ET.fromstring(urdf_string(models.paper(), "torso"))


def _write(xml: ET.Element, path: Path) -> Path:
    path.write_text(ET.tostring(xml, encoding="unicode"))
    return path


def _tensor(I: tuple[float, ...]) -> np.ndarray:
    """(ixx, ixy, ixz, iyy, iyz, izz) as a symmetric 3x3 matrix."""
    xx, xy, xz, yy, yz, zz = I
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


RZ90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # rpy (0, 0, pi/2)
RX90 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # rpy (pi/2, 0, 0)


def test_from_urdf_lumps_head_and_arm_into_torso(tmp_path):
    xml = _paper_xml()
    h = np.pi / 2
    I_neck, I_head = (1e-5, 0.0, 0.0, 2e-5, 0.0, 3e-5), (1e-3, 1e-5, 0.0, 8e-4, 0.0, 9e-4)
    I_sh, I_bi = (2e-5, 0.0, 0.0, 1e-5, 0.0, 2e-5), (9e-5, 0.0, 1e-5, 3e-4, 0.0, 2e-4)
    I_hand = (1e-5, 0.0, 0.0, 1e-5, 0.0, 1e-5)
    c_neck, c_head, c_sh = (-1e-5, 0.0, -0.02742), (-0.00112, 0.0, 0.05258), (-0.00165, -0.02663, 0.00014)
    c_bi, c_hand = (0.02455, 0.00563, 0.0033), (0.01, 0.0, 0.02)
    o_neck, o_sh, o_bi, o_hand = (0.0, 0.0, 0.1265), (0.0, 0.098, 0.1), (0.01, 0.02, 0.0), (0.05, 0.0, 0.0)
    # head: torso -> Neck (HeadYaw) -> Head (HeadPitch)
    _add_body(xml, "Neck", "HeadYaw", "torso", o_neck, (0, 0, 0), 0.07842, c_neck, I_neck)
    _add_body(xml, "Head", "HeadPitch", "Neck", (0.0, 0.0, 0.0), (0, 0, 0), 0.60533, c_head, I_head)
    # arm: torso -> LShoulder (turned 90 deg about z) -> LBicep (turned 90 deg about x) -> LHand (a mimic joint)
    _add_body(xml, "LShoulder", "LShoulderPitch", "torso", o_sh, (0, 0, h), 0.09304, c_sh, I_sh)
    _add_body(xml, "LBicep", "LShoulderRoll", "LShoulder", o_bi, (h, 0, 0), 0.15777, c_bi, I_bi)
    hand = _add_body(xml, "LHand", "LHandMimic", "LBicep", o_hand, (0, 0, 0), 0.1, c_hand, I_hand)
    _sub(hand, "mimic", joint="LShoulderRoll", multiplier="2", offset="0.1")
    # a named frame on the foot, kept by the reader (it ends in "_frame")
    toe = (0.07, 0.0, -0.04)
    _add_body(xml, "l_toe_frame", "l_toe_fixed", "LAnkleRoll_link", toe, (0, 0, 0), None, None, None, "fixed")
    r = models.from_urdf(_write(xml, tmp_path / "nao_like.urdf"))

    # by hand: each body's CoM and rotation in the torso frame
    p = models.paper()
    o_neck, o_sh, o_bi, o_hand = map(np.array, (o_neck, o_sh, o_bi, o_hand))

    bodies = [  # (mass, CoM in the torso frame, rotation of the body frame, own inertia)
        (p.torso.mass, np.array(p.torso.com), np.eye(3), p.torso.matrix),
        (0.07842, o_neck + c_neck, np.eye(3), _tensor(I_neck)),
        (0.60533, o_neck + c_head, np.eye(3), _tensor(I_head)),
        (0.09304, o_sh + RZ90 @ c_sh, RZ90, _tensor(I_sh)),
        (0.15777, o_sh + RZ90 @ (o_bi + RX90 @ c_bi), RZ90 @ RX90, _tensor(I_bi)),
        (0.1, o_sh + RZ90 @ (o_bi + RX90 @ (o_hand + c_hand)), RZ90 @ RX90, _tensor(I_hand)),
    ]
    mass = sum(b[0] for b in bodies)
    com = sum(b[0] * b[1] for b in bodies) / mass
    inertia = sum(  # each body's own inertia turned into torso axes, plus the parallel-axis term
        R @ I @ R.T + m * ((c - com) @ (c - com) * np.eye(3) - np.outer(c - com, c - com)) for m, c, R, I in bodies
    )

    assert mass == pytest.approx(1.02628 + 0.07842 + 0.60533 + 0.09304 + 0.15777 + 0.1, abs=TOL)
    assert r.torso.mass == pytest.approx(mass, abs=TOL)
    np.testing.assert_allclose(r.torso.com, com, rtol=0, atol=TOL)
    np.testing.assert_allclose(r.torso.matrix, inertia, rtol=0, atol=TOL)
    assert r.total_mass == pytest.approx(p.total_mass + 0.07842 + 0.60533 + 0.09304 + 0.15777 + 0.1, abs=TOL)
    # the legs are untouched
    for ja, jb in zip(r.joints, p.joints, strict=True):
        assert _close(ja.placement.matrix, jb.placement.matrix) and _close(ja.axis, jb.axis), ja.name
        assert_same_inertia(ja.body, jb.body, ja.name)
    toe_frame = {f.name: f for f in r.frames}["l_toe_frame"]
    assert toe_frame.parent == "LAnkleRoll" and _close(toe_frame.placement.xyz, toe)


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """URDF's rpy: Rz(y) Ry(p) Rx(r), written out."""
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def test_from_urdf_torso_fixed_below_a_root_link(tmp_path):
    """A file rooted at a heavy base_link, the torso fixed to it by a turned and shifted joint."""
    xml = _paper_xml()
    base = ET.Element("link", name="base_link")
    xml.insert(0, base)
    inertial = _sub(base, "inertial")
    _sub(inertial, "origin", xyz="0.1 0 0", rpy="0 0 0")
    _sub(inertial, "mass", value="0.5")
    I_b = (1e-3, 2e-4, 0.0, 2e-3, 0.0, 3e-3)
    _sub(inertial, "inertia", **dict(zip(("ixx", "ixy", "ixz", "iyy", "iyz", "izz"), map(repr, I_b), strict=True)))
    joint = _sub(xml, "joint", name="base_to_torso", type="fixed")
    _sub(joint, "parent", link="base_link")
    _sub(joint, "child", link="torso")
    _sub(joint, "origin", xyz="0.3 -0.2 0.5", rpy="0.3 0.2 -0.4")
    r = models.from_urdf(_write(xml, tmp_path / "based.urdf"))

    p = models.paper()
    R, o = _rpy(0.3, 0.2, -0.4), np.array([0.3, -0.2, 0.5])  # the torso frame in base_link
    c_b = R.T @ (np.array([0.1, 0.0, 0.0]) - o)  # base CoM in the torso frame
    mass = p.torso.mass + 0.5
    com = (p.torso.mass * np.array(p.torso.com) + 0.5 * c_b) / mass
    inertia = np.zeros((3, 3))
    for m, c, I in ((p.torso.mass, np.array(p.torso.com), p.torso.matrix), (0.5, c_b, R.T @ _tensor(I_b) @ R)):
        inertia += I + m * ((c - com) @ (c - com) * np.eye(3) - np.outer(c - com, c - com))
    assert r.torso.mass == pytest.approx(mass, abs=TOL)
    np.testing.assert_allclose(r.torso.com, com, rtol=0, atol=TOL)
    np.testing.assert_allclose(r.torso.matrix, inertia, rtol=0, atol=TOL)
    for ja, jb in zip(r.joints, p.joints, strict=True):  # joints relative to the torso: unchanged
        assert _close(ja.placement.matrix, jb.placement.matrix) and _close(ja.axis, jb.axis), ja.name


def test_from_urdf_missing_file(tmp_path):
    path = tmp_path / "no_such.urdf"
    with pytest.raises(naoopt.InputError) as exc:
        models.from_urdf(path)
    assert exc.value.argument == "path" and "no_such.urdf" in str(exc.value)


def test_from_urdf_malformed_xml(tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text("<robot name='x'><link name='torso'></robot")
    with pytest.raises(naoopt.InputError) as exc:
        models.from_urdf(path)
    assert exc.value.argument == "path" and "well-formed" in str(exc.value) and "bad.urdf" in str(exc.value)


def test_from_urdf_missing_leg_joint(tmp_path):
    xml = _paper_xml()
    for j in xml.iter("joint"):
        if j.get("name") == "LKneePitch":
            j.set("name", "LKnee")
    with pytest.raises(naoopt.ModelError) as exc:
        models.from_urdf(_write(xml, tmp_path / "m.urdf"))
    assert "LKneePitch" in str(exc.value)
    assert "RKneePitch" not in str(exc.value)


def _without_soles() -> ET.Element:
    xml = _paper_xml()
    for el in list(xml):
        if el.get("name") in ("l_sole", "r_sole", "l_sole_fixed", "r_sole_fixed"):
            xml.remove(el)
    return xml


def test_from_urdf_without_soles_needs_foot_height(tmp_path):
    path = _write(_without_soles(), tmp_path / "m.urdf")
    with pytest.raises(naoopt.ModelError) as exc:
        models.from_urdf(path)
    assert "l_sole" in str(exc.value) and "foot_height" in str(exc.value)


def test_from_urdf_without_soles_with_foot_height(tmp_path):
    r = models.from_urdf(_write(_without_soles(), tmp_path / "m.urdf"), foot_height=0.03)
    frames = {f.name: f for f in r.frames}
    for sole, ankle in (("l_sole", "LAnkleRoll"), ("r_sole", "RAnkleRoll")):
        assert frames[sole].parent == ankle
        expected = np.eye(4)
        expected[2, 3] = -0.03
        assert _close(frames[sole].placement.matrix, expected)
    for ja, jb in zip(r.joints, models.paper().joints, strict=True):
        assert _close(ja.placement.matrix, jb.placement.matrix), ja.name


def test_from_urdf_rejects_sole_rooted_file(tmp_path):
    path = tmp_path / "m.urdf"
    models.paper().to_urdf(path, root="l_sole")
    with pytest.raises(naoopt.ModelError, match="torso"):
        models.from_urdf(path)


def test_load_by_name_and_path(tmp_path):
    assert models.load("paper") is models.paper()
    assert models.load("nao_v5") is models.nao_v5()
    path = tmp_path / "m.urdf"
    models.nao_v5().to_urdf(path)
    assert_same_model(models.load(str(path)), models.nao_v5())


def test_tree_unknown_root():
    with pytest.raises(naoopt.UnknownNameError) as exc:
        models.paper().tree("foot")
    assert exc.value.argument == "root"
    assert exc.value.valid == ("torso", "l_sole", "r_sole")
    assert "'foot'" in str(exc.value)
