"""Contact not accelerating (high weight): J_c qdd + J_c_dot v = -K_d v_c  (eq. 3.6 with x_c_dd = 0).

One task per contact, with a term while the contact is loaded. Uses the 6-D classical acceleration
of the contact frame, equivalent to its 4 corner points not accelerating; the small damping term
removes residual contact velocity. Weight weights.contact times the contact's task_scale (at least
1e-3; the motion manager raises a hand's while it is a support, thesis 4.3.2), gain gains.contact_kd.
"""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext


class ContactAccelerationTask(Task):
    def __init__(self, contact: str, support: np.ndarray):
        self.contact = contact
        self.name = f"contact_acceleration.{contact}"
        self.support = np.asarray(support)

    @classmethod
    def for_robot(cls, model, config) -> list["ContactAccelerationTask"]:
        return [cls(c, model.jacobian_support(c)) for c in model.contacts]

    def columns(self, layout: QpLayout) -> np.ndarray | None:
        return self.support if self.contact in layout.contacts else None

    def term(self, ctx: TaskContext) -> CostTerm | None:
        if self.contact not in ctx.layout.contacts:
            return None
        model, cfg = ctx.model, ctx.config
        J = model.contact_J[self.contact][:, self.support]
        b = -model.contact_Jdot_v[self.contact] - float(cfg.gains.contact_kd) * model.contact_vel[self.contact]
        weight = float(cfg.weights.contact) * max(ctx.contacts[self.contact].task_scale, 1e-3)
        return CostTerm(self.support, J, b, weight)
