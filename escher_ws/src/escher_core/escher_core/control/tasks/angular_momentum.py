"""Centroidal angular momentum rate task (low weight, eq. 3.9): kdot_d = -K_d k."""
from __future__ import annotations

from escher_core.control.tasks.base import CostTerm, QpLayout


class AngularMomentumTask:
    def __init__(self, weight: float, kd: float):
        self.weight, self.kd = float(weight), float(kd)

    def columns(self, layout: QpLayout):
        return layout.qdd_cols

    def term(self, model, layout: QpLayout) -> CostTerm:
        inv_m = 1.0 / model.mass
        kdot_des = -self.kd * model.hg[3:6]
        return CostTerm(layout.qdd_cols, model.A[3:6] * inv_m,
                        (kdot_des - model.Adot_v[3:6]) * inv_m, self.weight)
