"""Centroidal angular momentum rate task (low weight, eq. 3.9): kdot_d = -K_d k.

Weight weights.momentum_angular, gain gains.angular_momentum_kd."""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext


class AngularMomentumTask(Task):
    name = "angular_momentum"

    def columns(self, layout: QpLayout) -> np.ndarray:
        return layout.qdd_cols

    def term(self, ctx: TaskContext) -> CostTerm:
        model, cfg = ctx.model, ctx.config
        inv_m = 1.0 / model.mass
        kdot_des = -float(cfg.gains.angular_momentum_kd) * model.hg[3:6]
        return CostTerm(ctx.layout.qdd_cols, model.A[3:6] * inv_m,
                        (kdot_des - model.Adot_v[3:6]) * inv_m, float(cfg.weights.momentum_angular))
