"""The covariances a sensor message carries, from the sensor model that produced the reading.

    cov = imu_covariance(profile, scenario.noise, dt=0.001)
    msg.linear_acceleration_covariance = cov.linear_acceleration      # (9,) row-major 3x3
    msg.angular_velocity_covariance = cov.angular_velocity
    msg.orientation_covariance = cov.orientation(aligned_for)         # changes with time (yaw drift)

sensor_msgs/Imu conventions (REP 145 and the message's comments): the diagonal holds each axis's
variance, the axes' noises being independent; all zeros would read as "covariance unknown", so a
noise-free axis gets VARIANCE_FLOOR instead; element 0 = -1 says "this quantity is not provided".

Specific force and rate: the variance of the per-sample white noise, sigma_d^2, with
sigma_d = noise_density / sqrt(dt) for a modelled IMU (profile.py, the discrete-time model of
Furgale et al. 2013), the scenario's noise std for the ideal profile. The turn-on bias and its walk
are not in it: they are slowly varying errors that a consumer models as states of its own filter
(the profile gives their size: accel_bias_std, gyro_bias_std).

Orientation: the ideal profile reports the true orientation (the floor). A modelled IMU reports
its own filter's (hardware/imu.py): nothing until it has levelled (element 0 = -1); then roll and
pitch are held by gravity, off by the accelerometer bias, (b_a / g)^2 rad^2 (a bias b_a along x
tilts the sensed gravity by b_a / g); the yaw is held by nothing and drifts with the gyro's z error
integrated over the t s since levelling (it starts at the true heading):
var(yaw) = gyro_bias_std^2 t^2 + gyro_bias_walk^2 t^3 / 3 + gyro_noise_density^2 t
(a constant bias, an integrated random walk and integrated white noise).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from escher_core.gravity import G
from escher_core.sim.hardware.profile import SensorProfile
from escher_core.sim.scenario import NoiseSpec

# the variance of a noise-free axis, in that axis's unit squared (sigma 3.2e-5: (m/s^2)^2, (rad/s)^2,
# rad^2): the simulator's reading is exact to double precision, but all-zeros means "unknown"
VARIANCE_FLOOR = 1.0e-9
NOT_PROVIDED = -1.0    # element 0 of a covariance whose quantity the sensor does not give


def diagonal(variances) -> np.ndarray:
    """The 3x3 row-major covariance (9,) with `variances` (3 axes, each at least VARIANCE_FLOOR) on
    its diagonal."""
    v = np.maximum(np.asarray(variances, dtype=float), VARIANCE_FLOOR)
    if v.shape != (3,):
        raise ValueError(f"need 3 variances (x, y, z), got shape {v.shape}")
    return np.diag(v).reshape(9)


def not_provided() -> np.ndarray:
    """The covariance of a quantity the sensor does not give: -1 in element 0, zeros elsewhere."""
    c = np.zeros(9)
    c[0] = NOT_PROVIDED
    return c


@dataclass(frozen=True)
class ImuCovariance:
    """Covariances of the pelvis IMU's message (each (9,), row-major 3x3, sensor frame)."""

    linear_acceleration: np.ndarray    # (m/s^2)^2, of the specific force
    angular_velocity: np.ndarray       # (rad/s)^2
    tilt_variance: float | None        # rad^2, roll and pitch of the IMU's own filter; None: the truth
    yaw_rates: tuple[float, float, float] = (0.0, 0.0, 0.0)  # gyro bias^2, walk^2 / 3, density^2

    def orientation(self, aligned_for: float | None) -> np.ndarray:
        """rad^2, about the sensor axes, `aligned_for` s after the IMU's filter levelled (None: not
        yet: not provided). The ideal profile's orientation is the truth: the floor at any time."""
        if self.tilt_variance is None:
            return diagonal((0.0, 0.0, 0.0))
        if aligned_for is None:
            return not_provided()
        t = max(float(aligned_for), 0.0)
        bias, walk, white = self.yaw_rates
        return diagonal((self.tilt_variance, self.tilt_variance, bias * t ** 2 + walk * t ** 3 + white * t))


def imu_covariance(profile: SensorProfile, noise: NoiseSpec, dt: float) -> ImuCovariance:
    """The covariances of the IMU readings under `profile` (its imu section; none: the simulator's
    readings with the scenario's `noise` stds) sampled every `dt` s (module docstring)."""
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"IMU sample period must be finite and > 0 s, got {dt}")
    s = profile.imu
    if s is None:
        return ImuCovariance(diagonal([noise.imu_accel_std ** 2] * 3),
                             diagonal([noise.imu_gyro_std ** 2] * 3), tilt_variance=None)
    return ImuCovariance(diagonal([s.accel_noise_density ** 2 / dt] * 3),
                         diagonal([s.gyro_noise_density ** 2 / dt] * 3),
                         tilt_variance=(s.accel_bias_std / G) ** 2,
                         yaw_rates=(s.gyro_bias_std ** 2, s.gyro_bias_walk ** 2 / 3.0, s.gyro_noise_density ** 2))
