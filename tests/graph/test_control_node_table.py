"""Thesis 4.4 over DDS: the momentum_controller node and the comms_manager as separate processes
(lockstep), right palm on the table (config/scenario_table.yaml). This test plays the motion
manager's part: it publishes the latched contact set (feet, then the right hand loaded over 1 s)
and then commands the CoM 0.30 m forward on ~/com_target. The CoM gets there with the hand
carrying the load, and nothing falls (ground truth). The closed-loop version without ROS, with
the reasons for every constant, is tests/core/control/test_sim_loop.py::test_com_moves_0_3_m_forward_leaning_on_the_table.
"""
from __future__ import annotations

import numpy as np
import pytest
from escher_interfaces.msg import ContactSet, ControllerStatus
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Bool

from escher_core import topics
from escher_bringup.commands.launch import start_pose
from tests.graph.support import NodeProcess, Probe, domain
from tests.table_scene import COM_RISE, COM_SHIFT_X, TABLE_HAND_MAX_FORCE

pytestmark = pytest.mark.dds
DOMAIN = domain("control_node_table")
LATCHED = QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RAMP_STEPS = 50          # the hand's loading weight goes 0 -> 1 in 50 steps over 1 s of sim time


def t_of(msg) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def test_com_moves_0_3_m_forward_on_the_table_over_dds():
    comms_params = {"scenario": "table", "ground_truth_rate": 100.0}
    ctrl_params = {"posture": "hand_on_table", "limits.hand_max_force": TABLE_HAND_MAX_FORCE}
    with NodeProcess("escher_comms.comms_manager", DOMAIN, comms_params) as comms, \
         NodeProcess("escher_state.state_estimator", DOMAIN, start_pose("table")), \
         NodeProcess("escher_control.momentum_controller", DOMAIN, ctrl_params) as ctrl, \
         Probe(DOMAIN) as probe:
        qos = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
        got = {"status": [], "com": [], "palm": [], "sliding": [], "odom": []}
        probe.node.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS, got["status"].append, qos)
        probe.node.create_subscription(PointStamped, topics.GROUND_TRUTH_COM, got["com"].append, qos)
        probe.node.create_subscription(WrenchStamped, topics.ground_truth_hand("right_hand", "wrench"), got["palm"].append, qos)
        probe.node.create_subscription(Bool, topics.ground_truth_hand("right_hand", "sliding"), got["sliding"].append, qos)
        probe.node.create_subscription(Odometry, topics.ODOMETRY, got["odom"].append,
                                       QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        contacts = probe.node.create_publisher(ContactSet, topics.CONTACT_SET, LATCHED)
        active = probe.node.create_publisher(Bool, topics.CONTROLLER_ACTIVE, LATCHED)
        com_target = probe.node.create_publisher(PointStamped, topics.COM_TARGET, 10)

        def contact_set(hand_weight: float) -> ContactSet:
            return ContactSet(names=["left_foot", "right_foot", "right_hand"], weights=[1.0, 1.0, hand_weight])

        def now() -> float:
            return t_of(got["status"][-1]) if got["status"] else 0.0

        # joint hold until the first odometry is past 0.3 s, then the feet take over
        assert probe.spin_until(lambda: got["odom"] and t_of(got["odom"][-1]) > 0.3, 120), comms.output()
        active.publish(Bool(data=True))
        contacts.publish(contact_set(0.0))   # feet only: the controller takes over from joint hold
        assert probe.spin_until(lambda: got["status"] and got["status"][-1].active, 60), ctrl.output()
        start = now()
        assert probe.spin_until(lambda: now() > start + 0.2, 60)
        # the motion manager's loading ramp of the hand contact
        for k in range(1, RAMP_STEPS + 1):
            contacts.publish(contact_set(k / RAMP_STEPS))
            t_k = now()
            assert probe.spin_until(lambda: now() >= t_k + 1.0 / RAMP_STEPS, 60), ctrl.output()[-2000:]
        c0 = got["com"][-1].point
        reference = got["status"][-1].com
        target = PointStamped()
        target.point.x, target.point.y, target.point.z = reference.x + COM_SHIFT_X, reference.y, reference.z + COM_RISE
        z0 = got["odom"][-1].pose.pose.position.z
        t_shift = now()
        com_target.publish(target)
        # 3 s minimum-jerk shift (dcm.com_ramp_time), 1.5 s to settle
        assert probe.spin_until(lambda: now() > t_shift + 4.5, 600), ctrl.output()[-2000:]
        c = got["com"][-1].point
        palm = got["palm"][-1].wrench.force
        z1 = got["odom"][-1].pose.pose.position.z
        statuses = [s for s in got["status"] if t_of(s) > start]
        after_shift = [m.data for m in got["sliding"]][-100:]
        assert "controller dropped" not in comms.output(), "a tick was not answered in lockstep"
    # the weight's moment about the toes (x 0.14 m) must be carried by the palm (x 0.66 m, z 0.72 m):
    # its vertical force and at most mu_hand/sqrt(2) of it backward (the inner pyramid, mu_hand 0.2)
    need = 77.0 * 9.81 * (c.x - 0.14) / (0.66 - 0.14 + 0.2 / np.sqrt(2.0) * 0.72)
    print(f"CoM +{c.x - c0.x:.3f} m forward, +{c.z - c0.z:.3f} m up; palm F_z {palm.z:.1f} N (need {need:.1f} N); "
          f"pelvis {z0:.3f} -> {z1:.3f} m")
    assert c.x - c0.x == pytest.approx(COM_SHIFT_X, abs=0.02), f"CoM moved {c.x - c0.x:.3f} m forward"
    assert c.z - c0.z > COM_RISE - 0.03, f"CoM rose only {c.z - c0.z:.3f} m"
    assert palm.z >= need, f"the palm carries {palm.z:.1f} N; the moment about the toes needs {need:.1f} N"
    assert not any(after_shift), "the palm slid on the table"
    assert z1 > z0 + 0.1, f"pelvis {z0:.3f} -> {z1:.3f} m: did not rise with the CoM (fell or sagged)"
    assert all(s.active and not s.fallback for s in statuses), [s.message for s in statuses if s.fallback][:3]
    assert max(s.max_constraint_violation for s in statuses) <= 0.05   # qp.max_violation
