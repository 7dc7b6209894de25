"""The pelvis IMU as an AHRS (MicroStrain 3DM-GX5-class) reports it: biased, noisy, own filter.

    imu = ImuModel(ImuSpec(...), dt=0.001, rng=rng)
    reading = imu.read(true_reading)        # once per sample: sim.sensors.ImuReading in and out

Specific force and rate: f_m = f + b_a + n_a, w_m = w + b_g + n_g (sensor frame), with
n ~ N(0, density / sqrt(dt)) per sample and the biases drawn at start-up, N(0, bias_std), then
walking by N(0, walk * sqrt(dt)) per sample.
Orientation: the IMU's own filter, a Mahony complementary filter (Mahony, Hamel, Pflimlin 2008,
ahrs.filters.Mahony.updateIMU) on w_m and f_m. It starts levelled by the first accelerometer
sample within 10% of g (until then it reports the heading alone) at the true heading (the yaw a
robot is given at start), and runs with the gain align_kp for align_time s (an AHRS's fast
alignment), then with filter_kp. Gravity holds roll and pitch; nothing holds yaw, which drifts
with the gyro's z bias.
"""
from __future__ import annotations

import math

import numpy as np
from ahrs.filters import Mahony

from escher_core.rotations import quat_to_matrix
from escher_core.sim.hardware.profile import ImuSpec
from escher_core.sim.sensors import GRAVITY, ImuReading

G = float(np.linalg.norm(GRAVITY))   # m/s^2


def tilt_from_gravity(specific_force, yaw: float) -> np.ndarray:
    """Quaternion (x, y, z, w) with roll and pitch levelling `specific_force` (sensor frame, +z up
    at rest) and the given yaw (rad): R = Rz(yaw) Ry(pitch) Rx(roll)."""
    fx, fy, fz = np.asarray(specific_force, dtype=float)
    roll = math.atan2(fy, fz)
    pitch = math.atan2(-fx, math.hypot(fy, fz))
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy])


def yaw_of(quat_xyzw) -> float:
    """Heading (rad) of a quaternion (x, y, z, w): the angle of its x axis in the world x-y plane."""
    R = quat_to_matrix(quat_xyzw)
    return math.atan2(R[1, 0], R[0, 0])


class ImuModel:
    def __init__(self, spec: ImuSpec, dt: float, rng: np.random.Generator):
        if not dt > 0:
            raise ValueError(f"IMU sample period must be > 0 s, got {dt}")
        self.spec, self.dt, self.rng = spec, float(dt), rng
        s = spec
        self.accel_bias = rng.normal(0.0, s.accel_bias_std, 3)
        self.gyro_bias = rng.normal(0.0, s.gyro_bias_std, 3)
        self._noise = np.repeat([s.accel_noise_density, s.gyro_noise_density], 3) / math.sqrt(dt)
        self._walk = np.repeat([s.accel_bias_walk, s.gyro_bias_walk], 3) * math.sqrt(dt)
        self._filter = Mahony(frequency=1.0 / dt, k_P=s.filter_kp, k_I=s.filter_ki)
        self._q_wxyz: np.ndarray | None = None
        self._aligned_at: float | None = None     # s of samples since levelling

    @property
    def aligned_for(self) -> float | None:
        """s of samples since the filter levelled (None: not yet, its orientation is the heading alone)."""
        return self._aligned_at

    def read(self, truth: ImuReading) -> ImuReading:
        """The sensor's reading of the true `truth` (its orientation is used only for the heading
        at the first sample)."""
        n = self.rng.normal(0.0, 1.0, 6) * self._noise
        f = np.asarray(truth.specific_force, dtype=float) + self.accel_bias + n[:3]
        w = np.asarray(truth.angular_velocity, dtype=float) + self.gyro_bias + n[3:]
        walk = self.rng.normal(0.0, 1.0, 6) * self._walk
        self.accel_bias = self.accel_bias + walk[:3]
        self.gyro_bias = self.gyro_bias + walk[3:]
        if self._q_wxyz is None:
            if abs(np.linalg.norm(f) - G) > 0.1 * G:    # not at rest yet: the heading alone
                return ImuReading(f, w, tilt_from_gravity((0.0, 0.0, 1.0), yaw_of(truth.orientation)))
            x, y, z, qw = tilt_from_gravity(f, yaw_of(truth.orientation))
            self._q_wxyz = np.array([qw, x, y, z])
            self._aligned_at = 0.0
        else:
            self._aligned_at += self.dt
            self._filter.k_P = self.spec.align_kp if self._aligned_at < self.spec.align_time else self.spec.filter_kp
            self._q_wxyz = np.asarray(self._filter.updateIMU(self._q_wxyz, gyr=w, acc=f, dt=self.dt),
                                      dtype=float)
        qw, x, y, z = self._q_wxyz
        return ImuReading(f, w, np.array([x, y, z, qw]))
