"""Cost terms of the whole-body QP (thesis eq. 3.9): one Task per file (base.py: the interface).

TASKS is what the controller runs, in this order (the order the terms are summed in). Adding a task
is one new file with a Task subclass and one line here.
"""
from escher_core.control.tasks.angular_momentum import AngularMomentumTask
from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.control.tasks.contact_acceleration import ContactAccelerationTask
from escher_core.control.tasks.dcm import DcmTask
from escher_core.control.tasks.hand_pose import HandPoseTask
from escher_core.control.tasks.hand_wrench import HandWrenchTask
from escher_core.control.tasks.look import LookTask
from escher_core.control.tasks.pelvis_orientation import PelvisOrientationTask
from escher_core.control.tasks.posture import PostureTask
from escher_core.control.tasks.swing_foot import SwingFootTask

TASKS: tuple[type[Task], ...] = (
    DcmTask,
    AngularMomentumTask,
    PelvisOrientationTask,
    PostureTask,
    ContactAccelerationTask,
    SwingFootTask,
    HandPoseTask,
    LookTask,
    HandWrenchTask,
)

__all__ = ["TASKS", "AngularMomentumTask", "ContactAccelerationTask", "CostTerm", "DcmTask", "HandPoseTask",
           "HandWrenchTask", "LookTask", "PelvisOrientationTask", "PostureTask", "QpLayout", "SwingFootTask", "Task",
           "TaskContext"]
