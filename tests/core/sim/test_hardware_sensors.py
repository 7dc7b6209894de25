"""Sensor models of the hardware stand-in (escher_core.sim.hardware): encoders, joint velocity,
ankle F/T errors, the IMU with its own filter. Statistical checks use many seeded draws, with
tolerances of several standard errors."""
from __future__ import annotations

import math

import numpy as np

from escher_core.rotations import quat_to_matrix
from escher_core.sim.hardware.encoders import EffortSensors, JointEncoders
from escher_core.sim.hardware.force_torque import ForceTorqueErrors
from escher_core.sim.hardware.imu import ImuModel, tilt_from_gravity, yaw_of
from escher_core.sim.hardware.profile import (EffortSpec, EncoderSpec, ForceTorqueSpec, ImuSpec,
                                              VelocitySpec, load_profile)
from escher_core.sim.sensors import ImuReading

DT = 0.001
REALISTIC = load_profile("realistic")


def _rng(seed=0):
    return np.random.default_rng(seed)


def test_encoder_positions_are_whole_counts_near_the_true_angle():
    spec = EncoderSpec(bits=18, noise_counts=0.5, offset_std=0.0)
    enc = JointEncoders(spec, None, 500, DT, _rng())
    q = np.linspace(-2.0, 2.0, 500)
    qm = enc.position(q)
    counts = qm / spec.resolution
    assert np.allclose(counts, np.round(counts), atol=1e-6)
    err = (qm - q) / spec.resolution
    # rounding (uniform, var 1/12) plus noise (var 0.25): std 0.577 counts
    assert abs(err.std() - math.sqrt(1 / 12 + 0.25)) < 0.05
    assert np.abs(err).max() < 0.5 + 5 * 0.5


def test_encoder_zero_offsets_are_drawn_once_per_joint():
    spec = EncoderSpec(bits=18, noise_counts=0.0, offset_std=2e-4)
    enc = JointEncoders(spec, None, 2000, DT, _rng(1))
    assert abs(enc.offset.std() - 2e-4) < 0.1 * 2e-4
    first, second = enc.position(np.zeros(2000)), enc.position(np.zeros(2000))
    assert np.array_equal(first, second)          # no noise: the same offset every sample
    assert np.abs(first - enc.offset).max() <= spec.resolution / 2 + 1e-12


def test_joint_velocity_is_the_filtered_difference_of_the_counts():
    enc = JointEncoders(REALISTIC.encoders, VelocitySpec(cutoff_hz=50.0), 38, DT, _rng(2))
    rate = np.linspace(-1.0, 1.0, 38)                     # rad/s, a constant velocity per joint
    out = [enc.read(rate * k * DT, rate)[1] for k in range(600)]
    out = np.array(out)
    assert np.all(out[0] == 0.0)                          # no difference on the first sample
    mean = out[300:].mean(axis=0)                         # after 10 time constants
    assert np.abs(mean - rate).max() < 0.002
    still = JointEncoders(REALISTIC.encoders, VelocitySpec(cutoff_hz=50.0), 38, DT, _rng(3))
    noise = np.array([still.read(np.full(38, 0.3), np.zeros(38))[1] for _ in range(2000)])[200:]
    # quantisation and count noise, differentiated at 1 kHz and low-passed at 50 Hz
    assert 0.002 < noise.std() < 0.012


def test_the_velocity_lags_like_a_first_order_low_pass():
    enc = JointEncoders(EncoderSpec(bits=32, noise_counts=0.0), VelocitySpec(cutoff_hz=50.0), 1, DT, _rng())
    tau = 1.0 / (2 * math.pi * 50.0)
    v = [enc.read(np.array([1.0 * k * DT]), np.ones(1))[1][0] for k in range(1, 200)]
    k = int(round(tau / DT))        # one time constant after the first difference
    assert abs(v[k] - (1 - math.exp(-1))) < 0.1


def test_measured_effort_is_the_applied_effort_plus_noise():
    eff = EffortSensors(EffortSpec(std=0.5), 38, _rng(4))
    tau = np.linspace(-100, 100, 38)
    err = np.array([eff.read(tau) - tau for _ in range(500)])
    assert abs(err.std() - 0.5) < 0.03 and abs(err.mean()) < 0.02
    assert np.array_equal(EffortSensors(None, 38, _rng()).read(tau), tau)


def test_ft_offset_drift_and_noise_have_the_configured_sizes():
    spec = REALISTIC.force_torque
    n_sensors, T = 300, 10.0
    start, end, noise = [], [], []
    for i in range(n_sensors):
        ft = ForceTorqueErrors(spec, DT, _rng(100 + i))
        start.append(ft.offset.copy())
        f0, _ = ft.read(np.zeros(3), np.zeros(3))
        noise.append(f0 - start[-1][:3])
        for _ in range(int(T / DT) - 1):
            ft.read(np.zeros(3), np.zeros(3))
        end.append(ft.offset.copy())
    start, end, noise = np.array(start), np.array(end), np.array(noise)
    assert abs(start[:, :3].std() - spec.offset_force_std) < 0.1 * spec.offset_force_std
    assert abs(start[:, 3:].std() - spec.offset_torque_std) < 0.1 * spec.offset_torque_std
    drift = end - start                     # a random walk: std drift * sqrt(T)
    assert abs(drift[:, :3].std() - spec.drift_force * math.sqrt(T)) < 0.1 * spec.drift_force * math.sqrt(T)
    assert abs(drift[:, 3:].std() - spec.drift_torque * math.sqrt(T)) < 0.1 * spec.drift_torque * math.sqrt(T)
    assert abs(noise.std() - spec.noise_force_std) < 0.1 * spec.noise_force_std


def test_the_ft_error_is_added_to_the_true_wrench():
    ft = ForceTorqueErrors(ForceTorqueSpec(offset_force_std=2.0), DT, _rng(5))
    f, t = ft.read([1.0, 2.0, 375.0], [0.1, -0.2, 0.0])
    assert np.allclose(f, np.array([1.0, 2.0, 375.0]) + ft.offset[:3])
    assert np.allclose(t, [0.1, -0.2, 0.0])


def _static_imu(spec, seconds, seed=6, tilt=(0.0, 0.0), yaw=0.3):
    imu = ImuModel(spec, DT, _rng(seed))
    quat = tilt_from_gravity([-9.81 * math.sin(tilt[1]), 9.81 * math.sin(tilt[0]), 9.81], yaw)
    R = quat_to_matrix(quat)
    truth = ImuReading(R.T @ np.array([0.0, 0.0, 9.81]), np.zeros(3), quat)
    b0 = (imu.accel_bias.copy(), imu.gyro_bias.copy())
    out = [imu.read(truth) for _ in range(int(seconds / DT))]
    return imu, truth, b0, out


def test_imu_readings_carry_bias_and_white_noise():
    spec = REALISTIC.imu
    imu, truth, (ba, bg), out = _static_imu(spec, 5.0)
    f = np.array([r.specific_force for r in out]) - truth.specific_force
    w = np.array([r.angular_velocity for r in out])
    assert np.abs(f.mean(axis=0) - ba).max() < 5 * spec.accel_noise_density / math.sqrt(DT) / math.sqrt(len(f)) + 0.002
    assert np.abs(w.mean(axis=0) - bg).max() < 2e-4
    assert abs(f.std(axis=0).mean() - spec.accel_noise_density / math.sqrt(DT)) < 0.05 * spec.accel_noise_density / math.sqrt(DT)
    assert abs(w.std(axis=0).mean() - spec.gyro_noise_density / math.sqrt(DT)) < 0.05 * spec.gyro_noise_density / math.sqrt(DT)


def test_imu_filter_holds_the_tilt_and_its_yaw_drifts_with_the_gyro_bias():
    spec = ImuSpec(accel_noise_density=9.8e-4, gyro_noise_density=8.7e-5, gyro_bias_std=7e-4,
                   accel_bias_std=0.02)
    imu, truth, (ba, bg), out = _static_imu(spec, 20.0, tilt=(0.05, -0.03))
    Rt = quat_to_matrix(truth.orientation)
    R_end = quat_to_matrix(out[-1].orientation)
    tilt_err = math.acos(min(1.0, Rt[:, 2] @ R_end[:, 2]))
    assert tilt_err < np.linalg.norm(ba[:2]) / 9.81 + 0.002     # the accelerometer bias, no more
    drift = yaw_of(out[-1].orientation) - yaw_of(truth.orientation)
    expected = (Rt @ bg)[2] * 20.0                               # gyro z bias, integrated
    assert abs(expected) > 0.002, "draw a larger z bias for this test"
    assert abs(drift - expected) < 0.15 * abs(expected)


def test_imu_reports_the_heading_alone_until_it_reads_gravity():
    imu = ImuModel(REALISTIC.imu, DT, _rng(7))
    falling = ImuReading(np.zeros(3), np.zeros(3), tilt_from_gravity([0.3, 0.0, 9.8], 0.5))
    r = imu.read(falling)
    assert abs(yaw_of(r.orientation) - 0.5) < 1e-9
    assert np.allclose(quat_to_matrix(r.orientation)[:, 2], [0, 0, 1])


def test_the_same_seed_gives_the_same_readings():
    a = _static_imu(REALISTIC.imu, 0.2, seed=11)[3]
    b = _static_imu(REALISTIC.imu, 0.2, seed=11)[3]
    c = _static_imu(REALISTIC.imu, 0.2, seed=12)[3]
    assert all(np.array_equal(x.specific_force, y.specific_force) and np.array_equal(x.orientation, y.orientation)
               for x, y in zip(a, b))
    assert not np.array_equal(a[-1].specific_force, c[-1].specific_force)
