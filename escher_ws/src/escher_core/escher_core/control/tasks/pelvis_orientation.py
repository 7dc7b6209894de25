"""Pelvis orientation PD task: world angular acceleration of the pelvis = R @ qdd[3:6].

    alpha_d = K_p log(R_ref R^T) - K_d omega        (world frame)

The reference is the pelvis upright at its yaw of the handover. Weight weights.pelvis_orientation,
gains gains.pelvis_kp, gains.pelvis_kd."""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext

_COLS = np.arange(3, 6)


class PelvisOrientationTask(Task):
    name = "pelvis_orientation"

    def __init__(self):
        self.rotation_ref = np.eye(3)

    def activate(self, ctx: TaskContext) -> None:
        """Upright at the current yaw."""
        R = ctx.model.base_rotation
        yaw = np.arctan2(R[1, 0], R[0, 0])
        c, s = np.cos(yaw), np.sin(yaw)
        self.rotation_ref = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    def columns(self, layout: QpLayout) -> np.ndarray:
        return _COLS

    def term(self, ctx: TaskContext) -> CostTerm:
        model, g = ctx.model, ctx.config.gains
        R = model.base_rotation
        omega_world = R @ model.v[3:6]
        err = pin.log3(self.rotation_ref @ R.T)          # world-frame rotation error (rad)
        alpha_des = float(g.pelvis_kp) * err - float(g.pelvis_kd) * omega_world
        return CostTerm(_COLS, R, alpha_des, float(ctx.config.weights.pelvis_orientation))
