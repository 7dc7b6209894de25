"""Cost terms of the whole-body QP (thesis eq. 3.9): one small class per task.

Every task gives a weighted least-squares term  w * || A x[cols] - b ||^2  over a fixed set of
columns of x = [qdd (nv), rho (16 per contact)], so the QP's sparsity never changes.
"""
from escher_core.control.tasks.base import CostTerm, QpLayout
from escher_core.control.tasks.angular_momentum import AngularMomentumTask
from escher_core.control.tasks.contact_acceleration import ContactAccelerationTask
from escher_core.control.tasks.dcm import DcmTask
from escher_core.control.tasks.hand_wrench import HandWrenchTask
from escher_core.control.tasks.pelvis_orientation import PelvisOrientationTask
from escher_core.control.tasks.posture import PostureTask

__all__ = ["AngularMomentumTask", "ContactAccelerationTask", "CostTerm", "DcmTask",
           "HandWrenchTask", "PelvisOrientationTask", "PostureTask", "QpLayout"]
