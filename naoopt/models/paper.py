"""The paper's 12-joint, 5-mass model (Hashemi & Ghaffari Jadidi, Tables 2-4, Eqs. 13-16), rooted at the torso.

How its tables are read is in the documentation's design notes (Interpretations of the paper) and
on its Models page.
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
    """The paper's model, read from its Tables 2-4 and rooted at the torso.

    The paper's chain runs from the right foot to the left (theta_1..theta_12 = RAnkleRoll ...
    LAnkleRoll, Table 2; its right-leg angles are the negatives of NAOqi's). Read here: the torso
    frame is the midpoint between the hip joints (L_7 = 100 mm spans them); tibia 102.75 mm, thigh
    100 mm (Table 3); the masses of Table 4 are grams, the fifth printed ``m_6`` is m5, and each
    rides after the last joint before it in the chain (Eq. 15: m1 on the right tibia, m2 on the
    right thigh, m3 on the torso, m4 on the left thigh, m5 on the left tibia), its Table 3 CoM
    vector measured from that joint; nothing rides on the ankle links (hence the paper's T11 =
    T12 = 0); the inertias are diagonal about each CoM; the soles are 45.19 mm below the ankles
    (NAO's FootHeight); the yaw-pitch axes are NAO's; the joint and torque limits, which the paper
    does not give, are NAO V5's; there is no rotor inertia.

    Returns:
        The model ``"paper"``: 3.110 kg on five bodies.
    """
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
