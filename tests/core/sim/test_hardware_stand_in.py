"""The hardware stand-in on the PyBullet world: ideal passes the simulator through, realistic is
the hardware's view, reads are once per sample and repeatable."""
from __future__ import annotations

import numpy as np
import pytest

from escher_core.sim.hardware import hardware_world


def _stepped(profile, seed=7, steps=20):
    world, hw, err = hardware_world("standing", profile, seed)
    readings = []
    for _ in range(steps):
        world.step(world.joint_hold_efforts())
        readings.append(hw.read())
    return world, hw, err, readings


def test_ideal_passes_the_simulator_through():
    world, hw, err, rs = _stepped("ideal")
    try:
        st = world.state()
        r = rs[-1]
        assert err is None
        assert np.array_equal(r.joint_position, st.q[7:]) and np.array_equal(r.joint_velocity, st.v[6:])
        assert np.array_equal(r.joint_effort, st.tau)
        assert np.array_equal(r.imu.orientation, world.imu(noisy=False).orientation)
    finally:
        world.close()


def test_realistic_differs_from_the_truth_by_sensor_sized_errors():
    world, hw, err, rs = _stepped("realistic", steps=300)
    try:
        st = world.state()
        r = rs[-1]
        assert err is not None and abs(err.perturbed_mass - err.nominal_mass) > 1e-3
        dq = r.joint_position - st.q[7:]
        assert 0 < np.abs(dq).max() < 5 * 2e-4 + 1e-4       # offsets of 2e-4 rad std, a count of noise
        f_true, _ = world.ankle_wrench("left", noisy=False)
        df = r.ft["left"][0] - f_true
        assert 0 < np.abs(df).max() < 4 * (2.0 + 0.25)
        assert not np.array_equal(r.imu.orientation, world.imu(noisy=False).orientation)
    finally:
        world.close()


def test_a_second_read_in_the_same_sample_is_the_same_and_a_skipped_sample_is_refused():
    world, hw, err, rs = _stepped("realistic", steps=2)
    try:
        assert hw.read() is rs[-1]
        world.step(world.joint_hold_efforts())
        world.step(world.joint_hold_efforts())
        with pytest.raises(ValueError, match="must be read every"):
            hw.read()
    finally:
        world.close()


def test_the_same_seed_repeats_the_run_exactly():
    a = _stepped("realistic", seed=3, steps=50)
    b = _stepped("realistic", seed=3, steps=50)
    try:
        ra, rb = a[3][-1], b[3][-1]
        assert np.array_equal(ra.joint_position, rb.joint_position)
        assert np.array_equal(ra.ft["right"][1], rb.ft["right"][1])
        assert np.array_equal(ra.imu.specific_force, rb.imu.specific_force)
    finally:
        a[0].close(), b[0].close()
