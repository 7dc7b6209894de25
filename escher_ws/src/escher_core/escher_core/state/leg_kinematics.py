"""Leg kinematics for the estimator: the soles' poses in the IMU frame from the joint encoders.

Forward kinematics of the nominal URDF (Pinocchio, escher_core.model.RobotModel) with the base
at the identity: T_imu_sole = T_base_imu^-1 T_base_sole. Also the fixed IMU mounting T_base_imu.
Only the two sole frames are placed (pinocchio.updateFramePlacement), on data of its own: the
estimator runs this every sample.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from escher_core.model import RobotModel
from escher_core.model.names import BASE_FRAME, CONTACT_FRAMES, FEET, IMU_FRAME

RATE_STEP = 1e-3    # s, the step along the joint rates of sole_rates' difference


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
        if list(m.model.names)[2:] != list(m.joint_names):
            raise ValueError("the model's joint order differs from Pinocchio's: leg kinematics needs them equal")
        self._data = m.model.createData()
        self._frames = {foot: m.model.getFrameId(CONTACT_FRAMES[foot]) for foot in FEET}

    def sole_rates(self, joint_positions: np.ndarray, joint_velocities: np.ndarray,
                   soles: dict | None = None) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """foot -> (sole velocity (3,) m/s, sole angular velocity (3,) rad/s) relative to the IMU, in
        the IMU frame, at the joint angles (rad) and rates (rad/s): the forward kinematics one
        RATE_STEP s along the rates (a first-order difference; `soles` at the angles if known)."""
        qd = np.asarray(joint_velocities, dtype=float)
        if qd.shape != (self.nj,) or not np.all(np.isfinite(qd)):
            raise ValueError(f"joint velocities: expected {self.nj} finite rates, got shape {qd.shape}")
        now = soles if soles is not None else self.soles(joint_positions)
        ahead = self.soles(np.asarray(joint_positions, dtype=float) + RATE_STEP * qd)
        return {foot: ((ahead[foot][0] - s) / RATE_STEP, pin.log3(ahead[foot][1] @ C.T) / RATE_STEP)
                for foot, (s, C) in now.items()}

    def soles(self, joint_positions: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """foot -> (sole origin (3,) m, sole rotation (3, 3)) in the IMU frame at the joint angles
        (rad, model.joint_names order); ValueError for a wrong length or non-finite angle."""
        qj = np.asarray(joint_positions, dtype=float)
        if qj.shape != (self.nj,) or not np.all(np.isfinite(qj)):
            raise ValueError(f"joint positions: expected {self.nj} finite angles, got shape {qj.shape}")
        self._q[7:] = qj
        model, data = self.model.model, self._data
        pin.forwardKinematics(model, data, self._q)
        Rt = self.imu_rotation.T
        out = {}
        for foot, frame in self._frames.items():
            oMf = pin.updateFramePlacement(model, data, frame)
            out[foot] = (Rt @ (oMf.translation - self.imu_position), Rt @ oMf.rotation)
        return out
