"""End-effector force controller of the three-link arm (thesis 5.3):
tau = J^T f_d + C(q, v) v + g(q) + (null-space posture) - J_t^T d_t v_t.

- J is the Jacobian of the contact point (the sphere's point on the wall), so J^T f_d applies f_d
  there with no moment about the contact (a moment would roll the sphere);
- C v + g is the dynamics compensation (Pinocchio RNEA at zero acceleration);
- the posture term acts only in the null space of J^T (P = I - J^T (J J^T)^-1 J), holding the one
  redundant degree of freedom of a planar 3-link arm with a 2-D contact without changing the
  contact force at rest;
- a tangential damping d_t (N*s/m) acts on the contact point's tangential velocity: zero while the
  contact sticks, so the static contact force is exactly f_d; while sliding it limits the speed
  (F_T,d - mu_k F_N) / d_t so the arm stays on the wall and keeps F_N near F_N,d.
"""
from __future__ import annotations

import numpy as np

from escher_core.three_link.arm_model import TIP_RADIUS, ThreeLinkModel


class EndEffectorForceController:
    def __init__(self, model: ThreeLinkModel, q_posture, normal_into_wall, tangent,
                 kp_posture: float = 50.0, kd_posture: float = 30.0,
                 tangential_damping: float = 100.0) -> None:
        self.model = model
        self.q_posture = np.asarray(q_posture, float)
        self.n = np.asarray(normal_into_wall, float)
        self.t = np.asarray(tangent, float)
        self.kp, self.kd, self.d_t = float(kp_posture), float(kd_posture), float(tangential_damping)
        self._rows = [0, 2]   # the arm's plane: world x and z

    def torques(self, q, v, f_n_desired: float, f_t_desired: float) -> np.ndarray:
        """Joint torques (N*m) that make the end effector push on the wall with normal force
        f_n_desired and tangential force f_t_desired (N)."""
        q, v = np.asarray(q, float), np.asarray(v, float)
        contact_point = self.model.tip_position(q) + TIP_RADIUS * self.n
        j = self.model.point_jacobian(q, contact_point)
        f = f_n_desired * self.n + f_t_desired * self.t         # force on the wall, world
        tau = j.T @ f + self.model.nonlinear_effects(q, v)
        jp = j[self._rows]
        proj = np.eye(3) - jp.T @ np.linalg.solve(jp @ jp.T, jp)
        tau += proj @ (-self.kp * (q - self.q_posture) - self.kd * v)
        jt = self.t @ j
        tau -= jt * (self.d_t * float(jt @ v))
        return tau
