"""URDF out: a model written as URDF text, rooted at the torso or at a sole.

It reads only the model's rooted tree and joint limits, so :meth:`Robot.to_urdf` needs no import
of the reader (:mod:`naoopt.models.urdf`).
"""

from __future__ import annotations

import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .. import _spatial as sp
from ..errors import InputError
from .parts import JOINT_NAMES

if TYPE_CHECKING:
    from .robot import Robot


def _f(x: float) -> str:
    return repr(float(x))


def _origin(parent: ET.Element, T: np.ndarray) -> None:
    rpy = sp.matrix_to_rpy(T[:3, :3])
    ET.SubElement(parent, "origin", xyz=" ".join(map(_f, T[:3, 3])), rpy=" ".join(map(_f, rpy)))


def urdf_string(robot: Robot, root: str = "torso") -> str:
    """The URDF text of a model rooted at the torso or at a sole (no meshes).

    Rooted at a sole, the joints from that sole to the torso are reversed (each turns about its
    negated axis, so angles and torques keep NAOqi's signs and the joint names stay NAOqi's);
    loaded as a fixed-base model, the sole is then the world frame: the paper's single support.

    A joint's reflected rotor inertia (:attr:`Joint.armature`) is written as the attribute
    ``armature`` (kg m^2) of its ``<dynamics>`` element, an extension that URDF readers ignore
    (Pinocchio's parser among them: set ``model.armature`` from it) and :func:`~naoopt.models.from_urdf` reads.

    Args:
        robot: The model.
        root: ``"torso"``, ``"l_sole"`` or ``"r_sole"``; a sole root names the robot
            ``<name>_<root>``.

    Returns:
        The URDF document, ending with a newline.

    Raises:
        UnknownNameError: ``root`` is not one of :data:`~naoopt.models.ROOTS`.
    """
    tree = robot.tree(root)
    xml = ET.Element("robot", name=robot.name if root == "torso" else f"{robot.name}_{root}")
    for link in tree.links:
        el = ET.SubElement(xml, "link", name=link.name)
        b = link.inertia
        if b.mass > 0 or np.any(b.matrix):
            inertial = ET.SubElement(el, "inertial")
            ET.SubElement(inertial, "origin", xyz=" ".join(map(_f, b.com)), rpy="0 0 0")
            ET.SubElement(inertial, "mass", value=_f(b.mass))
            ET.SubElement(
                inertial, "inertia", **dict(zip(("ixx", "ixy", "ixz", "iyy", "iyz", "izz"), map(_f, b.inertia)))
            )
        if link.parent < 0:
            continue
        kind = "fixed" if link.axis is None else "revolute"
        name = link.joint_name
        jel = ET.SubElement(xml, "joint", name=name, type=kind)
        ET.SubElement(jel, "parent", link=tree.links[link.parent].name)
        ET.SubElement(jel, "child", link=link.name)
        _origin(jel, link.placement)
        if link.axis is not None:
            j = robot.joint(name)
            ET.SubElement(jel, "axis", xyz=" ".join(map(_f, link.axis)))
            lim = {
                "lower": _f(j.lower),
                "upper": _f(j.upper),
                "effort": _f(j.effort or 0.0),
                "velocity": _f(j.velocity or 0.0),
            }
            ET.SubElement(jel, "limit", **lim)
            if j.armature > 0:  # an extension: URDF's <dynamics> has damping and friction only
                ET.SubElement(jel, "dynamics", damping="0.0", friction="0.0", armature=_f(j.armature))
    for name, (index, X) in tree.frames.items():
        if name in JOINT_NAMES or name == tree.links[index].name or name == root:
            continue
        ET.SubElement(xml, "link", name=name)
        jel = ET.SubElement(xml, "joint", name=f"{name}_fixed", type="fixed")
        ET.SubElement(jel, "parent", link=tree.links[index].name)
        ET.SubElement(jel, "child", link=name)
        _origin(jel, X)
    ET.indent(xml)
    return ET.tostring(xml, encoding="unicode") + "\n"


def write_urdf(robot: Robot, path: object, root: str = "torso") -> None:
    """Write a model as a URDF file, atomically (a temporary file beside it, then renamed).

    Args:
        robot: The model.
        path: The file to write (str or path-like); its folder must exist.
        root: ``"torso"``, ``"l_sole"`` or ``"r_sole"``, as for :func:`urdf_string`.

    Raises:
        InputError: The folder of ``path`` does not exist.
        UnknownNameError: ``root`` is not one of :data:`~naoopt.models.ROOTS`.
    """
    text = urdf_string(robot, root)
    target = Path(os.fspath(path))  # type: ignore[arg-type]
    if not target.parent.is_dir():
        raise InputError("path", "a file in an existing folder", str(target))
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, target)
