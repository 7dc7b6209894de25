"""Pelvis orientation PD task: world angular acceleration of the pelvis = R @ qdd[3:6]."""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from escher_core.control.tasks.base import CostTerm, QpLayout


class PelvisOrientationTask:
    def __init__(self, weight: float, kp: float, kd: float, rotation_ref: np.ndarray | None = None):
        self.weight, self.kp, self.kd = float(weight), float(kp), float(kd)
        self.rotation_ref = np.eye(3) if rotation_ref is None else np.asarray(rotation_ref, dtype=float)

    def columns(self, layout: QpLayout):
        return np.arange(3, 6)

    def term(self, model, layout: QpLayout) -> CostTerm:
        R = model.base_rotation
        omega_world = R @ model.v[3:6]
        err = pin.log3(self.rotation_ref @ R.T)          # world-frame rotation error (rad)
        alpha_des = self.kp * err - self.kd * omega_world
        return CostTerm(np.arange(3, 6), R, alpha_des, self.weight)
