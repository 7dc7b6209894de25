"""Joint posture PD task (low weight): qdd_j = Kp (q_ref - q) - Kd qdot."""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout


class PostureTask:
    def __init__(self, q_ref: np.ndarray, joint_weights: np.ndarray, kp: float, kd: float):
        self.q_ref = np.asarray(q_ref, dtype=float).copy()
        self.joint_weights = np.asarray(joint_weights, dtype=float)
        self.kp, self.kd = float(kp), float(kd)
        self._ones = None

    def columns(self, layout: QpLayout):
        return np.arange(6, layout.nv)

    def term(self, model, layout: QpLayout) -> CostTerm:
        if self._ones is None:
            self._ones = np.ones(layout.nv - 6)
            self._cols = np.arange(6, layout.nv)
        qj, vj = model.q[7:], model.v[6:]
        b = self.kp * (self.q_ref - qj) - self.kd * vj
        return CostTerm(self._cols, self._ones, b, self.joint_weights, diagonal=True)
