"""Contact not accelerating (high weight): J_c qdd + J_c_dot v = -K_d v_c  (eq. 3.6 with x_c_dd = 0).

Uses the 6-D classical acceleration of the contact frame, equivalent to its 4 corner points not
accelerating; the small damping term removes residual contact velocity.
"""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout


class ContactAccelerationTask:
    def __init__(self, contact: str, weight: float, kd: float, support: np.ndarray):
        self.contact = contact
        self.weight, self.kd = float(weight), float(kd)
        self.support = np.asarray(support)

    def columns(self, layout: QpLayout):
        return self.support

    def term(self, model, layout: QpLayout) -> CostTerm:
        J = model.contact_J[self.contact][:, self.support]
        b = -model.contact_Jdot_v[self.contact] - self.kd * model.contact_vel[self.contact]
        return CostTerm(self.support, J, b, self.weight)
