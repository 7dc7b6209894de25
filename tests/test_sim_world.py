"""EscherWorld in PyBullet: standing in joint hold, sensor conventions, bad input, pushes, scenarios."""
from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from escher_core.model.postures import HAND_ON_BOX
from escher_core.sim.scenario import load_scenario
from escher_core.sim.sensors import quat_to_matrix
from escher_core.sim.world import EscherWorld

G = 9.81


def hold(world, seconds, target=None):
    for _ in range(int(round(seconds * world.physics_rate))):
        world.step(world.joint_hold_efforts(target))


def tilt(q):
    """Angle (rad) between the pelvis z axis and the world z axis."""
    return float(np.arccos(np.clip(quat_to_matrix(q[3:7])[2, 2], -1, 1)))


@pytest.fixture
def standing():
    w = EscherWorld("standing")
    yield w
    w.close()


@pytest.mark.parametrize("rate", [500.0])
def test_joint_hold_stands_at_other_physics_rates(rate):
    w = EscherWorld("standing", physics_rate=rate)
    try:
        hold(w, 1.5)
        s = w.state()
        assert s.q[2] > 0.97 and tilt(s.q) < 0.03 and np.abs(s.v).max() < 0.1
    finally:
        w.close()


def test_reset_puts_the_soles_flat_on_the_ground(standing):
    w = standing
    for s in "lr":
        o, R = w.frame_pose(f"{s}_sole")
        assert abs(o[2]) < 1e-9 and R[2, 2] > 1 - 1e-9
    assert w.state().q[2] == pytest.approx(0.984, abs=2e-3)
    assert w.mass == pytest.approx(77.0, abs=1e-6)


def test_stands_in_joint_hold_and_the_ankle_forces_carry_the_weight(standing):
    w = standing
    z0 = w.state().q[2]
    hold(w, 5.0)
    s = w.state()
    assert s.time == pytest.approx(5.0)
    assert abs(s.q[2] - z0) < 0.02 and tilt(s.q) < 0.03 and np.abs(s.v).max() < 0.05
    fz = 0.0
    for side in ("left", "right"):
        f, _ = w.ankle_wrench(side)  # noisy, as the comms manager publishes it
        R = w.frame_pose(f"{side[0]}_ankle_ft")[1]
        fz += (R @ f)[2]
    assert fz == pytest.approx(w.mass * G, rel=0.02)
    # The sensors do not see the feet below them (0.3 kg each): tighter check without noise.
    fz_true = sum((w.frame_pose(f"{s}_ankle_ft")[1] @ w.ankle_wrench(s, noisy=False)[0])[2] for s in "lr")
    assert fz_true == pytest.approx((w.mass - 0.6) * G, rel=0.003)


def test_ankle_wrench_is_the_foot_on_the_leg_about_the_sensor_origin(standing):
    """Sensor reading == ground contact wrench on the foot + foot weight, moved to the sensor."""
    w = standing
    hold(w, 0.5)
    for _ in range(500):  # a steady sideways push so the torques are not symmetric
        w.apply_wrench("pelvis", [0.0, 40.0, 0.0])
        w.step(w.joint_hold_efforts())
    c = w.client
    for s in "lr":
        foot = w.link_index(f"{s}_foot")
        o, R = w.frame_pose(f"{s}_ankle_ft")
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
        w._set_base_link_pose([q[0], q[1], q[2] + 0.05], q[3:7])
        w._imu.reset()
        w.step(np.zeros(38))
        w.step(np.zeros(38))
        f = w.imu(noisy=False).specific_force
        assert np.linalg.norm(f) < 0.3, f
    finally:
        w.close()


@pytest.mark.parametrize("bad, why", [
    ([0.0] * 37, "expected 38"),
    ([0.0] * 36 + [float("nan"), 0.0], "non-finite"),
    ([0.0] * 37 + [float("inf")], "non-finite"),
    ("forty", "not numbers"),
    ([[0.0] * 38], "expected 38"),
    ({"l_knee": 1.0}, "missing joints"),
])
def test_malformed_effort_raises_and_changes_nothing(standing, bad, why):
    w = standing
    hold(w, 0.05)
    before = w.state()
    with pytest.raises(ValueError, match=why):
        w.step(bad)
    after = w.state()
    assert after.time == before.time
    assert np.array_equal(after.q, before.q) and np.array_equal(after.v, before.v)
    assert np.array_equal(after.tau, before.tau)


def test_efforts_are_clamped_to_the_urdf_limits(standing):
    w = standing
    w.step(np.full(38, 1e6))
    assert np.array_equal(w.state().tau, w.effort_limits)
    named = {n: -1e6 for n in w.joint_names}
    w.step(named)
    assert np.array_equal(w.state().tau, -w.effort_limits)


def test_apply_wrench_pushes_the_pelvis():
    runs = []
    for push in (0.0, 150.0):
        w = EscherWorld("standing")
        try:
            hold(w, 0.3)
            x0 = w.state().q[0]
            w.apply_wrench("pelvis", [push, 0.0, 0.0], [0.0, 0.0, 0.0], duration=0.2)
            hold(w, 0.3)
            runs.append(w.state().q[0] - x0)
        finally:
            w.close()
    assert abs(runs[0]) < 0.005  # about still without the push
    assert runs[1] - runs[0] > 0.005  # forward, measurably
    with pytest.raises(ValueError, match="unknown link"):
        EscherWorld("standing").apply_wrench("no_such_link", [1, 0, 0])


def test_apply_wrench_torque_turns_the_pelvis():
    yaws = []
    for torque in (0.0, 60.0):
        w = EscherWorld("standing")
        try:
            hold(w, 0.2)
            w.apply_wrench("pelvis", [0.0, 0.0, 0.0], [0.0, 0.0, torque], duration=0.3)
            hold(w, 0.2)
            yaws.append(p.getEulerFromQuaternion(w.state().q[3:7])[2])
        finally:
            w.close()
    assert abs(yaws[0]) < 1e-3 and yaws[1] - yaws[0] > 3e-3


def test_state_is_in_pinocchio_convention_for_the_pelvis_link_frame():
    import pinocchio as pin
    from escher_core import paths
    w = EscherWorld("standing")
    try:
        w.apply_wrench("pelvis", [30.0, 20.0, 0.0], [0.0, 0.0, 8.0], duration=0.05)
        hold(w, 0.05)
        s = w.state()
        model = pin.buildModelFromUrdf(str(paths.robot_description("escher.urdf")),
                                       pin.JointModelFreeFlyer())
        data = model.createData()
        pin.forwardKinematics(model, data, s.q, s.v)
        pin.updateFramePlacements(model, data)
        for frame in ("l_sole", "r_palm", "pelvis_imu"):
            pos, R = w.frame_pose(frame)
            M = data.oMf[model.getFrameId(frame)]
            np.testing.assert_allclose(M.translation, pos, atol=1e-6)
            np.testing.assert_allclose(M.rotation, R, atol=1e-6)
        # base twist: the pelvis link origin velocity in the local frame
        vel = pin.getFrameVelocity(model, data, model.getFrameId("r_palm"), pin.LOCAL_WORLD_ALIGNED)
        ls = p.getLinkState(w.robot, w.link_index("r_palm"), computeLinkVelocity=1,
                            physicsClientId=w.client)
        np.testing.assert_allclose(vel.linear, ls[6], atol=1e-5)
        np.testing.assert_allclose(vel.angular, ls[7], atol=1e-5)
    finally:
        w.close()


def test_ground_truth_com_matches_pybullet_links_for_a_yawed_moving_robot():
    import dataclasses

    from escher_core.sim.scenario import load_scenario
    w = EscherWorld(dataclasses.replace(load_scenario("standing"), base_xy=(0.5, -0.3), base_yaw=1.2))
    try:
        w.apply_wrench("pelvis", [50.0, 30.0, 0.0], [0.0, 0.0, 10.0], duration=0.1)
        hold(w, 0.15)
        c, n = w.client, p.getNumJoints(w.robot, physicsClientId=w.client)
        links = p.getLinkStates(w.robot, list(range(n)), computeLinkVelocity=1, physicsClientId=c)
        pos = [p.getBasePositionAndOrientation(w.robot, physicsClientId=c)[0]] + [s[0] for s in links]
        vel = [p.getBaseVelocity(w.robot, physicsClientId=c)[0]] + [s[6] for s in links]
        m = np.array([p.getDynamicsInfo(w.robot, j, physicsClientId=c)[0] for j in range(-1, n)])
        gt = w.ground_truth()
        np.testing.assert_allclose(gt.com, m @ np.array(pos) / m.sum(), atol=2e-5)
        np.testing.assert_allclose(gt.com_velocity, m @ np.array(vel) / m.sum(), atol=2e-5)
        assert np.linalg.norm(gt.com_velocity) > 5e-3  # it is moving: the check means something
    finally:
        w.close()


def test_hand_on_box_right_palm_rests_on_the_box_top():
    w = EscherWorld("box")
    try:
        w.reset("hand_on_box")
        hold(w, 1.0, HAND_ON_BOX)
        gt = w.ground_truth()
        right, left = gt.palms["right"], gt.palms["left"]
        assert right.in_contact and not left.in_contact
        assert 2.0 < right.force[2] < 60.0  # box pushes the hand up (palm z)
        assert np.linalg.norm(right.force[:2]) < 0.5 * right.force[2]
        assert np.linalg.norm(right.slip_velocity) < 1e-3 and not right.sliding
        # the box carries part of the weight: feet (sensors, world z) + palm normal = (M - feet) g
        feet = sum((w.frame_pose(f"{s}_ankle_ft")[1] @ w.ankle_wrench(s, noisy=False)[0])[2] for s in "lr")
        assert feet + right.force[2] == pytest.approx((w.mass - 0.6) * G, rel=0.005)
        o, R = w.frame_pose("r_palm")
        assert R[2, 2] > np.cos(np.radians(5))
        np.testing.assert_allclose(o, [0.42, -0.30, 1.20], atol=0.02)
        # contact points: on the pad face (palm z = 0) within the 8 x 8 cm pad
        pts = p.getContactPoints(w.robot, w.box, w.link_index("r_hand"), -1, physicsClientId=w.client)
        assert pts
        for pt in pts:
            local = R.T @ (np.array(pt[5]) - o)
            assert abs(local[2]) < 2e-3 and np.all(np.abs(local[:2]) <= 0.04 + 1e-3)
        # sole contact points at the corners of the 0.22 x 0.12 m sole, sole z = 0
        o, R = w.frame_pose("r_sole")
        pts = p.getContactPoints(w.robot, w.ground, w.link_index("r_foot"), -1, physicsClientId=w.client)
        corners = np.array([R.T @ (np.array(pt[5]) - o) for pt in pts])
        np.testing.assert_allclose(np.abs(corners), [[0.11, 0.06, 0.0]] * len(corners), atol=2e-3)
        assert len(corners) == 4
        com_xy = gt.com[:2]
        assert 0.85 < gt.com[2] < 1.15 and abs(com_xy[1]) < 0.1
    finally:
        w.close()


def test_scenarios_load_and_bad_files_name_the_problem(tmp_path):
    box = load_scenario("box")
    assert box.box is not None and box.box.mu_s == 0.5 and box.box.mu_k == 0.4
    assert box.box.top_height == pytest.approx(1.2)
    assert load_scenario("standing").box is None
    with pytest.raises(ValueError, match="scenario_nope.yaml"):
        load_scenario("nope")
    bad = tmp_path / "scenario_bad.yaml"
    cases = {
        "box: {size: [1, 1, 1.2], position: [1, 0, 0.6], mu_s: 0.3, mu_k: 0.4}": "box.mu_k",
        "box: {size: [1, -1, 1.2], position: [1, 0, 0.6], mu_s: 0.5, mu_k: 0.4}": "box.size",
        "robot: {base_xy: [0, 0], initial_posture: sitting}": "robot.initial_posture",
        "noise: {seed: -3}": "noise.seed",
        "robot: {base_yaw: .nan}": "robot.base_yaw",
        "colour: red": "colour",
        "- just a list": "<top>",
        "box: [unclosed": "not valid YAML",
    }
    for text, field in cases.items():
        bad.write_text(text + "\n")
        with pytest.raises(ValueError, match="scenario_bad.yaml") as e:
            load_scenario(bad)
        assert field in str(e.value), (text, str(e.value))
    for bad_rate in (-5, 250.0, float("nan")):
        with pytest.raises(ValueError, match="physics_rate"):
            EscherWorld("standing", physics_rate=bad_rate)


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
