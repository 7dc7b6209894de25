"""The momentum_controller node with the real comms_manager, separate processes over DDS, lockstep.

Started with the comms manager alone, the controller takes over from joint hold by itself,
answers every joint state with an effort command of the same stamp, keeps the robot standing,
rejects a push sent through the comms manager's disturbance service, and applies a friction
parameter change at run time.
"""
from __future__ import annotations

import time

import numpy as np
import pytest
from escher_interfaces.msg import ControllerStatus
from escher_interfaces.srv import ApplyWrench
from geometry_msgs.msg import PointStamped
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from escher_core import topics
from tests.graph.support import NodeProcess, Probe, domain

pytestmark = pytest.mark.dds
DOMAIN = domain("control_node")
SETTLE = 0.5
SETTLE_WALL = 15.0     # s of wall time, the controller's settle_wall_time in the contact-set test


def t_of(msg) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def _double_param(name, value):
    return Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value))


def test_node_takes_over_stands_rejects_push_and_applies_friction_parameter():
    with NodeProcess("escher_comms.comms_manager", DOMAIN, {"scenario": "standing", "use_sim_time": True}) as comms, \
         NodeProcess("escher_state.state_estimator", DOMAIN), \
         NodeProcess("escher_control.momentum_controller", DOMAIN,
                     {"settle_time": SETTLE, "use_sim_time": True}) as ctrl, \
         Probe(DOMAIN) as probe:
        qos = QoSProfile(depth=100000, reliability=ReliabilityPolicy.RELIABLE)
        got = {"status": [], "cmd": [], "js": [], "com": []}
        probe.node.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS, got["status"].append, qos)
        probe.node.create_subscription(JointState, topics.EFFORT_COMMANDS, got["cmd"].append, qos)
        probe.node.create_subscription(JointState, topics.JOINT_STATES, got["js"].append, qos)
        probe.node.create_subscription(PointStamped, topics.GROUND_TRUTH_COM, got["com"].append, qos)

        # takeover after the settle time, then 2 s of standing
        assert probe.spin_until(lambda: got["status"], 120), ctrl.output() + comms.output()
        first = got["status"][0]
        assert probe.spin_until(lambda: t_of(got["status"][-1]) > t_of(first) + 2.0, 180), ctrl.output()
        wall0, sim0 = time.monotonic(), t_of(got["status"][-1])
        assert first.active and t_of(first) >= SETTLE - 1e-6
        com_at = lambda t: next(np.array([m.point.x, m.point.y]) for m in got["com"] if t_of(m) >= t)  # noqa: E731
        c0 = com_at(t_of(first) + 0.3)

        # push: 40 N lateral on the pelvis for 0.1 s through the comms manager
        req = ApplyWrench.Request(link="pelvis", duration=0.1)
        req.wrench.force.y = 40.0
        resp = probe.call(ApplyWrench, topics.APPLY_WRENCH, req)
        assert resp.success, resp.message
        t_push = t_of(got["status"][-1])
        assert probe.spin_until(lambda: t_of(got["status"][-1]) > t_push + 3.0, 240), ctrl.output()

        # friction parameter through the standard parameter service, used from the next tick
        res = probe.call(SetParameters, topics.set_parameters(topics.MOMENTUM_CONTROLLER),
                         SetParameters.Request(parameters=[_double_param("friction.left_foot", 0.6)]))
        assert res.results[0].successful, res.results[0].reason
        bad = probe.call(SetParameters, topics.set_parameters(topics.MOMENTUM_CONTROLLER),
                         SetParameters.Request(parameters=[_double_param("friction.left_foot", -1.0)]))
        assert not bad.results[0].successful
        assert "friction.left_foot = -1.0 is not accepted: it must be a finite number >= 0.0 and < 10.0" \
            in bad.results[0].reason
        crouch = Parameter(name="posture", value=ParameterValue(type=ParameterType.PARAMETER_STRING, string_value="crouch"))
        bad = probe.call(SetParameters, topics.set_parameters(topics.MOMENTUM_CONTROLLER),
                         SetParameters.Request(parameters=[crouch]))          # a rule of ControllerConfig
        assert not bad.results[0].successful and "posture = 'crouch' is not accepted" in bad.results[0].reason
        t_set = t_of(got["status"][-1])
        assert probe.spin_until(lambda: t_of(got["status"][-1]) > t_set + 0.2, 60)
        wall1, sim1 = time.monotonic(), t_of(got["status"][-1])

        statuses = got["status"]
        after = [s for s in statuses if t_of(s) > t_set + 0.05]
        assert after and all(s.friction[s.contacts.index("left_foot")] == pytest.approx(0.6) for s in after)
        assert all(s.active and not s.fallback for s in statuses), \
            [s.message for s in statuses if s.fallback][:3]
        assert max(s.max_constraint_violation for s in statuses) <= 0.05   # qp.max_violation
        # lockstep: every tick answered (the comms manager never timed out waiting for a command),
        # commands carry the 1 ms tick stamps of the joint states they answer, once each, in order
        assert "controller dropped" not in comms.output()
        ns = lambda m: m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec  # noqa: E731
        cmd_ns = np.array([ns(m) for m in got["cmd"]])
        js_ns = {ns(m) for m in got["js"]}
        assert np.all(cmd_ns % 1_000_000 == 0) and np.all(np.diff(cmd_ns) > 0)
        seen = [t for t in cmd_ns if t in js_ns]
        assert len(seen) > 0.9 * len(cmd_ns)          # (the probe itself may miss a few samples)
        span = (cmd_ns[-1] - cmd_ns[0]) // 1_000_000 + 1
        assert len(cmd_ns) > 0.9 * span
        # standing and push rejection, from the ground truth CoM
        dev = [np.linalg.norm(np.array([m.point.x, m.point.y]) - c0) for m in got["com"]
               if t_of(m) > t_of(first) + 0.3]
        before_push = [np.linalg.norm(np.array([m.point.x, m.point.y]) - c0) for m in got["com"]
                       if t_of(first) + 0.3 < t_of(m) < t_push]
        assert max(before_push) < 0.01
        assert max(dev) > 0.002, "the push did not move the CoM"
        end = np.array([got["com"][-1].point.x, got["com"][-1].point.y])
        assert np.linalg.norm(end - c0) < 0.01
        print(f"real-time factor of the lockstep loop: {(sim1 - sim0) / (wall1 - wall0):.3f}")
        assert ctrl.alive() and comms.alive()


def test_node_follows_the_motion_managers_contact_set():
    """A ContactSet (what the motion manager publishes, transient local) overrides the settle-time
    takeover: empty = joint hold (no commands), feet = take over."""
    from escher_interfaces.msg import ContactSet
    from rclpy.qos import DurabilityPolicy
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    with Probe(domain("control_node_no_motion_manager")) as probe:
        pub = probe.node.create_publisher(ContactSet, topics.CONTACT_SET, latched)
        pub.publish(ContactSet(names=[], weights=[]))       # joint hold, before the nodes start
        with NodeProcess("escher_comms.comms_manager", domain("control_node_no_motion_manager"),
                         {"scenario": "standing", "use_sim_time": True}) as comms, \
             NodeProcess("escher_state.state_estimator", domain("control_node_no_motion_manager")), \
             NodeProcess("escher_control.momentum_controller", domain("control_node_no_motion_manager"),
                         {"settle_time": SETTLE, "settle_wall_time": SETTLE_WALL, "use_sim_time": True}) as ctrl:
            started = time.monotonic()
            qos = QoSProfile(depth=100000, reliability=ReliabilityPolicy.RELIABLE)
            got = {"status": [], "cmd": [], "js": []}
            probe.node.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS, got["status"].append, qos)
            probe.node.create_subscription(JointState, topics.EFFORT_COMMANDS, got["cmd"].append, qos)
            probe.node.create_subscription(JointState, topics.JOINT_STATES, got["js"].append, qos)
            assert probe.spin_until(lambda: got["js"] and t_of(got["js"][-1]) > SETTLE + 1.0, 120), comms.output()
            # once the controller's subscription has matched, the latched set reaches it; wait past
            # the settle time and the settle wall time (long enough for discovery on a busy 2-core
            # machine: in one CI run the first joint state reached the controller 3 s after its start)
            assert probe.spin_until(lambda: pub.get_subscription_count() >= 1, 60)
            probe.spin_until(lambda: False, max(1.0, started + SETTLE_WALL + 2.0 - time.monotonic()))
            assert not got["cmd"] and not got["status"], "controller commanded although the contact set is empty: " + ctrl.output()
            t_on = t_of(got["js"][-1])
            pub.publish(ContactSet(names=["left_foot", "right_foot"], weights=[1.0, 1.0]))
            assert probe.spin_until(lambda: got["status"] and t_of(got["status"][-1]) > t_on + 1.0, 120), \
                ctrl.output()
            st = got["status"][-1]
            assert st.active and not st.fallback and set(st.contacts) == {"left_foot", "right_foot"}
            # the controller may have taken the tick before the probe's last joint state (t_on) when the
            # set reached it: one control period of slack, no more
            assert t_of(got["status"][0]) >= t_on - 0.001 - 1e-9
            assert ctrl.alive() and comms.alive()
