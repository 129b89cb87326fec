"""URDF in: :func:`from_urdf` reads any NAO description file with Pinocchio's parser, every non-leg
joint held at 0 and its bodies lumped into the torso (the writer is :mod:`naoopt.models.urdf_writer`).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .. import _spatial as sp
from ..errors import InputError, ModelError
from .robot import JOINT_NAMES, REQUIRED_FRAMES, Frame, Inertia, Joint, Placement, Robot
from .urdf_writer import urdf_string, write_urdf

__all__ = ["from_urdf", "urdf_string", "write_urdf"]


def from_urdf(path: object, foot_height: float | None = None, armature: object = None) -> Robot:
    """Read a NAO description file (URDF) rooted at (or fixed to) its ``torso`` link.

    Every joint that is not one of the 12 leg joints is made fixed in the XML text before Pinocchio
    parses it, so that Pinocchio merges the head, the arms and every other body above the hips into
    the torso (and NAO's own file, where links and joints share the names ``LAnklePitch`` and
    ``RAnklePitch``, is read without ambiguity); mimic tags are dropped.

    Args:
        path: The URDF file. It must hold the 12 leg joints under their NAOqi names.
        foot_height: Sole below the ankle-roll axis (m), used only where the file has no
            ``l_sole``/``r_sole`` link.
        armature: The motors' reflected rotor inertias (kg m^2; one number, 12, or a dict by
            joint, see :meth:`Robot.with_armature`) replacing the file's. The file's are the
            ``armature`` attribute of a joint's ``<dynamics>`` (written by naoopt), else 0.

    Returns:
        The legs as a :class:`Robot` named after the file's robot (else the file's stem); every
            other joint held at 0 and its bodies lumped into the torso. Torque and speed limits are
            the file's ``effort`` and ``velocity`` (``None`` where 0 or missing). Frames: the ankles,
            the soles, and any other ``*_frame`` link fixed to a leg.

    Raises:
        InputError: The file is missing or is not well-formed XML.
        ModelError: A leg joint, the torso or a sole cannot be found, a leg joint is not revolute
            or hangs from a body that is neither a leg joint's nor the torso's, or an
            ``armature`` attribute is not a number.
    """
    import pinocchio as pin

    p = Path(os.fspath(path))  # type: ignore[arg-type]
    if not p.is_file():
        raise InputError("path", "an existing URDF file", str(p))
    try:
        xml = ET.parse(p).getroot()
    except ET.ParseError as exc:
        raise InputError("path", "a well-formed URDF (XML) file", f"{p}: {exc}") from None
    found = {j.get("name"): j for j in xml.iter("joint")}
    file_armature = {}
    for name, el in found.items():
        dyn = el.find("dynamics")
        if name in JOINT_NAMES and dyn is not None and dyn.get("armature") is not None:
            try:
                file_armature[name] = float(dyn.get("armature"))  # type: ignore[arg-type]
            except ValueError:
                raise ModelError(f"{p}: joint {name}: <dynamics armature=...> must be a number") from None
    missing = [n for n in JOINT_NAMES if n not in found]
    if missing:
        raise ModelError(f"{p}: the leg joints {missing} are missing (NAOqi names expected)")
    for j in xml.iter("joint"):
        if j.get("name") not in JOINT_NAMES and j.get("type") != "fixed":
            j.set("type", "fixed")
        for mimic in j.findall("mimic"):
            j.remove(mimic)
    model = pin.buildModelFromXML(ET.tostring(xml, encoding="unicode"))
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    pin.updateFramePlacements(model, data)
    if not model.existFrame("torso"):
        raise ModelError(f"{p}: no link named 'torso'")
    torso_frame = model.frames[model.getFrameId("torso")]
    if torso_frame.parentJoint != 0:
        raise ModelError(f"{p}: the 'torso' link must be the root or fixed to it (the legs hang from it)")
    X_wt = torso_frame.placement.homogeneous  # torso in the model's world (root link)
    X_tw = sp.inverse(X_wt)
    torso = Inertia()
    inertia0 = model.inertias[0]
    if inertia0.mass > 0:
        torso = _inertia(inertia0).transformed(X_tw)
    names = list(model.names)
    joints = []
    for name in JOINT_NAMES:
        jid = names.index(name)
        jm = model.joints[jid]
        if jm.nq != 1:
            raise ModelError(f"{p}: joint {name} must be revolute (one angle)")
        jd = jm.createData()
        jm.calc(jd, np.zeros(1))
        axis = np.asarray(jd.S.matrix() if hasattr(jd.S, "matrix") else jd.S).reshape(6, -1)[3:, 0]
        parent = names[model.parents[jid]]
        X = model.jointPlacements[jid].homogeneous
        if model.parents[jid] == 0:
            parent, X = None, X_tw @ X
        elif parent not in JOINT_NAMES:
            raise ModelError(f"{p}: joint {name} hangs from {parent}, not from a leg joint or the torso")
        i_q, i_v = jm.idx_q, jm.idx_v
        effort = float(model.effortLimit[i_v]) or None
        velocity = float(model.velocityLimit[i_v]) or None
        lower, upper = float(model.lowerPositionLimit[i_q]), float(model.upperPositionLimit[i_q])
        joints.append(
            Joint(
                name,
                parent,
                Placement.from_matrix(X),
                axis,
                lower,
                upper,
                effort,
                velocity,
                _inertia(model.inertias[jid]),
                file_armature.get(name, 0.0),
            )
        )
    frames = []
    for leg, ankle in (("l", "LAnkleRoll"), ("r", "RAnkleRoll")):
        frames.append(Frame(f"{leg}_ankle", ankle))
        sole = f"{leg}_sole"
        if model.existFrame(sole):
            fr = model.frames[model.getFrameId(sole)]
            if names[fr.parentJoint] != ankle:
                raise ModelError(f"{p}: {sole} must be fixed to the {ankle} link")
            frames.append(Frame(sole, ankle, Placement.from_matrix(fr.placement.homogeneous)))
        elif foot_height is not None:
            frames.append(Frame(sole, ankle, Placement((0.0, 0.0, -float(foot_height)))))
        else:
            raise ModelError(f"{p}: no {sole} link; pass foot_height= (m) to place the sole below the ankle")
    for fr in model.frames:  # keep any other named frames of the legs (not the required ones)
        if fr.name not in REQUIRED_FRAMES and fr.name.endswith("_frame") and names[fr.parentJoint] in JOINT_NAMES:
            frames.append(Frame(fr.name, names[fr.parentJoint], Placement.from_matrix(fr.placement.homogeneous)))
    robot = Robot(xml.get("name") or p.stem, torso, tuple(joints), tuple(frames), f"URDF {p}")
    return robot if armature is None else robot.with_armature(armature)


def _inertia(I: object) -> Inertia:
    return Inertia.from_matrix(float(I.mass), np.array(I.lever), np.array(I.inertia))  # type: ignore[attr-defined]
