"""Leg kinematics for the estimator: the soles' poses in the IMU frame from the joint encoders.

Forward kinematics of the nominal URDF (Pinocchio, escher_core.model.RobotModel) with the base
at the identity: T_imu_sole = T_base_imu^-1 T_base_sole. Also the fixed IMU mounting T_base_imu.
"""
from __future__ import annotations

import numpy as np

from escher_core.model import RobotModel
from escher_core.model.names import BASE_FRAME, CONTACT_FRAMES, FEET, IMU_FRAME


class LegKinematics:
    def __init__(self, model: RobotModel | None = None):
        self.model = model if model is not None else RobotModel()
        m = self.model
        self.nj = m.nj
        self._q = m.neutral_q()
        self._v = np.zeros(m.nv)
        m.update_kinematics(self._q, self._v)
        p_bi, R_bi = m.frame_placement(IMU_FRAME)
        p_b, R_b = m.frame_placement(BASE_FRAME)
        if not (np.allclose(p_b, 0.0) and np.allclose(R_b, np.eye(3))):
            raise ValueError(f"frame {BASE_FRAME!r} is not the model's root frame")
        self.imu_position = p_bi        # m, IMU origin in the base frame
        self.imu_rotation = R_bi        # IMU -> base

    def soles(self, joint_positions: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """foot -> (sole origin (3,) m, sole rotation (3, 3)) in the IMU frame at the joint angles
        (rad, model.joint_names order); ValueError for a wrong length or non-finite angle."""
        qj = np.asarray(joint_positions, dtype=float)
        if qj.shape != (self.nj,) or not np.all(np.isfinite(qj)):
            raise ValueError(f"joint positions: expected {self.nj} finite angles, got shape {qj.shape}")
        self._q[7:] = qj
        self.model.update_kinematics(self._q, self._v)
        Rt = self.imu_rotation.T
        out = {}
        for foot in FEET:
            p, R = self.model.frame_placement(CONTACT_FRAMES[foot])
            out[foot] = (Rt @ (p - self.imu_position), Rt @ R)
        return out
