"""BaseStateEstimator on the PyBullet robot in its joint hold (realistic sensors and model error),
and its contact detection, start and input checks."""
from __future__ import annotations

import math

import numpy as np
import pytest

from escher_core.sim.hardware import hardware_world
from escher_core.state import BaseStateEstimator, EstimatorConfig
from escher_core.state.contact import FootContactDetector
from escher_core.sim.hardware.evaluation import base_errors
from escher_core.state.robot_view import RobotView


@pytest.fixture(scope="module")
def hold_run():
    """5 s of joint hold (the robot sways at 0.02-0.04 rad/s) with the estimator following."""
    world, hw, _ = hardware_world("standing", "realistic", seed=7)
    view = RobotView(hw)
    rows, first = [], None
    for k in range(5000):
        world.step(world.joint_hold_efforts())
        e = view.sample()
        if e is None:
            continue
        first = world.time if first is None else first
        dp, tilt, yaw, dv = base_errors(world, e)
        sd = np.sqrt(np.diag(e.pose_covariance))
        rows.append((dp, tilt, yaw, dv, np.all(np.abs(dp) <= 3 * sd[:3]), e))
    world.close()
    return first, rows


def test_starts_once_the_robot_stands_on_both_feet(hold_run):
    first, rows = hold_run
    assert first is not None and first < 0.1
    assert rows[-1][5].contacts == ("left_foot", "right_foot")


def test_pose_and_velocity_follow_the_swaying_robot(hold_run):
    _, rows = hold_run
    dp = np.array([r[0] for r in rows])
    dv = np.array([r[3] for r in rows])
    assert np.linalg.norm(dp, axis=1).max() < 3e-3
    assert max(r[1] for r in rows) < math.radians(0.2)
    assert max(abs(r[2]) for r in rows) < math.radians(0.2)
    assert np.sqrt((dv ** 2).sum(axis=1).mean()) < 0.005
    assert np.mean([r[4] for r in rows]) > 0.9            # the covariance is not overconfident


def test_covariances_are_symmetric_positive_definite(hold_run):
    e = hold_run[1][-1][5]
    for c in (e.pose_covariance, e.twist_covariance):
        assert c.shape == (6, 6) and np.allclose(c, c.T) and np.all(np.linalg.eigvalsh(c) > 0)
    assert np.isclose(np.linalg.norm(e.orientation), 1.0)


def _sample(est, t, fz=400.0, **kw):
    return est.step(t, [0.0, 0.0, 9.81], [0.0, 0.0, 0.0], np.zeros(est.kin.nj), {"left": fz, "right": fz}, **kw)


def test_no_estimate_before_both_feet_carry_the_robot_or_while_falling():
    est = BaseStateEstimator()
    assert _sample(est, 0.001, fz=10.0) is None
    assert est.step(0.002, [0.0, 0.0, 0.5], [0.0, 0.0, 0.0], np.zeros(est.kin.nj),
                    {"left": 400.0, "right": 400.0}) is None
    e = _sample(est, 0.003)
    assert e is not None and e.contacts == ("left_foot", "right_foot")
    # joints at zero: the soles are 1.02 m below the pelvis on level ground at height 0
    assert e.position[2] == pytest.approx(1.02, abs=1e-6)


def test_the_start_pose_is_the_given_one():
    est = BaseStateEstimator(initial_xy=(1.0, -2.0), initial_yaw=0.7, ground_height=0.1)
    e = _sample(est, 0.001)
    assert np.allclose(e.position, [1.0, -2.0, 1.12], atol=1e-9)
    x, y, z, w = e.orientation
    assert math.isclose(2 * math.atan2(z, w), 0.7, abs_tol=1e-9)


def test_a_foot_outside_the_contact_set_is_no_anchor():
    est = BaseStateEstimator()
    _sample(est, 0.001)
    e = _sample(est, 0.002, contact_set={"right_foot", "right_hand"})
    assert e.contacts == ("right_foot",)


def test_a_contact_set_naming_no_foot_says_nothing_about_the_feet():
    """The motion manager's set is empty in joint hold (the robot stands): both feet stay anchors."""
    det = FootContactDetector(on=80.0, off=40.0)
    loaded = {"left": 300.0, "right": 300.0}
    assert det(loaded, set()) == {"left_foot": True, "right_foot": True}
    assert det(loaded, {"right_hand"}) == {"left_foot": True, "right_foot": True}
    assert det(loaded, {"left_foot"}) == {"left_foot": True, "right_foot": False}


def test_contact_hysteresis():
    det = FootContactDetector(on=80.0, off=40.0)
    seq = [(50, False), (90, True), (50, True), (30, False), (60, False), (85, True)]
    for fz, want in seq:
        assert det({"left": fz, "right_foot": 100.0})["left_foot"] is want
    with pytest.raises(ValueError, match="right_foot"):
        det({"left": 100.0})
    with pytest.raises(ValueError, match="off < on"):
        FootContactDetector(on=40.0, off=80.0)


def test_bad_input_is_refused_and_changes_nothing():
    est = BaseStateEstimator()
    _sample(est, 0.001)
    P = est.ekf.P.copy()
    with pytest.raises(ValueError, match="finite"):
        est.step(0.002, [np.nan, 0, 9.81], [0, 0, 0], np.zeros(est.kin.nj), {"left": 400, "right": 400})
    with pytest.raises(ValueError, match="expected 38"):
        est.step(0.002, [0, 0, 9.81], [0, 0, 0], np.zeros(12), {"left": 400, "right": 400})
    with pytest.raises(ValueError, match="not after"):
        _sample(est, 0.001)
    assert np.array_equal(P, est.ekf.P)
    assert _sample(est, 0.002) is not None
    with pytest.raises(ValueError, match="initial_xy"):
        BaseStateEstimator(initial_xy=(0.0,))
    with pytest.raises(ValueError, match="kinematic_position_std"):
        EstimatorConfig.load(kinematic_position_std=0.0)
    with pytest.raises(ValueError, match="contact_off_force"):
        EstimatorConfig.load(contact_on_force=30.0, contact_off_force=40.0)


def test_the_estimator_reads_no_simulator_state():
    """The estimator's modules know the sensors' readings only: no world, no ground truth."""
    import escher_core.state as pkg
    from pathlib import Path
    for name in ("config", "contact", "ekf", "estimator", "leg_kinematics"):
        text = (Path(pkg.__file__).parent / f"{name}.py").read_text()
        for forbidden in ("ground_truth", "sim.world", "EscherWorld", "pybullet", "world.state"):
            assert forbidden not in text, f"escher_core/state/{name}.py mentions {forbidden}"


def _yaw_slip_run(config=None, slip=math.radians(1.5), duration=0.25):
    """The robot standing rigidly (joints at zero) on its left sole alone, the sole yawing by `slip`
    rad about its own vertical axis over `duration` s (a smooth ramp) as the simulated stance sole
    did in single support (issue 15). The IMU reads the true motion, noise-free; the leg kinematics
    see no change (the sole turns with the robot). Returns (true heading, estimated heading, true
    pelvis position, estimated pelvis position) at the end (rad, m)."""
    from escher_core.gravity import GRAVITY
    from escher_core.rotations import quat_to_matrix, rot_z, yaw_of

    est = BaseStateEstimator(config)
    dt, t = 1e-3, 1e-3
    _sample(est, t)
    R0, p0, c = est.ekf.R.copy(), est.ekf.p.copy(), est.ekf.d["left_foot"].copy()
    S = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])      # [e_z]x
    t_lift, t_slip = 0.2, 0.3
    for _ in range(int(round((t_slip + duration + 0.2) / dt))):
        t += dt
        u = min(max((t - t_slip) / duration, 0.0), 1.0)
        psi = slip * (3 * u ** 2 - 2 * u ** 3)                      # smoothstep ramp
        dpsi = slip * 6 * (u - u ** 2) / duration if 0.0 < u < 1.0 else 0.0
        ddpsi = slip * (6 - 12 * u) / duration ** 2 if 0.0 < u < 1.0 else 0.0
        Rz = rot_z(psi)
        R = Rz @ R0
        r = Rz @ (p0 - c)                                   # IMU about the sole's vertical axis
        a = (ddpsi * S + dpsi ** 2 * S @ S) @ r
        f, w = R.T @ (a - GRAVITY), R.T @ np.array([0.0, 0.0, dpsi])
        right = 400.0 if t < t_lift else 0.0                # the right foot lifts: single support
        e = est.step(t, f, w, np.zeros(est.kin.nj), {"left": 400.0 + (400.0 - right), "right": right})
    assert e.contacts == ("left_foot",)
    R_base = R @ est.kin.imu_rotation.T
    p_base = c + r - R_base @ est.kin.imu_position
    return yaw_of(R_base), yaw_of(quat_to_matrix(e.orientation)), p_base, e.position


def test_a_stance_sole_yawing_in_single_support_turns_the_heading_with_the_gyro():
    """Issue 15's walking drift: in single support the simulated stance sole yawed by up to 1.5 deg
    in 0.25 s (torsional slip); with the sole held to foot_rotation_walk about every axis the filter
    split that turn between the sole and the gyro and the heading lagged about half of it, 0.5-1.3
    deg after a 2 m walk, 1-2 cm of position. A sole carrying the robot alone may yaw
    (single_support_yaw_walk): the heading follows the gyro."""
    true_yaw, yaw, p_true, p = _yaw_slip_run()
    assert abs(math.degrees(true_yaw)) == pytest.approx(1.5, abs=1e-6)
    assert abs(math.degrees(yaw - true_yaw)) < 0.1, f"heading {math.degrees(yaw):.3f} deg, true {math.degrees(true_yaw):.3f}"
    assert np.linalg.norm(p - p_true) < 2e-3
    # the sole held as on both feet: the heading lags the turn (what the walk showed)
    stiff = EstimatorConfig.load(single_support_yaw_walk=EstimatorConfig.load().foot_rotation_walk)
    true_yaw, yaw, _, _ = _yaw_slip_run(stiff)
    assert abs(math.degrees(yaw - true_yaw)) > 0.3


def test_on_both_feet_the_soles_hold_the_heading_against_a_gyro_bias():
    """Both soles loaded: a yaw-rate gyro bias (1e-3 rad/s, inside its prior) is not taken for a
    turn of the robot (the pair of soles resists yaw; foot_rotation_walk about every axis)."""
    from escher_core.gravity import GRAVITY
    from escher_core.rotations import quat_to_matrix, yaw_of

    est = BaseStateEstimator()
    t = 1e-3
    _sample(est, t)
    R = est.ekf.R.copy()                                    # the true IMU orientation (at rest)
    f, w = R.T @ -GRAVITY, est.kin.imu_rotation.T @ np.array([0.0, 0.0, 1e-3])   # at rest + the bias
    for _ in range(10000):
        t += 1e-3
        e = est.step(t, f, w, np.zeros(est.kin.nj), {"left": 400.0, "right": 400.0})
    assert e.contacts == ("left_foot", "right_foot")
    # 10 s of the bias integrated: 0.57 deg
    assert abs(math.degrees(yaw_of(quat_to_matrix(e.orientation)))) < 0.1


def test_the_still_imu_sample_predicts_no_motion():
    """What stands in for a stale IMU (issue 18): 2 s of it on a standing robot move nothing,
    where the same 2 s of one frozen swaying reading (0.3 m/s^2 sideways) would."""
    moved = {}
    for name in ("still", "frozen"):
        est = BaseStateEstimator()
        start = _sample(est, 0.001).position
        for k in range(2000):
            f, w = est.still_imu() if name == "still" else ([0.3, 0.0, 9.81], [0.0, 0.0, 0.0])
            e = est.step(0.002 + k * 0.001, f, w, np.zeros(est.kin.nj), {"left": 400.0, "right": 400.0})
        moved[name] = (np.linalg.norm(e.position - start), np.linalg.norm(e.linear_velocity))
    assert moved["still"][0] < 1e-6 and moved["still"][1] < 1e-6
    assert moved["frozen"][0] > 10 * moved["still"][0] + 1e-5
