"""The hand-force tare of the calibration second (escher_core.friction.tare): it removes what eq. 5.3
gets wrong by a constant on the realistic stand-in (ankle F/T offsets, the model's mass error)."""
from __future__ import annotations

import numpy as np
import pytest

from escher_core.friction.config import EstimatorConfig
from escher_core.friction.observer import HandForceObserver
from escher_core.friction.tare import ForceTare
from escher_core.friction.ticks import SensorTick
from escher_core.model import names
from escher_core.model.robot_model import RobotModel
from escher_core.sim.hardware import hardware_world

PALM = names.CONTACT_FRAMES["right_hand"]


def test_the_tare_is_the_mean_difference_to_the_setpoint_plus_the_mean_acceleration():
    tare = ForceTare(mass=10.0)
    tare.start()
    for k in range(11):                   # the CoM speeds up by 0.01 m/s over 0.1 s: 0.1 m/s^2
        tare.add(0.01 * k, np.array([1.0, 2.0, 53.0]), np.array([0.0, 0.0, 50.0]), np.array([0.001 * k, 0, 0]))
    assert tare.finish() == pytest.approx([1.0 + 10.0 * 0.1, 2.0, 3.0])
    assert not tare.calibrating


def test_a_disabled_tare_stays_zero():
    tare = ForceTare(mass=10.0, enabled=False)
    tare.start()
    tare.add(0.0, np.ones(3), np.zeros(3), np.zeros(3))
    assert not tare.calibrating and tare.finish().tolist() == [0.0, 0.0, 0.0]


def _tick(world, hw) -> SensorTick:
    """What the friction estimator gets: the measured joints and sensors, the base as estimated
    (here the true one: this test is about the force sensors and the model)."""
    r, st = hw.read(), world.state()
    return SensorTick(t=r.time, stamp_ns=int(round(r.time * 1e9)),
                      q=np.concatenate([st.q[:7], r.joint_position]), v=np.concatenate([st.v[:6], r.joint_velocity]),
                      ft={names.foot(s): r.ft[s] for s in names.SIDES}, specific_force=r.imu.specific_force,
                      gyro=r.imu.angular_velocity, imu_orientation=r.imu.orientation)


@pytest.mark.slow
def test_tared_on_the_realistic_stand_in_the_observer_finds_a_change_of_the_palm_force():
    """Joint hold on the realistic stand-in (seed 8); a known force holds the palm from 0.5 s and
    serves as the setpoint of the calibration second (1-2 s); from 2.5 s another known force. The
    untared observer is off by newtons (offsets, mass error); tared it reads the new force."""
    world, hw, error = hardware_world("standing", "realistic", seed=8)
    config = EstimatorConfig.load(dt=world.dt)
    tared = HandForceObserver(RobotModel(), "right_hand", config.observer(orientation="estimate", force_tare=True))
    plain = HandForceObserver(RobotModel(), "right_hand", config.observer(orientation="estimate", force_tare=False))
    held, changed = np.array([0.0, 0.0, -15.0]), np.array([0.0, 6.0, -15.0])   # world: pressing down, then sideways too
    on_palm = lambda f: world.frame_pose(PALM)[1].T @ f     # noqa: E731  the force on the hand, palm frame
    readings = {"tared": [], "plain": []}
    for i in range(4000):
        if i == 500:
            world.apply_wrench(PALM, held, duration=2.0)
        if i == 1000:
            tared.start_calibration(on_palm(held))
        if i == 2000:
            tared.finish_calibration()
        if i == 2500:
            world.apply_wrench(PALM, changed, duration=1.5)
        world.step(world.joint_hold_efforts())
        tick = _tick(world, hw)
        f_tared, f_plain = tared(tick), plain(tick)
        if i >= 3500:
            readings["tared"].append(f_tared)
            readings["plain"].append(f_plain)
    want = on_palm(changed)
    world.close()
    plain_error = np.abs(np.mean(readings["plain"], axis=0) - want)
    assert plain_error.max() > 1.0, f"the untared observer is within 1 N ({plain_error}): nothing to tare?"
    assert np.mean(readings["tared"], axis=0) == pytest.approx(want, abs=0.5), error.perturbed_mass
