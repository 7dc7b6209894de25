"""Ankle force-torque sensors and the pelvis IMU (sim/sensors.py): conventions, noise, seeding."""
from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from escher_core.rotations import quat_to_matrix
from escher_core.sim.world import EscherWorld

from .helpers import G, hold


def test_ankle_wrench_is_the_foot_on_the_leg_about_the_sensor_origin(standing):
    """Sensor reading == ground contact wrench on the foot + foot weight, moved to the sensor."""
    w = standing
    hold(w, 0.5)
    for _ in range(500):  # a steady sideways push so the torques are not symmetric
        w.apply_wrench("pelvis", [0.0, 40.0, 0.0])
        w.step(w.joint_hold_efforts())
    c = w.client
    for s in ("left", "right"):
        foot = w.link_index(f"{s[0]}_foot")
        o, R = w.frame_pose(f"{s[0]}_ankle_ft")
        F, T = np.zeros(3), np.zeros(3)
        for pt in p.getContactPoints(w.robot, w.ground, foot, -1, physicsClientId=c):
            f = pt[9] * np.array(pt[7]) + pt[10] * np.array(pt[11]) + pt[12] * np.array(pt[13])
            F += f
            T += np.cross(np.array(pt[6]) - o, f)
        com = np.array(p.getLinkState(w.robot, foot, physicsClientId=c)[0])
        weight = np.array([0.0, 0.0, -0.3 * G])
        F += weight
        T += np.cross(com - o, weight)
        f_s, t_s = w.ankle_wrench(s, noisy=False)
        assert F[2] > 300  # the leg is pushed up by the foot
        np.testing.assert_allclose(R @ f_s, F, atol=1.0)
        np.testing.assert_allclose(R @ t_s, T, atol=0.1)


def test_imu_reads_plus_g_at_rest_and_is_seeded(standing):
    w = standing
    hold(w, 0.3)
    first = w.imu()
    # Same scenario seed -> the same noise sequence.
    w2 = EscherWorld("standing")
    try:
        hold(w2, 0.3)
        assert np.array_equal(w2.imu().specific_force, first.specific_force)
    finally:
        w2.close()
    hold(w, 1.2)
    imu = w.imu()
    R_base = quat_to_matrix(w.state().q[3:7])
    assert imu.specific_force[2] == pytest.approx(G, abs=0.2)
    assert np.linalg.norm(imu.specific_force[:2]) < 0.3
    assert np.linalg.norm(imu.angular_velocity) < 0.05
    np.testing.assert_allclose(quat_to_matrix(imu.orientation), R_base, atol=1e-9)


def test_imu_measures_a_vertical_acceleration():
    """Dropped from 5 cm above the ground (free fall): specific force ~ 0 until impact."""
    w = EscherWorld("standing")
    try:
        s = w.state()
        q = s.q.copy()
        w.body.set_base_link_pose([q[0], q[1], q[2] + 0.05], q[3:7])
        w._imu.reset()
        w.step(np.zeros(38))
        w.step(np.zeros(38))
        f = w.imu(noisy=False).specific_force
        assert np.linalg.norm(f) < 0.3, f
    finally:
        w.close()


def test_sensor_noise_and_bias_follow_the_scenario(standing):
    """2000 reads at one instant: mean - true = bias, spread = configured std (scenario_standing)."""
    w = standing
    hold(w, 0.2)
    noise = w.scenario.noise
    n = 2000
    true = w.imu(noisy=False)
    f = np.array([w.imu().specific_force for _ in range(n)])
    g = np.array([w.imu().angular_velocity for _ in range(n)])
    se_f, se_g = 4 * noise.imu_accel_std / np.sqrt(n), 4 * noise.imu_gyro_std / np.sqrt(n)
    np.testing.assert_allclose(f.mean(0) - true.specific_force, noise.imu_accel_bias, atol=se_f)
    np.testing.assert_allclose(g.mean(0) - true.angular_velocity, noise.imu_gyro_bias, atol=se_g)
    np.testing.assert_allclose(f.std(0), noise.imu_accel_std, rtol=0.1)
    np.testing.assert_allclose(g.std(0), noise.imu_gyro_std, rtol=0.1)
    f_true, t_true = w.ankle_wrench("left", noisy=False)
    ft = [w.ankle_wrench("left") for _ in range(n)]
    forces, torques = np.array([x[0] for x in ft]), np.array([x[1] for x in ft])
    np.testing.assert_allclose(forces.mean(0), f_true, atol=4 * noise.ft_force_std / np.sqrt(n))
    np.testing.assert_allclose(forces.std(0), noise.ft_force_std, rtol=0.1)
    np.testing.assert_allclose(torques.std(0), noise.ft_torque_std, rtol=0.1)
    assert noise.imu_accel_std > 0 and noise.ft_force_std > 0  # the scenario has noise to check
