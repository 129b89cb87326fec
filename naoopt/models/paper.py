"""The paper's 12-joint, 5-mass model (Hashemi & Ghaffari Jadidi, Tables 2-4, Eqs. 13-16).

The paper writes one chain from the right (support) foot up the right leg, across the hips and
down the left leg (joints theta_1..theta_12 = RAnkleRoll ... LAnkleRoll, Table 2), with joint
vectors ``L_i`` (Table 3) and five masses, each riding after the last joint before it (Eq. 15).
Here the same mechanism is rooted at the torso as every model of the package is; the chain
angles of the paper's right leg are the negatives of NAOqi's angles (its frames run foot to hip).

Interpretations (also in the README):

- Torso frame: the midpoint between the two hip joints (the paper has no hip offset below a
  torso origin; L_7 = 100 mm spans the hips).
- Joint vectors: tibia L_3 = L_11 = 102.75 mm, thigh L_4 = L_10 = 100 mm (Table 3).
- Masses (Table 4, grams): m1 = 435.98 (right shank and foot) rides on the right tibia, m2 =
  605.72 (right thigh) on the right thigh, m3 = 1026.28 (torso) on the torso, m4 on the left
  thigh, m5 (printed "m_6", a typo) on the left tibia. The CoM vectors of Table 3 are given
  from the joint before each mass in the paper's chain (m1 from the right ankle, m2 from the
  right knee, m3 from the right hip, m4 from the left hip, m5 from the left knee), so e.g. the
  right thigh's CoM is 100 - 66.79 = 33.21 mm below the hip, as the left thigh's (-33.21) is.
  No mass rides on the ankle links or the feet: which is why the paper finds T11 = T12 = 0.
- Inertias (Table 4) are diagonal, kg m^2, about each CoM, axes parallel to the torso's at zero.
- The soles are 45.19 mm below the ankles (NAO's FootHeight; the paper gives none).
- The yaw-pitch axes are NAO's, (0, 1, -1)/sqrt(2) left and (0, 1, 1)/sqrt(2) right (Table 2
  says "Y-Z").
- Joint and torque limits, which the paper does not give, are NAO V5's (see ``nao_v5``).
"""

from __future__ import annotations

from .nao_v5 import FOOT_HEIGHT, nao_v5
from .robot import Inertia, Joint, Placement, Robot, leg_frames

SOURCE = "Hashemi & Ghaffari Jadidi, Tables 2-4 (masses in g, CoM vectors in mm); limits of NAO H25 V5"
TIBIA = 0.10275
THIGH = 0.100
HIP_HALF_WIDTH = 0.050
_THIGH_I = (0.0018, 0.0, 0.0, 0.0018, 0.0, 0.0010)
_SHANK_I = (0.0012, 0.0, 0.0, 0.0012, 0.0, 0.0006)


def paper() -> Robot:
    """The paper's model (see the module docstring for every interpretation)."""
    v5 = nao_v5()
    s = 1.0 / 2.0**0.5
    bodies = {
        "LHipPitch": Inertia(0.60572, (-0.00338, -0.00003, -0.03321), _THIGH_I),  # m4, Table 3 L_m4
        "LKneePitch": Inertia(0.43598, (0.00366, 0.00152, -0.06403), _SHANK_I),  # m5, L_m5
        "RHipPitch": Inertia(0.60572, (-0.00368, 0.00003, 0.06679 - THIGH), _THIGH_I),  # m2, L_m2 from the knee
        "RKneePitch": Inertia(0.43598, (0.00366, -0.00152, 0.03872 - TIBIA), _SHANK_I),  # m1, L_m1 from the ankle
    }
    offsets = {"HipYawPitch": (0.0, 0.0, 0.0), "KneePitch": (0.0, 0.0, -THIGH), "AnklePitch": (0.0, 0.0, -TIBIA)}
    joints = []
    for ref in v5.joints:
        kind = ref.name[1:]
        xyz = offsets.get(kind, (0.0, 0.0, 0.0))
        axis = ref.axis
        if kind == "HipYawPitch":
            side = 1.0 if ref.name[0] == "L" else -1.0
            xyz = (0.0, side * HIP_HALF_WIDTH, 0.0)
            axis = (0.0, s, -side * s)
        body = bodies.get(ref.name, Inertia())
        joints.append(
            Joint(ref.name, ref.parent, Placement(xyz), axis, ref.lower, ref.upper, ref.effort, ref.velocity, body)
        )
    # m3 from the right hip (joint 6): y = 50.06 mm from the right hip is 0.06 mm from the midpoint.
    torso = Inertia(1.02628, (-0.00480, 0.05006 - HIP_HALF_WIDTH, 0.12727), (0.0049, 0.0, 0.0, 0.0047, 0.0, 0.0016))
    frames = leg_frames(FOOT_HEIGHT)
    return Robot("paper", torso, tuple(joints), frames, SOURCE)
