"""Settings of the floating-base estimator (escher_core.state): noise model and contact detection,
the parameters of config/state_estimator.yaml (descriptions, units and ranges there).

    config = EstimatorConfig.load()                          # the file's defaults
    config = EstimatorConfig.load(contact_on_force=100.0)    # with overrides (ValueError if refused)

The IMU figures are the 3DM-GX5-class values of config/sensors_realistic.yaml (the filter must
assume what the sensor is, not know its draw); the kinematic noise covers encoder noise, the
joint zero offsets and the sole's compliance on the ground.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from escher_core.params import FromParameters


@dataclass(frozen=True)
class EstimatorConfig(FromParameters):
    """Every field is a parameter of config/state_estimator.yaml."""

    NODE: ClassVar[str] = "state_estimator"

    # IMU (continuous-time densities; per sample: density / sqrt(dt))
    accel_noise_density: float
    gyro_noise_density: float
    accel_bias_walk: float
    gyro_bias_walk: float
    accel_bias_std: float
    gyro_bias_std: float
    # feet (flat soles): how far a stance foot may move, as a random walk
    foot_position_walk: float
    foot_rotation_walk: float
    single_support_yaw_walk: float
    # leg kinematics measurement noise (sole pose in the IMU frame), std per axis
    kinematic_position_std: float
    kinematic_rotation_std: float
    # leg odometry while the IMU is stale (repeats one reading for stale_after s)
    stale_after: float
    kinematic_velocity_std: float
    imu_stale_accel_noise_density: float
    # initial uncertainty
    initial_position_std: float
    initial_velocity_std: float
    initial_tilt_std: float
    initial_yaw_std: float
    # contact detection on the ankle F/T normal force, with hysteresis
    contact_on_force: float
    contact_off_force: float
    # the start: at rest (IMU about g) with both soles flat
    start_gravity_tolerance: float
    start_sole_mismatch: float

    def __post_init__(self):
        super().__post_init__()
        if not self.contact_off_force < self.contact_on_force:
            raise ValueError(f"contact_off_force ({self.contact_off_force} N) must be below "
                             f"contact_on_force ({self.contact_on_force} N)")
