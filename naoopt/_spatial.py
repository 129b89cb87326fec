"""Rigid-body transforms for CasADi (SX/MX/DM) and numpy (internal).

Homogeneous transforms are 4x4; rotations 3x3. Angles in radians, lengths in metres.
"""

from __future__ import annotations

import casadi as ca
import numpy as np


def axis_rotation(axis: np.ndarray, angle: ca.SX) -> ca.SX:
    """Rotation by ``angle`` about the unit ``axis`` (Rodrigues), exact for the x, y, z axes."""
    c, s = ca.cos(angle), ca.sin(angle)
    x, y, z = (float(a) for a in axis)
    if (x, y, z) in ((1.0, 0.0, 0.0), (-1.0, 0.0, 0.0)):
        s = s * x
        return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))
    if (x, y, z) in ((0.0, 1.0, 0.0), (0.0, -1.0, 0.0)):
        s = s * y
        return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))
    if (x, y, z) in ((0.0, 0.0, 1.0), (0.0, 0.0, -1.0)):
        s = s * z
        return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))
    K = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return ca.DM.eye(3) + s * ca.DM(K) + (1 - c) * ca.DM(K @ K)


def homogeneous(R: object, p: object) -> ca.SX:
    """The 4x4 transform with rotation ``R`` and translation ``p``."""
    return ca.vertcat(ca.horzcat(R, ca.reshape(p, 3, 1)), ca.horzcat(0, 0, 0, 1))


def rot_x(a: float) -> np.ndarray:
    """Numeric rotation about x."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Numeric rotation about y."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    """Numeric rotation about z."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def rpy_to_matrix(rpy: tuple[float, float, float]) -> np.ndarray:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    return rot_z(y) @ rot_y(p) @ rot_x(r)


def matrix_to_rpy(R: np.ndarray) -> tuple[float, float, float]:
    """Inverse of :func:`rpy_to_matrix` (pitch in [-pi/2, pi/2])."""
    pitch = float(np.arctan2(-R[2, 0], np.hypot(R[2, 1], R[2, 2])))
    if np.hypot(R[0, 0], R[1, 0]) < 1e-12:  # gimbal lock: put it all in roll
        return float(np.arctan2(-R[1, 2], R[1, 1])), pitch, 0.0
    return float(np.arctan2(R[2, 1], R[2, 2])), pitch, float(np.arctan2(R[1, 0], R[0, 0]))


def transform(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Numeric 4x4 transform."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def inverse(T: np.ndarray) -> np.ndarray:
    """Numeric inverse of a rigid transform."""
    R, p = T[:3, :3], T[:3, 3]
    return transform(R.T, -R.T @ p)


def rotation_error(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle (rad) of the rotation taking ``R_b`` to ``R_a``, accurate near zero."""
    E = R_a @ R_b.T
    w = np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
    return float(np.arctan2(np.linalg.norm(w) / 2.0, (np.trace(E) - 1.0) / 2.0))
