"""Named joint postures of the ESCHER model (radians, keyed by the URDF joint names): robot data,
shared by the simulator (reset, joint hold), the controller (posture reference), the client (the
hand-to-box path) and the tools.

NOMINAL_STANCE: the stand-prep posture of the joint hold and the posture-task reference of the
controller. Knees bent 0.6 rad, hip pitch -0.3, ankle pitch -0.3 (so the feet stay flat and the
pelvis upright), feet under the hips, arms hanging slightly away from the body, elbows bent.
Standing in it on flat ground the pelvis origin is 0.984 m up and the CoM about 1.0 m up, over the
centre of the support polygon in y and 2 cm behind the sole centres in x.

HAND_ON_BOX: NOMINAL_STANCE with the right arm reaching forward-down so that the right palm pad
lies flat on the top of the box of config/scenario_box.yaml: the r_palm frame is then parallel to
the world (z up = the box's normal force direction, x forward) with its origin at
(0.42, -0.30, 1.20) m when the robot stands at the scenario's base pose (0, 0), yaw 0 (pelvis
origin 0.984 m up). Upper arm forward-down, forearm about horizontal, hand horizontal with the pad
(on the hand's palm face) down: shoulder_pitch + elbow_pitch + wrist_pitch = -pi/2, solved
numerically with Pinocchio (shoulder_roll 0 puts the palm at the shoulder's y).
tests/core/model/test_description.py and tests/core/sim/test_world.py check the palm lands on the box top.

HAND_ON_TABLE: the start of the thesis 4.4 CoM shift in config/scenario_table.yaml. Crouched
(knees 1.72 rad), torso pitched 0.71 rad forward and yawed 0.30 rad to the left, right arm reaching
forward-down almost straight (elbow -0.39 rad) with the palm pad flat (z up, yaw 0) on the 0.72 m
table top at (0.66, -0.11, 0.72) m, soles at the NOMINAL_STANCE place (toes at x = 0.14 m), pelvis
upright at (-0.087, -0.033) m, CoM at (0.042, 0.0, 0.76) m. Solved by whole-body inverse
kinematics with Pinocchio (tools/com_shift_feasibility.py --posture prints it): hard tasks soles,
pelvis orientation, palm pose and CoM; torso, head and left arm held at their reference. From here
the CoM can move 0.30 m forward (rising 0.13 m, which keeps the arm nearly straight as the shoulder
passes over the palm) with every joint torque inside its URDF limit (the tool's static check).

Every posture holds all 38 joints; `posture_vector(name_or_dict, joint_names)` turns one into an
array in a given joint order; `arm_posture(side, ...)` writes one arm's ten joints (a building block
of the postures above and of tools/com_shift_feasibility.py's IK references).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from escher_core.model.names import PREFIX, check_side

_LEGS = {
    f"{s}_{j}": v
    for s in PREFIX.values()
    for j, v in (("hip_yaw", 0.0), ("hip_roll", 0.0), ("hip_pitch", -0.3), ("knee", 0.6),
                 ("ankle_pitch", -0.3), ("ankle_roll", 0.0))
}
_TORSO_HEAD = {"torso_yaw": 0.0, "torso_pitch": 0.0, "torso_roll": 0.0,
               "neck_yaw": 0.0, "neck_pitch": 0.0, "lidar_roll": 0.0}


def arm_posture(side: str, shoulder_pitch: float, shoulder_roll: float, elbow_pitch: float,
                wrist_pitch: float) -> dict[str, float]:
    """The ten joints (rad) of one arm ("left" or "right"): the given shoulder pitch / roll, elbow
    pitch and wrist pitch, shoulder yaw, elbow roll and wrist yaw 0, fingers slightly closed."""
    s = PREFIX[check_side(side)]
    return {f"{s}_shoulder_pitch": shoulder_pitch, f"{s}_shoulder_roll": shoulder_roll,
            f"{s}_shoulder_yaw": 0.0, f"{s}_elbow_pitch": elbow_pitch, f"{s}_elbow_roll": 0.0,
            f"{s}_wrist_pitch": wrist_pitch, f"{s}_wrist_yaw": 0.0,
            f"{s}_finger_1": 0.2, f"{s}_finger_2": 0.2, f"{s}_thumb": 0.0}


NOMINAL_STANCE: dict[str, float] = {
    **_LEGS, **_TORSO_HEAD,
    **arm_posture("left", 0.1, 0.15, -0.4, 0.0),
    **arm_posture("right", 0.1, -0.15, -0.4, 0.0),
}

# Right arm on the box top (planar IK in the sagittal plane, see module docstring).
HAND_ON_BOX: dict[str, float] = {
    **NOMINAL_STANCE,
    **arm_posture("right", -0.3320, 0.0, -1.4794, 0.2406),
}

# Waypoints that bring the right palm onto the box top without sweeping through the box's near
# face (x = 0.30 m): fold the forearm up first, then reach over the top to 0.15 m above the
# landing point (palm flat, same planar IK), then descend. Straight joint-space segments between
# them keep the pad corners at least 3.8 cm clear of the box (checked with Pinocchio).
ARM_FOLDED: dict[str, float] = {**NOMINAL_STANCE, **arm_posture("right", 0.1, 0.0, -2.3, 1.4)}
ABOVE_BOX: dict[str, float] = {**NOMINAL_STANCE, **arm_posture("right", -0.5697, 0.0, -1.7476, 0.7465)}
HAND_TO_BOX_PATH: tuple[str, ...] = ("nominal_stance", "arm_folded", "above_box", "hand_on_box")

# Crouched behind the table, right palm on its top (whole-body IK, see module docstring).
HAND_ON_TABLE: dict[str, float] = {
    **NOMINAL_STANCE,
    **{f"{s}_{j}": v for s in PREFIX.values()
       for j, v in (("hip_roll", 0.0650), ("hip_pitch", -1.0267), ("knee", 1.7181),
                    ("ankle_pitch", -0.6915), ("ankle_roll", -0.0650))},
    "torso_yaw": 0.3000, "torso_pitch": 0.7081, "torso_roll": -0.0022,
    "l_shoulder_pitch": 0.0981, "l_shoulder_roll": 0.1498, "l_elbow_pitch": -0.4004, "neck_pitch": 0.0005,
    "r_shoulder_pitch": -1.3726, "r_shoulder_roll": 0.0392, "r_shoulder_yaw": 0.0155,
    "r_elbow_pitch": -0.3852, "r_elbow_roll": 0.0226, "r_wrist_pitch": -0.5204, "r_wrist_yaw": -0.3490,
}

POSTURES: dict[str, dict[str, float]] = {"nominal_stance": NOMINAL_STANCE,
                                         "hand_on_box": HAND_ON_BOX,
                                         "arm_folded": ARM_FOLDED,
                                         "above_box": ABOVE_BOX,
                                         "hand_on_table": HAND_ON_TABLE}


def posture_vector(posture: str | Mapping[str, float], joint_names: Sequence[str]) -> np.ndarray:
    """Joint angles (rad) of `posture` (a name in POSTURES or a name->angle dict) in `joint_names` order.

    Raises ValueError for an unknown posture name or a joint the posture does not define.
    """
    if isinstance(posture, str):
        if posture not in POSTURES:
            raise ValueError(f"unknown posture {posture!r}; known: {sorted(POSTURES)}")
        posture = POSTURES[posture]
    missing = [n for n in joint_names if n not in posture]
    if missing:
        raise ValueError(f"posture does not define joints {missing}")
    return np.array([float(posture[n]) for n in joint_names])
