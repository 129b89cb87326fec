"""Robot models: the paper's, NAO H25 V5's, and any NAO description file.

Example:
    >>> from naoopt import models
    >>> robot = models.nao_v5()
    >>> robot.joint_names[:2]
    ('LHipYawPitch', 'LHipRoll')
"""

from __future__ import annotations

from functools import cache

from .nao_v5 import nao_v5 as _nao_v5
from .paper import paper as _paper
from .robot import JOINT_NAMES, LEGS, REQUIRED_FRAMES, ROOTS, Frame, Inertia, Joint, Placement, Robot, Tree
from .urdf import from_urdf, write_urdf

BUILTIN = ("paper", "nao_v5")


@cache
def paper() -> Robot:
    """The paper's 12-joint, 5-mass model (see :mod:`naoopt.models.paper`)."""
    return _paper()


@cache
def nao_v5() -> Robot:
    """NAO H25 V5's legs with the head and arms lumped in the torso (see :mod:`naoopt.models.nao_v5`)."""
    return _nao_v5()


def load(spec: str) -> Robot:
    """A model by name (``"paper"``, ``"nao_v5"``) or by the path of a URDF file."""
    if spec == "paper":
        return paper()
    if spec == "nao_v5":
        return nao_v5()
    return from_urdf(spec)


__all__ = [
    "BUILTIN",
    "JOINT_NAMES",
    "LEGS",
    "REQUIRED_FRAMES",
    "ROOTS",
    "Frame",
    "Inertia",
    "Joint",
    "Placement",
    "Robot",
    "Tree",
    "from_urdf",
    "load",
    "nao_v5",
    "paper",
    "write_urdf",
]
