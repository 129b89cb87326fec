"""A model rooted at the torso or at a sole: :class:`Tree`, its links in topological order.

Read by the symbolic kinematics and dynamics and by the URDF writer; rooting at a sole reverses the
joints between that sole and the torso (each turns about its negated axis, keeping NAOqi's sign).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .. import _spatial as sp
from .parts import JOINT_NAMES, ROOTS, Inertia

if TYPE_CHECKING:
    from .robot import Robot


@dataclass(frozen=True)
class Link:
    """A body of a rooted :class:`Tree` (internal form read by the symbolic layers)."""

    name: str  # link name (see body_link_name)
    parent: int  # index of the parent link, -1 for the root
    placement: np.ndarray = field(compare=False)  # 4x4: joint frame in the parent link's frame
    axis: np.ndarray | None = field(compare=False)  # in the joint frame; None: fixed joint
    q_index: int | None  # index into the joint vector
    joint_name: str  # the joint into this link ("" for the root)
    inertia: Inertia  # in this link's frame


@dataclass(frozen=True)
class Tree:
    """A robot rooted at the torso or at a sole (built by :meth:`Robot.tree`).

    Attributes:
        root: ``"torso"``, ``"l_sole"`` or ``"r_sole"``; its frame is the root link's frame.
        links: The links in topological order (each parent before its children), the root first.
        frames: Every frame by name (the model's named frames, each joint's name, ``"torso"``):
            (index of the link carrying it, its 4x4 pose in that link's frame).
    """

    root: str
    links: tuple[Link, ...]
    frames: dict[str, tuple[int, np.ndarray]] = field(compare=False)


def body_link_name(body: str) -> str:
    """Link name of the body moving with joint ``body`` (``"torso"`` and sole roots unchanged).

    Links and joints get distinct names (NAO's own description file reuses joint names for
    links, which makes Pinocchio's frame look-ups ambiguous).
    """
    return body if body in ROOTS else body + "_link"


def build_tree(robot: Robot, root: str) -> Tree:
    """The mechanism of a model rooted at the torso or at a sole (:meth:`Robot.tree` checks ``root``).

    Rooted at a sole, the joints from the sole's ankle roll up to the hip yaw-pitch are reversed,
    each turning about its negated axis; the bodies on that path are expressed in frames at the
    reversed joints, and the torso body becomes the link ``torso_body``.

    Args:
        robot: The model.
        root: ``"torso"``, ``"l_sole"`` or ``"r_sole"``.

    Returns:
        The rooted tree.
    """
    idx = {j.name: i for i, j in enumerate(robot.joints)}
    parent = {j.name: (j.parent or "torso") for j in robot.joints}
    # N[b]: pose of body b's frame in the new tree expressed in its old frame (identity if unchanged).
    N = {b: np.eye(4) for b in ("torso", *JOINT_NAMES)}
    reversed_path: list[str] = []
    if root != "torso":
        sole = robot.frame(root)
        path = [sole.parent]
        while parent[path[-1]] != "torso":
            path.append(parent[path[-1]])
        reversed_path = path  # ankle roll ... hip yaw-pitch: joints to reverse, sole side first
        for child, j in zip(["torso", *path[::-1]][:-1], path[::-1]):
            N[child] = robot.joint(j).placement.matrix  # the new frame sits at the reversed joint
    links: list[Link] = []
    where: dict[str, int] = {}

    def add(body: str, par: int, X: np.ndarray, axis: object, q: int | None, joint: str, inertia: Inertia) -> None:
        where[body] = len(links)
        ax = None if axis is None else np.asarray(axis, float)
        # Re-rooted, the torso body's frame sits at the reversed hip joint, not at the torso frame.
        name = "torso_body" if body == "torso" and root != "torso" else body_link_name(body)
        links.append(Link(name, par, X, ax, q, joint, inertia))

    if root == "torso":
        add("torso", -1, np.eye(4), None, None, "", robot.torso)
    else:
        foot = reversed_path[0]
        add(root, -1, np.eye(4), None, None, "", Inertia())
        X_sole = robot.frame(root).placement.matrix
        add(foot, 0, sp.inverse(X_sole), None, None, f"{root}_fixed", robot.joint(foot).body)
        for j, nxt in zip(reversed_path, [*reversed_path[1:], "torso"]):
            jt = robot.joint(j)
            body = robot.torso if nxt == "torso" else robot.joint(nxt).body
            X = sp.inverse(N[j])  # the old joint frame (after rotation) = the old child frame
            add(nxt, where[j], X, -np.array(jt.axis), idx[j], j, body.transformed(sp.inverse(N[nxt])))
    for j in robot.joints:
        if j.name in reversed_path:
            continue
        X = sp.inverse(N[parent[j.name]]) @ j.placement.matrix
        add(j.name, where[parent[j.name]], X, j.axis, idx[j.name], j.name, j.body)
    frames = {}
    for f in robot.frames:
        body = f.parent or "torso"
        frames[f.name] = (where[body], sp.inverse(N[body]) @ f.placement.matrix)
    for j in JOINT_NAMES:
        frames[j] = (where[j], sp.inverse(N[j]))
    frames["torso"] = (where["torso"], sp.inverse(N["torso"]))
    return Tree(root, tuple(links), frames)
