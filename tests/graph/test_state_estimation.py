"""Issue 15 on the graph: the whole graph as `escher launch` starts it (separate processes over DDS,
lockstep, the realistic sensor profile, model error), the robot standing 60 s under the controller
on the state estimator's pelvis/odom. Measured against /ground_truth/ (which no node subscribes to):
the base estimate's drift, tilt and velocity errors, the CoM held by the controller on the estimate."""
from __future__ import annotations

import math
import threading

import numpy as np
import pytest
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message

from escher_bringup.client import GraphClient
from escher_bringup.commands.launch import graph_nodes
from escher_bringup.graph import Graph
from escher_core import messages, topics
from escher_core.rotations import quat_to_matrix
from escher_ros.intake import IntakeThread, TakenByCaller, taken_by_intake
from tests.graph.support import domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow, pytest.mark.timeout(3600)]   # hang guard: 60 s of graph on a loaded machine exceeds the suite's 10 min
DOMAIN = domain("state_estimation")
STAND = 60.0                 # s of sim time standing on the estimate
EVERY_NS = 10_000_000        # compare at the ground-truth rate (100 Hz)


class Recorder:
    """Odometry rows (stamp s, position, quaternion, linear velocity) of `topic` every 10 ms, taken on
    a wait-set thread without deserializing the others (the probe keeps up with 1 kHz)."""

    def __init__(self, node, topic: str, msg_type=Odometry):
        self.rows: dict[int, np.ndarray] = {}
        self.lock = threading.Lock()
        self.msg_type = msg_type
        qos = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE)
        sub = node.create_subscription(msg_type, topic, taken_by_intake, qos, callback_group=TakenByCaller())
        self.intake = IntakeThread(node, [sub], self.on_message, raw=lambda _t: True, name=f"record {topic}")
        self.intake.start()

    def on_message(self, _topic: str, data: bytes) -> None:
        stamp = messages.cdr_header_stamp_nanoseconds(data)
        if stamp % EVERY_NS:
            return
        m = deserialize_message(data, self.msg_type)
        if self.msg_type is Odometry:
            q_base, v_base = messages.odometry_base(m)
            row = np.concatenate([q_base, v_base[:3]])
        else:
            row = messages.vector3(m.point)
        with self.lock:
            self.rows[stamp] = row

    def table(self) -> dict[int, np.ndarray]:
        with self.lock:
            return dict(self.rows)


@pytest.fixture(scope="module")
def standing(tmp_path_factory):
    nodes = graph_nodes("standing")        # realistic sensors: the scenario's profile
    with Graph(nodes, log_dir=tmp_path_factory.mktemp("logs"), env=ros_env(DOMAIN)) as g, \
            GraphClient("test_state_estimation", domain_id=DOMAIN) as client:
        est = Recorder(client.node, topics.ODOMETRY)
        truth = Recorder(client.node, topics.GROUND_TRUTH_ODOMETRY)
        com = Recorder(client.node, topics.GROUND_TRUTH_COM, PointStamped)
        assert client.spin_until(lambda: client.motion_state is not None, 120), g.log(topics.MOTION_MANAGER)
        client.request_behavior("stand")
        t_stand = client.sim_time
        assert client.spin_until(lambda: bool(est.table()), 300), g.log(topics.STATE_ESTIMATOR)
        t_start = min(est.table()) * 1e-9
        client.wait_sim(max(STAND, t_start + STAND - client.sim_time) + 0.1, timeout=7200)
        # and until the recorder holds STAND s of estimates (its intake may lag the clock)
        client.spin_until(lambda: max(est.table()) * 1e-9 >= t_start + STAND, 600)
        subscriptions = {name: [t for t, _ in client.node.get_subscriber_names_and_types_by_node(name, "/")]
                         for name in (spec.name for spec in nodes) if name != topics.BAG_RECORDER}
        for r in (est, truth, com):
            r.intake.stop()
        assert not g.dead(), g.dead()
        comms_log = g.log(topics.COMMS_MANAGER)
        yield est.table(), truth.table(), com.table(), t_start, t_stand, subscriptions, comms_log


def test_no_node_subscribes_to_ground_truth(standing):
    subscriptions = standing[5]
    assert set(subscriptions) == {topics.COMMS_MANAGER, topics.STATE_ESTIMATOR, topics.ROBOT_STATE_PUBLISHER,
                                  topics.MOMENTUM_CONTROLLER,
                                  topics.MOTION_MANAGER, topics.FRICTION_ESTIMATOR}
    # not vacuous: every node's sensor subscriptions are seen
    assert topics.absolute(topics.IMU) in subscriptions[topics.STATE_ESTIMATOR]
    assert topics.absolute(topics.ODOMETRY) in subscriptions[topics.MOMENTUM_CONTROLLER]
    assert topics.absolute(topics.ODOMETRY) in subscriptions[topics.MOTION_MANAGER]
    assert topics.absolute(topics.ODOMETRY) in subscriptions[topics.FRICTION_ESTIMATOR]
    reads_truth = {name: [t for t in subs if t.startswith(topics.absolute(topics.GROUND_TRUTH))]
                   for name, subs in subscriptions.items()}
    assert not any(reads_truth.values()), reads_truth


def test_standing_60_s_the_estimate_stays_within_the_issues_limits(standing):
    est, truth, _, t_start, _, _, comms_log = standing
    stamps = sorted(s for s in est if s in truth and t_start <= s * 1e-9 <= t_start + STAND + 1e-9)
    assert stamps and stamps[-1] * 1e-9 - stamps[0] * 1e-9 >= STAND - 0.05, "not 60 s of estimates"
    e, t = np.array([est[s] for s in stamps]), np.array([truth[s] for s in stamps])
    position_error = e[:, :3] - t[:, :3]
    drift = float(np.linalg.norm(position_error[-1] - position_error[0]))
    tilt = max(math.acos(min(1.0, float(quat_to_matrix(a[3:7])[:, 2] @ quat_to_matrix(b[3:7])[:, 2])))
               for a, b in zip(e, t))
    velocity_rms = float(np.sqrt(np.mean(np.sum((e[:, 7:10] - t[:, 7:10]) ** 2, axis=1))))
    print(f"standing {STAND:.0f} s on the estimate ({len(stamps)} samples): position drift {drift * 1e3:.2f} mm, "
          f"tilt error max {math.degrees(tilt):.3f} deg, velocity error rms {velocity_rms * 1e3:.2f} mm/s")
    assert "controller dropped" not in comms_log, "a tick was not answered in lockstep"
    assert drift <= 0.01
    assert tilt <= math.radians(0.5)
    assert velocity_rms <= 0.01


def test_the_controller_holds_the_com_within_1_cm_for_30_s_on_the_estimate(standing):
    _, _, com, _, t_stand, _, _ = standing
    held = [com[s][:2] for s in sorted(com) if t_stand + 0.5 <= s * 1e-9 <= t_stand + 30.5]
    assert len(held) > 2500, len(held)
    drift = max(float(np.linalg.norm(c - held[0])) for c in held)
    print(f"CoM drift over 30 s: {drift * 1e3:.2f} mm")
    assert drift < 0.01
