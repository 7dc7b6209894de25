"""Swing-foot task: the sole frame of a foot in the air follows its trajectory (eq. 3.6 on the sole
frame: frame_tracking.py). One task per foot; it has a term while its foot is not a contact
(contact weight 0, so not in this tick's layout) and has a swing target (a locomotion.swing
.SwingSample, set through MomentumController.set_swing_target). Weights weights.swing_foot (position rows, m/s^2) and
weights.swing_foot_rotation (rad/s^2); gains gains.swing_kp, swing_kd, swing_rotation_kp,
swing_rotation_kd.
"""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.control.tasks.frame_tracking import frame_tracking_term
from escher_core.model.names import FEET


class SwingFootTask(Task):
    def __init__(self, contact: str, support: np.ndarray):
        self.contact = contact
        self.name = f"swing_foot.{contact}"
        self.support = np.asarray(support)
        self.reference = None          # a SwingSample (escher_core.locomotion.swing); None = no target
        self.error = np.zeros(6)       # last [position (m); rotation (rad)] error

    @classmethod
    def for_robot(cls, model, config) -> list["SwingFootTask"]:
        return [cls(f, model.jacobian_support(f)) for f in FEET if f in model.contacts]

    def columns(self, layout: QpLayout) -> np.ndarray | None:
        return None if self.contact in layout.contacts else self.support

    def term(self, ctx: TaskContext) -> CostTerm | None:
        ref = self.reference
        if ref is None or self.contact in ctx.layout.contacts:
            return None
        g, wt = ctx.config.gains, ctx.config.weights
        term, self.error = frame_tracking_term(
            ctx.model, self.contact, self.support, ref,
            (g.swing_kp, g.swing_kd, g.swing_rotation_kp, g.swing_rotation_kd),
            (wt.swing_foot, wt.swing_foot_rotation))
        return term
