"""Eq. 5.3: the hand force from the ankle sensors and the CoG acceleration, in the real sim."""
from __future__ import annotations

import numpy as np
import pytest

from escher_core.friction.hand_force import (GRAVITY, ground_force_on_foot, hand_force_world,
                                             mass_below_joint)
from escher_core.friction.config import EstimatorConfig
from escher_core.friction.observer import HandForceObserver
from escher_core.friction.ticks import SensorTick
from escher_core.model import names
from escher_core.model.robot_model import RobotModel
from escher_core.paths import robot_description
from escher_core.sim.world import EscherWorld


def test_eq_5_3_balances_a_static_robot():
    # 77 kg at rest, feet carrying 700 N, so the hand carries the rest of m g = 755.37 N
    feet = [np.array([1.0, 0.0, 350.0]), np.array([-1.0, 2.0, 350.0])]
    f = hand_force_world(77.0, np.zeros(3), feet)
    assert f == pytest.approx([0.0, -2.0, 77.0 * 9.81 - 700.0])
    # accelerating forward at 0.1 m/s^2 with no foot friction needs 7.7 N from the hand
    f = hand_force_world(77.0, np.array([0.1, 0.0, 0.0]), [np.array([0.0, 0.0, 77.0 * 9.81])])
    assert f == pytest.approx([7.7, 0.0, 0.0])


def test_foot_below_the_sensor_adds_its_weight():
    m_foot = mass_below_joint(robot_description("escher.urdf"), names.ANKLE_FT_FRAMES["right_foot"])
    assert 0.05 < m_foot < 3.0
    g = ground_force_on_foot(np.array([0.0, 0.0, 100.0]), np.eye(3), m_foot)
    assert g == pytest.approx([0.0, 0.0, 100.0 - m_foot * GRAVITY[2]])


def tick_of(world: EscherWorld) -> SensorTick:
    s, imu = world.state(), world.imu()
    return SensorTick(t=world.time, stamp_ns=int(round(world.time * 1e9)), q=s.q, v=s.v,
                      ft={names.foot(side): world.ankle_wrench(side) for side in names.SIDES},
                      specific_force=imu.specific_force, gyro=imu.angular_velocity,
                      imu_orientation=imu.orientation)


@pytest.mark.parametrize("force", [(0.0, 8.0, -15.0), (5.0, -5.0, -20.0)])
def test_observer_recovers_a_push_on_the_palm(force):
    """Robot in joint hold (sensor noise on); a known world force on the palm for 1.5 s: the
    observer, which reads only sensors and the model, finds it within 1 N per axis."""
    world = EscherWorld("standing")
    observer = HandForceObserver(RobotModel(), "right_hand", EstimatorConfig.load(dt=world.dt).observer())
    estimates = []
    for i in range(3000):
        if i == 1500:
            world.apply_wrench(names.CONTACT_FRAMES["right_hand"], force, (0.0, 0.0, 0.0), 1.5)
        world.step(world.joint_hold_efforts())
        f = observer(tick_of(world))
        if i >= 2500:
            estimates.append(f)
    _, palm_rotation = world.frame_pose(names.CONTACT_FRAMES["right_hand"])
    expected = palm_rotation.T @ np.asarray(force)
    assert np.mean(estimates, axis=0) == pytest.approx(expected, abs=1.0)
    world.close()
