"""The IMU message's covariances from the sensor model (escher_core.sim.hardware.covariance): the
diagonal is the profile's per-sample noise variance, and the orientation's matches the spread of
the modelled IMU's own filter over many seeds."""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from escher_core import paths
from escher_core.gravity import G
from escher_core.sim.hardware.covariance import NOT_PROVIDED, VARIANCE_FLOOR, imu_covariance
from escher_core.sim.hardware.imu import ImuModel, tilt_from_gravity
from escher_core.sim.hardware.profile import IDEAL, load_profile
from escher_core.rotations import quat_to_matrix
from escher_core.sim.scenario import NoiseSpec, load_scenario
from escher_core.sim.sensors import ImuReading

DT = 0.001   # s, the comms manager's sample period at control_rate 1 kHz


def _matrix(c) -> np.ndarray:
    return np.asarray(c, dtype=float).reshape(3, 3)


def test_realistic_diagonal_is_the_profiles_per_sample_noise_variance():
    imu = yaml.safe_load(paths.config("sensors_realistic.yaml").read_text())["imu"]
    cov = imu_covariance(load_profile("realistic"), NoiseSpec(), DT)
    accel, gyro = _matrix(cov.linear_acceleration), _matrix(cov.angular_velocity)
    sigma_a = imu["accel_noise_density"] / math.sqrt(DT)       # m/s^2 per sample
    sigma_g = imu["gyro_noise_density"] / math.sqrt(DT)        # rad/s per sample
    assert np.allclose(np.diag(accel), sigma_a ** 2, rtol=1e-12)
    assert np.allclose(np.diag(gyro), sigma_g ** 2, rtol=1e-12)
    assert sigma_a == pytest.approx(0.031, abs=0.001)          # the YAML's "0.031 m/s^2 at 1 kHz"
    for m in (accel, gyro):
        assert np.count_nonzero(m - np.diag(np.diag(m))) == 0


def test_ideal_profile_carries_the_scenario_noise_or_the_floor():
    box = load_scenario("box").noise            # ideal sensors with the scenario's noise: section
    cov = imu_covariance(IDEAL, box, DT)
    assert np.allclose(np.diag(_matrix(cov.linear_acceleration)), box.imu_accel_std ** 2)
    assert np.allclose(np.diag(_matrix(cov.angular_velocity)), box.imu_gyro_std ** 2)
    exact = imu_covariance(IDEAL, NoiseSpec(), DT)   # no noise at all: the floor, never all zeros
    for c in (exact.linear_acceleration, exact.angular_velocity, exact.orientation(0.0), cov.orientation(None)):
        assert np.allclose(np.diag(_matrix(c)), VARIANCE_FLOOR)
        assert c[0] > 0


def test_bad_sample_period_is_refused():
    with pytest.raises(ValueError, match="sample period"):
        imu_covariance(IDEAL, NoiseSpec(), 0.0)


def test_orientation_is_not_provided_until_the_filter_levels():
    spec = load_profile("realistic").imu
    imu = ImuModel(spec, DT, np.random.default_rng(1))
    cov = imu_covariance(load_profile("realistic"), NoiseSpec(), DT)
    falling = ImuReading(np.zeros(3), np.zeros(3), tilt_from_gravity([0.0, 0.0, 1.0], 0.0))
    imu.read(falling)
    assert imu.aligned_for is None
    c = cov.orientation(imu.aligned_for)
    assert c[0] == NOT_PROVIDED and np.count_nonzero(c[1:]) == 0


def test_orientation_covariance_matches_the_filters_spread_over_seeds():
    """40 modelled IMUs at rest (dt 10 ms to keep it quick), 12 s after levelling: the spread of
    their roll, pitch and yaw errors against the square roots of the covariance's diagonal
    (within 35 %: the standard error of a std from 40 draws is 11 %)."""
    profile = load_profile("realistic")
    dt, seconds, n = 0.01, 12.0, 40
    quat = tilt_from_gravity([0.0, 0.0, G], 0.3)
    truth = ImuReading(np.array([0.0, 0.0, G]), np.zeros(3), quat)
    errors, aligned = [], None
    for seed in range(n):
        imu = ImuModel(profile.imu, dt, np.random.default_rng(100 + seed))
        for _ in range(int(round(seconds / dt))):
            r = imu.read(truth)
        E = quat_to_matrix(quat).T @ quat_to_matrix(r.orientation)      # small rotation, sensor axes
        errors.append([(E[2, 1] - E[1, 2]) / 2, (E[0, 2] - E[2, 0]) / 2, (E[1, 0] - E[0, 1]) / 2])
        aligned = imu.aligned_for
    spread = np.sqrt(np.mean(np.square(errors), axis=0))                # rad, about zero-mean errors
    predicted = np.sqrt(np.diag(_matrix(imu_covariance(profile, NoiseSpec(), dt).orientation(aligned))))
    assert aligned == pytest.approx(seconds - dt, abs=2 * dt)
    assert predicted[2] > 3 * predicted[0], "after 12 s the yaw must be the poorly known angle"
    assert np.allclose(spread, predicted, rtol=0.35), (spread, predicted)
