"""The comms manager as a separate process over real DDS, robot in joint hold (issue 2, section 4):
the scenario's sensor profile (standing: realistic, issue 15), no base state but the true one under
ground_truth/."""
from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
import yaml
from escher_interfaces.srv import ApplyWrench
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState

from escher_core import paths, topics
from tests.graph.support import NodeProcess, Probe, ros_env, domain

pytestmark = pytest.mark.dds
DOMAIN = domain("comms_manager")
MASS = 77.0
G = 9.81


def t_of(msg) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


@pytest.fixture(scope="module")
def graph():
    with NodeProcess("escher_comms.comms_manager", DOMAIN, {"scenario": "standing"}) as comms:
        with Probe(DOMAIN) as probe:
            qos = QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE)
            got = {k: [] for k in ("clock", "joints", "lft", "rft", "imu", "odom", "true_odom")}
            probe.node.create_subscription(Clock, topics.CLOCK, got["clock"].append, qos)
            probe.node.create_subscription(JointState, topics.JOINT_STATES, got["joints"].append, qos)
            probe.node.create_subscription(WrenchStamped, topics.LEFT_ANKLE_FT, got["lft"].append, qos)
            probe.node.create_subscription(WrenchStamped, topics.RIGHT_ANKLE_FT, got["rft"].append, qos)
            probe.node.create_subscription(Imu, topics.IMU, got["imu"].append, qos)
            probe.node.create_subscription(Odometry, topics.ODOMETRY, got["odom"].append, qos)
            probe.node.create_subscription(Odometry, topics.GROUND_TRUTH_ODOMETRY, got["true_odom"].append, qos)
            # let the robot settle in joint hold, then keep 1.5 s of sim
            assert probe.spin_until(lambda: got["joints"] and t_of(got["joints"][-1]) > 1.0, 60), comms.output()
            for values in got.values():
                values.clear()
            assert probe.spin_until(lambda: len(got["joints"]) > 1500, 60), comms.output()
            yield comms, probe, got


def test_clock_advances_monotonically_at_the_clock_rate(graph):
    _, _, got = graph
    clock = np.array([c.clock.sec + c.clock.nanosec * 1e-9 for c in got["clock"]])
    assert len(clock) > 100
    assert np.all(np.diff(clock) > 0)
    assert np.median(np.diff(clock)) == pytest.approx(0.01, abs=1e-6)   # clock_rate 100 Hz (default)
    joints = {t_of(m) for m in got["joints"]}
    assert all(any(abs(t - j) < 1e-9 for j in joints) for t in clock[:5]), "/clock is not a tick's sim time"


def test_sensor_topics_arrive_with_frames_at_the_control_rate(graph):
    _, _, got = graph
    assert {m.header.frame_id for m in got["lft"]} == {"l_ankle_ft"}
    assert {m.header.frame_id for m in got["rft"]} == {"r_ankle_ft"}
    assert {m.header.frame_id for m in got["imu"]} == {"pelvis_imu"}
    assert len(got["joints"][0].name) == 38
    assert len(got["joints"][0].position) == len(got["joints"][0].velocity) == len(got["joints"][0].effort) == 38
    for key in ("joints", "lft", "rft", "imu"):
        stamps = np.array([t_of(m) for m in got[key]])
        assert np.median(np.diff(stamps)) == pytest.approx(0.001, abs=1e-6), key   # 1 kHz default


def test_no_base_state_but_the_true_one_under_ground_truth(graph):
    _, probe, got = graph
    assert got["odom"] == [] and probe.node.count_publishers(topics.ODOMETRY) == 0
    assert {(m.header.frame_id, m.child_frame_id) for m in got["true_odom"]} == {("world", "pelvis")}
    stamps = np.array([t_of(m) for m in got["true_odom"]])
    assert np.median(np.diff(stamps)) == pytest.approx(0.01, abs=1e-6)        # ground_truth_rate 100 Hz
    assert got["true_odom"][-1].pose.pose.position.z == pytest.approx(0.984, abs=0.02)


def test_realistic_encoders_report_whole_counts(graph):
    """18-bit absolute encoders (config/sensors_realistic.yaml): every angle a whole number of
    counts of 2 pi / 2^18 rad, and the noise makes consecutive samples of a still joint differ."""
    _, _, got = graph
    counts = np.array([m.position for m in got["joints"][-200:]]) / (2 * math.pi / 2 ** 18)
    assert np.max(np.abs(counts - np.round(counts))) < 1e-6
    assert np.mean(np.diff(np.round(counts), axis=0) != 0) > 0.2


def test_ankle_forces_carry_the_robot_weight(graph):
    _, _, got = graph
    n = min(len(got["lft"]), len(got["rft"]))
    fz = np.array([got["lft"][i].wrench.force.z + got["rft"][i].wrench.force.z for i in range(n)])
    assert np.mean(fz) == pytest.approx(MASS * G, rel=0.02)


def test_imu_reads_plus_g_at_rest(graph):
    _, _, got = graph
    az = np.array([m.linear_acceleration.z for m in got["imu"]])
    assert np.mean(az) == pytest.approx(9.81, abs=0.2)


def test_imu_covariances_are_the_realistic_profiles(graph):
    """The Imu message over DDS carries the sensor model's covariances (REP 145): the per-sample
    noise variances of config/sensors_realistic.yaml at the 1 kHz sample rate on the diagonal, the
    filter's tilt from the accelerometer bias, and a yaw variance that grows (the yaw drifts)."""
    imu = yaml.safe_load(paths.config("sensors_realistic.yaml").read_text())["imu"]
    rate = 1000.0                                       # Hz, control_rate (1 kHz stamps above)
    _, _, got = graph
    first, last = got["imu"][0], got["imu"][-1]
    accel = np.array(last.linear_acceleration_covariance).reshape(3, 3)
    gyro = np.array(last.angular_velocity_covariance).reshape(3, 3)
    assert np.allclose(np.diag(accel), imu["accel_noise_density"] ** 2 * rate, rtol=1e-9)
    assert np.allclose(np.diag(gyro), imu["gyro_noise_density"] ** 2 * rate, rtol=1e-9)
    assert np.count_nonzero(accel - np.diag(np.diag(accel))) == 0
    orientation = np.array(last.orientation_covariance).reshape(3, 3)
    assert np.allclose(orientation[:2, :2], np.diag([(imu["accel_bias_std"] / G) ** 2] * 2), rtol=1e-6)
    assert first.orientation_covariance[0] > 0                         # levelled before the window
    assert last.orientation_covariance[8] > first.orientation_covariance[8] > 0              # the yaw drifts


def joint_positions(got) -> np.ndarray:
    return np.array(got["joints"][-1].position)


@pytest.mark.parametrize("name,efforts", [
    ("nan", lambda names: [math.nan] + [0.0] * (len(names) - 1)),
    ("wrong length", lambda names: [0.0] * (len(names) - 3)),
    ("unknown joint", None),
])
def test_malformed_effort_command_is_rejected_and_changes_nothing(graph, name, efforts):
    comms, probe, got = graph
    names = list(got["joints"][-1].name)
    before = joint_positions(got)
    pub = probe.node.create_publisher(JointState, topics.EFFORT_COMMANDS, 10)
    cmd = JointState()
    cmd.header.stamp = got["joints"][-1].header.stamp
    if efforts is None:
        cmd.name = names[:-1] + ["no_such_joint"]
        cmd.effort = [300.0] * len(names)
    else:
        cmd.name = names
        cmd.effort = efforts(names)
    for _ in range(20):
        pub.publish(cmd)
        probe.spin_until(lambda: False, 0.02)
    t0 = t_of(got["joints"][-1])
    assert probe.spin_until(lambda: t_of(got["joints"][-1]) > t0 + 0.3, 30)
    assert comms.alive()
    assert np.max(np.abs(joint_positions(got) - before)) < 2e-3
    assert "effort command dropped" in comms.output()
    probe.node.destroy_publisher(pub)


def test_disturbance_service_validates_the_link(graph):
    _, probe, _ = graph
    req = ApplyWrench.Request(link="no_such_link", duration=0.1)
    req.wrench.force.y = 40.0
    res = probe.call(ApplyWrench, topics.APPLY_WRENCH, req)
    assert not res.success and res.code == ApplyWrench.Response.UNKNOWN_LINK and "no_such_link" in res.message
    req = ApplyWrench.Request(link="pelvis", duration=-1.0)
    res = probe.call(ApplyWrench, topics.APPLY_WRENCH, req)
    assert not res.success and res.code == ApplyWrench.Response.INVALID_WRENCH and "duration" in res.message
    req = ApplyWrench.Request(link="pelvis", duration=0.01)
    req.wrench.torque.z = float("nan")
    res = probe.call(ApplyWrench, topics.APPLY_WRENCH, req)
    assert not res.success and res.code == ApplyWrench.Response.INVALID_WRENCH and "finite" in res.message
    req = ApplyWrench.Request(link="l_sole", duration=0.01)     # a frame name is a link too
    res = probe.call(ApplyWrench, topics.APPLY_WRENCH, req)
    assert res.success and res.code == ApplyWrench.Response.OK, res.message


def test_unknown_scenario_exits_with_a_message():
    out = subprocess.run([sys.executable, "-m", "escher_comms.comms_manager", "--ros-args", "-p",
                          "scenario:=no_such_place"], capture_output=True, text=True, timeout=60,
                         env=ros_env(domain("comms_manager_errors")))
    assert out.returncode != 0
    assert "no_such_place" in out.stderr and "Traceback" not in out.stderr
