"""Hand pose task (Stand Cartesian Teleop, thesis Table 3.1): the palm frame of a free hand moves to
a commanded pose along a minimum-jerk path and holds it (eq. 3.6 on the palm frame:
frame_tracking.py).

One task per hand; it has a term while its hand is not a loaded contact and has a target
(MomentumController.set_hand_pose). A move starts from where the reference is (the palm's measured
pose when no move was under way), so a new target never makes the reference jump. While a target is
set the arm is released from the posture task (posture.release), as a loaded hand's is. Weights
weights.hand_pose (m/s^2) and weights.hand_pose_rotation (rad/s^2); gains gains.hand_pose_kp,
hand_pose_kd, hand_pose_rotation_kp, hand_pose_rotation_kd.
"""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.control.tasks.frame_tracking import frame_tracking_term
from escher_core.model.names import HANDS
from escher_core.trajectory import PoseMove


class HandPoseTask(Task):
    def __init__(self, contact: str, support: np.ndarray):
        self.contact = contact
        self.name = f"hand_pose.{contact}"
        self.support = np.asarray(support)
        self.move: PoseMove | None = None     # None: no target
        self.error = np.zeros(6)              # last [position (m); rotation (rad)] error

    @classmethod
    def for_robot(cls, model, config) -> list["HandPoseTask"]:
        return [cls(h, model.jacobian_support(h)) for h in HANDS if h in model.contacts]

    def set(self, position, rotation, t: float, duration: float, current: tuple) -> None:
        """Move the palm frame to (position (3,) m, rotation (3, 3)), world, over `duration` s from
        t; `current` = the palm's measured (position, rotation), used when no move is under way."""
        p1 = np.asarray(position, dtype=float).reshape(3)
        R1 = np.asarray(rotation, dtype=float).reshape(3, 3)
        if not (np.all(np.isfinite(p1)) and np.all(np.isfinite(R1))):
            raise ValueError("hand pose target must be finite")
        if not np.allclose(R1.T @ R1, np.eye(3), atol=1e-6) or np.linalg.det(R1) < 0.0:
            raise ValueError("hand pose target rotation must be a rotation matrix")
        if self.move is not None:
            ref = self.move(t)
            p0, R0 = ref.position, ref.rotation
        else:
            p0, R0 = current
        self.move = PoseMove(p0, R0, p1, R1, t, duration)

    def release(self) -> None:
        self.move = None

    def columns(self, layout: QpLayout) -> np.ndarray | None:
        return None if self.contact in layout.contacts else self.support

    def term(self, ctx: TaskContext) -> CostTerm | None:
        if self.move is None or self.contact in ctx.layout.contacts:
            return None
        g, wt = ctx.config.gains, ctx.config.weights
        term, self.error = frame_tracking_term(
            ctx.model, self.contact, self.support, self.move(ctx.t),
            (g.hand_pose_kp, g.hand_pose_kd, g.hand_pose_rotation_kp, g.hand_pose_rotation_kd),
            (wt.hand_pose, wt.hand_pose_rotation))
        return term
