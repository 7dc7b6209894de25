"""CoG acceleration for eq. 5.3 (thesis 5.4.1): an equal fusion of the Kalman-filtered IMU
acceleration and the CoG acceleration from the kinematics (joint states + base odometry)."""
from __future__ import annotations

import numpy as np

from escher_core.friction.filters import LowPass, RandomWalkKalman
from escher_core.friction.hand_force import GRAVITY


class CogAcceleration:
    """xdd_cog (m/s^2, world) = 0.5 * KF(R_imu f_imu + g) + 0.5 * LP(d/dt vcom).

    imu_std: IMU specific-force noise (m/s^2); jerk_std: the Kalman model's random-walk rate
    (m/s^3); kinematic_cutoff_hz: low-pass of the finite-differenced CoM velocity.
    """

    def __init__(self, dt: float, imu_std: float = 0.05, jerk_std: float = 20.0,
                 kinematic_cutoff_hz: float = 10.0):
        self.dt = dt
        self.imu_filter = RandomWalkKalman(imu_std, jerk_std, dt)
        self.kinematic_filter = LowPass(kinematic_cutoff_hz, dt)
        self.previous_vcom: np.ndarray | None = None

    def __call__(self, specific_force: np.ndarray, imu_rotation: np.ndarray, vcom: np.ndarray) -> np.ndarray:
        a_imu = self.imu_filter(imu_rotation @ np.asarray(specific_force) + GRAVITY)
        vcom = np.asarray(vcom, dtype=float)
        raw = np.zeros(3) if self.previous_vcom is None else (vcom - self.previous_vcom) / self.dt
        self.previous_vcom = vcom.copy()
        a_kin = self.kinematic_filter(raw)
        return 0.5 * a_imu + 0.5 * a_kin
