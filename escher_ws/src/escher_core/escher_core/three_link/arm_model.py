"""Pinocchio model of the three-link arm (robot_description/three_link.urdf): the controller's
dynamics and the end-effector force inferred from the base force-torque sensor (the three-link
analogue of thesis eq. 5.3)."""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from escher_core.paths import robot_description

GRAVITY = np.array([0.0, 0.0, -9.81])   # m/s^2, world
LINK_LENGTH = 0.432                     # m (thesis 5.3)
TIP_RADIUS = 0.02                       # m, the end-effector sphere (URDF collision)
JOINT_NAMES = ("joint_1", "joint_2", "joint_3")


class ThreeLinkModel:
    """The arm's rigid-body model: q, v (rad, rad/s) are the three joint angles/rates (URDF order)."""

    def __init__(self, urdf: str | None = None) -> None:
        self.model = pin.buildModelFromUrdf(str(urdf or robot_description("three_link.urdf")))
        self.data = self.model.createData()
        if tuple(self.model.names[1:]) != JOINT_NAMES:
            raise ValueError(f"three-link URDF joints are {tuple(self.model.names[1:])}, "
                             f"expected {JOINT_NAMES}")
        self.tip = self.model.getFrameId("tip", pin.BODY)
        # moving mass (the links) and the mass fixed to the base above the sensor (base, plate)
        self.moving_mass = float(sum(i.mass for i in self.model.inertias[1:]))
        self.fixed_mass = float(self.model.inertias[0].mass)
        self.total_mass = self.moving_mass + self.fixed_mass

    def tip_position(self, q) -> np.ndarray:
        """World position (m) of the end-effector sphere centre."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        return self.data.oMf[self.tip].translation.copy()

    def point_jacobian(self, q, point) -> np.ndarray:
        """3x3 Jacobian (world) of the material point of link_3 at world position `point` (m):
        v_point = J(q) qdot. Used at the contact point so that J^T f puts f exactly there."""
        q = np.asarray(q, float)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        j6 = pin.getFrameJacobian(self.model, self.data, self.tip, pin.LOCAL_WORLD_ALIGNED)
        r = np.asarray(point, float) - self.data.oMf[self.tip].translation
        skew_r = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        return j6[:3] - skew_r @ j6[3:]              # v_p = v_o + omega x r = v_o - [r]x omega

    def nonlinear_effects(self, q, v) -> np.ndarray:
        """C(q, v) v + g(q) (N*m): the dynamics compensation of the force controller."""
        return pin.rnea(self.model, self.data, np.asarray(q, float), np.asarray(v, float),
                        np.zeros(3))

    def momentum_rate(self, q, v, a) -> np.ndarray:
        """dP/dt = M a_com (N): rate of the arm's linear momentum at (q, v, qddot), world."""
        pin.centerOfMass(self.model, self.data, np.asarray(q, float), np.asarray(v, float),
                         np.asarray(a, float))
        return self.data.mass[0] * self.data.acom[0]

    def end_effector_force(self, base_force, q, v, a) -> np.ndarray:
        """Force (N, world) the end effector applies to the environment, from the base sensor.

        Three-link analogue of thesis eq. 5.3 / Algorithm 1 line 8, f_e = -(M xddot_cog - f_base - M g):
        Newton's law for the whole arm, dP/dt = f_base + M g + f_contact with f_contact = -f_e the
        force the wall exerts on the arm, so f_e = f_base + M g - dP/dt. `base_force` is the force the
        mount exerts on the robot base (the base F/T sensor), q, v the joint state at the start of the
        tick and a the joint acceleration over it (finite difference of the measured velocities)."""
        return np.asarray(base_force, float) + self.total_mass * GRAVITY \
            - self.momentum_rate(q, v, a)
