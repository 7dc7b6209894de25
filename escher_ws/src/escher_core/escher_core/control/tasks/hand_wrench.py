"""Desired hand wrench (thesis 4.3.2): the palm's wrench (the sum of its pyramid forces, eq. 3.8,
and their moment about the palm origin) = setpoint, palm frame.

One task per hand contact, with a term while the hand is loaded and has a setpoint. The QP's
variable of a loaded contact is that wrench (tasks/base.py QpLayout), so the term is diagonal.
Weights weights.hand_wrench (force rows), weights.hand_torque (moment rows), times the setpoint's
weight in [0, 1].
"""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.model.names import HANDS

ONES = np.ones(6)


class HandWrenchTask(Task):
    def __init__(self, contact: str):
        self.contact = contact
        self.name = f"hand_wrench.{contact}"
        self.wrench = np.zeros(6)
        self.scale = 0.0       # setpoint weight in [0, 1]; 0 = no setpoint

    @classmethod
    def for_robot(cls, model, config) -> list["HandWrenchTask"]:
        return [cls(h) for h in HANDS if h in model.contacts]

    def set(self, force, torque=(0.0, 0.0, 0.0), scale: float = 1.0) -> None:
        """The setpoint: force (N) and moment about the palm origin (N*m), palm frame; scale 0 releases."""
        w = np.concatenate([np.asarray(force, dtype=float).reshape(3), np.asarray(torque, dtype=float).reshape(3)])
        if not np.all(np.isfinite(w)):
            raise ValueError(f"hand wrench setpoint must be finite (N, N m), got {w}")
        if not (0.0 <= scale <= 1.0):
            raise ValueError(f"hand wrench weight must be in [0, 1], got {scale}")
        self.wrench, self.scale = w, float(scale)

    def columns(self, layout: QpLayout) -> np.ndarray | None:
        return layout.wrench_cols(self.contact) if self.contact in layout.contacts else None

    def term(self, ctx: TaskContext) -> CostTerm | None:
        if self.scale <= 0.0 or self.contact not in ctx.layout.contacts:
            return None
        wt = ctx.config.weights
        w = self.scale * np.array([float(wt.hand_wrench)] * 3 + [float(wt.hand_torque)] * 3)
        return CostTerm(ctx.layout.wrench_cols(self.contact), ONES, self.wrench, w, diagonal=True)
