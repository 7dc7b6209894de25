"""Simulated ankle force-torque sensors and the pelvis IMU (PyBullet).

Ankle F/T convention (used by the comms manager, the controller and the friction estimator)
------------------------------------------------------------------------------------------
`AnkleForceTorque.read()` returns (force, torque): the wrench that the FOOT side (the foot and
whatever touches it: the ground) exerts on the LEG side (the ankle-roll link and everything above),
expressed in the `{l,r}_ankle_ft` sensor frame, torque taken about the sensor frame origin. Units N
and N*m. Standing still the force is about +z (the foot pushes the leg up): the two z forces,
rotated to the world, sum to (M - 2*m_foot)*g, where m_foot = 0.3 kg is the mass below each sensor.
PyBullet's joint sensor (`enableJointForceTorqueSensor`, `getJointState(...)[2]`) reports the wrench
the parent (leg) applies to the child (foot), with the torque taken about the CHILD'S CENTRE OF MASS
(checked against the contact points: tests/core/sim/test_sensors.py); here it is negated and its torque
moved to the sensor frame origin: t_o = t_c + (c - o) x f.

IMU convention
--------------
`PelvisImu.read()` returns the specific force f = R^T (a - g) of the `pelvis_imu` frame (m/s^2,
sensor frame; +9.81 along the sensor z axis when upright at rest, g = (0, 0, -9.81)), the angular
velocity R^T omega (rad/s, sensor frame) and the orientation quaternion (x, y, z, w) of the sensor
frame in the world, where a is the finite-differenced world velocity of the sensor origin (the
pelvis_imu frame is parallel to the pelvis frame, its origin 5 cm behind and 2 cm above the pelvis
origin; R = the pelvis orientation).
White noise (std per axis) and a constant bias are added to f and omega, drawn from a seeded
numpy Generator, so a run is repeatable.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from escher_core.gravity import GRAVITY
from escher_core.rotations import cross

__all__ = ["GRAVITY", "AnkleForceTorque", "ImuReading", "PelvisImu"]


class AnkleForceTorque:
    """One ankle F/T sensor on the fixed joint `joint_index` ({l,r}_ankle_ft); see module docstring."""

    def __init__(self, client: int, body: int, joint_index: int, rng: np.random.Generator,
                 force_std: float = 0.0, torque_std: float = 0.0):
        self.client, self.body, self.joint_index = client, body, joint_index
        self.rng, self.force_std, self.torque_std = rng, float(force_std), float(torque_std)
        dyn = p.getDynamicsInfo(body, joint_index, physicsClientId=client)
        if not np.allclose(dyn[4], (0.0, 0.0, 0.0, 1.0)):
            raise ValueError("ankle F/T: the foot's inertial frame must not be rotated in the URDF")
        self._com = np.asarray(dyn[3])  # child (foot) CoM in the sensor frame, m
        p.enableJointForceTorqueSensor(body, joint_index, True, physicsClientId=client)

    def true_wrench(self, reaction=None) -> tuple[np.ndarray, np.ndarray]:
        """Noise-free (force N, torque N*m) the foot side exerts on the leg side, sensor frame.

        `reaction`: PyBullet's 6 joint reaction values of this step if already read (else read)."""
        if reaction is None:
            reaction = p.getJointState(self.body, self.joint_index, physicsClientId=self.client)[2]
        reaction = np.asarray(reaction, dtype=float)
        # PyBullet: parent (leg) on child (foot), torque about the foot CoM c; the foot on the leg
        # is its negative, and the torque about the sensor origin o (= 0 here) is t_c + (c - o) x f.
        f = -reaction[:3]
        return f, -reaction[3:] + cross(self._com, f)

    def read(self, noisy: bool = True, reaction=None) -> tuple[np.ndarray, np.ndarray]:
        """(force N, torque N*m) with white noise of the configured std added when `noisy`."""
        f, t = self.true_wrench(reaction)
        if noisy:
            if self.force_std > 0:
                f = f + self.rng.normal(0.0, self.force_std, 3)
            if self.torque_std > 0:
                t = t + self.rng.normal(0.0, self.torque_std, 3)
        return f, t


@dataclass(frozen=True)
class ImuReading:
    specific_force: np.ndarray  # (3,) m/s^2, sensor frame, includes gravity (+9.81 up at rest)
    angular_velocity: np.ndarray  # (3,) rad/s, sensor frame
    orientation: np.ndarray  # (4,) quaternion x, y, z, w of the sensor frame in the world


class PelvisImu:
    """The pelvis IMU: a frame fixed on the base link at `offset` (m, base link frame)."""

    def __init__(self, offset, rng: np.random.Generator, accel_std: float = 0.0,
                 gyro_std: float = 0.0, accel_bias=(0.0, 0.0, 0.0), gyro_bias=(0.0, 0.0, 0.0)):
        self.offset = np.asarray(offset, dtype=float)
        self.rng = rng
        self.accel_std, self.gyro_std = float(accel_std), float(gyro_std)
        self.accel_bias = np.asarray(accel_bias, dtype=float)
        self.gyro_bias = np.asarray(gyro_bias, dtype=float)
        self._v_prev: np.ndarray | None = None
        self._accel = np.zeros(3)
        self._R = np.eye(3)
        self._quat = np.array([0.0, 0.0, 0.0, 1.0])
        self._omega = np.zeros(3)

    def reset(self) -> None:
        """Forget the velocity history (after a teleport): the next update reads a = 0."""
        self._v_prev = None
        self._accel = np.zeros(3)

    def update(self, R_base: np.ndarray, quat_base, v_base: np.ndarray, omega: np.ndarray,
               dt: float) -> None:
        """Record the base state after a physics step; v_base is the base LINK origin velocity."""
        v_imu = v_base + cross(omega, R_base @ self.offset)  # rigid-body point velocity
        if self._v_prev is not None and dt > 0:
            self._accel = (v_imu - self._v_prev) / dt  # backward difference, m/s^2
        self._v_prev = v_imu
        self._R, self._quat, self._omega = R_base, np.asarray(quat_base, dtype=float), omega

    def read(self, noisy: bool = True) -> ImuReading:
        """Specific force, angular rate, orientation (module docstring for the conventions)."""
        f = self._R.T @ (self._accel - GRAVITY)
        w = self._R.T @ self._omega
        if noisy:
            f = f + self.accel_bias + (self.rng.normal(0.0, self.accel_std, 3)
                                       if self.accel_std > 0 else 0.0)
            w = w + self.gyro_bias + (self.rng.normal(0.0, self.gyro_std, 3)
                                      if self.gyro_std > 0 else 0.0)
        return ImuReading(f, w, self._quat.copy())
