"""The motion manager's state machines (thesis 3.2.1, Table 3.1, 4.3.2). Pure Python, no rclpy.

`MotionManager` is the facade; `behavior.TABLE_3_1` and `behavior.TRANSITIONS` are the tables.
The Pinocchio adapter lives in `escher_core.motion.kinematics` (imported on demand).
"""
from escher_core.motion.behavior import (BEHAVIORS, NOT_SUPPORTED, TABLE_3_1, TRANSITIONS,
                                          check_transition, normalize_behavior)
from escher_core.motion.config import MotionConfig
from escher_core.motion.manager import (HANDS, HandSetpoint, MotionInputs, MotionManager,
                                         MotionOutput, normalize_hand)

__all__ = ["BEHAVIORS", "NOT_SUPPORTED", "TABLE_3_1", "TRANSITIONS", "check_transition",
           "normalize_behavior", "MotionConfig", "HANDS", "HandSetpoint", "MotionInputs",
           "MotionManager", "MotionOutput", "normalize_hand"]
