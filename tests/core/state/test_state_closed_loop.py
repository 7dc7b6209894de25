"""Issue 15's figures, offline: the MomentumController on the ESTIMATED base state and the
realistic sensors (model error included), measured against the simulator's truth.
escher_core.sim.hardware.evaluation runs them; tools/state_estimation_accuracy.py prints them."""
from __future__ import annotations

import math

import pytest

from escher_core.sim.hardware.evaluation import hand_force, push, stale_imu, stand, walk

pytestmark = pytest.mark.slow


# 61 s of simulated control: about 3 min on an idle 2-core machine; the limit only guards a hang
@pytest.mark.timeout(1800)
def test_standing_60_s_estimate_and_com_hold_on_the_estimated_state():
    r = stand("realistic", seed=7, duration=60.0)
    assert r.position_drift <= 0.01, f"estimated pelvis position drifted {r.position_drift:.4f} m in 60 s"
    assert r.tilt_error_max <= math.radians(0.5), f"tilt error {math.degrees(r.tilt_error_max):.3f} deg"
    assert r.velocity_rms <= 0.01, f"velocity error rms {r.velocity_rms:.4f} m/s"
    assert r.com_drift_30s < 0.01, f"CoM drift {r.com_drift_30s:.4f} m in 30 s"
    assert r.within_3_sigma > 0.9, f"only {100 * r.within_3_sigma:.0f}% of position errors within 3 std"
    assert r.fallbacks == 0


def test_survives_the_40_N_push_on_the_estimated_state():
    r = push("realistic", seed=7)
    assert r.peak > 0.002, f"the push barely moved the CoM ({r.peak:.4f} m): is it applied?"
    assert r.final < 0.01 and r.last_half_second_max < 0.01, f"CoM {r.final:.4f} m away 3 s after the push"
    assert r.pelvis_height > 0.9
    assert r.fallbacks == 0


def test_tracks_15_N_on_the_box_within_1_N_on_the_estimated_state():
    r = hand_force("realistic", seed=7)
    assert 14.0 < r.normal_min and r.normal_max < 16.0, \
        f"true F_N {r.normal_min:.2f}..{r.normal_max:.2f} N, want 15 +- 1"
    assert r.fallbacks == 0


def test_walking_2_m_on_the_estimated_state_ends_within_2_percent():
    """Issue 15's walking figures offline: the controller walks 2 m on the estimate (realistic
    sensors, model error). Before single_support_yaw_walk the heading lagged the stance sole's
    torsional slip: 0.9 deg at the end of this walk (1.3 cm), 0.5-1.3 deg over seeds 7-9."""
    r = walk("realistic", seed=7)
    assert r.finished and not r.fell and r.fallbacks == 0
    assert r.distance > 1.9
    assert r.position_error_final <= 0.02 * r.distance, f"final position error {r.position_error_final:.4f} m"
    assert abs(math.degrees(r.yaw_error_final)) < 0.4, f"final heading error {math.degrees(r.yaw_error_final):.3f} deg"
    assert r.velocity_rms <= 0.05, f"velocity error rms {r.velocity_rms:.4f} m/s"


@pytest.mark.parametrize("kind", ["frozen", "silent"])
def test_a_stale_imu_for_2_s_standing_leaves_the_estimate_on_leg_odometry(kind):
    """Issue 18's stale IMU, offline: frozen (its last reading repeated) or silent (its last message
    held). Before the leg odometry the filter took a robot-at-rest IMU sample alone: the velocity
    error grew to 46 mm/s in 0.5 s and the controller on it fell over (pelvis from 0.98 m to the
    floor within 2 s: measured 2026-12-25 on the ideal profile)."""
    r = stale_imu("realistic", seed=7, duration=2.0, kind=kind)
    assert r.velocity_error_max <= 0.02, f"velocity error up to {r.velocity_error_max:.4f} m/s"
    assert r.tilt_error_max <= math.radians(0.2), f"tilt error up to {math.degrees(r.tilt_error_max):.3f} deg"
    assert r.position_error_max <= 0.005, f"position error up to {r.position_error_max:.4f} m"
    assert r.pelvis_drop <= 0.01 and r.fallbacks == 0
