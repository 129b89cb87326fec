"""Forward kinematics of a rooted tree, built symbolically in CasADi SX (Eqs. 6-7, 13-16).

The pose of every link is the product of the fixed joint placements and the joint rotations
from the root, ``T_k = T_parent(k) X_k R(axis_k, q_k)`` (the paper's Eq. 13 transform
``T_i = [R_i L_i; 0 1]`` is the special case of an identity placement rotation).
"""

from __future__ import annotations

from functools import cache

import casadi as ca

from .. import _spatial as sp
from .._validate import choice
from ..models import ROOTS, Robot, Tree

N_Q = 12


def link_poses(tree: Tree, q: ca.SX) -> list[ca.SX]:
    """The poses of all links of a rooted tree, Eqs. 6-7 and 13.

    Args:
        tree: The rooted tree (:meth:`~naoopt.models.Robot.tree`).
        q: Joint angles (rad), symbolic, shape (12,), in ``JOINT_NAMES`` order.

    Returns:
        One 4x4 homogeneous transform (SX, m) per link, in link order: the link's frame (after its
            joint's rotation) in the root frame.
    """
    poses: list[ca.SX] = []
    for link in tree.links:
        T = ca.SX.eye(4) if link.parent < 0 else poses[link.parent] @ ca.SX(link.placement)
        if link.axis is not None:
            T = T @ sp.homogeneous(sp.axis_rotation(link.axis, q[link.q_index]), ca.SX.zeros(3))
        poses.append(T)
    return poses


def frame_pose(tree: Tree, poses: list[ca.SX], frame: str) -> ca.SX:
    """The pose of a named frame of a rooted tree.

    Args:
        tree: The rooted tree.
        poses: Its link poses, from :func:`link_poses`.
        frame: A key of ``tree.frames``: a named frame of the model, a joint's name or ``"torso"``.

    Returns:
        The frame's 4x4 homogeneous transform (SX, m) in the root frame.
    """
    index, X = tree.frames[frame]
    return poses[index] @ ca.SX(X)


@cache
def forward(robot: Robot, frame: str, root: str = "torso") -> ca.Function:
    """The pose of a frame as a function of the 12 joint angles (Eqs. 6-7, 13-16).

    Args:
        robot: The model.
        frame: ``"l_ankle"``, ``"r_ankle"`` (ankle-roll joint origins), ``"l_sole"``,
            ``"r_sole"``, ``"torso"``, any other frame of the model, or a joint name (that
            joint's frame, turned by its angle).
        root: The frame poses are expressed in: ``"torso"`` (NAOqi's torso frame, default) or
            a sole (``"l_sole"``, ``"r_sole"``).

    Returns:
        ``casadi.Function`` ``fk_<frame>`` (``fk_<frame>_in_<root>`` for a sole root), built once
            per (model, frame, root) and cached. Input ``q``: joint angles (rad), shape (12,), in
            ``JOINT_NAMES`` order. Output ``T``: the frame's pose in the root frame, 4x4 homogeneous
            transform (m).

    Raises:
        UnknownNameError: ``frame`` is not a frame of the model, or ``root`` not one of
            ``"torso"``, ``"l_sole"``, ``"r_sole"``.
    """
    choice(frame, "frame", (*robot.frame_names, "torso"))
    choice(root, "root", ROOTS)
    tree = robot.tree(root)
    q = ca.SX.sym("q", N_Q)
    T = frame_pose(tree, link_poses(tree, q), frame)
    name = f"fk_{frame}" if root == "torso" else f"fk_{frame}_in_{root}"
    return ca.Function(name, [q], [T], ["q"], ["T"], {"cse": True})
