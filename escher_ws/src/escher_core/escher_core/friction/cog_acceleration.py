"""CoG acceleration for eq. 5.3 (thesis 5.4.1): an equal fusion of the Kalman-filtered IMU
acceleration and the CoG acceleration from the kinematics (joint states + base odometry)."""
from __future__ import annotations

import numpy as np

from escher_core.friction.filters import LowPass, RandomWalkKalman
from escher_core.friction.hand_force import GRAVITY


class CogAcceleration:
    """xdd_cog (m/s^2, world) = 0.5 * KF(R_imu f_imu + g - b) + 0.5 * LP(d/dt vcom).

    b is the IMU's accelerometer bias, estimated while `calibrating` is set (the robot quasi-static)
    as the mean of (R_imu f_imu + g) - d/dt vcom: the kinematic acceleration has no bias, so over a
    calm second the difference averages to the bias. Beyond the thesis (its fusion keeps the bias:
    0.02 m/s^2 on 77 kg is 0.8 N of hand force).

    imu_std: IMU specific-force noise (m/s^2); jerk_std: the Kalman model's random-walk rate
    (m/s^3); kinematic_cutoff_hz: low-pass of the finite-differenced CoM velocity.
    """

    def __init__(self, dt: float, imu_std: float = 0.05, jerk_std: float = 20.0,
                 kinematic_cutoff_hz: float = 10.0):
        self.dt = dt
        self.imu_filter = RandomWalkKalman(imu_std, jerk_std, dt)
        self.kinematic_filter = LowPass(kinematic_cutoff_hz, dt)
        self.previous_vcom: np.ndarray | None = None
        self.previous_t: float | None = None
        self.calibrating = False
        self.bias = np.zeros(3)
        self._bias_sum = np.zeros(3)
        self._bias_n = 0

    def start_calibration(self) -> None:
        self.calibrating, self._bias_sum, self._bias_n = True, np.zeros(3), 0

    def finish_calibration(self) -> np.ndarray:
        """Fix the bias (m/s^2, world) from the calibration samples; returns it."""
        self.calibrating = False
        if self._bias_n:
            self.bias = self._bias_sum / self._bias_n
            self.imu_filter.x = None if self.imu_filter.x is None else self.imu_filter.x - self.bias
        return self.bias

    def __call__(self, specific_force: np.ndarray, imu_rotation: np.ndarray, vcom: np.ndarray,
                 t: float | None = None) -> np.ndarray:
        """One tick at sim time t (s): the difference quotient uses the real tick spacing, so a
        missed tick (a loaded subscriber) does not turn into an acceleration spike."""
        raw_imu = imu_rotation @ np.asarray(specific_force) + GRAVITY
        vcom = np.asarray(vcom, dtype=float)
        dt = self.dt if t is None or self.previous_t is None or t <= self.previous_t else t - self.previous_t
        raw = np.zeros(3) if self.previous_vcom is None else (vcom - self.previous_vcom) / dt
        self.previous_vcom, self.previous_t = vcom.copy(), t
        if self.calibrating:
            self._bias_sum += raw_imu - raw
            self._bias_n += 1
        a_imu = self.imu_filter(raw_imu - self.bias)
        a_kin = self.kinematic_filter(raw)
        return 0.5 * a_imu + 0.5 * a_kin
