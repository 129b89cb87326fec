"""The robot as data: bodies, joints and frames of NAO's two legs, and their re-rooted trees.

A :class:`Robot` is a kinematic tree rooted at the torso. Each of the 12 leg joints carries the
body (link) that moves with it; joints are listed in :data:`JOINT_NAMES` order, NAOqi's, which
is the order of every joint vector in the package. Angles use NAOqi's zero positions and signs,
lengths are metres, masses kilograms, inertias kg m^2 about the body's CoM in the body frame.

:meth:`Robot.tree` gives the same mechanism rooted at the torso or at a sole. Rooting at a sole
reverses the joints between that sole and the torso (each reversed joint turns about the negated
axis, so its angle keeps NAOqi's sign); the symbolic dynamics and the URDF writer both read it.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .. import _spatial as sp
from .._validate import choice
from ..errors import ModelError

LEGS = ("left", "right")
LEG_JOINTS = ("HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")
#: NAOqi's names of the 12 leg joints, in the order of every joint vector in the package.
JOINT_NAMES = tuple("L" + j for j in LEG_JOINTS) + tuple("R" + j for j in LEG_JOINTS)
#: Frames every model provides: the ankle-roll joint origins and the soles (z up, on the ground).
REQUIRED_FRAMES = ("l_ankle", "r_ankle", "l_sole", "r_sole")
ROOTS = ("torso", "l_sole", "r_sole")

Vec3 = tuple[float, float, float]


def _vec3(value: object, what: str) -> Vec3:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ModelError(f"{what}: expected 3 finite numbers, got {value!r}")
    return (float(arr[0]), float(arr[1]), float(arr[2]))


@dataclass(frozen=True)
class Placement:
    """A fixed rigid transform: ``xyz`` (m) and a row-major rotation matrix ``rotation``."""

    xyz: Vec3 = (0.0, 0.0, 0.0)
    rotation: tuple[float, ...] = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "xyz", _vec3(self.xyz, "Placement.xyz"))
        R = np.asarray(self.rotation, dtype=float).reshape(3, 3)
        if np.max(np.abs(R.T @ R - np.eye(3))) > 1e-9 or np.linalg.det(R) < 0:
            raise ModelError(f"Placement.rotation: expected a rotation matrix, got {R.tolist()}")
        object.__setattr__(self, "rotation", tuple(float(v) for v in R.reshape(-1)))

    @classmethod
    def from_matrix(cls, T: np.ndarray) -> Placement:
        """From a 4x4 homogeneous transform."""
        return cls(tuple(T[:3, 3]), tuple(T[:3, :3].reshape(-1)))

    @classmethod
    def from_rpy(cls, xyz: Vec3, rpy: Vec3 = (0.0, 0.0, 0.0)) -> Placement:
        """From URDF's ``xyz`` and ``rpy`` (R = Rz(yaw) Ry(pitch) Rx(roll))."""
        return cls(xyz, tuple(sp.rpy_to_matrix(rpy).reshape(-1)))

    @property
    def matrix(self) -> np.ndarray:
        """The 4x4 homogeneous transform."""
        return sp.transform(np.reshape(self.rotation, (3, 3)), np.array(self.xyz))


@dataclass(frozen=True)
class Inertia:
    """Mass (kg), CoM (m, in the body frame) and inertia about the CoM (kg m^2, body axes).

    ``inertia`` is (ixx, ixy, ixz, iyy, iyz, izz), as in URDF.
    """

    mass: float = 0.0
    com: Vec3 = (0.0, 0.0, 0.0)
    inertia: tuple[float, float, float, float, float, float] = (0.0,) * 6

    def __post_init__(self) -> None:
        if not np.isfinite(self.mass) or self.mass < 0:
            raise ModelError(f"Inertia.mass: expected a finite mass >= 0 kg, got {self.mass!r}")
        object.__setattr__(self, "mass", float(self.mass))
        object.__setattr__(self, "com", _vec3(self.com, "Inertia.com"))
        if len(self.inertia) != 6:
            raise ModelError(f"Inertia.inertia: expected 6 numbers (ixx ixy ixz iyy iyz izz), got {self.inertia!r}")
        object.__setattr__(self, "inertia", tuple(float(v) for v in self.inertia))
        eig = np.linalg.eigvalsh(self.matrix) if np.all(np.isfinite(self.inertia)) else [np.nan]
        if not np.all(np.isfinite(eig)) or min(eig) < -1e-12:
            raise ModelError(f"Inertia.inertia: expected a positive semi-definite tensor, got {self.inertia!r}")

    @classmethod
    def from_matrix(cls, mass: float, com: object, I: np.ndarray) -> Inertia:
        """From a 3x3 inertia tensor about the CoM."""
        I = 0.5 * (np.asarray(I, dtype=float) + np.asarray(I, dtype=float).T)
        return cls(mass, _vec3(com, "com"), (I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2]))

    @property
    def matrix(self) -> np.ndarray:
        """The 3x3 inertia tensor about the CoM."""
        xx, xy, xz, yy, yz, zz = self.inertia
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])

    def transformed(self, T: np.ndarray) -> Inertia:
        """This body expressed in a frame F, given T = the pose of this body's frame in F."""
        R = T[:3, :3]
        return Inertia.from_matrix(self.mass, R @ np.array(self.com) + T[:3, 3], R @ self.matrix @ R.T)

    def __add__(self, other: Inertia) -> Inertia:
        """The rigid union of two bodies given in the same frame (parallel-axis theorem)."""
        m = self.mass + other.mass
        if m == 0.0:
            return Inertia.from_matrix(0.0, (0, 0, 0), self.matrix + other.matrix)
        c = (self.mass * np.array(self.com) + other.mass * np.array(other.com)) / m
        I = np.zeros((3, 3))
        for b in (self, other):
            d = np.array(b.com) - c
            I += b.matrix + b.mass * (d @ d * np.eye(3) - np.outer(d, d))
        return Inertia.from_matrix(m, c, I)


@dataclass(frozen=True)
class Joint:
    """A revolute leg joint and the body that moves with it.

    Attributes:
        name: NAOqi name, e.g. ``"LKneePitch"``.
        parent: The parent joint's name, or ``None`` for the torso.
        placement: This joint's frame in its parent's frame, at zero angle of this joint.
        axis: Unit rotation axis in this joint's frame.
        lower, upper: Angle limits (rad).
        effort: Torque limit (N m), or ``None`` if unknown.
        velocity: Speed limit (rad/s), or ``None`` if unknown.
        body: The link moving with this joint, in this joint's frame.
    """

    name: str
    parent: str | None
    placement: Placement
    axis: Vec3
    lower: float
    upper: float
    effort: float | None = None
    velocity: float | None = None
    body: Inertia = field(default_factory=Inertia)

    def __post_init__(self) -> None:
        a = np.array(_vec3(self.axis, f"joint {self.name}: axis"))
        if abs(np.linalg.norm(a) - 1.0) > 1e-5:  # description files print 0.707106 for 1/sqrt(2)
            raise ModelError(f"joint {self.name}: axis must be a unit vector, got {self.axis!r}")
        object.__setattr__(self, "axis", tuple(float(v) for v in a / np.linalg.norm(a)))
        if not (np.isfinite(self.lower) and np.isfinite(self.upper) and self.lower < self.upper):
            raise ModelError(
                f"joint {self.name}: limits must be finite with lower < upper, got {self.lower}, {self.upper}"
            )
        for what in ("effort", "velocity"):
            v = getattr(self, what)
            if v is not None and (not np.isfinite(v) or v <= 0):
                raise ModelError(f"joint {self.name}: {what} limit must be > 0 or None, got {v!r}")


@dataclass(frozen=True)
class Frame:
    """A named frame fixed to a joint's body (``parent=None``: to the torso)."""

    name: str
    parent: str | None
    placement: Placement = field(default_factory=Placement)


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
    """A robot rooted at ``root``, links in topological order, frames on links."""

    root: str
    links: tuple[Link, ...]
    frames: dict[str, tuple[int, np.ndarray]] = field(compare=False)


@dataclass(frozen=True)
class Robot:
    """A NAO leg model: the torso body, the 12 joints with their bodies, and named frames.

    Attributes:
        name: Short name (``"paper"``, ``"nao_v5"``, a URDF's robot name).
        torso: The torso body, everything not in the legs lumped in (torso frame).
        joints: The 12 leg joints in :data:`JOINT_NAMES` order.
        frames: Named frames; at least :data:`REQUIRED_FRAMES`.
        source: Where the numbers come from.
    """

    name: str
    torso: Inertia
    joints: tuple[Joint, ...]
    frames: tuple[Frame, ...]
    source: str = ""

    def __post_init__(self) -> None:
        names = tuple(j.name for j in self.joints)
        if names != JOINT_NAMES:
            raise ModelError(f"robot {self.name}: joints must be {JOINT_NAMES} in this order, got {names}")
        for j in self.joints:
            if j.parent is not None and j.parent not in names[: names.index(j.name)]:
                raise ModelError(f"joint {j.name}: parent {j.parent!r} must be an earlier joint or None")
        fnames = [f.name for f in self.frames]
        for req in REQUIRED_FRAMES:
            if req not in fnames:
                raise ModelError(f"robot {self.name}: frame {req!r} is missing")
        for f in self.frames:
            if f.parent is not None and f.parent not in names:
                raise ModelError(f"frame {f.name}: parent {f.parent!r} is not a joint")

    # --- data -----------------------------------------------------------------------------
    @property
    def joint_names(self) -> tuple[str, ...]:
        """The 12 NAOqi joint names, the order of every joint vector."""
        return JOINT_NAMES

    @property
    def total_mass(self) -> float:
        """Mass of all bodies (kg)."""
        return self.torso.mass + sum(j.body.mass for j in self.joints)

    @property
    def lower(self) -> np.ndarray:
        """Lower joint limits (rad)."""
        return np.array([j.lower for j in self.joints])

    @property
    def upper(self) -> np.ndarray:
        """Upper joint limits (rad)."""
        return np.array([j.upper for j in self.joints])

    @property
    def effort(self) -> np.ndarray:
        """Torque limits (N m); NaN where the model does not know one."""
        return np.array([np.nan if j.effort is None else j.effort for j in self.joints])

    @property
    def has_masses(self) -> bool:
        """True when the model carries mass (needed by the dynamics)."""
        return self.total_mass > 0.0

    @property
    def frame_names(self) -> tuple[str, ...]:
        """Every named frame, then the joint frames (by joint name)."""
        return tuple(f.name for f in self.frames) + JOINT_NAMES

    @cached_property
    def parameter_hash(self) -> str:
        """SHA-256 of every number of the model (stable across runs)."""
        return hashlib.sha256(repr((self.name, self.torso, self.joints, self.frames)).encode()).hexdigest()

    def joint(self, name: str) -> Joint:
        """The joint called ``name``."""
        choice(name, "joint", JOINT_NAMES)
        return self.joints[JOINT_NAMES.index(name)]

    def frame(self, name: str) -> Frame:
        """The named frame ``name`` (joint frames included, as identity frames on that joint)."""
        choice(name, "frame", self.frame_names)
        for f in self.frames:
            if f.name == name:
                return f
        return Frame(name, name)

    def leg_chain(self, leg: str) -> tuple[Joint, ...]:
        """The six joints of ``leg`` ("left" or "right"), hip to ankle."""
        choice(leg, "leg", LEGS)
        return self.joints[:6] if leg == "left" else self.joints[6:]

    # --- rooted trees ---------------------------------------------------------------------
    def tree(self, root: str = "torso") -> Tree:
        """The mechanism rooted at ``root`` ("torso", "l_sole" or "r_sole")."""
        choice(root, "root", ROOTS)
        return _tree(self, root)

    def to_urdf(self, path: object, root: str = "torso") -> None:
        """Write the model as a URDF rooted at ``root`` (see :mod:`naoopt.models.urdf`)."""
        from .urdf import write_urdf

        write_urdf(self, path, root)


def leg_frames(foot_height: float) -> tuple[Frame, ...]:
    """NAO's ankle frames (the ankle-roll joint origins) and soles ``foot_height`` (m) below them."""
    sole = Placement((0.0, 0.0, -foot_height))
    return (
        Frame("l_ankle", "LAnkleRoll"),
        Frame("r_ankle", "RAnkleRoll"),
        Frame("l_sole", "LAnkleRoll", sole),
        Frame("r_sole", "RAnkleRoll", sole),
    )


def body_link_name(body: str) -> str:
    """Link name of the body moving with joint ``body`` (``"torso"`` and sole roots unchanged).

    Links and joints get distinct names (NAO's own description file reuses joint names for
    links, which makes Pinocchio's frame look-ups ambiguous).
    """
    return body if body in ROOTS else body + "_link"


def _tree(robot: Robot, root: str) -> Tree:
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
