"""A frame of the robot following a reference pose (eq. 3.6 on one frame), written once for the
swing-foot and the hand-pose tasks (not a task itself):

    J_f qdd + J_f_dot v = [a_ref + Kp (p_ref - p) + Kd (v_ref - v);
                           alpha_ref + Kp_r log(R_ref R^T) + Kd_r (w_ref - w)]

in world axes at the frame origin (LOCAL_WORLD_ALIGNED), the rotation error a world rotation
vector; position rows (m/s^2) and orientation rows (rad/s^2) have their own weights.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from escher_core.control.tasks.base import CostTerm
from escher_core.trajectory import FrameReference


def frame_tracking_term(model, contact: str, support: np.ndarray, ref: FrameReference, gains: tuple,
                        weights: tuple) -> tuple[CostTerm, np.ndarray]:
    """The term of contact frame `contact` (its Jacobian columns `support`) tracking `ref`;
    gains (kp, kd, kp_rotation, kd_rotation), weights (position, rotation). Also returns the
    pose error [position (m); rotation vector (rad)]."""
    kp, kd, kp_r, kd_r = (float(g) for g in gains)
    p, R = model.contact_pose[contact]
    vel = model.contact_vel[contact]
    e_p = ref.position - p
    e_r = pin.log3(ref.rotation @ R.T)
    a_des = np.concatenate([ref.acceleration + kp * e_p + kd * (ref.velocity - vel[:3]),
                            ref.angular_acceleration + kp_r * e_r + kd_r * (ref.angular_velocity - vel[3:])])
    J = model.contact_J[contact][:, support]
    w = np.array([float(weights[0])] * 3 + [float(weights[1])] * 3)
    return CostTerm(support, J, a_des - model.contact_Jdot_v[contact], w), np.concatenate([e_p, e_r])
