"""The motion manager's state machines (thesis 3.2.1, Table 3.1, 4.3.2). Pure Python, no rclpy.

`MotionManager` is the facade; `behavior.TABLE_3_1` and `behavior.TRANSITIONS` are the tables;
`codes.MotionCode` says why a request was answered as it was and why the state changed.
The Pinocchio adapter lives in `escher_core.motion.kinematics` (imported on demand).
"""
from escher_core.motion.behavior import (BEHAVIORS, NOT_SUPPORTED, TABLE_3_1, TRANSITIONS,
                                          check_transition, normalize_behavior)
from escher_core.motion.codes import RETRY_LATER, WARNINGS, MotionCode, MotionEvent, Reply
from escher_core.motion.config import MotionConfig
from escher_core.motion.manager import MotionManager
from escher_core.motion.signals import HandSetpoint, MotionInputs, MotionOutput

__all__ = ["BEHAVIORS", "NOT_SUPPORTED", "TABLE_3_1", "TRANSITIONS", "check_transition",
           "normalize_behavior", "RETRY_LATER", "WARNINGS", "MotionCode", "MotionEvent", "Reply",
           "MotionConfig", "HandSetpoint", "MotionInputs", "MotionManager", "MotionOutput"]
