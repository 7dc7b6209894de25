"""Settings of the floating-base estimator (escher_core.state): noise model and contact detection.

The IMU figures are the 3DM-GX5-class values of config/sensors_realistic.yaml (the filter must
assume what the sensor is, not know its draw); the kinematic noise covers encoder noise, the
joint zero offsets and the sole's compliance on the ground.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields


@dataclass(frozen=True)
class EstimatorConfig:
    # IMU (continuous-time densities; per sample: density / sqrt(dt))
    accel_noise_density: float = 9.8e-4    # m/s^2/sqrt(Hz)
    gyro_noise_density: float = 8.7e-5     # rad/s/sqrt(Hz)
    accel_bias_walk: float = 4.0e-5        # m/s^2/sqrt(s)
    gyro_bias_walk: float = 4.0e-6         # rad/s/sqrt(s)
    accel_bias_std: float = 0.02           # m/s^2, prior of the turn-on bias
    gyro_bias_std: float = 7.0e-4          # rad/s
    # feet (flat soles): how far a stance foot may move, as a random walk
    foot_position_walk: float = 1.0e-3     # m/sqrt(s)
    foot_rotation_walk: float = 1.0e-3     # rad/sqrt(s)
    # leg kinematics measurement noise (sole pose in the IMU frame), std per axis
    kinematic_position_std: float = 1.0e-3  # m
    kinematic_rotation_std: float = 2.0e-3  # rad
    # initial uncertainty
    initial_position_std: float = 1.0e-3   # m
    initial_velocity_std: float = 0.05     # m/s (the robot may still sway in its joint hold)
    initial_tilt_std: float = 1.0e-3       # rad (roll, pitch from the soles on level ground)
    initial_yaw_std: float = 1.0e-3        # rad (the given start heading)
    # contact detection on the ankle F/T normal force (sensor z, the foot pushing the leg up)
    contact_on_force: float = 80.0         # N: a swing foot touches down above this
    contact_off_force: float = 40.0        # N: a stance foot lifts off below this
    # start: the IMU must read gravity within this fraction of g (the robot at rest) and the two
    # soles' kinematic orientations agree within this angle (both flat on the ground), rad
    start_gravity_tolerance: float = 0.05
    start_sole_mismatch: float = 0.02

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise ValueError(f"estimator setting {f.name} must be a finite number >= 0, got {v!r}")
        for name in ("kinematic_position_std", "kinematic_rotation_std", "initial_position_std",
                     "initial_velocity_std", "initial_tilt_std", "initial_yaw_std"):
            if getattr(self, name) <= 0:
                raise ValueError(f"estimator setting {name} must be > 0, got {getattr(self, name)!r}")
        if not self.contact_off_force < self.contact_on_force:
            raise ValueError(f"contact_off_force ({self.contact_off_force} N) must be below "
                             f"contact_on_force ({self.contact_on_force} N)")
