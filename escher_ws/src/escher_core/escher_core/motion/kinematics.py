"""MotionInputs from the robot state: DCM, CoM, contact frames and palm speeds (Pinocchio,
through escher_core.model.RobotModel). No rclpy.

q, v in Pinocchio's free-flyer convention (docs/architecture.md); see escher_core.messages for
turning /pelvis/odom + /joint_states into q, v.
"""
from __future__ import annotations

import numpy as np

from escher_core.dcm import dcm, omega
from escher_core.model import RobotModel, names
from escher_core.motion.signals import MotionInputs
from escher_core.motion.teleop import FRAMES
from escher_core.rotations import yaw_of


class MotionKinematics:
    """Computes the motion manager's inputs from (q, v) with the robot model."""

    def __init__(self, model: RobotModel | None = None):
        self.model = model if model is not None else RobotModel()
        self.gravity = float(np.linalg.norm(self.model.gravity)) or 9.81
        missing = [n for n in names.CONTACTS if n not in self.model.contacts]
        if missing:
            raise ValueError(f"robot model lacks contacts {missing}")
        pm = self.model.model
        self.neck_limits = {}
        for j in names.NECK_JOINTS:
            idx = pm.joints[pm.getJointId(j)].idx_q
            self.neck_limits[j] = (float(pm.lowerPositionLimit[idx]), float(pm.upperPositionLimit[idx]))

    @property
    def joint_names(self) -> list[str]:
        return self.model.joint_names

    def inputs(self, q: np.ndarray, v: np.ndarray) -> MotionInputs:
        """One tick of inputs. DCM: xi = c + c_dot / omega, omega = sqrt(g / (c_z - z_ground)), with
        z_ground the mean height of the sole corners (of the sole frames); palm speeds = |linear velocity| of the palm
        frame in the world (m/s)."""
        m = self.model
        m.update(q, v)
        ground = float(np.mean([m.contact_pose[f][0][2] for f in names.FEET]))   # = the corners' mean
        xi = dcm(m.com, m.vcom, omega(m.com[2] - ground, self.gravity))
        hand_speeds = {hand: float(np.linalg.norm(m.contact_vel[hand][:3])) for hand in names.HANDS}
        # a plain dict of copies: the model's contact_pose is valid only until its next update()
        frames = {c: (np.array(m.contact_pose[c][0]), np.array(m.contact_pose[c][1])) for c in names.CONTACTS}
        soles = {}
        for side in names.SIDES:
            p, R = frames[names.foot(side)]
            soles[side] = (float(p[0]), float(p[1]), float(p[2]), yaw_of(R))
        return MotionInputs(dcm=xi, com=m.com.copy(), contact_frames=frames, hand_speeds=hand_speeds,
                            base_orientation=np.asarray(q[3:7], dtype=float),
                            sole_poses=soles, joint_names=m.joint_names, joint_positions=np.asarray(q[7:]).copy(),
                            frames={f: m.frame_placement(f) for f in FRAMES}, neck_limits=self.neck_limits)
