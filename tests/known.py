"""Small known problems shared by the tests: models, seeded joint vectors, Pinocchio references.

Everything here is independent of the code under test except where it calls the package's public
functions to *produce* the input of a reference (e.g. writing a URDF); the references themselves
come from Pinocchio or plain numpy.
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pinocchio as pin

from naoopt import models

MODEL_NAMES = ("paper", "nao_v5")
LEGS = ("left", "right")
SOLE = {"left": "l_sole", "right": "r_sole"}
ANKLE = {"left": "l_ankle", "right": "r_ankle"}
COLS = {"left": slice(0, 6), "right": slice(6, 12)}
HIP_JOINT = {"left": 0, "right": 6}  # index of the leg's HipYawPitch in robot.joints

#: NAOqi's 12 leg joints, written out here (not imported) so the tests check the package's list.
NAOQI_JOINTS = (
    "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
    "RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
)  # fmt: skip

#: Table 4 of the paper, grams: m1..m5.
PAPER_MASSES_G = (435.98, 605.72, 1026.28, 605.72, 435.98)
#: NAO H25 V5 masses (kg): the 12 leg links, and the bodies lumped into the torso.
V5_LEG_MASS = 2.41488
V5_TORSO_MASS = 1.04956
V5_HEAD_MASS = 0.68375  # Neck 0.07842 + Head 0.60533
V5_ARMS_MASS = 1.15716  # 2 x (shoulder, bicep, elbow, forearm, wrist)


def robot(name: str) -> models.Robot:
    """A built-in model by name."""
    return {"paper": models.paper, "nao_v5": models.nao_v5}[name]()


def random_q(robot: models.Robot, n: int, seed: int, margin: float = 0.0) -> np.ndarray:
    """``n`` joint vectors (n x 12) drawn uniformly within the limits shrunk by ``margin`` (rad)."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.lower + margin, robot.upper - margin
    return lo + (hi - lo) * rng.random((n, 12))


# --- CasADi batch evaluation ---------------------------------------------------------------------
def blocks_to_stack(M: object, rows: int, cols: int) -> np.ndarray:
    """A horizontal concatenation of ``rows`` x ``cols`` blocks (as ``.map`` returns) -> (N, rows, cols)."""
    A = np.asarray(M, dtype=float)
    n = A.shape[1] // cols
    return A.reshape(rows, n, cols).transpose(1, 0, 2)


def stack_to_blocks(S: np.ndarray) -> np.ndarray:
    """(N, rows, cols) -> the horizontal concatenation (rows x N*cols) a mapped Function takes."""
    S = np.asarray(S, dtype=float)
    n, rows, cols = S.shape
    return S.transpose(1, 0, 2).reshape(rows, n * cols)


def fk_many(f: ca.Function, Q: np.ndarray) -> np.ndarray:
    """Evaluate an FK Function (q (k) -> T (4x4)) at the rows of ``Q`` at once: (N, 4, 4)."""
    return blocks_to_stack(f.map(Q.shape[0])(Q.T), 4, 4)


def ik_many(f: ca.Function, Ts: np.ndarray) -> dict[str, np.ndarray]:
    """Evaluate an IK Function (T (4x4) -> q, reach[, q_all]) at many poses (N, 4, 4) at once.

    Returns ``q`` (N, 6), ``reach`` (N,) and, if the Function has it, ``q_all`` (N, 6, 8).
    """
    n = Ts.shape[0]
    out = f.map(n)(T=stack_to_blocks(Ts))
    res = {"q": np.asarray(out["q"]).T, "reach": np.asarray(out["reach"]).reshape(-1)}
    if "q_all" in out:
        res["q_all"] = blocks_to_stack(out["q_all"], 6, 8)
    return res


def leg_q(Q6: np.ndarray, leg: str) -> np.ndarray:
    """Embed the leg's six angles (N x 6) in zero 12-vectors (N x 12)."""
    Q = np.zeros((Q6.shape[0], 12))
    Q[:, COLS[leg]] = Q6
    return Q


# --- geometry (numpy, independent of naoopt._spatial) --------------------------------------------
def rotation_angles(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Angles (rad) of the rotations Ra Rb^T for stacks (N, 3, 3); accurate near zero (atan2 form)."""
    E = np.einsum("nij,nkj->nik", Ra, Rb)
    w = np.stack([E[:, 2, 1] - E[:, 1, 2], E[:, 0, 2] - E[:, 2, 0], E[:, 1, 0] - E[:, 0, 1]], axis=1)
    return np.arctan2(np.linalg.norm(w, axis=1) / 2.0, (np.einsum("nii->n", E) - 1.0) / 2.0)


def random_rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` rotation matrices (n, 3, 3) uniformly distributed (QR of Gaussian matrices, signs fixed)."""
    Qm, Rm = np.linalg.qr(rng.normal(size=(n, 3, 3)))
    Qm = Qm * np.sign(np.diagonal(Rm, axis1=1, axis2=2))[:, None, :]
    Qm[np.linalg.det(Qm) < 0, :, 0] *= -1
    return Qm


def inverse_transforms(T: np.ndarray) -> np.ndarray:
    """Inverses of rigid transforms (N, 4, 4)."""
    out = np.zeros_like(T)
    Rt = T[:, :3, :3].transpose(0, 2, 1)
    out[:, :3, :3] = Rt
    out[:, :3, 3] = -np.einsum("nij,nj->ni", Rt, T[:, :3, 3])
    out[:, 3, 3] = 1.0
    return out


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# --- Pinocchio references -------------------------------------------------------------------------
def pinocchio_model(robot: models.Robot, folder: Path, root: str = "torso") -> pin.Model:
    """Write ``robot`` rooted at ``root`` as URDF into ``folder`` and load it with Pinocchio."""
    path = Path(folder) / f"{robot.name}_{root}.urdf"
    robot.to_urdf(path, root=root)
    return pin.buildModelFromUrdf(str(path))


def pin_configuration(model: pin.Model, q: np.ndarray) -> np.ndarray:
    """Pinocchio's configuration vector for the NAOqi-ordered joint vector ``q`` (matched by name)."""
    x = pin.neutral(model)
    for name, angle in zip(NAOQI_JOINTS, q, strict=True):
        jid = model.getJointId(name)
        assert jid < model.njoints, f"joint {name} not in the Pinocchio model"
        assert model.joints[jid].nq == 1
        x[model.joints[jid].idx_q] = angle
    return x


def pin_frame_poses(model: pin.Model, frames: tuple[str, ...], Q: np.ndarray) -> dict[str, np.ndarray]:
    """World poses (N, 4, 4) of the named frames at the joint vectors ``Q`` (N x 12), by Pinocchio."""
    data = model.createData()
    ids = {}
    for f in frames:
        assert model.existFrame(f), f"frame {f} not in the Pinocchio model"
        ids[f] = model.getFrameId(f)
    out = {f: np.zeros((Q.shape[0], 4, 4)) for f in frames}
    for k, q in enumerate(Q):
        pin.forwardKinematics(model, data, pin_configuration(model, q))
        pin.updateFramePlacements(model, data)
        for f in frames:
            out[f][k] = data.oMf[ids[f]].homogeneous
    return out


def pin_mass_distribution(model: pin.Model, data: pin.Data) -> tuple[float, np.ndarray, np.ndarray]:
    """Total mass, CoM and inertia about the CoM (world axes) of every body, after forward kinematics.

    Summed by hand over ``model.inertias`` *including* index 0: Pinocchio's own ``centerOfMass`` and
    ``computeTotalMass`` leave out the inertia merged into the universe (the fixed root link's).
    """
    bodies = []
    for j in range(model.njoints):
        I, X = model.inertias[j], data.oMi[j]
        bodies.append((I.mass, X.rotation @ I.lever + X.translation, X.rotation @ I.inertia @ X.rotation.T))
    mass = sum(b[0] for b in bodies)
    com = sum(m * c for m, c, _ in bodies) / mass
    inertia = sum(Ic + m * ((c - com) @ (c - com) * np.eye(3) - np.outer(c - com, c - com)) for m, c, Ic in bodies)
    return mass, com, inertia
