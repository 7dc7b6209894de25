"""Swing-foot trajectory (escher_core.locomotion.swing)."""
import math

import numpy as np
import pytest

from escher_core.locomotion.swing import SwingTrajectory
from escher_core.rotations import yaw_of

START, END = (0.0, 0.1, 0.0, 0.0), (0.5, 0.15, 0.0, math.radians(20))


def test_lift_off_and_touchdown_at_rest():
    sw = SwingTrajectory(START, END, t0=1.0, duration=0.6, height=0.06)
    for t, pose in ((1.0, START), (1.6, END)):
        s = sw(t)
        np.testing.assert_allclose(s.position, pose[:3], atol=1e-12)
        assert yaw_of(s.rotation) == pytest.approx(pose[3], abs=1e-12)
        for v in (s.velocity, s.acceleration, s.angular_velocity, s.angular_acceleration):
            np.testing.assert_allclose(v, 0.0, atol=1e-9)
    # held outside the swing interval
    np.testing.assert_allclose(sw(0.5).position, START[:3])
    np.testing.assert_allclose(sw(2.0).position, END[:3])


def test_clearance_and_vertical_lift_and_landing():
    sw = SwingTrajectory(START, END, t0=0.0, duration=0.6, height=0.06, lift=0.1, land=0.15)
    ts = np.linspace(0.0, 0.6, 601)
    pos = np.array([sw(t).position for t in ts])
    assert pos[300, 2] == pytest.approx(0.06)                 # the bump peaks at mid-swing
    assert pos[:, 2].max() == pytest.approx(0.06, abs=1e-9)
    assert np.all(pos[1:-1, 2] > 0.0)
    np.testing.assert_allclose(pos[:61, :2], np.tile(START[:2], (61, 1)), atol=1e-12)   # straight up
    np.testing.assert_allclose(pos[-90:, :2], np.tile(END[:2], (90, 1)), atol=1e-12)    # straight down


def test_rates_are_the_derivatives():
    sw = SwingTrajectory(START, (0.4, -0.1, 0.05, -0.3), t0=0.0, duration=0.8, height=0.08)
    dt = 1e-4
    for t in np.linspace(0.01, 0.79, 40):
        a, b, c = sw(t - dt), sw(t), sw(t + dt)
        np.testing.assert_allclose((c.position - a.position) / (2 * dt), b.velocity, atol=1e-5)
        np.testing.assert_allclose((c.velocity - a.velocity) / (2 * dt), b.acceleration, atol=1e-3)
        wz = (yaw_of(c.rotation) - yaw_of(a.rotation)) / (2 * dt)
        assert wz == pytest.approx(b.angular_velocity[2], abs=1e-5)


def test_bad_swings_are_refused():
    with pytest.raises(ValueError, match="duration"):
        SwingTrajectory(START, END, 0.0, 0.0)
    with pytest.raises(ValueError, match="finite"):
        SwingTrajectory(START, (np.nan, 0, 0, 0), 0.0, 0.5)
    with pytest.raises(ValueError, match="lift"):
        SwingTrajectory(START, END, 0.0, 0.5, lift=0.5, land=0.5)
