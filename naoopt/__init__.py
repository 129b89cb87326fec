"""naoopt: NAO biped leg kinematics and dynamics in CasADi, as C code, and gait optimisation.

Implements and extends Hashemi & Ghaffari Jadidi, "Dynamic Modeling and Control Study of the
NAO Biped Robot with Improved Trajectory Planning". Joint vectors are in
:data:`naoopt.models.JOINT_NAMES` order (NAOqi's names, zero positions and signs); SI units.
"""

from __future__ import annotations

from ._validate import evaluate
from .errors import CompilerError, InputError, ModelError, NaooptError, UnknownNameError, UnreachableError

__version__ = "0.1.0"

__all__ = [
    "evaluate",
    "CompilerError",
    "InputError",
    "ModelError",
    "NaooptError",
    "UnknownNameError",
    "UnreachableError",
]
