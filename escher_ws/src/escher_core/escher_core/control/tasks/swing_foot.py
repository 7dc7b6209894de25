"""Swing-foot task: the sole frame of a foot in the air follows its trajectory (eq. 3.6).

    J_f qdd + J_f_dot v = [a_ref + Kp (p_ref - p) + Kd (v_ref - v);
                           alpha_ref + Kp_r log(R_ref R^T) + Kd_r (w_ref - w)]

in world axes at the sole frame origin (LOCAL_WORLD_ALIGNED), with the rotation error as a world
rotation vector. One task per foot; it has a term while its foot is not a contact (contact weight 0,
so not in this tick's layout) and has a swing target (a locomotion.swing.SwingSample, set through
MomentumController.set_swing_target). Weights weights.swing_foot (position rows, m/s^2) and
weights.swing_foot_rotation (rad/s^2); gains gains.swing_kp, swing_kd, swing_rotation_kp,
swing_rotation_kd.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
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
        model, g, wt = ctx.model, ctx.config.gains, ctx.config.weights
        p, R = model.contact_pose[self.contact]
        vel = model.contact_vel[self.contact]
        e_p = ref.position - p
        e_r = pin.log3(ref.rotation @ R.T)
        self.error = np.concatenate([e_p, e_r])
        a_des = np.concatenate([
            ref.acceleration + float(g.swing_kp) * e_p + float(g.swing_kd) * (ref.velocity - vel[:3]),
            ref.angular_acceleration + float(g.swing_rotation_kp) * e_r
            + float(g.swing_rotation_kd) * (ref.angular_velocity - vel[3:])])
        J = model.contact_J[self.contact][:, self.support]
        w = np.array([float(wt.swing_foot)] * 3 + [float(wt.swing_foot_rotation)] * 3)
        return CostTerm(self.support, J, a_des - model.contact_Jdot_v[self.contact], w)
