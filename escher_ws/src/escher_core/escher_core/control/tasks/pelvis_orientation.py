"""Pelvis orientation PD task: world angular acceleration of the pelvis = R @ qdd[3:6].

    alpha_d = K_p log(R_ref R^T) - K_d omega        (world frame)

The reference is the pelvis upright at its yaw of the handover (a walk turns it: set_yaw). Weight weights.pelvis_orientation,
gains gains.pelvis_kp, gains.pelvis_kd."""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.rotations import rot_z, yaw_of

_COLS = np.arange(3, 6)


class PelvisOrientationTask(Task):
    name = "pelvis_orientation"

    def __init__(self):
        self.rotation_ref = np.eye(3)

    def activate(self, ctx: TaskContext) -> None:
        """Upright at the current yaw."""
        self.set_yaw(yaw_of(ctx.model.base_rotation))

    def set_yaw(self, yaw: float) -> None:
        """The reference: upright at heading `yaw` (rad, world)."""
        self.rotation_ref = rot_z(float(yaw))

    def columns(self, layout: QpLayout) -> np.ndarray:
        return _COLS

    def term(self, ctx: TaskContext) -> CostTerm:
        model, g = ctx.model, ctx.config.gains
        R = model.base_rotation
        omega_world = R @ model.v[3:6]
        err = pin.log3(self.rotation_ref @ R.T)          # world-frame rotation error (rad)
        alpha_des = float(g.pelvis_kp) * err - float(g.pelvis_kd) * omega_world
        return CostTerm(_COLS, R, alpha_des, float(ctx.config.weights.pelvis_orientation))
