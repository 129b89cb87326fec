"""A second contact: the geometric Jacobian of a frame (the other sole) in the root frame.

With it, the torques of the closed chain of double support are ``tau = tau_support - J^T w``
(:func:`naoopt.dynamics.inverse_with_contact`).
"""

from __future__ import annotations

import casadi as ca

from ..kinematics import frame_pose, link_poses
from ..models import Tree


def frame_jacobian(tree: Tree, frame: str, q: ca.SX) -> ca.SX:
    """The geometric Jacobian of a frame in the root frame (Pinocchio's LOCAL_WORLD_ALIGNED).

    For each joint k between the root and the frame, the column is (a_k x (p - o_k), a_k), with
    a_k its axis and o_k its origin in the root frame and p the frame's origin; the other columns
    are 0.

    Args:
        tree: The rooted tree (its root frame is the support sole's).
        frame: A key of ``tree.frames``.
        q: Joint angles (rad), symbolic, shape (12,).

    Returns:
        The Jacobian (SX), shape (6, 12): the linear velocity of p (m/s per rad/s), then the angular
            velocity (rad/s per rad/s), in the root frame.
    """
    poses = link_poses(tree, q)
    index, _ = tree.frames[frame]
    p = frame_pose(tree, poses, frame)[:3, 3]
    J = ca.SX.zeros(6, q.shape[0])
    k = index
    while k >= 0:
        link = tree.links[k]
        if link.axis is not None:
            a = poses[k][:3, :3] @ ca.DM(link.axis)  # the axis is invariant under its own rotation
            J[:3, link.q_index] = ca.cross(a, p - poses[k][:3, 3])
            J[3:, link.q_index] = a
        k = link.parent
    return J
