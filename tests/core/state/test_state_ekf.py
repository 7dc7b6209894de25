"""The flat-foot kinematic-inertial EKF on a synthetic robot: an IMU body swaying above two fixed
feet, integrated with the filter's own discrete model, so every error is the filter's."""
from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from escher_core.sim.sensors import GRAVITY
from escher_core.state.ekf import FlatFootEkf

DT = 0.002
FEET = ("left_foot", "right_foot")
SIG_A, SIG_G = 9.8e-4 / math.sqrt(DT), 8.7e-5 / math.sqrt(DT)     # per-sample IMU noise
SIG_KP, SIG_KR = 1e-3, 2e-3                                         # kinematics noise
Q_CORE = np.r_[np.zeros(3), np.full(3, 9.8e-4 ** 2), np.full(3, 8.7e-5 ** 2),
               np.full(3, 4e-5 ** 2), np.full(3, 4e-6 ** 2)]
Q_FOOT = np.full(6, 1e-6)
YAW = 0.2


def _rz(a):
    return pin.rpy.rpyToMatrix(0.0, 0.0, a)


class Robot:
    """Truth: IMU at p, R swaying (sinusoidal acceleration and rate), feet fixed in the world."""

    def __init__(self, seed=0):
        self.rng = np.random.default_rng(seed)
        self.A, self.Om = np.array([0.02, 0.01, 0.005]), 2 * np.pi * np.array([0.5, 0.7, 0.3])
        self.B, self.Omr = np.array([0.03, 0.02, 0.05]), 2 * np.pi * np.array([0.4, 0.6, 0.25])
        self.p = np.array([0.0, 0.0, 1.0])
        self.v = self.A * self.Om
        self.R = _rz(YAW)
        self.ba, self.bg = np.array([0.01, -0.015, 0.02]), np.array([5e-4, -6e-4, 8e-4])
        self.d = {"left_foot": np.array([0.08, 0.1, 0.0]), "right_foot": np.array([0.08, -0.1, 0.0])}
        self.Q = {f: _rz(YAW) for f in FEET}
        self.t = 0.0

    def step(self):
        """Advance one DT; return the IMU sample (specific force, rate) taken over it."""
        a = -self.A * self.Om ** 2 * np.sin(self.Om * self.t)
        w = self.B * self.Omr * np.cos(self.Omr * self.t)
        f = self.R.T @ (a - GRAVITY)
        self.p = self.p + self.v * DT + 0.5 * a * DT * DT
        self.v = self.v + a * DT
        self.R = self.R @ pin.exp3(w * DT)
        self.t += DT
        return (f + self.ba + self.rng.normal(0, SIG_A, 3), w + self.bg + self.rng.normal(0, SIG_G, 3))

    def soles(self, feet=FEET):
        return {f: (self.R.T @ (self.d[f] - self.p) + self.rng.normal(0, SIG_KP, 3),
                    self.R.T @ self.Q[f] @ pin.exp3(self.rng.normal(0, SIG_KR, 3))) for f in feet}


def _filter(robot, tilt_error=0.0):
    ekf = FlatFootEkf(FEET)
    R0 = pin.exp3(np.array([tilt_error, 0.0, 0.0])) @ robot.R
    ekf.initialize(robot.p + 5e-4, robot.v, R0, np.zeros(3), np.zeros(3),
                   np.r_[np.full(3, 1e-3), np.full(3, 0.05), np.full(3, max(tilt_error, 1e-3)),
                         np.full(3, 0.02), np.full(3, 1e-3)])
    for f, (s, C) in robot.soles().items():
        ekf.touch_down(f, s, C, SIG_KP, SIG_KR)
    return ekf


def _tilt(Ra, Rb):
    return math.acos(min(1.0, Ra[:, 2] @ Rb[:, 2]))


def test_converges_from_a_tilt_error_and_learns_the_gyro_biases():
    robot = Robot(1)
    ekf = _filter(robot, tilt_error=math.radians(0.5))
    nis, verr, inside = [], [], []
    for k in range(int(20.0 / DT)):
        ekf.predict(*robot.step(), DT, Q_CORE, Q_FOOT)
        ekf.update(robot.soles(), SIG_KP, SIG_KR)
        nis.append(ekf.last_nis)
        if robot.t > 5.0:
            verr.append(ekf.v - robot.v)
            sd = np.sqrt(np.diag(ekf.P)[0:3])
            inside.append(np.all(np.abs(ekf.p - robot.p) <= 3 * sd))
    assert np.linalg.norm(ekf.p - robot.p) < 2e-3
    assert _tilt(ekf.R, robot.R) < math.radians(0.05)
    assert np.sqrt((np.array(verr) ** 2).sum(axis=1).mean()) < 0.005
    # flat feet make the whole gyro bias observable, z too (the yaw is measured against the soles)
    assert np.abs(ekf.bg - robot.bg).max() < 1e-4
    assert 0.5 < np.mean(nis[500:]) < 2.0              # innovations as large as the filter expects
    assert np.mean(inside) > 0.95


def test_heading_is_held_by_the_feet_while_pure_integration_drifts():
    robot = Robot(2)
    ekf = _filter(robot)
    R_int = robot.R.copy()
    for _ in range(int(20.0 / DT)):
        f, w = robot.step()
        R_int = R_int @ pin.exp3(w * DT)
        ekf.predict(f, w, DT, Q_CORE, Q_FOOT)
        ekf.update(robot.soles(), SIG_KP, SIG_KR)

    def yaw_err(R):
        E = robot.R.T @ R
        return abs(math.atan2(E[1, 0], E[0, 0]))
    assert yaw_err(R_int) > math.radians(0.5)              # 8e-4 rad/s of z bias for 20 s
    assert yaw_err(ekf.R) < math.radians(0.05)


def test_a_step_lift_off_and_touch_down_keeps_the_base_and_places_the_new_foot():
    robot = Robot(3)
    ekf = _filter(robot)
    moved = robot.d["left_foot"] + np.array([0.25, 0.02, 0.0])
    for k in range(int(6.0 / DT)):
        ekf.predict(*robot.step(), DT, Q_CORE, Q_FOOT)
        t = robot.t
        if 2.0 <= t < 3.0:                                 # left foot in the air, moving
            if ekf.stance["left_foot"]:
                ekf.lift_off("left_foot")
            a = (t - 2.0) / 1.0
            robot.d["left_foot"] = (1 - a) * robot.d["left_foot"] + a * moved
            ekf.update(robot.soles(["right_foot"]), SIG_KP, SIG_KR)
        else:
            if not ekf.stance["left_foot"]:
                robot.d["left_foot"] = moved
                s, C = robot.soles(["left_foot"])["left_foot"]
                ekf.touch_down("left_foot", s, C, SIG_KP, SIG_KR)
            ekf.update(robot.soles(), SIG_KP, SIG_KR)
        assert np.linalg.norm(ekf.p - robot.p) < 3e-3, f"t = {t:.3f} s"
    assert np.linalg.norm(ekf.d["left_foot"] - moved) < 3e-3
    assert np.all(np.linalg.eigvalsh(ekf.P) > 0)
    assert np.allclose(ekf.P, ekf.P.T)


def test_without_contacts_the_update_changes_nothing():
    robot = Robot(4)
    ekf = _filter(robot)
    for f in FEET:
        ekf.lift_off(f)
    p, P = ekf.p.copy(), ekf.P.copy()
    ekf.update(robot.soles(), SIG_KP, SIG_KR)
    assert np.array_equal(p, ekf.p) and np.array_equal(P, ekf.P)
