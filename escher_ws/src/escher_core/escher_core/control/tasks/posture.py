"""Joint posture PD task (low weight): qdd_j = Kp (q_ref - q) - Kd qdot.

Joint weights: weights.posture, the legs weights.posture_legs. An arm whose hand is a loaded contact
follows the contact, not its posture: its weight blends to the legs' weight with the contact's
loading weight a, w = (1 - a) w_posture + a w_legs. Gains gains.posture_kp, gains.posture_kd."""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.model.names import HANDS, SIDE_OF, arm_mask, leg_mask
from escher_core.model.postures import posture_vector


class PostureTask(Task):
    name = "posture"

    def __init__(self, joint_names, q_ref: np.ndarray):
        self.joint_names = list(joint_names)
        self.q_ref = np.asarray(q_ref, dtype=float).copy()
        self._legs = leg_mask(self.joint_names)
        self._arms = {h: arm_mask(self.joint_names, SIDE_OF[h]) for h in HANDS}
        self._cols = np.arange(6, 6 + len(self.joint_names))
        self._ones = np.ones(len(self.joint_names))

    @classmethod
    def for_robot(cls, model, config) -> list["PostureTask"]:
        return [cls(model.joint_names, posture_vector(config.posture, model.joint_names))]

    def joint_weights(self, ctx: TaskContext) -> np.ndarray:
        w = ctx.config.weights
        jw = np.where(self._legs, w.posture_legs, w.posture)
        for h, mask in self._arms.items():
            c = ctx.contacts.get(h)
            if c is not None and c.weight > 0.0:
                jw[mask] = (1.0 - c.weight) * jw[mask] + c.weight * w.posture_legs
        return jw

    def columns(self, layout: QpLayout) -> np.ndarray:
        return self._cols

    def term(self, ctx: TaskContext) -> CostTerm:
        g, model = ctx.config.gains, ctx.model
        b = float(g.posture_kp) * (self.q_ref - model.q[7:]) - float(g.posture_kd) * model.v[6:]
        return CostTerm(self._cols, self._ones, b, self.joint_weights(ctx), diagonal=True)
