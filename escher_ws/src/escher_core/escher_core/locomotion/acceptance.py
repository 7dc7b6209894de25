"""The acceptance walks of issue 13, written once for the tests, tools/walk_closed_loop.py and the
`escher walk` command: goals of the stance frame (m, rad) and the explicit 6-step list (side, x, y,
yaw in the start stance frame)."""
from __future__ import annotations

import math

from escher_core.locomotion.footsteps import Pose2D
from escher_core.model.postures import arm_posture

GOALS = {
    "forward": Pose2D(2.0, 0.0, 0.0),
    "turn": Pose2D(0.0, 0.0, math.pi / 2),
    "sidestep": Pose2D(0.0, 0.5, 0.0),
    "push": Pose2D(1.0, 0.0, 0.0),        # walked while pushed sideways in single support
    "manipulate": Pose2D(1.0, 0.0, 0.0),  # walk_manipulate, the right arm teleoperated
}

SIX_STEPS = [("left", 0.20, 0.10, 0.0), ("right", 0.40, -0.10, 0.0), ("left", 0.60, 0.12, math.radians(10)),
             ("right", 0.75, -0.07, math.radians(20)), ("left", 0.85, 0.16, math.radians(30)),
             ("right", 0.95, -0.0132, math.radians(30))]

PUSH_NEWTONS = 60.0     # N, lateral, on the pelvis
PUSH_DURATION = 0.1     # s
PUSH_STEP = 2           # during the swing of this step (0-based), from 30 % of it
PUSH_AT = 0.3

# walk_manipulate: the right arm's joint teleop target while walking 1 m (raised forward, elbow bent)
MANIPULATE_ARM = arm_posture("right", -0.6, -0.2, -1.0, 0.3)
MANIPULATE_DISTANCE = 1.0          # m
ARM_TOLERANCE_DEG = 2.0
