"""The ground: flat, or a slope (the paper's future work (c): "stable walk on slopes").

:class:`Ground`, the ``[ground]`` table: the ground frame in the world and gravity in it; how a
gait is laid out on a slope is on the documentation's Double support and slopes page.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class Ground:
    """The ``[ground]`` table of a problem file: the slope, 0 for flat ground.

    The gait is laid out in the ground frame S (x forward along the slope, y left, z normal to the
    ground); the torso stays upright in the world W. S in W is
    ``R_WS = Ry(-incline) Rx(lateral_incline)``.

    Attributes:
        incline: Turn of the ground about the world's y axis (rad, |incline| < 0.5): positive
            walks uphill (the plane rises along +x).
        lateral_incline: Turn about the ground's x axis (rad, |lateral_incline| < 0.5): positive
            rises to the left.

    Raises:
        InputError: A slope that is not a finite number with magnitude below 0.5 rad.
    """

    incline: float = 0.0
    lateral_incline: float = 0.0

    def __post_init__(self) -> None:
        for name in ("incline", "lateral_incline"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or abs(v) >= 0.5:
                raise InputError(f"ground.{name}", "a slope in rad with |slope| < 0.5 (29 degrees)", repr(v))
            object.__setattr__(self, name, float(v))

    @property
    def flat(self) -> bool:
        """True when the ground is level (every computation is then the flat-ground one)."""
        return self.incline == 0.0 and self.lateral_incline == 0.0

    @property
    def rotation(self) -> np.ndarray:
        """R_WS: the ground frame's axes in the world (3 x 3)."""
        a, b = self.incline, self.lateral_incline
        Ry = np.array([[math.cos(-a), 0.0, math.sin(-a)], [0.0, 1.0, 0.0], [-math.sin(-a), 0.0, math.cos(-a)]])
        Rx = np.array([[1.0, 0.0, 0.0], [0.0, math.cos(b), -math.sin(b)], [0.0, math.sin(b), math.cos(b)]])
        return Ry @ Rx

    def gravity(self, g: float = 9.81) -> tuple[float, float, float] | float:
        """Gravity in the ground frame S (and so in every sole frame), as the dynamics take it.

        Args:
            g: Its magnitude (m/s^2).

        Returns:
            ``g`` on flat ground, else the vector ``R_WS^T (0, 0, -g)`` (m/s^2, 3 numbers).
        """
        if self.flat:
            return g
        v = self.rotation.T @ np.array([0.0, 0.0, -g])
        return (float(v[0]), float(v[1]), float(v[2]))

    @property
    def torso_rotation(self) -> np.ndarray:
        """The upright torso's axes in the ground frame: R_SW = R_WS^T."""
        return self.rotation.T
